//! Dahl's friction law, integrated in closed form along the slip.

use super::compliant::{CompliantLaw, Memory, Track};
use super::law::{FrictionInput, FrictionOutput, StickSlip};
use super::{check, FrictionError};

/// Dahl: `dF/dx = sigma0 |1 - (F/Fc) sgn(v)|^alpha sgn(1 - (F/Fc) sgn(v))`.
///
/// Rate-independent: the force depends on the slip path, not on time. Along a branch of
/// direction `d` the variable `w = 1 - d F / Fc` obeys `dw/ds = -w^alpha` with
/// `s = sigma0 |dx| / Fc`, which integrates exactly: `w = w0 exp(-s)` for `alpha = 1`,
/// `w = (w0^(1-alpha) - (1-alpha) s)^(1/(1-alpha))` (clipped at 0) for `alpha < 1`,
/// `w = (w0^(1-alpha) + (alpha-1) s)^(-1/(alpha-1))` for `alpha > 1`. Each trial is
/// that closed form over the slip increment, so the discretisation adds no error.
///
/// Regimes: there is no breakaway and no force drop; the force approaches `Fc`
/// (asymptotically for `alpha >= 1`; at a finite slip for `alpha < 1`, after which the
/// law is in [`StickSlip::SlipPositive`]/`SlipNegative` at `F = d Fc`). Otherwise the
/// state is `Stick` (presliding). Event function: stuck, `alpha < 1`, the force-scaled
/// slip left to the limit along the motion, `Fc w0^(1-alpha) / (1-alpha) - sigma0 |dx|`
/// (N); stuck, `alpha >= 1`, `+inf`; at the limit, `d * velocity`. Reversal function:
/// `branch * velocity`. The state is the slip, the force and the branch direction.
#[derive(Clone, Debug, PartialEq)]
pub struct Dahl {
    fc: f64,
    sigma0: f64,
    alpha: f64,
    mem: Memory<Track>,
}

impl Dahl {
    /// Dahl with limit force `fc` (N, `> 0`), rest stiffness `sigma0` (N/m, `> 0`) and
    /// shape exponent `alpha` (`(0, 10]`; 1 is the classic law).
    pub fn new(fc: f64, sigma0: f64, alpha: f64) -> Result<Self, FrictionError> {
        check("fc", fc, "(0, inf) N", |v| v > 0.0)?;
        check("sigma0", sigma0, "(0, inf) N/m", |v| v > 0.0)?;
        check("alpha", alpha, "(0, 10]", |v| v > 0.0 && v <= 10.0)?;
        Ok(Self {
            fc,
            sigma0,
            alpha,
            mem: Memory::new(Track::default()),
        })
    }

    /// Closed-form dissipation per cycle of the steady symmetric loop of slip amplitude
    /// `x0` (J), `alpha = 1` only: `(4 Fc^2 / sigma0) (s - tanh s)`, `s = sigma0 x0 / Fc`
    /// (turning force `Fc tanh s`). `None` for other exponents.
    pub fn dissipation_per_cycle(&self, x0: f64) -> Option<f64> {
        (self.alpha == 1.0).then(|| {
            let s = self.sigma0 * x0 / self.fc;
            4.0 * self.fc * self.fc / self.sigma0 * (s - s.tanh())
        })
    }

    /// `w` after a normalised slip `s >= 0` along the branch, from `w0 >= 0`.
    fn advance(&self, w0: f64, s: f64) -> f64 {
        let a = self.alpha;
        if s == 0.0 {
            w0
        } else if a == 1.0 {
            w0 * (-s).exp()
        } else if a < 1.0 {
            let p = 1.0 - a;
            (w0.powf(p) - p * s).max(0.0).powf(1.0 / p)
        } else {
            let q = a - 1.0;
            if w0 == 0.0 {
                0.0
            } else {
                (w0.powf(-q) + q * s).powf(-1.0 / q)
            }
        }
    }
}

impl CompliantLaw for Dahl {
    type State = Track;

    fn memory(&self) -> &Memory<Track> {
        &self.mem
    }

    fn memory_mut(&mut self) -> &mut Memory<Track> {
        &mut self.mem
    }

    fn respond(&self, input: &FrictionInput) -> (Track, FrictionOutput) {
        let c = self.mem.committed;
        let dx = input.slip - c.slip;
        let d = input.motion(c.slip);
        let dir = if d != 0.0 { d } else { c.branch };
        let w0 = (1.0 - dir * c.force / self.fc).max(0.0);
        let w = self.advance(w0, self.sigma0 * dx.abs() / self.fc);
        let force = if dx == 0.0 {
            c.force
        } else {
            dir * self.fc * (1.0 - w)
        };
        let state = Track {
            slip: input.slip,
            force,
            branch: dir,
            regime: StickSlip::gross(d != 0.0 && w == 0.0, dir),
        };
        let tangent = if dir == 0.0 { 1.0 } else { w.powf(self.alpha) };
        let out = FrictionOutput {
            state: state.regime,
            force,
            stiffness: self.sigma0 * tangent,
            damping: 0.0,
        };
        (state, out)
    }

    fn track(state: &Track) -> Track {
        *state
    }

    fn with_regime(&self, state: &Track, regime: StickSlip) -> Track {
        let mut s = *state;
        s.regime = regime;
        if regime.is_slipping() {
            s.branch = regime.direction();
            s.force = s.branch * self.fc;
        }
        s
    }

    fn virgin(&self) -> Track {
        Track::default()
    }

    fn limits(&self) -> (f64, f64) {
        (self.fc, self.fc)
    }

    fn rest_stiffness(&self) -> f64 {
        self.sigma0
    }

    fn regime_event(&self, input: &FrictionInput) -> f64 {
        let c = self.mem.committed;
        if c.regime.is_slipping() {
            return c.branch * input.step_velocity(c.slip);
        }
        if self.alpha >= 1.0 {
            return f64::INFINITY;
        }
        let d = input.motion(c.slip);
        let dir = if d != 0.0 { d } else { c.branch };
        let w0 = (1.0 - dir * c.force / self.fc).max(0.0);
        let p = 1.0 - self.alpha;
        self.fc * w0.powf(p) / p - self.sigma0 * (input.slip - c.slip).abs()
    }

    fn law_name(&self) -> &'static str {
        "dahl"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::FrictionLaw;

    #[test]
    fn virgin_curve_and_tangent() {
        let mut d = Dahl::new(2.0, 1e4, 1.0).unwrap();
        let out = d.trial(&FrictionInput::displacement(3e-4, 0.0, 0.0));
        let exact = 2.0 * (1.0 - (-1e4 * 3e-4 / 2.0f64).exp());
        assert!((out.force - exact).abs() < 1e-15);
        assert!((out.stiffness - 1e4 * (1.0 - exact / 2.0)).abs() < 1e-9);
        assert_eq!(out.state, StickSlip::Stick);
        assert_eq!(d.event_function(&FrictionInput::default()), f64::INFINITY);
    }

    #[test]
    fn sub_unit_exponent_reaches_the_limit_at_a_finite_slip() {
        let mut d = Dahl::new(1.0, 1.0, 0.5).unwrap();
        // w = (1 - s/2)^2 reaches 0 at s = 2.
        let e = d.event_function(&FrictionInput::displacement(1.9, 0.0, 0.0));
        assert!((e - 0.1).abs() < 1e-12);
        let out = d.trial(&FrictionInput::displacement(2.5, 0.0, 0.0));
        assert_eq!(out.state, StickSlip::SlipPositive);
        assert_eq!(out.force, 1.0);
        d.commit();
        assert!(d.event_function(&FrictionInput::displacement(2.4, 0.0, 1.0)) < 0.0);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(Dahl::new(0.0, 1.0, 1.0).is_err());
        assert!(Dahl::new(1.0, -1.0, 1.0).is_err());
        assert!(Dahl::new(1.0, 1.0, 0.0).is_err());
        assert!(Dahl::new(1.0, 1.0, f64::NAN).is_err());
    }
}
