//! `<creak:friction>` on a prismatic joint: the friction limits and the interface data.

use roxmltree::Node as XNode;

use crate::friction::LawSpec;
use crate::friction::NormalLoad;
use crate::structure::SlipKind;
use crate::urdf::source::{Source, R};

const FRICTION_ATTRS: &[&str] = &[
    "static_force",
    "kinetic_force",
    "kinetic_ratio",
    "mu_static",
    "mu_kinetic",
    "normal_load",
    "interfaces",
    "tangential_stiffness",
    "initial_offset",
    "slipping_members",
    "law",
    "k",
    "sigma0",
    "sigma1",
    "sigma2",
    "vs",
    "alpha",
    "kt",
    "chi",
    "beta",
];

/// Every law parameter attribute (a law takes its own, `LawSpec::parameters`).
const LAW_ATTRS: &[&str] = &[
    "k", "sigma0", "sigma1", "sigma2", "vs", "alpha", "kt", "chi", "beta",
];

/// A friction element's limits (N) and the attributes they came from.
pub(in crate::urdf) struct Friction<'a> {
    /// Fs, N.
    pub static_force: f64,
    /// `static_force` or `mu_static`.
    pub static_attr: &'static str,
    /// Fk, N.
    pub kinetic_force: f64,
    /// `kinetic_force`, `kinetic_ratio` or `mu_kinetic`.
    pub kinetic_attr: &'static str,
    /// Pre-slip stiffness, N/m.
    pub tangential_stiffness: Option<f64>,
    /// Slip offset at the reference state, m.
    pub initial_offset: Option<f64>,
    /// The slider's load path (member link names), when given.
    pub slipping_members: Option<&'a str>,
    /// What slips (axial on a prismatic joint, a seat on a revolute or continuous one).
    pub kind: SlipKind,
    /// Load-dependent limits (seats only, so far).
    pub normal_load: Option<NormalLoad>,
    /// The friction law (`law`, default Coulomb) with its parameters.
    pub law: LawSpec,
}

/// The `law` attribute and the law's parameters: an unknown law, a parameter the law does
/// not take or a missing one is a located error; ranges are checked by the builder (and
/// placed on the attribute).
fn law(src: &Source<'_, '_>, f: XNode<'_, '_>) -> R<LawSpec> {
    let name = f.attribute("law").unwrap_or("coulomb");
    let Some((required, optional)) = LawSpec::parameters(name) else {
        return Err(src.invalid(f, "law", "one of coulomb, jenkins, dahl, lugre, iwan"));
    };
    for a in LAW_ATTRS {
        let known = required.contains(a) || optional.iter().any(|(o, _)| o == a);
        if !known && f.attribute(*a).is_some() {
            return Err(src.conflict(f, format!("`{a}` is not a parameter of law=\"{name}\"")));
        }
    }
    let mut values = Vec::new();
    for a in LAW_ATTRS {
        values.push((*a, src.opt_f64(f, a)?));
    }
    let get = |p: &str| values.iter().find(|(a, _)| *a == p).and_then(|(_, v)| *v);
    match LawSpec::from_parameters(name, get) {
        Some(Ok(spec)) => Ok(spec),
        Some(Err(missing)) => Err(src.missing(f, missing)),
        None => Err(src.invalid(f, "law", "one of coulomb, jenkins, dahl, lugre, iwan")),
    }
}

/// Read a `<creak:friction>` of joint `item`. Coefficients, the normal load, the number of
/// interfaces and the kinetic ratio are file-only inputs and are range-checked here; the
/// builder checks the forces they give.
pub(in crate::urdf) fn friction<'a>(
    src: &Source<'_, '_>,
    f: XNode<'a, '_>,
    item: &str,
) -> R<Friction<'a>> {
    src.check_attrs(f, FRICTION_ATTRS)?;
    let law = law(src, f)?;
    let interfaces = match src.opt_parse::<u32>(f, "interfaces", "a positive integer")? {
        None => 1.0,
        Some(n) if n >= 1 => f64::from(n),
        Some(_) => return Err(src.invalid(f, "interfaces", "a positive integer")),
    };
    let normal = src.opt_positive(f, item, "normal_load", "(0, inf) N")?;
    let need_normal = |attr: &str| -> R<f64> {
        normal.ok_or_else(|| src.conflict(f, format!("`{attr}` needs `normal_load`")))
    };
    let (static_force, static_attr) = match (
        src.opt_f64(f, "static_force")?,
        src.opt_positive(f, item, "mu_static", "(0, inf)")?,
    ) {
        (Some(_), Some(_)) => {
            return Err(src.conflict(f, "give `static_force` or `mu_static`, not both"))
        }
        (Some(v), None) => (v, "static_force"),
        (None, Some(mu)) => (mu * need_normal("mu_static")? * interfaces, "mu_static"),
        (None, None) => return Err(src.missing(f, "static_force")),
    };
    let given: Vec<&'static str> = ["kinetic_force", "kinetic_ratio", "mu_kinetic"]
        .into_iter()
        .filter(|a| f.attribute(*a).is_some())
        .collect();
    if given.len() > 1 {
        return Err(src.conflict(
            f,
            format!(
                "give one of kinetic_force, kinetic_ratio, mu_kinetic (got {})",
                given.join(", ")
            ),
        ));
    }
    if !law.uses_kinetic() {
        if let Some(a) = given.first() {
            return Err(src.conflict(
                f,
                format!("`{a}`: law=\"dahl\" has no kinetic level (Fc is the static force)"),
            ));
        }
    }
    let (kinetic_force, kinetic_attr) = match given.first() {
        None if law.uses_kinetic() => return Err(src.missing(f, "kinetic_force")),
        // Dahl: the one level is the static force.
        None => (static_force, static_attr),
        Some(&"kinetic_force") => (src.req_f64(f, "kinetic_force")?, "kinetic_force"),
        Some(&"kinetic_ratio") => {
            let r = src.req_f64(f, "kinetic_ratio")?;
            let r = src.check_range(f, item, "kinetic_ratio", r, r > 0.0 && r <= 1.0, "(0, 1]")?;
            (r * static_force, "kinetic_ratio")
        }
        Some(_) => {
            let mu = src.req_f64(f, "mu_kinetic")?;
            let mu = src.check_range(f, item, "mu_kinetic", mu, mu > 0.0, "(0, mu_static]")?;
            (mu * need_normal("mu_kinetic")? * interfaces, "mu_kinetic")
        }
    };
    Ok(Friction {
        static_force,
        static_attr,
        kinetic_force,
        kinetic_attr,
        tangential_stiffness: src.opt_f64(f, "tangential_stiffness")?,
        initial_offset: src.opt_f64(f, "initial_offset")?,
        slipping_members: f.attribute("slipping_members"),
        kind: SlipKind::Axial,
        normal_load: None,
        law,
    })
}
