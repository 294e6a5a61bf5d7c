//! Members (struts: axial, or frame members that bend) and their sections.

use super::{Frame, NodeId, ThermalProps};

/// Material and cross-section of an axial member or cable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Young's modulus E, Pa (> 0).
    pub youngs_modulus: f64,
    /// Cross-section area A, m^2 (> 0).
    pub area: f64,
    /// Coefficient of thermal expansion alpha, 1/K (any sign).
    pub cte: f64,
    /// Density rho, kg/m^3 (> 0).
    pub density: f64,
}

impl Section {
    /// A section from E (Pa), A (m^2), alpha (1/K) and rho (kg/m^3).
    pub fn new(youngs_modulus: f64, area: f64, cte: f64, density: f64) -> Self {
        Self {
            youngs_modulus,
            area,
            cte,
            density,
        }
    }

    /// Axial rigidity E A, N.
    pub fn axial_rigidity(&self) -> f64 {
        self.youngs_modulus * self.area
    }
}

/// Euler buckling data of a strut.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Buckling {
    /// Second moment of area I, m^4 (> 0).
    pub second_moment: f64,
    /// Effective-length (end-fixity) factor K: Euler load pi^2 E I / (K L)^2 (1 = pinned-pinned).
    pub end_fixity: f64,
}

/// An axial (pin-jointed) member between two nodes.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// Unique name (the URDF link name for loaded structures).
    pub name: String,
    /// First end node.
    pub a: NodeId,
    /// Second end node.
    pub b: NodeId,
    /// Group label (`longeron`, `batten`, `diagonal`, `aluminum`, ...).
    pub group: String,
    /// Material and section.
    pub section: Section,
    /// Length between the end nodes at the stress-free state, m.
    pub length: f64,
    /// Optional Euler buckling data.
    pub buckling: Option<Buckling>,
    /// Thermal slots.
    pub thermal: ThermalProps,
    /// Bending data of a frame member (`None`: an axial, pin-jointed member).
    pub frame: Option<Frame>,
}

impl Member {
    /// Whether this is a frame (bending) member.
    pub fn is_frame(&self) -> bool {
        self.frame.is_some()
    }

    /// Axial stiffness E A / L, N/m.
    pub fn axial_stiffness(&self) -> f64 {
        self.section.axial_rigidity() / self.length
    }

    /// Member mass rho A L, kg.
    pub fn mass(&self) -> f64 {
        self.section.density * self.section.area * self.length
    }

    /// Euler buckling load pi^2 E I / (K L)^2 (N), if buckling data is given.
    pub fn euler_load(&self) -> Option<f64> {
        self.buckling.map(|b| {
            let kl = b.end_fixity * self.length;
            std::f64::consts::PI.powi(2) * self.section.youngs_modulus * b.second_moment / (kl * kl)
        })
    }
}
