//! Recorders: what a run writes, driven through the same stages by the fixed-step and
//! the multi-rate driver (OpenSees recorders; the per-step data is MuJoCo's `mjData`
//! seen by its staged sensors).
//!
//! The driver fills one [`StepData`] and calls every recorder in order at each stage:
//!
//! * [`Recorder::on_place`]: the world starts, or was placed, in a quasi-static state at
//!   `data.t`, its nodes moving at `data.velocities`;
//! * [`Recorder::on_step`]: after a dynamic step to `data.t` (`data.sample`: a history row
//!   is due, and `data.joints` holds the joints' slips and forces);
//! * [`Recorder::on_static`]: a quasi-static history row at `data.t` (the multi-rate
//!   driver between its windows; `data.joints` holds the quasi-static slips and holding
//!   forces);
//! * [`Recorder::finish`]: the run ended (its events are known).
//!
//! Recorders earlier in the list may fill parts of the data later ones read: the sensor
//! sampler fills `data.sensors`, which the history writer records.

use crate::rundir::EventRecord;
use crate::scenario::TemperatureField;
use crate::scene::CreakWorld;

use super::DriverError;

/// The state of a run at one stage, filled by the driver (and the sensor sampler's
/// `sensors`) before the recorders read it.
pub(crate) struct StepData<'a> {
    /// The run's temperatures.
    pub field: &'a TemperatureField,
    /// Time (s).
    pub t: f64,
    /// Member temperatures at `t` (K).
    pub member_temps: Vec<f64>,
    /// Cable temperatures at `t` (K).
    pub cable_temps: Vec<f64>,
    /// The scene's channel temperature changes at `t` (K).
    pub channels: Vec<f64>,
    /// Per joint: slip (m) and interface force (N); filled for sampled steps and static
    /// rows.
    pub joints: Vec<(f64, f64)>,
    /// Node velocities of a placement (m/s), one per node.
    pub velocities: Vec<[f64; 3]>,
    /// Kinetic energy (J).
    pub kinetic: f64,
    /// Stored elastic energy (J).
    pub stored: f64,
    /// Whether this dynamic step is written to the histories.
    pub sample: bool,
    /// Band-limited sensor values (filled by the sensor sampler).
    pub sensors: Vec<f64>,
}

impl<'a> StepData<'a> {
    /// Empty data for a run through `field`.
    pub(crate) fn new(field: &'a TemperatureField) -> Self {
        Self {
            field,
            t: 0.0,
            member_temps: Vec::new(),
            cable_temps: Vec::new(),
            channels: Vec::new(),
            joints: Vec::new(),
            velocities: Vec::new(),
            kinetic: 0.0,
            stored: 0.0,
            sample: false,
            sensors: Vec::new(),
        }
    }
}

/// How a run ended, for [`Recorder::finish`].
pub(crate) struct RunEnd<'a> {
    /// The run's slip events, in breakaway order.
    pub events: &'a [EventRecord],
    /// Simulated time reached (s).
    pub end_time: f64,
}

/// One output of a run (see the module documentation for the stages; a stage a
/// recorder does not implement does nothing).
pub(crate) trait Recorder {
    /// The world starts, or was placed, in a quasi-static state.
    fn on_place(
        &mut self,
        _world: &CreakWorld,
        _data: &mut StepData<'_>,
    ) -> Result<(), DriverError> {
        Ok(())
    }
    /// After a dynamic step.
    fn on_step(
        &mut self,
        _world: &CreakWorld,
        _data: &mut StepData<'_>,
    ) -> Result<(), DriverError> {
        Ok(())
    }
    /// A quasi-static history row.
    fn on_static(
        &mut self,
        _world: &CreakWorld,
        _data: &mut StepData<'_>,
    ) -> Result<(), DriverError> {
        Ok(())
    }
    /// The run ended: write what is left.
    fn finish(self: Box<Self>, end: &RunEnd<'_>) -> Result<(), DriverError>;
    /// While the recorder is capturing something a dynamic window should not cut (a
    /// triggered record), the longest such capture after its start (s).
    fn capturing(&self) -> Option<f64> {
        None
    }
}
