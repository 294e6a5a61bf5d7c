//! A ball seat lowered from URDF (tests/fixtures/ball_seat_strut.urdf) through
//! `scene_from_structure`: pressed by a warmed frame strut (normal load from the chain's
//! axial spring) and bent by a slowly growing through-section difference, it breaks away
//! at `mu_s N r`.

use std::f64::consts::PI;

use thermal_creak::scene::{scene_from_structure, CreakWorld, SolverSettings};

const E: f64 = 6.9e10;
const D: f64 = 0.02;
const ALPHA: f64 = 2.36e-5;

#[test]
fn ball_seat_breaks_away_at_mu_n_r() {
    let s = thermal_creak::urdf::load_file("tests/fixtures/ball_seat_strut.urdf").unwrap();
    let dt = 2e-5;
    let solver = SolverSettings {
        dt,
        substeps: 4,
        ..SolverSettings::default()
    };
    let scene = scene_from_structure(&s, solver).unwrap();
    assert_eq!(
        (scene.model.frames().len(), scene.model.seats().len()),
        (1, 1)
    );
    let mut w = CreakWorld::new(&scene.model).unwrap();
    let warm = 10.0;
    w.relax(&[warm], 20_000, 1e-12).unwrap();
    let (a, i) = (PI * D * D / 4.0, PI * D.powi(4) / 64.0);
    let n = E * a * ALPHA * warm;
    let ms = 0.2 * n * 0.005;
    // Stuck, the seat and the clamp hold M = E I alpha g / d.
    let g_break = ms / (E * i * ALPHA / D);
    let rate = 4.0; // K/s: the breakaway at about 2 s, 30 periods of the first mode
    let mut g = 0.0;
    let mut at_break = None;
    let steps = ((1.5 * g_break / rate) / dt) as u64;
    for k in 0..steps {
        let t = (k + 1) as f64 * dt;
        g = rate * t;
        w.set_frame_gradient(0, [0.0, g]).unwrap();
        w.step(&[warm]).unwrap();
        let (_, seat) = w.creak().seats().iter().next().unwrap();
        if at_break.is_none() && seat.state().is_slipping() {
            let normal = seat.normal_load().unwrap();
            at_break = Some((g, normal));
            break;
        }
    }
    let (g_b, normal) = at_break.unwrap_or_else(|| panic!("no breakaway up to g = {g} K"));
    let n_err = normal / n - 1.0;
    let err = g_b / g_break - 1.0;
    eprintln!(
        "N {normal:.2} N vs E A alpha dT {n:.2} N ({:+.4} %); breakaway at g {g_b:.4} K vs mu_s N r d / (E I alpha) {g_break:.4} K ({:+.4} %)",
        100.0 * n_err,
        100.0 * err
    );
    assert!(n_err.abs() < 5e-3, "{normal} vs {n}");
    assert!(err.abs() < 5e-3, "{g_b} vs {g_break}");
}
