//! Stick-slip joint behaviour in the rapier scene: no creep while stuck, energy balance
//! over a run with slips, slips in both directions, bit-identical reruns.

use thermal_creak::friction::{Coulomb, StickSlip};
use thermal_creak::scene::{
    AssemblyMode, CreakWorld, FrictionJointModel, Lateral, SceneMember, SceneModel, SolverSettings,
};

const K1: f64 = 1e6;
const FS: f64 = 100.0;
const XS: f64 = FS / K1;

fn element(m: f64, solver: SolverSettings, damping: f64) -> SceneModel {
    let mut b = SceneModel::builder();
    let g1 = b.add_fixed_node([-1.0, 0.0, 0.0]);
    let pin = b.add_node([0.0, 0.0, 0.0], m);
    let g2 = b.add_fixed_node([-1.0, 0.0, 1e-2]);
    let slider = b.add_node([0.0, 0.0, 1e-2], m);
    b.add_member(
        SceneMember::strut(g1, pin, K1)
            .thermal(1.0, 0)
            .damping(damping),
    );
    b.add_member(SceneMember::strut(g2, slider, K1).damping(damping));
    let law = Coulomb::from_ratio(FS, 0.8).unwrap();
    b.add_friction_joint(
        FrictionJointModel::new(pin, slider, [1.0, 0.0, 0.0], Box::new(law)).lateral(Lateral::Free),
    );
    b.solver(solver).build().unwrap()
}

/// An hour of thermal loading at dt = 1 s that brings the holding force to 0.999 Fs: the
/// stuck slip must not drift. `m` is the node mass: light (1e-10 kg, quasi-static at any
/// step) for the multibody tree, whose springs are solved exactly; massive (1e6 kg,
/// omega = 1 rad/s, omega h = 0.25) for impulse joints only, whose PGS needs omega h <~ 1.
/// With impulse joints only the anchor competes with the member springs inside PGS: at
/// omega h = 0.25 four iterations leave a residual compliance of 2.4e-11 m/N (measured:
/// 2.4e-9 m at 100 N), eight leave 3e-14 m, so that variant runs eight.
fn creep(assembly: AssemblyMode, m: f64, pgs_iterations: usize) -> (f64, f64) {
    let solver = SolverSettings {
        dt: 1.0,
        substeps: 4,
        pgs_iterations,
        stabilization_iterations: 1,
        assembly,
    };
    let model = element(m, solver, 0.0);
    let mut w = CreakWorld::new(&model).unwrap();
    // F = k1 k2 / (k1 + k2) x1t = x1t K1 / 2.
    let x_end = 0.999 * 2.0 * XS;
    let mut max_drift: f64 = 0.0;
    for i in 1..=3600u64 {
        let x = x_end * i as f64 / 3600.0;
        w.step(&[x]).unwrap();
        let j = w.joints().iter().next().unwrap().1;
        assert_eq!(j.state(), StickSlip::Stick);
        max_drift = max_drift.max(j.slip().abs());
        if i % 600 == 0 {
            println!(
                "{assembly:?} t = {i} s: dx = {:e} m, F = {} N",
                j.slip(),
                j.force()
            );
        }
    }
    let f = w.joints().iter().next().unwrap().1.force();
    (max_drift, f)
}

#[test]
fn no_creep_over_a_stuck_hour_multibody() {
    let (drift, f) = creep(AssemblyMode::MultibodyTree, 1e-10, 4);
    println!("multibody tree: max |dx| over the hour {drift:e} m, final holding force {f} N");
    assert!(drift < 1e-12, "drift {drift}");
    assert!((f / FS - 0.999).abs() < 1e-3, "holding force {f}");
}

#[test]
fn no_creep_over_a_stuck_hour_impulse_only() {
    let (drift, f) = creep(AssemblyMode::ImpulseOnly, 1e6, 8);
    println!("impulse only: max |dx| over the hour {drift:e} m, final holding force {f} N");
    assert!(drift < 1e-12, "drift {drift}");
    assert!((f / FS - 0.999).abs() < 1e-3, "holding force {f}");
}

fn dynamic_solver(assembly: AssemblyMode) -> SolverSettings {
    SolverSettings {
        dt: 1e-5,
        substeps: 4,
        pgs_iterations: 4,
        stabilization_iterations: 1,
        assembly,
    }
}

/// Heat to +3.5 x*, then cool to -3.5 x* (below the reference temperature): slips
/// forward, then backward.
fn cycle(world: &mut CreakWorld, steps: u64) {
    let dt = world.model().solver().dt;
    let t_half = steps as f64 * dt / 2.0;
    let peak = 3.5 * XS;
    world
        .run(steps, |t, out| {
            out[0] = if t < t_half {
                peak * t / t_half
            } else {
                peak * (3.0 - 2.0 * t / t_half)
            }
        })
        .unwrap();
}

#[test]
fn energy_balance_and_reverse_slips() {
    let model = element(1.0, dynamic_solver(AssemblyMode::ImpulseOnly), 20.0);
    let mut w = CreakWorld::new(&model).unwrap();
    cycle(&mut w, 400_000);
    let events = w.events();
    let fwd = events
        .iter()
        .filter(|e| e.direction == StickSlip::SlipPositive)
        .count();
    let back = events
        .iter()
        .filter(|e| e.direction == StickSlip::SlipNegative)
        .count();
    let en = *w.energy();
    println!(
        "{fwd} forward and {back} reverse slips; {en:?}; residual {:e} ({:e} of the thermal work)",
        en.residual(),
        en.residual() / en.thermal_work
    );
    assert!(fwd >= 2 && back >= 1, "forward {fwd}, reverse {back}");
    for e in &events {
        assert!(
            e.step * e.direction.direction() > 0.0,
            "step against its direction: {e:?}"
        );
        assert!(e.friction_work > 0.0 && e.energy_released > 0.0, "{e:?}");
    }
    assert!(en.friction > 0.0 && en.damping > 0.0);
    assert!(
        en.residual().abs() < 0.01 * en.thermal_work,
        "energy residual {} of thermal work {}",
        en.residual(),
        en.thermal_work
    );
}

#[test]
fn bit_identical_reruns() {
    let run = || {
        let model = element(1.0, dynamic_solver(AssemblyMode::ImpulseOnly), 0.0);
        let mut w = CreakWorld::new(&model).unwrap();
        cycle(&mut w, 100_000);
        let slips: Vec<u64> = w.events().iter().map(|e| e.step.to_bits()).collect();
        let j = w.joints().iter().next().unwrap().1;
        (
            slips,
            j.slip().to_bits(),
            j.force().to_bits(),
            w.energy().stored.to_bits(),
        )
    };
    let a = run();
    let b = run();
    assert!(!a.0.is_empty());
    assert_eq!(a, b);
}

#[test]
fn tangential_stiffness_presliding_and_breakaway() {
    // Static (light) element with an interface tangential stiffness kt = k1: stuck, the
    // three springs are in series, F = x1t / (1/k1 + 1/k2 + 1/kt), so the first slip comes
    // at x1t = 3 x* (instead of 2 x*), after a presliding displacement dx = F / kt.
    let solver = SolverSettings {
        dt: 1e-4,
        substeps: 4,
        pgs_iterations: 4,
        stabilization_iterations: 1,
        assembly: AssemblyMode::MultibodyTree,
    };
    let mut b = SceneModel::builder();
    let g1 = b.add_fixed_node([-1.0, 0.0, 0.0]);
    let pin = b.add_node([0.0, 0.0, 0.0], 1e-10);
    let g2 = b.add_fixed_node([-1.0, 0.0, 1e-2]);
    let slider = b.add_node([0.0, 0.0, 1e-2], 1e-10);
    b.add_member(SceneMember::strut(g1, pin, K1).thermal(1.0, 0));
    b.add_member(SceneMember::strut(g2, slider, K1));
    let law = Coulomb::from_ratio(FS, 0.8).unwrap();
    b.add_friction_joint(
        FrictionJointModel::new(pin, slider, [1.0, 0.0, 0.0], Box::new(law))
            .lateral(Lateral::Free)
            .tangential_stiffness(K1),
    );
    let model = b.solver(solver).build().unwrap();
    let mut w = CreakWorld::new(&model).unwrap();
    let rate = 1e-4;
    // Half way to breakaway: presliding dx = F / kt with F = x1t K1 / 3.
    w.run(15_000, |t, out| out[0] = rate * t).unwrap();
    let j = w.joints().iter().next().unwrap().1;
    let x1t = rate * w.time();
    let f = x1t * K1 / 3.0;
    assert_eq!(j.state(), StickSlip::Stick);
    assert!(
        (j.force() - f).abs() < 1e-3 * f,
        "force {} vs {f}",
        j.force()
    );
    assert!(
        (j.slip() - f / K1).abs() < 1e-3 * f / K1,
        "presliding {} vs {}",
        j.slip(),
        f / K1
    );
    w.run(20_000, |t, out| out[0] = rate * t).unwrap();
    let e = &w.events()[0];
    let xi = rate * e.breakaway_time / XS;
    assert!(
        (xi - 3.0).abs() < 0.005 * 3.0,
        "first slip at xi1t = {xi}, expected 3"
    );
    assert!(e.energy_released > 0.0);
}
