//! `SceneModel::insert_into` / `LoweredScene::insert_into`: a structure lowered into
//! rapier sets the user owns and stepped by the user's own loop gives the same first
//! slip as `CreakWorld` on the same scene.

mod user_loop_support;

use rapier3d_f64::prelude::{
    ImpulseJointSet, IntegrationParameters, MultibodyJointSet, RigidBodySet,
};
use thermal_creak::scene::{
    scene_from_structure, CreakPipeline, CreakWorld, EventSource, NamedHandles, SlipEvent,
    SolverSettings,
};
use user_loop_support::UserLoop;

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
    let Inserted {
        s,
        scene,
        mut bodies,
        mut impulse_joints,
        mut multibody_joints,
        mut creak,
        names,
    } = inserted("urdf/creak_element.urdf");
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
    let mut user = UserLoop::new(params);
    let mut delta_t = vec![0.0; scene.model.channels()];
    let mut drained = Vec::new();
    for k in 1..=STEPS {
        delta_t.fill(RATE * k as f64 * user.params.dt);
        user.step(
            &mut creak,
            &delta_t,
            &mut bodies,
            &mut impulse_joints,
            &mut multibody_joints,
        );
        drained.extend(creak.drain_events());
    }
    let mine = creak.joints().events();
    // Drained as they complete, with the joint's handle and name; each event once.
    assert_eq!(drained.len(), mine.len());
    for (d, e) in drained.iter().zip(&mine) {
        assert_eq!(d.source, EventSource::Joint(joint));
        assert_eq!(names.name_of(d.source), Some("element"));
        assert_eq!(&d.event, e);
    }
    assert!(creak.drain_events().is_empty());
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

/// A structure lowered into fresh sets the caller owns.
struct Inserted {
    s: thermal_creak::structure::Structure,
    scene: thermal_creak::scene::LoweredScene,
    bodies: RigidBodySet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    creak: CreakPipeline,
    names: NamedHandles,
}

/// `file` (relative to the crate) lowered into fresh sets with default solver settings.
fn inserted(file: &str) -> Inserted {
    let s =
        thermal_creak::urdf::load_file(format!("{}/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap();
    let scene = scene_from_structure(&s, SolverSettings::default()).unwrap();
    let (mut bodies, mut impulse_joints, mut multibody_joints, mut creak) = (
        RigidBodySet::new(),
        ImpulseJointSet::new(),
        MultibodyJointSet::new(),
        CreakPipeline::new(),
    );
    let names = scene
        .insert_into(
            &s,
            &mut bodies,
            &mut impulse_joints,
            &mut multibody_joints,
            &mut creak,
        )
        .unwrap();
    Inserted {
        s,
        scene,
        bodies,
        impulse_joints,
        multibody_joints,
        creak,
        names,
    }
}

#[test]
fn restraints_suspensions_and_seats_are_named_by_the_structure() {
    // The creak element's pin is fixed in y and z only: a ground lock (restraint).
    let names = inserted("urdf/creak_element.urdf").names;
    assert_eq!(names.restraints.keys().collect::<Vec<_>>(), ["pin"]);
    assert!(names.suspensions.is_empty() && names.seats.is_empty());
    // MODE hangs from eight suspension springs at its end frames' corners.
    let Inserted { creak, names, .. } = inserted("urdf/mode.urdf");
    let hung: Vec<&str> = names.suspensions.keys().map(String::as_str).collect();
    assert_eq!(
        hung,
        ["f0_c0", "f0_c1", "f0_c2", "f0_c3", "f4_c0", "f4_c1", "f4_c2", "f4_c3"]
    );
    for springs in names.suspensions.values() {
        for h in springs {
            assert!(creak.members().get(*h).is_some());
        }
        assert!(springs[0] != springs[1] && springs[1] != springs[2]);
    }
    // A ball seat is a seat, not an axial joint, and is named by its structure joint.
    let Inserted { creak, names, .. } = inserted("tests/fixtures/ball_seat_strut.urdf");
    assert_eq!(names.seats.len(), 1);
    assert!(names.joints.is_empty());
    let (name, &seat) = names.seats.iter().next().unwrap();
    assert!(creak.seats().get(seat).is_some());
    assert_eq!(names.name_of(EventSource::Seat(seat)), Some(name.as_str()));
}
