//! Friction laws beyond Coulomb against their closed forms: Iwan (Segalman), Dahl,
//! LuGre, and the Jenkins element (Coulomb behind a spring); trial/revert semantics and
//! the event functions' promise to event-locating integrators.

use thermal_creak::friction::{
    force_controlled, hysteresis, Coulomb, Dahl, FrictionError, FrictionInput, FrictionLaw,
    HysteresisOptions, Iwan, Jenkins, LuGre, StickSlip,
};

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(f64::MIN_POSITIVE)
}

/// Drive `law` to the slip `x` at velocity `v` over `dt`, committing.
fn go(law: &mut dyn FrictionLaw, x: f64, v: f64, dt: f64) -> f64 {
    let f = law.trial(&FrictionInput::displacement(x, v, dt)).force;
    law.commit();
    f
}

/// Least-squares slope of `ln y` against `ln x`.
fn log_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let lx: Vec<f64> = x.iter().map(|v| v.ln()).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let sxy: f64 = lx.iter().zip(&ly).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = lx.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

fn iwan_cases() -> Vec<Iwan> {
    [(-0.5, 0.1), (0.0, 0.0), (-0.8, 2.0), (-0.2, 0.5)]
        .iter()
        .map(|&(chi, beta)| Iwan::new(120.0, 2e6, chi, beta).unwrap())
        .collect()
}

#[test]
fn iwan_backbone_is_the_closed_form_and_macroslip_starts_at_phi_max() {
    for iwan in iwan_cases() {
        let p = iwan.phi_max();
        let mut law = iwan.clone();
        let mut worst: f64 = 0.0;
        for k in 1..=2000 {
            let u = 1.5 * p * k as f64 / 2000.0;
            let f = go(&mut law, u, 0.0, 0.0);
            let (chi, r, kt) = (iwan.chi(), iwan.density_coefficient(), iwan.stiffness());
            let exact = if u < p {
                kt * u - r * u.powf(chi + 2.0) / ((chi + 1.0) * (chi + 2.0))
            } else {
                120.0
            };
            worst = worst.max(rel(f, exact));
            let expect = if u < p {
                StickSlip::Stick
            } else {
                StickSlip::SlipPositive
            };
            assert_eq!(law.committed_state(), expect, "u/phi_max {}", u / p);
        }
        eprintln!(
            "iwan chi {} beta {}: backbone worst relative error {worst:.2e}, phi_max {p:.4e} m, {} pieces",
            iwan.chi(),
            iwan.beta(),
            law.memory()
        );
        assert!(worst < 1e-12, "{worst}");
        // One jump to the same slip gives the same force (no path dependence on a
        // monotonic path).
        let mut jump = iwan.clone();
        let f = go(&mut jump, 0.7 * p, 0.0, 0.0);
        assert!(rel(f, iwan.backbone(0.7 * p)) < 1e-13);
        // The event function of the virgin joint changes sign at phi_max.
        let e = |u: f64| iwan.event_function(&FrictionInput::displacement(u, 0.0, 0.0));
        assert!(e(p * (1.0 - 1e-12)) > 0.0 && e(p * (1.0 + 1e-12)) < 0.0);
        assert!(e(-p * (1.0 + 1e-12)) < 0.0);
    }
}

#[test]
fn iwan_microslip_dissipation_is_a_power_law_of_exponent_three_plus_chi() {
    let opts = HysteresisOptions::default().cycles(3);
    for iwan in iwan_cases() {
        let p = iwan.phi_max();
        let amps: Vec<f64> = (0..6)
            .map(|k| 0.01 * p * 10f64.powf(k as f64 / 5.0))
            .collect();
        let loops = hysteresis(&iwan, &amps, &opts).unwrap();
        let d: Vec<f64> = loops.iter().map(|l| l.dissipation_per_cycle()).collect();
        let worst = amps
            .iter()
            .zip(&d)
            .map(|(a, d)| rel(*d, iwan.dissipation_per_cycle(*a)))
            .fold(0.0, f64::max);
        let slope = log_slope(&amps, &d);
        let expect = 3.0 + iwan.chi();
        eprintln!(
            "iwan chi {}: D vs closed form worst {worst:.2e}; fitted exponent {slope:.8} (3 + chi = {expect})",
            iwan.chi()
        );
        assert!(rel(slope, expect) < 0.01, "{slope} vs {expect}");
        assert!(worst < 1e-6, "{worst}");
        assert!(loops.iter().all(|l| l.breakaways == 0));
        // The loop is steady from the first turning point on: cycles 2 and 3 (not the
        // first, which starts on the virgin curve) dissipate the same.
        for l in &loops {
            assert!(
                rel(l.dissipation[1], l.dissipation[2]) < 1e-9,
                "{:?}",
                l.dissipation
            );
        }
    }
}

#[test]
fn iwan_macroslip_loops_dissipate_as_the_saturated_masing_loop() {
    let opts = HysteresisOptions::default().cycles(3);
    for iwan in iwan_cases() {
        let p = iwan.phi_max();
        let amps = [1.2 * p, 2.5 * p, 5.0 * p];
        let loops = hysteresis(&iwan, &amps, &opts).unwrap();
        for (a, l) in amps.iter().zip(&loops) {
            let exact = iwan.dissipation_per_cycle(*a);
            let e = rel(l.dissipation_per_cycle(), exact);
            eprintln!(
                "iwan chi {} beta {} u0/phi_max {}: D {:.6e} vs {exact:.6e} ({e:.1e}), peak {:.6} N",
                iwan.chi(),
                iwan.beta(),
                a / p,
                l.dissipation_per_cycle(),
                l.peak_force
            );
            assert!(e < 1e-5, "{e}");
            // A breakaway on every swing (six in three cycles), and on the last quarter
            // (from -u0 back to 0) when u0 > 2 phi_max; the force is capped at F_S.
            assert_eq!(l.breakaways, 6 + usize::from(*a > 2.0 * p));
            assert!(l.peak_force <= 120.0 * (1.0 + 1e-12));
        }
        // Continuity at phi_max of the two closed forms.
        let below = iwan.dissipation_per_cycle(p * (1.0 - 1e-12));
        let above = iwan.dissipation_per_cycle(p);
        assert!(rel(below, above) < 1e-9, "{below} {above}");
    }
}

#[test]
fn iwan_with_a_kinetic_ratio_drops_the_force_at_breakaway() {
    let iwan = Iwan::new(120.0, 2e6, -0.5, 0.1)
        .unwrap()
        .with_kinetic_ratio(0.9)
        .unwrap();
    let p = iwan.phi_max();
    let mut law = iwan.clone();
    let mut before = 0.0;
    let mut k = 0;
    while law.committed_state() == StickSlip::Stick {
        k += 1;
        before = law.committed_force().unwrap();
        go(&mut law, p * k as f64 / 1000.0, 0.0, 0.0);
    }
    assert!(k == 1000 || k == 1001, "{k}");
    assert!(before > 0.99 * 120.0 && before < 120.0);
    assert!(rel(law.committed_force().unwrap(), 0.9 * 120.0) < 1e-13);
    // Sliding on holds fk F_S; a reversal sticks every element again.
    assert!(rel(go(&mut law, 2.0 * p, 0.0, 0.0), 108.0) < 1e-13);
    let out = law.trial(&FrictionInput::displacement(2.0 * p - 1e-15, 0.0, 0.0));
    assert_eq!(out.state, StickSlip::Stick);
    assert!(rel(out.stiffness, 2e6) < 1e-5, "{}", out.stiffness);
    // The loop beyond phi_max has two breakaways a cycle and peaks below F_S.
    let l = &hysteresis(&iwan, &[3.0 * p], &HysteresisOptions::default()).unwrap()[0];
    assert_eq!(l.breakaways, 7);
    assert!(l.peak_force < 120.0);
}

#[test]
fn discretised_iwan_converges_to_the_exact_continuum() {
    // N Jenkins elements: cell i of [0, phi_max] (equal width) gets the density's
    // stiffness over the cell and breaks at the cell's stiffness-weighted mean phi; the
    // point mass S is one more element at phi_max.
    let iwan = Iwan::new(120.0, 2e6, -0.5, 0.3).unwrap();
    let (p, r, s, chi) = (
        iwan.phi_max(),
        iwan.density_coefficient(),
        iwan.point_mass(),
        iwan.chi(),
    );
    let discrete = |n: usize| -> Vec<Jenkins> {
        let mut els = Vec::new();
        for i in 0..n {
            let (a, b) = (p * i as f64 / n as f64, p * (i + 1) as f64 / n as f64);
            let k = r * (b.powf(chi + 1.0) - a.powf(chi + 1.0)) / (chi + 1.0);
            let m = r * (b.powf(chi + 2.0) - a.powf(chi + 2.0)) / (chi + 2.0) / k;
            els.push(Jenkins::new(Coulomb::new(k * m, k * m).unwrap(), k).unwrap());
        }
        els.push(Jenkins::new(Coulomb::new(s * p, s * p).unwrap(), s).unwrap());
        els
    };
    // A history with nested reversals, inside and beyond microslip.
    let turns = [0.6, -0.3, 0.4, 0.1, 0.5, -0.9, 0.95, -1.4, 0.2];
    let mut path = Vec::new();
    let mut u0 = 0.0;
    for t in turns {
        for k in 1..=200 {
            path.push(u0 + (t * p - u0) * k as f64 / 200.0);
        }
        u0 = t * p;
    }
    let mut errors = Vec::new();
    for n in [25, 100, 400] {
        let mut exact = iwan.clone();
        let mut els = discrete(n);
        let mut worst: f64 = 0.0;
        for &u in &path {
            let fe = go(&mut exact, u, 0.0, 0.0);
            let fd: f64 = els.iter_mut().map(|e| go(e, u, 0.0, 0.0)).sum();
            worst = worst.max((fe - fd).abs() / 120.0);
        }
        eprintln!("discretised Iwan, {n} equal cells: worst |F - F_exact| / F_S = {worst:.3e}");
        errors.push(worst);
    }
    assert!(errors[2] < 1e-3, "{errors:?}");
    assert!(
        errors[0] > 3.0 * errors[1] && errors[1] > 3.0 * errors[2],
        "{errors:?}"
    );
}

#[test]
fn dahl_virgin_curve_and_symmetric_loops_match_the_closed_forms() {
    let (fc, s0) = (10.0, 1e4);
    let dahl = Dahl::new(fc, s0, 1.0).unwrap();
    let mut law = dahl.clone();
    let mut worst: f64 = 0.0;
    for k in 1..=1000 {
        let x = 5.0 * fc / s0 * k as f64 / 1000.0;
        let f = go(&mut law, x, 0.0, 0.0);
        worst = worst.max((f - fc * (1.0 - (-s0 * x / fc).exp())).abs() / fc);
    }
    eprintln!("dahl alpha 1 virgin curve: worst |error| / Fc = {worst:.2e}");
    assert!(worst < 1e-6);
    assert_eq!(law.committed_state(), StickSlip::Stick);
    // alpha = 2: w = 1 / (1 + s), F = Fc s / (1 + s), s = sigma0 x / Fc.
    let mut law = Dahl::new(fc, s0, 2.0).unwrap();
    for k in 1..=100 {
        let x = 3.0 * fc / s0 * k as f64 / 100.0;
        let s = s0 * x / fc;
        let f = go(&mut law, x, 0.0, 0.0);
        assert!(rel(f, fc * s / (1.0 + s)) < 1e-12, "{f}");
    }
    // Steady symmetric loops: (4 Fc^2 / sigma0)(s - tanh s). The virgin start decays by
    // exp(-2 s) a half-cycle, so 12 cycles settle s = 0.5 to 4e-11.
    let opts = HysteresisOptions::default().cycles(12);
    let amps: Vec<f64> = [0.5, 1.0, 2.0, 4.0].iter().map(|s| s * fc / s0).collect();
    let loops = hysteresis(&dahl, &amps, &opts).unwrap();
    for (a, l) in amps.iter().zip(&loops) {
        let exact = dahl.dissipation_per_cycle(*a).unwrap();
        let e = rel(l.dissipation_per_cycle(), exact);
        let s = s0 * a / fc;
        eprintln!(
            "dahl loop s = {s}: D {:.9e} vs {exact:.9e} ({e:.1e})",
            l.dissipation_per_cycle()
        );
        assert!(e < 1e-6, "{e}");
        // The turning force is Fc tanh s.
        assert!(rel(l.peak_force, fc * s.tanh()) < 1e-9, "{}", l.peak_force);
        assert_eq!(l.breakaways, 0);
    }
}

#[test]
fn jenkins_dissipates_four_fs_times_the_slip_per_cycle() {
    let (fs, k) = (10.0, 1e4);
    let opts = HysteresisOptions::default();
    for fk in [1.0, 0.8] {
        let jenkins = Jenkins::new(Coulomb::from_ratio(fs, fk).unwrap(), k).unwrap();
        let amps = [0.5e-3, 1.5e-3, 2e-3, 5e-3, 2e-2];
        let loops = hysteresis(&jenkins, &amps, &opts).unwrap();
        for (a, l) in amps.iter().zip(&loops) {
            let exact = if fk == 1.0 {
                (4.0 * fs * (a - fs / k)).max(0.0)
            } else {
                jenkins.dissipation_per_cycle(*a)
            };
            let d = l.dissipation_per_cycle();
            // The force drops by Fs - Fk inside one step at each of the two breakaways of
            // a cycle; sampled, each drop costs at most (Fs - Fk) times one step of slip.
            let step = a * 2.0 * std::f64::consts::PI / opts.steps_per_cycle as f64;
            let bound = 2.0 * (fs - fk * fs) * step + 1e-6 * exact;
            eprintln!(
                "jenkins fk {fk} X0 {a:.1e}: D {d:.9e} vs {exact:.9e} (error {:.2e} J, bound {bound:.2e} J)",
                (d - exact).abs()
            );
            if exact == 0.0 {
                assert!(d.abs() < 1e-12 * fs * a, "{d}");
            } else {
                assert!((d - exact).abs() < bound, "{}", rel(d, exact));
            }
        }
    }
}

fn lugre() -> LuGre {
    LuGre::new(1.5, 1.0, 1e5, 300.0, 0.4, 1e-3).unwrap()
}

#[test]
fn lugre_steady_sliding_follows_the_stribeck_curve() {
    let (fs, fc, s0, s2, vs) = (1.5, 1.0, 1e5, 0.4, 1e-3);
    for v in [1e-4f64, 5e-4, 1e-3, 2e-3, 1e-2, -3e-4, -1.5e-3, -5e-2] {
        let mut law = lugre();
        // 40 relaxation lengths g / sigma0 at constant velocity.
        let steps = 4000;
        let dt = 40.0 * fs / s0 / v.abs() / steps as f64;
        let mut f = 0.0;
        for k in 1..=steps {
            f = go(&mut law, v * dt * k as f64, 0.0, dt);
        }
        let g = fc + (fs - fc) * (-(v / vs).powi(2)).exp();
        let exact = g * v.signum() + s2 * v;
        eprintln!("lugre v {v:+.1e}: F {f:.12} vs Stribeck {exact:.12}");
        assert!(rel(f, exact) < 1e-6, "{}", rel(f, exact));
        assert!(rel(lugre().steady_force(v), exact) < 1e-15);
    }
}

#[test]
fn lugre_presliding_stiffness_is_sigma0() {
    let mut law = lugre();
    let out = law.trial(&FrictionInput::displacement(0.0, 0.0, 0.0));
    assert_eq!(out.stiffness, 1e5);
    // A slip of 1e-6 Fs / sigma0, slowly.
    let x = 1e-6 * 1.5 / 1e5;
    let mut f = 0.0;
    for k in 1..=100 {
        f = go(&mut law, x * k as f64 / 100.0, 0.0, 100.0);
    }
    eprintln!("lugre presliding: F / x = {:.9e} N/m", f / x);
    assert!(rel(f / x, 1e5) < 1e-5);
}

/// Slip per cycle of a rate-independent single-state law `dF/dx = sigma0 (1 - d F / L)`
/// (Dahl alpha = 1, LuGre at low velocity with `L = Fs`) under a force cycling between
/// `fmin` and `fmax` (in units of `L`).
fn drift_per_cycle(limit: f64, sigma0: f64, fmin: f64, fmax: f64) -> f64 {
    limit / sigma0 * (((1.0 - fmin) / (1.0 - fmax)).ln() - ((1.0 + fmax) / (1.0 + fmin)).ln())
}

#[test]
fn lugre_creeps_under_an_oscillating_load_below_fs_and_masing_laws_do_not() {
    let load = |t: f64| 0.5 + 0.3 * (2.0 * std::f64::consts::PI * t).sin();
    let cycles = 10;
    let per_cycle = 400;
    let slips = |law: &dyn FrictionLaw, period: f64| -> Vec<f64> {
        let f = |t: f64| load(t / period);
        let h = force_controlled(law, &f, cycles as f64 * period, cycles * per_cycle).unwrap();
        (0..=cycles).map(|c| h[c * per_cycle][1]).collect()
    };
    let drifts = |x: &[f64]| -> Vec<f64> { x.windows(2).skip(1).map(|w| w[1] - w[0]).collect() };
    // No Stribeck weakening (Fc = Fs), no damping: the closed form holds exactly.
    let flat = LuGre::new(1.0, 1.0, 1e5, 0.0, 0.0, 1e-3).unwrap();
    let exact = drift_per_cycle(1.0, 1e5, 0.2, 0.8);
    for d in drifts(&slips(&flat, 1.0)) {
        assert!(rel(d, exact) < 1e-9, "{d} vs {exact}");
    }
    // With weakening and damping, loaded slowly (v << vs): the same creep, g ~ Fs.
    let slow = LuGre::new(1.0 / 0.8, 1.0, 1e5, 300.0, 0.4, 1e-3).unwrap();
    let exact_slow = drift_per_cycle(1.0 / 0.8, 1e5, 0.2 * 0.8, 0.8 * 0.8);
    let d_slow = drifts(&slips(&slow, 1e4));
    eprintln!(
        "lugre creep per cycle: {:.6e} m (flat, closed form {exact:.6e}); {:.6e} m (Stribeck, slow; closed form {exact_slow:.6e})",
        drifts(&slips(&flat, 1.0))[0],
        d_slow[0]
    );
    for d in &d_slow {
        assert!(rel(*d, exact_slow) < 1e-4, "{d} vs {exact_slow}");
    }
    // Dahl (alpha = 1) is the same single-state law at the scale Fc: it creeps too.
    let dahl = Dahl::new(1.0, 1e5, 1.0).unwrap();
    for d in drifts(&slips(&dahl, 1.0)) {
        assert!(rel(d, exact) < 1e-9, "{d}");
    }
    // Masing laws close their loops: no creep after the first cycle.
    let jenkins = Jenkins::new(Coulomb::new(1.0, 1.0).unwrap(), 1e5).unwrap();
    let iwan = Iwan::new(1.0, 1e5, -0.5, 0.1).unwrap();
    for law in [&jenkins as &dyn FrictionLaw, &iwan] {
        let x = slips(law, 1.0);
        let amplitude = 0.6 / 1e5;
        for d in drifts(&x) {
            assert!(d.abs() < 1e-9 * amplitude, "{}: {d}", law.name());
        }
    }
}

/// A deterministic pseudo-random sequence in [0, 1).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Compliant laws, each with its slip scale.
fn compliant_laws() -> Vec<(Box<dyn FrictionLaw>, f64)> {
    let iwan = Iwan::new(120.0, 2e6, -0.5, 0.1).unwrap();
    let scale = iwan.phi_max();
    vec![
        (
            Box::new(Jenkins::new(Coulomb::new(10.0, 8.0).unwrap(), 1e4).unwrap()),
            2e-3,
        ),
        (Box::new(Dahl::new(10.0, 1e4, 1.0).unwrap()), 2e-3),
        (Box::new(Dahl::new(10.0, 1e4, 0.5).unwrap()), 2e-3),
        (Box::new(Dahl::new(10.0, 1e4, 2.5).unwrap()), 2e-3),
        (Box::new(lugre()), 3e-5),
        (Box::new(iwan.clone()), scale),
        (Box::new(iwan.with_kinetic_ratio(0.85).unwrap()), scale),
    ]
}

/// A random walk of the slip with reversals, scaled by `scale`, and steps of random
/// length (some instantaneous).
fn random_inputs(rng: &mut Lcg, scale: f64, n: usize) -> Vec<FrictionInput> {
    let mut x = 0.0;
    let mut dir = 1.0;
    (0..n)
        .map(|_| {
            if rng.next() < 0.1 {
                dir = -dir;
            }
            let dx = dir * scale * 0.3 * rng.next();
            x += dx;
            let dt = if rng.next() < 0.2 {
                0.0
            } else {
                1e-3 * rng.next() + 1e-6
            };
            let v = if dt > 0.0 {
                dx / dt
            } else {
                dir * 0.05 * rng.next()
            };
            FrictionInput::displacement(x, v, dt)
        })
        .collect()
}

/// What an integrator can observe of a law at `probe`, bit for bit.
fn observe(law: &mut dyn FrictionLaw, probe: &FrictionInput) -> Vec<u64> {
    let out = law.trial(probe);
    law.revert_to_last_commit();
    vec![
        out.force.to_bits(),
        out.stiffness.to_bits(),
        out.damping.to_bits(),
        out.state.direction().to_bits(),
        law.event_function(probe).to_bits(),
        law.reversal_function(probe).unwrap_or(f64::NAN).to_bits(),
        law.committed_state().direction().to_bits(),
        law.committed_force().unwrap_or(f64::NAN).to_bits(),
        law.committed_slip().unwrap_or(f64::NAN).to_bits(),
    ]
}

#[test]
fn trial_and_revert_leave_the_committed_state_untouched_for_every_law() {
    let mut rng = Lcg(7);
    for (mut law, scale) in compliant_laws() {
        let history = random_inputs(&mut rng, scale, 300);
        for (k, input) in history.iter().enumerate() {
            law.trial(input);
            law.commit();
            if k % 10 != 0 {
                continue;
            }
            let probes = random_inputs(&mut rng, scale, 5);
            let probe = FrictionInput {
                slip: input.slip + probes[0].slip,
                ..probes[0]
            };
            let mut copy = law.clone();
            let before = observe(copy.as_mut(), &probe);
            for p in &probes {
                law.trial(&FrictionInput {
                    slip: input.slip + p.slip,
                    ..*p
                });
            }
            law.revert_to_last_commit();
            assert_eq!(observe(law.as_mut(), &probe), before, "{}", law.name());
        }
    }
    // Coulomb (rigid): driven by holding forces.
    let mut c = Coulomb::new(10.0, 8.0).unwrap();
    for k in 0..200 {
        let hold = 15.0 * (rng.next() - 0.5) * 2.0;
        let v = if k % 3 == 0 { 0.0 } else { rng.next() - 0.5 };
        c.trial(&FrictionInput {
            slip: 0.0,
            velocity: v,
            hold_force: hold,
            dt: 1e-3,
        });
        c.commit();
        let snapshot = c.clone();
        c.trial(&FrictionInput {
            hold_force: -hold * 3.0,
            velocity: -v,
            ..FrictionInput::default()
        });
        c.revert_to_last_commit();
        assert_eq!(c, snapshot);
    }
}

#[test]
fn no_law_switches_regime_while_its_event_and_reversal_functions_are_positive() {
    let mut rng = Lcg(11);
    for (mut law, scale) in compliant_laws() {
        let (mut switches, mut on_reversal) = (0, 0);
        for input in random_inputs(&mut rng, scale, 3000) {
            let e = law.event_function(&input);
            let r = law.reversal_function(&input).unwrap_or(f64::INFINITY);
            let was = law.committed_state();
            let now = law.trial(&input).state;
            law.commit();
            if now != was {
                switches += 1;
                if e > 0.0 {
                    on_reversal += 1;
                }
                assert!(
                    e <= 0.0 || r <= 0.0,
                    "{}: {was:?} -> {now:?} with event function {e}, reversal function {r}",
                    law.name()
                );
            }
        }
        eprintln!(
            "{}: {switches} regime switches, {on_reversal} of them flagged by the reversal function alone",
            law.name()
        );
        // Dahl with alpha >= 1 never reaches its limit: it has no regime to switch to.
        let dahl_asymptotic =
            law.name() == "dahl" && law.event_function(&FrictionInput::default()).is_infinite();
        assert_eq!(switches == 0, dahl_asymptotic, "{}", law.name());
    }
}

#[test]
fn hysteresis_is_deterministic() {
    let iwan = Iwan::new(120.0, 2e6, -0.5, 0.1).unwrap();
    let opts = HysteresisOptions::default().steps_per_cycle(400);
    let a = hysteresis(&iwan, &[1e-5, 1e-4], &opts).unwrap();
    let b = hysteresis(&iwan, &[1e-5, 1e-4], &opts).unwrap();
    assert_eq!(a, b);
    assert_eq!(a[0].last_cycle.len(), 401);
    assert_eq!(a[0].last_cycle[0], a[0].last_cycle[400]);
}

#[test]
fn bad_parameters_name_the_parameter_and_its_range() {
    let name = |e: FrictionError| match e {
        FrictionError::OutOfRange { parameter, .. } => parameter,
        _ => "other",
    };
    assert_eq!(name(Iwan::new(1.0, 1.0, 0.5, 0.1).unwrap_err()), "chi");
    assert_eq!(name(Iwan::new(1.0, 1.0, -1.0, 0.1).unwrap_err()), "chi");
    assert_eq!(name(Iwan::new(1.0, -1.0, -0.5, 0.1).unwrap_err()), "kt");
    assert_eq!(
        name(LuGre::new(1.0, 2.0, 1.0, 0.0, 0.0, 1.0).unwrap_err()),
        "fc"
    );
    assert_eq!(
        name(LuGre::new(1.0, 1.0, -1.0, 0.0, 0.0, 1.0).unwrap_err()),
        "sigma0"
    );
    assert_eq!(name(Dahl::new(1.0, 1.0, -2.0).unwrap_err()), "alpha");
    let c = Coulomb::new(1.0, 1.0).unwrap();
    assert_eq!(name(Jenkins::new(c.clone(), -5.0).unwrap_err()), "k");
    let msg = Iwan::new(1.0, 1.0, 0.5, 0.1).unwrap_err().to_string();
    assert!(msg.contains("chi") && msg.contains("(-1, 0]"), "{msg}");
    // A rigid law has no slip-driven test.
    let e = hysteresis(&c, &[1e-3], &HysteresisOptions::default()).unwrap_err();
    assert!(e.to_string().contains("rigid"), "{e}");
    let e = hysteresis(
        &Dahl::new(1.0, 1.0, 1.0).unwrap(),
        &[1e-3],
        &HysteresisOptions::default().steps_per_cycle(10),
    )
    .unwrap_err();
    assert!(e.to_string().contains("steps_per_cycle"), "{e}");
}
