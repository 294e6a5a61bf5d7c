//! Tension-only cables with pretension.

use super::{NodeId, Section, ThermalProps};

/// How a cable's preload is specified (at the stress-free temperature T_ref).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pretension {
    /// Installation force P, N (>= 0): the tension the cable would carry with its ends
    /// held at their reference positions. It sets the initial strain -P/(E A), i.e. a rest
    /// length L / (1 + P/(E A)). The assembled tension is lower by the structure's
    /// compliance; `fe::statics` reports it.
    Force(f64),
    /// Unstretched (rest) length L0, m (> 0): initial strain (L - L0)/L0 ~ (L - L0)/L.
    RestLength(f64),
}

/// A tension-only member between two anchor nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Cable {
    /// Unique name (the URDF link name for loaded structures).
    pub name: String,
    /// First anchor node.
    pub a: NodeId,
    /// Second anchor node.
    pub b: NodeId,
    /// Group label (e.g. `diagonal`).
    pub group: String,
    /// Material and section.
    pub section: Section,
    /// Distance between the anchors at the reference state, m.
    pub length: f64,
    /// Preload at T_ref.
    pub pretension: Pretension,
    /// Thermal slots.
    pub thermal: ThermalProps,
}

impl Cable {
    /// Axial stiffness E A / L while taut, N/m.
    pub fn axial_stiffness(&self) -> f64 {
        self.section.axial_rigidity() / self.length
    }

    /// Cable mass rho A L, kg.
    pub fn mass(&self) -> f64 {
        self.section.density * self.section.area * self.length
    }

    /// The "lack of fit" the preload imposes: the elongation, m, the cable must undergo
    /// from its rest length to span its anchors (> 0 for a tensioned cable).
    pub fn preload_elongation(&self) -> f64 {
        match self.pretension {
            Pretension::Force(p) => p / self.axial_stiffness(),
            Pretension::RestLength(l0) => self.length - l0,
        }
    }
}
