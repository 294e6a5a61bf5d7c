//! Stacked time-series panels sharing one time axis, with vertical event markers.

use plotters::prelude::*;

use super::{range, tick, PlotError, PALETTE};

/// One named series.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// Abscissae (time).
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
}

/// One panel: a y-axis label (with units) and its series.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Y-axis label, e.g. `"force (N)"`.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Markers of this panel alone (e.g. one joint's slips), drawn as dashed lines with
    /// the legend [`Panel::marker_label`].
    pub markers: Vec<f64>,
    /// Legend name of [`Panel::markers`].
    pub marker_label: String,
}

impl Panel {
    /// An empty panel.
    pub fn new(y_label: impl Into<String>) -> Self {
        Self {
            y_label: y_label.into(),
            series: Vec::new(),
            markers: Vec::new(),
            marker_label: String::new(),
        }
    }

    /// Markers at these times on this panel only, with their legend name.
    #[must_use]
    pub fn markers(mut self, label: impl Into<String>, times: Vec<f64>) -> Self {
        self.marker_label = label.into();
        self.markers = times;
        self
    }

    /// Add a series (points with a non-finite value are skipped).
    #[must_use]
    pub fn series(mut self, name: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        self.series.push(Series {
            name: name.into(),
            x: x.to_vec(),
            y: y.to_vec(),
        });
        self
    }
}

/// A figure of stacked panels sharing the time axis.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeSeriesFigure {
    title: String,
    x_label: String,
    size: (u32, u32),
    panels: Vec<Panel>,
    events: Vec<f64>,
    event_label: String,
}

impl TimeSeriesFigure {
    /// A figure with a title, 1400 px wide, 260 px per panel.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: "time".into(),
            size: (1400, 0),
            panels: Vec::new(),
            events: Vec::new(),
            event_label: "event".into(),
        }
    }

    /// Label of the shared time axis (with units).
    #[must_use]
    pub fn x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = label.into();
        self
    }

    /// Pixel size (height 0: 260 px per panel).
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// Add a panel (top to bottom).
    #[must_use]
    pub fn panel(mut self, panel: Panel) -> Self {
        self.panels.push(panel);
        self
    }

    /// Vertical markers at these times on every panel.
    #[must_use]
    pub fn events(mut self, times: Vec<f64>) -> Self {
        self.events = times;
        self
    }

    /// Legend name of the event markers.
    #[must_use]
    pub fn event_label(mut self, label: impl Into<String>) -> Self {
        self.event_label = label.into();
        self
    }

    /// Write the figure as PNG.
    pub fn save_png(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlotError> {
        let path = path.as_ref();
        let name = super::png_target(path)?;
        let be = |e: &dyn std::fmt::Display| super::backend_error(&name, e);
        let xr = range(
            self.panels
                .iter()
                .flat_map(|p| p.series.iter().flat_map(|s| s.x.iter())),
        )
        .ok_or_else(|| PlotError::Empty {
            title: self.title.clone(),
        })?;
        let (x0, x1) = (xr.0 + (xr.1 - xr.0) / 22.0, xr.1 - (xr.1 - xr.0) / 22.0);
        let n = self.panels.len().max(1);
        let height = if self.size.1 == 0 {
            60 + 260 * n as u32
        } else {
            self.size.1
        };
        let root = BitMapBackend::new(path, (self.size.0, height)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| be(&e))?;
        let root = root
            .titled(&self.title, ("sans-serif", 28))
            .map_err(|e| be(&e))?;
        let areas = root.split_evenly((n, 1));
        for (k, (panel, area)) in self.panels.iter().zip(areas.iter()).enumerate() {
            let yr = range(panel.series.iter().flat_map(|s| s.y.iter())).unwrap_or((-1.0, 1.0));
            let last = k + 1 == n;
            let mut chart = ChartBuilder::on(area)
                .margin(8)
                .margin_right(24)
                .x_label_area_size(if last { 45 } else { 22 })
                .y_label_area_size(95)
                .build_cartesian_2d(x0..x1, yr.0..yr.1)
                .map_err(|e| be(&e))?;
            let yspan = yr.1 - yr.0;
            let xspan = x1 - x0;
            let yfmt = move |v: &f64| tick(*v, yspan);
            let xfmt = move |v: &f64| tick(*v, xspan);
            let mut mesh = chart.configure_mesh();
            mesh.y_label_formatter(&yfmt)
                .x_label_formatter(&xfmt)
                .y_desc(panel.y_label.as_str())
                .label_style(("sans-serif", 16))
                .axis_desc_style(("sans-serif", 18))
                .light_line_style(WHITE.mix(0.0))
                .y_labels(6)
                .x_labels(10);
            if last {
                mesh.x_desc(self.x_label.as_str());
            }
            mesh.draw().map_err(|e| be(&e))?;
            if !self.events.is_empty() {
                let ev = RGBColor(200, 30, 30).mix(0.55);
                let lines = chart
                    .draw_series(
                        self.events
                            .iter()
                            .filter(|t| t.is_finite() && **t >= x0 && **t <= x1)
                            .map(|&t| {
                                PathElement::new(vec![(t, yr.0), (t, yr.1)], ev.stroke_width(1))
                            }),
                    )
                    .map_err(|e| be(&e))?;
                if k == 0 {
                    lines.label(&self.event_label).legend(move |(x, y)| {
                        PathElement::new(
                            vec![(x, y - 6), (x, y + 6)],
                            RGBColor(200, 30, 30).stroke_width(2),
                        )
                    });
                }
            }
            if !panel.markers.is_empty() {
                let c = RGBColor(120, 0, 120);
                chart
                    .draw_series(
                        panel
                            .markers
                            .iter()
                            .filter(|t| t.is_finite() && **t >= x0 && **t <= x1)
                            .map(|&t| {
                                plotters::element::DashedPathElement::new(
                                    vec![(t, yr.0), (t, yr.1)],
                                    6,
                                    4,
                                    c.stroke_width(2),
                                )
                            }),
                    )
                    .map_err(|e| be(&e))?
                    .label(panel.marker_label.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y - 6), (x, y + 6)], c.stroke_width(2))
                    });
            }
            for (i, s) in panel.series.iter().enumerate() {
                let color = PALETTE[i % PALETTE.len()];
                let pts: Vec<(f64, f64)> =
                    s.x.iter()
                        .zip(&s.y)
                        .filter(|(x, y)| x.is_finite() && y.is_finite())
                        .map(|(&x, &y)| (x, y))
                        .collect();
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
                .position(SeriesLabelPosition::UpperLeft)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK.mix(0.4))
                .label_font(("sans-serif", 16))
                .draw()
                .map_err(|e| be(&e))?;
        }
        root.present().map_err(|e| be(&e))?;
        Ok(())
    }
}
