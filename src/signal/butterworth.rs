//! Digital Butterworth filters by the bilinear transform with pre-warping.

use std::f64::consts::PI;

use super::SignalError;

/// One second-order section `(b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Sos {
    /// Numerator coefficients.
    pub b: [f64; 3],
    /// Denominator coefficients `a1, a2` (`a0 = 1`).
    pub a: [f64; 2],
}

impl Sos {
    fn response(&self, z_inv: (f64, f64)) -> (f64, f64) {
        // Evaluate numerator and denominator at complex z^-1.
        let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
        let z2 = mul(z_inv, z_inv);
        let num = (
            self.b[0] + self.b[1] * z_inv.0 + self.b[2] * z2.0,
            self.b[1] * z_inv.1 + self.b[2] * z2.1,
        );
        let den = (
            1.0 + self.a[0] * z_inv.0 + self.a[1] * z2.0,
            self.a[0] * z_inv.1 + self.a[1] * z2.1,
        );
        let d = den.0 * den.0 + den.1 * den.1;
        (
            (num.0 * den.0 + num.1 * den.1) / d,
            (num.1 * den.0 - num.0 * den.1) / d,
        )
    }
}

/// The kind of a Butterworth filter.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterKind {
    /// Low-pass with cutoff (Hz).
    LowPass(f64),
    /// High-pass with cutoff (Hz).
    HighPass(f64),
    /// Band-pass: a high-pass at the lower and a low-pass at the upper edge (Hz), each of
    /// the filter's order (the usual design for wide bands such as 5-8000 Hz).
    BandPass(f64, f64),
}

/// A digital Butterworth filter as a cascade of second-order sections.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Butterworth {
    /// Order of each low/high-pass part.
    pub order: usize,
    /// Kind and edges.
    pub kind: FilterKind,
    /// Sample rate (Hz).
    pub sample_rate: f64,
    sections: Vec<Sos>,
}

impl Butterworth {
    /// Design a filter of `order` (1 to 20) at `sample_rate` (Hz). Edges must lie in
    /// `(0, sample_rate / 2)`.
    pub fn new(order: usize, kind: FilterKind, sample_rate: f64) -> Result<Self, SignalError> {
        if !(1..=20).contains(&order) {
            return Err(SignalError::OutOfRange {
                parameter: "order",
                value: order as f64,
                range: "1 to 20".into(),
            });
        }
        if !(sample_rate.is_finite() && sample_rate > 0.0) {
            return Err(SignalError::OutOfRange {
                parameter: "sample_rate",
                value: sample_rate,
                range: "(0, inf) Hz".into(),
            });
        }
        let nyquist = sample_rate / 2.0;
        let edge = |parameter: &'static str, f: f64| {
            if f.is_finite() && f > 0.0 && f < nyquist {
                Ok(f)
            } else {
                Err(SignalError::OutOfRange {
                    parameter,
                    value: f,
                    range: format!("(0, {nyquist}) Hz (below Nyquist)"),
                })
            }
        };
        let sections = match kind {
            FilterKind::LowPass(f) => sections(order, edge("cutoff", f)?, sample_rate, false),
            FilterKind::HighPass(f) => sections(order, edge("cutoff", f)?, sample_rate, true),
            FilterKind::BandPass(lo, hi) => {
                let lo = edge("low_edge", lo)?;
                let hi = edge("high_edge", hi)?;
                if lo >= hi {
                    return Err(SignalError::OutOfRange {
                        parameter: "low_edge",
                        value: lo,
                        range: format!("below the high edge {hi} Hz"),
                    });
                }
                let mut s = sections(order, lo, sample_rate, true);
                s.extend(sections(order, hi, sample_rate, false));
                s
            }
        };
        Ok(Self {
            order,
            kind,
            sample_rate,
            sections,
        })
    }

    /// The second-order sections.
    pub fn sections(&self) -> &[Sos] {
        &self.sections
    }

    /// Magnitude of the frequency response at `f` (Hz).
    pub fn gain(&self, f: f64) -> f64 {
        let w = 2.0 * PI * f / self.sample_rate;
        let z_inv = (w.cos(), -w.sin());
        self.sections
            .iter()
            .map(|s| {
                let (re, im) = s.response(z_inv);
                (re * re + im * im).sqrt()
            })
            .product()
    }

    /// Causal filtering (transposed direct form II, zero initial state).
    pub fn filter(&self, x: &[f64]) -> Vec<f64> {
        let mut y = x.to_vec();
        for s in &self.sections {
            let (mut z1, mut z2) = (0.0, 0.0);
            for v in y.iter_mut() {
                let input = *v;
                let out = s.b[0] * input + z1;
                z1 = s.b[1] * input - s.a[0] * out + z2;
                z2 = s.b[2] * input - s.a[1] * out;
                *v = out;
            }
        }
        y
    }

    /// Zero-phase filtering (forward then backward; the magnitude response is squared).
    pub fn filtfilt(&self, x: &[f64]) -> Vec<f64> {
        let mut y = self.filter(x);
        y.reverse();
        let mut y = self.filter(&y);
        y.reverse();
        y
    }
}

/// Sections of an `order`-th order low-pass (or high-pass) Butterworth at `fc`.
fn sections(order: usize, fc: f64, fs: f64, high: bool) -> Vec<Sos> {
    let k = 2.0 * fs;
    let wc = k * (PI * fc / fs).tan(); // pre-warped analog cutoff
                                       // Digital pole from an analog pole s: z = (k + s) / (k - s).
    let bilinear = |re: f64, im: f64| {
        let (nr, ni) = (k + re, im);
        let (dr, di) = (k - re, -im);
        let d = dr * dr + di * di;
        ((nr * dr + ni * di) / d, (ni * dr - nr * di) / d)
    };
    // Normalise a section to unit gain at DC (low-pass) or Nyquist (high-pass).
    let normalise = |mut s: Sos| {
        let z_inv = if high { (-1.0, 0.0) } else { (1.0, 0.0) };
        let (re, im) = s.response(z_inv);
        let g = (re * re + im * im).sqrt();
        for b in s.b.iter_mut() {
            *b /= g;
        }
        s
    };
    let zero = if high { -1.0 } else { 1.0 }; // numerator (1 + zero z^-1)
    let mut out = Vec::new();
    for j in 0..order / 2 {
        // Prototype pole in the upper-left half plane.
        let theta = PI * (2.0 * j as f64 + order as f64 + 1.0) / (2.0 * order as f64);
        let (pr, pi) = (theta.cos(), theta.sin());
        let (sr, si) = if high {
            // s = wc / p
            let m = pr * pr + pi * pi;
            (wc * pr / m, -wc * pi / m)
        } else {
            (wc * pr, wc * pi)
        };
        let (zr, zi) = bilinear(sr, si);
        out.push(normalise(Sos {
            b: [1.0, 2.0 * zero, 1.0],
            a: [-2.0 * zr, zr * zr + zi * zi],
        }));
    }
    if order % 2 == 1 {
        let (zr, _) = bilinear(-wc, 0.0);
        out.push(normalise(Sos {
            b: [1.0, zero, 0.0],
            a: [-zr, 0.0],
        }));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn low_pass_is_3db_down_at_cutoff_and_butterworth_beyond() {
        let fs = 51_200.0;
        for order in [1, 2, 5, 6] {
            let f = Butterworth::new(order, FilterKind::LowPass(500.0), fs).unwrap();
            assert!((f.gain(1e-3) - 1.0).abs() < 1e-9);
            assert!(
                (f.gain(500.0) - 0.5f64.sqrt()).abs() < 1e-9,
                "order {order}"
            );
            // Analog prototype at the pre-warped frequency of 1 kHz.
            let w = |f: f64| (PI * f / fs).tan();
            let ratio = w(1000.0) / w(500.0);
            let expect = 1.0 / (1.0 + ratio.powi(2 * order as i32)).sqrt();
            assert!((f.gain(1000.0) - expect).abs() < 1e-9, "order {order}");
        }
    }

    #[test]
    fn band_pass_passes_the_band_and_rejects_outside() {
        let f = Butterworth::new(5, FilterKind::BandPass(5.0, 8000.0), 51_200.0).unwrap();
        assert!((f.gain(500.0) - 1.0).abs() < 1e-3);
        assert!((f.gain(5.0) - 0.5f64.sqrt()).abs() < 1e-3);
        assert!((f.gain(8000.0) - 0.5f64.sqrt()).abs() < 1e-3);
        assert!(f.gain(0.5) < 1e-4);
        assert!(f.gain(20_000.0) < 1e-2);
        // Time domain: a 1 kHz sine passes with its amplitude.
        let x: Vec<f64> = (0..20_000)
            .map(|i| (2.0 * PI * 1000.0 * i as f64 / 51_200.0).sin())
            .collect();
        let y = f.filtfilt(&x);
        let peak = y[5000..15000].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((peak - 1.0).abs() < 2e-3, "{peak}");
    }

    #[test]
    fn rejects_edges_beyond_nyquist() {
        assert!(Butterworth::new(5, FilterKind::LowPass(30_000.0), 51_200.0).is_err());
        assert!(Butterworth::new(0, FilterKind::LowPass(10.0), 51_200.0).is_err());
        assert!(Butterworth::new(2, FilterKind::BandPass(100.0, 50.0), 1000.0).is_err());
    }
}
