//! Errors of the command line and their exit codes.

use std::fmt;

/// A command-line failure: bad input (exit 2) or a failed run (exit 1).
#[derive(Debug)]
pub enum CliError {
    /// Bad input: a parameter out of range, a malformed or missing file. Exit status 2.
    Usage(anyhow::Error),
    /// The run itself failed (I/O, divergence) or is not to be trusted (energy residual
    /// over its bound). Exit status 1.
    Run(anyhow::Error),
    /// The run was stopped by a signal: exit status `128 + signal` (130 for SIGINT, 143
    /// for SIGTERM).
    Interrupted(i32, anyhow::Error),
}

impl CliError {
    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Run(_) => 1,
            CliError::Interrupted(signal, _) => 128 + signal,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let e = match self {
            CliError::Usage(e) | CliError::Run(e) | CliError::Interrupted(_, e) => e,
        };
        write!(f, "{e}")?;
        for cause in e.chain().skip(1) {
            write!(f, ": {cause}")?;
        }
        Ok(())
    }
}

/// Wrap any error as bad input (exit status 2).
pub fn usage(e: impl Into<anyhow::Error>) -> CliError {
    CliError::Usage(e.into())
}

/// Failed runs convert from any error with `?` (exit status 1); use [`usage`] for bad input.
impl<E: Into<anyhow::Error>> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError::Run(e.into())
    }
}
