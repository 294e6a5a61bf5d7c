//! Frame members of a scene: a segmented member as a chain of rigid bodies between two
//! node bodies (see [`super::beam_chain`] for the chain itself and `docs/rapier-scene.md`).

use super::beam_chain::BeamChain;
use crate::structure::NodeId;

/// How one end of a scene frame member joins its node.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum FrameEndJoint {
    /// Moment-connected to a free node: the chain's end half-segment is part of the node
    /// body (its mass and rotary inertia are added to the node's; the node rotates with
    /// the end).
    Merged,
    /// Moment-connected to a fixed node: the chain's own clamp to the ground (the layout's
    /// [`super::beam_chain::ChainEnd::Clamped`]: translations and torsion locked, bending
    /// springs lumping a twelfth of the end segment).
    Clamped,
    /// Pinned about the unit world axis `axis`: the end half-segment is a body of its own
    /// joined to the node at the node's position with the translations and the two
    /// rotations normal to the pin locked.
    Pinned {
        /// Unit pin axis (world frame).
        axis: [f64; 3],
    },
    /// A ball end: translations locked at the node, the three rotations free.
    Ball,
}

/// A frame member of a [`super::SceneModel`]: the chain laid out between its nodes, how its
/// ends join them, and the temperature channel of its mean temperature.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneFrame {
    /// Node at the chain's end 0.
    pub a: NodeId,
    /// Node at the chain's end 1.
    pub b: NodeId,
    /// The chain (bodies, joints, springs); its ends are `Clamped` where the end is
    /// [`FrameEndJoint::Clamped`] and free otherwise (the end joints are the scene's).
    pub chain: BeamChain,
    /// End connections at `a` and `b`.
    pub ends: [FrameEndJoint; 2],
    /// Temperature channel of the member's mean temperature change (K).
    pub channel: usize,
}

impl SceneFrame {
    /// The chain body at end `end` (0 or 1).
    pub fn end_body(&self, end: usize) -> usize {
        if end == 0 {
            0
        } else {
            self.chain.bodies().len() - 1
        }
    }

    /// The node at end `end`.
    pub fn node(&self, end: usize) -> NodeId {
        if end == 0 {
            self.a
        } else {
            self.b
        }
    }
}
