//! The quasi-static model's holding forces are free of round-off noise: they are an affine
//! function of the temperatures and slips, however stiff the anchors. On MODE a joint's
//! force is the small difference `k (rel - slip)` of far larger terms (a penalty anchor
//! 1e6 times the stiffest member; 7e-5 m of slip per event). An explicit inverse of the
//! stiffness left second-difference noise of 1.4e-4 N here, and +-0.04 N (2e-4 Fs) along a
//! run after one slip: enough to move a breakaway predicted from it by 10 ms at MODE's
//! 4 N/s, and to start windows in which nothing slips.

use thermal_creak::driver::QuasiStatic;
use thermal_creak::scene::{scene_from_structure, SolverSettings};

#[test]
fn holding_force_after_a_slip_is_affine_in_the_temperature() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/mode.urdf");
    let s = thermal_creak::urdf::load_file(path).unwrap();
    let scene = scene_from_structure(&s, SolverSettings::default()).unwrap();
    let qs = QuasiStatic::new(&scene.model).unwrap();
    let nc = scene.model.channels();
    let force = |dt_k: f64, slip: f64| {
        let channels = vec![dt_k; nc];
        let slips = vec![slip; scene.model.joints().len()];
        let mut f = Vec::new();
        qs.joint_forces(&qs.solve(&channels, &slips), &slips, &mut f);
        f[0]
    };
    for slip in [0.0, -7.4358e-5, -1.1e-3] {
        // 1000 temperatures 1 mK apart around MODE's breakaways (10-60 K): the second
        // difference of an affine function is zero, so what is left is round-off.
        let f: Vec<f64> = (0..1000)
            .map(|k| force(10.0 + 1e-3 * k as f64, slip))
            .collect();
        let noise = f
            .windows(3)
            .map(|w| (w[0] - 2.0 * w[1] + w[2]).abs())
            .fold(0.0, f64::max);
        let rate = (f[999] - f[0]) / 0.999;
        eprintln!("slip {slip:e} m: {rate:.4} N/K, second-difference noise {noise:.2e} N");
        assert!(rate.abs() > 1.0, "{rate} N/K");
        assert!(
            noise < 1e-5,
            "slip {slip} m: round-off noise {noise} N in the holding force"
        );
    }
}

/// The breakaway scan's holding forces (influence coefficients of the taut set) agree
/// with the forces of the solved state, with many live joints, scattered slips and some
/// cables slack: within 1e-6 Fs (the solve's own round-off: its second-difference noise
/// over 1 mK steps is 2e-7 N on MODE and 1.5e-3 N on IPEX with every longeron end live,
/// the coefficients' 1e-12 N; measured differences 4.6e-7 N and 6.7e-4 N, 2.3e-9 and
/// 2.7e-7 of Fs).
#[test]
fn influence_coefficients_match_the_solved_state_with_many_joints() {
    let mut slack_any = false;
    for name in ["mode_all_joints", "ipex_all_joints"] {
        let path = format!("{}/urdf/{name}.urdf", env!("CARGO_MANIFEST_DIR"));
        let s = thermal_creak::urdf::load_file(&path).unwrap();
        let scene = scene_from_structure(&s, SolverSettings::default()).unwrap();
        let mut qs = QuasiStatic::new(&scene.model).unwrap();
        let nc = scene.model.channels();
        let nj = scene.model.joints().len();
        let fs = scene.model.static_limits();
        let mut worst: f64 = 0.0;
        let mut slack_seen = false;
        for case in 0..6 {
            // Channel changes of -60..+60 K varying member by member, slips of +-0.1 mm.
            let x = case as f64;
            let channels: Vec<f64> = (0..nc)
                .map(|c| 60.0 * ((0.37 * c as f64 + 1.3 * x).sin()))
                .collect();
            let slips: Vec<f64> = (0..nj)
                .map(|j| 1e-4 * (0.71 * j as f64 + x).cos())
                .collect();
            qs.settle_cables(&channels, &slips).unwrap();
            slack_seen |= qs.taut_set().iter().any(|t| !t);
            let (mut solved, mut scanned) = (Vec::new(), Vec::new());
            qs.joint_forces(&qs.solve(&channels, &slips), &slips, &mut solved);
            qs.holding_forces(&channels, &slips, &mut scanned);
            for ((a, b), f) in solved.iter().zip(&scanned).zip(&fs) {
                worst = worst.max((a - b).abs() / f);
            }
        }
        eprintln!("{name}: influence vs solve {worst:.2e} Fs, slack cables seen: {slack_seen}");
        assert!(worst < 1e-6, "{name}: {worst} Fs");
        slack_any |= slack_seen;
    }
    assert!(slack_any, "the cases should slacken some cables");
}

#[test]
fn scanned_holding_force_after_a_slip_is_affine_in_the_temperature() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/mode.urdf");
    let s = thermal_creak::urdf::load_file(path).unwrap();
    let scene = scene_from_structure(&s, SolverSettings::default()).unwrap();
    let qs = QuasiStatic::new(&scene.model).unwrap();
    let nc = scene.model.channels();
    for slip in [0.0, -7.4358e-5, -1.1e-3] {
        let f: Vec<f64> = (0..1000)
            .map(|k| {
                let mut out = Vec::new();
                qs.holding_forces(&vec![10.0 + 1e-3 * k as f64; nc], &[slip], &mut out);
                out[0]
            })
            .collect();
        let noise = f
            .windows(3)
            .map(|w| (w[0] - 2.0 * w[1] + w[2]).abs())
            .fold(0.0, f64::max);
        // Measured 1.7e-13 N (the solve: 2e-7 N).
        eprintln!("slip {slip:e} m: second-difference noise {noise:.2e} N");
        assert!(noise < 1e-9, "slip {slip} m: noise {noise} N");
    }
}
