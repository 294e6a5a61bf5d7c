//! Virtual instrumentation: channel signal chains (band-limiting and a noise floor), a
//! resampler onto an instrument clock, and a triggered analyser emulation (ring buffer,
//! threshold, pre-trigger, records of N points, all channels captured together), as a
//! laboratory or flight data-acquisition system records creak (see
//! `docs/urdf-extension.md` for the sensors and the analyser settings).
//!
//! A leaf like [`crate::signal`]: channels are names and numbers here. What a sensor
//! measures and where is declared in [`crate::structure`] ([`crate::structure::SensorSpec`]);
//! the driver samples it.

mod analyser;
mod chain;
mod noise;
mod resample;

pub use analyser::{AnalyserConfig, Record, RecordMeta, TriggerSource, TriggeredAnalyser};
pub use chain::{ChainSpec, ChannelProcessor};
pub use noise::NoiseSource;
pub use resample::Resampler;

use std::path::PathBuf;

/// Errors of the instruments.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum InstrumentError {
    /// A parameter outside its range.
    #[error("instrument parameter `{parameter}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The parameter.
        parameter: String,
        /// The rejected value.
        value: f64,
        /// Allowed range in words.
        range: String,
    },
    /// A channel's signal chain with a bad field.
    #[error("sensor `{sensor}`: `{field}` {message}")]
    InvalidSensor {
        /// The channel's (sensor's) name.
        sensor: String,
        /// The field (`band`, `filter_order`, `noise_rms`).
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A record could not be written or read.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        message: String,
    },
}

impl From<crate::signal::SignalError> for InstrumentError {
    fn from(e: crate::signal::SignalError) -> Self {
        match e {
            crate::signal::SignalError::OutOfRange {
                parameter,
                value,
                range,
            } => InstrumentError::OutOfRange {
                parameter: parameter.to_string(),
                value,
                range,
            },
        }
    }
}
