//! Thermal properties of a node, member or cable (slots for the lumped thermal network).

/// Thermal data of one item. Every slot is optional: the thermal network decides which it
/// needs and reports the missing ones. Units SI: J/(kg K), W/(m K), m, m^2.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ThermalProps {
    /// Specific heat capacity cp, J/(kg K).
    pub specific_heat: Option<f64>,
    /// Thermal conductivity k, W/(m K) (along the member axis for anisotropic parts).
    pub conductivity: Option<f64>,
    /// Thermal conductivity across the section, W/(m K), for a frame member's sun-driven
    /// through-section difference (default: `conductivity`, an isotropic material).
    pub transverse_conductivity: Option<f64>,
    /// Solar absorptivity a_s, in [0, 1].
    pub absorptivity: Option<f64>,
    /// Infrared hemispherical emissivity eps, in [0, 1].
    pub emissivity: Option<f64>,
    /// Outer diameter of a cylindrical part (projected area d l sin(theta)), m.
    pub diameter: Option<f64>,
    /// Wetted / radiating surface area, m^2 (default for a member: pi d l).
    pub surface_area: Option<f64>,
    /// Projected area normal to the sun for non-cylindrical parts, m^2.
    pub projected_area: Option<f64>,
    /// Mass of the thermal node when it is not the structural mass (e.g. a fitting), kg.
    pub mass: Option<f64>,
}

impl ThermalProps {
    /// Whether no slot is set.
    pub fn is_empty(&self) -> bool {
        *self == ThermalProps::default()
    }
}
