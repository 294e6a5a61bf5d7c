//! The sweep plan: base inputs, specs, and every case's drawn values (`SWEEP/plan.toml`).

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::inputs::BaseInputs;
use super::params::{expand, Parameter, Site};
use super::toml_sites::{float_text, string_text};
use super::variates::{case_seed, sha256_hex, Variates};
use super::vary::VarySpec;
use super::SweepError;

/// The plan format this crate writes and reads.
pub const PLAN_FORMAT: u32 = 1;

/// Most cases a plan may hold (case folders are numbered with six digits).
pub const MAX_SAMPLES: usize = 999_999;

/// Which driver runs each case.
pub use crate::rundir::Integrator;

/// How each case runs (the defaults of `creak run`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseRunOptions {
    /// The driver.
    pub integrator: Integrator,
    /// A history row every this many dynamic steps.
    pub sample_every: u64,
    /// Multi-rate: longest dynamic window (s).
    pub max_window: f64,
    /// Multi-rate: quasi-static scan step (s; default 1/2000 of the run, at most 0.5 s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scan_dt: Option<f64>,
}

impl Default for CaseRunOptions {
    fn default() -> Self {
        Self {
            integrator: Integrator::Multirate,
            sample_every: 10,
            max_window: 0.05,
            scan_dt: None,
        }
    }
}

/// A parameter as the plan records it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanParameter {
    /// Its path (`joints.element.static_force`).
    pub name: String,
    /// Its unit.
    pub unit: String,
    /// The base files' value, if they state one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub base: Option<f64>,
    /// The spec that draws it.
    pub spec: String,
}

/// One case of a plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanCase {
    /// Its index (0-based; the case folder is `cases/case_NNNNNN`).
    pub index: usize,
    /// Its seed, `0x` and 16 hex digits (from the sweep seed and the index).
    pub seed: String,
    /// The value of every parameter.
    pub values: BTreeMap<String, f64>,
}

/// `SWEEP/plan.toml`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepPlan {
    /// [`PLAN_FORMAT`].
    pub format: u32,
    /// The sweep seed.
    pub seed: u64,
    /// The number of cases.
    pub samples: usize,
    /// The base structure file (relative paths are from the plan's folder).
    pub structure: PathBuf,
    /// Its SHA-256.
    pub structure_sha256: String,
    /// The base load file.
    pub load: PathBuf,
    /// Its SHA-256.
    pub load_sha256: String,
    /// The SHA-256 of the environment file the load names, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub environment_sha256: Option<String>,
    /// The `--vary` specs.
    pub vary: Vec<String>,
    /// How each case runs.
    pub run: CaseRunOptions,
    /// The parameters (Parquet column order).
    pub parameters: Vec<PlanParameter>,
    /// The cases.
    pub cases: Vec<PlanCase>,
}

/// Builds a [`SweepPlan`]: parses the specs, draws every case, and checks every case's
/// inputs with the loaders before anything runs.
#[derive(Clone, Debug)]
pub struct PlanBuilder {
    structure: PathBuf,
    load: PathBuf,
    samples: usize,
    seed: u64,
    vary: Vec<String>,
    run: CaseRunOptions,
}

impl PlanBuilder {
    /// A plan over the structure and load files (one case, seed 0, no spec yet).
    pub fn new(structure: impl Into<PathBuf>, load: impl Into<PathBuf>) -> Self {
        Self {
            structure: structure.into(),
            load: load.into(),
            samples: 1,
            seed: 0,
            vary: Vec::new(),
            run: CaseRunOptions::default(),
        }
    }

    /// The number of cases (1 to [`MAX_SAMPLES`]).
    #[must_use]
    pub fn samples(mut self, samples: usize) -> Self {
        self.samples = samples;
        self
    }

    /// The sweep seed (0 to `i64::MAX`, a TOML integer).
    #[must_use]
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Add a `--vary` spec.
    #[must_use]
    pub fn vary(mut self, spec: impl Into<String>) -> Self {
        self.vary.push(spec.into());
        self
    }

    /// How each case runs.
    #[must_use]
    pub fn run_options(mut self, run: CaseRunOptions) -> Self {
        self.run = run;
        self
    }

    /// Draw and check the plan.
    pub fn build(self) -> Result<SweepPlan, SweepError> {
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err(SweepError::OutOfRange {
                option: "--samples",
                value: self.samples.to_string(),
                range: format!("1 to {MAX_SAMPLES} cases"),
            });
        }
        if self.seed > i64::MAX as u64 {
            return Err(SweepError::OutOfRange {
                option: "--seed",
                value: self.seed.to_string(),
                range: format!("0 to {}", i64::MAX),
            });
        }
        check_run_options(&self.run)?;
        if self.vary.is_empty() {
            return Err(SweepError::OutOfRange {
                option: "--vary",
                value: "none".into(),
                range: "at least one spec".into(),
            });
        }
        let specs = self
            .vary
            .iter()
            .map(|s| VarySpec::parse(s))
            .collect::<Result<Vec<_>, _>>()?;
        let abs = |p: &Path| std::fs::canonicalize(p).map_err(|e| SweepError::input(p, e));
        let base = BaseInputs::read(&abs(&self.structure)?, &abs(&self.load)?)?;
        check_base_run(&base)?;
        let mut params: Vec<Parameter> = Vec::new();
        let mut drawn_by: Vec<usize> = Vec::new();
        for (k, s) in specs.iter().enumerate() {
            let found = expand(&base, &s.path, &s.text, s.distribution.is_relative()).map_err(
                |message| SweepError::UnknownPath {
                    spec: s.text.clone(),
                    message,
                },
            )?;
            for p in found {
                if let Some(other) = params.iter().find(|q| q.name == p.name) {
                    return Err(SweepError::Spec {
                        spec: s.text.clone(),
                        message: format!("`{}` is drawn by `{}` too", p.name, other.spec),
                    });
                }
                if s.distribution.is_relative() && p.base == Some(0.0) {
                    return Err(SweepError::Spec {
                        spec: s.text.clone(),
                        message: format!(
                            "`{}` is 0 in the file: a relative distribution cannot vary it",
                            p.name
                        ),
                    });
                }
                params.push(p);
                drawn_by.push(k);
            }
        }
        let mut cases = Vec::with_capacity(self.samples);
        for index in 0..self.samples {
            let seed = case_seed(self.seed, index as u64);
            let values: Vec<f64> = params
                .iter()
                .zip(&drawn_by)
                .map(|(p, &k)| {
                    let s = &specs[k];
                    let item = if s.shared { "" } else { p.name.as_str() };
                    s.distribution
                        .draw(p.base, &mut Variates::new(seed, &s.path, item))
                })
                .collect();
            check_case(&base, &params, index, &values)?;
            cases.push(PlanCase {
                index,
                seed: format!("{seed:#018x}"),
                values: params.iter().map(|p| p.name.clone()).zip(values).collect(),
            });
        }
        Ok(SweepPlan {
            format: PLAN_FORMAT,
            seed: self.seed,
            samples: self.samples,
            structure_sha256: sha256_hex(base.structure_text.as_bytes()),
            load_sha256: sha256_hex(base.load_text.as_bytes()),
            environment_sha256: base
                .environment
                .as_ref()
                .map(|e| sha256_hex(e.text.as_bytes())),
            structure: base.structure_path.clone(),
            load: base.load_path.clone(),
            vary: self.vary,
            run: self.run,
            parameters: params
                .iter()
                .map(|p| PlanParameter {
                    name: p.name.clone(),
                    unit: p.unit.to_string(),
                    base: p.base,
                    spec: p.spec.clone(),
                })
                .collect(),
            cases,
        })
    }
}

fn check_run_options(run: &CaseRunOptions) -> Result<(), SweepError> {
    let bad = |option: &'static str, value: String, range: &str| SweepError::OutOfRange {
        option,
        value,
        range: range.into(),
    };
    if run.sample_every == 0 {
        return Err(bad("sample_every", "0".into(), "at least 1 step"));
    }
    if !(run.max_window.is_finite() && run.max_window > 0.0) {
        return Err(bad("max_window", run.max_window.to_string(), "(0, inf) s"));
    }
    if let Some(s) = run.scan_dt {
        if !(s.is_finite() && s > 0.0) {
            return Err(bad("scan_dt", s.to_string(), "(0, inf) s"));
        }
    }
    Ok(())
}

/// What a case needs from its base load beyond parsing: an end time, instruments that fit
/// the structure, a temperature field (an environment is solved once here).
fn check_base_run(base: &BaseInputs) -> Result<(), SweepError> {
    let load = base.load();
    let t_end = load.t_end.ok_or_else(|| SweepError::Plan {
        path: base.load_path.clone(),
        line: 0,
        column: 0,
        message: "no end time: a sweep's load file needs `t_end` (or an environment's `duration`)"
            .into(),
    })?;
    load.instrumentation(base.structure())?;
    crate::scenario::TemperatureField::new(base.structure(), load, Some(t_end))?;
    Ok(())
}

/// Check case `index` (its `values`, in `params` order) with the loaders. The error names
/// the values that touch the offending element, and the specs that drew them.
pub(crate) fn check_case(
    base: &BaseInputs,
    params: &[Parameter],
    index: usize,
    values: &[f64],
) -> Result<(), SweepError> {
    let pairs: Vec<(&Parameter, f64)> = params.iter().zip(values.iter().copied()).collect();
    let describe = |keep: &dyn Fn(&Parameter) -> bool| {
        let v: Vec<String> = pairs
            .iter()
            .filter(|(p, _)| keep(p))
            .map(|(p, v)| format!("`{}` = {v} from `{}`", p.name, p.spec))
            .collect();
        if v.is_empty() {
            "its values".to_string()
        } else {
            v.join(", ")
        }
    };
    let texts = base
        .case_texts(&pairs, None)
        .map_err(|message| SweepError::Case {
            case: index,
            parameters: describe(&|_| true),
            message,
        })?;
    base.check_texts(&texts).map_err(|(line, message)| {
        let on_line = |p: &Parameter| match (&p.site, line) {
            (Site::Xml { item, .. }, Some(l)) => {
                let (a, b) = base.items[*item].lines;
                (a..=b).contains(&l)
            }
            _ => false,
        };
        let parameters = if pairs.iter().any(|(p, _)| on_line(p)) {
            describe(&on_line)
        } else if line.is_some() {
            describe(&|p| matches!(p.site, Site::Xml { .. }))
        } else {
            describe(&|p| !matches!(p.site, Site::Xml { .. }))
        };
        SweepError::Case {
            case: index,
            parameters,
            message,
        }
    })
}

impl SweepPlan {
    /// The plan as TOML (one `[[cases]]` table per case, values in parameter order).
    pub fn to_toml(&self) -> String {
        let mut s = String::new();
        let q = |x: &str| string_text(x);
        s.push_str("# thermal-creak sweep plan: `creak sweep run DIR` runs its cases and\n");
        s.push_str("# `creak sweep merge DIR` collects them. Case values may be edited by hand.\n");
        let _ = writeln!(s, "format = {}", self.format);
        let _ = writeln!(s, "seed = {}", self.seed);
        let _ = writeln!(s, "samples = {}", self.samples);
        let _ = writeln!(
            s,
            "structure = {}",
            q(&self.structure.display().to_string())
        );
        let _ = writeln!(s, "structure_sha256 = {}", q(&self.structure_sha256));
        let _ = writeln!(s, "load = {}", q(&self.load.display().to_string()));
        let _ = writeln!(s, "load_sha256 = {}", q(&self.load_sha256));
        if let Some(h) = &self.environment_sha256 {
            let _ = writeln!(s, "environment_sha256 = {}", q(h));
        }
        s.push_str("vary = [\n");
        for v in &self.vary {
            let _ = writeln!(s, "  {},", q(v));
        }
        s.push_str("]\n\n[run]\n");
        let _ = writeln!(s, "integrator = {}", q(self.run.integrator.name()));
        let _ = writeln!(s, "sample_every = {}", self.run.sample_every);
        let _ = writeln!(s, "max_window = {}", float_text(self.run.max_window));
        if let Some(d) = self.run.scan_dt {
            let _ = writeln!(s, "scan_dt = {}", float_text(d));
        }
        for p in &self.parameters {
            let _ = write!(
                s,
                "\n[[parameters]]\nname = {}\nunit = {}\n",
                q(&p.name),
                q(&p.unit)
            );
            if let Some(b) = p.base {
                let _ = writeln!(s, "base = {}", float_text(b));
            }
            let _ = writeln!(s, "spec = {}", q(&p.spec));
        }
        for c in &self.cases {
            let values: Vec<String> = self
                .parameters
                .iter()
                .filter_map(|p| {
                    c.values
                        .get(&p.name)
                        .map(|v| format!("{} = {}", q(&p.name), float_text(*v)))
                })
                .collect();
            let _ = write!(
                s,
                "\n[[cases]]\nindex = {}\nseed = {}\nvalues = {{ {} }}\n",
                c.index,
                q(&c.seed),
                values.join(", ")
            );
        }
        s
    }

    /// Write `dir/plan.toml` (creating `dir`); returns its path.
    pub fn write(&self, dir: &Path) -> Result<PathBuf, SweepError> {
        std::fs::create_dir_all(dir).map_err(|e| SweepError::io(dir, e))?;
        let path = dir.join("plan.toml");
        let tmp = dir.join("plan.toml.tmp");
        std::fs::write(&tmp, self.to_toml()).map_err(|e| SweepError::io(&tmp, e))?;
        std::fs::rename(&tmp, &path).map_err(|e| SweepError::io(&path, e))?;
        Ok(path)
    }

    /// Read `dir/plan.toml` (errors name the file, line and column).
    pub fn read(dir: &Path) -> Result<Self, SweepError> {
        let path = dir.join("plan.toml");
        let text = std::fs::read_to_string(&path).map_err(|e| SweepError::input(&path, e))?;
        let mut plan: SweepPlan = toml::from_str(&text).map_err(|e| {
            let (line, column) = e
                .span()
                .map_or((0, 0), |s| crate::thermal::line_col(&text, s.start));
            SweepError::Plan {
                path: path.clone(),
                line,
                column,
                message: e.message().trim().to_string(),
            }
        })?;
        for p in [&mut plan.structure, &mut plan.load] {
            if p.is_relative() {
                *p = dir.join(&*p);
            }
        }
        Ok(plan)
    }
}
