//! `<creak:closure id a b at_a at_b>`: a member end the URDF tree cannot reach.

use std::collections::HashMap;

use nalgebra::{Point3, Vector3};
use roxmltree::Node as XNode;

use crate::urdf::source::{Source, R};
use crate::urdf::tree::{LinkKind, Tree};
use crate::urdf::LoadErrorKind;

const CLOSURE_ATTRS: &[&str] = &["id", "a", "b", "at_a", "at_b"];

/// A closure: member link `member` reaches node link `node`.
pub(in crate::urdf) struct ClosureEl<'a> {
    /// The closure id.
    pub id: &'a str,
    /// The member (or cable) link index.
    pub member: usize,
    /// The node link index.
    pub node: usize,
}

/// Read every closure (ids unique, frames coinciding) and add the ends it closes to the
/// member links.
pub(in crate::urdf) fn closures<'a>(
    src: &Source<'a, '_>,
    tree: &mut Tree<'a, '_>,
    elements: &[XNode<'a, '_>],
) -> R<Vec<ClosureEl<'a>>> {
    let mut first: HashMap<&str, XNode<'_, '_>> = HashMap::new();
    let mut out = Vec::with_capacity(elements.len());
    for &c in elements {
        src.check_attrs(c, CLOSURE_ATTRS)?;
        let id = src.name(c, "id")?;
        if let Some(&f) = first.get(id) {
            return Err(src.duplicate(c, "id", "closure", id, f));
        }
        first.insert(id, c);
        let closure = closure(src, tree, c, id)?;
        tree.links[closure.member].ends.push(closure.node);
        tree.links[closure.member].end_joints.push(None);
        out.push(closure);
    }
    Ok(out)
}

/// One closure: one member and one node link whose points coincide within
/// `1e-6 (1 + r)` m, `r` the distance of the points from the structure origin (so one far
/// node does not loosen the check of the others).
fn closure<'a>(
    src: &Source<'a, '_>,
    tree: &Tree<'a, '_>,
    c: XNode<'a, '_>,
    id: &'a str,
) -> R<ClosureEl<'a>> {
    let a = src.req_str(c, "a")?;
    let b = src.req_str(c, "b")?;
    let ia = *tree
        .link_index
        .get(a)
        .ok_or_else(|| src.unknown_ref(c, "a", "link", a))?;
    let ib = *tree
        .link_index
        .get(b)
        .ok_or_else(|| src.unknown_ref(c, "b", "link", b))?;
    let node_a = tree.links[ia].kind == LinkKind::Node;
    let node_b = tree.links[ib].kind == LinkKind::Node;
    let (member, node) = match (node_a, node_b) {
        (false, true) => (ia, ib),
        (true, false) => (ib, ia),
        _ => {
            return Err(src.node_err(
                c,
                LoadErrorKind::Topology {
                    item: id.to_string(),
                    message: "a closure joins one member (or cable) link and one node link".into(),
                },
            ))
        }
    };
    let three = "three finite numbers";
    let pa = src.opt_array::<3>(c, "at_a", three)?.unwrap_or_default();
    let pb = src.opt_array::<3>(c, "at_b", three)?.unwrap_or_default();
    let wa = tree.links[ia].world * Point3::from(Vector3::from(pa));
    let wb = tree.links[ib].world * Point3::from(Vector3::from(pb));
    let d = (wa - wb).norm();
    let tol = 1e-6 * (1.0 + wa.coords.norm().max(wb.coords.norm()));
    if !(d <= tol) {
        return Err(src.node_err(
            c,
            LoadErrorKind::ClosureMismatch {
                id: id.to_string(),
                a: a.to_string(),
                b: b.to_string(),
                distance: d,
            },
        ));
    }
    Ok(ClosureEl { id, member, node })
}
