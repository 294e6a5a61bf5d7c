//! `creak report DIR`: catalogue, plots and a self-contained HTML report of a run.

use std::path::PathBuf;

use clap::Args;

use thermal_creak::catalog::{plots::event_figures, top_events, DEFAULT_TOP};
use thermal_creak::report::ReportOptions;
use thermal_creak::rundir::{read_events, RunDirError, EVENTS_FILE};

use crate::plot::{catalog, check_dir, classify, draw, structure_of};
use crate::{usage, CliError};

/// Write DIR/report.html (self-contained: images inlined) from a run directory. Builds
/// the event catalogue (catalog.json, events.csv) and the plots first when they are
/// missing (or with --rebuild), from the structure file recorded in DIR/summary.json (or
/// --structure). On a sweep folder (written by
/// `creak sweep plan`), the sweep's distributions: events per thermal cycle, critical
/// |dT|, heating/cooling split, steps, energies, peaks and which joints slip.
#[derive(Args, Debug)]
#[command(
    after_help = "Example:\n  creak run urdf/creak_element.urdf --load scenarios/creak_element_ramp.toml --out out/element\n  creak report out/element --title \"Creak element, 10 K ramp\"\n  creak report out/element --top 10   (panels of the 10 most energetic events)\n  creak report out/sweep   (a sweep folder: its distributions)"
)]
pub struct ReportArgs {
    /// The run directory (written by `creak run`) or a sweep folder (`creak sweep plan`).
    pub dir: PathBuf,
    /// The structure the run was made with, to build a missing catalogue or plots
    /// (default: the structure file recorded in DIR/summary.json).
    #[arg(long)]
    pub structure: Option<PathBuf>,
    /// Report title (default: the structure name and the directory).
    #[arg(long)]
    pub title: Option<String>,
    /// How many events get their own panels (response, band-pass, spectrum with the
    /// natural frequencies, triggered record): the top N by released energy. Their
    /// figures are drawn when missing.
    #[arg(long, default_value_t = DEFAULT_TOP)]
    pub top: usize,
    /// Rebuild the catalogue and the plots even if they exist.
    #[arg(long)]
    pub rebuild: bool,
    /// Print nothing on success.
    #[arg(long)]
    pub quiet: bool,
}

fn has_plots(dir: &std::path::Path) -> bool {
    std::fs::read_dir(dir.join("plots")).is_ok_and(|mut r| {
        r.any(|e| {
            e.is_ok_and(|e| {
                e.path()
                    .extension()
                    .is_some_and(|x| x.eq_ignore_ascii_case("png"))
            })
        })
    })
}

/// Whether the figures of the top `top` events are missing from `dir/plots` (a run
/// without sensor columns in its histories has no event figures to miss).
fn missing_event_figures(dir: &std::path::Path, top: usize) -> bool {
    let Ok(events) = read_events(&dir.join(EVENTS_FILE)) else {
        return false;
    };
    let plots = dir.join("plots");
    // The response figure exists for every plotted event of a run with sensors.
    let mut head = String::new();
    let has_sensors = std::fs::File::open(dir.join("histories.csv"))
        .map(std::io::BufReader::new)
        .and_then(|mut r| std::io::BufRead::read_line(&mut r, &mut head))
        .is_ok_and(|_| head.contains(",acc_") || head.contains(",sensor_"));
    has_sensors
        && top_events(&events, top)
            .into_iter()
            .any(|k| !plots.join(&event_figures(k)[0]).is_file())
}

/// `creak report SWEEP`: the distributions of a sweep (its folder has a `plan.toml`).
fn sweep_report(args: &ReportArgs) -> Result<(), CliError> {
    let r = thermal_creak::sweep::write_sweep_report(&args.dir, args.title.as_deref())
        .map_err(crate::sweep::sweep_error)?;
    if !args.quiet {
        println!(
            "{} of {} cases completed; {} figures in {}",
            r.stats.completed,
            r.stats.cases,
            r.plots.len(),
            args.dir.join("plots").display()
        );
        println!("report: {}", r.html.display());
    }
    Ok(())
}

/// Run `creak report`.
pub fn run(args: ReportArgs) -> Result<(), CliError> {
    if args.dir.join("plan.toml").is_file() {
        return sweep_report(&args);
    }
    check_dir(&args.dir)?;
    let need_catalog = args.rebuild || !args.dir.join("catalog.json").is_file();
    let need_plots = args.rebuild
        || !has_plots(&args.dir)
        || !args.dir.join("plots/structure.png").is_file()
        || missing_event_figures(&args.dir, args.top);
    let mut name = None;
    if need_catalog || need_plots {
        let structure = structure_of(&args.dir, args.structure.as_deref())?;
        let cat = catalog(&args.dir, &structure)?;
        if need_catalog {
            let files = cat.write(&args.dir).map_err(classify)?;
            if !args.quiet {
                for f in &files {
                    println!("wrote {}", f.display());
                }
            }
        }
        if need_plots {
            let files = draw(&args.dir, &structure, &cat, args.top)?;
            if !args.quiet {
                println!(
                    "wrote {} plots into {}",
                    files.len(),
                    args.dir.join("plots").display()
                );
            }
        }
        name = Some(cat.structure.clone());
    }
    // A summary that cannot be read is reported by `write_report` below.
    let name = name.or_else(|| {
        thermal_creak::rundir::RunSummary::read_dir(&args.dir)
            .ok()
            .flatten()
            .map(|s| s.structure)
    });
    let title = args.title.clone().unwrap_or_else(|| match &name {
        Some(n) => format!("{n}: thermal creak run {}", args.dir.display()),
        None => format!("Thermal creak run {}", args.dir.display()),
    });
    let opts = ReportOptions::new(title).top(args.top);
    let out = thermal_creak::report::write_report_with(&args.dir, &opts).map_err(|e| match e {
        e @ (RunDirError::Json { .. }
        | RunDirError::Malformed { .. }
        | RunDirError::MissingColumn { .. }) => usage(e),
        e => e.into(),
    })?;
    if !args.quiet {
        println!("report: {}", out.display());
    }
    Ok(())
}
