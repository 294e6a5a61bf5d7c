//! Self-contained HTML reports of a run directory, laid out for a structural
//! dynamicist.
//!
//! [`write_report`] reads what a run left in its directory through [`crate::rundir`] —
//! `summary.json` ([`RunSummary`]), `events.json` ([`EventRecord`]s), `catalog.json` (the
//! [`crate::catalog`], if there), `records/index.json` (if there) and every PNG in the
//! directory and its `plots/` folder (inlined as data URIs) — and writes
//! `DIR/report.html`, readable offline with no other file. In order:
//!
//! 1. the joint forces against the friction limit, the joints' slips marked
//!    (`plots/forces.png`), and a sketch of the structure with the joints that slipped
//!    (`plots/structure.png`);
//! 2. the table of events (`id="events"`: one row per event — time, joint, direction,
//!    step, force, energy, dominant frequency, mean temperature, heating or cooling —
//!    each plotted event linking to its panels), collapsed when long;
//! 3. the joints: counts, energy, heating/cooling split and critical |dT| per joint
//!    (`id="joint-counts"`), the slip map and the events against temperature;
//! 4. the panels of the top N events by released energy ([`ReportOptions::top`]: the
//!    events whose figures are in `plots/`), each with its sensor table, response,
//!    band-pass, spectrum with the natural frequencies, and its triggered record;
//! 5. the sensor responses, one row per event and sensor kind, each kind in its unit
//!    (`id="sensor-responses"`), collapsed when long;
//! 6. the histories (temperatures, slips, spectrograms) and the run: inputs with units
//!    (`id="inputs"`), energy balance, the catalogue's per-run figures and the history's
//!    sampling (uniform with its rate, or non-uniform with its row intervals);
//! 7. any other figure of the directory.
//!
//! Numbers have 4 significant digits.

mod events;
mod figures;
mod html;
mod inputs;
mod joints;
mod sensors;

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::catalog::{top_events, DEFAULT_TOP};
use crate::rundir::{
    read_events, read_json, EventRecord, RecordIndex, RunDirError, RunSummary, EVENTS_FILE,
    RECORDS_DIR,
};

pub use html::escape;
pub(crate) use html::{format_number, html_head, inline_png};

use figures::Figures;

/// Errors writing a report: the run directory's files could not be read (malformed JSON
/// names the file, line and column) or the report could not be written.
pub type ReportError = RunDirError;

/// Options of [`write_report_with`].
#[derive(Clone, Debug, PartialEq)]
pub struct ReportOptions {
    /// The page title.
    pub title: String,
    /// How many events get their panels: the top N by released energy (those whose
    /// figures are in `plots/`, see [`crate::catalog::plots::PlotOptions::top`]).
    pub top: usize,
}

impl ReportOptions {
    /// A report titled `title`, the top [`DEFAULT_TOP`] events plotted.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            top: DEFAULT_TOP,
        }
    }

    /// Give the top `n` events their panels.
    #[must_use]
    pub fn top(mut self, n: usize) -> Self {
        self.top = n;
        self
    }
}

/// `catalog.json` (written by [`crate::catalog::Catalog::write`]), if the run has one.
fn read_catalog(path: &Path) -> Result<Option<Value>, ReportError> {
    if path.exists() {
        read_json(path).map(Some)
    } else {
        Ok(None)
    }
}

/// The record figures (`record_NNNN.png`) by the event each record is nearest to.
fn record_figures(dir: &Path) -> Result<Vec<(usize, String)>, ReportError> {
    let path = dir.join(RECORDS_DIR).join("index.json");
    if !path.is_file() {
        return Ok(Vec::new());
    }
    let index = RecordIndex::read(&path)?;
    Ok(index
        .records
        .iter()
        .filter_map(|r| {
            let e = r.nearest_event.as_ref()?;
            Some((e.index, format!("{}.png", r.file.trim_end_matches(".csv"))))
        })
        .collect())
}

/// Write `dir/report.html` titled `title`, the top [`DEFAULT_TOP`] events plotted;
/// returns its path.
pub fn write_report(dir: &Path, title: &str) -> Result<PathBuf, ReportError> {
    write_report_with(dir, &ReportOptions::new(title))
}

/// Write `dir/report.html` from the run's results; returns its path.
pub fn write_report_with(dir: &Path, opts: &ReportOptions) -> Result<PathBuf, ReportError> {
    let summary = RunSummary::read_dir(dir)?;
    let events_path = dir.join(EVENTS_FILE);
    let events: Vec<EventRecord> = if events_path.exists() {
        read_events(&events_path)?
    } else {
        Vec::new()
    };
    let catalog = read_catalog(&dir.join("catalog.json"))?;
    let records = record_figures(dir)?;
    let mut figs = Figures::read(dir)?;
    let plotted: Vec<usize> = top_events(&events, opts.top)
        .into_iter()
        .filter(|&k| {
            crate::catalog::plots::event_figures(k)
                .iter()
                .any(|f| figs.has(f))
        })
        .collect();

    let mut html = html_head(&opts.title);
    html.push_str("<h2 id=\"forces\">Joint forces against the friction limit</h2>\n");
    html.push_str(&figs.take("forces.png"));
    html.push_str(&figs.take("structure.png"));
    events::events_table(&mut html, &events, catalog.as_ref(), &plotted);
    if let Some(c) = &catalog {
        joints::joints_section(&mut html, c, &mut figs);
    }
    events::event_panels(
        &mut html,
        &events,
        catalog.as_ref(),
        &plotted,
        &records,
        &mut figs,
    );
    if let Some(c) = &catalog {
        sensors::sensor_section(&mut html, c);
    }
    html.push_str("<h2 id=\"histories\">Histories</h2>\n");
    for f in ["temperatures.png", "slip.png"] {
        html.push_str(&figs.take(f));
    }
    html.push_str(&figs.take_prefixed("spectrogram_"));
    match &summary {
        Some(s) => inputs::inputs_section(&mut html, s),
        None => html.push_str("<p>No <code>summary.json</code> in this run directory.</p>\n"),
    }
    if let Some(c) = &catalog {
        inputs::catalog_run_section(&mut html, c);
    }
    let rest = figs.rest();
    if !rest.is_empty() {
        html.push_str("<h2 id=\"other-figures\">Other figures</h2>\n");
        html.push_str(&rest);
    }
    html.push_str("</body></html>\n");
    let out = dir.join("report.html");
    std::fs::write(&out, html).map_err(|e| RunDirError::io(&out, &e))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn report_contains_inputs_events_and_inlined_images() {
        let dir = tempfile::tempdir().unwrap();
        RunSummary {
            structure: "s".into(),
            load: "l.toml".into(),
            structure_file: None,
            load_file: None,
            integrator: crate::rundir::Integrator::Fixed,
            status: crate::rundir::RunStatus::Completed,
            simulated_seconds: 60.0,
            wall_seconds: 1.0,
            steps: 1000,
            events: 2,
            dt: 1e-5,
            substeps: 4,
            energy: crate::scene::EnergyLedger {
                thermal_work: 1.5e-3,
                ..Default::default()
            },
            energy_residual_relative: 0.0,
            message: None,
        }
        .write(&dir.path().join("summary.json"))
        .unwrap();
        let event = |joint: &str, t: f64, step: f64| EventRecord {
            joint: joint.into(),
            t,
            stick_time: Some(t + 1e-3),
            duration: Some(1e-3),
            step,
            direction: step.signum(),
            force_before: 10.0,
            force_after: 8.0,
            energy_released: 1e-6,
            friction_work: 1e-6,
            mean_temperature_k: 300.0,
            kind: None,
        };
        crate::rundir::write_events(
            &dir.path().join("events.json"),
            &[event("j<1>", 1.25, 2e-7), event("j2", 3.0, -1e-7)],
        )
        .unwrap();
        std::fs::write(dir.path().join("a.png"), [0x89, b'P', b'N', b'G']).unwrap();
        let out = write_report(dir.path(), "Run & test").unwrap();
        let html = std::fs::read_to_string(out).unwrap();
        assert!(html.contains("<title>Run &amp; test</title>"));
        assert!(
            html.contains("thermal work, cumulative (J)") && html.contains("0.001500"),
            "{html}"
        );
        assert!(html.contains("(within the 5e-2 bound)"), "{html}");
        assert!(html.contains("j&lt;1&gt;"));
        assert_eq!(html.matches("<tr id=\"event-row-").count(), 2);
        assert!(html.contains("data:image/png;base64,iVBORw"));
    }

    #[test]
    fn malformed_json_names_the_file_and_position() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("events.json"), "[{\"t\": 1,\n oops]").unwrap();
        let e = write_report(dir.path(), "x").unwrap_err().to_string();
        assert!(e.contains("events.json:2:"), "{e}");
    }
}
