//! `creak sweep plan | run | merge`: Monte Carlo sweeps over uncertain parameters.

use std::io::Write as _;
use std::path::PathBuf;

use clap::{Args, Subcommand};

use thermal_creak::sweep::{
    merge, CaseOutcome, CaseRunOptions, CaseSelection, Integrator, PlanBuilder, PreparedSweep,
    SweepError, SweepRun,
};

use crate::{usage, CliError};

/// Plan, run and merge sweeps (see docs/sweeps.md).
#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: SweepCommand,
}

#[derive(Subcommand, Debug)]
enum SweepCommand {
    /// Draw the cases of a sweep and write SWEEP/plan.toml (every case is checked first).
    Plan(PlanArgs),
    /// Run a sweep's cases (all on every core, a range, or a shard; Slurm array tasks
    /// take their shard from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT).
    Run(RunArgs),
    /// Write SWEEP/cases.parquet, SWEEP/events.parquet and SWEEP/stats.json.
    Merge(MergeArgs),
}

/// `creak sweep plan`.
#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  creak sweep plan urdf/creak_element.urdf --load scenarios/creak_element_ramp.toml --samples 100 --seed 1 --vary 'joints.*.static_force=lognormal(sigma=0.2)' --vary 'joints.element.kinetic_ratio=uniform(0.85,0.98)' --out out/sweep\n  creak sweep plan urdf/mode.urdf --load scenarios/mode_convection.toml --samples 100 --seed 7 --vary 'joints.*.static_force=lognormal(sigma=0.3)' --vary 'environment.convection.h=uniform(50,150)' --out out/mode_sweep"
)]
struct PlanArgs {
    /// The structure (URDF with the creak: extension).
    file: PathBuf,
    /// The load file (prescribed temperatures or an environment).
    #[arg(long)]
    load: PathBuf,
    /// Number of cases.
    #[arg(long)]
    samples: usize,
    /// Sweep seed (0 to 2^63 - 1).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// PATH=DISTRIBUTION, e.g. `joints.*.static_force=lognormal(sigma=0.2)` (repeat).
    #[arg(long = "vary", value_name = "SPEC", required = true)]
    vary: Vec<String>,
    /// The sweep folder (must not hold a plan yet).
    #[arg(long)]
    out: PathBuf,
    /// Driver of each case.
    #[arg(long, value_enum, default_value_t = Integrator::Multirate)]
    integrator: Integrator,
    /// A history row every N dynamic steps.
    #[arg(long, default_value_t = 10)]
    sample_every: u64,
    /// Multi-rate: longest dynamic window (s).
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    max_window: f64,
    /// Multi-rate: quasi-static scan step (s; default 1/2000 of the run, at most 0.5 s).
    #[arg(long, allow_negative_numbers = true)]
    scan_dt: Option<f64>,
}

/// `creak sweep run`.
#[derive(Args, Debug)]
#[command(
    after_help = "Exit status: 0 when every selected case is complete, 2 on bad input (nothing ran),\n1 when the sweep itself failed, 100 + the number of failed cases otherwise (at most 125).\n\nExamples:\n  creak sweep run out/sweep\n  creak sweep run out/sweep --shard 3/8 --threads 1\n  creak sweep run out/sweep --cases 10..20"
)]
struct RunArgs {
    /// The sweep folder.
    sweep: PathBuf,
    /// Only cases A..B (B exclusive).
    #[arg(long, conflicts_with = "shard")]
    cases: Option<String>,
    /// Only shard I of N (cases k with k % N == I). Default under a Slurm array task:
    /// SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN / SLURM_ARRAY_TASK_COUNT.
    #[arg(long)]
    shard: Option<String>,
    /// Worker threads (default: SLURM_CPUS_PER_TASK under Slurm, else every core).
    #[arg(long)]
    threads: Option<usize>,
    /// Delete each completed case's histories.csv and records/ once merged data is saved.
    #[arg(long)]
    lean: bool,
    /// No line per case.
    #[arg(long)]
    quiet: bool,
}

/// `creak sweep merge`.
#[derive(Args, Debug)]
struct MergeArgs {
    /// The sweep folder.
    sweep: PathBuf,
}

pub(crate) fn sweep_error(e: SweepError) -> CliError {
    if e.is_bad_input() {
        usage(e)
    } else {
        e.into()
    }
}

/// Run `creak sweep`.
pub fn run(args: SweepArgs) -> Result<(), CliError> {
    match args.command {
        SweepCommand::Plan(a) => plan(a),
        SweepCommand::Run(a) => run_cases(a),
        SweepCommand::Merge(a) => {
            let r = merge(&a.sweep).map_err(sweep_error)?;
            println!(
                "{} cases: {} completed, {} failed, {} missing; {} events; wrote {}",
                r.cases,
                r.completed,
                r.failed,
                r.missing,
                r.events,
                r.files
                    .iter()
                    .map(|p| p.display().to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            Ok(())
        }
    }
}

fn plan(a: PlanArgs) -> Result<(), CliError> {
    let existing = a.out.join("plan.toml");
    if existing.exists() {
        return Err(usage(anyhow::anyhow!(
            "{} exists: plan into another folder, or remove it (and its cases/) first",
            existing.display()
        )));
    }
    let options = CaseRunOptions {
        integrator: a.integrator,
        sample_every: a.sample_every,
        max_window: a.max_window,
        scan_dt: a.scan_dt,
    };
    let builder = a.vary.iter().fold(
        PlanBuilder::new(&a.file, &a.load)
            .samples(a.samples)
            .seed(a.seed)
            .run_options(options),
        |b, v| b.vary(v.clone()),
    );
    let plan = builder.build().map_err(sweep_error)?;
    let path = plan.write(&a.out).map_err(sweep_error)?;
    println!(
        "{} cases of {} parameters ({}) in {}",
        plan.samples,
        plan.parameters.len(),
        plan.parameters
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
            .join(", "),
        path.display()
    );
    Ok(())
}

fn env(name: &str) -> Option<String> {
    std::env::var(name).ok().filter(|v| !v.is_empty())
}

fn run_cases(a: RunArgs) -> Result<(), CliError> {
    let selection = match (&a.cases, &a.shard) {
        (Some(c), _) => CaseSelection::parse_range(c).map_err(sweep_error)?,
        (None, Some(s)) => CaseSelection::parse_shard(s).map_err(sweep_error)?,
        (None, None) => match CaseSelection::from_slurm(&env) {
            Some(s) => s.map_err(sweep_error)?,
            None => CaseSelection::All,
        },
    };
    let threads = a.threads.or_else(|| {
        env("SLURM_JOB_ID")?;
        env("SLURM_CPUS_PER_TASK")
            .or_else(|| env("SLURM_CPUS_ON_NODE"))
            .and_then(|v| v.parse().ok())
    });
    let sweep = PreparedSweep::open(&a.sweep).map_err(sweep_error)?;
    let mut run = SweepRun::new(&sweep).cases(selection).lean(a.lean);
    if let Some(t) = threads {
        run = run.threads(t);
    }
    let quiet = a.quiet;
    let progress = move |k: usize, o: &CaseOutcome| {
        if quiet {
            return;
        }
        let line = match o {
            CaseOutcome::Completed {
                events,
                wall_seconds,
            } => format!("case {k}: {events} events, {wall_seconds:.2} s"),
            CaseOutcome::Failed { message } => format!("case {k}: FAILED: {message}"),
            _ => return,
        };
        let _ = writeln!(std::io::stderr(), "{line}");
    };
    let report = run.run(&progress).map_err(sweep_error)?;
    println!(
        "{} cases selected: {} complete before, {} run and completed, {} failed{}",
        report.selected,
        report.skipped,
        report.completed,
        report.failed.len(),
        if report.removed_partials > 0 {
            format!(
                " ({} interrupted cases' partial folders removed)",
                report.removed_partials
            )
        } else {
            String::new()
        }
    );
    if report.failed.is_empty() {
        return Ok(());
    }
    for (k, m) in &report.failed {
        eprintln!("creak: case {k} failed: {m}");
    }
    let _ = std::io::stdout().flush();
    std::process::exit(100 + report.failed.len().min(25) as i32);
}
