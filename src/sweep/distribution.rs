//! The distributions of `--vary` specs and how a draw turns into a value.

use super::variates::Variates;

/// A distribution of one parameter. `Relative` kinds scale the base value the file states
/// (and need one); the others give the value outright.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Distribution {
    /// `uniform(lo, hi)`: uniform on `[lo, hi)`.
    Uniform {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
    /// `uniform(rel=r)`: `base * (1 + r (2u - 1))`, uniform within `r` of the base.
    UniformRelative {
        /// Half-width relative to the base.
        rel: f64,
    },
    /// `normal(mean, sd)`: Gaussian.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation.
        sd: f64,
    },
    /// `normal(rel=r)`: `base * (1 + r z)`.
    NormalRelative {
        /// Standard deviation relative to the base.
        rel: f64,
    },
    /// `normal(sd=s)`: `base + s z`.
    NormalAbout {
        /// Standard deviation.
        sd: f64,
    },
    /// `lognormal(sigma=s)`: `base * exp(s z)` (median at the base).
    LogNormal {
        /// Standard deviation of the logarithm.
        sigma: f64,
    },
    /// `lognormal(median=m, sigma=s)`: `m * exp(s z)`.
    LogNormalMedian {
        /// The median.
        median: f64,
        /// Standard deviation of the logarithm.
        sigma: f64,
    },
    /// `loguniform(lo, hi)`: `exp` of a uniform on `[ln lo, ln hi)`, `0 < lo < hi`.
    LogUniform {
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },
}

/// A distribution parameter out of range: `(parameter, value, allowed range)`.
pub(crate) type RangeProblem = (&'static str, f64, &'static str);

/// A distribution's arguments as written: positional values, `key=value` pairs.
pub(crate) struct Args<'a> {
    pub positional: Vec<f64>,
    pub named: Vec<(&'a str, f64)>,
}

impl Args<'_> {
    fn get(&self, key: &str) -> Option<f64> {
        self.named.iter().find(|(k, _)| *k == key).map(|&(_, v)| v)
    }

    /// The arguments as exactly `keys` (named, or positional in that order).
    fn exactly(&self, keys: &[&'static str]) -> Option<Vec<f64>> {
        if !self.named.is_empty() && !self.positional.is_empty() {
            return None;
        }
        if self.positional.len() == keys.len() && self.named.is_empty() {
            return Some(self.positional.clone());
        }
        if self.named.len() != keys.len() {
            return None;
        }
        keys.iter().map(|k| self.get(k)).collect()
    }
}

impl Distribution {
    /// Build from the distribution's name and arguments; `Err` is the usage message.
    pub(crate) fn from_args(name: &str, args: &Args<'_>) -> Result<Self, String> {
        let forms: &[&str] = match name {
            "uniform" => &["uniform(lo, hi)", "uniform(rel=R)"],
            "normal" => &["normal(mean, sd)", "normal(rel=R)", "normal(sd=S)"],
            "lognormal" => &["lognormal(sigma=S)", "lognormal(median=M, sigma=S)"],
            "loguniform" => &["loguniform(lo, hi)"],
            other => {
                return Err(format!(
                    "unknown distribution `{other}` (expected uniform, normal, lognormal or loguniform)"
                ))
            }
        };
        let d = match name {
            "uniform" => {
                if let Some(v) = args.exactly(&["lo", "hi"]) {
                    Some(Distribution::Uniform { lo: v[0], hi: v[1] })
                } else {
                    args.exactly(&["rel"])
                        .filter(|_| args.positional.is_empty())
                        .map(|v| Distribution::UniformRelative { rel: v[0] })
                }
            }
            "normal" => {
                if let Some(v) = args.exactly(&["mean", "sd"]) {
                    Some(Distribution::Normal {
                        mean: v[0],
                        sd: v[1],
                    })
                } else if args.positional.is_empty() && args.named.len() == 1 {
                    match args.named[0] {
                        ("rel", rel) => Some(Distribution::NormalRelative { rel }),
                        ("sd", sd) => Some(Distribution::NormalAbout { sd }),
                        _ => None,
                    }
                } else {
                    None
                }
            }
            "lognormal" => {
                if args.positional.is_empty() && args.named.len() == 1 {
                    args.get("sigma")
                        .map(|sigma| Distribution::LogNormal { sigma })
                } else {
                    args.exactly(&["median", "sigma"])
                        .filter(|_| args.positional.is_empty())
                        .map(|v| Distribution::LogNormalMedian {
                            median: v[0],
                            sigma: v[1],
                        })
                }
            }
            _ => args
                .exactly(&["lo", "hi"])
                .map(|v| Distribution::LogUniform { lo: v[0], hi: v[1] }),
        };
        d.ok_or_else(|| format!("expected {}", forms.join(" or ")))
    }

    /// Check the parameters: widths positive, bounds ordered, all finite.
    pub(crate) fn validate(&self) -> Result<(), RangeProblem> {
        let positive = |p: &'static str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err((p, v, "(0, inf)"))
            }
        };
        let finite = |p: &'static str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err((p, v, "finite"))
            }
        };
        match *self {
            Distribution::Uniform { lo, hi } => {
                finite("lo", lo)?;
                finite("hi", hi)?;
                if !(hi > lo) {
                    return Err(("hi", hi, "(lo, inf)"));
                }
                Ok(())
            }
            Distribution::LogUniform { lo, hi } => {
                positive("lo", lo)?;
                positive("hi", hi)?;
                if !(hi > lo) {
                    return Err(("hi", hi, "(lo, inf)"));
                }
                Ok(())
            }
            Distribution::UniformRelative { rel } | Distribution::NormalRelative { rel } => {
                positive("rel", rel)
            }
            Distribution::Normal { mean, sd } => {
                finite("mean", mean)?;
                positive("sd", sd)
            }
            Distribution::NormalAbout { sd } => positive("sd", sd),
            Distribution::LogNormal { sigma } => positive("sigma", sigma),
            Distribution::LogNormalMedian { median, sigma } => {
                positive("median", median)?;
                positive("sigma", sigma)
            }
        }
    }

    /// `true` when the value scales or shifts the base value the file states.
    pub fn is_relative(&self) -> bool {
        matches!(
            self,
            Distribution::UniformRelative { .. }
                | Distribution::NormalRelative { .. }
                | Distribution::NormalAbout { .. }
                | Distribution::LogNormal { .. }
        )
    }

    /// A value drawn from `v` (a fresh stream per parameter and case). `base` is the
    /// file's value (required by relative kinds; the caller has checked it exists).
    pub(crate) fn draw(&self, base: Option<f64>, v: &mut Variates) -> f64 {
        let b = base.unwrap_or(f64::NAN);
        match *self {
            Distribution::Uniform { lo, hi } => lo + (hi - lo) * v.uniform(),
            Distribution::UniformRelative { rel } => b * (1.0 + rel * (2.0 * v.uniform() - 1.0)),
            Distribution::Normal { mean, sd } => mean + sd * v.normal(),
            Distribution::NormalRelative { rel } => b * (1.0 + rel * v.normal()),
            Distribution::NormalAbout { sd } => b + sd * v.normal(),
            Distribution::LogNormal { sigma } => b * (sigma * v.normal()).exp(),
            Distribution::LogNormalMedian { median, sigma } => median * (sigma * v.normal()).exp(),
            Distribution::LogUniform { lo, hi } => {
                (lo.ln() + (hi.ln() - lo.ln()) * v.uniform()).exp()
            }
        }
    }
}
