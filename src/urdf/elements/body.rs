//! `<creak:member>` (a strut) and `<creak:cable>` (tension only) on a member link.

use roxmltree::Node as XNode;

use crate::structure::{Pretension, Section};
use crate::urdf::source::{Source, R};

const MEMBER_ATTRS: &[&str] = &[
    "group",
    "youngs_modulus",
    "area",
    "diameter",
    "cte",
    "density",
    "length",
    "second_moment",
    "end_fixity",
];
const CABLE_ATTRS: &[&str] = &[
    "group",
    "youngs_modulus",
    "area",
    "diameter",
    "cte",
    "density",
    "length",
    "pretension",
    "rest_length",
];

/// What is particular to a strut or a cable.
pub(in crate::urdf) enum BodyKind {
    /// A strut, with its Euler buckling data (I in m^4, K) when given.
    Member { buckling: Option<(f64, f64)> },
    /// A cable, with its preload when given.
    Cable { pretension: Option<Pretension> },
}

/// A member's or cable's section and data.
pub(in crate::urdf) struct Body<'a> {
    /// E, A, alpha, rho.
    pub section: Section,
    /// Group label.
    pub group: &'a str,
    /// Declared length, m.
    pub length: Option<f64>,
    /// Strut or cable data.
    pub kind: BodyKind,
}

/// Read a `<creak:member>` (`cable` false) or `<creak:cable>` of link `item`.
pub(in crate::urdf) fn body<'a>(
    src: &Source<'_, '_>,
    b: XNode<'a, '_>,
    item: &str,
    cable: bool,
) -> R<Body<'a>> {
    src.check_attrs(b, if cable { CABLE_ATTRS } else { MEMBER_ATTRS })?;
    let e = src.req_f64(b, "youngs_modulus")?;
    // The diameter is a file-only input (the builder sees the area it gives).
    let diameter = src.opt_positive(b, item, "diameter", "(0, inf) m")?;
    let area = match (src.opt_f64(b, "area")?, diameter) {
        (Some(_), Some(_)) => return Err(src.conflict(b, "give `area` or `diameter`, not both")),
        (Some(a), None) => a,
        (None, Some(d)) => std::f64::consts::PI * d * d / 4.0,
        (None, None) => return Err(src.missing(b, "area")),
    };
    let cte = src.req_f64(b, "cte")?;
    let density = src.req_f64(b, "density")?;
    let length = src.opt_f64(b, "length")?;
    let group = src.req_str(b, "group")?;
    let kind = if cable {
        BodyKind::Cable {
            pretension: pretension(src, b)?,
        }
    } else {
        BodyKind::Member {
            buckling: buckling(src, b, diameter)?,
        }
    };
    Ok(Body {
        section: Section::new(e, area, cte, density),
        group,
        length,
        kind,
    })
}

/// `pretension` or `rest_length`, not both.
fn pretension(src: &Source<'_, '_>, b: XNode<'_, '_>) -> R<Option<Pretension>> {
    match (
        src.opt_f64(b, "pretension")?,
        src.opt_f64(b, "rest_length")?,
    ) {
        (Some(_), Some(_)) => Err(src.conflict(b, "give `pretension` or `rest_length`, not both")),
        (Some(p), None) => Ok(Some(Pretension::Force(p))),
        (None, Some(r)) => Ok(Some(Pretension::RestLength(r))),
        (None, None) => Ok(None),
    }
}

/// I from `second_moment` or a solid round `diameter`; K from `end_fixity` (default 1).
fn buckling(
    src: &Source<'_, '_>,
    b: XNode<'_, '_>,
    diameter: Option<f64>,
) -> R<Option<(f64, f64)>> {
    let i = match src.opt_f64(b, "second_moment")? {
        Some(i) => Some(i),
        None => diameter.map(|d| std::f64::consts::PI * d.powi(4) / 64.0),
    };
    let kf = src.opt_f64(b, "end_fixity")?;
    match (i, kf) {
        (None, Some(_)) => Err(src.missing(b, "second_moment")),
        (Some(i), kf) => Ok(Some((i, kf.unwrap_or(1.0)))),
        (None, None) => Ok(None),
    }
}
