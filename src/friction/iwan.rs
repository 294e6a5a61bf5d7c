//! Segalman's four-parameter Iwan model, integrated exactly over its continuum of
//! Jenkins elements.

use super::compliant::{CompliantLaw, Memory, Track};
use super::law::{FrictionInput, FrictionOutput, StickSlip};
use super::stretch::Stretch;
use super::{check, FrictionError};

/// Iwan's internal state.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Slip, force, branch; gross slip is macroslip.
    track: Track,
    /// The elements' stretches.
    stretch: Stretch,
}

fn virgin(phi_max: f64) -> State {
    State {
        track: Track::default(),
        stretch: Stretch::zero(phi_max),
    }
}

/// Iwan model with Segalman's density
/// `rho(phi) = R phi^chi [H(phi) - H(phi - phi_max)] + S delta(phi - phi_max)` of
/// Jenkins elements (unit spring, slider breaking at a stretch `phi`), from the joint
/// parameters `F_S` (macroslip force), `K_T` (stiffness), `chi` (`-1 < chi <= 0`) and
/// `beta` (`S` over the continuous part's stiffness):
/// `phi_max = F_S (1 + beta) / (K_T (beta + c))`, `R = F_S (chi + 1) / (phi_max^(chi+2)
/// (beta + c))`, `S = F_S beta / (phi_max (beta + c))`, `c = (chi + 1) / (chi + 2)`.
///
/// The continuum is not discretised: the elements' stretches form a piecewise-affine
/// function of `phi` (one piece per remembered reversal), moved and clipped exactly,
/// and the force is its closed-form integral against the density. So the virgin curve
/// is exactly `K_T u - R u^(chi+2) / ((chi+1)(chi+2))` and the microslip dissipation
/// per cycle exactly `4 R u0^(chi+3) / ((chi+2)(chi+3))`, to round-off.
///
/// Regimes: `Stick` is microslip (some elements hold); macroslip
/// ([`StickSlip::SlipPositive`]/`SlipNegative`) starts when the last element (`phi_max`)
/// breaks, at `F = F_S`, and lasts while the slip goes on in that direction. During
/// macroslip every slider holds `fk` times its strength, so the force is `fk F_S`:
/// `fk = 1` (the default, Segalman's model) yields at constant force; `fk < 1` drops the
/// force at breakaway (a creak event). Event function: microslip,
/// `K_T (phi_max - |s(phi_max) + dx|)` (N), the last element's margin; macroslip,
/// `d * velocity`. Reversal function: `branch * velocity`.
#[derive(Clone, Debug, PartialEq)]
pub struct Iwan {
    fs: f64,
    kt: f64,
    chi: f64,
    beta: f64,
    fk: f64,
    phi_max: f64,
    r: f64,
    s: f64,
    mem: Memory<State>,
}

impl Iwan {
    /// Segalman's model from `F_S > 0` (N), `K_T > 0` (N/m), `chi` in `(-1, 0]` and
    /// `beta >= 0`; no kinetic drop (`fk = 1`).
    pub fn new(fs: f64, kt: f64, chi: f64, beta: f64) -> Result<Self, FrictionError> {
        check("fs", fs, "(0, inf) N", |v| v > 0.0)?;
        check("kt", kt, "(0, inf) N/m", |v| v > 0.0)?;
        check("chi", chi, "(-1, 0]", |v| v > -1.0 && v <= 0.0)?;
        check("beta", beta, "[0, inf)", |v| v >= 0.0)?;
        let c = (chi + 1.0) / (chi + 2.0);
        let phi_max = fs * (1.0 + beta) / (kt * (beta + c));
        let r = fs * (chi + 1.0) / (phi_max.powf(chi + 2.0) * (beta + c));
        let s = fs / phi_max * beta / (beta + c);
        Ok(Self {
            fs,
            kt,
            chi,
            beta,
            fk: 1.0,
            phi_max,
            r,
            s,
            mem: Memory::new(virgin(phi_max)),
        })
    }

    /// The kinetic ratio `fk` in `(0, 1]`: the force in macroslip is `fk F_S`.
    pub fn with_kinetic_ratio(mut self, fk: f64) -> Result<Self, FrictionError> {
        check("fk", fk, "(0, 1]", |v| v > 0.0 && v <= 1.0)?;
        self.fk = fk;
        Ok(self)
    }

    /// Break displacement of the strongest element, `phi_max` (m): macroslip starts at
    /// this slip on the virgin curve.
    pub fn phi_max(&self) -> f64 {
        self.phi_max
    }

    /// Coefficient `R` of the continuous density (N m^(-chi-2)).
    pub fn density_coefficient(&self) -> f64 {
        self.r
    }

    /// Point mass `S` of the density at `phi_max` (N/m).
    pub fn point_mass(&self) -> f64 {
        self.s
    }

    /// Joint stiffness `K_T` (N/m).
    pub fn stiffness(&self) -> f64 {
        self.kt
    }

    /// `chi`.
    pub fn chi(&self) -> f64 {
        self.chi
    }

    /// `beta`.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Number of affine pieces of the committed stretch profile (the loading memory).
    pub fn memory(&self) -> usize {
        self.mem.committed.stretch.len()
    }

    /// Closed-form virgin (backbone) curve `F(u)`, odd in `u`.
    pub fn backbone(&self, u: f64) -> f64 {
        let a = u.abs();
        let f = if a >= self.phi_max {
            self.fs
        } else {
            let e = self.chi + 2.0;
            self.kt * a - self.r * a.powf(e) / ((self.chi + 1.0) * e)
        };
        f.copysign(u)
    }

    /// Closed-form dissipation per cycle at slip amplitude `u0` (J), microslip
    /// (`u0 < phi_max`, Masing): `4 R u0^(chi+3) / ((chi+2)(chi+3))`; beyond, with
    /// `fk = 1`: `4 F_S u0 - 8 F_S phi_max + 8 int_0^phi_max F dphi` of the backbone.
    pub fn dissipation_per_cycle(&self, u0: f64) -> f64 {
        let (c, p) = (self.chi, self.phi_max);
        if u0 < p {
            4.0 * self.r * u0.powf(c + 3.0) / ((c + 2.0) * (c + 3.0))
        } else {
            let area = 0.5 * self.kt * p * p
                - self.r * p.powf(c + 3.0) / ((c + 1.0) * (c + 2.0) * (c + 3.0));
            4.0 * self.fs * u0 - 8.0 * self.fs * p + 8.0 * area
        }
    }
}

impl CompliantLaw for Iwan {
    type State = State;

    fn memory(&self) -> &Memory<State> {
        &self.mem
    }

    fn memory_mut(&mut self) -> &mut Memory<State> {
        &mut self.mem
    }

    fn respond(&self, input: &FrictionInput) -> (State, FrictionOutput) {
        let c = &self.mem.committed;
        let d = input.motion(c.track.slip);
        let macroslip = |dir: f64, stretch: Stretch, force: f64| {
            let track = Track {
                slip: input.slip,
                force,
                branch: dir,
                regime: StickSlip::slip_towards(dir),
            };
            let out = FrictionOutput {
                state: track.regime,
                force,
                stiffness: 0.0,
                damping: 0.0,
            };
            (State { track, stretch }, out)
        };
        let gross = c.track.regime.direction();
        if gross != 0.0 && d == gross {
            return macroslip(d, c.stretch.clone(), c.track.force);
        }
        let moved = c.stretch.moved(input.slip - c.track.slip);
        let last = moved.last();
        if d != 0.0 && last.abs() >= self.phi_max {
            let dir = last.signum();
            let stretch = Stretch::line(self.phi_max, dir * self.fk);
            let force = stretch.force(self.chi, self.r, self.s);
            return macroslip(dir, stretch, force);
        }
        let force = moved.force(self.chi, self.r, self.s);
        let branch = if d != 0.0 { d } else { c.track.branch };
        let along = if branch != 0.0 { branch } else { 1.0 };
        let stiffness = moved.tangent(self.chi, self.r, self.s, along);
        let track = Track {
            slip: input.slip,
            force,
            branch,
            regime: StickSlip::Stick,
        };
        let out = FrictionOutput {
            state: StickSlip::Stick,
            force,
            stiffness,
            damping: 0.0,
        };
        (
            State {
                track,
                stretch: moved,
            },
            out,
        )
    }

    fn track(state: &State) -> Track {
        state.track
    }

    fn with_regime(&self, state: &State, regime: StickSlip) -> State {
        let mut s = state.clone();
        s.track.regime = regime;
        if regime.is_slipping() {
            let dir = regime.direction();
            s.stretch = Stretch::line(self.phi_max, dir * self.fk);
            s.track.force = s.stretch.force(self.chi, self.r, self.s);
            s.track.branch = dir;
        }
        s
    }

    fn virgin(&self) -> State {
        virgin(self.phi_max)
    }

    fn limits(&self) -> (f64, f64) {
        (self.fs, self.fk * self.fs)
    }

    fn rest_stiffness(&self) -> f64 {
        self.kt
    }

    fn regime_event(&self, input: &FrictionInput) -> f64 {
        let c = &self.mem.committed;
        let t = c.track;
        if t.regime.is_slipping() {
            t.regime.direction() * input.step_velocity(t.slip)
        } else {
            self.kt * (self.phi_max - (c.stretch.last() + input.slip - t.slip).abs())
        }
    }

    fn law_name(&self) -> &'static str {
        "iwan"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::FrictionLaw;

    #[test]
    fn parameters_invert_to_the_joint_stiffness_and_macroslip_force() {
        for (chi, beta) in [(-0.5, 0.1), (0.0, 0.0), (-0.9, 3.0)] {
            let i = Iwan::new(100.0, 1e6, chi, beta).unwrap();
            let (p, r, s) = (i.phi_max(), i.density_coefficient(), i.point_mass());
            let kt = r * p.powf(chi + 1.0) / (chi + 1.0) + s;
            let fs = r * p.powf(chi + 2.0) / (chi + 2.0) + s * p;
            assert!((kt / 1e6 - 1.0).abs() < 1e-13);
            assert!((fs / 100.0 - 1.0).abs() < 1e-13);
            assert!((s / (r * p.powf(chi + 1.0) / (chi + 1.0)) - beta).abs() < 1e-13);
        }
    }

    #[test]
    fn tangent_is_kt_at_rest_and_after_a_reversal() {
        let mut i = Iwan::new(100.0, 1e6, -0.5, 0.1).unwrap();
        let out = i.trial(&FrictionInput::displacement(1e-18, 0.0, 0.0));
        assert!((out.stiffness - 1e6).abs() < 1e-6 * 1e6);
        i.trial(&FrictionInput::displacement(5e-5, 0.0, 0.0));
        i.commit();
        let back = i.trial(&FrictionInput::displacement(5e-5 - 1e-12, 0.0, 0.0));
        assert!(
            (back.stiffness - 1e6).abs() < 1e-3 * 1e6,
            "{}",
            back.stiffness
        );
    }

    #[test]
    fn repeated_cycles_keep_the_memory_bounded() {
        let mut i = Iwan::new(100.0, 1e6, -0.5, 0.1).unwrap();
        let p = i.phi_max();
        for k in 0..2000 {
            let phase = 2.0 * std::f64::consts::PI * k as f64 / 37.0;
            i.trial(&FrictionInput::displacement(
                0.5 * p * phase.sin(),
                0.0,
                0.0,
            ));
            i.commit();
            assert!(i.memory() <= 4, "step {k}: {} pieces", i.memory());
        }
        // Nested reversals are remembered, then wiped out by a larger excursion.
        for u in [0.6, -0.4, 0.3, -0.2, 0.1] {
            i.trial(&FrictionInput::displacement(u * p, 0.0, 0.0));
            i.commit();
        }
        let nested = i.memory();
        i.trial(&FrictionInput::displacement(0.9 * p, 0.0, 0.0));
        i.commit();
        assert!(
            nested >= 5 && i.memory() <= 2,
            "{nested} then {}",
            i.memory()
        );
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(Iwan::new(-1.0, 1.0, -0.5, 0.1).is_err());
        assert!(Iwan::new(1.0, 0.0, -0.5, 0.1).is_err());
        assert!(Iwan::new(1.0, 1.0, -1.0, 0.1).is_err());
        assert!(Iwan::new(1.0, 1.0, 0.1, 0.1).is_err());
        assert!(Iwan::new(1.0, 1.0, -0.5, -0.1).is_err());
        assert!(Iwan::new(1.0, 1.0, -0.5, 0.1)
            .unwrap()
            .with_kinetic_ratio(1.2)
            .is_err());
    }
}
