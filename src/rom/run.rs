//! Results of a reduced-order run: slip events, sampled histories, energy balance.

use crate::friction::StickSlip;

/// One slip (from breakaway to re-stick or reversal).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SlipEvent {
    /// Breakaway time (model time unit: s, or tau for dimensionless models).
    pub t: f64,
    /// Pin thermal displacement at breakaway.
    pub x1t: f64,
    /// Change of the slip displacement `dx` over the slip (signed).
    pub step: f64,
    /// Duration (0 for the instantaneous slips of a static element).
    pub duration: f64,
    /// `+1` or `-1`.
    pub direction: f64,
    /// Holding force at breakaway (N).
    pub force_before: f64,
    /// Interface force just after the slip ended (N).
    pub force_after: f64,
    /// Jump of the relative acceleration `dx''` at breakaway (dynamic element).
    pub accel_jump_start: f64,
    /// Jump of the relative acceleration at the end of the slip (dynamic element).
    pub accel_jump_end: f64,
    /// How the slip ended.
    pub end: SlipEnd,
}

/// How a slip ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SlipEnd {
    /// The interface stuck again.
    Stick,
    /// The slip velocity reversed with the holding force beyond `Fs`: a reverse slip follows.
    Reversal,
    /// The run ended during the slip.
    RunEnd,
}

/// One sample of the time histories.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// Pin thermal displacement.
    pub x1t: f64,
    /// Slider thermal displacement.
    pub x2t: f64,
    /// Pin displacement.
    pub x1: f64,
    /// Slider displacement.
    pub x2: f64,
    /// Structure displacement at the joint (NaN without a structure).
    pub x3: f64,
    /// Slip displacement `x1 - x2`.
    pub dx: f64,
    /// Relative acceleration `dx''`.
    pub rel_acc: f64,
    /// Structure acceleration at the joint (NaN without a structure).
    pub a3: f64,
    /// Interface force.
    pub force: f64,
    /// Stick / slip state.
    pub state: StickSlip,
}

/// Energy bookkeeping of a run (J). `residual = work_thermal - (delta_kinetic +
/// delta_elastic + friction + damping + jump_release)`.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct EnergyBalance {
    /// Work done on the element by the thermal loading.
    pub work_thermal: f64,
    /// Gross thermal work: the sum over the analytic pieces of `|work of the piece|` (the
    /// scale of the residual when heating and cooling cancel in `work_thermal`).
    pub work_gross: f64,
    /// Kinetic energy at the start and at the end.
    pub kinetic_start: f64,
    /// Kinetic energy at the end.
    pub kinetic_end: f64,
    /// Elastic energy stored at the start.
    pub elastic_start: f64,
    /// Elastic energy stored at the end.
    pub elastic_end: f64,
    /// Dissipated by kinetic friction.
    pub friction: f64,
    /// Dissipated by the dampers.
    pub damping: f64,
    /// Released by the instantaneous slips of a massless element beyond the friction
    /// work (the energy a model with mass would turn into vibration).
    pub jump_release: f64,
    /// The balance residual.
    pub residual: f64,
    /// `|residual| / max(|work_thermal|, work_gross, total dissipated)`.
    pub relative_residual: f64,
}

/// A completed run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RomRun {
    /// Start and end times.
    pub t_start: f64,
    /// End time.
    pub t_end: f64,
    /// The slips, in order.
    pub slips: Vec<SlipEvent>,
    /// Sampled histories (empty when sampling was off); events appear as pairs of
    /// samples at the same time (before / after).
    pub samples: Vec<Sample>,
    /// Energy balance (all zero when energy bookkeeping was off).
    pub energy: EnergyBalance,
    /// Number of analytic pieces (event-free intervals) the run was made of.
    pub pieces: usize,
    /// Root-finder iterations.
    pub iterations: usize,
}
