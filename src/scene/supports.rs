//! Ground supports of free scene nodes: suspension springs and restraints (rollers).

use crate::structure::NodeId;

/// A soft isotropic spring from a node to its reference position on the ground (e.g. the
/// bungee suspension of a free-free test article). A spring along one direction only
/// (anisotropic supports) is a grounded strut, see
/// [`SceneModelBuilder::add_ground_spring`](super::SceneModelBuilder::add_ground_spring).
#[derive(Clone, Debug, PartialEq)]
pub struct Suspension {
    /// The suspended node (must be free).
    pub node: NodeId,
    /// Stiffness in each of the three directions (N/m), `> 0`.
    pub stiffness: f64,
    /// Viscous damping in each direction (N s/m), `>= 0`.
    pub damping: f64,
}

/// A ground lock of some of the translations of a free node: a roller, slotted or
/// partially fixed support. The locked world axes are hard constraints (an impulse joint
/// to the ground body with only those translations locked); the others stay free.
#[derive(Clone, Debug, PartialEq)]
pub struct Restraint {
    /// The restrained node (must be free).
    pub node: NodeId,
    /// Which world translations (x, y, z) are locked; at least one.
    pub fixed: [bool; 3],
}
