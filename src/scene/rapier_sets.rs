//! The rapier sets and physics pipeline of a scene, stepped together.
//!
//! Used by [`super::beam_chain::BeamChainWorld`]; [`super::CreakWorld`] holds the same
//! sets field by field and can move onto this type.

use rapier3d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager,
    MultibodyJointSet, NarrowPhase, PhysicsPipeline, RigidBodySet, SoftBodySet, Vector,
};

/// Every rapier set a zero-gravity, collider-free scene needs, and the pipeline.
pub(crate) struct RapierSets {
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub soft_bodies: SoftBodySet,
    pub islands: IslandManager,
    pub broad_phase: BroadPhaseBvh,
    pub narrow_phase: NarrowPhase,
    pub ccd: CCDSolver,
    pub physics: PhysicsPipeline,
}

impl RapierSets {
    /// Empty sets.
    pub fn new() -> Self {
        Self {
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            ccd: CCDSolver::new(),
            physics: PhysicsPipeline::new(),
        }
    }

    /// One `PhysicsPipeline::step` without gravity, hooks or events.
    pub fn step(&mut self, params: &IntegrationParameters) {
        self.physics.step(
            Vector::ZERO,
            params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}
