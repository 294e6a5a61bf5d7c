//! Transmissibility of a weakly coupled static element stepping into an SDOF structure
//! (spec section 3): `H(omega_c/omega) = max|xi3''| / (1 - fk)` in steady state.

use crate::load::LoadProfile;

use super::closed_form::{
    load_between_slips, ramp_rate_for_ratio, transmissibility_periodic, xi1t_cr,
};
use super::dimensionless::Dimensionless;
use super::error::{positive, RomError};
use super::simulator::RunOptions;

/// A transmissibility sweep over `omega_c / omega`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TransmissibilitySweep {
    /// `kappa = k2/k1`.
    pub kappa: f64,
    /// `fk = Fk/Fs`.
    pub fk: f64,
    /// Coupling stiffness ratio (weak coupling: `<< 1`).
    pub kappa0: f64,
    /// Structural damping ratio.
    pub zeta: f64,
    /// Creak periods simulated after the transient has decayed, over which the maximum
    /// is taken.
    pub periods: usize,
}

/// One point of a sweep.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TransmissibilityPoint {
    /// `omega_c / omega` (from the closed-form creak frequency).
    pub ratio: f64,
    /// From the simulated coupled model.
    pub h: f64,
    /// From the periodic-step series (weak-coupling limit).
    pub h_periodic: f64,
    /// Slips in the measurement window.
    pub slips: usize,
}

impl TransmissibilitySweep {
    /// A sweep with `kappa0 = 1e-3`, `zeta = 0.05`, 4 measured periods.
    pub fn new(kappa: f64, fk: f64) -> Self {
        Self {
            kappa,
            fk,
            kappa0: 1e-3,
            zeta: 0.05,
            periods: 4,
        }
    }

    /// Coupling ratio.
    #[must_use]
    pub fn kappa0(mut self, kappa0: f64) -> Self {
        self.kappa0 = kappa0;
        self
    }

    /// Damping ratio.
    #[must_use]
    pub fn zeta(mut self, zeta: f64) -> Self {
        self.zeta = zeta;
        self
    }

    /// `H` at one frequency ratio.
    pub fn point(&self, ratio: f64) -> Result<TransmissibilityPoint, RomError> {
        positive("ratio", ratio)?;
        if !(self.fk > 0.0 && self.fk < 1.0) {
            return Err(RomError::OutOfRange {
                parameter: "fk".into(),
                value: self.fk,
                range: "(0, 1) (fk = 1 never slips by a step)",
            });
        }
        positive("zeta", self.zeta)?;
        let c_t = ramp_rate_for_ratio(ratio, self.kappa, 0.0, self.fk);
        let dims = Dimensionless::static_element(self.kappa, 0.0, self.fk)
            .structure(self.kappa0, None)
            .zeta(self.zeta);
        // Start just below breakaway so the run is spent stepping, not loading.
        let offset = xi1t_cr(self.kappa, 0.0) - 0.5 * load_between_slips(self.kappa, 0.0, self.fk);
        let model = dims.model(LoadProfile::ramp(c_t, offset))?;
        let period = 2.0 * std::f64::consts::PI / ratio;
        let settle = 12.0 / self.zeta;
        let t_end = settle + self.periods as f64 * period;
        let dt = (2.0 * std::f64::consts::PI / 128.0).min(period / 64.0);
        let run = model.run(t_end, RunOptions::default().sample_dt(dt).energy(false))?;
        let mut hmax: f64 = 0.0;
        for s in run.samples.iter().filter(|s| s.t >= settle) {
            hmax = hmax.max(s.a3.abs());
        }
        let slips = run.slips.iter().filter(|s| s.t >= settle).count();
        Ok(TransmissibilityPoint {
            ratio,
            h: hmax / (1.0 - self.fk),
            h_periodic: transmissibility_periodic(ratio, self.zeta),
            slips,
        })
    }

    /// `H` at `points` ratios spaced evenly in `[ratio_min, ratio_max]`.
    pub fn run(
        &self,
        ratio_min: f64,
        ratio_max: f64,
        points: usize,
    ) -> Result<Vec<TransmissibilityPoint>, RomError> {
        positive("ratio_min", ratio_min)?;
        positive("ratio_max", ratio_max)?;
        if ratio_max < ratio_min || points < 2 {
            return Err(RomError::Invalid {
                message: format!(
                    "need ratio_min <= ratio_max and points >= 2 (got {ratio_min}, {ratio_max}, {points})"
                ),
            });
        }
        (0..points)
            .map(|k| {
                let r = ratio_min + (ratio_max - ratio_min) * k as f64 / (points - 1) as f64;
                self.point(r)
            })
            .collect()
    }
}
