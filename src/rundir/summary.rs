//! `summary.json`: what ran, how it ended, the energy balance.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::scene::EnergyLedger;

use super::{read_json, write_json, RunDirError};

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum RunStatus {
    /// The run reached its end time.
    Completed,
    /// The run stopped at a divergence (energy blow-up, loop-closure error, solver
    /// failure); what was recorded up to then is in the directory.
    Diverged,
}

impl RunStatus {
    /// The word written to `summary.json` (`completed`, `diverged`).
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Completed => "completed",
            RunStatus::Diverged => "diverged",
        }
    }
}

impl std::fmt::Display for RunStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// `summary.json` of a run directory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Structure name.
    pub structure: String,
    /// Load file.
    pub load: String,
    /// Integrator (`fixed` or `multirate`).
    pub integrator: String,
    /// How the run ended.
    pub status: RunStatus,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// Wall-clock time (s).
    pub wall_seconds: f64,
    /// Dynamic steps taken.
    pub steps: u64,
    /// Slip events.
    pub events: usize,
    /// Dynamic step (s).
    pub dt: f64,
    /// Solver substeps per step.
    pub substeps: usize,
    /// Energy balance (J).
    pub energy: EnergyLedger,
    /// `energy.residual / max(|thermal_work|, stored + kinetic)`.
    pub energy_residual_relative: f64,
}

impl RunSummary {
    /// Read `summary.json` (the path of the file).
    pub fn read(path: &Path) -> Result<Self, RunDirError> {
        read_json(path)
    }

    /// Read `dir/summary.json` if the directory has one.
    pub fn read_dir(dir: &Path) -> Result<Option<Self>, RunDirError> {
        let path = dir.join(super::SUMMARY_FILE);
        if path.exists() {
            Self::read(&path).map(Some)
        } else {
            Ok(None)
        }
    }

    /// Write `summary.json` (the path of the file).
    pub fn write(&self, path: &Path) -> Result<(), RunDirError> {
        write_json(path, self)
    }
}
