//! A case's record (`sweep_case.json`): what the merge needs from a case, written by the
//! worker that ran it; and the one adapter that reads a run directory.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::catalog::{Catalog, CatalogOptions};
use crate::rundir::EventRecord;
use crate::structure::Structure;

use super::SweepError;

/// The record format this crate writes.
pub const RECORD_FORMAT: u32 = 1;

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
#[non_exhaustive]
pub enum CaseStatus {
    /// The run completed.
    Completed,
    /// The run diverged (its partial results are in the case's `.failed` folder).
    Diverged,
    /// The run failed (I/O, bad input of a hand-edited plan, ...).
    Failed,
}

impl CaseStatus {
    /// The keyword (`completed`, `diverged`, `failed`).
    pub fn keyword(self) -> &'static str {
        match self {
            CaseStatus::Completed => "completed",
            CaseStatus::Diverged => "diverged",
            CaseStatus::Failed => "failed",
        }
    }
}

/// One sensor channel of a case's run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorChannel {
    /// The sensor's name.
    pub name: String,
    /// Its unit (`m/s^2`, `strain`, `K`, `m`).
    pub unit: String,
}

/// One slip event of a case, with its thermal context.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseEvent {
    /// The event as the run wrote it.
    pub event: EventRecord,
    /// Mean temperature of each group at breakaway (K), in [`CaseRecord::groups`] order.
    pub group_temperatures_k: Vec<f64>,
    /// Rate of the mean member temperature at breakaway (K/s; > 0 heating, < 0 cooling).
    pub mean_temperature_rate_k_per_s: f64,
    /// Peak response of each sensor in the event's window (its unit; `None` when the
    /// window has no sample), in [`CaseRecord::sensors`] order.
    pub sensor_peaks: Vec<Option<f64>>,
}

/// `cases/case_NNNNNN/sweep_case.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    /// [`RECORD_FORMAT`].
    pub format: u32,
    /// The case index.
    pub index: usize,
    /// The case seed (as in the plan).
    pub seed: String,
    /// How it ended.
    pub status: CaseStatus,
    /// Why it failed.
    #[serde(default)]
    pub message: Option<String>,
    /// Wall-clock time of the case, inputs to record (s; varies from run to run).
    pub wall_seconds: f64,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// Dynamic steps.
    pub steps: u64,
    /// The structure's reference temperature (K).
    pub reference_temperature_k: f64,
    /// The temperature groups (members and cables).
    pub groups: Vec<String>,
    /// The run's declared sensors (empty without).
    pub sensors: Vec<SensorChannel>,
    /// The events in time order.
    pub events: Vec<CaseEvent>,
}

impl CaseRecord {
    /// Read a record.
    pub fn read(path: &Path) -> Result<Self, SweepError> {
        let text = std::fs::read_to_string(path).map_err(|e| SweepError::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| SweepError::Output {
            path: path.to_path_buf(),
            message: format!("line {} column {}: {e}", e.line(), e.column()),
        })
    }

    /// Write it to `path`.
    pub fn write(&self, path: &Path) -> Result<(), SweepError> {
        let text = serde_json::to_string_pretty(self).map_err(|e| SweepError::io(path, e))?;
        std::fs::write(path, text + "\n").map_err(|e| SweepError::io(path, e))
    }
}

/// What a sweep takes from a run directory.
pub(crate) struct RunOutputs {
    /// `summary.json`'s status (`completed`, `diverged`).
    pub status: String,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// Dynamic steps.
    pub steps: u64,
    /// The events (`events.json`).
    pub events: Vec<EventRecord>,
    /// The declared sensors, and per event each one's peak.
    pub sensors: Vec<SensorChannel>,
    pub peaks: Vec<Vec<Option<f64>>>,
}

/// Read the run directory `dir` of `structure`: `summary.json`, `events.json` and, when
/// the run had declared sensors, each event's peak per sensor from the event catalogue
/// ([`Catalog::build`] on `histories.csv`). The only place a sweep reads run outputs.
pub(crate) fn read_run_outputs(
    dir: &Path,
    structure: &Structure,
    with_sensors: bool,
) -> Result<RunOutputs, SweepError> {
    let output = |path: &Path, message: String| SweepError::Output {
        path: path.to_path_buf(),
        message,
    };
    let summary_path = dir.join("summary.json");
    let text =
        std::fs::read_to_string(&summary_path).map_err(|e| SweepError::io(&summary_path, e))?;
    let summary: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| output(&summary_path, e.to_string()))?;
    let field = |k: &str| {
        summary
            .get(k)
            .cloned()
            .ok_or_else(|| output(&summary_path, format!("no `{k}`")))
    };
    let status = field("status")?.as_str().unwrap_or_default().to_string();
    let simulated_seconds = field("simulated_seconds")?.as_f64().unwrap_or(f64::NAN);
    let steps = field("steps")?.as_u64().unwrap_or(0);
    let catalog_error = |e: crate::catalog::CatalogError| output(dir, e.to_string());
    let (events, sensors, peaks) = if with_sensors {
        let cat =
            Catalog::build(dir, structure, &CatalogOptions::default()).map_err(catalog_error)?;
        let sensors: Vec<SensorChannel> = cat
            .sensors
            .iter()
            .zip(&cat.sensor_units)
            .map(|(n, u)| SensorChannel {
                name: n.clone(),
                unit: unit_of_suffix(u).to_string(),
            })
            .collect();
        let peaks = cat
            .events
            .iter()
            .map(|e| {
                cat.sensors
                    .iter()
                    .map(|n| e.sensors.iter().find(|s| &s.node == n).map(|s| s.peak))
                    .collect()
            })
            .collect();
        (
            cat.events.into_iter().map(|e| e.event).collect(),
            sensors,
            peaks,
        )
    } else {
        let path = dir.join("events.json");
        let text = std::fs::read_to_string(&path).map_err(|e| SweepError::io(&path, e))?;
        let events: Vec<EventRecord> =
            serde_json::from_str(&text).map_err(|e| output(&path, e.to_string()))?;
        let n = events.len();
        (events, Vec::new(), vec![Vec::new(); n])
    };
    Ok(RunOutputs {
        status,
        simulated_seconds,
        steps,
        events,
        sensors,
        peaks,
    })
}

/// A history column's unit suffix as a unit.
fn unit_of_suffix(suffix: &str) -> &str {
    match suffix {
        "m_s2" => "m/s^2",
        other => other,
    }
}
