//! `<creak:support ref fix springs>`: fixed DOFs and grounded springs at a node link.

use roxmltree::Node as XNode;

use crate::structure::FixedDofs;
use crate::urdf::source::{Source, R};
use crate::urdf::tree::{LinkKind, Tree};
use crate::urdf::LoadErrorKind;

const SUPPORT_ATTRS: &[&str] = &["ref", "fix", "fix_rotation", "springs"];

/// A support at node link `link`.
pub(in crate::urdf) struct SupportEl {
    /// The node link index.
    pub link: usize,
    /// Fixed translations.
    pub fixed: FixedDofs,
    /// Fixed rotations (about the structure axes).
    pub rotations: FixedDofs,
    /// Grounded springs, N/m along x, y, z.
    pub springs: [f64; 3],
}

/// Read a `<creak:support>`.
pub(in crate::urdf) fn support(
    src: &Source<'_, '_>,
    tree: &Tree<'_, '_>,
    sp: XNode<'_, '_>,
) -> R<SupportEl> {
    src.check_attrs(sp, SUPPORT_ATTRS)?;
    let r = src.req_str(sp, "ref")?;
    let link = *tree
        .link_index
        .get(r)
        .ok_or_else(|| src.unknown_ref(sp, "ref", "link", r))?;
    if tree.links[link].kind != LinkKind::Node {
        return Err(src.node_err(
            sp,
            LoadErrorKind::Topology {
                item: r.to_string(),
                message: "supports act on node (fitting) links, not members".into(),
            },
        ));
    }
    let fixed = match sp.attribute("fix") {
        None => FixedDofs::NONE,
        Some(t) => FixedDofs::parse(t)
            .ok_or_else(|| src.invalid(sp, "fix", "a list of the letters x, y, z"))?,
    };
    let rotations = match sp.attribute("fix_rotation") {
        None => FixedDofs::NONE,
        Some(t) => FixedDofs::parse(t)
            .ok_or_else(|| src.invalid(sp, "fix_rotation", "a list of the letters x, y, z"))?,
    };
    let springs = src
        .opt_array::<3>(sp, "springs", "three finite numbers")?
        .unwrap_or_default();
    // Negative springs are the builder's to reject; a support holding nothing is not.
    if !fixed.any() && !rotations.any() && springs.iter().all(|k| *k == 0.0) {
        return Err(src.conflict(sp, "give `fix`, `fix_rotation` and/or non-zero `springs`"));
    }
    Ok(SupportEl {
        link,
        fixed,
        rotations,
        springs,
    })
}
