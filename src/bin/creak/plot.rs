//! `creak plot DIR --structure FILE`: regenerate a run's figures into `DIR/plots/`.

use std::path::{Path, PathBuf};

use clap::Args;

use thermal_creak::catalog::{plots, Catalog, CatalogError, CatalogOptions};
use thermal_creak::structure::Structure;

use crate::{usage, CliError};

/// Regenerate every plot of a run directory from its saved results (events.json,
/// histories.csv) into DIR/plots/.
#[derive(Args, Debug)]
#[command(
    after_help = "Example:\n  creak run urdf/creak_element.urdf --load scenarios/creak_element_ramp.toml --out out/element\n  creak plot out/element --structure urdf/creak_element.urdf"
)]
pub struct PlotArgs {
    /// The run directory (written by `creak run`).
    pub dir: PathBuf,
    /// The structure the run was made with (URDF with the creak: extension).
    #[arg(long)]
    pub structure: PathBuf,
    /// Print nothing on success.
    #[arg(long)]
    pub quiet: bool,
}

/// A catalogue error while reading inputs is bad input (exit 2); writing or drawing
/// failures are run failures (exit 1).
pub fn classify(e: CatalogError) -> CliError {
    match e {
        CatalogError::Malformed { .. }
        | CatalogError::MissingColumn { .. }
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

/// Build the catalogue of `dir` (inputs are checked first: bad input is exit status 2).
pub fn catalog(dir: &Path, structure: &Structure) -> Result<Catalog, CliError> {
    check_dir(dir)?;
    Catalog::build(dir, structure, &CatalogOptions::default()).map_err(usage)
}

/// Draw the plots; returns the files written.
pub fn draw(dir: &Path, structure: &Structure, cat: &Catalog) -> Result<Vec<PathBuf>, CliError> {
    plots::write_plots(dir, structure, cat).map_err(classify)
}

/// Run `creak plot`.
pub fn run(args: PlotArgs) -> Result<(), CliError> {
    let structure = thermal_creak::urdf::load_file(&args.structure).map_err(usage)?;
    let cat = catalog(&args.dir, &structure)?;
    let files = draw(&args.dir, &structure, &cat)?;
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
