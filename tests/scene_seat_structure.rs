//! A ball seat lowered from URDF (tests/fixtures/ball_seat_strut.urdf) through
//! `scene_from_structure`: pressed by a warmed frame strut (normal load from the chain's
//! axial spring) and bent by a slowly growing through-section difference, it breaks away
//! at `mu_s N r`.

use std::f64::consts::PI;

use thermal_creak::scene::{scene_from_structure, CreakWorld, SolverSettings};

const E: f64 = 6.9e10;
const D: f64 = 0.02;
const ALPHA: f64 = 2.36e-5;

/// The fixture's scene (one frame strut, one ball seat) at step `dt`, 4 substeps.
fn fixture_world(dt: f64) -> CreakWorld {
    let s = thermal_creak::urdf::load_file("tests/fixtures/ball_seat_strut.urdf").unwrap();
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
    CreakWorld::new(&scene.model).unwrap()
}

#[test]
fn ball_seat_breaks_away_at_mu_n_r() {
    let dt = 2e-5;
    let mut w = fixture_world(dt);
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

#[test]
fn ball_seat_slips_when_its_normal_load_falls_below_the_moment() {
    // The same fixture bent by a held through-section difference g0 (the stuck seat and
    // the clamp carry M = E I alpha g0 / d, whatever the axial load), pressed by the strut
    // warmed 10 K; then the strut cools at 4 K/s, so the normal load E A alpha dT and the
    // seat's limit mu_s N r fall with it. The seat slips when mu_s N r reaches M: at
    // dT = 10 K x g0 / g_break(10 K), 8 K for g0 = 0.8 g_break.
    let dt = 2e-5;
    let mut w = fixture_world(dt);
    let warm0 = 10.0;
    let (a, i) = (PI * D * D / 4.0, PI * D.powi(4) / 64.0);
    let g_break = 0.2 * E * a * ALPHA * warm0 * 0.005 / (E * i * ALPHA / D);
    let g0 = 0.8 * g_break;
    w.set_frame_gradient(0, [0.0, g0]).unwrap();
    w.relax(&[warm0], 20_000, 1e-12).unwrap();
    let rate = 4.0; // K/s: the slip at about 0.5 s, 7 periods of the first mode
    let warm_slip = warm0 * g0 / g_break;
    let mut at_slip = None;
    let steps = ((1.5 * (warm0 - warm_slip) / rate) / dt) as u64;
    for k in 0..steps {
        let warm = warm0 - rate * (k + 1) as f64 * dt;
        w.step(&[warm]).unwrap();
        let (_, seat) = w.creak().seats().iter().next().unwrap();
        if seat.state().is_slipping() {
            at_slip = Some((warm, seat.normal_load().unwrap()));
            break;
        }
    }
    let (warm, normal) = at_slip.expect("no slip while the normal load fell");
    let n = E * a * ALPHA * warm;
    let err = warm / warm_slip - 1.0;
    eprintln!(
        "slipped at dT {warm:.4} K against {warm_slip:.4} K ({:+.4} %), N {normal:.2} N vs E A alpha dT {n:.2} N",
        100.0 * err
    );
    assert!(err.abs() < 5e-3, "{warm} vs {warm_slip}");
    assert!((normal / n - 1.0).abs() < 5e-3, "{normal} vs {n}");
}
