//! Property checks on randomly drawn (fixed-seed) models and loads: no failures, the
//! energy balance closes, and every slip obeys the switching rules.

use thermal_creak::load::{CycleProfile, LoadProfile};
use thermal_creak::rom::{Dimensionless, Initial, RunOptions, SlipEnd};

/// xorshift64: deterministic, dependency-free.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn log(&mut self, lo: f64, hi: f64) -> f64 {
        10f64.powf(lo + (hi - lo) * self.next())
    }
}

#[test]
fn random_models_balance_energy_and_obey_the_switching_rules() {
    let mut rng = Rng(0x5eed_cafe);
    let mut slips = 0;
    for case in 0..150 {
        let dynamic = rng.next() < 0.6;
        let kappa = rng.log(-1.5, 1.5);
        let fk = 0.05 + 0.95 * rng.next();
        let alpha = 2.0 * rng.next() - 1.0;
        let mut d = if dynamic {
            Dimensionless::dynamic(kappa, alpha, fk, rng.log(-1.0, 1.0))
        } else {
            Dimensionless::static_element(kappa, alpha, fk)
        };
        if rng.next() < 0.5 {
            let mu0 = dynamic.then(|| rng.log(-1.0, 1.0));
            d = d.structure(rng.log(-1.0, 1.0), mu0);
        }
        if (dynamic || d.kappa0.is_some()) && rng.next() < 0.5 {
            d = d.zeta(0.3 * rng.next());
        }
        if dynamic && rng.next() < 0.3 {
            d = d.gammas(3.0 * rng.next(), 3.0 * rng.next());
        }
        let load = match (3.0 * rng.next()) as u32 {
            0 => LoadProfile::ramp(rng.log(-4.0, -1.0), 0.0),
            1 => LoadProfile::exp(1.0 + 5.0 * rng.next(), 0.0, 10.0 + 200.0 * rng.next()),
            _ => {
                let mut c = CycleProfile::new(
                    2.0 + 8.0 * rng.next(),
                    50.0 + 300.0 * rng.next(),
                    5.0 + 50.0 * rng.next(),
                );
                c.cycles = 3;
                LoadProfile::Cycle(c)
            }
        };
        let initial = if rng.next() < 0.5 {
            Initial::Steady
        } else {
            Initial::Rest
        };
        let run = d
            .model(load.clone())
            .and_then(|m| m.run(1500.0, RunOptions::default().initial(initial)))
            .unwrap_or_else(|e| panic!("case {case}: {d:?} {load:?}: {e}"));
        let e = &run.energy;
        assert!(
            e.relative_residual < 1e-8,
            "case {case}: {d:?} {load:?}: {e:?}"
        );
        for (k, s) in run.slips.iter().enumerate() {
            assert!(s.step * s.direction >= -1e-12, "case {case}: {s:?}");
            match s.end {
                SlipEnd::Stick => assert!(s.force_after.abs() < 1.0 + 1e-12, "case {case}: {s:?}"),
                SlipEnd::Reversal => assert_eq!(run.slips[k + 1].direction, -s.direction),
                SlipEnd::RunEnd => assert_eq!(k + 1, run.slips.len()),
            }
            let after_reversal = k > 0 && run.slips[k - 1].end == SlipEnd::Reversal;
            let at_start = k == 0 && s.t == 0.0;
            if !(after_reversal || at_start) {
                assert!(
                    (s.force_before * s.direction - 1.0).abs() < 1e-9,
                    "case {case}: {s:?}"
                );
            }
        }
        slips += run.slips.len();
    }
    assert!(slips > 1000, "{slips}");
}
