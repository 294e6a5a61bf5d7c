//! `<creak:structure>` and the dispatch of the extension elements under `<robot>`.

use roxmltree::Node as XNode;

use crate::structure::Boundary;
use crate::urdf::source::{is_creak, Source, R};
use crate::urdf::LoadErrorKind;

const STRUCTURE_ATTRS: &[&str] = &["t_ref", "boundary"];

/// The extension elements that are children of `<robot>`.
pub(in crate::urdf) struct TopLevel<'a, 'input> {
    /// `<creak:structure>`.
    pub structure: XNode<'a, 'input>,
    /// `<creak:closure>` elements, in file order.
    pub closures: Vec<XNode<'a, 'input>>,
    /// `<creak:support>` elements, in file order.
    pub supports: Vec<XNode<'a, 'input>>,
}

/// Sort the extension children of `<robot>`; exactly one `<creak:structure>`.
pub(in crate::urdf) fn top_level<'a, 'input>(
    src: &Source<'a, 'input>,
    robot: XNode<'a, 'input>,
) -> R<TopLevel<'a, 'input>> {
    let mut structure = None;
    let mut closures = Vec::new();
    let mut supports = Vec::new();
    for c in robot.children().filter(is_creak) {
        match c.tag_name().name() {
            "structure" if structure.is_none() => structure = Some(c),
            "closure" => closures.push(c),
            "support" => supports.push(c),
            other => return Err(src.node_err(
                c,
                LoadErrorKind::UnexpectedElement {
                    name: other.to_string(),
                    context:
                        "in <robot> (allowed: one creak:structure, creak:closure, creak:support)"
                            .into(),
                },
            )),
        }
    }
    let Some(structure) = structure else {
        return Err(src.node_err(
            robot,
            LoadErrorKind::MissingAttribute {
                element: "creak:structure".into(),
                attribute: "t_ref".into(),
            },
        ));
    };
    Ok(TopLevel {
        structure,
        closures,
        supports,
    })
}

/// `<creak:structure t_ref boundary>`: T_ref (K) and the boundary kind.
pub(in crate::urdf) fn structure(src: &Source<'_, '_>, st: XNode<'_, '_>) -> R<(f64, Boundary)> {
    src.check_attrs(st, STRUCTURE_ATTRS)?;
    let t_ref = src.req_f64(st, "t_ref")?;
    let boundary = match st.attribute("boundary").unwrap_or("supported") {
        "supported" => Boundary::Supported,
        "free" => Boundary::Free,
        _ => return Err(src.invalid(st, "boundary", "`supported` or `free`")),
    };
    Ok((t_ref, boundary))
}
