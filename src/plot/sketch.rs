//! A sketch of a structure already projected to the page: line layers (members,
//! cables) and labelled point layers (joints, sensors), drawn with equal scales on both
//! axes and no axes (the projection is not a measurement).

use plotters::prelude::*;

use super::PlotError;

/// How a sketch layer is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SketchStyle {
    /// Thin grey lines.
    Member,
    /// Thin blue lines.
    Cable,
    /// Orange circles.
    Joint,
    /// Large red circles, labelled.
    Highlight,
    /// Green triangles.
    Sensor,
}

impl SketchStyle {
    fn colour(self) -> RGBColor {
        match self {
            SketchStyle::Member => RGBColor(120, 120, 120),
            SketchStyle::Cable => RGBColor(0, 114, 178),
            SketchStyle::Joint => RGBColor(230, 159, 0),
            SketchStyle::Highlight => RGBColor(200, 30, 30),
            SketchStyle::Sensor => RGBColor(0, 158, 115),
        }
    }
}

/// One layer of a sketch.
#[derive(Clone, Debug, PartialEq)]
struct Layer {
    name: String,
    style: SketchStyle,
    segments: Vec<[(f64, f64); 2]>,
    points: Vec<(f64, f64)>,
    labels: Vec<String>,
}

/// A projected structure: line and point layers, equal scales.
#[derive(Clone, Debug, PartialEq)]
pub struct Sketch {
    title: String,
    size: (u32, u32),
    layers: Vec<Layer>,
}

impl Sketch {
    /// A sketch with a title, 1400 x 700 px.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            size: (1400, 700),
            layers: Vec::new(),
        }
    }

    /// A layer of line segments, named in the legend.
    #[must_use]
    pub fn lines(
        mut self,
        name: impl Into<String>,
        style: SketchStyle,
        segments: Vec<[(f64, f64); 2]>,
    ) -> Self {
        self.layers.push(Layer {
            name: name.into(),
            style,
            segments,
            points: Vec::new(),
            labels: Vec::new(),
        });
        self
    }

    /// A layer of points with optional labels (empty strings draw none).
    #[must_use]
    pub fn points(
        mut self,
        name: impl Into<String>,
        style: SketchStyle,
        points: Vec<(f64, f64)>,
        labels: Vec<String>,
    ) -> Self {
        self.layers.push(Layer {
            name: name.into(),
            style,
            segments: Vec::new(),
            points,
            labels,
        });
        self
    }

    /// Pixel size.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// The drawing ranges: the data's extent padded by 6 % and widened along one axis so
    /// that one unit is as many pixels along both.
    fn ranges(&self) -> Option<((f64, f64), (f64, f64))> {
        let pts = self.layers.iter().flat_map(|l| {
            l.segments
                .iter()
                .flat_map(|s| s.iter().copied())
                .chain(l.points.iter().copied())
        });
        let (mut u0, mut u1, mut v0, mut v1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for (u, v) in pts.filter(|(u, v)| u.is_finite() && v.is_finite()) {
            (u0, u1, v0, v1) = (u0.min(u), u1.max(u), v0.min(v), v1.max(v));
        }
        if !u0.is_finite() {
            return None;
        }
        let span = (u1 - u0).max(v1 - v0).max(1e-9);
        let (du, dv) = ((u1 - u0).max(1e-3 * span), (v1 - v0).max(1e-3 * span));
        let (w, h) = (self.size.0 as f64 - 40.0, self.size.1 as f64 - 110.0);
        // Units per pixel: the larger of the two axes' needs.
        let upp = (du / w).max(dv / h) * 1.12;
        let (cu, cv) = ((u0 + u1) / 2.0, (v0 + v1) / 2.0);
        Some((
            (cu - upp * w / 2.0, cu + upp * w / 2.0),
            (cv - upp * h / 2.0, cv + upp * h / 2.0),
        ))
    }

    /// Write as PNG.
    pub fn save_png(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlotError> {
        let path = path.as_ref();
        let name = super::png_target(path)?;
        let be = |e: &dyn std::fmt::Display| super::backend_error(&name, e);
        let (ur, vr) = self.ranges().ok_or_else(|| PlotError::Empty {
            title: self.title.clone(),
        })?;
        let root = BitMapBackend::new(path, self.size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| be(&e))?;
        let root = root
            .titled(&self.title, ("sans-serif", 24))
            .map_err(|e| be(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .build_cartesian_2d(ur.0..ur.1, vr.0..vr.1)
            .map_err(|e| be(&e))?;
        for l in &self.layers {
            let c = l.style.colour();
            let width = if l.style == SketchStyle::Cable { 1 } else { 2 };
            if !l.segments.is_empty() {
                chart
                    .draw_series(
                        l.segments
                            .iter()
                            .map(|s| PathElement::new(s.to_vec(), c.stroke_width(width))),
                    )
                    .map_err(|e| be(&e))?
                    .label(l.name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 22, y)], c.stroke_width(3))
                    });
            }
            if l.points.is_empty() {
                continue;
            }
            let r = if l.style == SketchStyle::Highlight {
                9
            } else {
                5
            };
            let style = l.style;
            let marker =
                move |p: (f64, f64)| -> DynElement<'static, BitMapBackend<'_>, (f64, f64)> {
                    if style == SketchStyle::Sensor {
                        TriangleMarker::new(p, r + 2, c.filled()).into_dyn()
                    } else {
                        Circle::new(p, r, c.filled()).into_dyn()
                    }
                };
            chart
                .draw_series(l.points.iter().map(|&p| marker(p)))
                .map_err(|e| be(&e))?
                .label(l.name.as_str())
                .legend(move |(x, y)| Circle::new((x + 10, y), 6, c.filled()));
            let font = ("sans-serif", 15).into_font().color(&c);
            chart
                .draw_series(
                    l.points
                        .iter()
                        .zip(&l.labels)
                        .filter(|(_, s)| !s.is_empty())
                        .map(|(&p, s)| {
                            EmptyElement::at(p) + Text::new(s.clone(), (8, -18), font.clone())
                        }),
                )
                .map_err(|e| be(&e))?;
        }
        super::draw_legend(&mut chart, SeriesLabelPosition::LowerRight).map_err(|e| be(&e))?;
        root.present().map_err(|e| be(&e))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sketch_draws_and_refuses_nothing_to_draw() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("k.png");
        Sketch::new("k")
            .lines(
                "members",
                SketchStyle::Member,
                vec![[(0.0, 0.0), (10.0, 1.0)]],
            )
            .points(
                "joints",
                SketchStyle::Highlight,
                vec![(5.0, 0.5)],
                vec!["j1".into()],
            )
            .points("sensors", SketchStyle::Sensor, vec![(1.0, 0.0)], vec![])
            .save_png(&p)
            .unwrap();
        assert_eq!(&std::fs::read(&p).unwrap()[1..4], b"PNG");
        let e = Sketch::new("e").save_png(dir.path().join("e.png"));
        assert!(matches!(e, Err(PlotError::Empty { .. })));
    }
}
