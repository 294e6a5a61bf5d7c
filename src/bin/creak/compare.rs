//! `creak compare`: the rapier scene against the reduced-order model of one joint.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use thermal_creak::driver::{compare_with, CompareOptions, DriverError, RomChoice};
use thermal_creak::rundir::{residual_verdict, InputFile};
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
    /// Load file: prescribed temperature histories (uniform or per group, with
    /// through-section differences) or a thermal environment.
    #[arg(long)]
    load: PathBuf,
    /// The friction joint (default: the structure's first). A seat (pin or ball) is
    /// compared with its rotational creak element (N m/rad, rad, N m).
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
    /// Clear a non-empty --out first (without it such a directory is refused).
    #[arg(long)]
    force: bool,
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

/// Run `creak compare`.
pub fn run(args: CompareArgs) -> Result<(), CliError> {
    let structure = thermal_creak::urdf::load_file(&args.file).map_err(usage)?;
    let load = LoadFile::from_file(&args.load).map_err(usage)?;
    let structure = load.apply_friction(&structure).map_err(usage)?;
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
        damping_beta: load.run.damping_beta(),
        structure_file: Some(InputFile::record(&args.file).map_err(usage)?),
    };
    thermal_creak::rundir::prepare_dir(&args.out, args.force).map_err(usage)?;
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
    let text = c.write(&args.out)?;
    // What the comparison left out (other joints' slips) or took in (the reference
    // state's force): on stderr, so that --json output stays one document.
    for w in &c.warnings {
        eprintln!("warning: {w}");
    }
    for note in &c.notes {
        eprintln!("note: {note}");
    }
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
        println!(
            "energy residual: rapier {:.2e} ({}), ROM {:.2e} ({})",
            c.rapier_energy_residual,
            residual_verdict(c.rapier_energy_residual),
            c.rom_run.energy.relative_residual,
            residual_verdict(c.rom_run.energy.relative_residual)
        );
        if let Some(note) = c.setup.joint_mode.as_ref().and_then(|m| m.note.as_ref()) {
            println!("note: {note}");
        }
    }
    Ok(())
}
