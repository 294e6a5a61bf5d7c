//! The loader's entry points and its pipeline: bounded read, input limits, XML, the tree
//! and kinematics pass, the extension elements, the compile step into the builder, the
//! stiffness check.

use std::io::Read;
use std::path::Path;

use roxmltree::{Document, Node as XNode, ParsingOptions};

use super::compile::compile;
use super::elements::top_level;
use super::limits::{check_depth, check_text, limit_at, nodes_limit};
use super::source::{is_urdf, text_pos, Source, R};
use super::tree::Tree;
use super::{Limits, LoadError, LoadErrorKind, NAMESPACE, NAMESPACE_PREFIX};
use crate::fe;
use crate::structure::Structure;

/// Load a structure file with the default limits; checks the structure is not a
/// mechanism.
pub fn load_file(path: impl AsRef<Path>) -> Result<Structure, LoadError> {
    Loader::new().load_file(path)
}

/// Load a structure from text; `file` names it in errors. Checks stability.
pub fn load_str(text: &str, file: &str) -> Result<Structure, LoadError> {
    Loader::new().load_str(text, file)
}

/// Load a structure from text without the stiffness (mechanism) check.
pub fn load_str_unchecked(text: &str, file: &str) -> Result<Structure, LoadError> {
    Loader::new().check_stability(false).load_str(text, file)
}

/// The URDF loader with its options: input [`Limits`] and whether the stiffness
/// (mechanism) check runs.
///
/// ```
/// use thermal_creak::urdf::{Limits, Loader};
/// let loader = Loader::new().limits(Limits { max_depth: 16, ..Limits::DEFAULT });
/// let s = loader.load_file("urdf/creak_element.urdf").unwrap();
/// assert_eq!(s.friction_joints().len(), 1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Loader {
    limits: Limits,
    stability: bool,
    check_urdf: bool,
}

impl Default for Loader {
    fn default() -> Self {
        Self::new()
    }
}

impl Loader {
    /// The default limits, with the stiffness check.
    pub fn new() -> Self {
        Self {
            limits: Limits::DEFAULT,
            stability: true,
            check_urdf: true,
        }
    }

    /// Input limits.
    #[must_use]
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// Whether to check that the structure is not a mechanism (default true).
    #[must_use]
    pub fn check_stability(mut self, on: bool) -> Self {
        self.stability = on;
        self
    }

    /// Whether urdf-rs checks the standard elements the truss does not use (visuals,
    /// collisions, inertias, joint limits, materials; default true). The elements the
    /// truss uses are always checked.
    #[must_use]
    pub fn check_urdf(mut self, on: bool) -> Self {
        self.check_urdf = on;
        self
    }

    /// Read and load a file: at most [`Limits::max_bytes`] + 1 bytes are read.
    pub fn load_file(&self, path: impl AsRef<Path>) -> Result<Structure, LoadError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = read_bounded(path, &file, self.limits.max_bytes)?;
        self.load_str(&text, &file)
    }

    /// Load text; `file` names it in errors.
    pub fn load_str(&self, text: &str, file: &str) -> Result<Structure, LoadError> {
        check_text(text, file, &self.limits)?;
        let options = ParsingOptions {
            nodes_limit: nodes_limit(&self.limits),
            ..ParsingOptions::default()
        };
        let doc =
            Document::parse_with_options(text, options).map_err(|e| xml_error(text, file, e))?;
        let src = Source {
            file,
            doc: &doc,
            limits: self.limits,
        };
        check_depth(&src, &doc)?;
        let robot = robot(&src)?;
        let mut tree = Tree::read(&src, robot, text, self.check_urdf)?;
        let top = top_level(&src, robot)?;
        let (s, map) = compile(&src, &mut tree, &top)?;
        if self.stability {
            if let Err(e) = fe::check_stability(&s) {
                return Err(map.locate_stability(&src, &tree, e));
            }
        }
        Ok(s)
    }
}

/// Read at most `max + 1` bytes of `path` (so `/dev/zero` or a huge file stops at the
/// limit) and check the text is UTF-8.
fn read_bounded(path: &Path, file: &str, max: usize) -> R<String> {
    let io = |e: std::io::Error| LoadError {
        file: file.to_string(),
        line: 1,
        column: 1,
        kind: LoadErrorKind::Io(e.to_string()),
    };
    let f = std::fs::File::open(path).map_err(io)?;
    let too_big = || limit_at(file, "", 0, "file size, bytes", max);
    if let Ok(meta) = f.metadata() {
        if meta.is_file() && meta.len() > max as u64 {
            return Err(too_big());
        }
    }
    let mut bytes = Vec::new();
    f.take(max as u64 + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() > max {
        return Err(too_big());
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        // The prefix up to the first invalid byte is valid UTF-8.
        let prefix = std::str::from_utf8(&e.as_bytes()[..offset]).unwrap_or_default();
        let (line, column) = text_pos(prefix, offset);
        LoadError {
            file: file.to_string(),
            line,
            column,
            kind: LoadErrorKind::Utf8 { offset },
        }
    })
}

/// A roxmltree error at its position; an unclosed root at the end of the text.
fn xml_error(text: &str, file: &str, e: roxmltree::Error) -> LoadError {
    let (line, column) = match e {
        roxmltree::Error::UnclosedRootNode => text_pos(text, text.len()),
        _ => {
            let p = e.pos();
            (p.row, p.col)
        }
    };
    LoadError {
        file: file.to_string(),
        line,
        column,
        kind: LoadErrorKind::Xml(e.to_string()).clipped(),
    }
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
    if robot.has_attribute("name") {
        src.name(robot, "name")?;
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
