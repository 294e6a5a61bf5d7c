//! Short-time FFT spectrograms.

use super::spectrum::AmplitudeSpectrum;
use super::SignalError;

/// Amplitude spectrogram: `amplitude[frame][bin]`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Spectrogram {
    /// Centre time of each frame (s, from the record's first sample).
    pub times: Vec<f64>,
    /// Bin frequencies (Hz).
    pub frequency: Vec<f64>,
    /// Amplitudes per frame and bin.
    pub amplitude: Vec<Vec<f64>>,
}

impl Spectrogram {
    /// Frames of `window` samples every `hop` samples (Hann window each).
    pub fn new(
        x: &[f64],
        sample_rate: f64,
        window: usize,
        hop: usize,
    ) -> Result<Self, SignalError> {
        if window < 4 || window > x.len() {
            return Err(SignalError::OutOfRange {
                parameter: "window",
                value: window as f64,
                range: format!("4 to the record length {}", x.len()),
            });
        }
        if hop == 0 {
            return Err(SignalError::OutOfRange {
                parameter: "hop",
                value: 0.0,
                range: "at least 1 sample".into(),
            });
        }
        let mut times = Vec::new();
        let mut amplitude = Vec::new();
        let mut frequency = Vec::new();
        let mut start = 0;
        while start + window <= x.len() {
            let s = AmplitudeSpectrum::new(&x[start..start + window], sample_rate)?;
            times.push((start as f64 + window as f64 / 2.0) / sample_rate);
            amplitude.push(s.amplitude);
            frequency = s.frequency;
            start += hop;
        }
        Ok(Self {
            times,
            frequency,
            amplitude,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn a_chirp_moves_up_the_frequency_axis() {
        let fs = 8000.0;
        let x: Vec<f64> = (0..8000)
            .map(|i| {
                let t = i as f64 / fs;
                (2.0 * PI * (200.0 * t + 900.0 * t * t)).sin()
            })
            .collect();
        let s = Spectrogram::new(&x, fs, 256, 128).unwrap();
        let peak_bin = |frame: &Vec<f64>| {
            (0..frame.len())
                .max_by(|&a, &b| frame[a].total_cmp(&frame[b]))
                .unwrap()
        };
        let first = s.frequency[peak_bin(&s.amplitude[0])];
        let last = s.frequency[peak_bin(s.amplitude.last().unwrap())];
        assert!(first < 400.0 && last > 1800.0, "{first} -> {last}");
    }
}
