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
    let (u, forces) = qs.placement_and_forces(&channels, &slips);
    let mut world = CreakWorld::new(&scene.model).unwrap();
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

/// Frequency of a sampled signal from its zero crossings (linear interpolation).
fn zero_crossing_frequency(t: &[f64], x: &[f64]) -> f64 {
    let mut crossings = Vec::new();
    for k in 1..x.len() {
        if (x[k - 1] < 0.0) != (x[k] < 0.0) {
            let s = x[k - 1] / (x[k - 1] - x[k]);
            crossings.push(t[k - 1] + s * (t[k] - t[k - 1]));
        }
    }
    assert!(
        crossings.len() >= 5,
        "only {} zero crossings",
        crossings.len()
    );
    let n = crossings.len() - 1;
    n as f64 / (2.0 * (crossings[n] - crossings[0]))
}

#[test]
fn ipex_scene_rings_at_the_fe_natural_frequencies() {
    use thermal_creak::fe::{modes, MassModel, ModeOptions};
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/ipex.urdf");
    let s = thermal_creak::urdf::load_file(path).unwrap();
    let m = modes(
        &s,
        &ModeOptions {
            count: 6,
            mass_model: MassModel::Lumped,
            ..ModeOptions::default()
        },
    )
    .unwrap();
    let dt = 1e-5;
    let scene = scene_from_structure(
        &s,
        SolverSettings {
            dt,
            ..SolverSettings::default()
        },
    )
    .unwrap();
    let channels = vec![0.0; scene.model.channels()];
    let qs = QuasiStatic::new(&scene.model).unwrap();
    let slips: Vec<f64> = s
        .friction_joints()
        .iter()
        .map(|j| j.initial_offset)
        .collect();
    let (u0, forces) = qs.placement_and_forces(&channels, &slips);
    let u0 = qs.node_displacements(&u0);
    let zero = vec![[0.0; 3]; scene.model.nodes().len()];
    // The two lowest modes (the first bending pair of the lumped-mass model).
    for k in [0usize, 1] {
        let mode = &m.modes[k];
        let amp = 1e-6; // m at the largest node: small against the joint's margin to Fs
        let start: Vec<[f64; 3]> = u0
            .iter()
            .zip(&mode.shape)
            .map(|(u, p)| [u[0] + amp * p.x, u[1] + amp * p.y, u[2] + amp * p.z])
            .collect();
        let mut world = CreakWorld::new(&scene.model).unwrap();
        world
            .place_quasi_static(0.0, &channels, &start, &zero, &forces)
            .unwrap();
        // Modal coordinate: projection of the displacement change on the shape.
        let norm: f64 = mode.shape.iter().map(|p| p.norm_squared()).sum();
        let periods = 6.0;
        let steps = (periods / mode.frequency_hz / dt) as usize;
        let (mut t, mut q) = (Vec::new(), Vec::new());
        for _ in 0..steps {
            world.step(&channels).unwrap();
            let mut acc = 0.0;
            for (i, p) in mode.shape.iter().enumerate() {
                let d = world
                    .node_displacement(thermal_creak::scene::NodeId(i))
                    .unwrap();
                acc += (d[0] - u0[i][0]) * p.x + (d[1] - u0[i][1]) * p.y + (d[2] - u0[i][2]) * p.z;
            }
            t.push(world.time());
            q.push(acc / norm);
        }
        let f = zero_crossing_frequency(&t, &q);
        let err = (f - mode.frequency_hz) / mode.frequency_hz;
        println!(
            "IPEX mode {}: fe {:.3} Hz, rapier {:.3} Hz ({:+.3} %)",
            k + 1,
            mode.frequency_hz,
            f,
            100.0 * err
        );
        assert!(
            err.abs() < 0.02,
            "mode {}: {f} Hz vs {} Hz",
            k + 1,
            mode.frequency_hz
        );
        assert!(world.events().is_empty());
    }
}
