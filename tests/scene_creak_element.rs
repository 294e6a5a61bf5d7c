//! The spec's creak element (section 1) built as a rapier scene, against the closed forms
//! of section 3: first slip, slip steps, number of slips; static (stiff, light) and
//! dynamic (massive) variants; ramp and exponential loads; stuck creep; energy balance;
//! determinism.

use thermal_creak::friction::Coulomb;
use thermal_creak::scene::{
    AssemblyMode, CreakWorld, FrictionJointModel, Lateral, SceneMember, SceneModel, SolverSettings,
};

/// Characteristic scales: k1 = 1e6 N/m, Fs = 100 N, so x* = Fs / k1 = 1e-4 m.
const K1: f64 = 1e6;
const FS: f64 = 100.0;
const XS: f64 = FS / K1;
const FK: f64 = 0.8;

/// Pin (mass m1) on spring k1 to ground following x1t, slider (m2) on k2 = kappa k1 to
/// ground following x2t = alpha_r x1t, friction joint between them along x.
fn element(kappa: f64, m1: f64, m2: f64, alpha_r: f64, solver: SolverSettings) -> SceneModel {
    let mut b = SceneModel::builder();
    let g1 = b.add_fixed_node([-1.0, 0.0, 0.0]);
    let pin = b.add_node([0.0, 0.0, 0.0], m1);
    let g2 = b.add_fixed_node([-1.0, 0.0, 1e-2]);
    let slider = b.add_node([0.0, 0.0, 1e-2], m2);
    // Channel 0 carries x1t directly (1 m per unit "temperature").
    b.add_member(SceneMember::strut(g1, pin, K1).thermal(1.0, 0));
    b.add_member(SceneMember::strut(g2, slider, kappa * K1).thermal(alpha_r, 0));
    let law = Coulomb::from_ratio(FS, FK).unwrap();
    b.add_friction_joint(
        FrictionJointModel::new(pin, slider, [1.0, 0.0, 0.0], Box::new(law)).lateral(Lateral::Free),
    );
    b.solver(solver).build().unwrap()
}

fn dynamic_solver() -> SolverSettings {
    SolverSettings {
        dt: 1e-5,
        substeps: 4,
        pgs_iterations: 4,
        stabilization_iterations: 1,
        assembly: AssemblyMode::ImpulseOnly,
    }
}

fn static_solver() -> SolverSettings {
    SolverSettings {
        dt: 1e-4,
        substeps: 4,
        pgs_iterations: 4,
        stabilization_iterations: 1,
        assembly: AssemblyMode::MultibodyTree,
    }
}

/// Run `world` for `t_end` seconds with x1t(t) = `load(t)` (m); returns the pin's
/// thermal displacement xi1t at each breakaway and each slip step in units of x*.
fn run(world: &mut CreakWorld, t_end: f64, load: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
    let n = (t_end / world.model().solver().dt).round() as u64;
    world.run(n, |t, out| out[0] = load(t)).unwrap();
    let events = world.events();
    let xi_break = events.iter().map(|e| load(e.breakaway_time) / XS).collect();
    let steps = events.iter().map(|e| e.step / XS).collect();
    (xi_break, steps)
}

fn closed_form_xi_cr(kappa: f64, alpha_r: f64) -> f64 {
    (kappa + 1.0) / (kappa * (1.0 - alpha_r).abs())
}

fn a_c(kappa: f64) -> f64 {
    (1.0 + 1.0 / kappa) * (1.0 - FK)
}

/// Breakaway loads predicted by the closed form for a monotonic load reaching `xi_end`:
/// first at xi_cr, then every `interval`.
fn predicted(xi_cr: f64, interval: f64, xi_end: f64) -> usize {
    let mut n = 0;
    while xi_cr + n as f64 * interval <= xi_end {
        n += 1;
    }
    n
}

fn check(label: &str, xi_break: &[f64], steps: &[f64], xi_cr: f64, step: f64, expected: usize) {
    println!("{label}: breakaways {xi_break:.5?}, steps {steps:.5?} (closed form xi_cr {xi_cr}, step {step}, {expected} slips)");
    assert_eq!(xi_break.len(), expected, "{label}: number of slips");
    assert_eq!(steps.len(), expected, "{label}: every slip re-stuck");
    let first = xi_break[0];
    assert!(
        ((first - xi_cr) / xi_cr).abs() < 0.005,
        "{label}: first slip at xi1t = {first}, closed form {xi_cr}"
    );
    for (i, s) in steps.iter().enumerate() {
        assert!(
            ((s - step) / step).abs() < 0.02,
            "{label}: slip {i} step {s} x*, closed form {step} x*"
        );
    }
}

#[test]
fn static_element_under_a_ramp() {
    // Stiff and light: omega h >> 1 so inertia is negligible and the slip is the static jump.
    let kappa = 1.0;
    let model = element(kappa, 1e-10, 1e-10, 0.0, static_solver());
    let mut w = CreakWorld::new(&model).unwrap();
    let rate = 1e-4; // m/s: x1t reaches 4.5 x* at t = 4.5 s
    let (xb, st) = run(&mut w, 4.5, |t| rate * t);
    let xi_cr = closed_form_xi_cr(kappa, 0.0);
    // Thermal displacement between slips: (1 - fk)(kappa + 1) / kappa.
    let interval = (1.0 - FK) * (kappa + 1.0) / kappa;
    check(
        "static ramp",
        &xb,
        &st,
        xi_cr,
        a_c(kappa),
        predicted(xi_cr, interval, 4.5),
    );
    for e in w.events() {
        // Re-sticks at Fk, within 1 %.
        assert!(
            (e.force_after / FS - FK).abs() < 0.01 * FK,
            "force after {}",
            e.force_after
        );
        assert!(e.force_after > 0.0 && e.step > 0.0);
    }
}

#[test]
fn static_element_with_mismatch_and_stiffer_slider() {
    // kappa = 3, alpha_r = 0.25: xi_cr = 4/(3 * 0.75) = 1.777..., A_c = (4/3) 0.2.
    let (kappa, alpha_r) = (3.0, 0.25);
    let model = element(kappa, 1e-10, 1e-10, alpha_r, static_solver());
    let mut w = CreakWorld::new(&model).unwrap();
    let rate = 1e-4;
    let (xb, st) = run(&mut w, 3.0, |t| rate * t);
    let xi_cr = closed_form_xi_cr(kappa, alpha_r);
    let interval = (1.0 - FK) * (kappa + 1.0) / (kappa * (1.0 - alpha_r));
    check(
        "static ramp kappa=3",
        &xb,
        &st,
        xi_cr,
        a_c(kappa),
        predicted(xi_cr, interval, 3.0),
    );
}

#[test]
fn dynamic_element_under_a_ramp() {
    // m1 = m2 = 1 kg: omega = 1000 rad/s, kappa/mu = 1: step 2 A_c, slips every 2 (1-fk)(1+1/kappa).
    let kappa = 1.0;
    let model = element(kappa, 1.0, 1.0, 0.0, dynamic_solver());
    let mut w = CreakWorld::new(&model).unwrap();
    let omega = 1000.0;
    let ct = 1e-3; // xi1t = C_t tau
    let rate = ct * XS * omega;
    let t_end = 4.5 / (ct * omega);
    let (xb, st) = run(&mut w, t_end, |t| rate * t);
    let xi_cr = closed_form_xi_cr(kappa, 0.0);
    let interval = 2.0 * (1.0 - FK) * (kappa + 1.0) / kappa;
    check(
        "dynamic ramp",
        &xb,
        &st,
        xi_cr,
        2.0 * a_c(kappa),
        predicted(xi_cr, interval, 4.5),
    );
    for e in w.events() {
        // Interface force after re-sticking: 1 - 2 (1 - fk).
        let f_after = e.force_after / FS;
        assert!(
            (f_after - (1.0 - 2.0 * (1.0 - FK))).abs() < 0.02,
            "f after {f_after}"
        );
    }
}

/// The spec's exponential example xi1t = 2 (1 - exp(-tau/tau0)) + 1.78 (kappa = 1,
/// alpha_r = 0, fk = 0.8), started from the stuck equilibrium at xi1t = 1.78 (reached by
/// a smooth quasi-static preload).
fn exponential(
    world: &mut CreakWorld,
    omega: f64,
    tau0: f64,
    tau_end: f64,
) -> (Vec<f64>, Vec<f64>) {
    let t_pre = 400.0 / omega;
    let load = move |t: f64| {
        if t < t_pre {
            1.78 * XS * 0.5 * (1.0 - (std::f64::consts::PI * t / t_pre).cos())
        } else {
            let tau = omega * (t - t_pre);
            XS * (2.0 * (1.0 - (-tau / tau0).exp()) + 1.78)
        }
    };
    run(world, t_pre + tau_end / omega, load)
}

#[test]
fn static_element_under_the_spec_exponential() {
    let model = element(1.0, 1e-10, 1e-10, 0.0, static_solver());
    let mut w = CreakWorld::new(&model).unwrap();
    let (xb, st) = exponential(&mut w, 1000.0, 100.0, 600.0);
    let xi_end = 2.0 * (1.0 - (-6.0f64).exp()) + 1.78;
    let interval = (1.0 - FK) * 2.0;
    check(
        "static exp",
        &xb,
        &st,
        2.0,
        a_c(1.0),
        predicted(2.0, interval, xi_end),
    );
}

#[test]
fn dynamic_element_under_the_spec_exponential() {
    // tau0 = 1000 instead of 100 (time-scaled by 10): the closed form assumes the element
    // at rest at breakaway; at tau0 = 100 the initial load rate 0.02 x* omega rings the
    // element by 1 % of xi_cr.
    let model = element(1.0, 1.0, 1.0, 0.0, dynamic_solver());
    let mut w = CreakWorld::new(&model).unwrap();
    let tau_end = 4000.0;
    let (xb, st) = exponential(&mut w, 1000.0, 1000.0, tau_end);
    let xi_end = 2.0 * (1.0 - (-tau_end / 1000.0f64).exp()) + 1.78;
    let interval = 2.0 * (1.0 - FK) * 2.0;
    check(
        "dynamic exp",
        &xb,
        &st,
        2.0,
        2.0 * a_c(1.0),
        predicted(2.0, interval, xi_end),
    );
}

#[test]
fn dynamic_element_multibody_tree_agrees() {
    // The same dynamic element in the multibody-tree assembly, first two slips.
    let kappa = 1.0;
    let solver = SolverSettings {
        assembly: AssemblyMode::MultibodyTree,
        ..dynamic_solver()
    };
    let model = element(kappa, 1.0, 1.0, 0.0, solver);
    let mut w = CreakWorld::new(&model).unwrap();
    let omega = 1000.0;
    let ct = 2e-3;
    let rate = ct * XS * omega;
    let t_end = 3.0 / (ct * omega);
    let (xb, st) = run(&mut w, t_end, |t| rate * t);
    let interval = 2.0 * (1.0 - FK) * (kappa + 1.0) / kappa;
    check(
        "dynamic ramp, multibody tree",
        &xb,
        &st,
        2.0,
        2.0 * a_c(kappa),
        predicted(2.0, interval, 3.0),
    );
}
