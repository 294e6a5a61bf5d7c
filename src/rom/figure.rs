//! The figures of a dimensionless run (thermal and element displacements, slip,
//! accelerations and interface force against `tau`, slips marked) and of a
//! transmissibility sweep.

use std::path::Path;

use crate::plot::{Panel, PlotError, TimeSeriesFigure, XyPlot};

use super::output::{DimensionlessRun, SweepRun};
use super::{ElementKind, Sample};

impl DimensionlessRun<'_> {
    /// The figure's title: element, parameters and the load SPEC.
    fn title(&self) -> String {
        let d = self.dims;
        let mut extra = String::new();
        if d.element == ElementKind::Dynamic {
            extra += &format!(", mu {}", d.mu);
        }
        if let Some(k0) = d.kappa0 {
            extra += &format!(", kappa0 {k0}");
        }
        if let Some(m0) = d.mu0 {
            extra += &format!(", mu0 {m0}");
        }
        if d.zeta > 0.0 {
            extra += &format!(", zeta {}", d.zeta);
        }
        format!(
            "{} creak element: kappa {}, alpha_r {}, fk {}{extra}; load {}",
            match d.element {
                ElementKind::Static => "static",
                ElementKind::Dynamic => "dynamic",
            },
            d.kappa,
            d.alpha_r,
            d.fk,
            self.load.0
        )
    }

    /// Draw the sampled histories into the PNG `path` (the run needs samples).
    pub fn write_png(&self, path: &Path) -> Result<(), PlotError> {
        let samples = &self.run.samples;
        let col = |f: fn(&Sample) -> f64| samples.iter().map(f).collect::<Vec<f64>>();
        let t = col(|s| s.t);
        let mut disp = Panel::new("element displ. (x*)")
            .series("xi1 pin", &t, &col(|s| s.x1))
            .series("xi2 slider", &t, &col(|s| s.x2));
        if samples.iter().any(|s| s.x3.is_finite()) {
            disp = disp.series("xi3 structure", &t, &col(|s| s.x3));
        }
        let mut acc = Panel::new("accel. (x* omega^2)").series("dxi''", &t, &col(|s| s.rel_acc));
        if samples.iter().any(|s| s.a3.is_finite()) {
            acc = acc.series("xi3''", &t, &col(|s| s.a3));
        }
        TimeSeriesFigure::new(self.title())
            .x_label("tau = omega t (-)")
            .panel(
                Panel::new("thermal displ. (x*)")
                    .series("xi1t", &t, &col(|s| s.x1t))
                    .series("xi2t", &t, &col(|s| s.x2t)),
            )
            .panel(disp)
            .panel(Panel::new("slip dxi (x*)").series("dxi = xi1 - xi2", &t, &col(|s| s.dx)))
            .panel(acc)
            .panel(Panel::new("interface force (Fs)").series("f", &t, &col(|s| s.force)))
            .events(self.run.slips.iter().map(|s| s.t).collect())
            .event_label("slip")
            .save_png(path)
    }
}

impl SweepRun<'_> {
    /// Draw `H` against `omega_c / omega` (simulated and the periodic-step limit, the
    /// first subharmonic ratios marked) into the PNG `path`.
    pub fn write_png(&self, path: &Path) -> Result<(), PlotError> {
        let s = self.sweep;
        let x: Vec<f64> = self.points.iter().map(|p| p.ratio).collect();
        let h: Vec<f64> = self.points.iter().map(|p| p.h).collect();
        let hp: Vec<f64> = self.points.iter().map(|p| p.h_periodic).collect();
        XyPlot::new(format!(
            "Transmissibility, static element kappa {} fk {}, kappa0 {}, zeta {}",
            s.kappa, s.fk, s.kappa0, s.zeta
        ))
        .labels("omega_c / omega (-)", "H = max|xi3''| / (1 - fk) (-)")
        .series("periodic steps, weak-coupling limit", &x, &hp)
        .series("simulated coupled model", &x, &h)
        .markers(vec![1.0, 0.5, 1.0 / 3.0, 0.25])
        .points(true)
        .save_png(path)
    }
}
