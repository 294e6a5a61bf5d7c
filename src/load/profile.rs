//! Scalar load histories: ramp, exponential approach, heat/cool cycle, table.

use super::table::Table;
use super::LoadError;

/// A scalar history `u(t)`: a thermal displacement, a temperature change or a
/// temperature, in whatever unit the caller assigns (the profile is unit-agnostic; the
/// time axis is dimensionless `tau` or seconds, as the caller chooses).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum LoadProfile {
    /// `u = offset + rate t`.
    Ramp {
        /// Slope (unit per unit time).
        rate: f64,
        /// Value at `t = 0`.
        offset: f64,
    },
    /// Exponential approach `u = amp (1 - exp(-t / tau0)) + offset`.
    Exp {
        /// Amplitude of the approach.
        amp: f64,
        /// Value at `t = 0`.
        offset: f64,
        /// Time constant.
        tau0: f64,
    },
    /// Heat/cool cycle: during each heating phase of length `t_on` the value approaches
    /// `offset + amp` with time constant `tc`; during each cooling phase of length `t_off`
    /// it decays towards `offset`. The first cycle starts at `offset`, so it is
    /// `amp (1 - exp(-t/tc))` then `A' exp(-(t - t_on)/tc)`, with `A'` the value reached at
    /// `t_on` unless `amp_cool` prescribes it (spec B's measured fit does). After `cycles`
    /// cycles the value keeps decaying.
    Cycle(CycleProfile),
    /// Piecewise-linear table, held constant outside its range.
    Table(Table),
}

/// Parameters of [`LoadProfile::Cycle`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CycleProfile {
    /// Heating amplitude (approach target above `offset`).
    pub amp: f64,
    /// Starting value of the cooling exponential, if prescribed (`A'`).
    pub amp_cool: Option<f64>,
    /// Duration of the heating phase.
    pub t_on: f64,
    /// Duration of the cooling phase.
    pub t_off: f64,
    /// Time constant of both phases.
    pub tc: f64,
    /// Number of heat/cool cycles.
    pub cycles: u32,
    /// Base value.
    pub offset: f64,
}

impl CycleProfile {
    /// A cycle with `t_off = t_on`, one cycle, offset zero.
    pub fn new(amp: f64, t_on: f64, tc: f64) -> Self {
        Self {
            amp,
            amp_cool: None,
            t_on,
            t_off: t_on,
            tc,
            cycles: 1,
            offset: 0.0,
        }
    }

    fn period(&self) -> f64 {
        self.t_on + self.t_off
    }

    /// Value (relative to `offset`) and slope at `t`.
    fn value_and_slope(&self, t: f64) -> (f64, f64) {
        if t <= 0.0 || self.cycles == 0 {
            return (0.0, 0.0);
        }
        let period = self.period();
        // Cycles before the one holding `t` only set its start value: step through the
        // first ones, jump over the rest with the recurrence's closed form.
        let current = ((t / period).floor() as u32).min(self.cycles - 1);
        let first = current.saturating_sub(STEPPED_CYCLES);
        let mut start = self.start_of(first); // value at the start of cycle k (relative)
        for k in first..self.cycles {
            let t0 = f64::from(k) * period;
            let heat_end = t0 + self.t_on;
            if t < heat_end {
                let e = (-(t - t0) / self.tc).exp();
                return (
                    self.amp + (start - self.amp) * e,
                    (self.amp - start) * e / self.tc,
                );
            }
            let reached = self.amp + (start - self.amp) * (-self.t_on / self.tc).exp();
            let cool = match (k, self.amp_cool) {
                (0, Some(a)) => a,
                _ => reached,
            };
            if t < t0 + period || k + 1 == self.cycles {
                let e = (-(t - heat_end) / self.tc).exp();
                return (cool * e, -cool * e / self.tc);
            }
            start = cool * (-self.t_off / self.tc).exp();
        }
        (0.0, 0.0)
    }

    /// The value (relative) at the start of cycle `k`: 0 for the first; after it
    /// `s_{k+1} = q (amp + (s_k - amp) a)` (`a`, `q` the decay over a heating and a cooling),
    /// `s_1 = q c_0` with `c_0` the first cooling's start (`amp_cool` if given), so
    /// `s_k = s* + (s_1 - s*) (q a)^(k - 1)`, `s* = q amp (1 - a) / (1 - q a)`.
    fn start_of(&self, k: u32) -> f64 {
        if k == 0 {
            return 0.0;
        }
        let a = (-self.t_on / self.tc).exp();
        let q = (-self.t_off / self.tc).exp();
        let c0 = self.amp_cool.unwrap_or(self.amp * (1.0 - a));
        let s1 = q * c0;
        if k == 1 {
            return s1;
        }
        let beta = q * a;
        let fixed = q * self.amp * (1.0 - a) / (1.0 - beta);
        fixed + (s1 - fixed) * beta.powi((k - 1) as i32)
    }

    /// Times at which the profile switches phase, up to `t_end` (for integrators that must
    /// not step over a kink).
    pub fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        let mut out = Vec::new();
        for k in 0..self.cycles {
            let t0 = f64::from(k) * self.period();
            for t in [t0, t0 + self.t_on] {
                if t > 0.0 && t < t_end {
                    out.push(t);
                }
            }
        }
        out
    }
}

/// Cycles of a `cycle` profile stepped through before the one holding `t` (earlier ones
/// are jumped over in closed form): the values within the first ones are the step-by-step
/// recurrence's, bit for bit.
const STEPPED_CYCLES: u32 = 64;

impl LoadProfile {
    /// A ramp `rate * t + offset`.
    pub fn ramp(rate: f64, offset: f64) -> Self {
        LoadProfile::Ramp { rate, offset }
    }

    /// An exponential approach `amp (1 - exp(-t/tau0)) + offset`.
    pub fn exp(amp: f64, offset: f64, tau0: f64) -> Self {
        LoadProfile::Exp { amp, offset, tau0 }
    }

    /// The value at time `t`.
    pub fn value(&self, t: f64) -> f64 {
        match self {
            LoadProfile::Ramp { rate, offset } => offset + rate * t,
            LoadProfile::Exp { amp, offset, tau0 } => amp * (1.0 - (-t / tau0).exp()) + offset,
            LoadProfile::Cycle(c) => c.offset + c.value_and_slope(t).0,
            LoadProfile::Table(table) => table.value(t),
        }
    }

    /// The time derivative at `t` (right derivative at kinks).
    pub fn rate(&self, t: f64) -> f64 {
        match self {
            LoadProfile::Ramp { rate, .. } => *rate,
            LoadProfile::Exp { amp, tau0, .. } => amp / tau0 * (-t / tau0).exp(),
            LoadProfile::Cycle(c) => c.value_and_slope(t).1,
            LoadProfile::Table(table) => table.slope(t),
        }
    }

    /// Times in `(0, t_end)` where the profile has a kink or a jump; integrators stop on them.
    pub fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        match self {
            LoadProfile::Cycle(c) => c.breakpoints(t_end),
            LoadProfile::Table(table) => table
                .times()
                .iter()
                .copied()
                .filter(|&t| t > 0.0 && t < t_end)
                .collect(),
            _ => Vec::new(),
        }
    }

    /// The same history with its time axis scaled: `u'(t) = u(t * factor)`. Used to turn a
    /// profile given in seconds into one in dimensionless `tau = omega t` (factor `1/omega`).
    pub fn time_scaled(&self, factor: f64) -> Result<Self, LoadError> {
        if !(factor.is_finite() && factor > 0.0) {
            return Err(LoadError::OutOfRange {
                parameter: "time scale".into(),
                value: factor,
                range: "(0, inf)",
            });
        }
        Ok(match self {
            LoadProfile::Ramp { rate, offset } => LoadProfile::Ramp {
                rate: rate * factor,
                offset: *offset,
            },
            LoadProfile::Exp { amp, offset, tau0 } => LoadProfile::Exp {
                amp: *amp,
                offset: *offset,
                tau0: tau0 / factor,
            },
            LoadProfile::Cycle(c) => LoadProfile::Cycle(CycleProfile {
                t_on: c.t_on / factor,
                t_off: c.t_off / factor,
                tc: c.tc / factor,
                ..c.clone()
            }),
            LoadProfile::Table(t) => LoadProfile::Table(t.time_scaled(factor)),
        })
    }

    /// The same history multiplied by `gain` (e.g. a temperature change times `alpha L`).
    pub fn scaled(&self, gain: f64) -> Self {
        match self {
            LoadProfile::Ramp { rate, offset } => LoadProfile::Ramp {
                rate: rate * gain,
                offset: offset * gain,
            },
            LoadProfile::Exp { amp, offset, tau0 } => LoadProfile::Exp {
                amp: amp * gain,
                offset: offset * gain,
                tau0: *tau0,
            },
            LoadProfile::Cycle(c) => LoadProfile::Cycle(CycleProfile {
                amp: c.amp * gain,
                amp_cool: c.amp_cool.map(|a| a * gain),
                offset: c.offset * gain,
                ..c.clone()
            }),
            LoadProfile::Table(t) => LoadProfile::Table(t.scaled(gain)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_and_exp_values_and_rates() {
        let r = LoadProfile::ramp(2.0, 1.0);
        assert_eq!(r.value(3.0), 7.0);
        assert_eq!(r.rate(3.0), 2.0);
        let e = LoadProfile::exp(2.0, 1.78, 100.0);
        assert!((e.value(0.0) - 1.78).abs() < 1e-15);
        assert!((e.value(100.0) - (1.78 + 2.0 * (1.0 - (-1.0f64).exp()))).abs() < 1e-14);
        let h = 1e-6;
        let fd = (e.value(50.0 + h) - e.value(50.0 - h)) / (2.0 * h);
        assert!((fd - e.rate(50.0)).abs() < 1e-8);
    }

    #[test]
    fn cycle_matches_spec_b_shape_and_is_continuous() {
        let mut c = CycleProfile::new(24.46, 900.0, 350.0);
        c.amp_cool = Some(22.24);
        let p = LoadProfile::Cycle(c);
        let expect_heat = 24.46 * (1.0 - (-500.0f64 / 350.0).exp());
        assert!((p.value(500.0) - expect_heat).abs() < 1e-12);
        let expect_cool = 22.24 * (-(1200.0f64 - 900.0) / 350.0).exp();
        assert!((p.value(1200.0) - expect_cool).abs() < 1e-12);
    }

    #[test]
    fn repeated_cycles_start_from_the_residual() {
        let mut c = CycleProfile::new(1.0, 10.0, 5.0);
        c.cycles = 3;
        let p = LoadProfile::Cycle(c);
        for k in 1..3 {
            let t = 20.0 * f64::from(k);
            let left = p.value(t - 1e-9);
            let right = p.value(t + 1e-9);
            assert!(
                (left - right).abs() < 1e-8,
                "jump at cycle {k}: {left} vs {right}"
            );
            assert!(left > 0.0);
        }
        // Past the last cycle it keeps decaying towards the offset.
        assert!(p.value(200.0) < 1e-6);
        let t = 35.0;
        let h = 1e-6;
        let fd = (p.value(t + h) - p.value(t - h)) / (2.0 * h);
        assert!((fd - p.rate(t)).abs() < 1e-7);
    }

    #[test]
    fn time_scaling_preserves_the_history() {
        let c = LoadProfile::Cycle(CycleProfile::new(2.0, 30.0, 7.0));
        let s = c.time_scaled(0.5).unwrap();
        assert!((s.value(40.0) - c.value(20.0)).abs() < 1e-14);
        let e = LoadProfile::exp(2.0, 0.5, 10.0);
        let s = e.time_scaled(4.0).unwrap();
        assert!((s.value(2.0) - e.value(8.0)).abs() < 1e-14);
        assert!(e.time_scaled(0.0).is_err());
    }
}
