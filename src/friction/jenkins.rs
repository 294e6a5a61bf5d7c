//! The Jenkins element: a Coulomb slider in series with a tangential spring.

use super::compliant::{CompliantLaw, Memory, Track};
use super::coulomb::Coulomb;
use super::law::{FrictionInput, FrictionLaw, FrictionOutput, StickSlip};
use super::{check, FrictionError};

/// The Jenkins element's internal state.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct State {
    /// Slip across the element (spring plus slider), force, the slider's regime; no
    /// branch memory.
    track: Track,
    /// Slider position, m.
    slider: f64,
}

/// Spring `k` in series with a Coulomb slider (`Fs`, `Fk`): the force is
/// `k (slip - slider)`; the slider moves when the spring force reaches `Fs` and then
/// holds the force at `Fk` while the slip goes on in the same direction. The stick/slip
/// decision is the Coulomb law's, fed with the spring force as its holding force, so the
/// element behaves exactly as Coulomb behind a spring.
///
/// Compliant, presliding stiffness `k`. Event function: Coulomb's, with the holding force
/// `k (slip - slider)` of the committed slider. No reversal function (a reversal while
/// stuck does not change the spring; one while slipping ends the slip, an event).
#[derive(Clone, Debug, PartialEq)]
pub struct Jenkins {
    slider: Coulomb,
    k: f64,
    mem: Memory<State>,
}

impl Jenkins {
    /// A Jenkins element of stiffness `k` (N/m, `> 0`) and slider `slider`.
    pub fn new(slider: Coulomb, k: f64) -> Result<Self, FrictionError> {
        check("k", k, "(0, inf) N/m", |v| v > 0.0)?;
        Ok(Self {
            slider,
            k,
            mem: Memory::new(State::default()),
        })
    }

    /// The spring stiffness (N/m).
    pub fn stiffness(&self) -> f64 {
        self.k
    }

    /// Closed-form dissipation per cycle of the steady loop of slip amplitude `x0` (J):
    /// zero while `k x0 <= Fs`, or once the slider no longer slips back
    /// (`2 k x0 < Fk + Fs`); otherwise `4 Fk x0 - (3 Fk - Fs)(Fk + Fs) / k`
    /// (`4 Fs (x0 - Fs / k)` for `Fk = Fs`).
    pub fn dissipation_per_cycle(&self, x0: f64) -> f64 {
        let (fs, fk, k) = (self.static_limit(), self.kinetic_limit(), self.k);
        if k * x0 <= fs || 2.0 * k * x0 < fk + fs {
            0.0
        } else {
            4.0 * fk * x0 - (3.0 * fk - fs) * (fk + fs) / k
        }
    }

    /// The slider's committed position (m).
    pub fn slider_position(&self) -> f64 {
        self.mem.committed.slider
    }

    /// The Coulomb slider in the committed regime.
    fn rule(&self) -> Coulomb {
        let mut c = self.slider.clone();
        c.set_committed_state(self.mem.committed.track.regime);
        c
    }

    fn hold(&self, input: &FrictionInput) -> FrictionInput {
        FrictionInput {
            slip: self.mem.committed.slider,
            velocity: input.step_velocity(self.mem.committed.track.slip),
            hold_force: self.k * (input.slip - self.mem.committed.slider),
            dt: input.dt,
        }
    }
}

impl CompliantLaw for Jenkins {
    type State = State;

    fn memory(&self) -> &Memory<State> {
        &self.mem
    }

    fn memory_mut(&mut self) -> &mut Memory<State> {
        &mut self.mem
    }

    fn respond(&self, input: &FrictionInput) -> (State, FrictionOutput) {
        let out = self.rule().trial(&self.hold(input));
        let (slider, stiffness) = if out.state.is_slipping() {
            (input.slip - out.force / self.k, 0.0)
        } else {
            (self.mem.committed.slider, self.k)
        };
        let track = Track {
            slip: input.slip,
            force: out.force,
            branch: 0.0,
            regime: out.state,
        };
        let state = State { track, slider };
        let out = FrictionOutput {
            state: out.state,
            force: out.force,
            stiffness,
            damping: 0.0,
        };
        (state, out)
    }

    fn track(state: &State) -> Track {
        state.track
    }

    fn with_regime(&self, state: &State, regime: StickSlip) -> State {
        let mut s = *state;
        s.track.regime = regime;
        if regime.is_slipping() {
            s.track.force = self.slider.kinetic_limit() * regime.direction();
            s.slider = s.track.slip - s.track.force / self.k;
        }
        s
    }

    fn virgin(&self) -> State {
        State::default()
    }

    fn limits(&self) -> (f64, f64) {
        (self.slider.static_limit(), self.slider.kinetic_limit())
    }

    fn rest_stiffness(&self) -> f64 {
        self.k
    }

    fn regime_event(&self, input: &FrictionInput) -> f64 {
        self.rule().event_function(&self.hold(input))
    }

    fn law_name(&self) -> &'static str {
        "jenkins"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drive(law: &mut Jenkins, slip: f64) -> FrictionOutput {
        let out = law.trial(&FrictionInput::displacement(slip, 0.0, 1e-3));
        law.commit();
        out
    }

    #[test]
    fn elastic_then_slips_at_fs_and_holds_fk() {
        let mut j = Jenkins::new(Coulomb::new(10.0, 8.0).unwrap(), 1e3).unwrap();
        let out = drive(&mut j, 5e-3);
        assert_eq!(out.state, StickSlip::Stick);
        assert_eq!(out.force, 5.0);
        assert_eq!(out.stiffness, 1e3);
        // Crossing Fs / k = 1e-2: the slider jumps to hold Fk.
        let out = drive(&mut j, 1.2e-2);
        assert_eq!(out.state, StickSlip::SlipPositive);
        assert_eq!(out.force, 8.0);
        assert_eq!(out.stiffness, 0.0);
        assert!((j.slider_position() - (1.2e-2 - 8e-3)).abs() < 1e-15);
        // Reversal: stuck again, unloading along the spring.
        let out = drive(&mut j, 1.1e-2);
        assert_eq!(out.state, StickSlip::Stick);
        assert!((out.force - 7.0).abs() < 1e-12);
    }

    #[test]
    fn event_function_is_the_spring_force_margin() {
        let j = Jenkins::new(Coulomb::new(10.0, 10.0).unwrap(), 1e3).unwrap();
        let e = |u: f64| j.event_function(&FrictionInput::displacement(u, 0.0, 0.0));
        assert!(e(9.9e-3) > 0.0);
        assert!(e(1.01e-2) < 0.0);
        assert!(e(-1.01e-2) < 0.0);
        assert!(Jenkins::new(Coulomb::new(1.0, 1.0).unwrap(), -1.0).is_err());
    }
}
