//! `summary.json`: what ran, how it ended, the energy balance.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::scene::EnergyLedger;

use super::{read_json, write_json, InputFile, RunDirError};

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
    /// The run is under way (written when it starts): a directory still saying so after
    /// its process ended was killed (SIGKILL, power loss) and holds what was recorded up
    /// to then.
    Running,
    /// The run was stopped by a signal (SIGINT, SIGTERM); what was recorded up to then is
    /// in the directory.
    Interrupted,
    /// The run reached its end time but its energy balance does not close within
    /// [`ENERGY_RESIDUAL_BOUND`]: its numbers are not to be trusted (`message` says why).
    Suspect,
}

/// The largest relative energy residual of a trusted run: `|residual|` over the larger
/// of `|thermal_work|` and the friction work (see [`RunSummary::energy_residual_relative`]).
/// Above it a completed run is [`RunStatus::Suspect`].
pub const ENERGY_RESIDUAL_BOUND: f64 = 5e-2;

impl RunStatus {
    /// The word written to `summary.json` (`completed`, `diverged`).
    pub fn as_str(self) -> &'static str {
        match self {
            RunStatus::Completed => "completed",
            RunStatus::Diverged => "diverged",
            RunStatus::Running => "running",
            RunStatus::Interrupted => "interrupted",
            RunStatus::Suspect => "suspect",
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
    /// The structure file: path as given, canonical path and SHA-256 (absent in the
    /// summaries of older versions and of runs made from a structure built in code).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub structure_file: Option<InputFile>,
    /// The load (or environment) file, as [`RunSummary::structure_file`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_file: Option<InputFile>,
    /// Integrator (`fixed` or `multirate`).
    pub integrator: super::Integrator,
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
    /// `energy.residual() / max(|thermal_work|, friction)` (zero when both are zero).
    pub energy_residual_relative: f64,
    /// Why the run is not `completed` (the divergence, the signal, the energy residual
    /// over its bound); absent for a completed run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub message: Option<String>,
}

/// The relative energy residual of `energy`: `residual / max(|thermal_work|, friction)`,
/// zero when no work was done at all.
pub fn relative_residual(energy: &EnergyLedger) -> f64 {
    let scale = energy.thermal_work.abs().max(energy.friction.abs());
    if scale > 0.0 {
        energy.residual() / scale
    } else {
        0.0
    }
}

/// Whether a relative energy residual is within [`ENERGY_RESIDUAL_BOUND`], in words for
/// the commands that print one (`within the 5e-2 bound`, or `ABOVE the 5e-2 bound: the run is suspect`).
pub fn residual_verdict(relative: f64) -> String {
    if relative.abs() <= ENERGY_RESIDUAL_BOUND {
        format!("within the {ENERGY_RESIDUAL_BOUND:.0e} bound")
    } else {
        format!("ABOVE the {ENERGY_RESIDUAL_BOUND:.0e} bound: the run is suspect")
    }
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
