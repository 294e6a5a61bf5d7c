//! The run-directory format: what a run writes and every reader reads back.
//!
//! A run directory (`creak run --out DIR`, [`crate::driver::run_fixed`],
//! [`crate::driver::run_multirate`]) holds
//!
//! * `events.json`: the slip events, an array of [`EventRecord`] in breakaway order;
//! * `summary.json`: the [`RunSummary`] (inputs, with their paths and SHA-256
//!   ([`InputFile`]), status, steps, energy balance);
//! * `histories.csv`: time histories written by [`HistoryWriter`] and read by
//!   [`Histories`] (the column names are listed there);
//! * with sensors, `records/index.json` ([`RecordIndex`]) and `records/record_NNNN.csv`
//!   (the triggered analyser's records, [`crate::instruments::Record`]).
//!
//! The catalogue adds `catalog.json`, `events.csv` and `plots/`, the report
//! `report.html`. Every type here serialises and deserialises, so a writer and its
//! readers cannot drift apart; malformed files give a [`RunDirError`] naming the file and
//! the line and column. `docs/run-directory.md` lists every field and column with its
//! unit.
//!
//! ```no_run
//! use std::path::Path;
//! use thermal_creak::rundir::{read_events, Histories, RunSummary};
//!
//! let dir = Path::new("out/mode");
//! let events = read_events(&dir.join("events.json"))?;
//! let summary = RunSummary::read(&dir.join("summary.json"))?;
//! let h = Histories::read_dir(dir)?;
//! let force = h.require("force_end_bay_longeron_pin_N")?;
//! println!("{} events, {} rows, last force {} N", events.len(), h.len(), force[force.len() - 1]);
//! assert_eq!(summary.events, events.len());
//! # Ok::<(), thermal_creak::rundir::RunDirError>(())
//! ```

mod events;
mod histories;
mod inputs;
mod integrator;
mod records;
mod summary;

pub use events::{read_events, write_events, EventLog, EventRecord};
pub use histories::{
    acceleration_column, joint_columns, sensor_column, Histories, HistoryRow, HistoryWriter,
    SensorColumns, SENSOR_UNITS,
};
pub(crate) use histories::{interpolate, is_uniform, median_spacing};
pub use inputs::{sha256_hex, InputFile, LocatedInput};
pub use integrator::Integrator;
pub use records::{ChannelEntry, NearestEvent, RecordEntry, RecordIndex};
pub use summary::{
    relative_residual, residual_verdict, RunStatus, RunSummary, ENERGY_RESIDUAL_BOUND,
};

use std::path::{Path, PathBuf};

/// `events.json`.
pub const EVENTS_FILE: &str = "events.json";
/// `summary.json`.
pub const SUMMARY_FILE: &str = "summary.json";
/// `histories.csv`.
pub const HISTORIES_FILE: &str = "histories.csv";
/// `records/`: the triggered analyser's records and their `index.json`.
pub const RECORDS_DIR: &str = "records";

/// Errors reading or writing a run directory's files.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum RunDirError {
    /// A file could not be read or written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        message: String,
    },
    /// A JSON file is malformed or does not have the expected fields.
    #[error("{}:{line}:{column}: {message}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A CSV file is malformed (bad number, wrong field count).
    #[error("{}:{line}{}: {message}", path.display(), if column.is_empty() { String::new() } else { format!(": column `{column}`") })]
    Malformed {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// The column's name (empty if unknown).
        column: String,
        /// What is wrong.
        message: String,
    },
    /// An output directory that already holds files (an earlier run's), given without
    /// `--force`.
    #[error("{}: the output directory is not empty ({entries} entries); give --force to clear it first, or another --out", path.display())]
    NotEmpty {
        /// The directory.
        path: PathBuf,
        /// How many entries it holds.
        entries: usize,
    },
    /// An input file a run directory records (`summary.json`'s `structure_file`) no
    /// longer exists at its recorded path.
    #[error("{}: the {what} recorded there, {} ({}), no longer exists; give it explicitly (--structure FILE)", path.display(), recorded.display(), canonical.display())]
    InputMissing {
        /// The file holding the record (`summary.json`).
        path: PathBuf,
        /// Which input (`structure file`, `load file`).
        what: String,
        /// The path as given to the run.
        recorded: PathBuf,
        /// Its canonical absolute path when the run started.
        canonical: PathBuf,
    },
    /// A column a reader needs is not in the file.
    #[error("{}: no column `{column}`", path.display())]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The missing column.
        column: String,
    },
}

impl RunDirError {
    pub(crate) fn io(path: &Path, e: &dyn std::fmt::Display) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }

    fn json(path: &Path, e: &serde_json::Error) -> Self {
        Self::Json {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        }
    }
}

/// Write `value` as pretty JSON with a final newline, atomically: into `PATH.tmp`, then
/// renamed over `path` (a reader, or a run killed while writing, never sees half a file).
pub(crate) fn write_json<T: serde::Serialize + ?Sized>(
    path: &Path,
    value: &T,
) -> Result<(), RunDirError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| RunDirError::io(path, &e))?;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, text + "\n").map_err(|e| RunDirError::io(&tmp, &e))?;
    std::fs::rename(&tmp, path).map_err(|e| RunDirError::io(path, &e))
}

/// Make `dir` ready for a new run: created if missing; an existing directory that is not
/// empty is refused ([`RunDirError::NotEmpty`]) unless `force`, which removes everything
/// in it first (so no file of an earlier run is left beside the new one's).
pub fn prepare_dir(dir: &Path, force: bool) -> Result<(), RunDirError> {
    match std::fs::read_dir(dir) {
        Ok(entries) => {
            let entries: Vec<_> = entries
                .collect::<Result<_, _>>()
                .map_err(|e| RunDirError::io(dir, &e))?;
            if entries.is_empty() {
                return Ok(());
            }
            if !force {
                return Err(RunDirError::NotEmpty {
                    path: dir.to_path_buf(),
                    entries: entries.len(),
                });
            }
            for e in entries {
                let p = e.path();
                let kind = e.file_type().map_err(|err| RunDirError::io(&p, &err))?;
                let removed = if kind.is_dir() {
                    std::fs::remove_dir_all(&p)
                } else {
                    std::fs::remove_file(&p)
                };
                removed.map_err(|err| RunDirError::io(&p, &err))?;
            }
            Ok(())
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            std::fs::create_dir_all(dir).map_err(|e| RunDirError::io(dir, &e))
        }
        Err(e) => Err(RunDirError::io(dir, &e)),
    }
}

/// Read a JSON file into `T`; malformed JSON and missing fields name the line and column.
pub(crate) fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, RunDirError> {
    let text = std::fs::read_to_string(path).map_err(|e| RunDirError::io(path, &e))?;
    serde_json::from_str(&text).map_err(|e| RunDirError::json(path, &e))
}
