//! Result files of a run.

use std::path::Path;

use serde::Serialize;

use crate::scene::{EnergyLedger, SlipEvent};
use crate::structure::Structure;

use super::DriverError;

/// One slip event as written to `events.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventRecord {
    /// Joint name.
    pub joint: String,
    /// Breakaway time (s).
    pub t: f64,
    /// Re-stick time (s; `null` if the run ended while slipping).
    pub stick_time: Option<f64>,
    /// Slip duration (s).
    pub duration: Option<f64>,
    /// Change of the relative displacement over the slip (m).
    pub step: f64,
    /// `+1` or `-1`.
    pub direction: f64,
    /// Interface force before the slip (N).
    pub force_before: f64,
    /// Interface force after re-sticking (N).
    pub force_after: f64,
    /// Stored elastic energy released (J).
    pub energy_released: f64,
    /// Work dissipated at the interface during the slip (J).
    pub friction_work: f64,
    /// Mean member temperature at breakaway (K).
    pub mean_temperature_k: f64,
}

impl EventRecord {
    /// Convert a scene event.
    pub fn from_scene(e: &SlipEvent, structure: &Structure, mean_temperature_k: f64) -> Self {
        let done = e.is_complete();
        Self {
            joint: structure
                .friction_joints()
                .get(e.joint)
                .map_or_else(|| format!("joint{}", e.joint), |j| j.name.clone()),
            t: e.breakaway_time,
            stick_time: done.then_some(e.stick_time),
            duration: done.then_some(e.stick_time - e.breakaway_time),
            step: e.step,
            direction: e.direction.direction(),
            force_before: e.force_before,
            force_after: e.force_after,
            energy_released: e.energy_released,
            friction_work: e.friction_work,
            mean_temperature_k,
        }
    }
}

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunSummary {
    /// Structure name.
    pub structure: String,
    /// Load file.
    pub load: String,
    /// Integrator (`fixed` or `multirate`).
    pub integrator: String,
    /// `completed` or `diverged`.
    pub status: String,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// Wall-clock time (s).
    pub wall_seconds: f64,
    /// Dynamic steps taken.
    pub steps: u64,
    /// Slip events.
    pub events: usize,
    /// Step (s) and substeps.
    pub dt: f64,
    /// Solver substeps per step.
    pub substeps: usize,
    /// Energy balance (J).
    pub energy: EnergyLedger,
    /// `energy.residual / max(|thermal_work|, stored + kinetic)`.
    pub energy_residual_relative: f64,
}

pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), DriverError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| DriverError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    std::fs::write(path, text + "\n").map_err(|e| DriverError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}
