//! Thermal load histories shared by every model of the crate.
//!
//! A [`LoadProfile`] is a scalar history: the reduced-order models read it as the pin's
//! free thermal displacement `xi1t(tau)` (dimensionless) or `x1t(t)` (m); the structure
//! models read it as a temperature change (K) applied uniformly or per group.

mod profile;
mod spec;
mod table;

pub use profile::{CycleProfile, LoadProfile};
pub use spec::parse_spec;
pub use table::Table;

use std::path::PathBuf;

/// Errors building a load history.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoadError {
    /// A malformed load SPEC.
    #[error("malformed load spec `{spec}`: {message}")]
    Spec {
        /// The spec as given.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// A parameter outside its range.
    #[error("load parameter `{parameter}` = {value:?} is outside its allowed range {range}")]
    OutOfRange {
        /// The parameter.
        parameter: String,
        /// The rejected value.
        value: f64,
        /// Allowed range in words.
        range: &'static str,
    },
    /// A table file that could not be read.
    #[error("{}: cannot read load table: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A malformed table row.
    #[error("{}:{line}: {message}", path.display())]
    Table {
        /// The file.
        path: PathBuf,
        /// 1-based line (the last line when the file has no data rows; 0 for a table
        /// built from points, which has no file).
        line: usize,
        /// What is wrong.
        message: String,
    },
}
