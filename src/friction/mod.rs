//! Friction laws for stick-slip joints (trial / commit state, OpenSees style).
//!
//! Every integrator of the crate (reduced-order models, the rapier backend) drives its
//! joints through [`FrictionLaw`]; [`Coulomb`] is the baseline law.

mod coulomb;
mod law;

pub use coulomb::Coulomb;
pub use law::{FrictionInput, FrictionLaw, FrictionOutput, StickSlip};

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
