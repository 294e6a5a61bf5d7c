//! Small reusable plotting helpers on plotters' bitmap backend: stacked time-series
//! panels sharing a time axis ([`TimeSeriesFigure`]), x-y line plots ([`XyPlot`]) and
//! heat maps with a colour bar ([`Heatmap`], for spectrograms).
//!
//! ```no_run
//! use thermal_creak::plot::{Panel, TimeSeriesFigure};
//! let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.1).collect();
//! let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
//! TimeSeriesFigure::new("demo")
//!     .x_label("time (s)")
//!     .panel(Panel::new("displacement (m)").series("x", &t, &y))
//!     .events(vec![3.0, 6.0])
//!     .save_png("demo.png")
//!     .unwrap();
//! ```

mod heatmap;
mod time_series;
mod xy;

pub use heatmap::Heatmap;

pub use time_series::{Panel, Series, TimeSeriesFigure};
pub use xy::XyPlot;

use plotters::style::RGBColor;

/// Errors writing a plot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// Nothing to draw.
    #[error("plot `{title}` has no finite data to draw")]
    Empty {
        /// The figure's title.
        title: String,
    },
    /// The drawing backend failed (file not writable, font missing, ...).
    #[error("cannot draw `{path}`: {message}")]
    Backend {
        /// The output file.
        path: String,
        /// The backend's message.
        message: String,
    },
}

/// The series colour palette (colour-blind friendly, Okabe-Ito).
pub(crate) const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(0, 0, 0),
];

/// Finite range of values, padded; `None` if there is none.
pub(crate) fn range<'a>(values: impl Iterator<Item = &'a f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &v in values {
        if v.is_finite() {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return None;
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        0.5 * lo.abs().max(1e-12)
    };
    Some((lo - pad, hi + pad))
}

/// Tick label with about four significant digits and no negative zero.
pub(crate) fn tick(v: f64, span: f64) -> String {
    let v = if v.abs() <= 1e-9 * span.abs() { 0.0 } else { v };
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{v:.2e}")
    } else {
        let digits = if span > 0.0 {
            (3.0 - span.log10().floor()).clamp(0.0, 8.0) as usize
        } else {
            3
        };
        format!("{v:.digits$}")
    }
}
