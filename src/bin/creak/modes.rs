//! `creak modes FILE`: natural frequencies and modal masses.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use crate::{usage, CliError};
use thermal_creak::fe::{self, MassModel, ModeOptions};

/// Arguments of `creak modes`.
#[derive(Args, Debug)]
#[command(after_help = "Example: creak modes urdf/mode.urdf --count 20 --json")]
pub struct ModesArgs {
    /// The URDF file.
    pub file: PathBuf,
    /// Number of modes.
    #[arg(long, default_value_t = 10)]
    pub count: usize,
    /// Lumped instead of consistent member mass.
    #[arg(long)]
    pub lumped: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Run `creak modes`.
pub fn run(args: ModesArgs) -> Result<(), CliError> {
    let s = crate::check::load(&args.file)?;
    if args.count == 0 {
        return Err(usage(anyhow::anyhow!("--count must be at least 1")));
    }
    let m = fe::modes(
        &s,
        &ModeOptions {
            count: args.count,
            mass_model: if args.lumped {
                MassModel::Lumped
            } else {
                MassModel::Consistent
            },
            ..Default::default()
        },
    )
    .map_err(usage)?;
    if args.json {
        let v = json!({
            "frequencies_hz": m.frequencies_hz(),
            "modal_masses": m.modes.iter().map(|x| x.modal_mass).collect::<Vec<_>>(),
            "effective_masses": m.modes.iter().map(|x| x.effective_mass.to_vec()).collect::<Vec<_>>(),
            "modal_mass_normalisation": "largest nodal displacement = 1",
            "translation_shares_xyz": m.modes.iter().map(|x| x.direction_shares().to_vec()).collect::<Vec<_>>(),
            "equations": m.equations,
            "solver": if m.lanczos { "lanczos" } else { "dense" },
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!(
            "{} equations, {} solver",
            m.equations,
            if m.lanczos { "Lanczos" } else { "dense" }
        );
        println!(
            "  mode   frequency (Hz)   modal mass (kg, max |u| = 1)   effective mass x, y, z (kg)"
        );
        for (i, x) in m.modes.iter().enumerate() {
            println!(
                "  {:>4}   {:>14.6}   {:>14.6e}   {:.4e} {:.4e} {:.4e}",
                i + 1,
                x.frequency_hz,
                x.modal_mass,
                x.effective_mass[0],
                x.effective_mass[1],
                x.effective_mass[2]
            );
        }
    }
    Ok(())
}
