//! Friction laws for stick-slip joints (trial / commit state, OpenSees style).
//!
//! Every integrator of the crate (reduced-order models, the rapier backend) drives its
//! joints through [`FrictionLaw`]. [`Coulomb`] is the baseline rigid law; [`Jenkins`]
//! (Coulomb behind a spring), [`Dahl`], [`LuGre`] and [`Iwan`] (Segalman's
//! four-parameter model) are compliant laws with presliding, driven by the slip. A
//! Coulomb law's limits may follow the normal load through the interface
//! ([`NormalLoad`], [`Coulomb::load_dependent`]: seats and clamped sliders).
//! [`hysteresis`] runs one law through displacement-controlled cycles, the standard
//! joint-mechanics test; [`force_controlled`] through a force history. The equations,
//! ranges and closed forms are in `docs/friction-laws.md`.

mod compliant;
mod coulomb;
mod dahl;
mod hysteresis;
mod iwan;
mod jenkins;
mod law;
mod lugre;
mod normal_load;
mod solve;
mod spec;
mod stretch;

pub use compliant::{CompliantLaw, Memory};
pub use coulomb::Coulomb;
pub use dahl::Dahl;
pub use hysteresis::{
    force_controlled, hysteresis, HysteresisError, HysteresisLoop, HysteresisOptions,
};
pub use iwan::Iwan;
pub use jenkins::Jenkins;
pub use law::{FrictionInput, FrictionLaw, FrictionOutput, Presliding, StickSlip};
pub use lugre::LuGre;
pub use normal_load::NormalLoad;
pub(crate) use solve::increasing_root;
pub use spec::{LawParameters, LawSpec};

/// Errors building a friction law.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FrictionError {
    /// A parameter outside its physical range.
    #[error("friction parameter `{parameter}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The parameter's name.
        parameter: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
}

/// `Ok(value)` if `value` is finite and `ok(value)`, else [`FrictionError::OutOfRange`].
pub(crate) fn check(
    parameter: &'static str,
    value: f64,
    range: &'static str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, FrictionError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(FrictionError::OutOfRange {
            parameter,
            value,
            range,
        })
    }
}
