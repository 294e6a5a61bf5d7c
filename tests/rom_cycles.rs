//! Heating/cooling cycles: reverse slips on cool-down above T_ref; shakedown for high
//! friction, two-way slipping every cycle for low friction (spec section 6).

use thermal_creak::load::{CycleProfile, LoadProfile};
use thermal_creak::rom::{Dimensionless, RomRun, RunOptions};

const T_ON: f64 = 1000.0;
const CYCLES: u32 = 4;

fn cycles(d: &Dimensionless, amp: f64) -> RomRun {
    let mut c = CycleProfile::new(amp, T_ON, 100.0);
    c.cycles = CYCLES;
    d.model(LoadProfile::Cycle(c))
        .unwrap()
        .run(2.0 * T_ON * f64::from(CYCLES), RunOptions::default())
        .unwrap()
}

fn per_cycle(r: &RomRun) -> Vec<(usize, usize)> {
    (0..CYCLES)
        .map(|k| {
            let (t0, t1) = (2.0 * T_ON * f64::from(k), 2.0 * T_ON * f64::from(k + 1));
            let inside = r.slips.iter().filter(|s| s.t >= t0 && s.t < t1);
            let pos = inside.clone().filter(|s| s.direction > 0.0).count();
            let neg = inside.filter(|s| s.direction < 0.0).count();
            (pos, neg)
        })
        .collect()
}

#[test]
fn cool_down_slips_in_reverse_above_the_reference_temperature() {
    for d in [
        Dimensionless::static_element(1.0, 0.0, 0.5),
        Dimensionless::dynamic(1.0, 0.0, 0.5, 1.0).zeta(0.02),
    ] {
        let r = cycles(&d, 6.0);
        let reverse: Vec<_> = r
            .slips
            .iter()
            .filter(|s| s.direction < 0.0 && s.t > T_ON && s.t < 2.0 * T_ON)
            .collect();
        assert!(!reverse.is_empty(), "{d:?}");
        // The first reverse slip happens while the joint is still hot (x1t > 0).
        assert!(reverse[0].x1t > 1.0, "{}", reverse[0].x1t);
        for s in &reverse {
            assert!(s.step < 0.0);
        }
        assert!(r.energy.relative_residual < 1e-6, "{:?}", r.energy);
    }
}

#[test]
fn high_friction_shakes_down_low_friction_keeps_cycling() {
    let d = Dimensionless::static_element(1.0, 0.0, 0.5);
    // Fs + Fk > k_eff * amplitude > Fs: slips on the first heating only (shakedown).
    let high = per_cycle(&cycles(&d, 2.6));
    assert!(high[0].0 > 0, "{high:?}");
    for &(p, n) in &high[1..] {
        assert_eq!((p, n), (0, 0), "{high:?}");
    }
    // k_eff * amplitude > Fs + Fk: both ways in every cycle.
    let low = per_cycle(&cycles(&d, 6.0));
    for &(p, n) in &low {
        assert!(p > 0 && n > 0, "{low:?}");
    }
    // The dynamic element behaves alike.
    let dd = Dimensionless::dynamic(1.0, 0.0, 0.5, 1.0).zeta(0.05);
    let low_d = per_cycle(&cycles(&dd, 6.0));
    for &(p, n) in &low_d[1..] {
        assert!(p > 0 && n > 0, "{low_d:?}");
    }
    let high_d = per_cycle(&cycles(&dd, 2.2));
    for &(p, n) in &high_d[1..] {
        assert_eq!((p, n), (0, 0), "{high_d:?}");
    }
}
