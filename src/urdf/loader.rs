//! The loader's entry points and its pipeline: XML, the tree and kinematics pass, the
//! extension elements, the compile step into the builder, the stiffness check.

use std::path::Path;

use roxmltree::{Document, Node as XNode};

use super::compile::compile;
use super::elements::top_level;
use super::source::{is_urdf, Source, R};
use super::tree::Tree;
use super::{LoadError, LoadErrorKind, NAMESPACE, NAMESPACE_PREFIX};
use crate::fe;
use crate::structure::Structure;

/// Load a structure file; checks the structure is not a mechanism.
pub fn load_file(path: impl AsRef<Path>) -> Result<Structure, LoadError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| LoadError {
        file: file.clone(),
        line: 0,
        column: 0,
        kind: LoadErrorKind::Io(e.to_string()),
    })?;
    load_str(&text, &file)
}

/// Load a structure from text; `file` names it in errors. Checks stability.
pub fn load_str(text: &str, file: &str) -> Result<Structure, LoadError> {
    load(text, file, true)
}

/// Load a structure from text without the stiffness (mechanism) check.
pub fn load_str_unchecked(text: &str, file: &str) -> Result<Structure, LoadError> {
    load(text, file, false)
}

fn load(text: &str, file: &str, stability: bool) -> R<Structure> {
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        LoadError {
            file: file.to_string(),
            line: p.row,
            column: p.col,
            kind: LoadErrorKind::Xml(e.to_string()),
        }
    })?;
    let src = Source { file, doc: &doc };
    let robot = robot(&src)?;
    let mut tree = Tree::read(&src, robot, text)?;
    let top = top_level(&src, robot)?;
    let (s, map) = compile(&src, &mut tree, &top)?;
    if stability {
        if let Err(e) = fe::check_stability(&s) {
            return Err(map.locate_stability(&src, &tree, e));
        }
    }
    Ok(s)
}

/// The `<robot>` root; no element of another version of the extension namespace.
fn robot<'a, 'input>(src: &Source<'a, 'input>) -> R<XNode<'a, 'input>> {
    let robot = src.doc.root_element();
    if !is_urdf(&robot, "robot") {
        return Err(src.node_err(
            robot,
            LoadErrorKind::Urdf(format!(
                "root element is <{}>, expected <robot>",
                robot.tag_name().name()
            )),
        ));
    }
    for n in src.doc.descendants().filter(|n| n.is_element()) {
        if let Some(ns) = n.tag_name().namespace() {
            if ns.starts_with(NAMESPACE_PREFIX) && ns != NAMESPACE {
                return Err(src.node_err(
                    n,
                    LoadErrorKind::UnsupportedNamespace {
                        uri: ns.to_string(),
                    },
                ));
            }
        }
    }
    Ok(robot)
}
