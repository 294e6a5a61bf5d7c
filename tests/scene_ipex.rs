//! The IPEX scene (urdf/ipex.urdf) held at a uniform temperature change reproduces the
//! linear statics of `fe` (an independent assembly: merged stuck joints, skyline solve).

use thermal_creak::driver::QuasiStatic;
use thermal_creak::fe::{statics, StaticsOptions, ThermalLoad};
use thermal_creak::scene::{scene_from_structure, CreakWorld, SolverSettings};

#[test]
fn ipex_scene_settles_on_the_linear_statics_member_forces() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/ipex.urdf");
    let s = thermal_creak::urdf::load_file(path).unwrap();
    let dt_k = -10.0;
    let fe = statics(
        &s,
        &ThermalLoad::uniform(&s, dt_k),
        &StaticsOptions::default(),
    )
    .unwrap();
    let scene = scene_from_structure(
        &s,
        SolverSettings {
            dt: 1e-5,
            ..SolverSettings::default()
        },
    )
    .unwrap();
    let channels = vec![dt_k; scene.model.channels()];
    let qs = QuasiStatic::new(&scene.model).unwrap();
    let slips: Vec<f64> = s
        .friction_joints()
        .iter()
        .map(|j| j.initial_offset)
        .collect();
    let u = qs.placement(&channels, &slips);
    let mut world = CreakWorld::new(&scene.model).unwrap();
    let mut forces = Vec::new();
    qs.joint_forces(&qs.solve(&channels, &slips), &slips, &mut forces);
    let zero = vec![[0.0; 3]; scene.model.nodes().len()];
    world
        .place_quasi_static(0.0, &channels, &qs.node_displacements(&u), &zero, &forces)
        .unwrap();
    // Hold the temperature for 2000 steps (20 ms): the rapier solution must stay there.
    for _ in 0..2000 {
        world.step(&channels).unwrap();
    }
    let fmax = fe.members.iter().map(|m| m.force.abs()).fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    let mut compared = 0;
    for (i, m) in fe.members.iter().enumerate() {
        let Some(k) = scene.member_scene_index[i] else {
            continue;
        };
        let f = world.member_force(k).unwrap();
        worst = worst.max((f - m.force).abs() / fmax);
        compared += 1;
    }
    assert!(compared > 60, "{compared} members compared");
    assert!(
        worst < 0.01,
        "largest member-force error {worst:.3e} of the largest force {fmax:.1} N"
    );
    assert!(world.events().is_empty(), "the joint must stay stuck");
    println!("IPEX scene vs fe statics at dT = {dt_k} K: worst member-force error {worst:.3e} of {fmax:.1} N");
}
