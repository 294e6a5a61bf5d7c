//! The recorders of a run's `histories.csv` and `events.json`.

use std::path::{Path, PathBuf};

use crate::rundir::{write_events, EventLog, EventRecord, HistoryRow, HistoryWriter};
use crate::scenario::TemperatureField;
use crate::scene::{CreakWorld, NodeId, SlipEvent};
use crate::structure::Structure;

use super::recorder::{Recorder, RunEnd, StepData};
use super::DriverError;

/// Writes `histories.csv`: a row per sampled dynamic step and per quasi-static row, with
/// the chosen nodes' accelerations (velocity differences over each dynamic step; zero in
/// quasi-static rows).
pub(crate) struct HistoryRecorder {
    writer: HistoryWriter,
    accel_ids: Vec<NodeId>,
    last_v: Vec<[f64; 3]>,
    accel: Vec<[f64; 3]>,
}

impl HistoryRecorder {
    /// `dir/histories.csv` for `structure`, with the accelerations of `accel_names`
    /// (structure node names) and the sensor columns `sensor_columns`.
    pub(crate) fn create(
        dir: &Path,
        structure: &Structure,
        accel_names: &[String],
        sensor_columns: &[String],
    ) -> Result<Self, DriverError> {
        let mut accel_ids = Vec::new();
        for n in accel_names {
            let id = structure
                .node_by_name(n)
                .ok_or_else(|| DriverError::UnknownNode { name: n.clone() })?;
            accel_ids.push(NodeId(id.index()));
        }
        let writer = HistoryWriter::create(dir, structure, accel_names, sensor_columns)?;
        Ok(Self {
            writer,
            last_v: vec![[0.0; 3]; accel_ids.len()],
            accel: vec![[0.0; 3]; accel_ids.len()],
            accel_ids,
        })
    }

    fn write_row(&mut self, data: &StepData<'_>) -> Result<(), DriverError> {
        Ok(self.writer.write(&HistoryRow {
            t: data.t,
            member_temps: &data.member_temps,
            cable_temps: &data.cable_temps,
            joints: &data.joints,
            accelerations: &self.accel,
            sensors: &data.sensors,
            kinetic: data.kinetic,
            stored: data.stored,
        })?)
    }
}

impl Recorder for HistoryRecorder {
    fn on_place(&mut self, _: &CreakWorld, data: &mut StepData<'_>) -> Result<(), DriverError> {
        for (k, &id) in self.accel_ids.iter().enumerate() {
            self.last_v[k] = data.velocities[id.0];
        }
        Ok(())
    }

    fn on_step(&mut self, world: &CreakWorld, data: &mut StepData<'_>) -> Result<(), DriverError> {
        let dt = world.model().solver().dt;
        for (k, &id) in self.accel_ids.iter().enumerate() {
            let v = world.node_velocity(id).unwrap_or([0.0; 3]);
            let lv = self.last_v[k];
            self.accel[k] = [
                (v[0] - lv[0]) / dt,
                (v[1] - lv[1]) / dt,
                (v[2] - lv[2]) / dt,
            ];
            self.last_v[k] = v;
        }
        if data.sample {
            self.write_row(data)?;
        }
        Ok(())
    }

    fn on_static(&mut self, _: &CreakWorld, data: &mut StepData<'_>) -> Result<(), DriverError> {
        self.accel.iter_mut().for_each(|a| *a = [0.0; 3]);
        self.write_row(data)
    }

    fn finish(mut self: Box<Self>, _: &RunEnd<'_>) -> Result<(), DriverError> {
        Ok(self.writer.flush()?)
    }
}

/// Mean member temperature of `field` at `t` (K; the reference without members).
pub(crate) fn mean_member_temperature(field: &TemperatureField, t: f64) -> f64 {
    let mut m = Vec::new();
    field.member_temperatures(t, &mut m);
    if m.is_empty() {
        field.reference()
    } else {
        m.iter().sum::<f64>() / m.len() as f64
    }
}

/// Writes `events.json` as the events complete ([`EventLog`]: a valid array after each),
/// and rewrites it in breakaway order at the end of the run.
pub(crate) struct EventRecorder<'a> {
    path: PathBuf,
    structure: &'a Structure,
    log: EventLog,
    /// Per joint: events already in the log.
    seen: Vec<usize>,
}

impl<'a> EventRecorder<'a> {
    /// `dir/events.json` (created empty now) for the joints of `structure`.
    pub(crate) fn create(dir: &Path, structure: &'a Structure) -> Result<Self, DriverError> {
        let path = dir.join(crate::rundir::EVENTS_FILE);
        let log = EventLog::create(&path)?;
        Ok(Self {
            path,
            structure,
            log,
            seen: vec![0; structure.friction_joints().len()],
        })
    }
}

impl Recorder for EventRecorder<'_> {
    fn on_step(&mut self, world: &CreakWorld, data: &mut StepData<'_>) -> Result<(), DriverError> {
        if world.event_count() == self.log.len() {
            return Ok(());
        }
        // Every source's new events, named by its event id (the structure joint).
        let mut new: Vec<SlipEvent> = Vec::new();
        for (k, (id, events)) in world.event_sources().into_iter().enumerate() {
            if k >= self.seen.len() {
                self.seen.resize(k + 1, 0);
            }
            new.extend(
                events[self.seen[k].min(events.len())..]
                    .iter()
                    .map(|e| SlipEvent {
                        joint: id,
                        ..e.clone()
                    }),
            );
            self.seen[k] = events.len();
        }
        new.sort_by_key(|a| (a.breakaway_step, a.joint));
        for e in &new {
            let t = mean_member_temperature(data.field, e.breakaway_time);
            self.log
                .append(&EventRecord::from_scene(e, self.structure, t))?;
        }
        Ok(())
    }

    fn finish(self: Box<Self>, end: &RunEnd<'_>) -> Result<(), DriverError> {
        Ok(write_events(&self.path, end.events)?)
    }
}
