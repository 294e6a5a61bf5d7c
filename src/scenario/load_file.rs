//! The load-file format (see the module documentation of [`crate::scenario`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::friction::LawSpec;
use crate::load::{parse_spec, LoadProfile};
use crate::structure::Structure;
use crate::thermal::Environment;

use super::instrumentation::Instrumentation;
use super::instruments::{
    instrumentation, parse_analyser, parse_sensors, AnalyserEntry, RawAnalyser, RawSensor,
    SensorEntry,
};
use super::ScenarioError;

/// What drives the temperatures.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum TemperatureSpec {
    /// Prescribed temperature changes from `T_ref` (K): a default for every member and
    /// cable, and per-group overrides.
    Prescribed {
        /// History for items whose group has none (zero when absent).
        uniform: Option<LoadProfile>,
        /// Per-group histories.
        groups: BTreeMap<String, LoadProfile>,
    },
    /// A thermal environment solved on the structure's lumped network.
    Environment(Box<Environment>),
}

/// Integration settings of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunSettings {
    /// Dynamic time step (s).
    pub dt: f64,
    /// Solver substeps per step.
    pub substeps: usize,
    /// Structural damping ratio (-) reached at `damping_frequency_hz`, applied as
    /// stiffness-proportional member damping; zero for none.
    pub damping_ratio: f64,
    /// Frequency (Hz) at which the damping ratio holds.
    pub damping_frequency_hz: f64,
}

impl RunSettings {
    /// The stiffness-proportional damping coefficient `beta = 2 zeta / omega` (s).
    pub fn damping_beta(&self) -> f64 {
        2.0 * self.damping_ratio / (2.0 * std::f64::consts::PI * self.damping_frequency_hz)
    }
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            dt: 1e-5,
            substeps: 4,
            damping_ratio: 0.0,
            damping_frequency_hz: 1000.0,
        }
    }
}

/// A parsed load file.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadFile {
    /// Where it came from.
    pub path: PathBuf,
    /// Title.
    pub title: String,
    /// End time (s), if the file gives one.
    pub t_end: Option<f64>,
    /// The temperatures.
    pub temperature: TemperatureSpec,
    /// Integration settings.
    pub run: RunSettings,
    /// `[[sensors]]`: sensors added to (or replacing by name) the structure's own.
    pub sensors: Vec<SensorEntry>,
    /// `[analyser]`: the triggered analyser (defaults when absent).
    pub analyser: Option<AnalyserEntry>,
    /// `[[friction]]`: friction laws replacing the structure's for this run.
    pub friction: Vec<FrictionOverride>,
    /// `[temperature.gradients.GROUP]`: prescribed through-section differences of the
    /// group's frame members (added to an environment's sun-driven ones).
    pub gradients: BTreeMap<String, GroupGradient>,
}

/// A prescribed through-section difference of a group's frame members.
#[derive(Clone, Debug, PartialEq)]
pub struct GroupGradient {
    /// Unit vector towards the warm face (structure frame); its component along a member's
    /// axis does not bend it.
    pub direction: [f64; 3],
    /// `T(warm face) - T(cold face)` over time (K).
    pub difference: LoadProfile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLoad {
    #[serde(default)]
    title: String,
    t_end: Option<f64>,
    temperature: RawTemperature,
    run: Option<RawRun>,
    #[serde(default)]
    sensors: Vec<Spanned<RawSensor>>,
    analyser: Option<Spanned<RawAnalyser>>,
    #[serde(default)]
    friction: Vec<Spanned<RawFriction>>,
}

/// `[[friction]]`: a study's law for one joint.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFriction {
    joint: String,
    law: String,
    static_force: Option<f64>,
    kinetic_force: Option<f64>,
    k: Option<f64>,
    sigma0: Option<f64>,
    sigma1: Option<f64>,
    sigma2: Option<f64>,
    vs: Option<f64>,
    alpha: Option<f64>,
    kt: Option<f64>,
    chi: Option<f64>,
    beta: Option<f64>,
}

impl RawFriction {
    fn get(&self, p: &str) -> Option<f64> {
        match p {
            "k" => self.k,
            "sigma0" => self.sigma0,
            "sigma1" => self.sigma1,
            "sigma2" => self.sigma2,
            "vs" => self.vs,
            "alpha" => self.alpha,
            "kt" => self.kt,
            "chi" => self.chi,
            "beta" => self.beta,
            _ => None,
        }
    }
}

/// A run file's `[[friction]]` entry: joint `joint` gets law `law` (and the limits where
/// given) for this run.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionOverride {
    /// The friction joint's name.
    pub joint: String,
    /// Its law for this run.
    pub law: LawSpec,
    /// Static limit Fs (N), when given.
    pub static_force: Option<f64>,
    /// Kinetic limit Fk (N), when given.
    pub kinetic_force: Option<f64>,
    /// Where the entry starts (1-based line and column).
    pub line: usize,
    /// Column of the entry.
    pub column: usize,
}

/// The `[[friction]]` entries: each law known, each parameter one the law takes.
fn parse_friction(
    raw: Vec<Spanned<RawFriction>>,
    text: &str,
    path: &Path,
) -> Result<Vec<FrictionOverride>, ScenarioError> {
    let mut out = Vec::with_capacity(raw.len());
    for (i, entry) in raw.into_iter().enumerate() {
        let (line, column) = crate::thermal::line_col(text, entry.span().start);
        let err = |message: String| ScenarioError::Parse {
            path: path.to_path_buf(),
            line,
            column,
            message: format!("friction[{i}]: {message}"),
        };
        let r = entry.into_inner();
        let Some((required, optional)) = LawSpec::parameters(&r.law) else {
            return Err(err(format!(
                "law `{}` is not one of {}",
                r.law,
                LawSpec::NAMES.join(", ")
            )));
        };
        let all = [
            "k", "sigma0", "sigma1", "sigma2", "vs", "alpha", "kt", "chi", "beta",
        ];
        if let Some(p) = all.iter().find(|p| {
            r.get(p).is_some() && !required.contains(p) && !optional.iter().any(|(o, _)| o == *p)
        }) {
            return Err(err(format!("`{p}` is not a parameter of law `{}`", r.law)));
        }
        let law = match LawSpec::from_parameters(&r.law, |p| r.get(p)) {
            Some(Ok(l)) => l,
            Some(Err(p)) => return Err(err(format!("law `{}` needs `{p}`", r.law))),
            None => return Err(err(format!("unknown law `{}`", r.law))),
        };
        out.push(FrictionOverride {
            joint: r.joint,
            law,
            static_force: r.static_force,
            kinetic_force: r.kinetic_force,
            line,
            column,
        });
    }
    Ok(out)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTemperature {
    uniform: Option<Spanned<String>>,
    #[serde(default)]
    groups: BTreeMap<String, Spanned<String>>,
    environment: Option<String>,
    #[serde(default)]
    gradients: BTreeMap<String, Spanned<RawGradient>>,
}

/// `[temperature.gradients.GROUP]`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGradient {
    direction: [f64; 3],
    difference: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRun {
    dt: Option<f64>,
    substeps: Option<usize>,
    damping_ratio: Option<f64>,
    damping_frequency_hz: Option<f64>,
}

impl LoadFile {
    /// Read a load file, or an environment file (taken as its `temperature.environment`).
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        use crate::limits::{read_text, TextError, MAX_RUN_FILE_BYTES};
        let text = read_text(path, MAX_RUN_FILE_BYTES).map_err(|e| match e {
            TextError::Utf8 { line, column, .. } => ScenarioError::Parse {
                path: path.to_path_buf(),
                line,
                column,
                message: e.to_string(),
            },
            e => ScenarioError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            },
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parse load-file text; `path` names it in messages and anchors relative paths.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, ScenarioError> {
        let parse_err = |span: Option<std::ops::Range<usize>>, message: String| {
            let (line, column) = span.map_or((0, 0), |s| crate::thermal::line_col(text, s.start));
            ScenarioError::Parse {
                path: path.to_path_buf(),
                line,
                column,
                message,
            }
        };
        // An environment file is recognised by its `[initial]` table.
        let value: toml::Table = toml::from_str(text)
            .map_err(|e| parse_err(e.span(), e.message().trim().to_string()))?;
        if value.contains_key("initial") {
            let env = Environment::from_toml_str(text, path)?;
            return Ok(Self {
                path: path.to_path_buf(),
                title: env.title.clone(),
                t_end: Some(env.duration),
                temperature: TemperatureSpec::Environment(Box::new(env)),
                run: RunSettings::default(),
                sensors: Vec::new(),
                analyser: None,
                friction: Vec::new(),
                gradients: BTreeMap::new(),
            });
        }
        let raw: RawLoad = toml::from_str(text)
            .map_err(|e| parse_err(e.span(), e.message().trim().to_string()))?;
        // A SPEC's error is placed at its string.
        let profile = |key: &str, spec: &Spanned<String>| {
            parse_spec(spec.get_ref())
                .map_err(|e| parse_err(Some(spec.span()), format!("`{key}`: {e}")))
        };
        let temperature = match raw.temperature.environment {
            Some(env) => {
                if raw.temperature.uniform.is_some() || !raw.temperature.groups.is_empty() {
                    return Err(parse_err(
                        None,
                        "[temperature] takes either `environment` or `uniform`/`groups`, not both"
                            .into(),
                    ));
                }
                let env_path = path.parent().unwrap_or(Path::new(".")).join(env);
                TemperatureSpec::Environment(Box::new(Environment::from_file(&env_path)?))
            }
            None => {
                let uniform = match &raw.temperature.uniform {
                    Some(s) => Some(profile("temperature.uniform", s)?),
                    None => None,
                };
                let mut groups = BTreeMap::new();
                for (g, s) in &raw.temperature.groups {
                    groups.insert(g.clone(), profile(&format!("temperature.groups.{g}"), s)?);
                }
                if uniform.is_none() && groups.is_empty() {
                    return Err(parse_err(
                        None,
                        "[temperature] needs `uniform`, `groups` or `environment`".into(),
                    ));
                }
                TemperatureSpec::Prescribed { uniform, groups }
            }
        };
        let range = |key: &str, value: f64, range: &'static str| ScenarioError::OutOfRange {
            path: path.to_path_buf(),
            key: key.into(),
            value,
            range,
        };
        let mut run = RunSettings::default();
        if let Some(r) = raw.run {
            if let Some(dt) = r.dt {
                if !(dt.is_finite() && dt > 0.0 && dt <= 1.0) {
                    return Err(range("run.dt", dt, "(0, 1] s"));
                }
                run.dt = dt;
            }
            if let Some(z) = r.damping_ratio {
                if !(0.0..1.0).contains(&z) {
                    return Err(range("run.damping_ratio", z, "[0, 1)"));
                }
                run.damping_ratio = z;
            }
            if let Some(f) = r.damping_frequency_hz {
                if !(f.is_finite() && f > 0.0) {
                    return Err(range("run.damping_frequency_hz", f, "(0, inf) Hz"));
                }
                run.damping_frequency_hz = f;
            }
            if let Some(n) = r.substeps {
                if !(1..=64).contains(&n) {
                    return Err(range("run.substeps", n as f64, "1 to 64"));
                }
                run.substeps = n;
            }
        }
        if let Some(t) = raw.t_end {
            if !(t.is_finite() && t > 0.0) {
                return Err(range("t_end", t, "(0, inf) s"));
            }
        }
        let t_end = raw.t_end.or(match &temperature {
            TemperatureSpec::Environment(e) => Some(e.duration),
            TemperatureSpec::Prescribed { .. } => None,
        });
        let mut gradients = BTreeMap::new();
        for (g, raw_g) in &raw.temperature.gradients {
            let key = format!("temperature.gradients.{g}");
            let d = raw_g.get_ref().direction;
            let norm = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(parse_err(
                    Some(raw_g.span()),
                    format!("`{key}.direction` = {d:?} must be a finite, non-zero vector (towards the warm face)"),
                ));
            }
            let difference = profile(&format!("{key}.difference"), &raw_g.get_ref().difference)?;
            gradients.insert(
                g.clone(),
                GroupGradient {
                    direction: d.map(|x| x / norm),
                    difference,
                },
            );
        }
        let sensors = parse_sensors(raw.sensors, text, path)?;
        let friction = parse_friction(raw.friction, text, path)?;
        let analyser = match raw.analyser {
            Some(a) => Some(parse_analyser(a, text, path)?),
            None => None,
        };
        Ok(Self {
            path: path.to_path_buf(),
            title: raw.title,
            t_end,
            temperature,
            run,
            sensors,
            analyser,
            friction,
            gradients,
        })
    }

    /// `structure` with this file's `[[friction]]` laws: an unknown joint or a parameter
    /// out of range names this file, the entry's line and column.
    pub fn apply_friction(&self, structure: &Structure) -> Result<Structure, ScenarioError> {
        let mut out = structure.clone();
        for f in &self.friction {
            let err = |message: String| ScenarioError::Parse {
                path: self.path.clone(),
                line: f.line,
                column: f.column,
                message,
            };
            if !out.friction_joints().iter().any(|j| j.name == f.joint) {
                return Err(err(format!(
                    "friction: the structure has no friction joint `{}`",
                    f.joint
                )));
            }
            out = out
                .with_friction_law(&f.joint, f.law, f.static_force, f.kinetic_force)
                .map_err(|e| err(format!("friction (joint `{}`): {e}", f.joint)))?;
        }
        Ok(out)
    }

    /// The run's instruments on `structure`: its own sensors, with this file's
    /// `[[sensors]]` added or replacing them by name, and the `[analyser]` settings.
    /// Errors (a link the structure does not have, a sensor that cannot sit on it, an
    /// unknown trigger source) name this file, the line, column and key.
    pub fn instrumentation(&self, structure: &Structure) -> Result<Instrumentation, ScenarioError> {
        instrumentation(&self.path, structure, &self.sensors, self.analyser.as_ref())
    }
}
