//! `events.json`: the slip events of a run.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::scene::SlipEvent;
use crate::structure::Structure;

use super::{read_json, write_json, RunDirError};

/// One slip event as a run directory records it (`events.json`): the scene's
/// [`SlipEvent`] with the joint named and the temperature at breakaway.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EventRecord {
    /// Joint name.
    pub joint: String,
    /// Breakaway time (s).
    pub t: f64,
    /// Re-stick time (s; `null` if the run ended while slipping).
    pub stick_time: Option<f64>,
    /// Slip duration (s; `null` if the run ended while slipping).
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
        }
    }
}

/// Read `events.json` (the path of the file).
pub fn read_events(path: &Path) -> Result<Vec<EventRecord>, RunDirError> {
    read_json(path)
}

/// Write `events.json` (the path of the file).
pub fn write_events(path: &Path, events: &[EventRecord]) -> Result<(), RunDirError> {
    write_json(path, events)
}
