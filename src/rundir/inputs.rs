//! Where a run's input files came from: `summary.json`'s `structure_file` and
//! `load_file`, so a reader of the directory (`creak plot DIR`, `creak report DIR`) finds
//! the structure again and notices when it changed since the run.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::RunDirError;

/// One input file of a run: its path as given, its canonical absolute path when the run
/// started, and the SHA-256 of its bytes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct InputFile {
    /// The path as given (on the command line, relative to the working directory then).
    pub path: String,
    /// The canonical absolute path when the run started.
    pub canonical: String,
    /// SHA-256 of the file's bytes when the run started (64 lowercase hex digits).
    pub sha256: String,
}

/// An input file found again by [`InputFile::locate`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LocatedInput {
    /// The file that exists now (the canonical path, else the path as given).
    pub path: PathBuf,
    /// The SHA-256 of its bytes now; differs from [`InputFile::sha256`] when the file
    /// changed since the run.
    pub sha256: String,
}

impl LocatedInput {
    /// Whether the file's bytes differ from the recorded ones.
    pub fn changed(&self, recorded: &InputFile) -> bool {
        self.sha256 != recorded.sha256
    }
}

/// The SHA-256 of `bytes` as 64 lowercase hex digits.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl InputFile {
    /// The record of the file at `path` as it is now (read and hashed).
    pub fn record(path: &Path) -> Result<Self, RunDirError> {
        let bytes = std::fs::read(path).map_err(|e| RunDirError::io(path, &e))?;
        let canonical = std::fs::canonicalize(path).map_err(|e| RunDirError::io(path, &e))?;
        Ok(Self {
            path: path.display().to_string(),
            canonical: canonical.display().to_string(),
            sha256: sha256_hex(&bytes),
        })
    }

    /// Find the file again: the canonical path, else the path as given (relative to the
    /// working directory). [`RunDirError::InputMissing`] (naming `summary`, the file the
    /// record was read from, and both paths) when neither exists.
    pub fn locate(&self, what: &str, summary: &Path) -> Result<LocatedInput, RunDirError> {
        let found = [PathBuf::from(&self.canonical), PathBuf::from(&self.path)]
            .into_iter()
            .find(|p| p.is_file());
        let Some(path) = found else {
            return Err(RunDirError::InputMissing {
                path: summary.to_path_buf(),
                what: what.to_string(),
                recorded: PathBuf::from(&self.path),
                canonical: PathBuf::from(&self.canonical),
            });
        };
        let bytes = std::fs::read(&path).map_err(|e| RunDirError::io(&path, &e))?;
        Ok(LocatedInput {
            sha256: sha256_hex(&bytes),
            path,
        })
    }
}
