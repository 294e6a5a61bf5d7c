//! `<creak:friction>` on a revolute or continuous joint: a seat that slips in rotation
//! (a pin in a clevis, or with `seat="ball"` a ball in a spherical socket).

use roxmltree::Node as XNode;

use super::friction::Friction;
use crate::friction::NormalLoad;
use crate::structure::SlipKind;
use crate::urdf::source::{Source, R};

const SEAT_ATTRS: &[&str] = &[
    "seat",
    "static_moment",
    "kinetic_moment",
    "kinetic_ratio",
    "mu_static",
    "mu_kinetic",
    "radius",
    "contact_half_angle",
    "normal_load",
    "preload",
    "tangential_stiffness",
    "slipping_members",
];

/// The seat's kind from `seat` (default `pin`).
fn kind(src: &Source<'_, '_>, f: XNode<'_, '_>) -> R<SlipKind> {
    match f.attribute("seat") {
        None | Some("pin") => Ok(SlipKind::Pin),
        Some("ball") => Ok(SlipKind::Ball),
        Some(_) => Err(src.invalid(f, "seat", "`pin` or `ball`")),
    }
}

/// The effective radius `r` or `r sin(theta)` (m), when `radius` is given.
fn effective_radius(src: &Source<'_, '_>, f: XNode<'_, '_>, item: &str) -> R<Option<f64>> {
    let r = src.opt_positive(f, item, "radius", "(0, inf) m")?;
    let half = match src.opt_f64(f, "contact_half_angle")? {
        None => None,
        Some(t) => Some(src.check_range(
            f,
            item,
            "contact_half_angle",
            t,
            t > 0.0 && t <= std::f64::consts::FRAC_PI_2,
            "(0, pi/2] rad",
        )?),
    };
    match (r, half) {
        (None, Some(_)) => Err(src.conflict(f, "`contact_half_angle` needs `radius`")),
        (r, half) => Ok(r.map(|r| r * half.map_or(1.0, f64::sin))),
    }
}

/// The one kinetic attribute given (of `kinetic_moment`, `kinetic_ratio`, `mu_kinetic`).
fn kinetic_attr(src: &Source<'_, '_>, f: XNode<'_, '_>) -> R<&'static str> {
    let given: Vec<&'static str> = ["kinetic_moment", "kinetic_ratio", "mu_kinetic"]
        .into_iter()
        .filter(|a| f.attribute(*a).is_some())
        .collect();
    if given.len() > 1 {
        return Err(src.conflict(
            f,
            format!(
                "give one of kinetic_moment, kinetic_ratio, mu_kinetic (got {})",
                given.join(", ")
            ),
        ));
    }
    given
        .first()
        .copied()
        .ok_or_else(|| src.missing(f, "mu_kinetic"))
}

/// Read the `<creak:friction>` of seat joint `item`. With `mu_static` and `radius` but no
/// `normal_load` the limits follow the load through the seat (`mu N_eff r_eff`,
/// `N_eff = N + preload`); with `normal_load` (or `static_moment`) they are fixed moments.
pub(in crate::urdf) fn seat<'a>(
    src: &Source<'_, '_>,
    f: XNode<'a, '_>,
    item: &str,
) -> R<Friction<'a>> {
    for force in [
        "static_force",
        "kinetic_force",
        "interfaces",
        "initial_offset",
    ] {
        if f.attribute(force).is_some() {
            return Err(src.conflict(
                f,
                format!("`{force}` is not a seat attribute: a seat on a revolute or continuous joint slips in rotation (static_moment, or mu_static with radius)"),
            ));
        }
    }
    src.check_attrs(f, SEAT_ATTRS)?;
    let kind = kind(src, f)?;
    let radius = effective_radius(src, f, item)?;
    let normal = src.opt_positive(f, item, "normal_load", "(0, inf) N")?;
    let preload = match src.opt_f64(f, "preload")? {
        None => None,
        Some(p) => Some(src.check_range(f, item, "preload", p, p >= 0.0, "[0, inf) N")?),
    };
    let mu_s = src.opt_positive(f, item, "mu_static", "(0, inf)")?;
    let k_attr = kinetic_attr(src, f)?;
    let kinetic_value = src.req_f64(f, k_attr)?;
    let need_radius = || radius.ok_or_else(|| src.conflict(f, "`mu_static` needs `radius`"));
    let (static_moment, static_attr, normal_load) = match (src.opt_f64(f, "static_moment")?, mu_s) {
        (Some(_), Some(_)) => {
            return Err(src.conflict(f, "give `static_moment` or `mu_static`, not both"))
        }
        (None, None) => return Err(src.missing(f, "mu_static")),
        (Some(m), None) => (m, "static_moment", None),
        (None, Some(mu)) => match normal {
            Some(n) => (mu * n * need_radius()?, "mu_static", None),
            None => {
                let mu_k = match k_attr {
                    "mu_kinetic" => src.check_range(
                        f,
                        item,
                        "mu_kinetic",
                        kinetic_value,
                        kinetic_value > 0.0 && kinetic_value <= mu,
                        "(0, mu_static]",
                    )?,
                    "kinetic_ratio" => {
                        mu * src.check_range(
                            f,
                            item,
                            "kinetic_ratio",
                            kinetic_value,
                            kinetic_value > 0.0 && kinetic_value <= 1.0,
                            "(0, 1]",
                        )?
                    }
                    _ => return Err(src.conflict(f, "load-dependent limits (mu_static without normal_load) take mu_kinetic or kinetic_ratio, not kinetic_moment")),
                };
                let r = need_radius()?;
                let p = preload.unwrap_or(0.0);
                let dep = NormalLoad::new(mu, mu_k, r, p)
                    .map_err(|_| src.invalid(f, "mu_kinetic", "a value in (0, mu_static]"))?;
                (dep.static_limit(0.0), "mu_static", Some(dep))
            }
        },
    };
    if preload.is_some() && normal_load.is_none() {
        return Err(src.conflict(
            f,
            "`preload` applies to load-dependent limits (mu_static and radius without normal_load)",
        ));
    }
    let kinetic_moment = match (k_attr, normal_load) {
        (_, Some(d)) => d.kinetic_limit(0.0),
        ("kinetic_moment", None) => kinetic_value,
        ("kinetic_ratio", None) => {
            let r = kinetic_value;
            src.check_range(f, item, "kinetic_ratio", r, r > 0.0 && r <= 1.0, "(0, 1]")?
                * static_moment
        }
        _ => {
            let (Some(n), Some(r)) = (normal, radius) else {
                return Err(src.conflict(
                    f,
                    "`mu_kinetic` with a fixed limit needs `normal_load` and `radius`",
                ));
            };
            let mu = kinetic_value;
            src.check_range(f, item, "mu_kinetic", mu, mu > 0.0, "(0, mu_static]")? * n * r
        }
    };
    Ok(Friction {
        static_force: static_moment,
        static_attr,
        kinetic_force: kinetic_moment,
        kinetic_attr: k_attr,
        tangential_stiffness: src.opt_f64(f, "tangential_stiffness")?,
        initial_offset: None,
        slipping_members: f.attribute("slipping_members"),
        kind,
        normal_load,
        // Seats are Coulomb (rigid) with fixed or load-dependent limits.
        law: crate::friction::LawSpec::Coulomb,
    })
}
