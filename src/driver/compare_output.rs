//! A comparison's files: `compare.json` and (with the `plot` feature) the overlay plot
//! `compare.png`.

use std::path::Path;

#[cfg(feature = "plot")]
use crate::plot::{Panel, TimeSeriesFigure};
use crate::rundir::RunDirError;
#[cfg(feature = "plot")]
use crate::rundir::{joint_columns, Histories};

use super::compare::Comparison;
use super::DriverError;

impl Comparison {
    /// Write `out/compare.json` (this comparison) and, with the `plot` feature,
    /// `out/compare.png` ([`Comparison::write_png`]); returns the JSON text.
    pub fn write(&self, out: &Path) -> Result<String, DriverError> {
        let json = out.join("compare.json");
        let text = serde_json::to_string_pretty(self).map_err(|e| RunDirError::io(&json, &e))?;
        std::fs::write(&json, &text).map_err(|e| RunDirError::io(&json, &e))?;
        #[cfg(feature = "plot")]
        self.write_png(out)?;
        Ok(text)
    }

    /// Write `out/compare.png`: the joint's slip and interface force, rapier from
    /// `out/rapier/histories.csv` against the ROM's samples, rapier's breakaways marked.
    #[cfg(feature = "plot")]
    pub fn write_png(&self, out: &Path) -> Result<(), DriverError> {
        let h = Histories::read_dir(&out.join("rapier"))?;
        let kind = self
            .element
            .seat
            .map_or(crate::structure::SlipKind::Axial, |s| s.kind);
        let [slip, force] = joint_columns(&self.joint, kind);
        let (t, slip, force) = (h.time(), h.require(&slip)?, h.require(&force)?);
        let rt: Vec<f64> = self.rom_run.samples.iter().map(|s| s.t).collect();
        let rdx: Vec<f64> = self.rom_run.samples.iter().map(|s| s.dx).collect();
        let rf: Vec<f64> = self.rom_run.samples.iter().map(|s| s.force).collect();
        // A seat's slip is a rotation, its interface force a moment.
        let (slip_label, force_label) = if self.element.seat.is_some() {
            ("slip (rad)", "seat moment (N m)")
        } else {
            ("slip dx (m)", "interface force (N)")
        };
        TimeSeriesFigure::new(format!(
            "{} / {}: rapier vs reduced-order model",
            self.structure, self.joint
        ))
        .x_label("time (s)")
        .panel(
            Panel::new(slip_label)
                .series("rapier", t, slip)
                .series("ROM", &rt, &rdx),
        )
        .panel(
            Panel::new(force_label)
                .series("rapier", t, force)
                .series("ROM", &rt, &rf),
        )
        .events(self.rapier.iter().map(|s| s.t).collect())
        .save_png(out.join("compare.png"))?;
        Ok(())
    }
}
