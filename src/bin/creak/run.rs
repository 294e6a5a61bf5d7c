//! `creak run`: a structure's rapier scene through a thermal history.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use thermal_creak::driver::{
    run_fixed, run_multirate, DriverError, FixedRunOptions, MultirateOptions,
};
use thermal_creak::rundir::{prepare_dir, residual_verdict, InputFile, Integrator, RunStatus};
use thermal_creak::scenario::{LoadFile, TemperatureField};
use thermal_creak::scene::{scene_from_structure_damped, AssemblyMode};

use crate::progress::Bar;
use crate::stepping::StepArgs;
use crate::{usage, CliError};

/// Run the rapier stick-slip scene of a structure under a load (or environment) file.
#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  creak run urdf/creak_element.urdf --load scenarios/creak_element_ramp.toml --out out/element\n  creak run urdf/ipex.urdf --load scenarios/ipex_sunrise.toml --t-end 2 --dt 1e-5 --substeps 4 --out out/ipex --quiet"
)]
pub struct RunArgs {
    /// The structure (URDF with the creak: extension).
    file: PathBuf,
    /// Load file (TOML: prescribed temperatures or an environment), or an environment file.
    #[arg(long)]
    load: PathBuf,
    #[command(flatten)]
    step: StepArgs,
    /// Write a history row every N steps.
    #[arg(long, default_value_t = 10)]
    sample_every: u64,
    /// Nodes whose accelerations go into the histories (default: every friction joint's pin).
    #[arg(long = "accel", value_name = "NODE")]
    accel: Vec<String>,
    /// Output directory (events.json, histories.csv, summary.json; with sensors also
    /// records/record_NNNN.csv and records/index.json).
    #[arg(long)]
    out: PathBuf,
    /// Clear a non-empty --out first (without it such a directory is refused).
    #[arg(long)]
    force: bool,
    /// Integrator: multirate (quasi-static between slips, dynamic windows around them) or
    /// fixed (every step at dt: the brute-force reference).
    #[arg(long, value_enum, default_value_t = Integrator::Multirate)]
    integrator: Integrator,
    /// rapier assembly: impulse joints only (fast, the default) or a multibody spanning
    /// tree with the loop closures and friction joints as impulse joints.
    #[arg(long, value_enum, default_value_t = Assembly::Impulse)]
    assembly: Assembly,
    /// Multirate: quasi-static scan step (s; default: 1/2000 of the run, at most 0.5 s).
    #[arg(value_parser = crate::finite_f64, long)]
    scan_dt: Option<f64>,
    /// Multirate: longest dynamic window (s); a window lasts until a record the analyser is
    /// filling is complete.
    #[arg(value_parser = crate::finite_f64, long, default_value_t = 0.05)]
    max_window: f64,
    /// Multirate: end a window N dynamic steps after every joint has stuck again (the
    /// residual ringing is carried from there), unless a record is being filled; default:
    /// when the kinetic energy has settled or at --max-window.
    #[arg(long, value_name = "N")]
    carry_after: Option<u64>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Assembly {
    Impulse,
    Multibody,
}

/// Run `creak run`.
pub fn run(args: RunArgs) -> Result<(), CliError> {
    let structure = thermal_creak::urdf::load_file(&args.file).map_err(usage)?;
    let load = LoadFile::from_file(&args.load).map_err(usage)?;
    let structure = load.apply_friction(&structure).map_err(usage)?;
    let t_end = args.step.t_end(&load, &args.load)?;
    let solver = args.step.solver(
        &load,
        match args.assembly {
            Assembly::Impulse => AssemblyMode::ImpulseOnly,
            Assembly::Multibody => AssemblyMode::MultibodyTree,
        },
    );
    let scene =
        scene_from_structure_damped(&structure, solver, load.run.damping_beta()).map_err(usage)?;
    let field = TemperatureField::new(&structure, &load, Some(t_end)).map_err(usage)?;
    let instruments = load.instrumentation(&structure).map_err(usage)?;
    prepare_dir(&args.out, args.force).map_err(usage)?;
    let stop = crate::signals::install()?;
    let opts = FixedRunOptions {
        t_end,
        sample_every: args.sample_every,
        accel_nodes: args.accel.clone(),
        load_name: args.load.display().to_string(),
        structure_file: Some(InputFile::record(&args.file).map_err(usage)?),
        load_file: Some(InputFile::record(&args.load).map_err(usage)?),
        // Quasi-static placement positions bodies directly, which a multibody tree does
        // not allow: that assembly starts from the reference state.
        start_in_equilibrium: args.assembly == Assembly::Impulse,
        instruments: Some(instruments),
        interrupt: Some(stop.clone()),
        ..FixedRunOptions::default()
    };
    let bar = Bar::new("run", args.quiet);
    let mut progress = |t: f64, end: f64, events: usize| bar.update(t, end, events);
    let result = match args.integrator {
        Integrator::Fixed => run_fixed(&structure, &scene, &field, &opts, &args.out, &mut progress),
        Integrator::Multirate => {
            let mr = MultirateOptions {
                scan_dt: args.scan_dt.unwrap_or((t_end / 2000.0).min(0.5)),
                max_window: args.max_window,
                carry_after_steps: args.carry_after,
                ..MultirateOptions::default()
            };
            run_multirate(
                &structure,
                &scene,
                &field,
                &opts,
                &mr,
                &args.out,
                &mut progress,
            )
        }
    };
    bar.finish();
    match result {
        Ok(s) => {
            if !args.quiet {
                println!(
                    "{}: {} s simulated in {:.2} s wall ({} steps, {} events); energy residual {:.2e} of the work ({}); results in {}",
                    s.structure,
                    s.simulated_seconds,
                    s.wall_seconds,
                    s.steps,
                    s.events,
                    s.energy_residual_relative,
                    residual_verdict(s.energy_residual_relative),
                    args.out.display()
                );
            }
            if s.status == RunStatus::Suspect {
                return Err(anyhow::anyhow!(
                    "the run is suspect: {} (results in {})",
                    s.message.unwrap_or_default(),
                    args.out.display()
                )
                .into());
            }
            Ok(())
        }
        Err(e @ DriverError::Interrupted { .. }) => Err(crate::signals::interrupted(&stop, e)),
        Err(e @ DriverError::OutOfRange { .. })
        | Err(e @ DriverError::UnknownNode { .. })
        | Err(e @ DriverError::NeedsFixedIntegrator { .. })
        | Err(e @ DriverError::Input { .. }) => Err(usage(e)),
        Err(e) => Err(e.into()),
    }
}
