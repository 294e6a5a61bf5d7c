//! Truss generators: parametric box trusses and the shipped reference structures, written
//! as URDF with the `creak:` extension (spanning tree and loop closures chosen
//! automatically) or built directly as a [`Structure`](crate::structure::Structure).

mod box_truss;
mod joint_class;
mod layout;
mod reference;
mod strut;

pub use box_truss::{
    box_truss, BoxBoundary, BoxTrussParams, Diagonals, FrameDiagonals, FrictionJointSpec,
    PreloadTarget,
};
pub use joint_class::{ClassJoints, JointClass};
pub use layout::{
    ElementKind, FrictionLimits, LayoutElement, LayoutFrame, LayoutJoint, LayoutNode,
    LayoutSupport, MemberProps, SeatSpec, TrussLayout,
};
pub use reference::{reference_layout, reference_layout_with, REFERENCE_NAMES};
pub use strut::{strut_urdf, StrutEnds, StrutParams};

use crate::fe::FeError;
use crate::structure::StructureError;

/// Errors of the generators.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum GenerateError {
    /// A parameter outside its range.
    #[error("`{parameter}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The parameter.
        parameter: String,
        /// Its value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// A malformed property or joint specification.
    #[error("bad specification `{spec}`: {message}")]
    BadSpec {
        /// The specification text.
        spec: String,
        /// What is wrong.
        message: String,
    },
    /// The layout cannot be written as a tree.
    #[error("layout: {0}")]
    Layout(String),
    /// The generated structure is invalid.
    #[error(transparent)]
    Structure(#[from] StructureError),
    /// An analysis used while generating failed.
    #[error(transparent)]
    Fe(#[from] FeError),
}

/// Parse `key=value,key=value` member properties. Keys: `E` (Pa), `A` (m^2), `d`
/// (solid diameter, m), `cte` (1/K), `rho` (kg/m^3), `I` (m^4), `K` (end fixity),
/// `cp`, `k` (conductivity), `as` (absorptivity), `eps` (emissivity).
pub fn parse_member_props(spec: &str) -> Result<MemberProps, GenerateError> {
    let mut p = MemberProps::default();
    let mut have = (false, false, false, false);
    for (k, v) in key_values(spec)? {
        let bad = |m: &str| GenerateError::BadSpec {
            spec: spec.to_string(),
            message: m.to_string(),
        };
        let x: f64 = v
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| bad(&format!("`{k}` = `{v}` is not a number")))?;
        match k {
            "E" => {
                p.youngs_modulus = x;
                have.0 = true
            }
            "A" => {
                p.area = Some(x);
                have.1 = true
            }
            "d" => {
                p.diameter = Some(x);
                have.1 = true
            }
            "cte" => {
                p.cte = x;
                have.2 = true
            }
            "rho" => {
                p.density = x;
                have.3 = true
            }
            "I" => p.second_moment = Some(x),
            "K" => p.end_fixity = Some(x),
            "cp" => p.thermal.specific_heat = Some(x),
            "k" => p.thermal.conductivity = Some(x),
            "as" => p.thermal.absorptivity = Some(x),
            "eps" => p.thermal.emissivity = Some(x),
            other => {
                return Err(bad(&format!(
                    "unknown key `{other}` (E, A, d, cte, rho, I, K, cp, k, as, eps)"
                )))
            }
        }
    }
    let missing: Vec<&str> = [
        (have.0, "E"),
        (have.1, "A or d"),
        (have.2, "cte"),
        (have.3, "rho"),
    ]
    .iter()
    .filter(|(h, _)| !h)
    .map(|(_, n)| *n)
    .collect();
    if !missing.is_empty() {
        return Err(GenerateError::BadSpec {
            spec: spec.to_string(),
            message: format!("missing {}", missing.join(", ")),
        });
    }
    if p.diameter.is_some() && p.thermal.diameter.is_none() {
        p.thermal.diameter = p.diameter;
    }
    Ok(p)
}

pub(crate) fn key_values(spec: &str) -> Result<Vec<(&str, &str)>, GenerateError> {
    spec.split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|kv| {
            kv.split_once('=')
                .map(|(k, v)| (k.trim(), v.trim()))
                .ok_or_else(|| GenerateError::BadSpec {
                    spec: spec.to_string(),
                    message: format!("`{kv}` is not key=value"),
                })
        })
        .collect()
}
