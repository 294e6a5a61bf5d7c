//! `--vary PATH=DIST` specs.

use super::distribution::{Args, Distribution};
use super::SweepError;

/// One `--vary` spec: which parameters (a path pattern) and how they are drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct VarySpec {
    /// The spec as written (it names the spec in messages and in the plan).
    pub text: String,
    /// The parameter path pattern (`joints.*.static_force`).
    pub path: String,
    /// The distribution.
    pub distribution: Distribution,
    /// `shared`: one draw for every parameter the pattern matches (else one each).
    pub shared: bool,
}

impl std::str::FromStr for VarySpec {
    type Err = SweepError;

    fn from_str(text: &str) -> Result<Self, SweepError> {
        VarySpec::parse(text)
    }
}

impl VarySpec {
    /// Parse `PATH=NAME(ARGS)` (see the module documentation of [`crate::sweep`]).
    pub fn parse(text: &str) -> Result<Self, SweepError> {
        let spec = text.trim();
        let bad = |message: String| SweepError::Spec {
            spec: spec.to_string(),
            message,
        };
        let (path, dist) = spec
            .split_once('=')
            .ok_or_else(|| bad("expected PATH=DISTRIBUTION(ARGS)".into()))?;
        let path = path.trim();
        if path.is_empty()
            || path
                .chars()
                .any(|c| c.is_whitespace() || matches!(c, '(' | ')' | ',' | '"'))
        {
            return Err(bad(format!("`{path}` is not a parameter path")));
        }
        let dist = dist.trim();
        let (name, rest) = dist
            .split_once('(')
            .ok_or_else(|| bad(format!("`{dist}`: expected NAME(ARGS)")))?;
        let inner = rest
            .strip_suffix(')')
            .ok_or_else(|| bad(format!("`{dist}`: missing the closing `)`")))?;
        let mut args = Args {
            positional: Vec::new(),
            named: Vec::new(),
        };
        let mut shared = false;
        for part in inner.split(',').map(str::trim) {
            if part.is_empty() {
                return Err(bad(format!("`{dist}`: empty argument")));
            }
            if part == "shared" {
                shared = true;
                continue;
            }
            let number = |s: &str| {
                s.trim()
                    .parse::<f64>()
                    .map_err(|_| bad(format!("`{}` is not a number", s.trim())))
            };
            match part.split_once('=') {
                Some((k, v)) => {
                    let k = k.trim();
                    if args.named.iter().any(|(n, _)| *n == k) {
                        return Err(bad(format!("`{k}` given twice")));
                    }
                    args.named.push((k, number(v)?));
                }
                None => args.positional.push(number(part)?),
            }
        }
        let distribution = Distribution::from_args(name.trim(), &args).map_err(bad)?;
        distribution
            .validate()
            .map_err(|(parameter, value, range)| SweepError::SpecRange {
                spec: spec.to_string(),
                parameter,
                value,
                range,
            })?;
        Ok(Self {
            text: spec.to_string(),
            path: path.to_string(),
            distribution,
            shared,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grammar() {
        let s = VarySpec::parse("joints.*.static_force=lognormal(sigma=0.2)").unwrap();
        assert_eq!(s.path, "joints.*.static_force");
        assert_eq!(s.distribution, Distribution::LogNormal { sigma: 0.2 });
        let s = VarySpec::parse(" joints.j.kinetic_ratio = uniform(0.85, 0.98) ").unwrap();
        assert_eq!(s.distribution, Distribution::Uniform { lo: 0.85, hi: 0.98 });
        let s = VarySpec::parse("members.group:cable.pretension=normal(rel=0.05, shared)").unwrap();
        assert!(s.shared);
        assert_eq!(s.distribution, Distribution::NormalRelative { rel: 0.05 });
        let s = VarySpec::parse("x.y=normal(mean=1, sd=2)").unwrap();
        assert_eq!(s.distribution, Distribution::Normal { mean: 1.0, sd: 2.0 });
    }

    #[test]
    fn errors_name_the_spec() {
        for (spec, needle) in [
            ("a.b=lognormal(sigma=-0.2)", "`sigma` = -0.2"),
            ("a.b=uniform(2, 1)", "`hi` = 1"),
            ("a.b=normal(rel=0)", "`rel` = 0"),
            ("a.b=gamma(1)", "unknown distribution `gamma`"),
            (
                "a.b=uniform(1)",
                "expected uniform(lo, hi) or uniform(rel=R)",
            ),
            ("a.b", "expected PATH=DISTRIBUTION(ARGS)"),
            ("a.b=normal(rel=x)", "`x` is not a number"),
            ("a.b=normal(rel=0.1", "closing"),
        ] {
            let e = VarySpec::parse(spec).unwrap_err().to_string();
            assert!(e.contains(spec.trim()) && e.contains(needle), "{spec}: {e}");
        }
    }
}
