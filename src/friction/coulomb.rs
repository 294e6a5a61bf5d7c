//! Coulomb friction with distinct static and kinetic limits.

use super::law::{FrictionInput, FrictionLaw, FrictionOutput, StickSlip};
use super::normal_load::NormalLoad;
use super::FrictionError;

/// Coulomb stick-slip: stuck while `|F_hold| < Fs`; slipping at `F = Fk sign(dx')`;
/// re-sticks when the slip velocity returns to zero (or reverses) and the holding force
/// is below `Fs`, otherwise keeps slipping in the direction of the holding force.
///
/// The limits are fixed ([`Coulomb::new`]) or follow the normal load
/// ([`Coulomb::load_dependent`]: `Fs = mu_s N_eff r`, `Fk = mu_k N_eff r`, updated by
/// [`FrictionLaw::set_normal_load`]). A load-dependent law whose normal load is gone
/// (`N_eff <= 0`, a ball lifted from its socket) has zero limits: it carries nothing and
/// slips under any holding force.
#[derive(Clone, Debug, PartialEq)]
pub struct Coulomb {
    fs: f64,
    fk: f64,
    committed: StickSlip,
    trial: StickSlip,
    /// Load dependence and the current normal load.
    normal: Option<(NormalLoad, f64)>,
}

impl Coulomb {
    /// A Coulomb law with static limit `fs` and kinetic limit `fk` (N), `0 < fk <= fs`.
    pub fn new(fs: f64, fk: f64) -> Result<Self, FrictionError> {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(FrictionError::OutOfRange {
                parameter: "static_limit",
                value: fs,
                range: "(0, inf) N",
            });
        }
        if !(fk.is_finite() && fk > 0.0 && fk <= fs) {
            return Err(FrictionError::OutOfRange {
                parameter: "kinetic_limit",
                value: fk,
                range: "(0, static_limit] N",
            });
        }
        Ok(Self {
            fs,
            fk,
            committed: StickSlip::Stick,
            trial: StickSlip::Stick,
            normal: None,
        })
    }

    /// A Coulomb law whose limits follow the normal load (`dependence`), starting at normal
    /// load `normal` (N, compressive positive; the limits may start at zero when lifted).
    pub fn load_dependent(dependence: NormalLoad, normal: f64) -> Self {
        Self {
            fs: dependence.static_limit(normal),
            fk: dependence.kinetic_limit(normal),
            committed: StickSlip::Stick,
            trial: StickSlip::Stick,
            normal: Some((dependence, normal)),
        }
    }

    /// `true` when the law is load-dependent and nothing presses the interface together.
    pub fn lifted(&self) -> bool {
        self.normal.is_some_and(|(d, n)| d.lifted(n))
    }

    /// A Coulomb law from the static limit and the ratio `fk = Fk / Fs` in `(0, 1]`.
    pub fn from_ratio(fs: f64, ratio: f64) -> Result<Self, FrictionError> {
        if !(ratio.is_finite() && ratio > 0.0 && ratio <= 1.0) {
            return Err(FrictionError::OutOfRange {
                parameter: "fk",
                value: ratio,
                range: "(0, 1]",
            });
        }
        Self::new(fs, ratio * fs)
    }

    /// The law's answer for a given committed state (pure function of the inputs).
    fn respond(&self, from: StickSlip, input: &FrictionInput) -> FrictionOutput {
        let stick_or_break = |hold: f64| {
            if hold.abs() < self.fs {
                FrictionOutput::rigid(StickSlip::Stick, hold)
            } else {
                let state = StickSlip::slip_towards(hold);
                FrictionOutput::rigid(state, self.fk * state.direction())
            }
        };
        match from {
            StickSlip::Stick => stick_or_break(input.hold_force),
            slip => {
                let dir = slip.direction();
                if input.velocity * dir > 0.0 {
                    FrictionOutput::rigid(slip, self.fk * dir)
                } else {
                    stick_or_break(input.hold_force)
                }
            }
        }
    }
}

impl FrictionLaw for Coulomb {
    fn static_limit(&self) -> f64 {
        self.fs
    }

    fn kinetic_limit(&self) -> f64 {
        self.fk
    }

    fn trial(&mut self, input: &FrictionInput) -> FrictionOutput {
        let out = self.respond(self.committed, input);
        self.trial = out.state;
        out
    }

    fn commit(&mut self) {
        self.committed = self.trial;
    }

    fn revert_to_last_commit(&mut self) {
        self.trial = self.committed;
    }

    fn committed_state(&self) -> StickSlip {
        self.committed
    }

    fn set_committed_state(&mut self, state: StickSlip) {
        self.committed = state;
        self.trial = state;
    }

    fn event_function(&self, input: &FrictionInput) -> f64 {
        match self.committed {
            StickSlip::Stick => self.fs - input.hold_force.abs(),
            slip => slip.direction() * input.velocity,
        }
    }

    fn boxed_clone(&self) -> Box<dyn FrictionLaw> {
        Box::new(self.clone())
    }

    fn name(&self) -> &'static str {
        "coulomb"
    }

    fn set_normal_load(&mut self, normal: f64) {
        if let Some((d, n)) = self.normal.as_mut() {
            *n = normal;
            self.fs = d.static_limit(normal);
            self.fk = d.kinetic_limit(normal);
        }
    }

    fn normal_dependence(&self) -> Option<NormalLoad> {
        self.normal.map(|(d, _)| d)
    }

    fn normal_load(&self) -> Option<f64> {
        self.normal.map(|(_, n)| n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(velocity: f64, hold_force: f64) -> FrictionInput {
        FrictionInput {
            slip: 0.0,
            velocity,
            hold_force,
            dt: 0.0,
        }
    }

    #[test]
    fn sticks_below_static_limit_and_breaks_at_it() {
        let mut law = Coulomb::new(10.0, 8.0).unwrap();
        let out = law.trial(&input(0.0, 9.99));
        assert_eq!(out.state, StickSlip::Stick);
        assert_eq!(out.force, 9.99);
        let out = law.trial(&input(0.0, -10.0));
        assert_eq!(out.state, StickSlip::SlipNegative);
        assert_eq!(out.force, -8.0);
        // Nothing committed yet.
        assert_eq!(law.committed_state(), StickSlip::Stick);
        law.commit();
        assert_eq!(law.committed_state(), StickSlip::SlipNegative);
    }

    #[test]
    fn keeps_slipping_while_velocity_keeps_sign_then_resticks_or_reverses() {
        let mut law = Coulomb::new(10.0, 8.0).unwrap();
        law.set_committed_state(StickSlip::SlipPositive);
        // Moving forward: kinetic force regardless of the holding force.
        assert_eq!(law.trial(&input(1e-3, 50.0)).force, 8.0);
        // Velocity reversed, holding force below Fs: stick.
        let out = law.trial(&input(-1e-9, 3.0));
        assert_eq!(out.state, StickSlip::Stick);
        // Velocity reversed, holding force beyond -Fs: reverse slip.
        let out = law.trial(&input(0.0, -12.0));
        assert_eq!(out.state, StickSlip::SlipNegative);
        law.revert_to_last_commit();
        law.commit();
        assert_eq!(law.committed_state(), StickSlip::SlipPositive);
    }

    #[test]
    fn event_function_changes_sign_at_switches() {
        let mut law = Coulomb::new(10.0, 8.0).unwrap();
        assert!(law.event_function(&input(0.0, 9.0)) > 0.0);
        assert!(law.event_function(&input(0.0, -11.0)) < 0.0);
        law.set_committed_state(StickSlip::SlipNegative);
        assert!(law.event_function(&input(-1.0, 0.0)) > 0.0);
        assert!(law.event_function(&input(1.0, 0.0)) < 0.0);
    }

    #[test]
    fn load_dependent_limits_follow_the_normal_load() {
        let dep = NormalLoad::new(0.2, 0.18, 0.005, 0.0).unwrap();
        let mut law = Coulomb::load_dependent(dep, 1000.0);
        assert_eq!(law.static_limit(), 0.2 * 1000.0 * 0.005);
        // Stuck at 0.9 N m under N = 1000 N ...
        assert_eq!(law.trial(&input(0.0, 0.9)).state, StickSlip::Stick);
        assert!(law.event_function(&input(0.0, 0.9)) > 0.0);
        // ... breaks away at the same moment once N falls to 800 N (limit 0.8 N m).
        law.set_normal_load(800.0);
        assert_eq!(law.kinetic_limit(), 0.18 * 800.0 * 0.005);
        assert!(law.event_function(&input(0.0, 0.9)) < 0.0);
        let out = law.trial(&input(0.0, 0.9));
        assert_eq!(out.state, StickSlip::SlipPositive);
        assert_eq!(out.force, 0.18 * 800.0 * 0.005);
        // Lifted: carries nothing.
        law.set_normal_load(-1.0);
        assert!(law.lifted());
        assert_eq!(law.trial(&input(0.0, 1e-6)).force, 0.0);
        // A fixed-limit law ignores the normal load.
        let mut fixed = Coulomb::new(10.0, 8.0).unwrap();
        let before = fixed.clone();
        fixed.set_normal_load(-5.0);
        assert_eq!(fixed, before);
        assert_eq!(fixed.normal_load(), None);
    }

    #[test]
    fn rejects_non_physical_limits() {
        assert!(Coulomb::new(0.0, 0.0).is_err());
        assert!(Coulomb::new(1.0, 1.5).is_err());
        assert!(Coulomb::from_ratio(1.0, 0.0).is_err());
        assert!(Coulomb::from_ratio(1.0, 1.0).is_ok());
        assert!(Coulomb::new(f64::NAN, 0.5).is_err());
    }
}
