//! The shared trial / commit machinery of the compliant laws.

use std::fmt::Debug;

use super::law::{FrictionInput, FrictionLaw, FrictionOutput, Presliding, StickSlip};

/// The committed and the trial internal state of a compliant law.
#[derive(Clone, Debug, PartialEq)]
pub struct Memory<S> {
    /// The last committed state.
    pub committed: S,
    /// The last trial state (equal to `committed` after a commit or a revert).
    pub trial: S,
}

impl<S: Clone> Memory<S> {
    /// Both states set to `state`.
    pub fn new(state: S) -> Self {
        Self {
            committed: state.clone(),
            trial: state,
        }
    }

    fn set(&mut self, state: S) {
        self.trial.clone_from(&state);
        self.committed = state;
    }
}

/// What the state of every compliant law records besides its internal variables.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Track {
    /// Slip (m).
    pub slip: f64,
    /// Force (N).
    pub force: f64,
    /// Direction of the current hysteresis branch: `+-1`, `0` before any motion or for a
    /// law without branch memory.
    pub branch: f64,
    /// The regime.
    pub regime: StickSlip,
}

/// A compliant friction law described by its internal state and a pure response
/// function; every `CompliantLaw` is a [`FrictionLaw`] (blanket implementation), with
/// trial / commit / revert, the committed-state accessors and the reversal function
/// derived from these methods. [`super::Jenkins`], [`super::Dahl`], [`super::LuGre`] and
/// [`super::Iwan`] are built this way.
pub trait CompliantLaw: Clone + Debug + Send + Sync + 'static {
    /// The internal state carried through trial / commit.
    type State: Clone + Debug + PartialEq + Send + Sync;

    /// The law's committed and trial states.
    fn memory(&self) -> &Memory<Self::State>;

    /// Mutable access to the states.
    fn memory_mut(&mut self) -> &mut Memory<Self::State>;

    /// The trial state and answer for `input`, from the committed state (pure).
    fn respond(&self, input: &FrictionInput) -> (Self::State, FrictionOutput);

    /// Slip, force, branch and regime of a state.
    fn track(state: &Self::State) -> Track;

    /// The state `state` with its regime forced to `regime` (see
    /// [`FrictionLaw::set_committed_state`]).
    fn with_regime(&self, state: &Self::State, regime: StickSlip) -> Self::State;

    /// The virgin state.
    fn virgin(&self) -> Self::State;

    /// `(Fs, Fk)`: the breakaway force and the force in gross slip (N).
    fn limits(&self) -> (f64, f64);

    /// The virgin tangent (N/m).
    fn rest_stiffness(&self) -> f64;

    /// The event function of [`FrictionLaw::event_function`].
    fn regime_event(&self, input: &FrictionInput) -> f64;

    /// The law's short name.
    fn law_name(&self) -> &'static str;
}

impl<L: CompliantLaw> FrictionLaw for L {
    fn static_limit(&self) -> f64 {
        self.limits().0
    }

    fn kinetic_limit(&self) -> f64 {
        self.limits().1
    }

    fn trial(&mut self, input: &FrictionInput) -> FrictionOutput {
        let (state, out) = self.respond(input);
        self.memory_mut().trial = state;
        out
    }

    fn commit(&mut self) {
        let m = self.memory_mut();
        m.committed.clone_from(&m.trial);
    }

    fn revert_to_last_commit(&mut self) {
        let m = self.memory_mut();
        m.trial.clone_from(&m.committed);
    }

    fn committed_state(&self) -> StickSlip {
        Self::track(&self.memory().committed).regime
    }

    fn set_committed_state(&mut self, state: StickSlip) {
        let s = self.with_regime(&self.memory().committed, state);
        self.memory_mut().set(s);
    }

    fn event_function(&self, input: &FrictionInput) -> f64 {
        self.regime_event(input)
    }

    fn boxed_clone(&self) -> Box<dyn FrictionLaw> {
        Box::new(self.clone())
    }

    fn presliding(&self) -> Presliding {
        Presliding::Compliant {
            stiffness: self.rest_stiffness(),
        }
    }

    fn reversal_function(&self, input: &FrictionInput) -> Option<f64> {
        let t = Self::track(&self.memory().committed);
        (t.branch != 0.0).then(|| t.branch * input.step_velocity(t.slip))
    }

    fn committed_slip(&self) -> Option<f64> {
        Some(Self::track(&self.memory().committed).slip)
    }

    fn committed_force(&self) -> Option<f64> {
        Some(Self::track(&self.memory().committed).force)
    }

    fn reset(&mut self) {
        let s = self.virgin();
        self.memory_mut().set(s);
    }

    fn name(&self) -> &'static str {
        self.law_name()
    }
}
