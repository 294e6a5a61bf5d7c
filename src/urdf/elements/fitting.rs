//! `<creak:fitting mass group>` on a node link.

use roxmltree::Node as XNode;

use crate::urdf::source::{Source, R};

const FITTING_ATTRS: &[&str] = &["mass", "group"];

/// A fitting's lumped mass (kg) and group label.
pub(in crate::urdf) struct Fitting<'a> {
    /// Lumped mass, kg, when given.
    pub mass: Option<f64>,
    /// Group label.
    pub group: Option<&'a str>,
}

/// Read a `<creak:fitting>`.
pub(in crate::urdf) fn fitting<'a>(src: &Source<'_, '_>, f: XNode<'a, '_>) -> R<Fitting<'a>> {
    src.check_attrs(f, FITTING_ATTRS)?;
    Ok(Fitting {
        mass: src.opt_f64(f, "mass")?,
        group: f.attribute("group"),
    })
}
