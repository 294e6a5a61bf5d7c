//! Self-contained HTML reports of a run directory.
//!
//! [`write_report`] reads what a run left in its directory through [`crate::rundir`] —
//! `summary.json` (the [`RunSummary`]: shown as a table of its scalar fields, nested keys
//! dotted), `events.json` (the [`EventRecord`]s: the event table, one column per field),
//! and every PNG in the directory and its `plots/` folder (inlined as data URIs) — and
//! writes
//! `DIR/report.html`, readable offline with no other file. When `summary.json` is there
//! the report opens with the run's inputs (structure, load file, integrator, dt,
//! substeps); when `catalog.json` (the [`crate::catalog`]) is there it adds the
//! catalogue's per-run figures, the event counts per joint and the sensor responses.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use serde_json::Value;

use crate::rundir::{read_events, read_json, EventRecord, RunDirError, RunSummary, EVENTS_FILE};

/// Errors writing a report: the run directory's files could not be read (malformed JSON
/// names the file, line and column) or the report could not be written.
pub type ReportError = RunDirError;

/// `catalog.json` (written by [`crate::catalog::Catalog::write`]), if the run has one.
fn read_catalog(path: &Path) -> Result<Option<Value>, ReportError> {
    if path.exists() {
        read_json(path).map(Some)
    } else {
        Ok(None)
    }
}

/// A typed value as the JSON object the tables render.
fn as_value<T: serde::Serialize>(v: &T) -> Value {
    serde_json::to_value(v).unwrap_or(Value::Null)
}

/// Escape text for HTML.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// An `events.json` key with its unit, for the event table's header: the key's unit
/// suffix (`t_s`, `step_m`, `force_before_n`, `energy_released_j`, `mean_temperature_k`)
/// written as a unit in parentheses.
fn column_label(key: &str) -> String {
    const UNITS: [(&str, &str); 7] = [
        ("_m_s2", "m/s²"),
        ("_hz", "Hz"),
        ("_s", "s"),
        ("_m", "m"),
        ("_n", "N"),
        ("_j", "J"),
        ("_k", "K"),
    ];
    UNITS
        .iter()
        .find_map(|(suffix, unit)| key.strip_suffix(suffix).map(|b| format!("{b} ({unit})")))
        .unwrap_or_else(|| key.to_string())
}

fn scalar(v: &Value) -> String {
    match v {
        Value::Null => "–".into(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => format_number(x),
            _ => n.to_string(),
        },
        Value::String(s) => s.clone(),
        Value::Array(a) if a.iter().all(|x| !x.is_object() && !x.is_array()) => {
            a.iter().map(scalar).collect::<Vec<_>>().join(", ")
        }
        other => other.to_string(),
    }
}

/// The opening of a self-contained HTML page: head, style sheet, `<h1>` title.
pub(crate) fn html_head(title: &str) -> String {
    let t = escape(title);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>\
body{{font-family:sans-serif;margin:2em;max-width:1200px}}table{{border-collapse:collapse;margin:1em 0}}\
td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right;font-size:13px}}th{{background:#eee}}\
td.k{{text-align:left}}img{{max-width:100%;border:1px solid #ddd;margin:0.5em 0}}</style></head>\n<body>\n<h1>{t}</h1>\n"
    )
}

/// A PNG inlined as a data URI in a `<figure>` captioned with `name`.
pub(crate) fn inline_png(name: &str, png: &[u8]) -> String {
    let n = escape(name);
    let data = base64::engine::general_purpose::STANDARD.encode(png);
    format!("<figure><img alt=\"{n}\" src=\"data:image/png;base64,{data}\"><figcaption>{n}</figcaption></figure>\n")
}

/// Numbers with 6 significant digits (engineering readability, no false precision).
pub(crate) fn format_number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.5e}")
    }
}

fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, String)>) {
    match v {
        Value::Object(map) => {
            for (k, x) in map {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        Value::Array(a) if a.iter().any(|x| x.is_object()) => {
            out.push((prefix.to_string(), format!("{} entries", a.len())));
        }
        other => out.push((prefix.to_string(), scalar(other))),
    }
}

fn images(dir: &Path) -> Result<Vec<(String, Vec<u8>)>, ReportError> {
    let mut found = Vec::new();
    for d in [dir.to_path_buf(), dir.join("plots")] {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        let mut paths: Vec<PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("png")))
            .collect();
        paths.sort();
        for p in paths {
            let bytes = std::fs::read(&p).map_err(|e| RunDirError::io(&p, &e))?;
            let name = p.strip_prefix(dir).unwrap_or(&p).display().to_string();
            found.push((name, bytes));
        }
    }
    Ok(found)
}

fn row(html: &mut String, key: &str, value: &str) {
    let _ = writeln!(
        html,
        "<tr><td class=\"k\">{}</td><td>{}</td></tr>",
        escape(key),
        escape(value)
    );
}

/// The run's inputs (structure, load file, integrator, dt, substeps) from `summary.json`.
fn inputs_section(html: &mut String, summary: &Value) {
    const KEYS: [(&str, &str); 8] = [
        ("structure", "structure"),
        ("load", "load file"),
        ("integrator", "integrator"),
        ("dt", "time step dt (s)"),
        ("substeps", "solver substeps"),
        ("steps", "steps"),
        ("simulated_seconds", "simulated time (s)"),
        ("status", "status"),
    ];
    html.push_str("<h2>Inputs</h2>\n<table id=\"inputs\">\n");
    for (key, label) in KEYS {
        let value = summary.get(key).map_or_else(|| "–".to_string(), scalar);
        row(html, label, &value);
    }
    html.push_str("</table>\n");
}

fn opt_number(v: Option<&Value>) -> String {
    v.map_or_else(|| "–".to_string(), scalar)
}

/// The catalogue's per-run figures, per-joint counts and per-event sensor responses
/// (`catalog.json`, as written by [`crate::catalog::Catalog::write`]).
fn catalog_section(html: &mut String, c: &Value) {
    html.push_str("<h2>Event catalogue</h2>\n");
    let run = c.get("run");
    let get = |k: &str| run.and_then(|r| r.get(k));
    html.push_str("<table id=\"catalog-run\">\n");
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
        row(html, label, &opt_number(get(key)));
    }
    if let Some(k) = get("largest_event").and_then(Value::as_u64) {
        row(
            html,
            "largest event (most energy released)",
            &format!("#{}", k + 1),
        );
    }
    if let Some(f) = c.get("sample_rate_hz") {
        row(html, "history sample rate (Hz)", &scalar(f));
    }
    html.push_str("</table>\n");
    if let Some(joints) = get("per_joint").and_then(Value::as_array) {
        html.push_str(
            "<h3>Events per joint</h3>\n<table id=\"joint-counts\">\n<tr><th>joint</th><th>Fs (N)</th><th>positive</th><th>negative</th><th>total</th><th>energy released (J)</th><th>heating</th><th>cooling</th><th>critical |dT| (K)</th></tr>\n",
        );
        for j in joints {
            let cell = |k: &str| escape(&opt_number(j.get(k)));
            let _ = writeln!(
                html,
                "<tr><td class=\"k\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                cell("joint"),
                cell("static_force"),
                cell("positive"),
                cell("negative"),
                cell("total"),
                cell("energy_released"),
                cell("heating"),
                cell("cooling"),
                cell("critical_delta_t_k")
            );
        }
        html.push_str("</table>\n");
    }
    let events = c.get("events").and_then(Value::as_array);
    if let Some(events) = events.filter(|e| !e.is_empty()) {
        html.push_str(
            "<h3>Sensor responses</h3>\n<p>Peak acceleration magnitude (pre-event mean removed), arrival at the threshold fraction of the peak, arrival rank and dominant frequencies in each event's window. One row per event and sensor; all events are in <code>events.csv</code>.</p>\n<table id=\"sensor-responses\">\n<tr><th>event</th><th>joint</th><th>t (s)</th><th>sensor</th><th>peak (m/s²)</th><th>arrival (s)</th><th>rank</th><th>dominant frequencies (Hz)</th></tr>\n",
        );
        for e in events {
            let idx = e.get("index").and_then(Value::as_u64).map_or(0, |i| i + 1);
            let joint = e.get("joint").map(scalar).unwrap_or_default();
            // `t`: a catalogue written by an earlier version.
            let t = opt_number(e.get("t_s").or_else(|| e.get("t")));
            for s in e
                .get("sensors")
                .and_then(Value::as_array)
                .into_iter()
                .flatten()
            {
                let freqs = s
                    .get("dominant_frequencies")
                    .and_then(Value::as_array)
                    .map(|a| {
                        a.iter()
                            .filter_map(|p| p.get("frequency").and_then(Value::as_f64))
                            .map(|f| format!("{f:.1}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    })
                    .unwrap_or_default();
                let _ = writeln!(
                    html,
                    "<tr class=\"sensor\"><td>{idx}</td><td class=\"k\">{}</td><td>{}</td><td class=\"k\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                    escape(&joint),
                    escape(&t),
                    escape(&opt_number(s.get("node"))),
                    escape(&opt_number(s.get("peak"))),
                    escape(&opt_number(s.get("arrival_time"))),
                    escape(&opt_number(s.get("arrival_rank"))),
                    escape(&freqs)
                );
            }
        }
        html.push_str("</table>\n");
    }
}

/// Write `dir/report.html` from the run's results; returns its path.
pub fn write_report(dir: &Path, title: &str) -> Result<PathBuf, ReportError> {
    let summary = RunSummary::read_dir(dir)?.map(|s| as_value(&s));
    let events_path = dir.join(EVENTS_FILE);
    let events: Option<Vec<EventRecord>> = if events_path.exists() {
        Some(read_events(&events_path)?)
    } else {
        None
    };
    let mut html = html_head(title);
    if let Some(v) = &summary {
        inputs_section(&mut html, v);
    }
    let catalog = read_catalog(&dir.join("catalog.json"))?;
    if let Some(c) = &catalog {
        catalog_section(&mut html, c);
    }
    html.push_str("<h2>Summary</h2>\n");
    match &summary {
        Some(v) => {
            let mut rows = Vec::new();
            flatten("", v, &mut rows);
            html.push_str("<table id=\"summary\">\n");
            for (k, v) in rows {
                // The energy residual says whether it is within the run's bound.
                let v = match (k.as_str(), v.parse::<f64>()) {
                    ("energy_residual_relative", Ok(x)) => {
                        format!("{v} ({})", crate::rundir::residual_verdict(x))
                    }
                    _ => v,
                };
                let _ = writeln!(
                    html,
                    "<tr><td class=\"k\">{}</td><td>{}</td></tr>",
                    escape(&k),
                    escape(&v)
                );
            }
            html.push_str("</table>\n");
        }
        None => html.push_str("<p>No <code>summary.json</code> in this run directory.</p>\n"),
    }
    html.push_str("<h2>Events</h2>\n");
    match events.map(|list| list.iter().map(as_value).collect::<Vec<_>>()) {
        Some(list) if !list.is_empty() => {
            let mut columns: Vec<String> = Vec::new();
            for e in &list {
                if let Some(map) = e.as_object() {
                    for k in map.keys() {
                        if !columns.contains(k) {
                            columns.push(k.clone());
                        }
                    }
                }
            }
            let _ = writeln!(
                html,
                "<p>{} events.</p>\n<table id=\"events\">\n<tr><th>#</th>",
                list.len()
            );
            for c in &columns {
                let _ = write!(html, "<th>{}</th>", escape(&column_label(c)));
            }
            html.push_str("</tr>\n");
            for (i, e) in list.iter().enumerate() {
                let _ = write!(html, "<tr><td>{}</td>", i + 1);
                for c in &columns {
                    let cell = e.get(c).map(scalar).unwrap_or_default();
                    let _ = write!(html, "<td>{}</td>", escape(&cell));
                }
                html.push_str("</tr>\n");
            }
            html.push_str("</table>\n");
        }
        _ => html.push_str("<p id=\"events\">No slip events.</p>\n"),
    }
    let imgs = images(dir)?;
    if !imgs.is_empty() {
        html.push_str("<h2>Plots</h2>\n");
        for (name, png) in imgs {
            html.push_str(&inline_png(&name, &png));
        }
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
    fn report_contains_summary_events_and_inlined_images() {
        let dir = tempfile::tempdir().unwrap();
        RunSummary {
            structure: "s".into(),
            load: "l.toml".into(),
            structure_file: None,
            load_file: None,
            integrator: "fixed".into(),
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
            html.contains("energy.thermal_work") && html.contains("0.0015"),
            "{html}"
        );
        assert!(html.contains("(within the 5e-2 bound)"), "{html}");
        assert!(html.contains("j&lt;1&gt;"));
        assert_eq!(html.matches("<tr><td>").count(), 2);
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
