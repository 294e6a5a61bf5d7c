//! The carried ringing of the multi-rate driver (`driver::Ringing`) on the shipped
//! structures: against the stuck rapier scene itself, and its modes against `fe::modes`.

use std::path::PathBuf;

use nalgebra::DVector;
use thermal_creak::driver::{scene_for_load, QuasiStatic, Ringing};
use thermal_creak::scenario::{LoadFile, TemperatureField};
use thermal_creak::scene::{
    scene_from_structure_damped, CreakWorld, JointRow, LoweredScene, SolverSettings,
};

fn shipped(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// Channel temperature changes of `scene` at `t`.
fn channels(scene: &LoweredScene, field: &TemperatureField, t: f64) -> Vec<f64> {
    let (mut tm, mut tc, mut out) = (Vec::new(), Vec::new(), Vec::new());
    field.member_temperatures(t, &mut tm);
    field.cable_temperatures(t, &mut tc);
    scene.channel_values(field.reference(), &tm, &tc, &mut out);
    out
}

/// The stuck anchors' slips of `world`.
fn slips(world: &CreakWorld) -> Vec<f64> {
    world
        .joints()
        .iter()
        .map(|(_, j)| match j.row() {
            JointRow::Anchor { slip } => slip,
            _ => j.slip(),
        })
        .collect()
}

/// The carried ringing against the rapier scene itself: MODE placed stuck in its
/// quasi-static state plus a velocity kick that rings every mode, then stepped; the
/// quasi-static force plus the modal prediction must follow rapier's holding force far
/// better than the quasi-static force alone.
#[test]
fn carried_ringing_follows_the_stuck_rapier_scene() {
    let s = thermal_creak::urdf::load_file(shipped("urdf/mode.urdf")).unwrap();
    let l = LoadFile::from_file(&shipped("scenarios/mode_heating_fast.toml")).unwrap();
    let scene = scene_for_load(&s, &l).unwrap();
    let solver = *scene.model.solver();
    let field = TemperatureField::new(&s, &l, Some(1.5)).unwrap();
    let mut world = CreakWorld::new(&scene.model).unwrap();
    let qs = QuasiStatic::new(&scene.model).unwrap();
    let limits = scene.model.static_limits();
    let n = qs.ndof();
    let kick = DVector::from_fn(n, |i, _| 1e-2 * ((i as f64) * 0.7).sin());
    let h = solver.dt / solver.substeps as f64;
    let t0 = 0.2; // the first slip is at 0.52 s
    let ring = Ringing::new(&qs, &DVector::zeros(n), &kick, t0, h, &limits, 1e-9);
    assert!(ring.len() > 10, "{} modes", ring.len());
    // Placed as the multi-rate driver places a window: the quasi-static state moving at
    // the thermal load's rate, plus the ringing, projected onto the anchors.
    let slips = slips(&world);
    let ahead = qs.placement(&channels(&scene, &field, t0 + solver.dt), &slips);
    let now = channels(&scene, &field, t0);
    let (mut u, mut forces) = qs.placement_and_forces(&now, &slips);
    let mut v = (ahead - &u) / solver.dt;
    let (ru, rv) = ring.state(t0, n);
    u += ru;
    qs.project(&mut u, &slips);
    v += rv;
    ring.add_forces(t0, &mut forces);
    let (du, dv) = (qs.node_displacements(&u), qs.node_displacements(&v));
    world
        .place_quasi_static(t0, &now, &du, &dv, &forces)
        .unwrap();
    let (mut err_ring, mut err_qs, mut amplitude) = (0.0f64, 0.0f64, 0.0f64);
    let mut f = Vec::new();
    for k in 1..=3000 {
        let t = t0 + k as f64 * solver.dt;
        let delta_t = channels(&scene, &field, t);
        world.step(&delta_t).unwrap();
        let rapier = world.joints().iter().next().unwrap().1.force();
        let u = qs.solve(&delta_t, &slips);
        qs.joint_forces(&u, &slips, &mut f);
        let quasi = f[0];
        ring.add_forces(t, &mut f);
        if k > 20 {
            err_ring = err_ring.max((f[0] - rapier).abs());
            err_qs = err_qs.max((quasi - rapier).abs());
            amplitude = amplitude.max((f[0] - quasi).abs());
        }
    }
    eprintln!(
        "ringing amplitude {amplitude:.3} N; max error: with the modes {err_ring:.2e} N, quasi-static alone {err_qs:.3} N"
    );
    assert!(amplitude > 0.5, "ringing amplitude {amplitude} N");
    assert!(
        err_ring < 0.05 * err_qs,
        "ringing model error {err_ring} N, quasi-static alone {err_qs} N"
    );
}

/// The carried modes' frequencies against `fe::modes` (lumped masses, joints stuck and
/// merged: an independent assembly) on the soft petal (0.1 Hz beside a 1.4e7 N/m latch)
/// and on MODE. The penalty anchors of the statics (1e6 of the stiffest member) put the
/// petal's first mode 0.54 % low through the eigen-decomposition's `eps ||K||`
/// round-off; the dynamics use 1e4.
#[test]
fn carried_mode_frequencies_match_fe_modes() {
    for file in ["urdf/petal.urdf", "urdf/mode.urdf"] {
        let s = thermal_creak::urdf::load_file(shipped(file)).unwrap();
        let scene = scene_from_structure_damped(&s, SolverSettings::default(), 0.0).unwrap();
        let qs = QuasiStatic::new(&scene.model).unwrap();
        let n = qs.ndof();
        let kick = DVector::from_fn(n, |i, _| 1e-2 * ((i as f64) * 0.7).sin());
        let limits = scene.model.static_limits();
        // A tiny substep: the backward-Euler mapping leaves the frequencies as they are.
        let ring = Ringing::new(&qs, &DVector::zeros(n), &kick, 0.0, 1e-9, &limits, 0.0);
        let mut f = ring.frequencies_hz();
        f.sort_by(f64::total_cmp);
        let fe = thermal_creak::fe::modes(
            &s,
            &thermal_creak::fe::ModeOptions {
                count: 6,
                mass_model: thermal_creak::fe::MassModel::Lumped,
                ..Default::default()
            },
        )
        .unwrap();
        for (a, m) in f.iter().zip(&fe.modes) {
            let rel = a / m.frequency_hz - 1.0;
            assert!(
                rel.abs() < 2e-4,
                "{file}: carried {a} Hz vs fe {} Hz",
                m.frequency_hz
            );
        }
    }
}
