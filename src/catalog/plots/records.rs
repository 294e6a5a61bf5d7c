//! `record_NNNN.png`: the triggered analyser's records (`records/record_NNNN.csv`, at
//! the analyser's own rate) nearest to the plotted events, one panel per channel unit,
//! time from the trigger.

use std::path::Path;

use crate::instruments::Record;
use crate::plot::{format_sig, Panel, TimeSeriesFigure};
use crate::rundir::{RecordIndex, RECORDS_DIR};

use super::{CatalogError, Figures, MAX_SENSORS};

/// The unit of a record column suffix, for an axis label.
fn unit_symbol(suffix: &str) -> &str {
    match suffix {
        "m_s2" => "m/s²",
        "strain" => "strain",
        "K" => "K",
        "m" => "m",
        other => other,
    }
}

/// The records to plot: for each event of `top` (in that order) the first record whose
/// nearest event it is; without any such record, the first `top.len()` records.
pub(crate) fn chosen_records(index: &RecordIndex, top: &[usize]) -> Vec<usize> {
    let mut chosen: Vec<usize> = top
        .iter()
        .filter_map(|&k| {
            index
                .records
                .iter()
                .position(|r| r.nearest_event.as_ref().is_some_and(|e| e.index == k))
        })
        .collect();
    chosen.dedup();
    if chosen.is_empty() {
        chosen = (0..index.records.len().min(top.len())).collect();
    }
    chosen
}

impl Figures<'_> {
    /// The record figures of the run in `dir` (none without `records/index.json`).
    pub(super) fn records(&mut self, dir: &Path, top: &[usize]) -> Result<(), CatalogError> {
        let rdir = dir.join(RECORDS_DIR);
        let ipath = rdir.join("index.json");
        if !ipath.is_file() {
            return Ok(());
        }
        let index = RecordIndex::read(&ipath)?;
        for k in chosen_records(&index, top) {
            let record = index.read_record(&rdir, k)?;
            let entry = &index.records[k];
            let near = entry.nearest_event.as_ref().map_or(String::new(), |e| {
                format!(
                    "; event {} at {}, lag {} ms",
                    e.index + 1,
                    e.joint,
                    format_sig(e.lag_s * 1e3, 4)
                )
            });
            let stem = entry.file.trim_end_matches(".csv");
            let title = format!(
                "record {stem}: trigger {} at {} s, {} Hz{near}",
                entry.trigger_channel,
                format_sig(entry.trigger_time_s, 8),
                format_sig(index.sample_rate_hz, 4)
            );
            let p = self.out.join(format!("{stem}.png"));
            record_figure(&record, title).save_png(&p)?;
            self.wrote(p);
        }
        Ok(())
    }
}

/// One panel per channel unit (at most [`MAX_SENSORS`] channels each), time from the
/// trigger in ms.
fn record_figure(r: &Record, title: String) -> TimeSeriesFigure {
    let t_ms: Vec<f64> = (0..r.len())
        .map(|i| (r.start_time + i as f64 / r.sample_rate - r.trigger_time) * 1e3)
        .collect();
    let mut units: Vec<&str> = Vec::new();
    for k in 0..r.channels.len() {
        let u = r.units.get(k).map_or("", String::as_str);
        if !units.contains(&u) {
            units.push(u);
        }
    }
    let mut fig = TimeSeriesFigure::new(title)
        .x_label("time from the trigger (ms)")
        .events(vec![0.0])
        .event_label("trigger");
    for u in units {
        let mut panel = Panel::new(format!("record ({})", unit_symbol(u)));
        let chans = (0..r.channels.len())
            .filter(|&k| r.units.get(k).map_or("", String::as_str) == u)
            .take(MAX_SENSORS);
        for k in chans {
            panel = panel.series(r.channels[k].as_str(), &t_ms, &r.data[k]);
        }
        fig = fig.panel(panel);
    }
    fig
}
