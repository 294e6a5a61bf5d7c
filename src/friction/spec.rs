//! Which friction law a joint of a structure carries: the law's own parameters, with the
//! joint's static and kinetic limits supplying the force levels.

use super::{Coulomb, Dahl, FrictionError, FrictionLaw, Iwan, Jenkins, LuGre};

/// A joint's friction law, as a URDF `<creak:friction law=...>` or a run file gives it.
///
/// The force levels come from the joint's limits `Fs`, `Fk` (`static_force`,
/// `kinetic_force` or their coefficients): Coulomb and Jenkins use both; Dahl's `Fc` is
/// `Fs`; LuGre's static level is `Fs` and its Coulomb level `Fc` is `Fk`; Iwan's macroslip
/// force `F_S` is `Fs` and its kinetic ratio `Fk / Fs`. The variants hold the rest
/// (`docs/friction-laws.md` gives each law's equations and ranges).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "law", rename_all = "snake_case", deny_unknown_fields)]
#[non_exhaustive]
pub enum LawSpec {
    /// Rigid Coulomb friction (the default).
    #[default]
    Coulomb,
    /// A Coulomb slider behind a spring of stiffness `k` (N/m).
    Jenkins {
        /// Spring stiffness, N/m.
        k: f64,
    },
    /// Dahl's law with rest stiffness `sigma0` (N/m) and exponent `alpha`.
    Dahl {
        /// Rest stiffness, N/m.
        sigma0: f64,
        /// Shape exponent in (0, 10].
        #[serde(default = "one")]
        alpha: f64,
    },
    /// LuGre with bristle stiffness `sigma0`, damping `sigma1`, viscous `sigma2` and
    /// Stribeck velocity `vs`.
    Lugre {
        /// Bristle stiffness, N/m.
        sigma0: f64,
        /// Bristle damping, N s/m.
        #[serde(default)]
        sigma1: f64,
        /// Viscous coefficient, N s/m.
        #[serde(default)]
        sigma2: f64,
        /// Stribeck velocity, m/s.
        vs: f64,
    },
    /// Segalman's four-parameter Iwan model with joint stiffness `kt`, density exponent
    /// `chi` and macroslip share `beta`.
    Iwan {
        /// Joint stiffness K_T, N/m.
        kt: f64,
        /// Density exponent in (-1, 0].
        chi: f64,
        /// Share of the macroslip element, >= 0.
        beta: f64,
    },
}

/// A law's parameter names beyond the force levels: the required ones, and the optional
/// ones with their defaults.
pub type LawParameters = (&'static [&'static str], &'static [(&'static str, f64)]);

fn one() -> f64 {
    1.0
}

impl LawSpec {
    /// The law's short name (`coulomb`, `jenkins`, `dahl`, `lugre`, `iwan`).
    pub fn name(&self) -> &'static str {
        match self {
            LawSpec::Coulomb => "coulomb",
            LawSpec::Jenkins { .. } => "jenkins",
            LawSpec::Dahl { .. } => "dahl",
            LawSpec::Lugre { .. } => "lugre",
            LawSpec::Iwan { .. } => "iwan",
        }
    }

    /// Every law name, in the order of the variants.
    pub const NAMES: [&'static str; 5] = ["coulomb", "jenkins", "dahl", "lugre", "iwan"];

    /// The parameters of law `name` beyond the force levels: the required ones and the
    /// optional ones with their defaults (`None` for an unknown name).
    pub fn parameters(name: &str) -> Option<LawParameters> {
        Some(match name {
            "coulomb" => (&[], &[]),
            "jenkins" => (&["k"], &[]),
            "dahl" => (&["sigma0"], &[("alpha", 1.0)]),
            "lugre" => (&["sigma0", "vs"], &[("sigma1", 0.0), ("sigma2", 0.0)]),
            "iwan" => (&["kt", "chi", "beta"], &[]),
            _ => return None,
        })
    }

    /// The law `name` from its parameters (`get` answers a parameter's value, `None`
    /// where it is not given; optional ones take their defaults). `None` for an unknown
    /// name; a missing required parameter is `Err(name)`.
    pub fn from_parameters(
        name: &str,
        get: impl Fn(&str) -> Option<f64>,
    ) -> Option<Result<Self, &'static str>> {
        let (required, optional) = Self::parameters(name)?;
        if let Some(missing) = required.iter().find(|p| get(p).is_none()) {
            return Some(Err(missing));
        }
        let v = |p: &str| {
            get(p).unwrap_or_else(|| {
                optional
                    .iter()
                    .find(|(o, _)| *o == p)
                    .map_or(f64::NAN, |(_, d)| *d)
            })
        };
        Some(Ok(match name {
            "coulomb" => LawSpec::Coulomb,
            "jenkins" => LawSpec::Jenkins { k: v("k") },
            "dahl" => LawSpec::Dahl {
                sigma0: v("sigma0"),
                alpha: v("alpha"),
            },
            "lugre" => LawSpec::Lugre {
                sigma0: v("sigma0"),
                sigma1: v("sigma1"),
                sigma2: v("sigma2"),
                vs: v("vs"),
            },
            _ => LawSpec::Iwan {
                kt: v("kt"),
                chi: v("chi"),
                beta: v("beta"),
            },
        }))
    }

    /// `true` for the laws with presliding (all but Coulomb).
    pub fn is_compliant(&self) -> bool {
        !matches!(self, LawSpec::Coulomb)
    }

    /// Whether the law uses a kinetic level (`Fk`) at all: Dahl has none.
    pub fn uses_kinetic(&self) -> bool {
        !matches!(self, LawSpec::Dahl { .. })
    }

    /// The law with static limit `fs` and kinetic limit `fk` (N). Out-of-range parameters
    /// are [`FrictionError::OutOfRange`] naming the parameter (`fs`, `fk`/`fc` for the
    /// levels).
    pub fn build(&self, fs: f64, fk: f64) -> Result<Box<dyn FrictionLaw>, FrictionError> {
        Ok(match *self {
            LawSpec::Coulomb => Box::new(Coulomb::new(fs, fk)?),
            LawSpec::Jenkins { k } => Box::new(Jenkins::new(Coulomb::new(fs, fk)?, k)?),
            LawSpec::Dahl { sigma0, alpha } => Box::new(Dahl::new(fs, sigma0, alpha)?),
            LawSpec::Lugre {
                sigma0,
                sigma1,
                sigma2,
                vs,
            } => Box::new(LuGre::new(fs, fk, sigma0, sigma1, sigma2, vs)?),
            LawSpec::Iwan { kt, chi, beta } => {
                Box::new(Iwan::new(fs, kt, chi, beta)?.with_kinetic_ratio((fk / fs).min(1.0))?)
            }
        })
    }

    /// The law's parameters beyond the force levels, `(name, value)`.
    pub fn values(&self) -> Vec<(&'static str, f64)> {
        match *self {
            LawSpec::Coulomb => vec![],
            LawSpec::Jenkins { k } => vec![("k", k)],
            LawSpec::Dahl { sigma0, alpha } => vec![("sigma0", sigma0), ("alpha", alpha)],
            LawSpec::Lugre {
                sigma0,
                sigma1,
                sigma2,
                vs,
            } => vec![
                ("sigma0", sigma0),
                ("sigma1", sigma1),
                ("sigma2", sigma2),
                ("vs", vs),
            ],
            LawSpec::Iwan { kt, chi, beta } => vec![("kt", kt), ("chi", chi), ("beta", beta)],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn from_parameters_takes_defaults_and_names_the_missing_one() {
        let get = |p: &str| match p {
            "sigma0" => Some(1e5),
            "vs" => Some(1e-3),
            _ => None,
        };
        let s = LawSpec::from_parameters("lugre", get).unwrap().unwrap();
        assert_eq!(
            s,
            LawSpec::Lugre {
                sigma0: 1e5,
                sigma1: 0.0,
                sigma2: 0.0,
                vs: 1e-3
            }
        );
        assert_eq!(LawSpec::from_parameters("iwan", get).unwrap(), Err("kt"));
        assert!(LawSpec::from_parameters("stribeck", get).is_none());
    }

    #[test]
    fn build_checks_each_law_and_coulomb_is_the_old_law() {
        let c = LawSpec::Coulomb.build(10.0, 8.0).unwrap();
        assert_eq!((c.static_limit(), c.kinetic_limit()), (10.0, 8.0));
        let bad = LawSpec::Iwan {
            kt: 1e6,
            chi: 0.5,
            beta: 0.1,
        };
        match bad.build(10.0, 10.0) {
            Err(FrictionError::OutOfRange { parameter, .. }) => assert_eq!(parameter, "chi"),
            other => panic!("{other:?}"),
        }
        let lugre = LawSpec::Lugre {
            sigma0: 1e5,
            sigma1: 0.0,
            sigma2: 0.0,
            vs: 1e-3,
        };
        assert!(lugre.build(10.0, 12.0).is_err());
        assert!(LawSpec::Jenkins { k: -1.0 }.build(10.0, 8.0).is_err());
        let iwan = LawSpec::Iwan {
            kt: 1e6,
            chi: -0.5,
            beta: 0.1,
        }
        .build(10.0, 9.0)
        .unwrap();
        assert_eq!(iwan.kinetic_limit(), 9.0);
    }
}
