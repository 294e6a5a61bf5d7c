//! `records/index.json`: the triggered analyser's records of a run and how they were
//! sampled (each record itself is `records/record_NNNN.csv`, written by
//! [`Record::write_csv`]: a header line, then the samples; its trigger time, trigger
//! channel, sample rate and units are here).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::instruments::{AnalyserConfig, Record, RecordMeta};
use crate::structure::{Sensor, SensorTarget};

use super::{read_json, write_json, EventRecord, RunDirError};

/// `records/index.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecordIndex {
    /// Analyser sample rate (Hz).
    pub sample_rate_hz: f64,
    /// Points per record.
    pub record_points: usize,
    /// Pre-trigger fraction of a record.
    pub pre_trigger: f64,
    /// Pre-trigger points of a record.
    pub pre_trigger_points: usize,
    /// Trigger threshold (units of the triggering channels).
    pub threshold: f64,
    /// The triggering channel's name, or `any accelerometer`.
    pub trigger_source: String,
    /// Most records the analyser keeps.
    pub max_records: usize,
    /// The dynamic step rate 1/dt (Hz).
    pub step_rate_hz: f64,
    /// `true` when the analyser samples faster than the steps (samples between steps are
    /// linear interpolations).
    pub interpolated: bool,
    /// End of the run (s).
    pub end_time_s: f64,
    /// The channels, in record column order.
    pub channels: Vec<ChannelEntry>,
    /// Intervals fed with the quasi-static signal (no dynamic steps), s.
    pub quasi_static_s: Vec<[f64; 2]>,
    /// Intervals the analyser clock skipped (no samples at all), s.
    pub skipped_s: Vec<[f64; 2]>,
    /// The records.
    pub records: Vec<RecordEntry>,
}

/// One channel of [`RecordIndex`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ChannelEntry {
    /// Sensor name.
    pub name: String,
    /// Sensor kind keyword (`accelerometer`, ...).
    pub kind: String,
    /// The link it sits on.
    pub link: String,
    /// Unit for people (`m/s²`, `-`, `K`, `m`).
    pub unit: String,
    /// Column name in the record files (`<name>_<unit suffix>`).
    pub column: String,
    /// Unit measuring direction (accelerometers, displacement gauges).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub direction: Option<[f64; 3]>,
    /// Fraction along a member or cable.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub at: Option<f64>,
    /// Pass band (Hz), `null` for an ideal sensor.
    pub band_hz: Option<[f64; 2]>,
    /// Filter order per band edge.
    pub filter_order: Option<usize>,
    /// RMS noise floor per sample.
    pub noise_rms: f64,
}

impl ChannelEntry {
    /// The entry of a sensor.
    pub fn new(s: &Sensor) -> Self {
        let at = match s.target {
            SensorTarget::Point { fraction, .. } => Some(fraction),
            _ => None,
        };
        Self {
            name: s.spec.name.clone(),
            kind: s.spec.kind.keyword().to_string(),
            link: s.spec.kind.link().to_string(),
            unit: s.spec.kind.unit_symbol().to_string(),
            column: format!("{}_{}", s.spec.name, s.spec.kind.unit()),
            direction: s.direction,
            at,
            band_hz: s.spec.band,
            filter_order: s.spec.band.map(|_| s.spec.filter_order.unwrap_or(2)),
            noise_rms: s.spec.noise_rms,
        }
    }
}

/// The slip event nearest to a record's trigger.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NearestEvent {
    /// 0-based index in `events.json`.
    pub index: usize,
    /// Joint name.
    pub joint: String,
    /// Breakaway time (s).
    #[serde(rename = "t_s", alias = "t")]
    pub t: f64,
    /// Trigger time minus breakaway time (s).
    pub lag_s: f64,
}

/// One record of [`RecordIndex`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RecordEntry {
    /// File name in `records/`.
    pub file: String,
    /// Time of the trigger sample (s).
    pub trigger_time_s: f64,
    /// Name of the channel that triggered.
    pub trigger_channel: String,
    /// Time of the first sample (s).
    pub start_time_s: f64,
    /// Time of the last sample (s).
    pub end_time_s: f64,
    /// Samples per channel.
    pub samples: usize,
    /// `false` when the run ended before the record filled (or a clock skip cut it).
    pub complete: bool,
    /// Parts of the record fed with the quasi-static signal between dynamic windows.
    pub quasi_static_s: Vec<[f64; 2]>,
    /// The slip event nearest to the trigger.
    pub nearest_event: Option<NearestEvent>,
}

impl RecordEntry {
    /// The entry of record `r` stored as `file`, with the analyser settings `cfg`, the
    /// run's events and its quasi-static intervals `quiet`.
    pub fn new(
        file: String,
        r: &Record,
        cfg: &AnalyserConfig,
        events: &[EventRecord],
        quiet: &[[f64; 2]],
    ) -> Self {
        let end = r.start_time + (r.len().max(1) - 1) as f64 / r.sample_rate;
        let nearest = events
            .iter()
            .enumerate()
            .min_by(|(_, a), (_, b)| {
                (a.t - r.trigger_time)
                    .abs()
                    .total_cmp(&(b.t - r.trigger_time).abs())
            })
            .map(|(index, e)| NearestEvent {
                index,
                joint: e.joint.clone(),
                t: e.t,
                lag_s: r.trigger_time - e.t,
            });
        Self {
            file,
            trigger_time_s: r.trigger_time,
            trigger_channel: r
                .channels
                .get(r.trigger_channel)
                .cloned()
                .unwrap_or_default(),
            start_time_s: r.start_time,
            end_time_s: end,
            samples: r.len(),
            complete: r.len() == cfg.record_points,
            quasi_static_s: quiet
                .iter()
                .filter(|q| q[0] < end && q[1] > r.start_time)
                .map(|q| [q[0].max(r.start_time), q[1].min(end)])
                .collect(),
            nearest_event: nearest,
        }
    }
}

impl RecordIndex {
    /// Read `records/index.json` (the path of the file).
    pub fn read(path: &Path) -> Result<Self, RunDirError> {
        read_json(path)
    }

    /// What record `entry`'s CSV does not hold: its trigger time, the analyser's sample
    /// rate, the index of its trigger channel and the channels' unit suffixes.
    pub fn meta(&self, entry: &RecordEntry) -> RecordMeta {
        RecordMeta {
            trigger_time: entry.trigger_time_s,
            sample_rate: self.sample_rate_hz,
            trigger_channel: self
                .channels
                .iter()
                .position(|c| c.name == entry.trigger_channel)
                .unwrap_or(0),
            units: self
                .channels
                .iter()
                .map(|c| {
                    c.column
                        .strip_prefix(&format!("{}_", c.name))
                        .unwrap_or("")
                        .to_string()
                })
                .collect(),
        }
    }

    /// Read record `k` (0-based, in [`RecordIndex::records`] order) of the records
    /// directory `dir` (the one holding `index.json`), with its metadata from the index.
    pub fn read_record(&self, dir: &Path, k: usize) -> Result<Record, RunDirError> {
        let entry = self.records.get(k).ok_or_else(|| RunDirError::Io {
            path: dir.join("index.json"),
            message: format!("no record {k} (the index lists {})", self.records.len()),
        })?;
        let path = dir.join(&entry.file);
        Record::read_csv(&path, &self.meta(entry)).map_err(|e| RunDirError::io(&path, &e))
    }

    /// Write `records/index.json` (the path of the file).
    pub fn write(&self, path: &Path) -> Result<(), RunDirError> {
        write_json(path, self)
    }
}
