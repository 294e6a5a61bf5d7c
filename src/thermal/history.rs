//! Prescribed histories in environment files: a constant, a load SPEC string or a table.

use crate::load::{parse_spec, LoadProfile, Table};

/// A prescribed scalar history (a temperature in degC, a power in W, ...).
///
/// In TOML it is written as a number (`air_c = 23.0`), a load SPEC string of the
/// [`crate::load`] grammar (`air_c = "ramp:rate=-0.0283,offset=23"`), or a table of points
/// (`air_c = { points = [[0, 23], [3000, -40], [4200, -40]] }`), linear between points and
/// held outside them.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum History {
    /// A constant value.
    Constant(f64),
    /// A load profile (ramp, exponential, cycle, table).
    Profile(LoadProfile),
}

impl History {
    /// The value at `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        match self {
            History::Constant(v) => *v,
            History::Profile(p) => p.value(t),
        }
    }

    /// Times in `(0, t_end)` where the history has a kink or a jump.
    pub fn breakpoints(&self, t_end: f64) -> Vec<f64> {
        match self {
            History::Constant(_) => Vec::new(),
            History::Profile(p) => p.breakpoints(t_end),
        }
    }
}

/// The raw TOML form, converted with [`History::try_from`].
#[derive(Clone, Debug, serde::Deserialize)]
#[serde(untagged)]
pub(crate) enum RawHistory {
    Constant(f64),
    Spec(String),
    Points { points: Vec<[f64; 2]> },
}

impl RawHistory {
    /// Convert, with a message naming the problem on failure.
    pub(crate) fn resolve(&self, base: &std::path::Path) -> Result<History, String> {
        match self {
            RawHistory::Constant(v) if v.is_finite() => Ok(History::Constant(*v)),
            RawHistory::Constant(v) => Err(format!("{v} is not finite")),
            RawHistory::Spec(s) => {
                // A relative table path is taken relative to the environment file.
                let spec = match s.strip_prefix("table:") {
                    Some(p) if !std::path::Path::new(p.trim()).is_absolute() => {
                        format!("table:{}", base.join(p.trim()).display())
                    }
                    _ => s.clone(),
                };
                parse_spec(&spec)
                    .map(History::Profile)
                    .map_err(|e| e.to_string())
            }
            RawHistory::Points { points } => {
                let (t, v): (Vec<f64>, Vec<f64>) = points.iter().map(|p| (p[0], p[1])).unzip();
                if t.iter().chain(&v).any(|x| !x.is_finite()) {
                    return Err("table points must be finite".into());
                }
                Table::new(t, v)
                    .map(|t| History::Profile(LoadProfile::Table(t)))
                    .map_err(|e| e.to_string())
            }
        }
    }
}
