//! Stick/slip switching rules: re-stick only when the slip velocity reverses with the
//! holding force below Fs, otherwise slip on (possibly reversed); the switching is
//! decided by the `FrictionLaw` the model is given.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use thermal_creak::friction::{Coulomb, FrictionInput, FrictionLaw, FrictionOutput, StickSlip};
use thermal_creak::load::{parse_spec, LoadProfile};
use thermal_creak::rom::{CreakElement, CreakModel, Dimensionless, RunOptions, SlipEnd};

#[test]
fn slips_end_by_sticking_below_fs_or_by_reversing_beyond_it() {
    let cases = [
        (Dimensionless::dynamic(5.0, 0.0, 0.1, 0.2), "ramp:rate=0.05"),
        (
            Dimensionless::dynamic(1.0, 0.0, 0.05, 1.0).structure(1.0, Some(0.2)),
            "cycle:amp=8,t_on=20,tc=2,cycles=3",
        ),
    ];
    for (d, spec) in cases {
        let run = d
            .model(parse_spec(spec).unwrap())
            .unwrap()
            .run(200.0, RunOptions::default())
            .unwrap();
        let reversals = run
            .slips
            .iter()
            .filter(|s| s.end == SlipEnd::Reversal)
            .count();
        assert!(reversals > 0, "{spec}: no reversal to check");
        for (k, s) in run.slips.iter().enumerate() {
            match s.end {
                SlipEnd::Stick => assert!(s.force_after.abs() < 1.0, "{s:?}"),
                SlipEnd::Reversal => {
                    let next = &run.slips[k + 1];
                    assert_eq!(next.t, s.t + s.duration);
                    assert_eq!(next.direction, -s.direction);
                    // Holding force at the reversal is beyond Fs in the new direction.
                    assert!(next.force_before * next.direction >= 1.0 - 1e-9, "{next:?}");
                }
                SlipEnd::RunEnd => assert_eq!(k + 1, run.slips.len()),
            }
            // Slip displacement goes the slip's way.
            assert!(s.step * s.direction >= 0.0, "{s:?}");
            // Breakaway at |F| = Fs in the direction of the slip.
            if k == 0 || run.slips[k - 1].end != SlipEnd::Reversal {
                assert!((s.force_before * s.direction - 1.0).abs() < 1e-9, "{s:?}");
            }
        }
        assert!(run.energy.relative_residual < 1e-6, "{:?}", run.energy);
    }
}

/// Coulomb, counting the commits the integrator makes.
#[derive(Debug, Clone)]
struct Counting {
    inner: Coulomb,
    commits: Arc<AtomicUsize>,
}

impl FrictionLaw for Counting {
    fn static_limit(&self) -> f64 {
        self.inner.static_limit()
    }
    fn kinetic_limit(&self) -> f64 {
        self.inner.kinetic_limit()
    }
    fn trial(&mut self, input: &FrictionInput) -> FrictionOutput {
        self.inner.trial(input)
    }
    fn commit(&mut self) {
        self.commits.fetch_add(1, Ordering::SeqCst);
        self.inner.commit()
    }
    fn revert_to_last_commit(&mut self) {
        self.inner.revert_to_last_commit()
    }
    fn committed_state(&self) -> StickSlip {
        self.inner.committed_state()
    }
    fn set_committed_state(&mut self, state: StickSlip) {
        self.inner.set_committed_state(state)
    }
    fn event_function(&self, input: &FrictionInput) -> f64 {
        self.inner.event_function(input)
    }
    fn boxed_clone(&self) -> Box<dyn FrictionLaw> {
        Box::new(self.clone())
    }
}

#[test]
fn the_model_switches_through_the_friction_law_it_is_given() {
    let commits = Arc::new(AtomicUsize::new(0));
    let law = Counting {
        inner: Coulomb::new(2.0, 1.5).unwrap(),
        commits: commits.clone(),
    };
    let el = CreakElement::dynamic(1.0, 1.0, 1.0, 1.0).unwrap();
    let load = LoadProfile::ramp(1e-2, 0.0);
    let custom = CreakModel::builder(el.clone())
        .friction(Box::new(law))
        .x1t(load.clone())
        .build()
        .unwrap();
    let plain = CreakModel::builder(el)
        .coulomb(2.0, 1.5)
        .x1t(load)
        .build()
        .unwrap();
    let a = custom.run(2000.0, RunOptions::default()).unwrap();
    let b = plain.run(2000.0, RunOptions::default()).unwrap();
    assert_eq!(a.slips, b.slips);
    assert!(a.slips.len() > 3);
    // One commit at every breakaway and every re-stick.
    assert_eq!(commits.load(Ordering::SeqCst), 2 * a.slips.len());
    // The limits come from the law: breakaway at F = 2 N means x1t = 2 Fs / k_eff.
    assert!((a.slips[0].x1t - 4.0).abs() < 1e-9);
}
