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
mod histogram;
mod time_series;
mod xy;

pub use heatmap::Heatmap;
pub use histogram::{Binned, Histogram};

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
    let pad = if span > 1e-12 * lo.abs().max(hi.abs()) && span > 0.0 {
        0.05 * span
    } else if lo != 0.0 {
        0.5 * lo.abs()
    } else {
        1.0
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
            (2.0 - span.log10().floor()).clamp(0.0, 8.0) as usize
        } else {
            3
        };
        format!("{v:.digits$}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_pngs_and_reports_errors() {
        let dir = tempfile::tempdir().unwrap();
        let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.05).collect();
        let y: Vec<f64> = t.iter().map(|t| t.sin()).collect();
        let mut z = y.clone();
        z[10] = f64::NAN;
        let path = dir.path().join("ts.png");
        TimeSeriesFigure::new("test")
            .x_label("t (s)")
            .panel(
                Panel::new("y (m)")
                    .series("sin", &t, &y)
                    .series("gappy", &t, &z),
            )
            .panel(Panel::new("zero (N)").series("0", &t, &vec![0.0; t.len()]))
            .events(vec![1.0, 2.0, f64::NAN])
            .save_png(&path)
            .unwrap();
        assert_eq!(&std::fs::read(&path).unwrap()[1..4], b"PNG");
        let path = dir.path().join("xy.png");
        XyPlot::new("xy")
            .labels("x (-)", "y (-)")
            .series("s", &t, &y)
            .markers(vec![1.0])
            .points(true)
            .save_png(&path)
            .unwrap();
        assert!(path.exists());
        let empty = TimeSeriesFigure::new("empty").save_png(dir.path().join("e.png"));
        assert!(matches!(empty, Err(PlotError::Empty { .. })));
        let nan = XyPlot::new("nan")
            .series("n", &[f64::NAN], &[1.0])
            .save_png(dir.path().join("n.png"));
        assert!(matches!(nan, Err(PlotError::Empty { .. })));
        let bad = XyPlot::new("bad")
            .series("s", &t, &y)
            .save_png("/nonexistent-dir/x.png");
        assert!(matches!(bad, Err(PlotError::Backend { .. })), "{bad:?}");
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick(-1e-17, 1.0), "0.00");
        assert_eq!(tick(0.25, 1.0), "0.25");
        assert_eq!(tick(1234.0, 2000.0), "1234");
        assert_eq!(tick(2.5e-6, 1e-5), "2.50e-6");
    }
}
