//! Handles of a scene inserted into rapier sets the caller owns
//! ([`SceneModel::insert_into`]), by index and by the structure's names.

use std::collections::BTreeMap;

use rapier3d_f64::prelude::{
    ImpulseJointHandle, ImpulseJointSet, MultibodyJointSet, RigidBodyHandle, RigidBodySet,
};

use super::creak_joint_set::CreakJointHandle;
use super::frame_chain::FrameChainHandle;
use super::lowering::LoweredScene;
use super::model::SceneModel;
use super::pipeline::CreakPipeline;
use super::seat_joint_set::SeatJointHandle;
use super::thermal_member_set::ThermalMemberHandle;
use super::SceneError;
use crate::structure::Structure;

/// The handles of a [`SceneModel`] inserted into rapier sets
/// ([`SceneModel::insert_into`]), indexed as the model's items.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneHandles {
    /// The fixed ground body inserted for the scene (fixed nodes are anchors on it).
    pub ground: RigidBodyHandle,
    /// Each node's body (`None`: a fixed node, on the ground body).
    pub nodes: Vec<Option<RigidBodyHandle>>,
    /// Each member's thermal member (cables and ground springs included).
    pub members: Vec<ThermalMemberHandle>,
    /// Each suspension's three springs (world x, y, z).
    pub suspensions: Vec<[ThermalMemberHandle; 3]>,
    /// Each restraint's ground-lock impulse joint.
    pub restraints: Vec<ImpulseJointHandle>,
    /// Each friction joint.
    pub joints: Vec<CreakJointHandle>,
    /// Each frame member's chain.
    pub frames: Vec<FrameChainHandle>,
    /// Each seat.
    pub seats: Vec<SeatJointHandle>,
    /// Each split node's rotor (`None` elsewhere, and in a truss: empty).
    pub rotors: Vec<Option<RigidBodyHandle>>,
}

/// The handles of a lowered structure by its names (free nodes, members, cables,
/// friction joints and seats; restraints and suspensions by their node's name).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct NamedHandles {
    /// Each free node's body.
    pub bodies: BTreeMap<String, RigidBodyHandle>,
    /// Each member's thermal member (members between two fixed nodes are not in the scene).
    pub members: BTreeMap<String, ThermalMemberHandle>,
    /// Each cable's thermal member.
    pub cables: BTreeMap<String, ThermalMemberHandle>,
    /// Each friction joint.
    pub joints: BTreeMap<String, CreakJointHandle>,
    /// Each partially fixed node's ground lock.
    pub restraints: BTreeMap<String, ImpulseJointHandle>,
    /// Each suspended node's three springs (world x, y, z).
    pub suspensions: BTreeMap<String, [ThermalMemberHandle; 3]>,
    /// Each seat (a friction joint that slips in rotation), by its joint's name.
    pub seats: BTreeMap<String, SeatJointHandle>,
}

impl NamedHandles {
    /// The structure joint's name of an event source (a drained event's
    /// [`DrainedEvent::source`](super::DrainedEvent)).
    pub fn name_of(&self, source: super::EventSource) -> Option<&str> {
        let name = match source {
            super::EventSource::Joint(h) => self.joints.iter().find(|(_, &v)| v == h)?.0,
            super::EventSource::Seat(h) => self.seats.iter().find(|(_, &v)| v == h)?.0,
        };
        Some(name.as_str())
    }
}

impl SceneModel {
    /// Insert this scene into rapier sets and a creak pipeline the caller owns (bodies,
    /// impulse and multibody joints, thermal members and friction joints, in the order
    /// [`super::CreakWorld`] inserts them, so a loop stepped with the same integration
    /// parameters reproduces it). Returns the handles, indexed as the model's items.
    pub fn insert_into(
        &self,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
        creak: &mut CreakPipeline,
    ) -> Result<SceneHandles, SceneError> {
        super::rapier_assembly::assemble_into(self, bodies, impulse_joints, multibody_joints, creak)
    }
}

impl LoweredScene {
    /// [`SceneModel::insert_into`] with the handles named by `structure`'s names (the
    /// structure this scene was lowered from).
    pub fn insert_into(
        &self,
        structure: &Structure,
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
        creak: &mut CreakPipeline,
    ) -> Result<NamedHandles, SceneError> {
        let h = self
            .model
            .insert_into(bodies, impulse_joints, multibody_joints, creak)?;
        Ok(self.name_handles(structure, &h))
    }

    /// The handles `h` of this scene by `structure`'s names.
    pub fn name_handles(&self, structure: &Structure, h: &SceneHandles) -> NamedHandles {
        let node = |i: usize| structure.nodes()[i].name.clone();
        let mut out = NamedHandles::default();
        for (i, b) in h.nodes.iter().enumerate() {
            if let Some(b) = b {
                out.bodies.insert(node(i), *b);
            }
        }
        for (m, idx) in structure.members().iter().zip(&self.member_scene_index) {
            if let Some(&k) = idx.as_ref() {
                out.members.insert(m.name.clone(), h.members[k]);
            }
        }
        for (c, &k) in structure.cables().iter().zip(&self.cable_members) {
            if let Some(&m) = h.members.get(k) {
                out.cables.insert(c.name.clone(), m);
            }
        }
        // A scene joint or seat carries the index of the structure joint it lowers (the
        // structure lists axial joints and seats in one order).
        let joint = |id: usize| structure.friction_joints()[id].name.clone();
        for (i, &jh) in h.joints.iter().enumerate() {
            out.joints.insert(joint(self.model.joint_id(i)), jh);
        }
        for (seat, &sh) in self.model.seats().iter().zip(&h.seats) {
            out.seats.insert(joint(seat.id), sh);
        }
        for (r, &rh) in self.model.restraints().iter().zip(&h.restraints) {
            out.restraints.insert(node(r.node.0), rh);
        }
        for (s, &sh) in self.model.suspensions().iter().zip(&h.suspensions) {
            out.suspensions.insert(node(s.node.0), sh);
        }
        out
    }
}
