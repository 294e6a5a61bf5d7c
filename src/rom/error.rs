//! Errors of the reduced-order models.

use crate::friction::FrictionError;
use crate::load::LoadError;

/// Errors building or running a reduced-order creak model.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RomError {
    /// A parameter outside its allowed range.
    #[error("parameter `{parameter}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The parameter's name.
        parameter: String,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// Parameters that cannot be combined.
    #[error("invalid model: {message}")]
    Invalid {
        /// What is wrong.
        message: String,
    },
    /// A matrix of the wrong shape.
    #[error("matrix `{name}` is {rows}x{cols}, expected {expected_rows}x{expected_cols}")]
    Shape {
        /// The matrix.
        name: &'static str,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// Rows expected.
        expected_rows: usize,
        /// Columns expected.
        expected_cols: usize,
    },
    /// The linear system of a phase cannot be propagated exactly (singular stiffness,
    /// defective or unstable state matrix, or a load in resonance with a real mode).
    #[error("phase `{phase}` cannot be propagated exactly: {message}")]
    Propagator {
        /// The phase (stick / slip).
        phase: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A load profile segment that is not of the exponential-polynomial form the exact
    /// propagator needs.
    #[error("load segment starting at t = {t} is not representable: {message}")]
    Load {
        /// Segment start.
        t: f64,
        /// What is wrong.
        message: String,
    },
    /// The stick/slip state switched too many times at one instant.
    #[error("stick/slip chatter at t = {t}: {switches} switches at one instant")]
    Chatter {
        /// Time of the chatter.
        t: f64,
        /// Switches counted.
        switches: usize,
    },
    /// A load error.
    #[error(transparent)]
    LoadProfile(#[from] LoadError),
    /// A friction-law error.
    #[error(transparent)]
    Friction(#[from] FrictionError),
    /// An output file could not be written.
    #[error("cannot write {}: {message}", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// What happened.
        message: String,
    },
}

/// Check `value` is finite and `> 0`.
pub(crate) fn positive(parameter: &str, value: f64) -> Result<f64, RomError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(RomError::OutOfRange {
            parameter: parameter.to_string(),
            value,
            range: "(0, inf)",
        })
    }
}

/// Check `value` is finite and `>= 0`.
pub(crate) fn non_negative(parameter: &str, value: f64) -> Result<f64, RomError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(RomError::OutOfRange {
            parameter: parameter.to_string(),
            value,
            range: "[0, inf)",
        })
    }
}

/// Check `value` is finite.
pub(crate) fn finite(parameter: &str, value: f64) -> Result<f64, RomError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(RomError::OutOfRange {
            parameter: parameter.to_string(),
            value,
            range: "finite real",
        })
    }
}
