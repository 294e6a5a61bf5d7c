//! The friction-law interface shared by every integrator (reduced-order models, the
//! rapier backend, the multi-rate driver).
//!
//! The design follows OpenSees' uniaxial materials: an integrator proposes a *trial*
//! state (relative slip, slip velocity and the force the interface would have to carry
//! to stay stuck), the law answers with the trial stick/slip state and the interface
//! force, and the integrator *commits* the trial once it has accepted its step (or
//! *reverts* it when the step is rejected, e.g. by an event locator that is bisecting
//! a switching time). No integrator-specific data enters the law, so Coulomb, Jenkins,
//! Dahl, LuGre and Iwan plug into the same joints (`docs/friction-laws.md`).
//!
//! Sign convention: the interface force `F`
//! acts as `-F` on the pin and `+F` on the slider; the relative displacement is
//! `dx = x1 - x2` (pin minus slider). While slipping `F = Fk sign(dx')`; at breakaway the
//! slip direction is the sign of the holding force just before the slip.

use std::fmt::Debug;

use super::normal_load::NormalLoad;

/// Whether the interface is stuck or slipping, and in which direction.
///
/// For a rigid law `Stick` means no relative motion. For a compliant law it means "not in
/// gross slip": presliding or microslip, the force following the slip history; `Slip*` is
/// the regime in which stored energy is released or the joint yields at its limit (see
/// each law).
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

    /// Slipping towards the sign of `dir` when `slipping`, else stuck.
    pub fn gross(slipping: bool, dir: f64) -> Self {
        if slipping {
            Self::slip_towards(dir)
        } else {
            StickSlip::Stick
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
    /// Consistent tangent `dF / d(slip)` of this trial (N/m) at the trial's `dt`: what an
    /// implicit step linearises the force with. A rigid law reports `+inf` while stuck
    /// and `0` while slipping at a constant force. For a rate-dependent law with
    /// `dt > 0` it includes the rate terms (the step velocity is `d(slip) / dt`), so an
    /// implicit integrator uses it alone; with `dt = 0` it excludes them.
    pub stiffness: f64,
    /// `dF / d(velocity)` at the trial's internal state (N s/m): the viscous part of a
    /// rate-dependent law (LuGre's `sigma1`, `sigma2` terms), zero for rate-independent
    /// laws. An explicit or instantaneous (`dt = 0`) query adds it to `stiffness`.
    pub damping: f64,
}

impl FrictionOutput {
    /// The answer of a rigid-plastic law: `stiffness` `+inf` while stuck (the force is a
    /// constraint force), `0` while slipping (constant slip force); no damping.
    pub fn rigid(state: StickSlip, force: f64) -> Self {
        Self {
            state,
            force,
            stiffness: if state.is_slipping() {
                0.0
            } else {
                f64::INFINITY
            },
            damping: 0.0,
        }
    }
}

/// How a law carries the force before gross slip, which decides how an integrator
/// drives it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Presliding {
    /// No relative motion until breakaway (Coulomb): while stuck the integrator computes
    /// the constraint force that keeps the parts together and passes it as
    /// [`FrictionInput::hold_force`]; the law decides from it.
    Rigid,
    /// The force is a function of the slip history (Jenkins, Dahl, LuGre, Iwan): the
    /// integrator imposes the slip ([`FrictionInput::slip`], over [`FrictionInput::dt`])
    /// and takes the force and its tangent from the law; `hold_force` is ignored.
    Compliant {
        /// Tangent of the virgin (unloaded) law, N/m: the presliding stiffness.
        stiffness: f64,
    },
}

impl Presliding {
    /// `true` for [`Presliding::Compliant`].
    pub fn is_compliant(self) -> bool {
        matches!(self, Presliding::Compliant { .. })
    }
}

impl FrictionInput {
    /// A displacement-driven input for a compliant law: the trial `slip` reached over
    /// `dt` from the committed slip (`velocity` is used only when `dt = 0`).
    pub fn displacement(slip: f64, velocity: f64, dt: f64) -> Self {
        Self {
            slip,
            velocity,
            hold_force: 0.0,
            dt,
        }
    }

    /// The slip velocity a compliant law integrates with, from the committed slip: the
    /// step's mean velocity `(slip - committed_slip) / dt` when `dt > 0`, else
    /// [`FrictionInput::velocity`].
    pub fn step_velocity(&self, committed_slip: f64) -> f64 {
        if self.dt > 0.0 {
            (self.slip - committed_slip) / self.dt
        } else {
            self.velocity
        }
    }

    /// The direction of motion from the committed slip: the sign of the slip increment,
    /// or of the velocity when the slip does not change; `0` at rest.
    pub fn motion(&self, committed_slip: f64) -> f64 {
        let d = self.slip - committed_slip;
        let s = if d != 0.0 { d } else { self.velocity };
        if s > 0.0 {
            1.0
        } else if s < 0.0 {
            -1.0
        } else {
            0.0
        }
    }
}

/// A friction law with trial / commit state (OpenSees style).
///
/// Two kinds of laws share the trait ([`FrictionLaw::presliding`]): *rigid* ones
/// (Coulomb), which an integrator drives with the holding force, and *compliant* ones
/// (Jenkins, Dahl, LuGre, Iwan), which it drives with the slip. In both, the law alone
/// decides the stick/slip regime, and tells an event-locating integrator where it
/// changes ([`FrictionLaw::event_function`], [`FrictionLaw::reversal_function`]).
pub trait FrictionLaw: Debug + Send + Sync {
    /// Static (breakaway) friction limit `Fs` (N): the largest force before gross slip.
    fn static_limit(&self) -> f64;

    /// Kinetic (sliding) friction limit `Fk` (N): the force in gross slip. A law whose
    /// kinetic limit is below its static limit releases stored energy at breakaway (a
    /// creak event); one with equal limits yields at constant force.
    fn kinetic_limit(&self) -> f64;

    /// The trial response to `input`, relative to the last committed state. Calling it
    /// again replaces the previous trial; nothing changes until [`FrictionLaw::commit`].
    /// Rigid laws read `hold_force` (and `velocity` while slipping); compliant laws read
    /// `slip`, `dt` and (with `dt = 0`) `velocity`, see [`FrictionInput::step_velocity`].
    fn trial(&mut self, input: &FrictionInput) -> FrictionOutput;

    /// Accept the last trial state.
    fn commit(&mut self);

    /// Discard the last trial state and return to the committed one.
    fn revert_to_last_commit(&mut self);

    /// The committed stick/slip state.
    fn committed_state(&self) -> StickSlip;

    /// Force the committed state (used when an integrator places a joint in a known state,
    /// e.g. re-initialising a scene from a quasi-static solution). Compliant laws keep
    /// their internal state and only end (`Stick`) or start gross slip.
    fn set_committed_state(&mut self, state: StickSlip);

    /// Event function for event-locating integrators, evaluated against the *committed*
    /// state: it is positive while that state persists and crosses zero where the law
    /// switches regime. Stuck, it is a force margin (N): Coulomb `Fs - |hold_force|`;
    /// slipping, a velocity (m/s): `direction * velocity`. Each law documents its own.
    /// `f64::INFINITY` means no regime change can end the committed state.
    fn event_function(&self, input: &FrictionInput) -> f64;

    /// A boxed copy, so joints holding `Box<dyn FrictionLaw>` can be cloned.
    fn boxed_clone(&self) -> Box<dyn FrictionLaw>;

    /// How the law carries force before gross slip (default: rigid).
    fn presliding(&self) -> Presliding {
        Presliding::Rigid
    }

    /// For laws with memory of the loading branch (Dahl, LuGre, Iwan): `branch * velocity`
    /// (m/s), whose zero is a velocity reversal that starts a new hysteresis branch (the
    /// tangent jumps there, so an event-locating integrator must stop at it). `None`
    /// when the law has no branch (rigid laws; a compliant law never moved).
    fn reversal_function(&self, _input: &FrictionInput) -> Option<f64> {
        None
    }

    /// The committed slip a compliant law measures increments from (`None` for a rigid
    /// law, which does not track it).
    fn committed_slip(&self) -> Option<f64> {
        None
    }

    /// The committed interface force of a compliant law (`None` for a rigid law, whose
    /// force while stuck is the integrator's constraint force).
    fn committed_force(&self) -> Option<f64> {
        None
    }

    /// Back to the virgin state (unloaded, stuck, no memory).
    fn reset(&mut self) {
        self.set_committed_state(StickSlip::Stick);
    }

    /// The law's short name (`coulomb`, `jenkins`, `dahl`, `lugre`, `iwan`).
    fn name(&self) -> &'static str {
        "custom"
    }

    /// The current normal load `N` through the interface (N, compressive positive) for a
    /// law whose limits depend on it ([`FrictionLaw::normal_dependence`]): its static and
    /// kinetic limits become `mu N_eff r` ([`NormalLoad`]) for the following trials and
    /// event functions. Like the holding force, `N` is an input, not committed state: an
    /// integrator sets it wherever it evaluates the law (a stuck interface breaks away
    /// when its demand grows or when its normal load falls). Laws with fixed limits
    /// ignore it (the default), so they answer bit-identically with or without it.
    fn set_normal_load(&mut self, _normal: f64) {}

    /// How the limits depend on the normal load; `None` (the default) for fixed limits.
    fn normal_dependence(&self) -> Option<NormalLoad> {
        None
    }

    /// The normal load last given by [`FrictionLaw::set_normal_load`] (`None` for fixed
    /// limits).
    fn normal_load(&self) -> Option<f64> {
        None
    }
}

impl Clone for Box<dyn FrictionLaw> {
    fn clone(&self) -> Self {
        self.boxed_clone()
    }
}
