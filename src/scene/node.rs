//! Nodes of a scene: point masses, free or fixed to the ground.
//!
//! Nodes are addressed by the structure's [`NodeId`](crate::structure::NodeId): a scene
//! lowered from a `Structure` keeps its node order (structure node `i` is scene node `i`;
//! the anchors of per-axis ground springs come after them), and a scene built in code
//! numbers its nodes in insertion order.

/// How a node is held.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NodeSupport {
    /// A free point mass (three translational DOFs).
    #[default]
    Free,
    /// Fixed to the ground (an anchor on the ground body, no DOF).
    Fixed,
}

/// A point-mass node of a scene.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneNode {
    /// Position in the stress-free state at the reference temperature (m).
    pub position: [f64; 3],
    /// Lumped mass (kg); positive for a free node, ignored for a fixed one.
    pub mass: f64,
    /// Free or fixed.
    pub support: NodeSupport,
}
