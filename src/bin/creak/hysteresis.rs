//! `creak hysteresis`: one friction law through displacement-controlled cycles.

use std::io::Write as _;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};

use thermal_creak::friction::{
    hysteresis, Coulomb, Dahl, FrictionError, FrictionLaw, HysteresisLoop, HysteresisOptions, Iwan,
    Jenkins, LawSpec, LuGre,
};
use thermal_creak::plot::XyPlot;

use crate::{usage, CliError};

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum LawArg {
    /// Coulomb slider behind a spring (a Jenkins element): --fs --k [--fk].
    Coulomb,
    /// Dahl: --fc --sigma0 [--alpha].
    Dahl,
    /// LuGre: --fs --fc --sigma0 --vs [--sigma1 --sigma2].
    Lugre,
    /// Iwan (Segalman four-parameter): --fs --kt --chi --beta [--fk].
    Iwan,
}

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
    /// The law to drive (without FILE).
    #[arg(long, value_enum)]
    law: Option<LawArg>,
    /// Static limit Fs (coulomb, lugre) or macroslip force F_S (iwan), N > 0.
    #[arg(long, allow_negative_numbers = true)]
    fs: Option<f64>,
    /// Kinetic ratio Fk/Fs in (0, 1] (coulomb; iwan: force in macroslip), default 1.
    #[arg(long, allow_negative_numbers = true)]
    fk: Option<f64>,
    /// Spring stiffness in series with the Coulomb slider, N/m > 0 (coulomb).
    #[arg(long, allow_negative_numbers = true)]
    k: Option<f64>,
    /// Coulomb level Fc, N > 0 (dahl; lugre: Fc <= Fs).
    #[arg(long, allow_negative_numbers = true)]
    fc: Option<f64>,
    /// Rest stiffness sigma0, N/m > 0 (dahl, lugre).
    #[arg(long, allow_negative_numbers = true)]
    sigma0: Option<f64>,
    /// Bristle damping sigma1, N s/m >= 0 (lugre), default 0.
    #[arg(long, allow_negative_numbers = true)]
    sigma1: Option<f64>,
    /// Viscous coefficient sigma2, N s/m >= 0 (lugre), default 0.
    #[arg(long, allow_negative_numbers = true)]
    sigma2: Option<f64>,
    /// Stribeck velocity vs, m/s > 0 (lugre).
    #[arg(long, allow_negative_numbers = true)]
    vs: Option<f64>,
    /// Shape exponent alpha in (0, 10] (dahl), default 1.
    #[arg(long, allow_negative_numbers = true)]
    alpha: Option<f64>,
    /// Joint stiffness K_T, N/m > 0 (iwan).
    #[arg(long, allow_negative_numbers = true)]
    kt: Option<f64>,
    /// Density exponent chi in (-1, 0] (iwan).
    #[arg(long, allow_negative_numbers = true)]
    chi: Option<f64>,
    /// beta >= 0, the macroslip element's share (iwan).
    #[arg(long, allow_negative_numbers = true)]
    beta: Option<f64>,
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

impl HysteresisArgs {
    fn given(&self) -> [(&'static str, Option<f64>); 12] {
        [
            ("fs", self.fs),
            ("fk", self.fk),
            ("k", self.k),
            ("fc", self.fc),
            ("sigma0", self.sigma0),
            ("sigma1", self.sigma1),
            ("sigma2", self.sigma2),
            ("vs", self.vs),
            ("alpha", self.alpha),
            ("kt", self.kt),
            ("chi", self.chi),
            ("beta", self.beta),
        ]
    }
}

/// The law's required and optional parameters (with their defaults).
fn parameters(law: LawArg) -> (&'static [&'static str], &'static [(&'static str, f64)]) {
    match law {
        LawArg::Coulomb => (&["fs", "k"], &[("fk", 1.0)]),
        LawArg::Dahl => (&["fc", "sigma0"], &[("alpha", 1.0)]),
        LawArg::Lugre => (
            &["fs", "fc", "sigma0", "vs"],
            &[("sigma1", 0.0), ("sigma2", 0.0)],
        ),
        LawArg::Iwan => (&["fs", "kt", "chi", "beta"], &[("fk", 1.0)]),
    }
}

/// The parameters of `law` from the flags: every required one given, no foreign one.
fn collect(a: &HysteresisArgs, law: LawArg, name: &str) -> Result<Map<String, Value>, CliError> {
    let (required, optional) = parameters(law);
    let mut out = Map::new();
    for (flag, value) in a.given() {
        let known = required.contains(&flag) || optional.iter().any(|(o, _)| *o == flag);
        match (value, known) {
            (Some(_), false) => {
                let all: Vec<String> = required
                    .iter()
                    .map(|r| format!("--{r}"))
                    .chain(optional.iter().map(|(o, _)| format!("[--{o}]")))
                    .collect();
                return Err(usage(anyhow::anyhow!(
                    "--{flag} does not apply to --law {name} (its parameters: {})",
                    all.join(" ")
                )));
            }
            (None, true) if required.contains(&flag) => {
                return Err(usage(anyhow::anyhow!("--law {name} needs --{flag}")));
            }
            _ => {}
        }
    }
    for flag in required {
        let v = a
            .given()
            .iter()
            .find(|(f, _)| f == flag)
            .and_then(|(_, v)| *v);
        out.insert((*flag).into(), json!(v));
    }
    for (flag, default) in optional {
        let v = a
            .given()
            .iter()
            .find(|(f, _)| f == flag)
            .and_then(|(_, v)| *v);
        out.insert((*flag).into(), json!(v.unwrap_or(*default)));
    }
    Ok(out)
}

fn build(law: LawArg, p: &Map<String, Value>) -> Result<Box<dyn FrictionLaw>, FrictionError> {
    let g = |k: &str| p[k].as_f64().unwrap_or(f64::NAN);
    Ok(match law {
        LawArg::Coulomb => Box::new(Jenkins::new(
            Coulomb::from_ratio(g("fs"), g("fk"))?,
            g("k"),
        )?),
        LawArg::Dahl => Box::new(Dahl::new(g("fc"), g("sigma0"), g("alpha"))?),
        LawArg::Lugre => Box::new(LuGre::new(
            g("fs"),
            g("fc"),
            g("sigma0"),
            g("sigma1"),
            g("sigma2"),
            g("vs"),
        )?),
        LawArg::Iwan => {
            Box::new(Iwan::new(g("fs"), g("kt"), g("chi"), g("beta"))?.with_kinetic_ratio(g("fk"))?)
        }
    })
}

/// The closed-form dissipation per cycle where the law has one (`None` otherwise).
fn closed_form(law: LawArg, p: &Map<String, Value>, amplitude: f64) -> Option<f64> {
    let g = |k: &str| p[k].as_f64().unwrap_or(f64::NAN);
    match law {
        LawArg::Coulomb => Coulomb::from_ratio(g("fs"), g("fk"))
            .and_then(|c| Jenkins::new(c, g("k")))
            .ok()
            .map(|j| j.dissipation_per_cycle(amplitude)),
        LawArg::Dahl => Dahl::new(g("fc"), g("sigma0"), g("alpha"))
            .ok()
            .and_then(|d| d.dissipation_per_cycle(amplitude)),
        LawArg::Lugre => None,
        LawArg::Iwan => (g("fk") == 1.0)
            .then(|| Iwan::new(g("fs"), g("kt"), g("chi"), g("beta")).ok())
            .flatten()
            .map(|i| i.dissipation_per_cycle(amplitude)),
    }
}

/// Library parameter names as the flags that set them.
fn flag_of(parameter: &str) -> &str {
    match parameter {
        "static_limit" => "fs",
        "kinetic_limit" => "fk",
        p => p,
    }
}

/// The law of `--law` and its parameters from the flags.
fn from_flags(a: &HysteresisArgs) -> Result<(LawArg, String, Map<String, Value>), CliError> {
    if a.joint.is_some() {
        return Err(usage(anyhow::anyhow!("--joint needs a FILE")));
    }
    let Some(law) = a.law else {
        return Err(usage(anyhow::anyhow!(
            "give --law coulomb|dahl|lugre|iwan with its parameters (see --help), or FILE --joint NAME"
        )));
    };
    let name = law
        .to_possible_value()
        .map_or("law".to_string(), |v| v.get_name().to_string());
    let params = collect(a, law, &name)?;
    Ok((law, name, params))
}

/// The law of friction joint `--joint` of the URDF `file` with its parameters (a Coulomb
/// joint with a tangential stiffness is the Jenkins element it is; a rigid one has no
/// loop to drive).
fn from_file(
    a: &HysteresisArgs,
    file: &std::path::Path,
) -> Result<(LawArg, String, Map<String, Value>), CliError> {
    if a.law.is_some() || a.given().iter().any(|(_, v)| v.is_some()) {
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
    let name = law
        .to_possible_value()
        .map_or("law".to_string(), |v| v.get_name().to_string());
    Ok((law, name, p))
}

/// Run `creak hysteresis`.
pub fn run(a: HysteresisArgs) -> Result<(), CliError> {
    let (law, name, params) = match &a.file {
        Some(file) => from_file(&a, file)?,
        None => from_flags(&a)?,
    };
    let built = build(law, &params).map_err(|e| {
        let FrictionError::OutOfRange { parameter, .. } = &e else {
            return usage(e);
        };
        let flag = flag_of(parameter).to_string();
        usage(anyhow::Error::new(e).context(format!("--law {name} --{flag}")))
    })?;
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
        .map(|&x| closed_form(law, &params, x))
        .collect();
    if let Some(path) = &a.plot {
        plot(path, &name, &loops)?;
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
        writeln!(out, "law {name}: {}", Value::Object(params))?;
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
