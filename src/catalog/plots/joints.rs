//! Results for many joints: `slip_map.png` (which joint slipped when, coloured by the
//! step) and `events_vs_temperature.png` (events at the mean temperature, heating and
//! cooling marked).

use crate::catalog::build::mean_temperature;
use crate::plot::Scatter;
use crate::rundir::interpolate;

use super::{CatalogError, Figures};

impl Figures<'_> {
    /// `slip_map.png`: one row per friction joint (in the structure's order; every joint,
    /// so that the ones that never slipped show as empty rows), one point per slip at its
    /// breakaway time, coloured by its step (µm, or µrad for a seat).
    pub(super) fn slip_map(&mut self) -> Result<(), CatalogError> {
        let cat = self.catalog;
        if cat.events.is_empty() {
            return Ok(());
        }
        let names: Vec<String> = cat.run.per_joint.iter().map(|j| j.joint.clone()).collect();
        let (mut t, mut row, mut step) = (Vec::new(), Vec::new(), Vec::new());
        for e in &cat.events {
            let Some(r) = names.iter().position(|n| *n == e.event.joint) else {
                continue;
            };
            t.push(e.event.t);
            row.push(r as f64);
            step.push(e.event.step * 1e6);
        }
        let rotation = cat.events.iter().any(|e| e.event.kind.is_some());
        let unit = if rotation { "µm or µrad" } else { "µm" };
        let slipped = cat.run.per_joint.iter().filter(|j| j.total > 0).count();
        let height = (140 + 26 * names.len() as u32).clamp(360, 1600);
        let p = self.out.join("slip_map.png");
        Scatter::new(format!(
            "{}: which joint slipped when ({} events at {slipped} of {} joints), coloured by step",
            self.name(),
            cat.events.len(),
            names.len()
        ))
        .labels("breakaway time (s)", "friction joint")
        .coloured(format!("step ({unit})"), &t, &row, &step)
        .categories(names)
        .size(1400, height)
        .save_png(&p)?;
        self.wrote(p);
        Ok(())
    }

    /// `events_vs_temperature.png`: the cumulative event count at the mean group
    /// temperature of each breakaway, the events while cooling (blue) and while heating
    /// (orange) in two colours (the catalogue's `trend`).
    pub(super) fn events_vs_temperature(&mut self) -> Result<(), CatalogError> {
        if self.catalog.events.is_empty() {
            return Ok(());
        }
        let mean = mean_temperature(self.h);
        let time = self.h.time();
        let mut groups: [(Vec<f64>, Vec<f64>); 3] = Default::default();
        for (i, e) in self.catalog.events.iter().enumerate() {
            let temp = interpolate(time, &mean, e.event.t);
            if !temp.is_finite() {
                continue;
            }
            let g = match e.trend.as_deref() {
                Some("cooling") => 0,
                Some("heating") => 1,
                _ => 2,
            };
            groups[g].0.push(temp);
            groups[g].1.push((i + 1) as f64);
        }
        if groups.iter().all(|g| g.0.is_empty()) {
            return Ok(());
        }
        let mut plot = Scatter::new(format!(
            "{}: slip events against the mean temperature at breakaway",
            self.name()
        ))
        .labels(
            "mean group temperature at breakaway (K)",
            "cumulative events",
        )
        .size(1200, 700);
        for (g, name) in groups
            .iter()
            .zip(["cooling", "heating", "temperature flat"])
        {
            if !g.0.is_empty() {
                plot = plot.group(format!("{name} ({})", g.0.len()), &g.0, &g.1);
            }
        }
        let p = self.out.join("events_vs_temperature.png");
        plot.save_png(&p)?;
        self.wrote(p);
        Ok(())
    }
}
