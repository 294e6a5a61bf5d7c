//! The multi-rate driver's quasi-static model of scenes whose bodies rotate (frame members
//! as segment chains, seats): six DOFs per rotating body. Checked against closed forms and
//! against `fe` statics.

use nalgebra::DVector;
use thermal_creak::driver::QuasiStatic;
use thermal_creak::fe::{self, StaticsOptions, ThermalLoad};
use thermal_creak::scene::{scene_from_structure, LoweredScene, SolverSettings};
use thermal_creak::structure::Structure;

fn lowered(path: &str) -> (Structure, LoweredScene) {
    let s = thermal_creak::urdf::load_file(path).unwrap();
    let scene = scene_from_structure(&s, SolverSettings::default()).unwrap();
    (s, scene)
}

/// Inputs of a uniform change `dt` on every channel and through-section differences
/// `gradients` (per frame, section axes).
fn inputs(scene: &LoweredScene, dt: f64, gradients: &[[f64; 2]]) -> Vec<f64> {
    let mut x = vec![dt; scene.model.channels()];
    x.extend(gradients.iter().flatten());
    x
}

#[test]
fn cantilever_tip_rotates_by_alpha_dt_l_over_d_under_a_through_section_difference() {
    let (s, scene) = lowered("urdf/strut_cantilever.urdf");
    let qs = QuasiStatic::new(&scene.model).unwrap();
    let tip = s.node_by_name("tip").unwrap().0;
    let (alpha, l, d) = (2.36e-5, 1.0, 0.02);
    for g in [[0.0, 10.0], [-4.0, 0.0], [3.0, -6.0]] {
        let u: DVector<f64> = qs.solve(&inputs(&scene, 0.0, &[g]), &[]);
        let r = qs.node_rotation(&u, tip).unwrap();
        let got = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let expect = alpha * (g[0] * g[0] + g[1] * g[1]).sqrt() * l / d;
        let err = (got / expect - 1.0).abs();
        println!(
            "gradient {g:?}: tip rotation {got:.6e} rad, closed form {expect:.6e}, error {err:.2e}"
        );
        assert!(err < 5e-3, "{got} vs {expect}");
        // Free: no axial rotation, the rotation is about the section axes only.
        assert!(r[0].abs() < 1e-9 * got);
    }
}

/// `urdf/ipex_seats.urdf` (frame longerons, ball seats at the first-bay longeron ends,
/// cables) under uniform temperature changes: each seat's moment and normal load against
/// `fe` statics.
#[test]
fn ipex_seats_moments_and_normal_loads_match_fe_statics() {
    let (s, scene) = lowered("urdf/ipex_seats.urdf");
    let mut qs = QuasiStatic::new(&scene.model).unwrap();
    assert!(qs.seat_count() == 8 && qs.slip_count() == 24);
    let mut worst = (0.0_f64, 0.0_f64);
    for dt in [-55.0, -20.0, 15.0] {
        let x = inputs(&scene, dt, &vec![[0.0; 2]; scene.model.frames().len()]);
        let slips = vec![0.0; qs.slip_count()];
        qs.settle_cables(&x, &slips).unwrap();
        let loads = qs.seat_loads(&x, &slips);
        let r = fe::statics(
            &s,
            &ThermalLoad::uniform(&s, dt),
            &StaticsOptions::default(),
        )
        .unwrap();
        for (seat, (m, n)) in scene.model.seats().iter().zip(&loads) {
            let j = &r.joints[seat.id];
            let fm = j.moment.unwrap().norm();
            let fnl = j.normal_load.unwrap();
            let qm = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
            let (em, en) = ((qm - fm).abs() / fm, (n - fnl).abs() / fnl.abs());
            println!("dT {dt:>6}: seat {} |M| {qm:.6e} fe {fm:.6e} ({em:.1e}); N {n:.6e} fe {fnl:.6e} ({en:.1e})", s.friction_joints()[seat.id].name);
            worst = (worst.0.max(em), worst.1.max(en));
        }
    }
    println!(
        "worst relative differences: moment {:.2e}, normal load {:.2e}",
        worst.0, worst.1
    );
    // Measured: moments 4.4-5.8 % above fe's (4 rigid segments per longeron against exact
    // frame elements), normal loads within 5.7e-7.
    assert!(worst.0 < 0.08 && worst.1 < 1e-5, "{worst:?}");
}

/// The same seats in the rapier scene (at the runs' dt, 1e-5 s) placed in the quasi-static
/// state and stepped (seats stuck, mu_s 0.2 far above the demand): the placement is an
/// equilibrium of the scene (the kinetic energy stays tiny beside the stored energy) and
/// the seats' mean moments and normal loads are the quasi-static model's.
#[test]
fn ipex_seats_placed_in_the_quasi_static_state_stays_there() {
    use thermal_creak::scene::CreakWorld;
    let s = thermal_creak::urdf::load_file("urdf/ipex_seats.urdf").unwrap();
    let solver = SolverSettings {
        dt: 1e-5,
        ..SolverSettings::default()
    };
    let scene = scene_from_structure(&s, solver).unwrap();
    let mut qs = QuasiStatic::new(&scene.model).unwrap();
    let dt = -20.0;
    let x = inputs(&scene, dt, &vec![[0.0; 2]; scene.model.frames().len()]);
    let slips = vec![0.0; qs.slip_count()];
    qs.settle_cables(&x, &slips).unwrap();
    let loads = qs.seat_loads(&x, &slips);
    let mut w = CreakWorld::new(&scene.model).unwrap();
    qs.place_static(&mut w, 0.0, &x, &slips).unwrap();
    let channels = &x[..scene.model.channels()];
    let stored = w.energy().stored;
    let steps = 2000;
    let mut peak: f64 = 0.0;
    let ns = loads.len();
    let mut mean = vec![([0.0; 3], 0.0); ns];
    for _ in 0..steps {
        w.step(channels).unwrap();
        peak = peak.max(w.energy().kinetic);
        for (m, (_, seat)) in mean.iter_mut().zip(w.creak().seats().iter()) {
            assert!(!seat.state().is_slipping());
            let rm = seat.moment();
            for (a, r) in m.0.iter_mut().zip(rm) {
                *a += r / steps as f64;
            }
            m.1 += seat.normal_load().unwrap() / steps as f64;
        }
    }
    println!(
        "stored {stored:.6e} J, peak kinetic over {steps} steps {peak:.3e} J ({:.2e} of stored)",
        peak / stored
    );
    let mut worst = (0.0_f64, 0.0_f64);
    for ((rm, rn), (m, n)) in mean.iter().zip(&loads) {
        let rmag = (rm[0] * rm[0] + rm[1] * rm[1] + rm[2] * rm[2]).sqrt();
        let qm = (m[0] * m[0] + m[1] * m[1] + m[2] * m[2]).sqrt();
        let (em, en) = ((qm - rmag).abs() / rmag, (n - rn).abs() / rn.abs());
        println!("|M| {qm:.6e} rapier mean {rmag:.6e} ({em:.1e}); N {n:.6e} rapier mean {rn:.6e} ({en:.1e})");
        worst = (worst.0.max(em), worst.1.max(en));
    }
    println!(
        "worst relative differences: moment {:.2e}, normal load {:.2e}",
        worst.0, worst.1
    );
    // Measured: peak kinetic energy 2.2e-8 of the stored energy; the scene's mean moments
    // 3.6-3.9 % below the linear model's (its chains are geometrically nonlinear: the
    // longerons' ~1960 N compression is 6 % of their Euler load), normal loads 0.3-0.45 %.
    assert!(peak < 1e-7 * stored, "{peak}");
    assert!(worst.0 < 0.06 && worst.1 < 1e-2, "{worst:?}");
}

/// The six-DOF model's linear dynamics (mass blocks with rotary inertia): the cantilever's
/// lowest bending frequencies against Euler-Bernoulli (`beta_n L` = 1.8751, 4.6941, 7.8548;
/// both bending planes).
#[test]
fn cantilever_frequencies_of_the_six_dof_model_match_euler_bernoulli() {
    let (_, scene) = lowered("urdf/strut_cantilever.urdf");
    let qs = QuasiStatic::new(&scene.model).unwrap();
    let f = qs.lowest_frequencies(6).unwrap();
    let (e, rho, d, l): (f64, f64, f64, f64) = (6.9e10, 2700.0, 0.02, 1.0);
    let (a, i) = (
        std::f64::consts::PI * d * d / 4.0,
        std::f64::consts::PI * d.powi(4) / 64.0,
    );
    for (k, bl) in [1.8751_f64, 4.6941, 7.8548].iter().enumerate() {
        let closed = bl * bl * (e * i / (rho * a)).sqrt() / (2.0 * std::f64::consts::PI * l * l);
        for g in [f[2 * k], f[2 * k + 1]] {
            let err = (g / closed - 1.0).abs();
            println!(
                "mode {}: {g:.4} Hz, Euler-Bernoulli {closed:.4} Hz ({err:.2e})",
                k + 1
            );
            // Measured: 3.4e-5, 1.8e-4, 4.0e-4 (the chain's 16 segments).
            assert!(err < 1e-3, "{g} vs {closed}");
        }
    }
}
