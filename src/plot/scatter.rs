//! Scatter plots: named groups of points (palette colours, a legend), or points coloured
//! by a value (viridis, a colour bar); the y axis may be categorical (one row per name:
//! which joint slipped when).

use plotters::prelude::*;

use super::colour_bar::{colour_bar, viridis};
use super::{range, tick, PlotError, Series, PALETTE};

/// Points coloured by a value.
#[derive(Clone, Debug, PartialEq)]
struct Coloured {
    label: String,
    x: Vec<f64>,
    y: Vec<f64>,
    value: Vec<f64>,
}

/// A scatter plot of point groups and/or value-coloured points.
#[derive(Clone, Debug, PartialEq)]
pub struct Scatter {
    title: String,
    x_label: String,
    y_label: String,
    size: (u32, u32),
    groups: Vec<Series>,
    coloured: Option<Coloured>,
    categories: Vec<String>,
}

impl Scatter {
    /// A scatter plot with a title, 1400 x 600 px.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: "x".into(),
            y_label: "y".into(),
            size: (1400, 600),
            groups: Vec::new(),
            coloured: None,
            categories: Vec::new(),
        }
    }

    /// Axis labels (with units).
    #[must_use]
    pub fn labels(mut self, x: impl Into<String>, y: impl Into<String>) -> Self {
        self.x_label = x.into();
        self.y_label = y.into();
        self
    }

    /// A group of points in the next palette colour, named in the legend.
    #[must_use]
    pub fn group(mut self, name: impl Into<String>, x: &[f64], y: &[f64]) -> Self {
        self.groups.push(Series {
            name: name.into(),
            x: x.to_vec(),
            y: y.to_vec(),
        });
        self
    }

    /// Points coloured by `value` (viridis between its finite extremes), with a colour
    /// bar labelled `label`.
    #[must_use]
    pub fn coloured(
        mut self,
        label: impl Into<String>,
        x: &[f64],
        y: &[f64],
        value: &[f64],
    ) -> Self {
        self.coloured = Some(Coloured {
            label: label.into(),
            x: x.to_vec(),
            y: y.to_vec(),
            value: value.to_vec(),
        });
        self
    }

    /// A categorical y axis: `y = k` is labelled `names[k]`.
    #[must_use]
    pub fn categories(mut self, names: Vec<String>) -> Self {
        self.categories = names;
        self
    }

    /// Pixel size.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    fn all_x(&self) -> impl Iterator<Item = &f64> {
        let c = self.coloured.iter().flat_map(|c| c.x.iter());
        self.groups.iter().flat_map(|s| s.x.iter()).chain(c)
    }

    fn all_y(&self) -> impl Iterator<Item = &f64> {
        let c = self.coloured.iter().flat_map(|c| c.y.iter());
        self.groups.iter().flat_map(|s| s.y.iter()).chain(c)
    }

    /// Write as PNG.
    pub fn save_png(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlotError> {
        let path = path.as_ref();
        let name = super::png_target(path)?;
        let be = |e: &dyn std::fmt::Display| super::backend_error(&name, e);
        let empty = || PlotError::Empty {
            title: self.title.clone(),
        };
        let xr = range(self.all_x()).ok_or_else(empty)?;
        let yr = if self.categories.is_empty() {
            range(self.all_y()).ok_or_else(empty)?
        } else {
            (-0.5, self.categories.len() as f64 - 0.5)
        };
        // The colour range padded as the axes are: values that agree to many digits do
        // not get the whole colour map.
        let zr = self.coloured.as_ref().and_then(|c| range(c.value.iter()));
        let root = BitMapBackend::new(path, self.size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| be(&e))?;
        let root = root
            .titled(&self.title, ("sans-serif", 24))
            .map_err(|e| be(&e))?;
        let bar_width = if zr.is_some() { 150 } else { 0 };
        let (main, bar) = root.split_horizontally(self.size.0.saturating_sub(bar_width));
        let label_width = self.categories.iter().map(String::len).max().unwrap_or(0);
        let mut chart = ChartBuilder::on(&main)
            .margin(10)
            .margin_right(16)
            .x_label_area_size(50)
            .y_label_area_size((9 * label_width as u32).clamp(90, 320))
            .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
            .map_err(|e| be(&e))?;
        let xs = xr.1 - xr.0;
        let ys = yr.1 - yr.0;
        let xfmt = move |v: &f64| tick(*v, xs);
        let cats = &self.categories;
        let yfmt = move |v: &f64| {
            if cats.is_empty() {
                return tick(*v, ys);
            }
            let k = v.round();
            if (v - k).abs() < 1e-6 && k >= 0.0 {
                cats.get(k as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        };
        let mut mesh = chart.configure_mesh();
        mesh.x_label_formatter(&xfmt)
            .y_label_formatter(&yfmt)
            .x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 18))
            .light_line_style(WHITE.mix(0.0));
        if !cats.is_empty() {
            mesh.y_labels(2 * cats.len() + 1);
        }
        mesh.draw().map_err(|e| be(&e))?;
        for (i, s) in self.groups.iter().enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let pts =
                s.x.iter()
                    .zip(&s.y)
                    .filter(|(x, y)| x.is_finite() && y.is_finite());
            chart
                .draw_series(pts.map(|(&x, &y)| Circle::new((x, y), 4, color.filled())))
                .map_err(|e| be(&e))?
                .label(s.name.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), 5, color.filled()));
        }
        if let (Some(c), Some((lo, hi))) = (&self.coloured, zr) {
            let pts = c.x.iter().zip(&c.y).zip(&c.value);
            chart
                .draw_series(
                    pts.filter(|((x, y), v)| x.is_finite() && y.is_finite() && v.is_finite())
                        .map(|((&x, &y), &v)| {
                            Circle::new((x, y), 5, viridis((v - lo) / (hi - lo)).filled())
                        }),
                )
                .map_err(|e| be(&e))?;
            colour_bar(&bar, lo, hi, &c.label).map_err(|e| be(&e))?;
        }
        if !self.groups.is_empty() {
            super::draw_legend(&mut chart, SeriesLabelPosition::UpperLeft).map_err(|e| be(&e))?;
        }
        root.present().map_err(|e| be(&e))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scatter_draws_groups_categories_and_colours() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.png");
        Scatter::new("map")
            .labels("t (s)", "joint")
            .coloured(
                "step (µm)",
                &[0.0, 1.0, 2.0],
                &[0.0, 1.0, 1.0],
                &[-1.0, 2.0, 3.0],
            )
            .categories(vec!["a".into(), "b".into()])
            .save_png(&p)
            .unwrap();
        assert_eq!(&std::fs::read(&p).unwrap()[1..4], b"PNG");
        Scatter::new("groups")
            .group("heating", &[1.0, 2.0], &[1.0, 2.0])
            .group("cooling", &[3.0], &[3.0])
            .save_png(&p)
            .unwrap();
        let e = Scatter::new("empty").save_png(dir.path().join("e.png"));
        assert!(matches!(e, Err(PlotError::Empty { .. })));
    }
}
