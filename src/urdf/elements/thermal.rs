//! `<creak:thermal>`: the slots of the lumped thermal network, on any link.

use roxmltree::Node as XNode;

use crate::structure::ThermalProps;
use crate::urdf::source::{Source, R};

const THERMAL_ATTRS: &[&str] = &[
    "specific_heat",
    "conductivity",
    "transverse_conductivity",
    "absorptivity",
    "emissivity",
    "diameter",
    "surface_area",
    "projected_area",
    "mass",
];

/// Read a `<creak:thermal>` (every slot optional).
pub(in crate::urdf) fn thermal(src: &Source<'_, '_>, t: XNode<'_, '_>) -> R<ThermalProps> {
    src.check_attrs(t, THERMAL_ATTRS)?;
    Ok(ThermalProps {
        specific_heat: src.opt_f64(t, "specific_heat")?,
        conductivity: src.opt_f64(t, "conductivity")?,
        transverse_conductivity: src.opt_f64(t, "transverse_conductivity")?,
        diameter: src.opt_f64(t, "diameter")?,
        surface_area: src.opt_f64(t, "surface_area")?,
        projected_area: src.opt_f64(t, "projected_area")?,
        mass: src.opt_f64(t, "mass")?,
        absorptivity: src.opt_f64(t, "absorptivity")?,
        emissivity: src.opt_f64(t, "emissivity")?,
    })
}
