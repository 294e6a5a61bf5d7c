//! Sensor declarations and their signal chain (band-limiting, noise floor).

use crate::signal::{Butterworth, FilterKind};

use super::noise::NoiseSource;
use super::InstrumentError;

/// What a sensor measures and where. `link` names a link of the structure file: a node
/// (fitting) link, a member link or a cable link; which are allowed depends on the kind.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum SensorKind {
    /// Acceleration along a direction (m/s²) at a node, or at a point of a member or
    /// cable (linear between its end nodes: the truss idealisation has no bending).
    Accelerometer {
        /// Node, member or cable link.
        link: String,
        /// On a member or cable: the fraction of the way from its first to its second
        /// end node, in `[0, 1]` (default 0.5). Not allowed on a node.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<f64>,
        /// Measuring direction in the structure (root) frame; normalised on use.
        direction: [f64; 3],
    },
    /// Mechanical axial strain of a member or cable (thermal part removed):
    /// `(l - l_rest(T)) / l_rest(T)`.
    StrainGauge {
        /// Member or cable link.
        link: String,
    },
    /// Temperature (K) of a member, a cable or a node (a node reads its thermal fitting
    /// when the thermal network has one, else the mean of the members and cables at it).
    Thermocouple {
        /// Any link.
        link: String,
    },
    /// Displacement from the reference position along a direction (m), e.g. a laser
    /// interferometer; placed like an accelerometer.
    #[serde(rename = "displacement_gauge")]
    Displacement {
        /// Node, member or cable link.
        link: String,
        /// Fraction along a member or cable, as for an accelerometer.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<f64>,
        /// Measuring direction in the structure (root) frame; normalised on use.
        direction: [f64; 3],
    },
}

impl SensorKind {
    /// The kind named by `keyword` (see [`SensorKind::keyword`]) on `link`; `point` is the
    /// fraction along a member or cable and the measuring direction, used by
    /// accelerometers and displacement gauges only. `None` for an unknown keyword or a
    /// point sensor without a direction.
    pub fn from_keyword(
        keyword: &str,
        link: String,
        at: Option<f64>,
        direction: Option<[f64; 3]>,
    ) -> Option<Self> {
        Some(match keyword {
            "accelerometer" => SensorKind::Accelerometer {
                link,
                at,
                direction: direction?,
            },
            "displacement_gauge" => SensorKind::Displacement {
                link,
                at,
                direction: direction?,
            },
            "strain_gauge" => SensorKind::StrainGauge { link },
            "thermocouple" => SensorKind::Thermocouple { link },
            _ => return None,
        })
    }

    /// The link the sensor sits on.
    pub fn link(&self) -> &str {
        match self {
            SensorKind::Accelerometer { link, .. }
            | SensorKind::StrainGauge { link }
            | SensorKind::Thermocouple { link }
            | SensorKind::Displacement { link, .. } => link,
        }
    }

    /// The keyword used in files (`accelerometer`, `strain_gauge`, `thermocouple`,
    /// `displacement_gauge`).
    pub fn keyword(&self) -> &'static str {
        match self {
            SensorKind::Accelerometer { .. } => "accelerometer",
            SensorKind::StrainGauge { .. } => "strain_gauge",
            SensorKind::Thermocouple { .. } => "thermocouple",
            SensorKind::Displacement { .. } => "displacement_gauge",
        }
    }

    /// The unit as a column-name suffix (`m_s2`, `strain`, `K`, `m`).
    pub fn unit(&self) -> &'static str {
        match self {
            SensorKind::Accelerometer { .. } => "m_s2",
            SensorKind::StrainGauge { .. } => "strain",
            SensorKind::Thermocouple { .. } => "K",
            SensorKind::Displacement { .. } => "m",
        }
    }

    /// The unit for people (`m/s²`, `-`, `K`, `m`).
    pub fn unit_symbol(&self) -> &'static str {
        match self {
            SensorKind::Accelerometer { .. } => "m/s²",
            SensorKind::StrainGauge { .. } => "-",
            SensorKind::Thermocouple { .. } => "K",
            SensorKind::Displacement { .. } => "m",
        }
    }

    /// The position along a member, for the kinds that have one.
    pub fn at(&self) -> Option<f64> {
        match self {
            SensorKind::Accelerometer { at, .. } | SensorKind::Displacement { at, .. } => *at,
            _ => None,
        }
    }

    /// The measuring direction, for the kinds that have one.
    pub fn direction(&self) -> Option<[f64; 3]> {
        match self {
            SensorKind::Accelerometer { direction, .. }
            | SensorKind::Displacement { direction, .. } => Some(*direction),
            _ => None,
        }
    }
}

/// The sensor-kind keywords accepted in files.
pub const SENSOR_KINDS: &[&str] = &[
    "accelerometer",
    "strain_gauge",
    "thermocouple",
    "displacement_gauge",
];

/// A sensor: what it measures and its signal chain.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorSpec {
    /// Channel name (letters, digits, `_`, `-`, `.`; used in column and file names).
    pub name: String,
    /// The measured quantity.
    #[serde(flatten)]
    pub kind: SensorKind,
    /// Pass band (Hz): `[low, high]`; `low = 0` means a low-pass only (e.g. 0-500 Hz
    /// piezoresistive), both edges a band-pass (5-8000 Hz piezoelectric). `None`: ideal.
    #[serde(default)]
    pub band: Option<[f64; 2]>,
    /// Filter order of each edge (1 to 20; default 2, a typical sensor roll-off).
    #[serde(default)]
    pub filter_order: Option<usize>,
    /// RMS of the additive white noise floor per recorded sample (units of the channel).
    #[serde(default)]
    pub noise_rms: f64,
}

/// Characters allowed in a sensor name.
pub fn valid_sensor_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

impl SensorSpec {
    /// A sensor without band-limiting or noise.
    pub fn new(name: impl Into<String>, kind: SensorKind) -> Self {
        Self {
            name: name.into(),
            kind,
            band: None,
            filter_order: None,
            noise_rms: 0.0,
        }
    }

    /// Pass band `[low, high]` (Hz; `low = 0` for a low-pass).
    #[must_use]
    pub fn band(mut self, low: f64, high: f64) -> Self {
        self.band = Some([low, high]);
        self
    }

    /// Filter order of each band edge.
    #[must_use]
    pub fn filter_order(mut self, order: usize) -> Self {
        self.filter_order = Some(order);
        self
    }

    /// RMS noise floor (units of the channel).
    #[must_use]
    pub fn noise_rms(mut self, rms: f64) -> Self {
        self.noise_rms = rms;
        self
    }

    /// Check the parameters that do not depend on the structure or the sample rate.
    /// The error names the offending field (`name`, `direction`, `at`, `band`,
    /// `filter_order`, `noise_rms`).
    pub fn validate(&self) -> Result<(), InstrumentError> {
        let bad = |field: &'static str, message: String| InstrumentError::InvalidSensor {
            sensor: self.name.clone(),
            field,
            message,
        };
        if !valid_sensor_name(&self.name) {
            return Err(bad(
                "name",
                format!(
                    "`{}` is not a valid sensor name (letters, digits, `_`, `-`, `.`)",
                    self.name
                ),
            ));
        }
        if let Some(d) = self.kind.direction() {
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if !(n.is_finite() && n > 0.0) {
                return Err(bad(
                    "direction",
                    format!(
                        "({}, {}, {}) is not a non-zero finite vector",
                        d[0], d[1], d[2]
                    ),
                ));
            }
        }
        if let Some(a) = self.kind.at() {
            if !(a.is_finite() && (0.0..=1.0).contains(&a)) {
                return Err(bad("at", format!("{a} is outside [0, 1]")));
            }
        }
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

    /// The band-limiting filter at `sample_rate` (Hz), if the sensor has a band. The
    /// error names the sensor when an edge is at or above the Nyquist frequency.
    pub fn filter(&self, sample_rate: f64) -> Result<Option<Butterworth>, InstrumentError> {
        let order = self.filter_order.unwrap_or(2);
        let kind = match self.band {
            None => return Ok(None),
            Some([lo, hi]) if lo <= 0.0 => FilterKind::LowPass(hi),
            Some([lo, hi]) => FilterKind::BandPass(lo, hi),
        };
        Butterworth::new(order, kind, sample_rate)
            .map(Some)
            .map_err(|e| InstrumentError::InvalidSensor {
                sensor: self.name.clone(),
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
    /// The chain of `spec` with its filter designed at `sample_rate` (Hz); `seed` makes
    /// the noise reproducible.
    pub fn new(spec: &SensorSpec, sample_rate: f64, seed: u64) -> Result<Self, InstrumentError> {
        spec.validate()?;
        let filter = spec.filter(sample_rate)?;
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

    fn accel(name: &str) -> SensorSpec {
        SensorSpec::new(
            name,
            SensorKind::Accelerometer {
                link: "n".into(),
                at: None,
                direction: [1.0, 0.0, 0.0],
            },
        )
    }

    #[test]
    fn sample_by_sample_chain_equals_block_filter() {
        let spec = accel("a1").band(5.0, 8000.0).filter_order(5);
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

    #[test]
    fn settled_filter_holds_a_constant_input() {
        for band in [[0.0, 10.0], [5.0, 8000.0]] {
            let spec = accel("a").band(band[0], band[1]).filter_order(3);
            let mut c = ChannelProcessor::new(&spec, 1e5, 0).unwrap();
            let y0 = c.settle(2.5);
            assert!((y0 - 2.5 * c.dc_gain()).abs() < 1e-9);
            for _ in 0..1000 {
                let y = c.band_limit(2.5);
                assert!((y - y0).abs() < 1e-9, "{band:?}: {y} vs {y0}");
            }
        }
        let lp = ChannelProcessor::new(&accel("a").band(0.0, 10.0), 1e5, 0).unwrap();
        assert!((lp.dc_gain() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn ramp_settled_filter_matches_a_long_filtered_ramp() {
        // A 10 Hz low-pass at 10 kHz: run a ramp from far back, compare with settling.
        let spec = accel("a").band(0.0, 10.0).filter_order(3);
        let (x0, slope) = (2.0, 1e-3);
        let mut long = ChannelProcessor::new(&spec, 1e4, 0).unwrap();
        long.settle(x0 - slope * 50_000.0);
        let mut y_long = 0.0;
        for k in -50_000..=0 {
            y_long = long.band_limit(x0 + slope * k as f64);
        }
        let mut fast = ChannelProcessor::new(&spec, 1e4, 0).unwrap();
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

    #[test]
    fn validation_names_the_field() {
        let field = |s: SensorSpec| match s.validate() {
            Err(InstrumentError::InvalidSensor { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(accel("a b")), "name");
        assert_eq!(field(accel("a").band(10.0, 5.0)), "band");
        assert_eq!(field(accel("a").filter_order(0)), "filter_order");
        assert_eq!(field(accel("a").noise_rms(-1.0)), "noise_rms");
        let mut s = accel("a");
        s.kind = SensorKind::Accelerometer {
            link: "n".into(),
            at: Some(1.5),
            direction: [1.0, 0.0, 0.0],
        };
        assert_eq!(field(s), "at");
        s = accel("a");
        s.kind = SensorKind::Displacement {
            link: "n".into(),
            at: None,
            direction: [0.0; 3],
        };
        assert_eq!(field(s), "direction");
        assert!(matches!(
            accel("a").band(5.0, 8000.0).filter(10_000.0),
            Err(InstrumentError::InvalidSensor { field: "band", .. })
        ));
    }
}
