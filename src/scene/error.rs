//! Errors of the scene backend.

/// Errors building or stepping a rapier scene.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    /// A scalar parameter outside its allowed range.
    #[error("scene parameter `{parameter}` = {value:?} is outside its allowed range {range}")]
    OutOfRange {
        /// Which parameter (with the element it belongs to, e.g. `member[3].stiffness`).
        parameter: String,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// A node index that does not name a node of the model.
    #[error("{element} refers to node {node}, but the model has {count} nodes")]
    UnknownNode {
        /// The element holding the reference, e.g. `member[2]`.
        element: String,
        /// The rejected index.
        node: usize,
        /// How many nodes exist.
        count: usize,
    },
    /// An element between a node and itself, or between two fixed nodes.
    #[error("{element}: {message}")]
    BadTopology {
        /// The element at fault.
        element: String,
        /// What is wrong.
        message: String,
    },
    /// A temperature vector whose length does not match the model's channels.
    #[error("expected {expected} temperature channels, got {got}")]
    TemperatureChannels {
        /// Channels of the model.
        expected: usize,
        /// Entries supplied.
        got: usize,
    },
    /// A non-finite temperature.
    #[error("temperature channel {channel} is not finite ({value})")]
    NonFiniteTemperature {
        /// The channel.
        channel: usize,
        /// The value supplied.
        value: f64,
    },
    /// A handle that is not (or no longer) in its set, or whose rapier joint is gone.
    #[error("{what} handle does not refer to a live element")]
    StaleHandle {
        /// Which kind of handle.
        what: &'static str,
    },
    /// rapier refused a joint (e.g. a multibody joint closing a loop).
    #[error("rapier refused {element}: {message}")]
    Rapier {
        /// The element rapier refused.
        element: String,
        /// Why.
        message: String,
    },
    /// The simulation produced non-finite body states.
    #[error("the simulation diverged at step {step} (non-finite state); reduce dt")]
    Diverged {
        /// The step at which the state became non-finite.
        step: u64,
    },
}

/// An [`SceneError::OutOfRange`] for `parameter`.
pub(crate) fn range(parameter: &str, value: f64, range: &'static str) -> SceneError {
    SceneError::OutOfRange {
        parameter: parameter.to_string(),
        value,
        range,
    }
}

/// `x` must be finite.
pub(crate) fn finite(parameter: &str, x: f64) -> Result<(), SceneError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(range(parameter, x, "finite"))
    }
}

/// `x` must be finite and positive.
pub(crate) fn positive(parameter: &str, x: f64) -> Result<(), SceneError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(range(parameter, x, "(0, inf)"))
    }
}

/// `x` must be finite and non-negative.
pub(crate) fn non_negative(parameter: &str, x: f64) -> Result<(), SceneError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(range(parameter, x, "[0, inf)"))
    }
}
