//! `creak check FILE`: load a URDF structure and summarise it.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use crate::{usage, CliError};
use thermal_creak::structure::Structure;

/// Arguments of `creak check`.
#[derive(Args, Debug)]
#[command(after_help = "Example: creak check urdf/ipex.urdf --json")]
pub struct CheckArgs {
    /// The URDF file (with the creak: extension).
    pub file: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Load a structure file, mapping load errors to exit status 2.
pub fn load(file: &PathBuf) -> Result<Structure, CliError> {
    thermal_creak::urdf::load_file(file).map_err(usage)
}

/// Run `creak check`.
pub fn run(args: CheckArgs) -> Result<(), CliError> {
    let s = load(&args.file)?;
    let joints: Vec<&str> = s
        .friction_joints()
        .iter()
        .map(|j| j.name.as_str())
        .collect();
    if args.json {
        let v = json!({
            "name": s.name(),
            "nodes": s.nodes().len(),
            "members": s.members().len(),
            "cables": s.cables().len(),
            "supports": s.supports().len(),
            "closures": s.closures().len(),
            "friction_joints": joints,
            "groups": s.groups(),
            "boundary": s.boundary().keyword(),
            "t_ref": s.reference_temperature(),
            "total_mass": s.total_mass(),
            "sensors": s.sensors().iter().map(|x| &x.spec).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("{}: structure `{}`", args.file.display(), s.name());
        println!(
            "  {} nodes, {} members, {} cables, {} friction joints, {} supports, {} loop closures",
            s.nodes().len(),
            s.members().len(),
            s.cables().len(),
            joints.len(),
            s.supports().len(),
            s.closures().len()
        );
        println!("  groups: {}", s.groups().join(", "));
        println!(
            "  boundary {}, T_ref {} K, total mass {:.6} kg",
            s.boundary().keyword(),
            s.reference_temperature(),
            s.total_mass()
        );
        for j in s.friction_joints() {
            let unit = if j.kind.is_rotation() { "N m" } else { "N" };
            let limits = match j.normal_load {
                Some(n) => format!(
                    "limits mu_s {} / mu_k {} x (N + {} N) x r {} m (load-dependent)",
                    n.mu_static, n.mu_kinetic, n.preload, n.arm
                ),
                None => format!(
                    "Fs {} {unit}, Fk {} {unit}",
                    j.static_force, j.kinetic_force
                ),
            };
            println!(
                "  friction joint `{}` ({}): pin `{}`, slider `{}`, axis ({:.4}, {:.4}, {:.4}), {limits}",
                j.name,
                j.kind.name(),
                s.node(j.pin).name,
                s.node(j.slider).name,
                j.axis.x,
                j.axis.y,
                j.axis.z,
            );
        }
        for x in s.sensors() {
            let band = x.spec.band.map_or_else(
                || "unfiltered".to_string(),
                |b| format!("{}-{} Hz", b[0], b[1]),
            );
            println!(
                "  sensor `{}`: {} ({band})",
                x.spec.name,
                serde_json::to_value(&x.spec.kind)
                    .ok()
                    .and_then(|v| v.get("kind").and_then(|k| k.as_str()).map(String::from))
                    .unwrap_or_default()
            );
        }
    }
    Ok(())
}
