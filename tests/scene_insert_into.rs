//! `SceneModel::insert_into` / `LoweredScene::insert_into`: a structure lowered into
//! rapier sets the user owns and stepped by the user's own loop gives the same first
//! slip as `CreakWorld` on the same scene.

use rapier3d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager,
    MultibodyJointSet, NarrowPhase, PhysicsPipeline, RigidBodySet, SoftBodySet, Vector,
};
use thermal_creak::scene::{
    scene_from_structure, CreakPipeline, CreakWorld, SlipEvent, SolverSettings,
};

const RATE: f64 = 10.0; // K/s, uniform: the first slip of the creak element at 2 K
const STEPS: u64 = 2500;

fn structure() -> thermal_creak::structure::Structure {
    thermal_creak::urdf::load_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/urdf/creak_element.urdf"
    ))
    .unwrap()
}

fn with_world() -> Vec<SlipEvent> {
    let s = structure();
    let scene = scene_from_structure(&s, SolverSettings::default()).unwrap();
    let mut world = CreakWorld::new(&scene.model).unwrap();
    let dt = scene.model.solver().dt;
    let mut delta_t = vec![0.0; scene.model.channels()];
    for k in 1..=STEPS {
        delta_t.fill(RATE * k as f64 * dt);
        world.step(&delta_t).unwrap();
    }
    world.events()
}

#[test]
fn a_user_owned_rapier_loop_slips_as_creak_world() {
    let s = structure();
    let scene = scene_from_structure(&s, SolverSettings::default()).unwrap();
    let mut bodies = RigidBodySet::new();
    let mut impulse_joints = ImpulseJointSet::new();
    let mut multibody_joints = MultibodyJointSet::new();
    let mut creak = CreakPipeline::new();
    let names = scene
        .insert_into(
            &s,
            &mut bodies,
            &mut impulse_joints,
            &mut multibody_joints,
            &mut creak,
        )
        .unwrap();
    // Every free node, member and joint is named.
    assert_eq!(names.joints.len(), s.friction_joints().len());
    let free = s
        .nodes()
        .iter()
        .filter(|n| {
            bodies
                .iter()
                .any(|(h, _)| names.bodies.get(&n.name) == Some(&h))
        })
        .count();
    assert_eq!(free, names.bodies.len());
    assert!(!names.members.is_empty());
    let joint = names.joints["element"];

    // The user's loop: the creak phases around an ordinary PhysicsPipeline step.
    let solver = scene.model.solver();
    let params = IntegrationParameters {
        dt: solver.dt,
        num_solver_iterations: solver.substeps,
        num_internal_pgs_iterations: solver.pgs_iterations,
        num_internal_stabilization_iterations: solver.stabilization_iterations,
        max_ccd_substeps: 0,
        ..IntegrationParameters::default()
    };
    let mut physics = PhysicsPipeline::new();
    let (mut islands, mut broad_phase, mut narrow_phase) = (
        IslandManager::new(),
        BroadPhaseBvh::new(),
        NarrowPhase::new(),
    );
    let (mut colliders, mut soft_bodies, mut ccd) =
        (ColliderSet::new(), SoftBodySet::new(), CCDSolver::new());
    let mut delta_t = vec![0.0; scene.model.channels()];
    for k in 1..=STEPS {
        delta_t.fill(RATE * k as f64 * params.dt);
        creak
            .before_step(
                &delta_t,
                &bodies,
                &mut impulse_joints,
                &mut multibody_joints,
            )
            .unwrap();
        physics.step(
            Vector::ZERO,
            &params,
            &mut islands,
            &mut broad_phase,
            &mut narrow_phase,
            &mut bodies,
            &mut colliders,
            &mut impulse_joints,
            &mut multibody_joints,
            &mut soft_bodies,
            &mut ccd,
            &(),
            &(),
        );
        creak.after_step(&params, &bodies, &impulse_joints).unwrap();
    }
    let mine = creak.joints().events();
    let world = with_world();
    let (a, b) = (
        mine.first().expect("no slip"),
        world.first().expect("no slip"),
    );
    eprintln!(
        "first slip: own loop t {} step {:e}, CreakWorld t {} step {:e}",
        a.breakaway_time, a.step, b.breakaway_time, b.step
    );
    assert_eq!(a.joint, joint.index());
    assert_eq!(a.breakaway_time, b.breakaway_time);
    assert_eq!(a.step, b.step);
    assert_eq!(mine.len(), world.len());
    // dT at the first slip: 2 K (xi1t_cr of the element) within a step of the ramp.
    let dt_at = RATE * a.breakaway_time;
    assert!((dt_at - 2.0).abs() < 0.02, "first slip at dT {dt_at} K");
}
