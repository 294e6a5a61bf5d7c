//! Drivers that run a structure's rapier scene through a thermal history and write the
//! results (`events.json`, `histories.csv`, `summary.json`) to a run directory.
//!
//! [`run_fixed`] steps the scene at one `dt` from start to end (brute force: the
//! reference, and the right choice for short windows).
//!
//! [`run_multirate`] steps it only in dynamic windows around the slips and follows the
//! quasi-static equilibrium between them.
//!
//! Both drivers fill one per-step data struct and drive the same recorders through the
//! same stages (placement, dynamic step, quasi-static row, end of run; see the
//! `recorder` module source): the sensor sampler, the `histories.csv` writer and the
//! `events.json` writer. The file formats are [`crate::rundir`]'s
//! (`docs/run-directory.md`).
//!
//! With sensors (declared in the structure file or given in
//! [`FixedRunOptions::instruments`]) a run also writes the triggered analyser's records,
//! `records/record_NNNN.csv` and `records/index.json`, and one `sensor_<name>_<unit>`
//! column per sensor in `histories.csv` (see the `sensors` module source for the signal
//! chain and how the multi-rate driver's gaps between windows are handled).

mod compare;
mod compare_output;
mod compare_seat;
mod compliant;
mod fixed;
mod interrupt;
mod multirate;
mod output;
mod quasi_static;
mod recorder;
mod ringing;
mod sensors;
mod settle;

pub use compare::other_joint_slips;
pub use compare::{
    choose_element, compare, compare_slips, compare_with, rom_for_joint, CompareErrors,
    CompareOptions, CompareSetup, Comparison, ElementSummary, JointMode, OtherJointSlips,
    RomChoice, SeatSummary, RIGID_SOCKET_RATIO, STATIC_OMEGA_H,
};
pub use fixed::{run_fixed, FixedRunOptions, Progress};
pub use interrupt::{signal_name, Interrupt};
pub use multirate::{run_multirate, MultirateOptions};
pub use quasi_static::QuasiStatic;
pub use ringing::{ModalBasis, Ringing};

use std::path::PathBuf;

use crate::scenario::LoadFile;
use crate::scene::{scene_from_structure_damped, LoweredScene, SceneError, SolverSettings};
use crate::structure::Structure;

/// The rapier scene of `structure` as a load file's `[run]` asks for it (its `dt`,
/// `substeps` and damping; the other solver settings at their defaults).
pub fn scene_for_load(structure: &Structure, load: &LoadFile) -> Result<LoweredScene, SceneError> {
    let solver = SolverSettings {
        dt: load.run.dt,
        substeps: load.run.substeps,
        ..SolverSettings::default()
    };
    scene_from_structure_damped(structure, solver, load.run.damping_beta())
}

/// Errors of a run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DriverError {
    /// A run option outside its range.
    #[error("run option `{option}` = {value:?} is outside its allowed range {range}")]
    OutOfRange {
        /// The option.
        option: &'static str,
        /// The value.
        value: f64,
        /// Allowed range.
        range: String,
    },
    /// Bad input (a joint that does not exist, a load the model cannot take, ...).
    #[error("{message}")]
    Input {
        /// What is wrong.
        message: String,
    },
    /// The multi-rate driver on a structure with seats whose laws are compliant
    /// (presliding): its quasi-static phase carries compliant axial joints only.
    #[error("the multi-rate driver cannot run `{structure}`: {seats} of its seat(s) have compliant (presliding) laws, which its quasi-static phase does not carry ({frames} frame member(s)); use --integrator fixed")]
    NeedsFixedIntegrator {
        /// The structure's name.
        structure: String,
        /// Frame members in the scene.
        frames: usize,
        /// Seats in the scene.
        seats: usize,
    },
    /// A node named for the histories does not exist.
    #[error("`{name}` is not a node of the structure")]
    UnknownNode {
        /// The name.
        name: String,
    },
    /// Output could not be written.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What happened.
        message: String,
    },
    /// The simulation diverged; everything recorded up to `t` is on disk.
    #[error("the run diverged at t = {t} s: {message} (results up to that time are in {})", dir.display())]
    Diverged {
        /// Time of divergence.
        t: f64,
        /// What was detected.
        message: String,
        /// Where the partial results are.
        dir: PathBuf,
    },
    /// The run was stopped by an [`Interrupt`] request (a signal); everything recorded
    /// up to `t` is on disk and `summary.json` says `interrupted`.
    #[error("the run was interrupted ({signal}) at t = {t} s (results up to that time are in {})", dir.display())]
    Interrupted {
        /// Simulated time reached.
        t: f64,
        /// What stopped it (`SIGINT`, `SIGTERM`, ...).
        signal: String,
        /// Where the partial results are.
        dir: PathBuf,
    },
    /// The scene failed.
    #[error(transparent)]
    Scene(#[from] crate::scene::SceneError),
    /// A file of the run directory could not be written or read back.
    #[error(transparent)]
    RunDir(#[from] crate::rundir::RunDirError),
    /// A figure could not be drawn.
    #[cfg(feature = "plot")]
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}
