//! Heat maps on a regular grid (spectrograms), with a colour bar.

use plotters::prelude::*;

use super::colour_bar::colour_bar;
pub(crate) use super::colour_bar::viridis;
use super::{tick, PlotError};

/// A heat map of `z[ix][iy]` over cell centres `x[ix]`, `y[iy]` (regularly spaced),
/// coloured with viridis between the finite minimum and maximum of `z` (or a fixed range).
#[derive(Clone, Debug, PartialEq)]
pub struct Heatmap {
    title: String,
    x_label: String,
    y_label: String,
    z_label: String,
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<Vec<f64>>,
    z_range: Option<(f64, f64)>,
    size: (u32, u32),
}

fn edges(c: &[f64]) -> (f64, f64) {
    match c.len() {
        0 => (0.0, 1.0),
        1 => (c[0] - 0.5, c[0] + 0.5),
        n => {
            let d = (c[n - 1] - c[0]) / (n - 1) as f64;
            (c[0] - d / 2.0, c[n - 1] + d / 2.0)
        }
    }
}

impl Heatmap {
    /// A heat map with a title, 1400 x 700 px.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: "x".into(),
            y_label: "y".into(),
            z_label: "z".into(),
            x: Vec::new(),
            y: Vec::new(),
            z: Vec::new(),
            z_range: None,
            size: (1400, 700),
        }
    }

    /// Axis labels (with units) and the colour bar's label.
    #[must_use]
    pub fn labels(
        mut self,
        x: impl Into<String>,
        y: impl Into<String>,
        z: impl Into<String>,
    ) -> Self {
        self.x_label = x.into();
        self.y_label = y.into();
        self.z_label = z.into();
        self
    }

    /// The grid: cell centres and `z[ix][iy]`.
    #[must_use]
    pub fn data(mut self, x: &[f64], y: &[f64], z: Vec<Vec<f64>>) -> Self {
        self.x = x.to_vec();
        self.y = y.to_vec();
        self.z = z;
        self
    }

    /// Fix the colour range (values outside are clamped).
    #[must_use]
    pub fn z_range(mut self, lo: f64, hi: f64) -> Self {
        self.z_range = Some((lo, hi));
        self
    }

    /// Pixel size.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// Write as PNG.
    pub fn save_png(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlotError> {
        let path = path.as_ref();
        let name = super::png_target(path)?;
        let be = |e: &dyn std::fmt::Display| super::backend_error(&name, e);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in self.z.iter().flatten().filter(|v| v.is_finite()) {
            lo = lo.min(*v);
            hi = hi.max(*v);
        }
        if self.x.is_empty() || self.y.is_empty() || !lo.is_finite() {
            return Err(PlotError::Empty {
                title: self.title.clone(),
            });
        }
        let (lo, hi) = self.z_range.unwrap_or((lo, hi));
        let hi = if hi > lo { hi } else { lo + 1.0 };
        let (x0, x1) = edges(&self.x);
        let (y0, y1) = edges(&self.y);
        let root = BitMapBackend::new(path, self.size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| be(&e))?;
        let root = root
            .titled(&self.title, ("sans-serif", 26))
            .map_err(|e| be(&e))?;
        let (main, bar) = root.split_horizontally(self.size.0.saturating_sub(150));
        let mut chart = ChartBuilder::on(&main)
            .margin(10)
            .margin_right(16)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| be(&e))?;
        let (xs, ys) = (x1 - x0, y1 - y0);
        let xfmt = move |v: &f64| tick(*v, xs);
        let yfmt = move |v: &f64| tick(*v, ys);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .draw()
            .map_err(|e| be(&e))?;
        let dx = (x1 - x0) / self.x.len() as f64;
        let dy = (y1 - y0) / self.y.len() as f64;
        let cells = self.z.iter().enumerate().flat_map(|(ix, col)| {
            col.iter().enumerate().filter_map(move |(iy, v)| {
                let (cx, cy) = (*self.x.get(ix)?, *self.y.get(iy)?);
                let c = viridis((v - lo) / (hi - lo));
                Some(Rectangle::new(
                    [
                        (cx - dx / 2.0, cy - dy / 2.0),
                        (cx + dx / 2.0, cy + dy / 2.0),
                    ],
                    c.filled(),
                ))
            })
        });
        chart.draw_series(cells).map_err(|e| be(&e))?;

        colour_bar(&bar, lo, hi, &self.z_label).map_err(|e| be(&e))?;
        root.present().map_err(|e| be(&e))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viridis_ends_and_clamps() {
        assert_eq!(viridis(0.0), RGBColor(68, 1, 84));
        assert_eq!(viridis(1.0), RGBColor(253, 231, 37));
        assert_eq!(viridis(2.0), viridis(1.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
        assert_eq!(viridis(0.5), RGBColor(33, 144, 141));
    }

    #[test]
    fn empty_grid_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let e = Heatmap::new("e").save_png(dir.path().join("e.png"));
        assert!(matches!(e, Err(PlotError::Empty { .. })));
    }
}
