//! Thermal creak in two ways:
//!
//! 1. as a plugin in your own rapier loop: you own the bodies, joints and
//!    `PhysicsPipeline`; a `CreakPipeline` is called before and after `step`;
//! 2. with `CreakWorld`, which owns everything and is built from a `SceneModel`.
//!
//! Both run the same creak element (pin and slider on 1e6 N/m springs to ground, 1 kg
//! each, Fs = 100 N, Fk = 80 N) under the same thermal ramp and print the same slips.
//!
//! `cargo run --release --example scene_plugin`

use rapier3d_f64::prelude::*;
use thermal_creak::friction::Coulomb;
use thermal_creak::scene::{
    CreakJointBuilder, CreakPipeline, CreakWorld, FrictionJointModel, Lateral, SceneMember,
    SceneModel, SolverSettings, ThermalMemberBuilder,
};

const DT: f64 = 1e-5;
const STEPS: u64 = 300_000;
/// Free thermal displacement of the pin's load path (m) at time t: 1e-4 m/s.
fn x1t(t: f64) -> f64 {
    1e-4 * t
}

fn own_loop() -> Result<(), Box<dyn std::error::Error>> {
    let mut bodies = RigidBodySet::new();
    let mut colliders = ColliderSet::new();
    let mut impulse_joints = ImpulseJointSet::new();
    let mut multibody_joints = MultibodyJointSet::new();
    let mut soft_bodies = SoftBodySet::new();
    let mut islands = IslandManager::new();
    let mut broad_phase = BroadPhaseBvh::new();
    let mut narrow_phase = NarrowPhase::new();
    let mut ccd = CCDSolver::new();
    let mut physics = PhysicsPipeline::new();
    let params = IntegrationParameters {
        dt: DT,
        num_solver_iterations: 4,
        num_internal_pgs_iterations: 4, // >= 4: friction rows must hold
        ..IntegrationParameters::default()
    };

    // Your bodies: point masses with locked rotations, sleeping off.
    let node = |x: f64, z: f64| {
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(x, 0.0, z))
            .additional_mass_properties(MassProperties::new(Vector::ZERO, 1.0, Vector::splat(1e-4)))
            .lock_rotations()
            .can_sleep(false)
            .build()
    };
    let g1 = bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(-1.0, 0.0, 0.0)));
    let g2 = bodies.insert(RigidBodyBuilder::fixed().translation(Vector::new(-1.0, 0.0, 0.01)));
    let pin = bodies.insert(node(0.0, 0.0));
    let slider = bodies.insert(node(0.0, 0.01));

    // The creak plugin: two thermal struts (channel 0 drives the pin's, channel 1 the
    // slider's) and the friction joint.
    let mut creak = CreakPipeline::new();
    let strut = |a, b, channel| ThermalMemberBuilder::new(a, b, 1e6).thermal(1.0, channel);
    creak.insert_member(strut(g1, pin, 0), &bodies, &mut impulse_joints)?;
    creak.insert_member(strut(g2, slider, 1), &bodies, &mut impulse_joints)?;
    let law = Coulomb::new(100.0, 80.0)?;
    let joint =
        CreakJointBuilder::new(pin, slider, [1.0, 0.0, 0.0], Box::new(law)).lateral(Lateral::Free);
    creak.insert_joint(joint, &bodies, &mut impulse_joints)?;

    for k in 1..=STEPS {
        let temps = [x1t(k as f64 * DT), 0.0];
        creak.before_step(&temps, &bodies, &mut impulse_joints, &mut multibody_joints)?;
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
        creak.after_step(&params, &bodies, &impulse_joints)?;
    }
    println!("own rapier loop + CreakPipeline:");
    for e in creak.joints().events() {
        println!(
            "  slip {:?} at t = {:.5} s: step {:.4e} m, force {:.2} -> {:.2} N, released {:.3e} J",
            e.direction, e.breakaway_time, e.step, e.force_before, e.force_after, e.energy_released
        );
    }
    let en = creak.energy();
    println!(
        "  energy: thermal work {:.4e} J, residual {:.2e} J",
        en.thermal_work,
        en.residual()
    );
    Ok(())
}

fn with_world() -> Result<(), Box<dyn std::error::Error>> {
    let mut b = SceneModel::builder();
    let g1 = b.add_fixed_node([-1.0, 0.0, 0.0]);
    let g2 = b.add_fixed_node([-1.0, 0.0, 0.01]);
    let pin = b.add_node([0.0, 0.0, 0.0], 1.0);
    let slider = b.add_node([0.0, 0.0, 0.01], 1.0);
    b.add_member(SceneMember::strut(g1, pin, 1e6).thermal(1.0, 0));
    b.add_member(SceneMember::strut(g2, slider, 1e6).thermal(1.0, 1));
    let law = Coulomb::new(100.0, 80.0)?;
    b.add_friction_joint(
        FrictionJointModel::new(pin, slider, [1.0, 0.0, 0.0], Box::new(law)).lateral(Lateral::Free),
    );
    let model = b
        .solver(SolverSettings {
            dt: DT,
            ..SolverSettings::default()
        })
        .build()?;
    let mut world = CreakWorld::new(&model)?;
    // A temperature source closure: fills the channels for time t.
    world.run(STEPS, |t, out| {
        out[0] = x1t(t);
        out[1] = 0.0;
    })?;
    println!("CreakWorld:");
    for e in world.events() {
        println!(
            "  slip {:?} at t = {:.5} s: step {:.4e} m, force {:.2} -> {:.2} N, released {:.3e} J",
            e.direction, e.breakaway_time, e.step, e.force_before, e.force_after, e.energy_released
        );
    }
    let en = world.energy();
    println!(
        "  energy: thermal work {:.4e} J, residual {:.2e} J",
        en.thermal_work,
        en.residual()
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    own_loop()?;
    with_world()
}
