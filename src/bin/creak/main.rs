//! `creak`: the thermal-creak command line.
//!
//! Exit status: 0 on success, 1 when a run fails (I/O, divergence), 2 on bad input
//! (parameters out of range, malformed files); messages go to stderr.

mod cli_error;
mod rom;
mod run;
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
    /// Run a structure's rapier stick-slip scene through a thermal load or environment.
    Run(run::RunArgs),
    /// Temperatures of a structure's lumped thermal network in an environment file.
    Thermal(thermal::ThermalArgs),
}

fn main() {
    let cli = Cli::parse();
    let result: Result<(), CliError> = match cli.command {
        Command::Rom(args) => rom::run(args),
        Command::Run(args) => run::run(args),
        Command::Thermal(args) => thermal::run(args),
    };
    if let Err(e) = result {
        eprintln!("creak: {e}");
        std::process::exit(e.exit_code());
    }
}
