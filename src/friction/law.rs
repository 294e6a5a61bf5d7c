//! The friction-law interface shared by every integrator (reduced-order models, the
//! rapier backend, the multi-rate driver).
//!
//! The design follows OpenSees' uniaxial materials: an integrator proposes a *trial*
//! state (relative slip, slip velocity and the force the interface would have to carry
//! to stay stuck), the law answers with the trial stick/slip state and the interface
//! force, and the integrator *commits* the trial once it has accepted its step (or
//! *reverts* it when the step is rejected, e.g. by an event locator that is bisecting
//! a switching time). No integrator-specific data enters the law, so Coulomb, and later
//! LuGre, Dahl or Iwan, plug into the same joints.
//!
//! Sign convention (see `shared/spec/creak-model.md` section 1): the interface force `F`
//! acts as `-F` on the pin and `+F` on the slider; the relative displacement is
//! `dx = x1 - x2` (pin minus slider). While slipping `F = Fk sign(dx')`; at breakaway the
//! slip direction is the sign of the holding force just before the slip.

use std::fmt::Debug;

/// Whether the interface is stuck or slipping, and in which direction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StickSlip {
    /// The two parts move together; the interface force is the constraint force.
    #[default]
    Stick,
    /// Gross slip with `dx' > 0` (the interface force is `+Fk`).
    SlipPositive,
    /// Gross slip with `dx' < 0` (the interface force is `-Fk`).
    SlipNegative,
}

impl StickSlip {
    /// `+1` / `-1` while slipping, `0` while stuck.
    pub fn direction(self) -> f64 {
        match self {
            StickSlip::Stick => 0.0,
            StickSlip::SlipPositive => 1.0,
            StickSlip::SlipNegative => -1.0,
        }
    }

    /// The slip state whose direction is the sign of `value` (`value` must be non-zero).
    pub fn slip_towards(value: f64) -> Self {
        if value >= 0.0 {
            StickSlip::SlipPositive
        } else {
            StickSlip::SlipNegative
        }
    }

    /// `true` while slipping in either direction.
    pub fn is_slipping(self) -> bool {
        self != StickSlip::Stick
    }
}

/// What an integrator knows about the interface when it asks the law for a trial state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrictionInput {
    /// Relative slip displacement `dx = x1 - x2` (m).
    pub slip: f64,
    /// Relative slip velocity `dx'` (m/s).
    pub velocity: f64,
    /// The force the interface would have to carry to keep the parts stuck (N), with the
    /// sign convention of the module documentation.
    pub hold_force: f64,
    /// Time since the last committed state (s); zero for an instantaneous query. Rate- and
    /// state-dependent laws integrate their internal variables over it.
    pub dt: f64,
}

/// The law's answer to a trial input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionOutput {
    /// Trial stick/slip state.
    pub state: StickSlip,
    /// Interface force (N): the holding force while stuck, the slip force while slipping.
    pub force: f64,
}

/// A friction law with trial / commit state (OpenSees style).
pub trait FrictionLaw: Debug + Send + Sync {
    /// Static (breakaway) friction limit `Fs` (N).
    fn static_limit(&self) -> f64;

    /// Kinetic (sliding) friction limit `Fk` (N).
    fn kinetic_limit(&self) -> f64;

    /// The trial response to `input`, relative to the last committed state. Calling it
    /// again replaces the previous trial; nothing changes until [`FrictionLaw::commit`].
    fn trial(&mut self, input: &FrictionInput) -> FrictionOutput;

    /// Accept the last trial state.
    fn commit(&mut self);

    /// Discard the last trial state and return to the committed one.
    fn revert_to_last_commit(&mut self);

    /// The committed stick/slip state.
    fn committed_state(&self) -> StickSlip;

    /// Force the committed state (used when an integrator places a joint in a known state,
    /// e.g. re-initialising a scene from a quasi-static solution).
    fn set_committed_state(&mut self, state: StickSlip);

    /// Event function for event-locating integrators, evaluated against the *committed*
    /// state: it is positive while that state persists and crosses zero where the law
    /// switches. For Coulomb: stuck, `Fs - |hold_force|`; slipping, `direction * velocity`.
    fn event_function(&self, input: &FrictionInput) -> f64;

    /// A boxed copy, so joints holding `Box<dyn FrictionLaw>` can be cloned.
    fn boxed_clone(&self) -> Box<dyn FrictionLaw>;
}

impl Clone for Box<dyn FrictionLaw> {
    fn clone(&self) -> Self {
        self.boxed_clone()
    }
}
