//! Histograms of one or more samples over shared bins (sweep distributions).

use plotters::prelude::*;

use super::{tick, PlotError, PALETTE};

/// A histogram of one or more named samples counted in the same bins; each bin shows
/// one bar per sample side by side.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    title: String,
    x_label: String,
    y_label: String,
    samples: Vec<(String, Vec<f64>)>,
    bins: usize,
    integer: bool,
    size: (u32, u32),
}

/// The bins of a histogram: `edges.len() = counts[k].len() + 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct Binned {
    /// Bin edges, increasing.
    pub edges: Vec<f64>,
    /// Counts per sample per bin.
    pub counts: Vec<Vec<usize>>,
}

impl Histogram {
    /// A histogram with a title, 20 bins, 1000 x 560 px.
    pub fn new(title: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: "x".into(),
            y_label: "count".into(),
            samples: Vec::new(),
            bins: 20,
            integer: false,
            size: (1000, 560),
        }
    }

    /// Axis labels (with units).
    #[must_use]
    pub fn labels(mut self, x: impl Into<String>, y: impl Into<String>) -> Self {
        self.x_label = x.into();
        self.y_label = y.into();
        self
    }

    /// Add a sample (non-finite values are not counted).
    #[must_use]
    pub fn sample(mut self, name: impl Into<String>, values: &[f64]) -> Self {
        self.samples.push((name.into(), values.to_vec()));
        self
    }

    /// Number of bins (at least 1).
    #[must_use]
    pub fn bins(mut self, bins: usize) -> Self {
        self.bins = bins.max(1);
        self
    }

    /// Integer data (counts): one bin per integer when the range allows it.
    #[must_use]
    pub fn integer(mut self, on: bool) -> Self {
        self.integer = on;
        self
    }

    /// Pixel size.
    #[must_use]
    pub fn size(mut self, width: u32, height: u32) -> Self {
        self.size = (width, height);
        self
    }

    /// The bins and counts (`None` when no sample has a finite value).
    pub fn binned(&self) -> Option<Binned> {
        let finite = || {
            self.samples
                .iter()
                .flat_map(|(_, v)| v.iter().copied())
                .filter(|x| x.is_finite())
        };
        let lo = finite().fold(f64::INFINITY, f64::min);
        let hi = finite().fold(f64::NEG_INFINITY, f64::max);
        if !lo.is_finite() {
            return None;
        }
        let (lo, hi, bins) = if self.integer && hi - lo < 200.0 {
            let n = (hi.round() - lo.round()) as usize + 1;
            (lo.round() - 0.5, hi.round() + 0.5, n)
        } else if hi > lo {
            (lo, hi, self.bins)
        } else {
            let pad = if lo != 0.0 { 0.05 * lo.abs() } else { 0.5 };
            (lo - pad, hi + pad, 1)
        };
        let width = (hi - lo) / bins as f64;
        let edges = (0..=bins).map(|k| lo + width * k as f64).collect();
        let counts = self
            .samples
            .iter()
            .map(|(_, v)| {
                let mut c = vec![0usize; bins];
                for &x in v.iter().filter(|x| x.is_finite()) {
                    let k = (((x - lo) / width).floor() as usize).min(bins - 1);
                    c[k] += 1;
                }
                c
            })
            .collect();
        Some(Binned { edges, counts })
    }

    /// Write as PNG.
    pub fn save_png(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlotError> {
        let path = path.as_ref();
        let name = super::png_target(path)?;
        let be = |e: &dyn std::fmt::Display| super::backend_error(&name, e);
        let b = self.binned().ok_or_else(|| PlotError::Empty {
            title: self.title.clone(),
        })?;
        let (lo, hi) = (b.edges[0], *b.edges.last().expect("at least two edges"));
        let top = b.counts.iter().flatten().copied().max().unwrap_or(0).max(1) as f64 * 1.1;
        let root = BitMapBackend::new(path, self.size).into_drawing_area();
        root.fill(&WHITE).map_err(|e| be(&e))?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(12)
            .margin_right(28)
            .x_label_area_size(50)
            .y_label_area_size(70)
            .build_cartesian_2d(lo..hi, 0.0..top)
            .map_err(|e| be(&e))?;
        let span = hi - lo;
        let xfmt = move |v: &f64| tick(*v, span);
        let yfmt = |v: &f64| format!("{v:.0}");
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
        let n = b.counts.len() as f64;
        for (i, ((label, _), counts)) in self.samples.iter().zip(&b.counts).enumerate() {
            let color = PALETTE[i % PALETTE.len()];
            let bars = counts.iter().enumerate().map(|(k, &c)| {
                let w = (b.edges[k + 1] - b.edges[k]) * 0.9 / n;
                let x0 = b.edges[k] + (b.edges[k + 1] - b.edges[k]) * 0.05 + w * i as f64;
                Rectangle::new([(x0, 0.0), (x0 + w, c as f64)], color.filled())
            });
            chart
                .draw_series(bars)
                .map_err(|e| be(&e))?
                .label(label.as_str())
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 18, y + 6)], color.filled())
                });
        }
        if self.samples.len() > 1 {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_every_finite_value_once() {
        let h = Histogram::new("t")
            .sample("a", &[0.0, 0.5, 1.0, f64::NAN, 1.0])
            .sample("b", &[0.25])
            .bins(4);
        let b = h.binned().unwrap();
        assert_eq!(b.edges.len(), 5);
        assert_eq!(b.counts[0], vec![1, 0, 1, 2]);
        assert_eq!(b.counts[1], vec![0, 1, 0, 0]);
        let i = Histogram::new("n")
            .sample("c", &[2.0, 2.0, 5.0])
            .integer(true);
        let b = i.binned().unwrap();
        assert_eq!(b.counts[0], vec![2, 0, 0, 1]);
        assert_eq!((b.edges[0], b.edges[4]), (1.5, 5.5));
        assert!(Histogram::new("e")
            .sample("x", &[f64::NAN])
            .binned()
            .is_none());
    }
}
