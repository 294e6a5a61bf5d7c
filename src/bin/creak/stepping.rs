//! The time-stepping options shared by `creak run` and `creak compare`.

use std::path::Path;

use clap::Args;
use thermal_creak::scenario::LoadFile;
use thermal_creak::scene::{AssemblyMode, SolverSettings};

use crate::{usage, CliError};

/// End time and rapier stepping, each defaulting to the load file's value.
#[derive(Args, Debug)]
pub struct StepArgs {
    /// End time (s; default: the load file's `t_end` or the environment's duration).
    #[arg(value_parser = crate::finite_f64, long, allow_negative_numbers = true)]
    pub t_end: Option<f64>,
    /// Dynamic time step (s; default: the load file's `run.dt`).
    #[arg(value_parser = crate::finite_f64, long, allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Solver substeps per step (default: the load file's `run.substeps`).
    #[arg(long)]
    pub substeps: Option<usize>,
    /// PGS iterations per substep (at least 4 keeps friction rows holding).
    #[arg(long, default_value_t = 4)]
    pub pgs_iterations: usize,
}

impl StepArgs {
    /// The end time: `--t-end`, else the load file's (`path` names it in the error).
    pub fn t_end(&self, load: &LoadFile, path: &Path) -> Result<f64, CliError> {
        self.t_end.or(load.t_end).ok_or_else(|| {
            usage(anyhow::anyhow!(
                "no end time: give --t-end or `t_end` in {}",
                path.display()
            ))
        })
    }

    /// The solver settings with `assembly`.
    pub fn solver(&self, load: &LoadFile, assembly: AssemblyMode) -> SolverSettings {
        SolverSettings {
            dt: self.dt.unwrap_or(load.run.dt),
            substeps: self.substeps.unwrap_or(load.run.substeps),
            pgs_iterations: self.pgs_iterations,
            assembly,
            ..SolverSettings::default()
        }
    }
}
