//! A user's own rapier loop around `CreakPipeline`: an ordinary `PhysicsPipeline` step with
//! the creak phases before and after it (zero gravity, no colliders), for the tests that
//! insert scenes into rapier sets they own.

use rapier3d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager,
    MultibodyJointSet, NarrowPhase, PhysicsPipeline, RigidBodySet, SoftBodySet, Vector,
};
use thermal_creak::scene::CreakPipeline;

/// The rapier state a user keeps beside the body and joint sets.
pub struct UserLoop {
    pub params: IntegrationParameters,
    physics: PhysicsPipeline,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    colliders: ColliderSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
}

impl UserLoop {
    pub fn new(params: IntegrationParameters) -> Self {
        Self {
            params,
            physics: PhysicsPipeline::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            colliders: ColliderSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
        }
    }

    /// One step at the temperature changes `delta_t`: `before_step`, rapier's step,
    /// `after_step`.
    pub fn step(
        &mut self,
        creak: &mut CreakPipeline,
        delta_t: &[f64],
        bodies: &mut RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
    ) {
        creak
            .before_step(delta_t, bodies, impulse_joints, multibody_joints)
            .unwrap();
        self.physics.step(
            Vector::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            bodies,
            &mut self.colliders,
            impulse_joints,
            multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        creak
            .after_step(&self.params, bodies, impulse_joints)
            .unwrap();
    }
}
