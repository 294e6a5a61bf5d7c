//! Nodes: the pin-joint points of the truss (fittings, ground points, joint halves).

use nalgebra::Vector3;

use super::ThermalProps;

/// A node: a point with three translational DOFs and a lumped mass.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Unique name (the URDF link name for loaded structures).
    pub name: String,
    /// Position in the structure frame at the stress-free state, m.
    pub position: Vector3<f64>,
    /// Lumped (fitting) mass at the node, kg (>= 0). Member masses are added by `fe`.
    pub mass: f64,
    /// Optional group label (e.g. `fitting`).
    pub group: Option<String>,
    /// Thermal slots of the fitting.
    pub thermal: ThermalProps,
}
