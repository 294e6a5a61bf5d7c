//! What a statics solution says about each friction joint's demand against its limit:
//! the moment through a stuck seat, the normal load through a load-dependent joint, and
//! the load factor at which the demand reaches the (possibly load-dependent) limit.

use nalgebra::Vector3;

use super::model::Model;
use crate::structure::{FrictionJoint, FrictionJointId, SlipKind, Structure};

/// The part of a joint's state a seat or a load-dependent limit adds to its statics
/// result, for the pretension/offset case (`pre`) and the thermal case (`th`) separately.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct SeatParts {
    /// Moment the socket exerts on the slider, N m (zero for an axial joint).
    pub moment_pre: Vector3<f64>,
    pub moment_th: Vector3<f64>,
    /// Normal load through the joint (compressive positive), N.
    pub normal_pre: f64,
    pub normal_th: f64,
}

/// The seat moment of joint `ji` in the equation-space solution `x` with slip rotation
/// `offset` (zero when the seat has no tie: no frame end at its slider, or an axial joint).
pub(crate) fn seat_moment(
    model: &Model<'_>,
    ji: usize,
    x: &[f64],
    offset: &Vector3<f64>,
) -> Vector3<f64> {
    let Some(fp) = &model.frames else {
        return Vector3::zeros();
    };
    fp.seats
        .iter()
        .find(|t| t.joint == ji)
        .map_or_else(Vector3::zeros, |t| {
            t.moment(&fp.node_rotations, &fp.node_rot_eq, x, offset)
        })
}

/// The normal load through joint `j` from member axial forces `force` (tension +):
/// [`FrictionJoint::normal_from_members`] over its slipping members, unit vectors pointing
/// away from the slider.
pub(crate) fn member_normal(
    s: &Structure,
    joint: FrictionJointId,
    j: &FrictionJoint,
    force: &[f64],
) -> f64 {
    let at_slider: Vec<(f64, Vector3<f64>)> = s
        .slider_path(joint)
        .iter()
        .map(|&m| {
            let mem = s.member(m);
            let far = if mem.a == j.slider { mem.b } else { mem.a };
            let d = s.node(far).position - s.node(j.slider).position;
            (force[m.0], d / d.norm())
        })
        .collect();
    j.normal_from_members(&at_slider)
}

/// The demand a joint's limit is compared with: |M| of a ball, |M . axis| of a pin, |F|
/// of an axial joint (`force` its interface force).
pub(crate) fn demand(j: &FrictionJoint, moment: &Vector3<f64>, force: f64) -> f64 {
    match j.kind {
        SlipKind::Ball => moment.norm(),
        SlipKind::Pin => moment.dot(&j.axis).abs(),
        _ => force.abs(),
    }
}

/// Smallest `lambda >= 0` (and largest `lambda <= 0`) at which the demand of the state
/// `pre + lambda th` reaches the joint's limit at its normal load `N_pre + lambda N_th`,
/// for a seat or a load-dependent joint (`None` if it never does). `0` if it already has.
pub(crate) fn seat_slip_factors(
    j: &FrictionJoint,
    p: &SeatParts,
    force_pre: f64,
    force_th: f64,
) -> (Option<f64>, Option<f64>) {
    // Demand vector (1D for a pin or an axial joint).
    let (m0, m1) = match j.kind {
        SlipKind::Ball => (p.moment_pre, p.moment_th),
        SlipKind::Pin => {
            let a = j.axis.into_inner();
            (a * p.moment_pre.dot(&a), a * p.moment_th.dot(&a))
        }
        _ => (
            Vector3::new(force_pre, 0.0, 0.0),
            Vector3::new(force_th, 0.0, 0.0),
        ),
    };
    let limit = |lambda: f64| j.static_limit_at(p.normal_pre + lambda * p.normal_th);
    let over = |lambda: f64| (m0 + m1 * lambda).norm() >= limit(lambda);
    if over(0.0) {
        return (Some(0.0), Some(0.0));
    }
    // |m0 + l m1| = a + l b on the branch where the joint is pressed (a + l b >= 0); the
    // lifted branch (limit 0) is reached where a + l b = 0.
    let a = limit(0.0);
    let b = match j.normal_load {
        Some(n) => n.mu_static * n.arm * p.normal_th,
        None => 0.0,
    };
    let qa = m1.norm_squared() - b * b;
    let qb = 2.0 * (m0.dot(&m1) - a * b);
    let qc = m0.norm_squared() - a * a;
    let mut roots = Vec::new();
    if qa.abs() > 1e-300 {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc >= 0.0 {
            let r = disc.sqrt();
            roots.push((-qb + r) / (2.0 * qa));
            roots.push((-qb - r) / (2.0 * qa));
        }
    } else if qb != 0.0 {
        roots.push(-qc / qb);
    }
    if b != 0.0 {
        roots.push(-a / b);
    }
    let valid: Vec<f64> = roots
        .into_iter()
        .filter(|l| l.is_finite() && a + l * b >= -1e-12 * a.max(1e-300))
        .collect();
    let fwd = valid.iter().copied().filter(|l| *l >= 0.0).reduce(f64::min);
    let rev = valid.iter().copied().filter(|l| *l <= 0.0).reduce(f64::max);
    (fwd, rev)
}
