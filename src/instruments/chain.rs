//! The signal chain of one channel: a band-limiting filter and a noise floor.

use crate::signal::{Butterworth, FilterKind};

use super::noise::NoiseSource;
use super::InstrumentError;

/// How a channel's signal is conditioned: its pass band and the additive noise floor.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ChainSpec {
    /// Pass band (Hz): `[low, high]`; `low = 0` means a low-pass only, both edges a
    /// band-pass. `None`: ideal.
    pub band: Option<[f64; 2]>,
    /// Filter order of each edge (1 to 20; default 2).
    pub filter_order: Option<usize>,
    /// RMS of the additive white noise floor per recorded sample (units of the channel).
    pub noise_rms: f64,
}

impl ChainSpec {
    /// Check the band, filter order and noise floor; the error names channel `channel`
    /// and the field (`band`, `filter_order`, `noise_rms`).
    pub fn validate(&self, channel: &str) -> Result<(), InstrumentError> {
        let bad = |field: &'static str, message: String| InstrumentError::InvalidSensor {
            sensor: channel.to_string(),
            field,
            message,
        };
        if let Some([lo, hi]) = self.band {
            if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > lo) {
                return Err(bad(
                    "band",
                    format!("[{lo}, {hi}] Hz is not a band 0 <= low < high"),
                ));
            }
        }
        if let Some(o) = self.filter_order {
            if !(1..=20).contains(&o) {
                return Err(bad("filter_order", format!("{o} is outside 1 to 20")));
            }
        }
        if !(self.noise_rms.is_finite() && self.noise_rms >= 0.0) {
            return Err(bad(
                "noise_rms",
                format!("{} is outside [0, inf)", self.noise_rms),
            ));
        }
        Ok(())
    }

    /// The band-limiting filter at `sample_rate` (Hz), if the chain has a band. The
    /// error names channel `channel` when an edge is at or above the Nyquist frequency.
    pub fn filter(
        &self,
        channel: &str,
        sample_rate: f64,
    ) -> Result<Option<Butterworth>, InstrumentError> {
        let order = self.filter_order.unwrap_or(2);
        let kind = match self.band {
            None => return Ok(None),
            Some([lo, hi]) if lo <= 0.0 => FilterKind::LowPass(hi),
            Some([lo, hi]) => FilterKind::BandPass(lo, hi),
        };
        Butterworth::new(order, kind, sample_rate)
            .map(Some)
            .map_err(|e| InstrumentError::InvalidSensor {
                sensor: channel.to_string(),
                field: "band",
                message: format!("at {sample_rate} Hz sampling: {e}"),
            })
    }
}

/// The per-channel signal chain: a causal band-limiting filter run sample by sample at
/// its design rate ([`ChannelProcessor::band_limit`]), and an additive seeded white noise
/// floor ([`ChannelProcessor::add_noise`]), which the driver adds at the analyser's
/// samples. [`ChannelProcessor::process`] does both at one rate.
#[derive(Clone, Debug)]
pub struct ChannelProcessor {
    filter: Option<Butterworth>,
    state: Vec<(f64, f64)>,
    noise: Option<(NoiseSource, f64)>,
}

impl ChannelProcessor {
    /// The chain `spec` of channel `channel` (the name errors give) with its filter
    /// designed at `sample_rate` (Hz); `seed` makes the noise reproducible.
    pub fn new(
        channel: &str,
        spec: &ChainSpec,
        sample_rate: f64,
        seed: u64,
    ) -> Result<Self, InstrumentError> {
        spec.validate(channel)?;
        let filter = spec.filter(channel, sample_rate)?;
        let sections = filter.as_ref().map_or(0, |f| f.sections().len());
        Ok(Self {
            filter,
            state: vec![(0.0, 0.0); sections],
            noise: (spec.noise_rms > 0.0).then(|| (NoiseSource::new(seed), spec.noise_rms)),
        })
    }

    /// Filter one sample (at the filter's design rate).
    pub fn band_limit(&mut self, x: f64) -> f64 {
        let mut v = x;
        if let Some(f) = &self.filter {
            for (s, (z1, z2)) in f.sections().iter().zip(self.state.iter_mut()) {
                let out = s.b[0] * v + *z1;
                *z1 = s.b[1] * v - s.a[0] * out + *z2;
                *z2 = s.b[2] * v - s.a[1] * out;
                v = out;
            }
        }
        v
    }

    /// Add one sample of the noise floor to `x`.
    pub fn add_noise(&mut self, x: f64) -> f64 {
        match &mut self.noise {
            Some((src, rms)) => x + *rms * src.gaussian(),
            None => x,
        }
    }

    /// Filter then add noise (one rate for both).
    pub fn process(&mut self, x: f64) -> f64 {
        let v = self.band_limit(x);
        self.add_noise(v)
    }

    /// The filter's gain at DC (0 for a band-pass, 1 for a low-pass or no filter).
    pub fn dc_gain(&self) -> f64 {
        self.filter.as_ref().map_or(1.0, |f| {
            f.sections()
                .iter()
                .map(|s| (s.b[0] + s.b[1] + s.b[2]) / (1.0 + s.a[0] + s.a[1]))
                .product()
        })
    }

    /// Put the filter in its steady state for a constant input `x` (as after a long
    /// quiet interval) and return the steady output.
    pub fn settle(&mut self, x: f64) -> f64 {
        self.settle_ramp(x, 0.0)
    }

    /// Put the filter in its steady state for the ramp input `x_k = x + slope k` (slope
    /// per sample), ready to filter `x` next; returns the steady output for `x`
    /// (`H(1) x - slope H'(1)` per section, `H` as a function of the delay `z^-1`: the
    /// ramp's lag is included).
    pub fn settle_ramp(&mut self, x: f64, slope: f64) -> f64 {
        let (mut u, mut d) = (x, slope);
        if let Some(f) = &self.filter {
            for (s, (z1, z2)) in f.sections().iter().zip(self.state.iter_mut()) {
                let [b0, b1, b2] = s.b;
                let [a1, a2] = s.a;
                let (n, den) = (b0 + b1 + b2, 1.0 + a1 + a2);
                let (dn, dd) = (b1 + 2.0 * b2, a1 + 2.0 * a2);
                let h = n / den;
                let dh = (dn * den - n * dd) / (den * den);
                let y = h * u - d * dh;
                let dy = h * d;
                // States before filtering u (transposed direct form II).
                let z1_now = y - b0 * u;
                let z1_next = (y + dy) - b0 * (u + d);
                *z1 = z1_now;
                *z2 = z1_next - b1 * u + a1 * y;
                u = y;
                d = dy;
            }
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain with the pass band `[low, high]` (Hz) and filter order `order`.
    fn band(low: f64, high: f64, order: Option<usize>) -> ChainSpec {
        ChainSpec {
            band: Some([low, high]),
            filter_order: order,
            noise_rms: 0.0,
        }
    }

    #[test]
    fn sample_by_sample_chain_equals_block_filter() {
        let spec = band(5.0, 8000.0, Some(5));
        let fs = 51_200.0;
        let mut chain = ChannelProcessor::new("a1", &spec, fs, 1).unwrap();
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

    #[test]
    fn settled_filter_holds_a_constant_input() {
        for band in [[0.0, 10.0], [5.0, 8000.0]] {
            let spec = self::band(band[0], band[1], Some(3));
            let mut c = ChannelProcessor::new("a", &spec, 1e5, 0).unwrap();
            let y0 = c.settle(2.5);
            assert!((y0 - 2.5 * c.dc_gain()).abs() < 1e-9);
            for _ in 0..1000 {
                let y = c.band_limit(2.5);
                assert!((y - y0).abs() < 1e-9, "{band:?}: {y} vs {y0}");
            }
        }
        let lp = ChannelProcessor::new("a", &self::band(0.0, 10.0, None), 1e5, 0).unwrap();
        assert!((lp.dc_gain() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn ramp_settled_filter_matches_a_long_filtered_ramp() {
        // A 10 Hz low-pass at 10 kHz: run a ramp from far back, compare with settling.
        let spec = band(0.0, 10.0, Some(3));
        let (x0, slope) = (2.0, 1e-3);
        let mut long = ChannelProcessor::new("a", &spec, 1e4, 0).unwrap();
        long.settle(x0 - slope * 50_000.0);
        let mut y_long = 0.0;
        for k in -50_000..=0 {
            y_long = long.band_limit(x0 + slope * k as f64);
        }
        let mut fast = ChannelProcessor::new("a", &spec, 1e4, 0).unwrap();
        let y_fast = fast.settle_ramp(x0, slope);
        let lag = x0 - y_long;
        assert!(lag > 0.3, "the ramp lags the low-pass by ~2/omega_c: {lag}");
        assert!((y_fast - y_long).abs() < 1e-6 * lag, "{y_fast} vs {y_long}");
        // Filtering x0 next gives the settled output, and it continues identically.
        assert!((fast.band_limit(x0) - y_fast).abs() < 1e-9);
        for k in 1..100 {
            let x = x0 + slope * k as f64;
            let (a, b) = (long.band_limit(x), fast.band_limit(x));
            assert!((a - b).abs() < 1e-6 * lag, "{k}: {a} vs {b}");
        }
    }
}
