//! The triggered analyser's records at the end of a run: `records/record_NNNN.csv`
//! (1-based) and `records/index.json`.

use crate::instruments::TriggerSource;
use crate::rundir::{ChannelEntry, RecordEntry, RecordIndex, RunDirError, RECORDS_DIR};

use super::super::recorder::RunEnd;
use super::super::DriverError;
use super::sampler::SensorSampler;

/// Write the records `s` captured and their index; returns the number of records.
pub(super) fn write(s: SensorSampler, end: &RunEnd<'_>) -> Result<usize, DriverError> {
    let dir = s.dir.join(RECORDS_DIR);
    std::fs::create_dir_all(&dir).map_err(|e| RunDirError::io(&dir, &e))?;
    let cfg = s.instruments.analyser.clone();
    let pre = s.analyser.pre_trigger_points();
    let quasi_static = s.quasi_static;
    let records = s.analyser.finish();
    let mut entries = Vec::with_capacity(records.len());
    for (i, r) in records.iter().enumerate() {
        let file = format!("record_{:04}.csv", i + 1);
        r.write_csv(&dir.join(&file))
            .map_err(|e| RunDirError::io(&dir.join(&file), &e))?;
        entries.push(RecordEntry::new(file, r, &cfg, end.events, &quasi_static));
    }
    let step_rate = 1.0 / s.dt;
    let index = RecordIndex {
        sample_rate_hz: cfg.sample_rate,
        record_points: cfg.record_points,
        pre_trigger: cfg.pre_trigger,
        pre_trigger_points: pre,
        threshold: cfg.threshold,
        trigger_source: match cfg.source {
            TriggerSource::Any => "any accelerometer".to_string(),
            TriggerSource::Channel(c) => s.instruments.sensors[c].spec.name.clone(),
        },
        max_records: cfg.max_records,
        step_rate_hz: step_rate,
        interpolated: cfg.sample_rate > step_rate * (1.0 + 1e-12),
        end_time_s: end.end_time,
        channels: s
            .instruments
            .sensors
            .iter()
            .map(ChannelEntry::new)
            .collect(),
        quasi_static_s: quasi_static,
        skipped_s: s.skipped,
        records: entries,
    };
    index.write(&dir.join("index.json"))?;
    Ok(records.len())
}
