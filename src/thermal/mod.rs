//! Lumped thermal networks for chambers and orbit (`docs/run-files.md` describes the
//! environment files that drive them).
//!
//! One node per member, cable and fitting with capacity `C = rho V cp`; conductances
//! `G = k A / L` between connected parts; environment terms: convection to a prescribed
//! air history, radiation to space or a prescribed shroud history, solar flux with
//! sunrise/eclipse times and projected areas from the node's orientation, albedo and Earth
//! IR with a view factor, heaters with power histories. Integration is implicit (backward
//! Euler or variable-step BDF2, Newton on the radiation terms), so the step is chosen for
//! accuracy only.
//!
//! * [`ThermalNetwork`] / [`ThermalNetworkBuilder`]: the immutable network;
//! * [`Environment`]: the loads, read from a TOML environment file;
//! * [`ThermalSolver`]: the integrator, producing a [`ThermalSolution`].

mod conduction;
mod environment;
mod from_structure;
mod geometry;
mod history;
mod network;
mod section_gradient;
mod solution;
mod solver;

pub use environment::line_col;
pub use environment::{
    Convection, EarthView, Environment, HeaterSpec, InitialState, Radiation, Solar, SolverSettings,
    Target,
};
pub use from_structure::{network_from_structure, StructureThermalMap, CONTACT_CONDUCTANCE};
pub use geometry::NodeGeometry;
pub use history::History;
pub use network::{Conductance, ThermalNetwork, ThermalNetworkBuilder, ThermalNode};
pub use section_gradient::{GradientHistory, SectionGradients};
pub use solution::ThermalSolution;
pub use solver::{Scheme, ThermalSolver};

use std::path::PathBuf;

/// Stefan-Boltzmann constant (W / m^2 K^4).
pub const STEFAN_BOLTZMANN: f64 = 5.670_374_419e-8;

/// Offset between degrees Celsius and kelvin.
pub const CELSIUS_OFFSET: f64 = 273.15;

/// Errors of the thermal network and its environment files.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ThermalError {
    /// An environment file that could not be read.
    #[error("{}: cannot read environment file: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A malformed environment file (syntax, unknown or missing key, wrong type).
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
    /// A value outside its physical range.
    #[error(
        "{}: `{key}` = {value:?} is outside its allowed range {range}",
        display_path(path)
    )]
    OutOfRange {
        /// The file, if the value came from one.
        path: Option<PathBuf>,
        /// The key or parameter (e.g. `node[3].capacity` or `convection.h`).
        key: String,
        /// The rejected value.
        value: f64,
        /// The allowed range in words.
        range: &'static str,
    },
    /// A reference to a node or group that does not exist.
    #[error(
        "{}: `{key}` names `{target}`, which matches no node or group",
        display_path(path)
    )]
    UnknownTarget {
        /// The file, if any.
        path: Option<PathBuf>,
        /// The key.
        key: String,
        /// The unmatched name.
        target: String,
    },
    /// A conductance between nodes that do not exist, or a node connected to itself.
    #[error("conductance {index} joins nodes {a} and {b}, but the network has {nodes} nodes (and a node cannot connect to itself)")]
    BadConductance {
        /// Index of the conductance.
        index: usize,
        /// First node.
        a: usize,
        /// Second node.
        b: usize,
        /// Number of nodes.
        nodes: usize,
    },
    /// A structural item lacks a thermal property the network or environment needs.
    #[error("`{item}` has no thermal `{slot}`, needed because {why}")]
    MissingProperty {
        /// The member, cable or node name.
        item: String,
        /// The missing slot of its `creak:thermal` element.
        slot: &'static str,
        /// Why it is needed.
        why: &'static str,
    },
    /// The implicit solve failed (non-finite temperatures, Newton did not converge).
    #[error("thermal solve failed at t = {t} s: {message}")]
    Solve {
        /// Time of the failing step.
        t: f64,
        /// What happened.
        message: String,
    },
}

fn display_path(path: &Option<PathBuf>) -> String {
    match path {
        Some(p) => p.display().to_string(),
        None => "thermal network".to_string(),
    }
}
