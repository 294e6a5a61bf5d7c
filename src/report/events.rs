//! The table of events (one row per slip, each linking to its panels when it is plotted)
//! and the panels of the top N events by released energy.

use std::fmt::Write as _;

use serde_json::Value;

use crate::catalog::plots::event_figures;
use crate::rundir::EventRecord;

use super::figures::Figures;
use super::html::{collapsible, escape, header, num, time_s};
use super::sensors::event_sensor_rows;

/// The catalogue's entry of event `k` (`catalog.json`'s `events[k]`).
pub(crate) fn catalog_event(catalog: Option<&Value>, k: usize) -> Option<&Value> {
    catalog?.get("events")?.as_array()?.get(k)
}

/// The event's dominant frequency: the first dominant frequency of the acceleration
/// sensor with the largest peak (Hz).
fn dominant_frequency(e: Option<&Value>) -> Option<f64> {
    let sensors = e?.get("sensors")?.as_array()?;
    let best = sensors
        .iter()
        .filter(|s| s.get("unit").and_then(Value::as_str) == Some("m_s2"))
        .max_by(|a, b| {
            let p = |s: &Value| s.get("peak").and_then(Value::as_f64).unwrap_or(0.0);
            p(a).total_cmp(&p(b))
        })?;
    best.get("dominant_frequencies")?
        .as_array()?
        .first()?
        .get("frequency")?
        .as_f64()
}

/// `<table id="events">`: one row per event (`id="event-row-<n>"`), linking to the event's
/// panels when they are in the report (`plotted`).
pub(crate) fn events_table(
    html: &mut String,
    events: &[EventRecord],
    catalog: Option<&Value>,
    plotted: &[usize],
) {
    html.push_str("<h2 id=\"events-list\">Events</h2>\n");
    if events.is_empty() {
        html.push_str("<p id=\"events\">No slip events.</p>\n");
        return;
    }
    let seats = events.iter().any(|e| e.kind.is_some());
    let step = if seats {
        "step (µm; seat: µrad)"
    } else {
        "step (µm)"
    };
    let force = if seats {
        "force before (N; seat: N m)"
    } else {
        "force before (N)"
    };
    let mut t = String::from("<table id=\"events\">\n");
    header(
        &mut t,
        &[
            "#",
            "t (s)",
            "joint",
            "direction",
            step,
            force,
            "energy released (J)",
            "dominant frequency (Hz)",
            "mean member temperature (K)",
            "trend",
            "panels",
        ],
    );
    for (k, e) in events.iter().enumerate() {
        let c = catalog_event(catalog, k);
        let trend = c
            .and_then(|c| c.get("trend"))
            .and_then(Value::as_str)
            .unwrap_or("–");
        let link = if plotted.contains(&k) {
            format!("<a href=\"#event-{}\">panels</a>", k + 1)
        } else {
            String::new()
        };
        let _ = writeln!(
            t,
            "<tr id=\"event-row-{n}\"><td>{n}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{link}</td></tr>",
            time_s(e.t),
            escape(&e.joint),
            if e.direction > 0.0 { "+" } else { "−" },
            num(e.step * 1e6),
            num(e.force_before),
            num(e.energy_released),
            dominant_frequency(c).map_or_else(|| "–".into(), num),
            num(e.mean_temperature_k),
            escape(trend),
            n = k + 1,
        );
    }
    t.push_str("</table>\n");
    let _ = writeln!(
        html,
        "<p>{} events; the {} that released the most energy have their own panels below.</p>",
        events.len(),
        plotted.len()
    );
    // Open unless very long: the table is how one finds an event.
    html.push_str(&collapsible(
        "Every event",
        events.len(),
        events.len() <= 50,
        t,
    ));
}

/// The panels of the `plotted` events (response, band-pass, spectrum, the triggered
/// record nearest to each), each in `<section id="event-<n>">` with its sensor table.
pub(crate) fn event_panels(
    html: &mut String,
    events: &[EventRecord],
    catalog: Option<&Value>,
    plotted: &[usize],
    records: &[(usize, String)],
    figs: &mut Figures,
) {
    if plotted.is_empty() {
        return;
    }
    let _ = writeln!(
        html,
        "<h2 id=\"event-panels\">The {} events that released the most energy</h2>",
        plotted.len()
    );
    for &k in plotted {
        let e = &events[k];
        let _ = writeln!(
            html,
            "<section class=\"event\" id=\"event-{n}\"><h3>Event {n}: {} at t = {} s, {} J released</h3>",
            escape(&e.joint),
            time_s(e.t),
            num(e.energy_released),
            n = k + 1
        );
        if let Some(c) = catalog_event(catalog, k) {
            html.push_str(&event_sensor_rows(c));
        }
        for f in event_figures(k) {
            html.push_str(&figs.take(&f));
        }
        for (_, png) in records.iter().filter(|(e, _)| *e == k) {
            html.push_str(&figs.take(png));
        }
        html.push_str("</section>\n");
    }
}
