//! Small reusable plotting helpers on plotters' bitmap backend: stacked time-series
//! panels sharing a time axis ([`TimeSeriesFigure`]), x-y line plots ([`XyPlot`]) and
//! heat maps with a colour bar ([`Heatmap`], for spectrograms), scatter plots ([`Scatter`]:
//! point groups, value-coloured points, categorical rows) and projected structure
//! sketches ([`Sketch`]). Text is drawn with the
//! font bundled in the crate ([`FONT_TTF`], Liberation Sans, SIL OFL 1.1).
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

mod colour_bar;
mod font;
mod heatmap;
mod histogram;
mod scatter;
mod sketch;
mod time_series;
mod xy;

pub use font::FONT_TTF;
pub use heatmap::Heatmap;
pub use histogram::{Binned, Histogram};

pub use scatter::Scatter;
pub use sketch::{Sketch, SketchStyle};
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

/// The bundled font registered ([`font`]); a [`PlotError::Backend`] for `path` if it
/// cannot be.
pub(crate) fn font_ready(path: &str) -> Result<(), PlotError> {
    if font::ensure_font() {
        Ok(())
    } else {
        Err(PlotError::Backend {
            path: path.to_string(),
            message: "the bundled font assets/fonts/LiberationSans-Regular.ttf cannot be parsed"
                .into(),
        })
    }
}

/// The name of the figure file `path` in errors, once the bundled font is registered
/// ([`font_ready`]): what every `save_png` starts with.
pub(crate) fn png_target(path: &std::path::Path) -> Result<String, PlotError> {
    let name = path.display().to_string();
    font_ready(&name)?;
    Ok(name)
}

/// A drawing backend's error `e` on the figure file `name`.
pub(crate) fn backend_error(name: &str, e: &dyn std::fmt::Display) -> PlotError {
    PlotError::Backend {
        path: name.to_string(),
        message: e.to_string(),
    }
}

/// Draw a chart's legend at `pos` (translucent white box, grey border, 16 px labels).
pub(crate) fn draw_legend<'a, DB, CT>(
    chart: &mut plotters::chart::ChartContext<'a, DB, CT>,
    pos: plotters::chart::SeriesLabelPosition,
) -> Result<(), String>
where
    DB: plotters::prelude::DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    use plotters::style::{Color as _, BLACK, WHITE};
    chart
        .configure_series_labels()
        .position(pos)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 16))
        .draw()
        .map_err(|e| e.to_string())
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

/// `x` with `digits` significant digits (at least 1): plain notation from 1e-3 to 1e6,
/// else scientific (`1.235e-7`); trailing zeros kept so that the digits shown are the
/// digits meant (`200.0`, `0.01000`). Non-finite values print as Rust prints them.
pub fn format_sig(x: f64, digits: usize) -> String {
    let digits = digits.max(1);
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e6).contains(&a) {
        // Decimals after the point: digits - 1 - floor(log10 |x|), taken on the rounded
        // value (9.9996 with 4 digits is 10.00, not 9.9996).
        let mut e = a.log10().floor() as i32;
        let rounded = format!("{:.*e}", digits - 1, a);
        if let Some(exp) = rounded
            .split('e')
            .nth(1)
            .and_then(|v| v.parse::<i32>().ok())
        {
            e = exp;
        }
        let decimals = (digits as i32 - 1 - e).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{:.*e}", digits - 1, x)
    }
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
    fn significant_digits() {
        assert_eq!(format_sig(200.0, 4), "200.0");
        assert_eq!(format_sig(9999.99998, 4), "10000");
        assert_eq!(format_sig(0.012345678, 4), "0.01235");
        assert_eq!(format_sig(-1.23456e-7, 4), "-1.235e-7");
        assert_eq!(format_sig(9.99996, 4), "10.00");
        assert_eq!(format_sig(0.0, 4), "0");
        assert_eq!(format_sig(123456.0, 4), "123456");
        assert_eq!(format_sig(2.5e6, 4), "2.500e6");
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick(-1e-17, 1.0), "0.00");
        assert_eq!(tick(0.25, 1.0), "0.25");
        assert_eq!(tick(1234.0, 2000.0), "1234");
        assert_eq!(tick(2.5e-6, 1e-5), "2.50e-6");
    }
}
