//! Sensor declarations and their signal chain (band-limiting, noise floor).

use crate::signal::{Butterworth, FilterKind};

use super::noise::NoiseSource;
use super::InstrumentError;

/// What a sensor measures.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum SensorKind {
    /// Acceleration of a node along a unit direction (m/s^2).
    Accelerometer {
        /// Node (link) name.
        node: String,
        /// Measuring direction (normalised on use).
        direction: [f64; 3],
    },
    /// Mechanical axial strain of a member (thermal part removed).
    StrainGauge {
        /// Member (link) name.
        member: String,
    },
    /// Temperature of a thermal node (K).
    Thermocouple {
        /// Node (link) name.
        node: String,
    },
    /// Displacement of a node along a unit direction (m), e.g. a laser interferometer.
    Displacement {
        /// Node (link) name.
        node: String,
        /// Measuring direction.
        direction: [f64; 3],
    },
}

/// A sensor: what it measures and its signal chain.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorSpec {
    /// Channel name.
    pub name: String,
    /// The measured quantity.
    #[serde(flatten)]
    pub kind: SensorKind,
    /// Pass band (Hz): `[low, high]`; `low = 0` means a low-pass only (e.g. 0-500 Hz
    /// piezoresistive), both edges a band-pass (5-8000 Hz piezoelectric).
    #[serde(default)]
    pub band: Option<[f64; 2]>,
    /// Filter order of each edge (default 2, a typical sensor roll-off).
    #[serde(default)]
    pub filter_order: Option<usize>,
    /// RMS of the additive white noise floor (units of the channel).
    #[serde(default)]
    pub noise_rms: f64,
}

/// The per-channel signal chain at a fixed sample rate: causal band-limiting filter
/// (sections run sample by sample) then additive seeded noise.
#[derive(Clone, Debug)]
pub struct ChannelProcessor {
    filter: Option<Butterworth>,
    state: Vec<(f64, f64)>,
    noise: Option<(NoiseSource, f64)>,
}

impl ChannelProcessor {
    /// The chain of `spec` at `sample_rate` (Hz); `seed` makes the noise reproducible.
    pub fn new(spec: &SensorSpec, sample_rate: f64, seed: u64) -> Result<Self, InstrumentError> {
        let order = spec.filter_order.unwrap_or(2);
        let filter = match spec.band {
            None => None,
            Some([lo, hi]) if lo <= 0.0 => Some(Butterworth::new(
                order,
                FilterKind::LowPass(hi),
                sample_rate,
            )?),
            Some([lo, hi]) => Some(Butterworth::new(
                order,
                FilterKind::BandPass(lo, hi),
                sample_rate,
            )?),
        };
        if !(spec.noise_rms.is_finite() && spec.noise_rms >= 0.0) {
            return Err(InstrumentError::OutOfRange {
                parameter: format!("{}.noise_rms", spec.name),
                value: spec.noise_rms,
                range: "[0, inf)".into(),
            });
        }
        let sections = filter.as_ref().map_or(0, |f| f.sections().len());
        Ok(Self {
            filter,
            state: vec![(0.0, 0.0); sections],
            noise: (spec.noise_rms > 0.0).then(|| (NoiseSource::new(seed), spec.noise_rms)),
        })
    }

    /// Process one sample.
    pub fn process(&mut self, x: f64) -> f64 {
        let mut v = x;
        if let Some(f) = &self.filter {
            for (s, (z1, z2)) in f.sections().iter().zip(self.state.iter_mut()) {
                let out = s.b[0] * v + *z1;
                *z1 = s.b[1] * v - s.a[0] * out + *z2;
                *z2 = s.b[2] * v - s.a[1] * out;
                v = out;
            }
        }
        if let Some((src, rms)) = &mut self.noise {
            v += *rms * src.gaussian();
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_by_sample_chain_equals_block_filter() {
        let spec = SensorSpec {
            name: "a1".into(),
            kind: SensorKind::Accelerometer {
                node: "n".into(),
                direction: [1.0, 0.0, 0.0],
            },
            band: Some([5.0, 8000.0]),
            filter_order: Some(5),
            noise_rms: 0.0,
        };
        let fs = 51_200.0;
        let mut chain = ChannelProcessor::new(&spec, fs, 1).unwrap();
        let x: Vec<f64> = (0..2000)
            .map(|i| ((i * 7919) % 101) as f64 - 50.0)
            .collect();
        let y: Vec<f64> = x.iter().map(|v| chain.process(*v)).collect();
        let block = Butterworth::new(5, FilterKind::BandPass(5.0, 8000.0), fs)
            .unwrap()
            .filter(&x);
        for (a, b) in y.iter().zip(&block) {
            assert!((a - b).abs() < 1e-9);
        }
    }
}
