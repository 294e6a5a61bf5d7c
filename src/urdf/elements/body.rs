//! `<creak:member>` (a strut) and `<creak:cable>` (tension only) on a member link.

use roxmltree::Node as XNode;

use crate::structure::{section_area, BendingSection, FrameDesc, Pretension, Section};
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
    "frame",
    "outer_diameter",
    "wall",
    "segments",
    "shear_modulus",
    "poisson_ratio",
    "torsion_constant",
];

/// Attributes only a frame member (`frame="true"`) takes.
const FRAME_ONLY: &[&str] = &[
    "outer_diameter",
    "wall",
    "segments",
    "shear_modulus",
    "poisson_ratio",
    "torsion_constant",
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
    /// A strut, with its Euler buckling data (I in m^4, K) when given and its frame
    /// data (ends still moment-connected: the compile step sets them from the joints).
    Member {
        /// `(I, K)`.
        buckling: Option<(f64, f64)>,
        /// Frame member data.
        frame: Option<FrameDesc>,
    },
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
    let is_frame = !cable && frame_switch(src, b)?;
    let tube = if is_frame { tube(src, b)? } else { None };
    // The diameter is a file-only input (the builder sees the area it gives).
    let diameter = src.opt_positive(b, item, "diameter", "(0, inf) m")?;
    let area = match (src.opt_f64(b, "area")?, diameter, tube) {
        (_, _, Some(t)) if b.has_attribute("area") || diameter.is_some() => {
            let _ = t;
            return Err(src.conflict(
                b,
                "a tube (`outer_diameter`, `wall`) gives the area: no `area` or `diameter`",
            ));
        }
        // An invalid tube gets a placeholder area: the builder names its dimension.
        (_, _, Some(t)) => section_area(&t)
            .filter(|a| a.is_finite() && *a > 0.0)
            .unwrap_or(1.0),
        (Some(_), Some(_), _) => return Err(src.conflict(b, "give `area` or `diameter`, not both")),
        (Some(a), None, _) => a,
        (None, Some(d), _) => std::f64::consts::PI * d * d / 4.0,
        (None, None, _) => return Err(src.missing(b, "area")),
    };
    let cte = src.req_f64(b, "cte")?;
    let density = src.req_f64(b, "density")?;
    let length = src.opt_f64(b, "length")?;
    // A cable's group defaults to `cable`; a member's is required.
    let group = match (cable, b.attribute("group")) {
        (true, None) => "cable",
        _ => src.req_str(b, "group")?,
    };
    let kind = if cable {
        BodyKind::Cable {
            pretension: pretension(src, b)?,
        }
    } else {
        let frame = if is_frame {
            Some(frame(src, b, diameter, tube)?)
        } else {
            None
        };
        BodyKind::Member {
            buckling: buckling(src, b, diameter, frame.as_ref())?,
            frame,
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

/// `frame="true"` / `"false"` (default false); frame-only attributes need it.
fn frame_switch(src: &Source<'_, '_>, b: XNode<'_, '_>) -> R<bool> {
    let on = match b.attribute("frame").map(str::trim) {
        None | Some("false") => false,
        Some("true") => true,
        Some(_) => return Err(src.invalid(b, "frame", "`true` or `false`")),
    };
    if !on {
        if let Some(a) = FRAME_ONLY.iter().find(|a| b.has_attribute(**a)) {
            return Err(src.conflict(
                b,
                format!("`{a}` is a frame-member attribute: add frame=\"true\""),
            ));
        }
    }
    Ok(on)
}

/// A tube from `outer_diameter` and `wall` (both or neither).
fn tube(src: &Source<'_, '_>, b: XNode<'_, '_>) -> R<Option<BendingSection>> {
    match (src.opt_f64(b, "outer_diameter")?, src.opt_f64(b, "wall")?) {
        (Some(outer_diameter), Some(wall)) => Ok(Some(BendingSection::Tube {
            outer_diameter,
            wall,
        })),
        (None, None) => Ok(None),
        (Some(_), None) => Err(src.missing(b, "wall")),
        (None, Some(_)) => Err(src.missing(b, "outer_diameter")),
    }
}

/// A frame member's section (tube, second moments `"I"` or `"Iy Iz"`, or the solid
/// diameter), segments and torsion data.
fn frame(
    src: &Source<'_, '_>,
    b: XNode<'_, '_>,
    diameter: Option<f64>,
    tube: Option<BendingSection>,
) -> R<FrameDesc> {
    let moments = second_moments(src, b)?;
    let bending = match (tube, moments, diameter) {
        (Some(_), Some(_), _) => {
            return Err(src.conflict(b, "a tube gives its second moment: no `second_moment`"))
        }
        (Some(t), None, _) => t,
        (None, Some([iy, iz]), _) => BendingSection::SecondMoments { iy, iz },
        (None, None, Some(d)) => BendingSection::Solid { diameter: d },
        (None, None, None) => return Err(src.missing(b, "second_moment")),
    };
    let mut f = FrameDesc::new(bending);
    if let Some(n) = src.opt_parse::<usize>(b, "segments", "a whole number of segments")? {
        f = f.segments(n);
    }
    if let Some(g) = src.opt_f64(b, "shear_modulus")? {
        f = f.shear_modulus(g);
    }
    if let Some(nu) = src.opt_f64(b, "poisson_ratio")? {
        f = f.poisson_ratio(nu);
    }
    if let Some(j) = src.opt_f64(b, "torsion_constant")? {
        f = f.torsion_constant(j);
    }
    Ok(f)
}

/// `second_moment` of a frame member: one value (both axes) or `"Iy Iz"`.
fn second_moments(src: &Source<'_, '_>, b: XNode<'_, '_>) -> R<Option<[f64; 2]>> {
    let Some(t) = b.attribute("second_moment") else {
        return Ok(None);
    };
    let v: Vec<f64> = t
        .split_whitespace()
        .map(str::parse::<f64>)
        .collect::<Result<_, _>>()
        .unwrap_or_default();
    match v.as_slice() {
        [i] if i.is_finite() => Ok(Some([*i, *i])),
        [iy, iz] if iy.is_finite() && iz.is_finite() => Ok(Some([*iy, *iz])),
        _ => Err(src.invalid(b, "second_moment", "one or two finite numbers (Iy Iz)")),
    }
}

/// I from `second_moment` (a frame member: the smaller of its two) or a solid round
/// `diameter`; K from `end_fixity` (default 1).
fn buckling(
    src: &Source<'_, '_>,
    b: XNode<'_, '_>,
    diameter: Option<f64>,
    frame: Option<&FrameDesc>,
) -> R<Option<(f64, f64)>> {
    let i = match (frame, src.opt_f64(b, "second_moment")) {
        // An invalid section is the builder's to report (on its dimension).
        (Some(f), _) => f
            .smallest_second_moment()
            .filter(|i| i.is_finite() && *i > 0.0),
        (None, Err(e)) => return Err(e),
        (None, Ok(Some(i))) => Some(i),
        (None, Ok(None)) => diameter.map(|d| std::f64::consts::PI * d.powi(4) / 64.0),
    };
    let kf = src.opt_f64(b, "end_fixity")?;
    match (i, kf) {
        (None, Some(_)) => Err(src.missing(b, "second_moment")),
        (Some(i), kf) => Ok(Some((i, kf.unwrap_or(1.0)))),
        (None, None) => Ok(None),
    }
}
