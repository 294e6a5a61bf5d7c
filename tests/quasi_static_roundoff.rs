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
