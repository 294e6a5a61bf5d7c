//! `creak compare`: the rapier scene against the reduced-order model of one joint.

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::{Args, ValueEnum};
use serde_json::json;

use thermal_creak::driver::{compare_with, CompareOptions, DriverError, RomChoice};
use thermal_creak::plot::{Panel, TimeSeriesFigure};
use thermal_creak::scenario::LoadFile;
use thermal_creak::scene::AssemblyMode;

use crate::progress::Bar;
use crate::stepping::StepArgs;
use crate::{usage, CliError};

/// Run a structure's rapier scene and the reduced-order creak model of one of its joints
/// under the same load, and compare their slips.
#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  creak compare urdf/creak_element.urdf --load scenarios/creak_element_ramp.toml --out out/cmp --json\n  creak compare urdf/creak_element_static.urdf --load scenarios/creak_element_exp.toml --rom static --assembly multibody --out out/cmp_static\n\nWith --rom auto the static (massless) element is used when the element is inertia-free at\nthe scene's resolution (omega h >= 10 for both paths, h = dt / substeps), the dynamic one\notherwise; --assembly auto takes the multibody tree for a static element (impulse joints\ndo not converge at omega h >> 1) and impulse joints for a dynamic one."
)]
pub struct CompareArgs {
    /// The structure (URDF with the creak: extension).
    file: PathBuf,
    /// Load file with a uniform prescribed temperature history.
    #[arg(long)]
    load: PathBuf,
    /// The friction joint (default: the structure's first).
    #[arg(long)]
    joint: Option<String>,
    #[command(flatten)]
    step: StepArgs,
    /// Reduced-order element: static (massless), dynamic (reduced masses), or auto.
    #[arg(long, value_enum, default_value_t = Rom::Auto)]
    rom: Rom,
    /// rapier assembly: impulse joints only, multibody tree, or auto (from the element).
    #[arg(long, value_enum, default_value_t = Assembly::Auto)]
    assembly: Assembly,
    /// Output directory: compare.json, compare.png and the rapier run in rapier/.
    #[arg(long)]
    out: PathBuf,
    /// Print the comparison as JSON on stdout.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Rom {
    Auto,
    Static,
    Dynamic,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum Assembly {
    Auto,
    Impulse,
    Multibody,
}

fn read_columns(path: &Path, names: &[String]) -> anyhow::Result<Vec<Vec<f64>>> {
    let mut rdr =
        csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
    let headers = rdr.headers()?.clone();
    let idx: Vec<usize> = names
        .iter()
        .map(|n| {
            headers
                .iter()
                .position(|h| h == n)
                .with_context(|| format!("{}: no column `{n}`", path.display()))
        })
        .collect::<anyhow::Result<_>>()?;
    let mut cols = vec![Vec::new(); names.len()];
    for rec in rdr.records() {
        let rec = rec?;
        for (c, &i) in cols.iter_mut().zip(&idx) {
            c.push(rec[i].parse::<f64>().unwrap_or(f64::NAN));
        }
    }
    Ok(cols)
}

/// Run `creak compare`.
pub fn run(args: CompareArgs) -> Result<(), CliError> {
    let structure = thermal_creak::urdf::load_file(&args.file).map_err(usage)?;
    let load = LoadFile::from_file(&args.load).map_err(usage)?;
    let joint = match &args.joint {
        Some(j) => j.clone(),
        None => structure
            .friction_joints()
            .first()
            .map(|j| j.name.clone())
            .ok_or_else(|| {
                usage(anyhow::anyhow!(
                    "`{}` has no friction joint",
                    structure.name()
                ))
            })?,
    };
    let t_end = args.step.t_end(&load, &args.load)?;
    let solver = args.step.solver(
        &load,
        match args.assembly {
            Assembly::Multibody => AssemblyMode::MultibodyTree,
            Assembly::Auto | Assembly::Impulse => AssemblyMode::ImpulseOnly,
        },
    );
    let options = CompareOptions {
        solver,
        rom: match args.rom {
            Rom::Auto => RomChoice::Auto,
            Rom::Static => RomChoice::Static,
            Rom::Dynamic => RomChoice::Dynamic,
        },
        auto_assembly: args.assembly == Assembly::Auto,
    };
    let bar = Bar::new("rapier", args.quiet);
    let result = compare_with(
        &structure,
        &joint,
        &load,
        t_end,
        &options,
        &args.out,
        &mut |t, end, events| bar.update(t, end, events),
    );
    bar.finish();
    let c = match result {
        Ok(c) => c,
        Err(e @ DriverError::Input { .. }) | Err(e @ DriverError::OutOfRange { .. }) => {
            return Err(usage(e))
        }
        Err(e) => return Err(e.into()),
    };
    let out = json!({
        "structure": structure.name(),
        "joint": c.joint,
        "load": args.load.display().to_string(),
        "t_end": t_end,
        "dt": solver.dt,
        "substeps": solver.substeps,
        "element": c.element,
        "setup": c.setup,
        "rapier": {"slips": c.rapier},
        "rom": {"slips": c.rom},
        "errors": c.errors,
    });
    let text = serde_json::to_string_pretty(&out)?;
    std::fs::write(args.out.join("compare.json"), &text)
        .with_context(|| format!("writing {}", args.out.join("compare.json").display()))?;
    // Overlay plot.
    let hist = args.out.join("rapier").join("histories.csv");
    let cols = read_columns(
        &hist,
        &[
            "t_s".into(),
            format!("slip_{}_m", c.joint),
            format!("force_{}_N", c.joint),
        ],
    )?;
    let rt: Vec<f64> = c.rom_run.samples.iter().map(|s| s.t).collect();
    let rdx: Vec<f64> = c.rom_run.samples.iter().map(|s| s.dx).collect();
    let rf: Vec<f64> = c.rom_run.samples.iter().map(|s| s.force).collect();
    TimeSeriesFigure::new(format!(
        "{} / {}: rapier vs reduced-order model",
        structure.name(),
        c.joint
    ))
    .x_label("time (s)")
    .panel(
        Panel::new("slip dx (m)")
            .series("rapier", &cols[0], &cols[1])
            .series("ROM", &rt, &rdx),
    )
    .panel(
        Panel::new("interface force (N)")
            .series("rapier", &cols[0], &cols[2])
            .series("ROM", &rt, &rf),
    )
    .events(c.rapier.iter().map(|s| s.t).collect())
    .save_png(args.out.join("compare.png"))?;
    if args.json {
        println!("{text}");
    } else {
        let e = &c.errors;
        let pct = |x: Option<f64>| x.map_or("n/a".to_string(), |v| format!("{:.3} %", 100.0 * v));
        println!(
            "{} / {}: {:?} element ({}), {} assembly: rapier {} slips, ROM {} slips; first slip {}, steps {} (max), intervals {} (max); results in {}",
            structure.name(),
            c.joint,
            c.setup.rom_element,
            c.setup.reason,
            c.setup.assembly,
            e.count_rapier,
            e.count_rom,
            pct(e.first_slip_rel),
            pct(e.step_rel_max),
            pct(e.interval_rel_max),
            args.out.display()
        );
    }
    Ok(())
}
