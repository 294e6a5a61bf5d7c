//! The run-long histories: `temperatures.png`, `forces.png` (the joints that slipped
//! against their friction limit, their slips marked) and `slip.png`.

use crate::plot::{format_sig, Panel, TimeSeriesFigure};
use crate::rundir::joint_columns;
use crate::structure::{FrictionJoint, Structure};

use super::{CatalogError, Figures, MAX_JOINT_PANELS};

impl Figures<'_> {
    /// A time-history figure with the slip events marked.
    pub(super) fn timeline(&self, title: String) -> TimeSeriesFigure {
        TimeSeriesFigure::new(title)
            .x_label("time (s)")
            .events(self.event_times.clone())
            .event_label(self.label.as_str())
    }

    /// `temperatures.png`.
    pub(super) fn temperatures(&mut self) -> Result<(), CatalogError> {
        let h = self.h;
        let groups = h.temperature_columns();
        if groups.is_empty() || h.is_empty() {
            return Ok(());
        }
        let mut panel = Panel::new("temperature (K)");
        for (g, c) in &groups {
            panel = panel.series(g.as_str(), h.time(), &h.columns[*c]);
        }
        let p = self.out.join("temperatures.png");
        self.timeline(format!("{}: temperature groups", self.name()))
            .panel(panel)
            .size(1400, 420)
            .save_png(&p)?;
        self.wrote(p);
        Ok(())
    }

    /// The joints `forces.png` and `slip.png` show: those that slipped, the most
    /// energetic first, else every joint; at most [`MAX_JOINT_PANELS`].
    fn plotted_joints<'s>(&self, structure: &'s Structure) -> Vec<&'s FrictionJoint> {
        let joints = structure.friction_joints();
        let counts = &self.catalog.run.per_joint;
        let energy = |j: &FrictionJoint| {
            counts
                .iter()
                .find(|c| c.joint == j.name)
                .map_or((0, 0.0), |c| (c.total, c.energy_released))
        };
        let mut slipped: Vec<&FrictionJoint> = joints.iter().filter(|j| energy(j).0 > 0).collect();
        slipped.sort_by(|a, b| energy(b).1.total_cmp(&energy(a).1));
        if slipped.is_empty() {
            slipped = joints.iter().collect();
        }
        slipped.truncate(MAX_JOINT_PANELS);
        slipped
    }

    /// `forces.png` and `slip.png`.
    pub(super) fn joints(&mut self, structure: &Structure) -> Result<(), CatalogError> {
        let (h, time) = (self.h, self.h.time());
        let joints = self.plotted_joints(structure);
        if joints.is_empty() || h.is_empty() {
            return Ok(());
        }
        let name = self.name();
        let slipping = self.catalog.run.per_joint.iter().filter(|c| c.total > 0);
        let shown = match slipping.count() {
            0 => "no joint slipped".to_string(),
            n if n > joints.len() => format!("{} of the {n} joints that slipped", joints.len()),
            n => format!("the {n} joint(s) that slipped"),
        };
        let mut forces = TimeSeriesFigure::new(format!(
            "{name}: joint force against the friction limit ({shown})"
        ))
        .x_label("time (s)");
        let mut slips = TimeSeriesFigure::new(format!(
            "{name}: relative displacement at the joints ({shown})"
        ))
        .x_label("time (s)");
        let ends = [time[0], time[time.len() - 1]];
        for j in joints {
            let [slip_column, force_column] = joint_columns(&j.name, j.kind);
            let f = h.require(&force_column)?;
            let s = h.require(&slip_column)?;
            let own: Vec<f64> = self
                .catalog
                .events
                .iter()
                .filter(|e| e.event.joint == j.name)
                .map(|e| e.event.t)
                .collect();
            let fs = j.static_force;
            let (what, unit, limit) = if j.kind.is_rotation() {
                ("moment", "N m", "Ms (nominal μ N r)")
            } else {
                ("force", "N", "Fs")
            };
            let marks = format!("slips of {} ({})", j.name, own.len());
            forces = forces.panel(
                Panel::new(format!("{} {what} ({unit})", j.name))
                    .series(format!("interface {what}"), time, f)
                    .series(
                        format!("+{limit} = {} {unit}", format_sig(fs, 4)),
                        &ends,
                        &[fs, fs],
                    )
                    .series(format!("−{limit}"), &ends, &[-fs, -fs])
                    .markers(marks.clone(), own.clone()),
            );
            let (scale, slip_unit) = if j.kind.is_rotation() {
                (1e6, "µrad")
            } else {
                (1e6, "µm")
            };
            let scaled: Vec<f64> = s.iter().map(|v| v * scale).collect();
            slips = slips.panel(
                Panel::new(format!("{} slip ({slip_unit})", j.name))
                    .series("x1 − x2", time, &scaled)
                    .markers(marks, own),
            );
        }
        let p = self.out.join("forces.png");
        forces.save_png(&p)?;
        self.wrote(p);
        let p = self.out.join("slip.png");
        slips.save_png(&p)?;
        self.wrote(p);
        Ok(())
    }
}
