//! The creak element with compliant friction laws (presliding) through the stepped ROM
//! integrator: closed forms of the static element, the stiff-joint limit against the
//! exact Coulomb ROM, and the energy balance.

use thermal_creak::friction::{Coulomb, Dahl, FrictionLaw, Iwan, Jenkins, LuGre};
use thermal_creak::load::LoadProfile;
use thermal_creak::rom::{CreakElement, CreakModel, RomError, RomRun, RunOptions, SlipEnd};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn static_run(law: Box<dyn FrictionLaw>, alpha_r: f64, rate: f64, t_end: f64) -> RomRun {
    let el = CreakElement::static_element(1.0, 1.0).unwrap();
    CreakModel::builder(el)
        .friction(law)
        .x1t(LoadProfile::ramp(rate, 0.0))
        .alpha_r(alpha_r)
        .build()
        .unwrap()
        .run(t_end, RunOptions::default())
        .unwrap()
}

/// Static element (k1 = k2 = 1, k_s = 1/2) with a joint that reaches its static limit
/// `fs` at the joint slip `d_break` and drops to `fk fs`: first slip, step and spacing.
fn check_static_closed_forms(run: &RomRun, fs: f64, fk: f64, d_break: f64, d_reload: f64) {
    let (ks, one_minus_alpha) = (0.5, 0.7);
    let cr = (fs / ks + d_break) / one_minus_alpha;
    let step = (1.0 - fk) * fs / ks;
    let spacing = ((1.0 - fk) * fs / ks + d_reload) / one_minus_alpha;
    assert!(run.slips.len() >= 5, "{}", run.slips.len());
    assert!(
        rel(run.slips[0].x1t, cr) < 1e-8,
        "{} vs {cr}",
        run.slips[0].x1t
    );
    let mut worst_step: f64 = 0.0;
    let mut worst_spacing: f64 = 0.0;
    for w in run.slips.windows(2) {
        worst_spacing = worst_spacing.max(rel(w[1].x1t - w[0].x1t, spacing));
    }
    for s in &run.slips {
        assert_eq!(s.end, SlipEnd::Stick);
        assert_eq!(s.duration, 0.0);
        worst_step = worst_step.max(rel(s.step, step));
        assert!(rel(s.force_after, fk * fs) < 1e-9, "{}", s.force_after);
    }
    eprintln!(
        "  {} slips: first {:.10} (closed form {cr:.10}), worst step {worst_step:.1e}, worst spacing {worst_spacing:.1e}, energy residual {:.1e}",
        run.slips.len(),
        run.slips[0].x1t,
        run.energy.relative_residual
    );
    assert!(worst_step < 1e-8 && worst_spacing < 1e-8);
    assert!(run.energy.relative_residual < 1e-9);
}

#[test]
fn static_element_with_a_jenkins_joint_matches_its_closed_forms() {
    let (fs, fk, k) = (1.0, 0.8, 5.0);
    let law = Jenkins::new(Coulomb::new(fs, fk * fs).unwrap(), k).unwrap();
    eprintln!("jenkins static element:");
    let run = static_run(Box::new(law), 0.3, 1e-2, 4000.0);
    // The joint spring adds Fs / k of slip before breakaway and (1 - fk) Fs / k before
    // each next one; the jump itself is the structure's (1 - fk) Fs / k_s.
    check_static_closed_forms(&run, fs, fk, fs / k, (1.0 - fk) * fs / k);
}

#[test]
fn static_element_with_an_iwan_joint_matches_its_closed_forms() {
    let iwan = Iwan::new(1.0, 4.0, -0.5, 0.2)
        .unwrap()
        .with_kinetic_ratio(0.9)
        .unwrap();
    let p = iwan.phi_max();
    eprintln!("iwan (fk 0.9) static element, phi_max {p:.6}:");
    let run = static_run(Box::new(iwan), 0.3, 1e-2, 4000.0);
    // Breakaway when the last element breaks (joint slip phi_max); after the drop every
    // element holds fk phi and the next breakaway needs (1 - fk) phi_max more.
    check_static_closed_forms(&run, 1.0, 0.9, p, (1.0 - 0.9) * p);
}

#[test]
fn segalman_iwan_and_dahl_joints_yield_without_an_event() {
    // fk = 1: the joint reaches F_S at phi_max and slides on at constant force: one slip
    // that lasts to the end of the ramp, no force drop.
    let iwan = Iwan::new(1.0, 4.0, -0.5, 0.2).unwrap();
    let p = iwan.phi_max();
    let run = static_run(Box::new(iwan), 0.3, 1e-3, 8000.0);
    assert_eq!(run.slips.len(), 1, "{:?}", run.slips);
    let s = &run.slips[0];
    assert_eq!(s.end, SlipEnd::RunEnd);
    assert!(rel(s.x1t, (1.0 / 0.5 + p) / 0.7) < 1e-8, "{}", s.x1t);
    assert!(run.energy.relative_residual < 1e-9);
    // Dahl never breaks away: the slip follows k_s ((1 - alpha_r) x1t - dx) = F(dx).
    let (fc, s0) = (1.0, 3.0);
    let run = static_run(Box::new(Dahl::new(fc, s0, 1.0).unwrap()), 0.3, 1e-3, 8000.0);
    assert!(run.slips.is_empty());
    let el = CreakElement::static_element(1.0, 1.0).unwrap();
    let model = CreakModel::builder(el)
        .friction(Box::new(Dahl::new(fc, s0, 1.0).unwrap()))
        .x1t(LoadProfile::ramp(1e-3, 0.0))
        .alpha_r(0.3)
        .build()
        .unwrap();
    let run = model
        .run(8000.0, RunOptions::default().sample_dt(100.0))
        .unwrap();
    let last = run.samples.last().unwrap();
    let lhs = 0.5 * (0.7 * last.x1t - last.dx);
    let rhs = fc * (1.0 - (-s0 * last.dx / fc).exp());
    assert!(rel(lhs, rhs) < 1e-9, "{lhs} vs {rhs}");
    assert!(rel(last.force, rhs) < 1e-9);
    assert!(run.energy.relative_residual < 1e-9);
}

/// The dynamic element (k1 = k2 = m1 = m2 = 1) with 2 % damping on both paths, so that
/// the ringing of a compliant joint's own mode (about 45 rad/s at k = 1e3) dies out
/// between slips.
fn dynamic_model(law: Box<dyn FrictionLaw>) -> CreakModel {
    let el = CreakElement::dynamic(1.0, 1.0, 1.0, 1.0)
        .unwrap()
        .with_damping(0.04, 0.04)
        .unwrap();
    CreakModel::builder(el)
        .friction(law)
        .x1t(LoadProfile::ramp(1e-2, 0.0))
        .build()
        .unwrap()
}

/// Print how far `run`'s slips are from the reference's.
fn report(name: &str, run: &RomRun, reference: &RomRun) {
    let n = run.slips.len().min(reference.slips.len());
    let first = rel(run.slips[0].t, reference.slips[0].t);
    let worst_step = run
        .slips
        .iter()
        .zip(&reference.slips)
        .map(|(a, b)| rel(a.step, b.step))
        .fold(0.0, f64::max);
    let worst_t = run
        .slips
        .iter()
        .zip(&reference.slips)
        .map(|(a, b)| rel(a.t, b.t))
        .fold(0.0, f64::max);
    eprintln!(
        "{name}: {n} slips; first slip {first:.2e}, worst slip time {worst_t:.2e}, worst step {worst_step:.2e} off the exact Coulomb ROM; {} steps, energy residual {:.1e}",
        run.pieces, run.energy.relative_residual
    );
}

#[test]
fn a_stiff_jenkins_joint_on_the_dynamic_element_approaches_the_exact_coulomb_rom() {
    let reference = dynamic_model(Box::new(Coulomb::new(2.0, 1.5).unwrap()))
        .run(2000.0, RunOptions::default())
        .unwrap();
    let mut first = Vec::new();
    for k in [1e3, 1e4] {
        let law = Jenkins::new(Coulomb::new(2.0, 1.5).unwrap(), k).unwrap();
        let run = dynamic_model(Box::new(law))
            .run(2000.0, RunOptions::default())
            .unwrap();
        report(&format!("jenkins k = {k:e} k1"), &run, &reference);
        assert_eq!(run.slips.len(), reference.slips.len());
        assert!(run.energy.relative_residual < 1e-9);
        assert!(run
            .slips
            .iter()
            .all(|s| s.end == SlipEnd::Stick || s.end == SlipEnd::RunEnd));
        // The first slip is delayed by the joint's compliance: Fs / k of slip at the
        // load rate, k_s / k relative.
        let delay = run.slips[0].t - reference.slips[0].t;
        assert!(rel(delay, 2.0 / k / 1e-2) < 1e-3, "{delay}");
        first.push(delay);
        // The same first slip.
        assert!(rel(run.slips[0].step, reference.slips[0].step) < 1e-5);
    }
    assert!(rel(first[0] / first[1], 10.0) < 1e-2, "{first:?}");
}

/// An independent reference for the dynamic element with a Jenkins joint: fixed-step
/// RK4 on (x1, v1, x2, v2) with the slider position as the joint's state, switching
/// times bisected to 1e-12. Returns (breakaway time, slip step, duration) per slip.
fn jenkins_rk4(k: f64, fs: f64, fk: f64, c: f64, rate: f64, t_end: f64) -> Vec<[f64; 3]> {
    let force = |y: &[f64; 4], slider: f64, slip: Option<f64>| match slip {
        Some(d) => fk * d,
        None => k * (y[0] - y[2] - slider),
    };
    let rhs = |t: f64, y: &[f64; 4], f: f64| {
        [
            y[1],
            -(y[0] - rate * t) - c * y[1] - f,
            y[3],
            -y[2] - c * y[3] + f,
        ]
    };
    let rk4 = |t: f64, y: &[f64; 4], h: f64, slider: f64, slip: Option<f64>| {
        let add = |a: &[f64; 4], b: &[f64; 4], s: f64| std::array::from_fn(|i| a[i] + s * b[i]);
        let k1 = rhs(t, y, force(y, slider, slip));
        let y2: [f64; 4] = add(y, &k1, h / 2.0);
        let k2 = rhs(t + h / 2.0, &y2, force(&y2, slider, slip));
        let y3: [f64; 4] = add(y, &k2, h / 2.0);
        let k3 = rhs(t + h / 2.0, &y3, force(&y3, slider, slip));
        let y4: [f64; 4] = add(y, &k3, h);
        let k4 = rhs(t + h, &y4, force(&y4, slider, slip));
        std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    };
    let event = |y: &[f64; 4], slider: f64, slip: Option<f64>| match slip {
        None => fs - force(y, slider, None).abs(),
        Some(d) => d * (y[1] - y[3]),
    };
    let (mut t, mut y, mut slider, mut slip) = (0.0, [0.0; 4], 0.0, None::<f64>);
    let h = 1e-3;
    let mut out = Vec::new();
    let mut open = (0.0, 0.0);
    while t < t_end {
        let y1 = rk4(t, &y, h, slider, slip);
        if event(&y1, slider, slip) > 0.0 {
            (t, y) = (t + h, y1);
            continue;
        }
        let (mut lo, mut hi) = (0.0, h);
        while hi - lo > 1e-12 {
            let mid = 0.5 * (lo + hi);
            if event(&rk4(t, &y, mid, slider, slip), slider, slip) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        y = rk4(t, &y, hi, slider, slip);
        t += hi;
        let dx = y[0] - y[2];
        match slip {
            None => {
                slip = Some(force(&y, slider, None).signum());
                open = (t, dx);
            }
            Some(d) => {
                slider = dx - fk * d / k;
                slip = None;
                out.push([open.0, dx - open.1, t - open.0]);
            }
        }
    }
    out
}

#[test]
fn the_stepped_integrator_agrees_with_an_independent_rk4_on_a_jenkins_joint() {
    let (k, fs, fk) = (1e3, 2.0, 1.5);
    let reference = jenkins_rk4(k, fs, fk, 0.04, 1e-2, 800.0);
    let el = CreakElement::dynamic(1.0, 1.0, 1.0, 1.0)
        .unwrap()
        .with_damping(0.04, 0.04)
        .unwrap();
    let model = CreakModel::builder(el)
        .friction(Box::new(
            Jenkins::new(Coulomb::new(fs, fk).unwrap(), k).unwrap(),
        ))
        .x1t(LoadProfile::ramp(1e-2, 0.0))
        .build()
        .unwrap();
    let mut worst = Vec::new();
    for h in [1e-3, 5e-4, 2.5e-4] {
        let opts = RunOptions::default()
            .initial(thermal_creak::rom::Initial::Rest)
            .step(h);
        let run = model.run(800.0, opts).unwrap();
        let done: Vec<_> = run
            .slips
            .iter()
            .filter(|s| s.end == SlipEnd::Stick)
            .collect();
        assert_eq!(done.len(), reference.len());
        assert!(done.len() >= 3, "{}", done.len());
        let mut w: f64 = 0.0;
        for (a, b) in done.iter().zip(&reference) {
            w = w
                .max(rel(a.t, b[0]))
                .max(rel(a.step, b[1]))
                .max(rel(a.duration, b[2]));
        }
        eprintln!(
            "stepped (h = {h:e}) vs RK4 (h = 1e-3), Jenkins k = 1e3, damped dynamic element: {} slips, worst relative difference {w:.2e}",
            done.len()
        );
        worst.push(w);
    }
    // Second order: halving the step quarters the difference.
    assert!(
        worst[1] < 0.35 * worst[0] && worst[2] < 0.35 * worst[1],
        "{worst:?}"
    );
    assert!(worst[2] < 1e-4, "{worst:?}");
}

#[test]
fn a_lugre_joint_on_the_dynamic_element_stick_slips_between_fs_and_fc() {
    let reference = dynamic_model(Box::new(Coulomb::new(2.0, 1.5).unwrap()))
        .run(2000.0, RunOptions::default())
        .unwrap();
    // Bristle damping sigma1 = sqrt(sigma0 m / 2): the joint mode half-critically damped.
    let law = LuGre::new(2.0, 1.5, 1e3, 22.4, 0.0, 1e-3).unwrap();
    let run = dynamic_model(Box::new(law))
        .run(2000.0, RunOptions::default())
        .unwrap();
    eprintln!(
        "lugre: {} slips (Coulomb {}), first at t = {:.4} (Coulomb {:.4}), {} steps, energy residual {:.1e}",
        run.slips.len(),
        reference.slips.len(),
        run.slips[0].t,
        reference.slips[0].t,
        run.pieces,
        run.energy.relative_residual
    );
    for (a, b) in run.slips.iter().zip(&reference.slips).take(4) {
        eprintln!(
            "  lugre t {:.4} step {:.5} duration {:.4} force {:.4} -> {:.4} {:?} | coulomb t {:.4} step {:.5} duration {:.4}",
            a.t, a.step, a.duration, a.force_before, a.force_after, a.end, b.t, b.step, b.duration
        );
    }
    assert!(run.slips.len() >= 3);
    for s in run.slips.iter().filter(|s| s.end == SlipEnd::Stick) {
        // Breakaway at the bristle peak, between the Coulomb and the static level.
        assert!(s.force_before > 1.5 && s.force_before < 2.0 * 1.01, "{s:?}");
        assert!(s.step > 0.0 && s.duration > 0.0);
    }
    assert!(run.energy.relative_residual < 1e-9);
}

#[test]
fn runs_are_deterministic_and_misuse_is_a_typed_error() {
    let law = || {
        Box::new(
            Iwan::new(1.0, 4.0, -0.5, 0.2)
                .unwrap()
                .with_kinetic_ratio(0.9)
                .unwrap(),
        )
    };
    let a = static_run(law(), 0.3, 1e-3, 3000.0);
    let b = static_run(law(), 0.3, 1e-3, 3000.0);
    assert_eq!(a, b);
    // The exact simulator refuses a compliant law (CreakModel::run dispatches).
    let model = dynamic_model(law());
    let e = thermal_creak::rom::RomSimulator::new(&model, 10.0, RunOptions::default()).unwrap_err();
    assert!(matches!(e, RomError::Invalid { .. }), "{e}");
    // LuGre needs masses.
    let el = CreakElement::static_element(1.0, 1.0).unwrap();
    let e = CreakModel::builder(el)
        .friction(Box::new(
            LuGre::new(1.0, 0.8, 10.0, 0.0, 0.0, 1e-3).unwrap(),
        ))
        .x1t(LoadProfile::ramp(1e-3, 0.0))
        .build()
        .unwrap()
        .run(10.0, RunOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("dynamic element"), "{e}");
}

/// The creak element of `urdf/creak_element.urdf` (k1 = k2 = 1e6 N/m, 1 kg fittings,
/// undamped) under its ramp (`scenarios/creak_element_ramp.toml`: x1t' = 1e-4 m/s,
/// alpha_r = 0) with the joint `law`.
fn creak_element_ramp(law: LuGre) -> CreakModel {
    let el = CreakElement::dynamic(1e6, 1e6, 1.0, 1.0).unwrap();
    CreakModel::builder(el)
        .friction(Box::new(law))
        .x1t(LoadProfile::ramp(1e-4, 0.0))
        .build()
        .unwrap()
}

#[test]
fn a_lugre_joint_on_the_creak_element_ramp_creeps_at_the_stribeck_force() {
    // The case that stopped the stepped ROM with "stick/slip chatter at t = 0.482"
    // (sigma0 = 1e7, sigma1 = 1e3, vs = 1e-3, Fs = 10, Fc = 8): the joint creeps at the
    // load rate, 1e-4 m/s < vs, on the bristle boundary (dz/dt = 0). With sigma2 the
    // viscous term adds sigma2 v.
    let rate = 1e-4;
    for sigma2 in [0.0, 100.0] {
        let law = LuGre::new(10.0, 8.0, 1e7, 1e3, sigma2, 1e-3).unwrap();
        let exact = law.steady_force(rate);
        let run = creak_element_ramp(law)
            .run(1.0, RunOptions::default().sample_dt(1e-2))
            .unwrap();
        // Creep slower than vs is not a slip: no events.
        assert!(run.slips.is_empty(), "{:?}", run.slips);
        let tail: Vec<_> = run.samples.iter().filter(|s| s.t >= 0.6).collect();
        assert!(tail.len() >= 40);
        let worst = tail.iter().map(|s| rel(s.force, exact)).fold(0.0, f64::max);
        // Slip rate in steady creep: the load rate.
        let (a, b) = (tail[0], tail[tail.len() - 1]);
        let v = (b.dx - a.dx) / (b.t - a.t);
        eprintln!(
            "lugre creak element, sigma2 {sigma2}: 0 slips, force {:.12} vs g(v) + sigma2 v = {exact:.12} (worst {worst:.1e} over t >= 0.6 s), slip rate {v:.9e} m/s, {} steps, energy residual {:.1e}",
            b.force, run.pieces, run.energy.relative_residual
        );
        assert!(worst < 1e-9, "{worst}");
        assert!(rel(v, rate) < 1e-6, "{v}");
        assert!(run.energy.relative_residual < 1e-9);
    }
}

#[test]
fn a_stiff_bristle_lugre_joint_on_the_creak_element_ramp_stick_slips_from_fs() {
    // Bristles of sigma0 = 1e9 relax in 1e-4 s at the creep rate, faster than the
    // element rings (1e-3 s): the Stribeck weakening (slope -400 N s/m at 1e-4 m/s)
    // destabilises the creep and the joint stick-slips. Each slip is located where the
    // bristles relax faster than vs.
    let (fs, fc, ks, rate) = (10.0, 8.0, 5e5, 1e-4);
    let law = LuGre::new(fs, fc, 1e9, 1e3, 0.0, 1e-3).unwrap();
    let run = creak_element_ramp(law)
        .run(0.5, RunOptions::default().sample_dt(1e-5))
        .unwrap();
    assert!(run.slips.len() >= 3, "{}", run.slips.len());
    let first = run.slips[0].t;
    let peak = run
        .samples
        .iter()
        .filter(|s| s.t <= first)
        .max_by(|a, b| a.force.total_cmp(&b.force))
        .unwrap();
    // Up to the peak the joint is quasi-static: the peak is the Stribeck curve's static
    // level g(0) = Fs, less what the creep's velocity takes off, reached close to the
    // Coulomb closed form's breakaway Fs / (ks x1t') (later by the creep before it, about
    // 1.3e-7 m of slip: 0.66 %); the slip is located when the bristles relax faster than
    // vs, 2.9 ms after the peak.
    let t_coulomb = fs / (ks * rate);
    eprintln!(
        "stiff lugre creak element: {} slips, first at {first:.6} s, intervals {:.6} s; peak force {:.6} N at {:.6} s (Coulomb breakaway {t_coulomb} s); steps {:.4e} .. {:.4e} m, {} steps",
        run.slips.len(),
        run.slips[1].t - run.slips[0].t,
        peak.force,
        peak.t,
        run.slips.iter().map(|s| s.step).fold(f64::INFINITY, f64::min),
        run.slips.iter().map(|s| s.step).fold(0.0, f64::max),
        run.pieces
    );
    assert!(
        peak.force > 0.995 * fs && peak.force <= fs,
        "{}",
        peak.force
    );
    assert!(rel(peak.t, t_coulomb) < 1e-2, "{}", peak.t);
    assert!(first > peak.t && first - peak.t < 5e-3, "{first}");
    // A limit cycle: equal intervals and steps.
    let gaps: Vec<f64> = run.slips.windows(2).map(|w| w[1].t - w[0].t).collect();
    for g in &gaps {
        assert!(rel(*g, gaps[0]) < 1e-3, "{gaps:?}");
    }
    for s in &run.slips {
        assert!(rel(s.step, run.slips[0].step) < 1e-3);
    }
    for s in &run.slips {
        assert_eq!(s.end, SlipEnd::Stick);
        assert!(s.force_before > fc && s.force_before < fs, "{s:?}");
        assert!(s.step > 0.0);
    }
    assert!(run.energy.relative_residual < 1e-9);
}
