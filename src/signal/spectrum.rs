//! Single-sided amplitude spectra (Hann window) and dominant frequencies.

use rustfft::{num_complex::Complex, FftPlanner};

use super::SignalError;

/// Amplitude spectrum of a real record: `amplitude[k]` at `frequency[k]`, scaled so that
/// a sine of amplitude `A` on a bin reads `A` (Hann window, coherent gain corrected).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct AmplitudeSpectrum {
    /// Bin frequencies (Hz).
    pub frequency: Vec<f64>,
    /// Amplitudes (units of the signal).
    pub amplitude: Vec<f64>,
}

/// A spectral peak.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Peak {
    /// Frequency (Hz), refined by parabolic interpolation between bins.
    pub frequency: f64,
    /// Amplitude at the peak bin.
    pub amplitude: f64,
}

/// The Hann window of length `n` (periodic form).
pub(crate) fn hann(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).cos())
        .collect()
}

impl AmplitudeSpectrum {
    /// The spectrum of `x` sampled at `sample_rate` (Hz), with the mean removed.
    pub fn new(x: &[f64], sample_rate: f64) -> Result<Self, SignalError> {
        if x.len() < 4 {
            return Err(SignalError::OutOfRange {
                parameter: "record length",
                value: x.len() as f64,
                range: "at least 4 samples".into(),
            });
        }
        if !(sample_rate.is_finite() && sample_rate > 0.0) {
            return Err(SignalError::OutOfRange {
                parameter: "sample_rate",
                value: sample_rate,
                range: "(0, inf) Hz".into(),
            });
        }
        let n = x.len();
        let mean = x.iter().sum::<f64>() / n as f64;
        let w = hann(n);
        let mut buf: Vec<Complex<f64>> = x
            .iter()
            .zip(&w)
            .map(|(v, w)| Complex::new((v - mean) * w, 0.0))
            .collect();
        FftPlanner::new().plan_fft_forward(n).process(&mut buf);
        let coherent = w.iter().sum::<f64>();
        let bins = n / 2 + 1;
        let frequency = (0..bins)
            .map(|k| k as f64 * sample_rate / n as f64)
            .collect();
        let amplitude = (0..bins)
            .map(|k| {
                let scale = if k == 0 || (n % 2 == 0 && k == n / 2) {
                    1.0
                } else {
                    2.0
                };
                scale * buf[k].norm() / coherent
            })
            .collect();
        Ok(Self {
            frequency,
            amplitude,
        })
    }
}

/// Up to `count` dominant frequencies: local maxima of the amplitude spectrum, largest
/// first, at least `min_separation` Hz apart, ignoring bins below `min_frequency`.
pub fn dominant_frequencies(
    spectrum: &AmplitudeSpectrum,
    count: usize,
    min_frequency: f64,
    min_separation: f64,
) -> Vec<Peak> {
    let a = &spectrum.amplitude;
    let f = &spectrum.frequency;
    if a.len() < 3 {
        return Vec::new();
    }
    let df = f[1] - f[0];
    let mut peaks: Vec<Peak> = (1..a.len() - 1)
        .filter(|&k| f[k] >= min_frequency && a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] > 0.0)
        .map(|k| {
            let (y0, y1, y2) = (a[k - 1], a[k], a[k + 1]);
            let denom = y0 - 2.0 * y1 + y2;
            let shift = if denom != 0.0 {
                0.5 * (y0 - y2) / denom
            } else {
                0.0
            };
            Peak {
                frequency: f[k] + shift.clamp(-0.5, 0.5) * df,
                amplitude: y1,
            }
        })
        .collect();
    peaks.sort_by(|p, q| {
        q.amplitude
            .total_cmp(&p.amplitude)
            .then(p.frequency.total_cmp(&q.frequency))
    });
    let mut out: Vec<Peak> = Vec::new();
    for p in peaks {
        if out.len() == count {
            break;
        }
        if out
            .iter()
            .all(|q| (q.frequency - p.frequency).abs() >= min_separation)
        {
            out.push(p);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn finds_the_dominant_frequencies_of_a_multi_mode_record() {
        let fs = 51_200.0;
        let x: Vec<f64> = (0..4096)
            .map(|i| {
                let t = i as f64 / fs;
                2.0 * (2.0 * PI * 3000.0 * t).sin()
                    + 1.0 * (2.0 * PI * 6000.0 * t).sin()
                    + 0.5 * (2.0 * PI * 9000.0 * t).sin()
            })
            .collect();
        let s = AmplitudeSpectrum::new(&x, fs).unwrap();
        let p = dominant_frequencies(&s, 3, 10.0, 100.0);
        let freqs: Vec<f64> = p.iter().map(|p| p.frequency).collect();
        for (got, want) in freqs.iter().zip([3000.0, 6000.0, 9000.0]) {
            assert!((got - want).abs() < 6.0, "{freqs:?}");
        }
        // Amplitude of the 3 kHz line, within the Hann scalloping loss of half a bin.
        assert!(
            p[0].amplitude > 2.0 * 0.85 && p[0].amplitude < 2.0 * 1.001,
            "{}",
            p[0].amplitude
        );
    }
}
