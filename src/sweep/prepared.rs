//! A plan opened for running: its base inputs read and checked against the plan's
//! digests, its parameters located, its cases checked.

use std::path::{Path, PathBuf};

use super::inputs::{BaseInputs, CaseTexts};
use super::params::{resolve, Parameter};
use super::plan::{check_case, SweepPlan, PLAN_FORMAT};
use super::variates::sha256_hex;
use super::SweepError;

/// A sweep folder with its plan, ready to run.
#[derive(Debug)]
pub struct PreparedSweep {
    dir: PathBuf,
    plan: SweepPlan,
    base: BaseInputs,
    params: Vec<Parameter>,
}

impl PreparedSweep {
    /// Open `dir/plan.toml`: read the base files (refused when they changed since the
    /// plan was written), locate every parameter, check that every case has a value for
    /// each (and no other).
    pub fn open(dir: &Path) -> Result<Self, SweepError> {
        let plan = SweepPlan::read(dir)?;
        let plan_path = dir.join("plan.toml");
        let bad = |message: String| SweepError::Plan {
            path: plan_path.clone(),
            line: 0,
            column: 0,
            message,
        };
        if plan.format != PLAN_FORMAT {
            return Err(bad(format!(
                "plan format {} (this creak reads format {PLAN_FORMAT})",
                plan.format
            )));
        }
        if plan.cases.len() != plan.samples
            || plan.cases.iter().enumerate().any(|(i, c)| c.index != i)
        {
            return Err(bad(format!(
                "`samples` = {} but the cases are not numbered 0 to {} in order",
                plan.samples,
                plan.samples.saturating_sub(1)
            )));
        }
        let base = BaseInputs::read(&plan.structure, &plan.load)?;
        let check = |path: &Path, expected: &str, text: &str| {
            let found = sha256_hex(text.as_bytes());
            if found == expected {
                Ok(())
            } else {
                Err(SweepError::Changed {
                    path: path.to_path_buf(),
                    expected: expected.to_string(),
                    found,
                })
            }
        };
        check(
            &base.structure_path,
            &plan.structure_sha256,
            &base.structure_text,
        )?;
        check(&base.load_path, &plan.load_sha256, &base.load_text)?;
        if let (Some(e), Some(h)) = (&base.environment, &plan.environment_sha256) {
            check(&e.path, h, &e.text)?;
        }
        let params = plan
            .parameters
            .iter()
            .map(|p| {
                resolve(&base, &p.name, &p.spec)
                    .map_err(|m| bad(format!("parameter `{}`: {m}", p.name)))
            })
            .collect::<Result<Vec<_>, _>>()?;
        for c in &plan.cases {
            if let Some(p) = params.iter().find(|p| !c.values.contains_key(&p.name)) {
                return Err(bad(format!("case {}: no value for `{}`", c.index, p.name)));
            }
            if let Some(k) = c
                .values
                .keys()
                .find(|k| !params.iter().any(|p| &p.name == *k))
            {
                return Err(bad(format!(
                    "case {}: `{k}` is not one of the plan's parameters",
                    c.index
                )));
            }
        }
        Ok(Self {
            dir: dir.to_path_buf(),
            plan,
            base,
            params,
        })
    }

    /// The sweep folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// The plan.
    pub fn plan(&self) -> &SweepPlan {
        &self.plan
    }

    /// The base inputs.
    pub fn base(&self) -> &BaseInputs {
        &self.base
    }

    /// Case `index`'s values in parameter order.
    fn values(&self, index: usize) -> Vec<f64> {
        let c = &self.plan.cases[index];
        self.params.iter().map(|p| c.values[&p.name]).collect()
    }

    /// Check cases `indices` with the loaders (before any of them runs).
    pub fn check_cases(&self, indices: &[usize]) -> Result<(), SweepError> {
        for &i in indices {
            check_case(&self.base, &self.params, i, &self.values(i))?;
        }
        Ok(())
    }

    /// Case `index`'s input texts as written into its folder (a load that names an
    /// environment file names the case's own `environment.toml`).
    pub fn case_texts(&self, index: usize) -> Result<CaseTexts, SweepError> {
        let values = self.values(index);
        let pairs: Vec<(&Parameter, f64)> = self.params.iter().zip(values).collect();
        self.base
            .case_texts(&pairs, Some("environment.toml"))
            .map_err(|message| SweepError::Case {
                case: index,
                parameters: "its values".into(),
                message,
            })
    }
}
