//! Results per joint: the catalogue's table of counts, energy, heating/cooling split and
//! critical |dT| per friction joint, the slip map and the events against temperature.

use std::fmt::Write as _;

use serde_json::Value;

use super::figures::Figures;
use super::html::{cell, collapsible, escape, header};

/// `<table id="joint-counts">` (the joints that slipped first, by released energy; then
/// the others, in the structure's order) and the per-joint figures.
pub(crate) fn joints_section(html: &mut String, c: &Value, figs: &mut Figures) {
    let Some(joints) = c
        .get("run")
        .and_then(|r| r.get("per_joint"))
        .and_then(Value::as_array)
    else {
        return;
    };
    let total = |j: &Value| j.get("total").and_then(Value::as_u64).unwrap_or(0);
    let energy = |j: &Value| {
        j.get("energy_released")
            .and_then(Value::as_f64)
            .unwrap_or(0.0)
    };
    let mut order: Vec<&Value> = joints.iter().collect();
    // Stable: joints without slips keep the structure's order.
    order.sort_by(|a, b| {
        (total(b) > 0)
            .cmp(&(total(a) > 0))
            .then(energy(b).total_cmp(&energy(a)))
    });
    let slipped = joints.iter().filter(|j| total(j) > 0).count();
    let _ = writeln!(
        html,
        "<h2 id=\"joints\">Joints</h2>\n<p>{slipped} of {} friction joints slipped. Critical |dT|: the smallest |T_mean(event) − T_mean(start)| over the joint's slips (no slip below it).</p>",
        joints.len()
    );
    let mut t = String::from("<table id=\"joint-counts\">\n");
    header(
        &mut t,
        &[
            "joint",
            "Fs (N; seat: N m)",
            "positive",
            "negative",
            "total",
            "energy released (J)",
            "heating",
            "cooling",
            "critical |dT| (K)",
        ],
    );
    for j in order {
        let v = |k: &str| escape(&cell(j.get(k)));
        let _ = writeln!(
            t,
            "<tr><td class=\"k\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            v("joint"),
            v("static_force"),
            v("positive"),
            v("negative"),
            v("total"),
            v("energy_released"),
            v("heating"),
            v("cooling"),
            v("critical_delta_t_k")
        );
    }
    t.push_str("</table>\n");
    html.push_str(&collapsible("Events per joint", joints.len(), true, t));
    html.push_str(&figs.take("slip_map.png"));
    html.push_str(&figs.take("events_vs_temperature.png"));
}
