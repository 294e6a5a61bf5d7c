//! The parametric cases of spec table A (reference-structures.md section A) show the
//! behaviour the spec describes; the transmissibility peaks at omega_c/omega = 1, 1/2, 1/3.

use std::f64::consts::PI;

use thermal_creak::load::LoadProfile;
use thermal_creak::rom::{closed_form, Dimensionless, RomRun, RunOptions, TransmissibilitySweep};

fn run(d: Dimensionless, rate: f64, t_end: f64) -> RomRun {
    d.model(LoadProfile::ramp(rate, 0.0))
        .unwrap()
        .run(t_end, RunOptions::default().sample_dt(0.05))
        .unwrap()
}

/// Measured omega_c / omega from the mean interval between slips.
fn measured_ratio(r: &RomRun) -> f64 {
    let n = r.slips.len() - 1;
    2.0 * PI / ((r.slips[n].t - r.slips[0].t) / n as f64)
}

#[test]
fn static_cases_banging_frequent_resonant() {
    let s1 = run(
        Dimensionless::static_element(1.0, 0.3, 0.96).structure(1.0, None),
        1e-3,
        4000.0,
    );
    let s2 = run(
        Dimensionless::static_element(5.0, 0.3, 0.96).structure(1.0, None),
        1e-3,
        3000.0,
    );
    let s3 = run(
        Dimensionless::static_element(1.0, 0.0, 0.956).structure(1.0, None),
        0.01,
        600.0,
    );
    for r in [&s1, &s2, &s3] {
        assert!(r.slips.len() > 10);
        assert!(r.energy.relative_residual < 1e-6, "{:?}", r.energy);
    }
    let (r1, r2, r3) = (
        measured_ratio(&s1),
        measured_ratio(&s2),
        measured_ratio(&s3),
    );
    // Banging: omega_c << omega, every slip separated by several structural periods.
    assert!(r1 < 0.1, "{r1}");
    let min_gap = s1
        .slips
        .windows(2)
        .map(|w| w[1].t - w[0].t)
        .fold(f64::INFINITY, f64::min);
    assert!(min_gap > 5.0 * 2.0 * PI, "{min_gap}");
    // Frequent: omega_c < omega but slips come several times as often.
    assert!(r2 > 1.5 * r1 && r2 < 0.5, "{r2}");
    // Resonant: omega_c ~ omega and the structure's motion builds up over many steps.
    assert!(r3 > 0.6 && r3 < 1.5, "{r3}");
    let first = s3.slips[0].t;
    let jump = s3
        .samples
        .iter()
        .filter(|s| s.t >= first && s.t < first + 0.5)
        .map(|s| s.a3.abs())
        .fold(0.0, f64::max);
    let peak = s3.samples.iter().map(|s| s.a3.abs()).fold(0.0, f64::max);
    assert!(
        peak > 1.5 * jump,
        "resonant build-up: peak {peak}, single step {jump}"
    );
    // In the banging regime each slip's response is a single step's (no build-up).
    let b_first = s1.slips[0].t;
    let b_jump = s1
        .samples
        .iter()
        .filter(|s| s.t >= b_first && s.t < b_first + 0.5)
        .map(|s| s.a3.abs())
        .fold(0.0, f64::max);
    let b_peak = s1.samples.iter().map(|s| s.a3.abs()).fold(0.0, f64::max);
    assert!(
        b_peak < 1.1 * b_jump,
        "banging: peak {b_peak}, single step {b_jump}"
    );
}

#[test]
fn banging_rings_down_between_slips_with_damping() {
    let r = run(
        Dimensionless::static_element(1.0, 0.3, 0.96)
            .structure(1.0, None)
            .zeta(0.05),
        1e-3,
        4000.0,
    );
    for w in r.slips.windows(2) {
        let post = r
            .samples
            .iter()
            .filter(|s| s.t >= w[0].t && s.t < w[0].t + 2.0)
            .map(|s| s.a3.abs())
            .fold(0.0, f64::max);
        let before_next = r
            .samples
            .iter()
            .filter(|s| s.t > w[1].t - 2.0 * PI && s.t < w[1].t)
            .map(|s| s.a3.abs())
            .fold(0.0, f64::max);
        assert!(
            before_next < 0.25 * post,
            "ring-down {before_next} vs {post}"
        );
    }
}

#[test]
fn dynamic_cases_overshoot_and_jump_twice_per_slip() {
    let cases = [
        (
            Dimensionless::dynamic(1.0, 0.0, 0.95, 1.0).structure(1.0, Some(1.0)),
            1e-3,
            3000.0,
        ),
        (
            Dimensionless::dynamic(10.0, 0.0, 0.5, 10.0).structure(1.0, Some(10.0)),
            8e-3,
            600.0,
        ),
        (
            Dimensionless::dynamic(1.0, 0.0, 0.95, 1.0).structure(1.0, Some(5.0)),
            0.01,
            600.0,
        ),
    ];
    for (d, rate, t_end) in cases {
        let r = run(d.clone(), rate, t_end);
        assert!(r.slips.len() >= 5, "{d:?}");
        let cr = closed_form::xi1t_cr(d.kappa, d.alpha_r);
        assert!(
            (r.slips[0].x1t - cr).abs() < 1e-9 * cr,
            "first slip at xi1t_cr"
        );
        let a_c = closed_form::step(d.kappa, d.fk);
        let jump = closed_form::dynamic_accel_jump(d.mu, d.fk);
        for s in &r.slips {
            assert!(s.step > a_c, "inertia overshoot: {} vs {a_c}", s.step);
            assert!(
                (s.accel_jump_start - jump).abs() < 1e-9,
                "{} vs {jump}",
                s.accel_jump_start
            );
            assert!(
                s.accel_jump_end.abs() > 1e-3 * jump,
                "second step force at re-stick"
            );
            assert!(s.duration > 0.0);
        }
        assert!(r.energy.relative_residual < 1e-6, "{:?}", r.energy);
    }
}

#[test]
fn transmissibility_peaks_at_one_half_and_third() {
    let sweep = TransmissibilitySweep::new(1.0, 0.95);
    let h = |r: f64| sweep.point(r).unwrap().h;
    for peak in [1.0, 0.5, 1.0 / 3.0] {
        let (lo, mid, hi) = (h(peak * 0.9), h(peak), h(peak * 1.1));
        assert!(
            mid > 1.3 * lo && mid > 1.3 * hi,
            "peak at {peak}: {lo} {mid} {hi}"
        );
    }
    // Decreasing peak heights, and the periodic-step series agrees at resonance.
    let (h1, h2, h3) = (h(1.0), h(0.5), h(1.0 / 3.0));
    assert!(h1 > h2 && h2 > h3, "{h1} {h2} {h3}");
    let p = sweep.point(1.0).unwrap();
    assert!((p.h - p.h_periodic).abs() < 0.05 * p.h_periodic, "{p:?}");
}
