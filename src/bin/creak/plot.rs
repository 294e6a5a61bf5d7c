//! `creak plot DIR [--structure FILE]`: regenerate a run's figures into `DIR/plots/`.

use std::path::{Path, PathBuf};

use clap::Args;

use thermal_creak::catalog::plots::PlotOptions;
use thermal_creak::catalog::{plots, Catalog, CatalogError, CatalogOptions, DEFAULT_TOP};
use thermal_creak::rundir::{RunDirError, RunSummary, SUMMARY_FILE};
use thermal_creak::structure::Structure;

use crate::{usage, CliError};

/// Regenerate every plot of a run directory from its saved results (events.json,
/// histories.csv) into DIR/plots/.
#[derive(Args, Debug)]
#[command(
    after_help = "Example:\n  creak run urdf/creak_element.urdf --load scenarios/creak_element_ramp.toml --out out/element\n  creak plot out/element   (the structure file recorded in summary.json)\n  creak plot out/element --top 10   (figures of the 10 most energetic events)"
)]
pub struct PlotArgs {
    /// The run directory (written by `creak run`).
    pub dir: PathBuf,
    /// The structure the run was made with (URDF with the creak: extension); default: the
    /// structure file recorded in DIR/summary.json.
    #[arg(long)]
    pub structure: Option<PathBuf>,
    /// How many events get their own figures (response, band-pass, spectrum, record):
    /// the top N by released energy.
    #[arg(long, default_value_t = DEFAULT_TOP)]
    pub top: usize,
    /// Print nothing on success.
    #[arg(long)]
    pub quiet: bool,
}

/// A catalogue error while reading inputs is bad input (exit 2); writing or drawing
/// failures are run failures (exit 1).
pub fn classify(e: CatalogError) -> CliError {
    match e {
        CatalogError::RunDir(
            RunDirError::Json { .. }
            | RunDirError::Malformed { .. }
            | RunDirError::MissingColumn { .. }
            | RunDirError::InputMissing { .. },
        )
        | CatalogError::UnknownJoint { .. }
        | CatalogError::OutOfRange { .. } => usage(e),
        other => other.into(),
    }
}

/// Check that `dir` is a run directory; bad input otherwise.
pub fn check_dir(dir: &Path) -> Result<(), CliError> {
    for f in ["events.json", "histories.csv"] {
        if !dir.join(f).is_file() {
            return Err(usage(anyhow::anyhow!(
                "{} is not a run directory: it has no {f} (write one with `creak run`)",
                dir.display()
            )));
        }
    }
    Ok(())
}

/// The structure of the run in `dir`: `given` (`--structure FILE`) when there is one,
/// else the structure file `summary.json` records; bad input (exit 2) naming the file when
/// it is not recorded or no longer exists, a warning on stderr when its SHA-256 differs
/// from the recorded one (the file as it is now is used).
pub fn structure_of(dir: &Path, given: Option<&Path>) -> Result<Structure, CliError> {
    let file = match given {
        Some(f) => f.to_path_buf(),
        None => recorded_structure(dir)?,
    };
    thermal_creak::urdf::load_file(&file).map_err(usage)
}

fn recorded_structure(dir: &Path) -> Result<PathBuf, CliError> {
    let path = dir.join(SUMMARY_FILE);
    let summary = RunSummary::read_dir(dir).map_err(usage)?.ok_or_else(|| {
        usage(anyhow::anyhow!(
            "{} has no {SUMMARY_FILE} to find the structure in; give --structure FILE",
            dir.display()
        ))
    })?;
    let recorded = summary.structure_file.ok_or_else(|| {
        usage(anyhow::anyhow!(
            "{}: records no structure file (written by an older version, or a run of a structure built in code); give --structure FILE",
            path.display()
        ))
    })?;
    let found = recorded.locate("structure file", &path).map_err(usage)?;
    if found.changed(&recorded) {
        eprintln!(
            "warning: {} changed since the run (sha256 {} in {}, {} now); the figures use the file as it is now",
            found.path.display(),
            recorded.sha256,
            path.display(),
            found.sha256
        );
    }
    Ok(found.path)
}

/// Build the catalogue of `dir` (inputs are checked first: bad input is exit status 2).
pub fn catalog(dir: &Path, structure: &Structure) -> Result<Catalog, CliError> {
    check_dir(dir)?;
    Catalog::build(dir, structure, &CatalogOptions::default()).map_err(usage)
}

/// Draw the plots, the top `top` events by released energy with their own figures;
/// returns the files written.
pub fn draw(
    dir: &Path,
    structure: &Structure,
    cat: &Catalog,
    top: usize,
) -> Result<Vec<PathBuf>, CliError> {
    plots::write_plots_with(dir, structure, cat, &PlotOptions::default().top(top)).map_err(classify)
}

/// Run `creak plot`.
pub fn run(args: PlotArgs) -> Result<(), CliError> {
    check_dir(&args.dir)?;
    let structure = structure_of(&args.dir, args.structure.as_deref())?;
    let cat = catalog(&args.dir, &structure)?;
    let files = draw(&args.dir, &structure, &cat, args.top)?;
    if !args.quiet {
        println!(
            "{}: {} events; {} plots in {}",
            cat.structure,
            cat.events.len(),
            files.len(),
            args.dir.join("plots").display()
        );
        for f in &files {
            println!("  {}", f.display());
        }
    }
    Ok(())
}
