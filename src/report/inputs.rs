//! The run's inputs and outcome (`summary.json`, labelled with units) and the
//! catalogue's per-run figures (`catalog.json`'s `run`, the history's sampling).

use std::fmt::Write as _;

use serde_json::Value;

use crate::rundir::{residual_verdict, InputFile, RunSummary};

use super::html::{cell, num, row};

fn file(f: Option<&InputFile>, name: &str) -> String {
    match f {
        Some(f) => format!(
            "{} (sha256 {}…)",
            f.path,
            &f.sha256[..f.sha256.len().min(12)]
        ),
        None => name.to_string(),
    }
}

/// `<table id="inputs">`: what ran (files, integrator, step), how it ended, and the
/// energy balance, each with its unit.
pub(crate) fn inputs_section(html: &mut String, s: &RunSummary) {
    html.push_str("<h2 id=\"run\">Run</h2>\n<table id=\"inputs\">\n");
    row(html, "structure", &s.structure);
    row(
        html,
        "structure file",
        &file(s.structure_file.as_ref(), "(not recorded)"),
    );
    row(html, "load file", &file(s.load_file.as_ref(), &s.load));
    row(html, "integrator", s.integrator.name());
    row(html, "time step dt (s)", &num(s.dt));
    row(html, "solver substeps per step", &s.substeps.to_string());
    row(html, "dynamic steps taken", &s.steps.to_string());
    row(html, "simulated time (s)", &num(s.simulated_seconds));
    row(html, "wall-clock time (s)", &num(s.wall_seconds));
    row(html, "slip events", &s.events.to_string());
    let status = match &s.message {
        Some(m) => format!("{} ({m})", s.status),
        None => s.status.to_string(),
    };
    row(html, "status", &status);
    html.push_str("</table>\n<h3>Energy balance</h3>\n<table id=\"energy\">\n");
    let e = &s.energy;
    for (label, v) in [
        ("thermal work, cumulative (J)", e.thermal_work),
        ("friction dissipation, cumulative (J)", e.friction),
        ("viscous dissipation, cumulative (J)", e.damping),
        ("stored elastic energy at the end (J)", e.stored),
        ("kinetic energy at the end (J)", e.kinetic),
        ("stored + kinetic energy at the start (J)", e.initial),
        ("residual (J)", e.residual()),
    ] {
        row(html, label, &num(v));
    }
    row(
        html,
        "residual / max(|thermal work|, friction)",
        &format!(
            "{} ({})",
            num(s.energy_residual_relative),
            residual_verdict(s.energy_residual_relative)
        ),
    );
    html.push_str("</table>\n");
}

/// How the history was sampled: its rate when the rows are evenly spaced, else that it
/// is not, with the shortest and longest row interval.
fn sampling(c: &Value) -> String {
    let uniform = c.get("uniform_rows").and_then(Value::as_bool);
    let range = c
        .get("row_interval_range_s")
        .and_then(Value::as_array)
        .map(|a| a.iter().filter_map(Value::as_f64).collect::<Vec<_>>());
    match (uniform, range.as_deref()) {
        (Some(true), Some([lo, _])) => format!("uniform, {} Hz", num(1.0 / lo)),
        (Some(true), _) => format!("uniform, {} Hz", cell(c.get("sample_rate_hz"))),
        (Some(false), Some([lo, hi])) => format!(
            "non-uniform: row intervals {} s to {} s ({} Hz at the median spacing around the events)",
            num(*lo),
            num(*hi),
            cell(c.get("sample_rate_hz"))
        ),
        (Some(false), _) => "non-uniform".into(),
        (None, _) => "–".into(),
    }
}

/// `<table id="catalog-run">`: the catalogue's per-run figures with their units.
pub(crate) fn catalog_run_section(html: &mut String, c: &Value) {
    let run = c.get("run");
    let get = |k: &str| run.and_then(|r| r.get(k));
    html.push_str("<h3>Events and temperature over the run</h3>\n<table id=\"catalog-run\">\n");
    for (key, label) in [
        ("events", "events"),
        ("duration_s", "recorded time (s)"),
        ("mean_temperature_start_k", "mean temperature at start (K)"),
        ("mean_temperature_end_k", "mean temperature at end (K)"),
        (
            "mean_temperature_change_k",
            "net change of mean temperature (K)",
        ),
        (
            "mean_temperature_variation_k",
            "total variation of mean temperature (K)",
        ),
        ("temperature_rate_k_per_h", "mean |dT/dt| (K/h)"),
        ("events_per_kelvin", "events per K of temperature change"),
        ("events_per_hour", "events per hour"),
        (
            "event_temperature_range_k",
            "mean temperature range at events (K)",
        ),
        ("energy_released", "energy released, all events (J)"),
    ] {
        row(html, label, &cell(get(key)));
    }
    if let Some(k) = get("largest_event").and_then(Value::as_u64) {
        let _ = writeln!(
            html,
            "<tr><td class=\"k\">largest event (most energy released)</td><td><a href=\"#event-row-{n}\">#{n}</a></td></tr>",
            n = k + 1
        );
    }
    row(html, "history sampling", &sampling(c));
    if let Some(n) = c.get("natural_frequencies") {
        row(
            html,
            "natural frequencies (Hz)",
            &cell(n.get("frequencies_hz")),
        );
        row(html, "natural frequencies from", &cell(n.get("source")));
    }
    html.push_str("</table>\n");
}
