//! `creak`: the thermal-creak command line.
//!
//! Exit status: 0 on success, 1 when a run fails (I/O, divergence), 2 on bad input
//! (parameters out of range, malformed files); messages go to stderr.

mod check;
mod cli_error;
mod compare;
mod generate;
mod hysteresis;
mod law_flags;
mod margins;
mod modes;
mod plot;
mod progress;
mod reduce;
mod report;
mod rom;
mod run;
mod signals;
mod statics;
mod stepping;
mod sweep;
mod thermal;

use clap::{Parser, Subcommand};

pub use cli_error::{usage, CliError};

/// Thermal creak in space structures: reduced-order creak models, URDF trusses and
/// rapier3d-f64 stick-slip scenes.
#[derive(Parser, Debug)]
#[command(name = "creak", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Reduced-order creak models (static / dynamic element, SDOF coupling, transmissibility).
    Rom(rom::RomArgs),
    /// Compare the rapier scene with the reduced-order model of one joint.
    Compare(compare::CompareArgs),
    /// Run a structure's rapier stick-slip scene through a thermal load or environment.
    Run(run::RunArgs),
    /// Temperatures of a structure's lumped thermal network in an environment file.
    Thermal(thermal::ThermalArgs),
    /// Load a URDF structure and summarise it.
    Check(check::CheckArgs),
    /// Linear statics under a temperature change.
    Statics(statics::StaticsArgs),
    /// Natural frequencies and modal masses.
    Modes(modes::ModesArgs),
    /// Every friction joint's demand against its limit through an environment (all stuck).
    Margins(margins::MarginsArgs),
    /// Reduce a friction joint to creak-element parameters.
    Reduce(reduce::ReduceArgs),
    /// Write truss URDF files (box trusses, reference structures).
    Generate(generate::GenerateArgs),
    /// Regenerate a run directory's plots (temperatures, forces, slip, event responses, spectrograms).
    Plot(plot::PlotArgs),
    /// Event catalogue, plots and a self-contained HTML report of a run directory.
    Report(report::ReportArgs),
    /// Monte Carlo sweeps over uncertain parameters: plan, run (all cores or a Slurm
    /// array task's shard), merge into Parquet.
    Sweep(sweep::SweepArgs),
    /// Drive one friction law through slip cycles: hysteresis loops and dissipation per cycle.
    Hysteresis(hysteresis::HysteresisArgs),
}

/// A command-line number that must be finite (`nan`, `inf` and overflowing literals are
/// refused with exit status 2 before anything runs).
pub fn finite_f64(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(x) => Err(format!("{x} is not a finite number")),
        Err(e) => Err(e.to_string()),
    }
}

fn main() {
    // A closed stdout (`creak check FILE | head`) ends the process quietly, as for any
    // Unix filter, instead of a panic in `println!`.
    #[cfg(unix)]
    // SAFETY: setting a signal's disposition to the default before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result: Result<(), CliError> = match cli.command {
        Command::Rom(args) => rom::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Run(args) => run::run(args),
        Command::Thermal(args) => thermal::run(args),
        Command::Check(a) => check::run(a),
        Command::Statics(a) => statics::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Margins(a) => margins::run(a),
        Command::Reduce(a) => reduce::run(a),
        Command::Generate(a) => generate::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Report(a) => report::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Hysteresis(a) => hysteresis::run(a),
    };
    if let Err(e) = result {
        eprintln!("creak: {e}");
        std::process::exit(e.exit_code());
    }
}
