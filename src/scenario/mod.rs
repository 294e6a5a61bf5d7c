//! Run files: what drives a structure over time (prescribed temperature histories or a
//! thermal environment), the integration settings and the instruments.
//!
//! A load file (`scenarios/*.toml`) looks like
//!
//! ```toml
//! title = "IPEX uniform cool-down"
//! t_end = 60.0                      # s (default: the environment's duration)
//!
//! [temperature]                      # prescribed temperature changes dT (K) from T_ref
//! uniform = "ramp:rate=-0.5"         # every member and cable ...
//! groups.diagonal = "exp:amp=-20,tau0=30"   # ... unless its group has its own history
//! # or:  environment = "ipex_sunrise.toml"  (a thermal environment, path relative to this file)
//!
//! [run]
//! dt = 1e-5                          # s, dynamic step
//! substeps = 4
//!
//! [[sensors]]                        # virtual instruments (see below), any number
//! name = "a_tip"
//! kind = "accelerometer"
//! link = "tip"
//! direction = [1.0, 0.0, 0.0]
//! band = [5.0, 8000.0]
//!
//! [analyser]                         # the triggered analyser that records them
//! sample_rate = 51200.0
//! record_points = 4096
//! pre_trigger = 0.1
//! ```
//!
//! The `[[sensors]]` and `[analyser]` keys are described in `SensorEntry` /
//! `AnalyserEntry` and `docs/urdf-extension.md` (sensors can also be declared in the
//! structure file; the load file's entries add to them and replace them by name).
//!
//! An environment file (with `duration` and `[initial]`) is accepted wherever a load file
//! is: it is read as `temperature.environment`.

mod field;
mod instrumentation;
mod instruments;
mod load_file;

pub use field::TemperatureField;
pub use instrumentation::Instrumentation;
pub use instruments::{AnalyserEntry, SensorEntry};
pub use load_file::{FrictionOverride, GroupGradient, LoadFile, RunSettings, TemperatureSpec};

use std::path::PathBuf;

/// Errors reading a load file or building its temperature field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{}: cannot read load file: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// Malformed TOML or a bad key.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line (0 if unknown).
        line: usize,
        /// 1-based column (0 if unknown).
        column: usize,
        /// What is wrong, naming the key.
        message: String,
    },
    /// A value out of range.
    #[error("{}: `{key}` = {value:?} is outside its allowed range {range}", path.display())]
    OutOfRange {
        /// The file.
        path: PathBuf,
        /// The key.
        key: String,
        /// The value.
        value: f64,
        /// Allowed range.
        range: &'static str,
    },
    /// A group history names no group of the structure.
    #[error("{}: `temperature.groups.{group}` matches no member or cable group of `{structure}` (groups: {known})", path.display())]
    UnknownGroup {
        /// The file.
        path: PathBuf,
        /// The unmatched group.
        group: String,
        /// The structure.
        structure: String,
        /// The structure's groups.
        known: String,
    },
    /// A `[temperature.gradients.GROUP]` that bends nothing: the group is unknown or has
    /// no frame members.
    #[error("{}: `temperature.gradients.{group}`: {message}", path.display())]
    BadGradientGroup {
        /// The file.
        path: PathBuf,
        /// The group.
        group: String,
        /// What is wrong (naming the structure's groups that have frame members).
        message: String,
    },
    /// The thermal environment failed.
    #[error(transparent)]
    Thermal(#[from] crate::thermal::ThermalError),
}
