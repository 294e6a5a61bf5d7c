//! The sensor responses of the catalogue, one row per event and sensor kind (each kind
//! with its own unit: m/s² for accelerations, strain, K, m), numbers with 4 significant
//! digits.

use std::fmt::Write as _;

use serde_json::Value;

use super::html::{collapsible, escape, header, num, time_s};

/// A sensor unit suffix's kind and unit for people.
pub(crate) fn kind_of(unit: &str) -> (&'static str, &'static str) {
    match unit {
        "m_s2" => ("acceleration", "m/s²"),
        "strain" => ("strain", "strain"),
        "K" => ("temperature", "K"),
        "m" => ("displacement", "m"),
        _ => ("other", ""),
    }
}

const KINDS: [&str; 4] = ["m_s2", "strain", "K", "m"];

const HEADER: [&str; 9] = [
    "event",
    "joint",
    "t (s)",
    "sensor kind",
    "largest peak",
    "at sensor",
    "first arrival after breakaway (ms)",
    "first to arrive",
    "peaks per sensor",
];

fn f64_of(v: &Value, k: &str) -> Option<f64> {
    v.get(k).and_then(Value::as_f64)
}

fn str_of<'a>(v: &'a Value, k: &str) -> &'a str {
    v.get(k).and_then(Value::as_str).unwrap_or("")
}

/// The rows of one catalogue event (`catalog.json`'s `events[k]`), one per sensor kind
/// present, written into `out`; returns how many.
fn rows_of(out: &mut String, e: &Value) -> usize {
    let idx = e.get("index").and_then(Value::as_u64).map_or(0, |i| i + 1);
    let joint = str_of(e, "joint");
    let t = f64_of(e, "t_s").or_else(|| f64_of(e, "t"));
    let sensors: Vec<&Value> = e
        .get("sensors")
        .and_then(Value::as_array)
        .map(|a| a.iter().collect())
        .unwrap_or_default();
    let mut rows = 0;
    for unit in KINDS {
        let mine: Vec<&Value> = sensors
            .iter()
            .copied()
            .filter(|s| str_of(s, "unit") == unit)
            .collect();
        if mine.is_empty() {
            continue;
        }
        let (kind, symbol) = kind_of(unit);
        let peak = |s: &&Value| f64_of(s, "peak").unwrap_or(0.0);
        let largest = mine.iter().max_by(|a, b| peak(a).total_cmp(&peak(b)));
        let first = mine
            .iter()
            .filter(|s| f64_of(s, "arrival_time").is_some())
            .min_by(|a, b| {
                let at = |s: &&Value| f64_of(s, "arrival_time").unwrap_or(f64::INFINITY);
                at(a).total_cmp(&at(b))
            });
        let with_unit = |x: f64| format!("{} {symbol}", num(x));
        let all = mine
            .iter()
            .map(|s| format!("{}: {}", str_of(s, "node"), num(peak(s))))
            .collect::<Vec<_>>()
            .join(", ");
        let _ = writeln!(
            out,
            "<tr class=\"sensor\"><td>{idx}</td><td class=\"k\">{}</td><td>{}</td><td class=\"k\">{kind} ({symbol})</td><td>{}</td><td class=\"k\">{}</td><td>{}</td><td class=\"k\">{}</td><td class=\"k\">{}</td></tr>",
            escape(joint),
            t.map_or_else(|| "–".into(), time_s),
            largest.map_or_else(|| "–".into(), |s| escape(&with_unit(peak(s)))),
            largest.map_or("", |s| str_of(s, "node")),
            first
                .and_then(|s| Some((f64_of(s, "arrival_time")? - t?) * 1e3))
                .map_or_else(|| "–".into(), num),
            first.map_or("", |s| str_of(s, "node")),
            escape(&all)
        );
        rows += 1;
    }
    rows
}

/// `<table id="sensor-responses">` of every catalogued event, collapsed when long.
pub(crate) fn sensor_section(html: &mut String, c: &Value) {
    let Some(events) = c
        .get("events")
        .and_then(Value::as_array)
        .filter(|e| !e.is_empty())
    else {
        return;
    };
    html.push_str(
        "<h2 id=\"sensors\">Sensor responses</h2>\n<p class=\"note\">Per event and sensor kind: the largest peak (pre-event mean removed; accelerometers: magnitude), in the kind's unit, the first arrival at the threshold fraction of each sensor's peak, and every sensor's peak in that unit. Every sensor's arrival and dominant frequency are in <code>events.csv</code>.</p>\n",
    );
    let mut t = String::from("<table id=\"sensor-responses\">\n");
    header(&mut t, &HEADER);
    let rows: usize = events.iter().map(|e| rows_of(&mut t, e)).sum();
    t.push_str("</table>\n");
    html.push_str(&collapsible(
        "Sensor responses of every event",
        rows,
        false,
        t,
    ));
}

/// One event's sensor table (in its panel section), with the kinds as rows.
pub(crate) fn event_sensor_rows(e: &Value) -> String {
    let mut t = String::from("<table class=\"event-sensors\">\n");
    header(&mut t, &HEADER);
    let rows = rows_of(&mut t, e);
    t.push_str("</table>\n");
    if rows == 0 {
        String::new()
    } else {
        t
    }
}
