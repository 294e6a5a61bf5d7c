//! `creak hysteresis`: one friction law through displacement-controlled cycles.

use std::io::Write as _;
use std::path::PathBuf;

use clap::Args;
use serde_json::{json, Map, Value};

use thermal_creak::friction::{hysteresis, HysteresisLoop, HysteresisOptions, LawSpec};
use thermal_creak::plot::XyPlot;

use crate::law_flags::{LawArg, LawFlags, ParsedLaw};
use crate::{usage, CliError};

/// Drive one friction law through sinusoidal slip cycles of given amplitudes and report
/// the loops and the dissipation per cycle (SI units).
#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  creak hysteresis --law coulomb --fs 10 --k 1e4 --amplitudes 2e-3,5e-3 --json\n  creak hysteresis --law dahl --fc 10 --sigma0 1e4 --alpha 1 --amplitudes 1e-3 --cycles 10\n  creak hysteresis --law lugre --fs 12 --fc 10 --sigma0 1e5 --sigma1 300 --sigma2 0.4 --vs 1e-3 --frequency 1 --amplitudes 1e-3\n  creak hysteresis --law iwan --fs 100 --kt 1e6 --chi -0.5 --beta 0.1 --amplitudes 1e-5,2e-5,5e-5 --plot loops.png"
)]
pub struct HysteresisArgs {
    /// A URDF structure whose friction joint (--joint) to drive with its own law.
    file: Option<PathBuf>,
    /// The friction joint of FILE.
    #[arg(long)]
    joint: Option<String>,
    /// The law to drive (without FILE) and its parameters.
    #[command(flatten)]
    law: LawFlags,
    /// Slip amplitudes (m), comma separated.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    amplitudes: Vec<f64>,
    /// Cycles per amplitude (the last is reported).
    #[arg(long, default_value_t = 3)]
    cycles: usize,
    /// Steps per cycle (a multiple of 4).
    #[arg(long = "steps-per-cycle", default_value_t = 4000)]
    steps_per_cycle: usize,
    /// Frequency of the slip cycles (Hz); matters for lugre only.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    frequency: f64,
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Write a PNG of the loops.
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// The law of `--law` and its parameters from the flags.
fn from_flags(a: &HysteresisArgs) -> Result<ParsedLaw, CliError> {
    if a.joint.is_some() {
        return Err(usage(anyhow::anyhow!("--joint needs a FILE")));
    }
    let Some(law) = a.law.parse(&[])? else {
        return Err(usage(anyhow::anyhow!(
            "give --law coulomb|jenkins|dahl|lugre|iwan with its parameters (see --help), or FILE --joint NAME"
        )));
    };
    if law.is_rigid() {
        return Err(usage(anyhow::anyhow!(
            "--law coulomb without --k is rigid: it has no hysteresis loop to drive (give --k, \
             the spring behind the slider, or --law jenkins)"
        )));
    }
    Ok(law)
}

/// The law of friction joint `--joint` of the URDF `file` with its parameters (a Coulomb
/// joint with a tangential stiffness is the Jenkins element it is; a rigid one has no
/// loop to drive).
fn from_file(a: &HysteresisArgs, file: &std::path::Path) -> Result<ParsedLaw, CliError> {
    if a.law.law.is_some() || a.law.any_parameter() {
        return Err(usage(anyhow::anyhow!(
            "FILE --joint takes the law from the file: no --law or law parameters"
        )));
    }
    let Some(joint) = &a.joint else {
        return Err(usage(anyhow::anyhow!("FILE needs --joint NAME")));
    };
    let structure = thermal_creak::urdf::load_file(file).map_err(usage)?;
    let Some(j) = structure
        .friction_joints()
        .iter()
        .find(|j| &j.name == joint)
    else {
        let names: Vec<&str> = structure
            .friction_joints()
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        return Err(usage(anyhow::anyhow!(
            "{}: no friction joint `{joint}` (its friction joints: {})",
            file.display(),
            names.join(", ")
        )));
    };
    let (fs, fk) = (j.static_force, j.kinetic_force);
    let ratio = (fk / fs).min(1.0);
    let (law, values): (LawArg, Vec<(&str, f64)>) = match (j.law, j.tangential_stiffness) {
        (LawSpec::Coulomb, None) => {
            return Err(usage(anyhow::anyhow!(
                "{}: joint `{joint}` is rigid Coulomb friction (no tangential_stiffness, no \
                 compliant law): it has no hysteresis loop to drive",
                file.display()
            )))
        }
        (LawSpec::Coulomb, Some(k)) | (LawSpec::Jenkins { k }, _) => {
            (LawArg::Coulomb, vec![("fs", fs), ("k", k), ("fk", fk / fs)])
        }
        (LawSpec::Dahl { sigma0, alpha }, _) => (
            LawArg::Dahl,
            vec![("fc", fs), ("sigma0", sigma0), ("alpha", alpha)],
        ),
        (l @ LawSpec::Lugre { .. }, _) => {
            let mut v = vec![("fs", fs), ("fc", fk)];
            v.extend(l.values());
            (LawArg::Lugre, v)
        }
        (l @ LawSpec::Iwan { .. }, _) => {
            let mut v = vec![("fs", fs), ("fk", ratio)];
            v.extend(l.values());
            (LawArg::Iwan, v)
        }
        (other, _) => {
            return Err(usage(anyhow::anyhow!(
                "joint `{joint}`: law `{}` is not supported here",
                other.name()
            )))
        }
    };
    let p: Map<String, Value> = values
        .into_iter()
        .map(|(k, v)| (k.to_string(), json!(v)))
        .collect();
    Ok(ParsedLaw {
        name: law.name(),
        law,
        params: p,
    })
}

/// Run `creak hysteresis`.
pub fn run(a: HysteresisArgs) -> Result<(), CliError> {
    let parsed = match &a.file {
        Some(file) => from_file(&a, file)?,
        None => from_flags(&a)?,
    };
    let built = parsed.build()?;
    let (name, params) = (&parsed.name, &parsed.params);
    if a.amplitudes.is_empty() {
        return Err(usage(anyhow::anyhow!("--amplitudes A1,A2,... is required")));
    }
    let opts = HysteresisOptions::default()
        .cycles(a.cycles)
        .steps_per_cycle(a.steps_per_cycle)
        .frequency(a.frequency);
    let loops = hysteresis(built.as_ref(), &a.amplitudes, &opts).map_err(usage)?;
    let closed: Vec<Option<f64>> = a
        .amplitudes
        .iter()
        .map(|&x| parsed.closed_form_dissipation(x))
        .collect();
    if let Some(path) = &a.plot {
        plot(path, name, &loops)?;
    }
    let mut out = std::io::stdout().lock();
    if a.json {
        let v = json!({
            "law": {"name": name, "parameters": params},
            "amplitudes": a.amplitudes,
            "dissipation_per_cycle": loops.iter().map(HysteresisLoop::dissipation_per_cycle).collect::<Vec<_>>(),
            "closed_form_dissipation": closed,
            "dissipation_all_cycles": loops.iter().map(|l| l.dissipation.clone()).collect::<Vec<_>>(),
            "peak_force": loops.iter().map(|l| l.peak_force).collect::<Vec<_>>(),
            "breakaways": loops.iter().map(|l| l.breakaways).collect::<Vec<_>>(),
            "cycles": a.cycles,
            "steps_per_cycle": a.steps_per_cycle,
            "frequency": a.frequency,
            "loops": loops.iter().map(|l| l.last_cycle.clone()).collect::<Vec<_>>(),
        });
        writeln!(out, "{}", serde_json::to_string(&v)?)?;
    } else {
        writeln!(out, "law {name}: {}", Value::Object(params.clone()))?;
        writeln!(
            out,
            "  amplitude (m)   dissipation/cycle (J)   closed form (J)   peak |F| (N)   breakaways"
        )?;
        for (l, c) in loops.iter().zip(&closed) {
            let c = c.map_or("-".to_string(), |c| format!("{c:.6e}"));
            writeln!(
                out,
                "  {:>13.6e}   {:>21.6e}   {:>15}   {:>12.6e}   {:>10}",
                l.amplitude,
                l.dissipation_per_cycle(),
                c,
                l.peak_force,
                l.breakaways
            )?;
        }
    }
    Ok(())
}

fn plot(path: &std::path::Path, name: &str, loops: &[HysteresisLoop]) -> Result<(), CliError> {
    let mut p = XyPlot::new(format!("Hysteresis loops, {name} law (last cycle)"))
        .labels("slip x (m)", "force F (N)");
    for l in loops {
        let x: Vec<f64> = l.last_cycle.iter().map(|p| p[0]).collect();
        let f: Vec<f64> = l.last_cycle.iter().map(|p| p[1]).collect();
        p = p.series(format!("amplitude {:.3e} m", l.amplitude), &x, &f);
    }
    p.save_png(path)?;
    Ok(())
}
