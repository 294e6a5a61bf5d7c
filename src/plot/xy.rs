//! X-y line plots (sweeps), with optional vertical reference markers.

use plotters::prelude::*;

use super::{range, tick, PlotError, Series, PALETTE};

/// An x-y line plot of one or more named series.
#[derive(Clone, Debug, PartialEq)]
pub struct XyPlot {
    title: String,
    x_label: String,
    y_label: String,
    series: Vec<Series>,
    markers: Vec<f64>,
    size: (u32, u32),
    points: bool,
}

impl XyPlot {
    /// A plot with a title, 1200 x 700 px.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: Vec::new(),
            markers: Vec::new(),
            size: (1200, 700),
            points: false,
        }
    }

    /// Axis labels (with units).
    #[must_use]
    pub fn labels(mut self, x: impl Into<String>, y: impl Into<String>) -> Self {
        self.x_label = x.into();
        self.y_label = y.into();
        self
    }

    /// Add a series.
    #[must_use]
    pub fn series(mut self, name: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        self.series.push(Series {
            name: name.into(),
            x: x.to_vec(),
            y: y.to_vec(),
        });
        self
    }

    /// Vertical reference lines at these abscissae.
    #[must_use]
    pub fn markers(mut self, xs: Vec<f64>) -> Self {
        self.markers = xs;
        self
    }

    /// Also draw the data points.
    #[must_use]
    pub fn points(mut self, on: bool) -> Self {
        self.points = on;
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
        let empty = || PlotError::Empty {
            title: self.title.clone(),
        };
        let xr = range(self.series.iter().flat_map(|s| s.x.iter())).ok_or_else(empty)?;
        let yr = range(self.series.iter().flat_map(|s| s.y.iter())).ok_or_else(empty)?;
        let root = BitMapBackend::new(path, self.size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| be(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 26))
            .margin(12)
            .margin_right(28)
            .x_label_area_size(50)
            .y_label_area_size(80)
            .build_cartesian_2d(xr.0..xr.1, yr.0.min(0.0)..yr.1)
            .map_err(|e| be(&e))?;
        let (xs, ys) = (xr.1 - xr.0, yr.1 - yr.0.min(0.0));
        let xfmt = move |v: &f64| tick(*v, xs);
        let yfmt = move |v: &f64| tick(*v, ys);
        chart
            .configure_mesh()
            .x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .light_line_style(WHITE.mix(0.0))
            .draw()
            .map_err(|e| be(&e))?;
        let grey = BLACK.mix(0.3);
        chart
            .draw_series(
                self.markers
                    .iter()
                    .filter(|x| x.is_finite())
                    .map(|&x| PathElement::new(vec![(x, yr.0.min(0.0)), (x, yr.1)], grey)),
            )
            .map_err(|e| be(&e))?;
        for (i, s) in self.series.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let pts: Vec<(f64, f64)> =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .map(|(&x, &y)| (x, y))
                    .collect();
            if self.points {
                chart
                    .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                    .map_err(|e| be(&e))?;
            }
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))
                .map_err(|e| be(&e))?
                .label(s.name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 22, y)], color.stroke_width(3))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK.mix(0.4))
            .label_font(("sans-serif", 16))
            .draw()
            .map_err(|e| be(&e))?;
        root.present().map_err(|e| be(&e))?;
        Ok(())
    }
}
