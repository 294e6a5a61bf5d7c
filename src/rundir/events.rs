//! `events.json`: the slip events of a run.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::scene::SlipEvent;
use crate::structure::Structure;

use super::{read_json, write_json, RunDirError};

/// One slip event as a run directory records it (`events.json`): the scene's
/// [`SlipEvent`] with the joint named and the temperature at breakaway.
///
/// The JSON keys carry their unit as a snake_case suffix (`t_s`, `step_m`,
/// `force_before_n`, `energy_released_j`, `mean_temperature_k`), the same names as the
/// columns of the catalogue's `events.csv`; the unsuffixed keys of earlier versions
/// (`t`, `step`, `force_before`, ...) are still read.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EventRecord {
    /// Joint name.
    pub joint: String,
    /// Breakaway time (s).
    #[serde(rename = "t_s", alias = "t")]
    pub t: f64,
    /// Re-stick time (s; `null` if the run ended while slipping).
    #[serde(rename = "stick_time_s", alias = "stick_time")]
    pub stick_time: Option<f64>,
    /// Slip duration (s; `null` if the run ended while slipping).
    #[serde(rename = "duration_s", alias = "duration")]
    pub duration: Option<f64>,
    /// Change of the relative displacement over the slip (m).
    #[serde(rename = "step_m", alias = "step")]
    pub step: f64,
    /// `+1` or `-1`.
    pub direction: f64,
    /// Interface force before the slip (N).
    #[serde(rename = "force_before_n", alias = "force_before")]
    pub force_before: f64,
    /// Interface force after re-sticking (N).
    #[serde(rename = "force_after_n", alias = "force_after")]
    pub force_after: f64,
    /// Stored elastic energy released (J).
    #[serde(rename = "energy_released_j", alias = "energy_released")]
    pub energy_released: f64,
    /// Work dissipated at the interface during the slip (J).
    #[serde(rename = "friction_work_j", alias = "friction_work")]
    pub friction_work: f64,
    /// Mean member temperature at breakaway (K).
    pub mean_temperature_k: f64,
    /// `pin` or `ball` for a seat (a friction joint that slips in rotation: its `step_m`
    /// is then a rotation in rad and its forces are moments in N m); absent for an axial
    /// joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kind: Option<String>,
}

impl EventRecord {
    /// The record of a scene event of `structure` (the joint index named from the
    /// structure's friction joints), with the mean member temperature at breakaway.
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
            kind: structure
                .friction_joints()
                .get(e.joint)
                .filter(|j| j.kind.is_rotation())
                .map(|j| j.kind.name().to_string()),
        }
    }
}

/// Read `events.json` (the path of the file).
pub fn read_events(path: &Path) -> Result<Vec<EventRecord>, RunDirError> {
    read_json(path)
}

/// `events.json` written as the events happen: the file is a valid JSON array after every
/// [`EventLog::append`] (each append overwrites the closing bracket with the next record
/// in one write), so a run killed at any time leaves every event it had completed. The
/// records are in completion order; [`write_events`] at the end of the run rewrites the
/// file in breakaway order (the two differ only where slips of different joints overlap).
#[derive(Debug)]
pub struct EventLog {
    path: std::path::PathBuf,
    file: std::fs::File,
    /// Bytes of the file before its closing `\n]\n` (or `[]\n` when empty).
    body: u64,
    count: usize,
}

impl EventLog {
    /// Create (truncate) `path` holding an empty array.
    pub fn create(path: &Path) -> Result<Self, RunDirError> {
        let mut file = std::fs::File::create(path).map_err(|e| RunDirError::io(path, &e))?;
        std::io::Write::write_all(&mut file, b"[]\n").map_err(|e| RunDirError::io(path, &e))?;
        Ok(Self {
            path: path.to_path_buf(),
            file,
            body: 0,
            count: 0,
        })
    }

    /// Records appended so far.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether nothing was appended yet.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// Append one record (formatted as `serde_json::to_string_pretty` formats an array).
    pub fn append(&mut self, record: &EventRecord) -> Result<(), RunDirError> {
        use std::io::{Seek, SeekFrom, Write};
        let io = |e: std::io::Error| RunDirError::io(&self.path, &e);
        let pretty =
            serde_json::to_string_pretty(record).map_err(|e| RunDirError::io(&self.path, &e))?;
        let mut chunk = String::with_capacity(pretty.len() + 64);
        chunk.push_str(if self.count == 0 { "[\n" } else { ",\n" });
        for (i, line) in pretty.lines().enumerate() {
            if i > 0 {
                chunk.push('\n');
            }
            chunk.push_str("  ");
            chunk.push_str(line);
        }
        let body = self.body + chunk.len() as u64;
        chunk.push_str("\n]\n");
        self.file.seek(SeekFrom::Start(self.body)).map_err(io)?;
        self.file.write_all(chunk.as_bytes()).map_err(io)?;
        self.body = body;
        self.count += 1;
        Ok(())
    }
}

/// Write `events.json` (the path of the file), atomically (a temporary file renamed over
/// it).
pub fn write_events(path: &Path, events: &[EventRecord]) -> Result<(), RunDirError> {
    write_json(path, events)
}
