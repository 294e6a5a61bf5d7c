//! Friction limits proportional to the normal load through the interface.
//!
//! A seat (a pin in a clevis, a ball in a socket) or a clamped slider carries at most
//! `mu_s N_eff r` before it slips and `mu_k N_eff r` while slipping, with
//! `N_eff = N + preload` the force pressing the parts together (`N` the integrator's
//! current normal load, compressive positive, `preload` a stated clamp or latch force) and
//! `r` the lever arm (the seat's effective radius; 1 for a slider, whose limits are then
//! forces). When `N_eff <= 0` the parts separate (a ball lifts from its socket): both
//! limits are zero, the interface carries nothing ([`NormalLoad::lifted`]).

use super::{check, FrictionError};

/// The coefficients, lever arm and preload of a load-dependent friction limit.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NormalLoad {
    /// Static friction coefficient `mu_s` (> 0).
    pub mu_static: f64,
    /// Kinetic friction coefficient `mu_k` (`0 < mu_k <= mu_s`).
    pub mu_kinetic: f64,
    /// Lever arm `r` (m; > 0): the limits are `mu N_eff r`. 1 for a force limit.
    pub arm: f64,
    /// Preload added to the normal load (N, >= 0): a clamp, bolt or latch force.
    pub preload: f64,
}

impl NormalLoad {
    /// Checked coefficients: `mu_static > 0`, `0 < mu_kinetic <= mu_static`, `arm > 0`,
    /// `preload >= 0`, all finite.
    pub fn new(
        mu_static: f64,
        mu_kinetic: f64,
        arm: f64,
        preload: f64,
    ) -> Result<Self, FrictionError> {
        check("mu_static", mu_static, "(0, inf)", |v| v > 0.0)?;
        check("mu_kinetic", mu_kinetic, "(0, mu_static]", |v| {
            v > 0.0 && v <= mu_static
        })?;
        check("arm", arm, "(0, inf) m", |v| v > 0.0)?;
        check("preload", preload, "[0, inf) N", |v| v >= 0.0)?;
        Ok(Self {
            mu_static,
            mu_kinetic,
            arm,
            preload,
        })
    }

    /// The force pressing the parts together, `max(N + preload, 0)` (N).
    pub fn pressing(&self, normal: f64) -> f64 {
        (normal + self.preload).max(0.0)
    }

    /// `true` when nothing presses the parts together (`N + preload <= 0`).
    pub fn lifted(&self, normal: f64) -> bool {
        !(normal + self.preload > 0.0)
    }

    /// Static limit `mu_s N_eff r` at normal load `normal`.
    pub fn static_limit(&self, normal: f64) -> f64 {
        self.mu_static * self.pressing(normal) * self.arm
    }

    /// Kinetic limit `mu_k N_eff r` at normal load `normal`.
    pub fn kinetic_limit(&self, normal: f64) -> f64 {
        self.mu_kinetic * self.pressing(normal) * self.arm
    }

    /// The normal load `N` at which the static limit equals `demand` (the breakaway
    /// normal load of a stuck interface whose holding force or moment is `demand`).
    pub fn breakaway_normal(&self, demand: f64) -> f64 {
        demand.abs() / (self.mu_static * self.arm) - self.preload
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_scale_with_the_pressing_force_and_vanish_when_lifted() {
        let n = NormalLoad::new(0.2, 0.18, 0.004, 100.0).unwrap();
        assert_eq!(n.static_limit(1680.0), 0.2 * 1780.0 * 0.004);
        assert_eq!(n.kinetic_limit(1680.0), 0.18 * 1780.0 * 0.004);
        assert!(!n.lifted(-99.0));
        assert!(n.lifted(-100.0));
        assert_eq!(n.static_limit(-500.0), 0.0);
        let m = n.static_limit(900.0);
        assert!((n.breakaway_normal(m) - 900.0).abs() < 1e-9);
    }

    #[test]
    fn rejects_bad_coefficients() {
        assert!(NormalLoad::new(0.1, 0.2, 0.004, 0.0).is_err());
        assert!(NormalLoad::new(0.0, 0.0, 0.004, 0.0).is_err());
        assert!(NormalLoad::new(0.2, 0.1, -0.004, 0.0).is_err());
        assert!(NormalLoad::new(0.2, 0.1, 0.004, -1.0).is_err());
        assert!(NormalLoad::new(0.2, 0.1, f64::NAN, 0.0).is_err());
    }
}
