//! Errors of sweeps.

use std::path::PathBuf;

/// What can go wrong planning, running or merging a sweep.
///
/// Bad input ([`SweepError::is_bad_input`]) is found before any case runs: a `--vary`
/// spec that does not parse, a parameter path that names nothing, a distribution
/// parameter out of range, a drawn case the loaders refuse, a malformed plan.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A `--vary` spec does not follow the grammar.
    #[error("--vary `{spec}`: {message}")]
    Spec {
        /// The spec as given.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// A distribution parameter outside its range.
    #[error("--vary `{spec}`: `{parameter}` = {value} is outside its allowed range {range}")]
    SpecRange {
        /// The spec as given.
        spec: String,
        /// The distribution parameter (`sigma`, `sd`, `rel`, ...).
        parameter: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// A parameter path that names nothing in the structure or load files.
    #[error("--vary `{spec}`: {message}")]
    UnknownPath {
        /// The spec (or, in a plan, the parameter name).
        spec: String,
        /// What exists instead.
        message: String,
    },
    /// A plan or run option outside its range.
    #[error("`{option}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The option (`--samples`, `--shard`, ...).
        option: &'static str,
        /// Its value (as given).
        value: String,
        /// The allowed range.
        range: String,
    },
    /// A drawn case that the structure or load loader refuses (Fk > Fs, a negative
    /// area, ...), found when the plan is written or before a run starts.
    #[error("case {case}: {parameters}: {message}")]
    Case {
        /// The case index.
        case: usize,
        /// The case's values that touch the offending element, with the specs that drew
        /// them (`joints.element.kinetic_ratio = 1.07 from `joints.*.kinetic_ratio=...``).
        parameters: String,
        /// The loader's message (file, line and column of the case's input).
        message: String,
    },
    /// The plan file is malformed or inconsistent.
    #[error("{}{}: {message}", path.display(), position(*line, *column))]
    Plan {
        /// The plan file.
        path: PathBuf,
        /// 1-based line (0 if unknown).
        line: usize,
        /// 1-based column (0 if unknown).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// A base input changed since the plan was written.
    #[error("{}: changed since the plan was written (sha256 {found}, the plan has {expected}); plan the sweep again", path.display())]
    Changed {
        /// The file.
        path: PathBuf,
        /// The digest in the plan.
        expected: String,
        /// The file's digest now.
        found: String,
    },
    /// The base structure file does not load.
    #[error(transparent)]
    Structure(#[from] crate::urdf::LoadError),
    /// The base load file does not load.
    #[error(transparent)]
    Load(#[from] crate::scenario::ScenarioError),
    /// The base environment file does not load.
    #[error(transparent)]
    Environment(#[from] crate::thermal::ThermalError),
    /// An input file (structure, load, environment, plan) could not be read.
    #[error("{}: cannot read: {message}", path.display())]
    Input {
        /// The file.
        path: PathBuf,
        /// What happened.
        message: String,
    },
    /// A file could not be read or written while running or merging.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// What happened.
        message: String,
    },
    /// A case's run output is malformed.
    #[error("{}: {message}", path.display())]
    Output {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// `:line:column`, or nothing when the position is unknown.
fn position(line: usize, column: usize) -> String {
    if line == 0 {
        String::new()
    } else {
        format!(":{line}:{column}")
    }
}

impl SweepError {
    /// `true` for bad input (exit status 2 on the command line): nothing has run.
    pub fn is_bad_input(&self) -> bool {
        !matches!(self, SweepError::Io { .. } | SweepError::Output { .. })
    }

    pub(crate) fn input(path: impl Into<PathBuf>, e: impl std::fmt::Display) -> Self {
        SweepError::Input {
            path: path.into(),
            message: e.to_string(),
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, e: impl std::fmt::Display) -> Self {
        SweepError::Io {
            path: path.into(),
            message: e.to_string(),
        }
    }
}
