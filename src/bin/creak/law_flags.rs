//! The friction-law flags shared by `creak hysteresis` and `creak rom`: one parser, one
//! set of names and ranges (`--law coulomb|jenkins|dahl|lugre|iwan` and the law's
//! parameters).

use clap::{Args, ValueEnum};
use serde_json::{json, Map, Value};

use thermal_creak::friction::{Coulomb, Dahl, FrictionError, FrictionLaw, Iwan, Jenkins, LuGre};

use crate::{usage, CliError};

/// A friction law of the command line.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LawArg {
    /// Coulomb: --fs [--fk]; with --k, the slider behind a spring (a Jenkins element).
    Coulomb,
    /// Coulomb slider behind a spring (Jenkins element): --fs --k [--fk].
    Jenkins,
    /// Dahl: --fc --sigma0 [--alpha].
    Dahl,
    /// LuGre: --fs --fc --sigma0 --vs [--sigma1 --sigma2].
    Lugre,
    /// Iwan (Segalman four-parameter): --fs --kt --chi --beta [--fk].
    Iwan,
}

impl LawArg {
    /// The law's name on the command line.
    pub fn name(self) -> String {
        self.to_possible_value()
            .map_or("law".to_string(), |v| v.get_name().to_string())
    }
}

/// `--law` and the law parameters.
#[derive(Args, Debug, Clone, Default)]
pub struct LawFlags {
    /// The friction law (and its parameters below).
    #[arg(long, value_enum)]
    pub law: Option<LawArg>,
    /// Static limit Fs (coulomb, jenkins, lugre) or macroslip force F_S (iwan), N > 0.
    #[arg(long, allow_negative_numbers = true)]
    pub fs: Option<f64>,
    /// Kinetic ratio Fk/Fs in (0, 1] (coulomb, jenkins; iwan: force in macroslip).
    #[arg(long, allow_negative_numbers = true)]
    pub fk: Option<f64>,
    /// Spring stiffness in series with the Coulomb slider, N/m > 0 (jenkins, coulomb).
    #[arg(long, allow_negative_numbers = true)]
    pub k: Option<f64>,
    /// Coulomb level Fc, N > 0 (dahl; lugre: Fc <= Fs).
    #[arg(long, allow_negative_numbers = true)]
    pub fc: Option<f64>,
    /// Rest stiffness sigma0, N/m > 0 (dahl, lugre).
    #[arg(long, allow_negative_numbers = true)]
    pub sigma0: Option<f64>,
    /// Bristle damping sigma1, N s/m >= 0 (lugre), default 0.
    #[arg(long, allow_negative_numbers = true)]
    pub sigma1: Option<f64>,
    /// Viscous coefficient sigma2, N s/m >= 0 (lugre), default 0.
    #[arg(long, allow_negative_numbers = true)]
    pub sigma2: Option<f64>,
    /// Stribeck velocity vs, m/s > 0 (lugre).
    #[arg(long, allow_negative_numbers = true)]
    pub vs: Option<f64>,
    /// Shape exponent alpha in (0, 10] (dahl), default 1.
    #[arg(long, allow_negative_numbers = true)]
    pub alpha: Option<f64>,
    /// Joint stiffness K_T, N/m > 0 (iwan).
    #[arg(long, allow_negative_numbers = true)]
    pub kt: Option<f64>,
    /// Density exponent chi in (-1, 0] (iwan).
    #[arg(long, allow_negative_numbers = true)]
    pub chi: Option<f64>,
    /// beta >= 0, the macroslip element's share (iwan).
    #[arg(long, allow_negative_numbers = true)]
    pub beta: Option<f64>,
}

/// A law of the command line with its parameters (every required one, the optional ones
/// with their defaults).
#[derive(Clone, Debug, PartialEq)]
pub struct ParsedLaw {
    /// The law.
    pub law: LawArg,
    /// Its name.
    pub name: String,
    /// The parameters by flag name.
    pub params: Map<String, Value>,
}

/// The law's required and optional parameters (with their defaults; `None`: absent
/// unless given).
fn parameters(
    law: LawArg,
) -> (
    &'static [&'static str],
    &'static [(&'static str, Option<f64>)],
) {
    match law {
        LawArg::Coulomb => (&["fs"], &[("fk", Some(1.0)), ("k", None)]),
        LawArg::Jenkins => (&["fs", "k"], &[("fk", Some(1.0))]),
        LawArg::Dahl => (&["fc", "sigma0"], &[("alpha", Some(1.0))]),
        LawArg::Lugre => (
            &["fs", "fc", "sigma0", "vs"],
            &[("sigma1", Some(0.0)), ("sigma2", Some(0.0))],
        ),
        LawArg::Iwan => (&["fs", "kt", "chi", "beta"], &[("fk", Some(1.0))]),
    }
}

impl LawFlags {
    /// Every law flag with its value.
    pub fn given(&self) -> [(&'static str, Option<f64>); 12] {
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

    fn value(&self, flag: &str) -> Option<f64> {
        self.given()
            .iter()
            .find(|(f, _)| *f == flag)
            .and_then(|(_, v)| *v)
    }

    /// The law of `--law` with its parameters: every required one given (or in
    /// `defaults`, the command's own defaults, which also replace the law's), no foreign
    /// one. `None` without `--law`.
    pub fn parse(&self, defaults: &[(&str, f64)]) -> Result<Option<ParsedLaw>, CliError> {
        let Some(law) = self.law else {
            return Ok(None);
        };
        let name = law.name();
        let (required, optional) = parameters(law);
        let known =
            |flag: &str| required.contains(&flag) || optional.iter().any(|(o, _)| *o == flag);
        let command_default =
            |flag: &str| defaults.iter().find(|(f, _)| *f == flag).map(|(_, v)| *v);
        if let Some((flag, _)) = self.given().iter().find(|(f, v)| v.is_some() && !known(f)) {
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
        let mut params = Map::new();
        for flag in required {
            let v = self.value(flag).or_else(|| command_default(flag));
            let Some(v) = v else {
                return Err(usage(anyhow::anyhow!("--law {name} needs --{flag}")));
            };
            params.insert((*flag).into(), json!(v));
        }
        for (flag, default) in optional {
            let v = self
                .value(flag)
                .or_else(|| command_default(flag))
                .or(*default);
            if let Some(v) = v {
                params.insert((*flag).into(), json!(v));
            }
        }
        Ok(Some(ParsedLaw { law, name, params }))
    }

    /// `true` when any law parameter is given.
    pub fn any_parameter(&self) -> bool {
        self.given().iter().any(|(_, v)| v.is_some())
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

impl ParsedLaw {
    /// A parameter's value (`NaN` when absent).
    pub fn get(&self, flag: &str) -> f64 {
        self.params
            .get(flag)
            .and_then(Value::as_f64)
            .unwrap_or(f64::NAN)
    }

    /// `true` for a rigid law (Coulomb without a spring).
    pub fn is_rigid(&self) -> bool {
        self.law == LawArg::Coulomb && !self.params.contains_key("k")
    }

    fn try_build(&self) -> Result<Box<dyn FrictionLaw>, FrictionError> {
        let g = |k: &str| self.get(k);
        Ok(match self.law {
            LawArg::Coulomb if self.is_rigid() => Box::new(Coulomb::from_ratio(g("fs"), g("fk"))?),
            LawArg::Coulomb | LawArg::Jenkins => Box::new(Jenkins::new(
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
            LawArg::Iwan => Box::new(
                Iwan::new(g("fs"), g("kt"), g("chi"), g("beta"))?.with_kinetic_ratio(g("fk"))?,
            ),
        })
    }

    /// The law, or a usage error naming the flag and its allowed range.
    pub fn build(&self) -> Result<Box<dyn FrictionLaw>, CliError> {
        self.try_build().map_err(|e| {
            let FrictionError::OutOfRange { parameter, .. } = &e else {
                return usage(e);
            };
            let flag = flag_of(parameter).to_string();
            usage(anyhow::Error::new(e).context(format!("--law {} --{flag}", self.name)))
        })
    }

    /// The closed-form dissipation per cycle at slip amplitude `amplitude` where the law
    /// has one (`None` otherwise).
    pub fn closed_form_dissipation(&self, amplitude: f64) -> Option<f64> {
        let g = |k: &str| self.get(k);
        match self.law {
            LawArg::Coulomb if self.is_rigid() => None,
            LawArg::Coulomb | LawArg::Jenkins => Coulomb::from_ratio(g("fs"), g("fk"))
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

    /// The parameters as a JSON object `{"name": ..., "parameters": {...}}`.
    pub fn to_json(&self) -> Value {
        json!({"name": self.name, "parameters": self.params})
    }
}
