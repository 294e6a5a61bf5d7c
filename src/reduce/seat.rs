//! Reduce a seat (a pin in a clevis, a ball in a socket) of a frame structure to a
//! rotational creak element: x1 the socket's rotation, x2 the slider's (the member end
//! turning in the seat), both about the slip direction `d`, stiffnesses in N m/rad, masses
//! in kg m^2, the interface "force" the moment the socket exerts on the slider (N m).
//!
//! Everything comes from `fe`'s linear statics of the stuck structure (seats held by
//! their ties, [`crate::fe::SEAT_PENALTY`]):
//!
//! * the slip direction `d`: a pin's axis; for a ball, the direction of the moment the
//!   reduction's load puts on the stuck seat (its isotropic limit then sees the same
//!   magnitude; the element slides along that direction only);
//! * a unit slip rotation of the seat about `d` (its rest angle offset): the moment it
//!   puts through the seat, `k_eff = M . d` per radian, and the rotations it gives the
//!   socket `a_P` and the slider `a_S` about `d`. The moment pair `M` on the two sides
//!   defines their stiffnesses `k2 = k_eff / a_S` (the slider's members) and
//!   `k1 = -k_eff / a_P` (everything holding the socket; infinite when the socket is held
//!   rigidly, e.g. clamped to the base: then the element is a single DOF, the slider on
//!   `k2`). `1/k1 + 1/k2 = 1/k_eff` up to the tie's `1/SEAT_PENALTY`. For a slider whose
//!   members' far ends are fixed this is the creak element's split exactly;
//! * the free thermal rotations `x1t`, `x2t`: the stuck thermal state plus the slip that
//!   frees the seat's moment about `d` (`s* = -M_th . d / k_eff`), so that
//!   `k1 k2 / (k1 + k2) (x1t - x2t)` is the stuck seat's thermal moment about `d`;
//! * the limits at the normal load of the reference state (`mu_s N r`, `mu_k N r` with
//!   the preload; fixed limits as given), and the normal load's change per unit load: the
//!   element's limit is fixed, the load factors of first slip use the load-dependent one
//!   (`fe`'s slip factors);
//! * the inertias `m1`, `m2`: Rayleigh-Ritz of the unit-slip shape with `fe`'s consistent
//!   mass (as `creak modes`: torsion included, the sections' bending rotary inertia left
//!   out), split at the seat: the slider's members and the slider node's own mass are
//!   side 2, everything else (cables included) side 1; each side's kinetic energy over
//!   the square of its rotation about `d`.

use nalgebra::Vector3;

use crate::fe::{
    self, ElementMask, FeError, MassModel, StaticsOptions, StaticsResult, ThermalLoad,
};
use crate::structure::{FrictionJointId, MemberId, SlipKind, Structure};

/// Trial slip rotation (rad): the statics are linear with the cables held in their taut
/// set, so its size only sets the round-off of the per-radian response.
const TRIAL_SLIP: f64 = 1e-3;

/// A socket whose rotation per radian of slip is below this fraction of the slider's is
/// held rigidly (k1 infinite).
const RIGID_SOCKET: f64 = 1e-12;

/// The rotational creak-element parameters of one seat (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct SeatElementParams {
    /// The seat.
    pub joint: FrictionJointId,
    /// `pin` or `ball`.
    pub kind: SlipKind,
    /// Unit slip direction `d` (structure frame).
    pub direction: [f64; 3],
    /// Socket-side stiffness k1, N m/rad (infinite: the socket is held rigidly).
    pub k1: f64,
    /// Slider-side stiffness k2, N m/rad.
    pub k2: f64,
    /// `k1 k2 / (k1 + k2)`, N m/rad: the moment through the stuck seat per radian of slip.
    pub k_series: f64,
    /// kappa = k2 / k1 (0 for a rigid socket).
    pub kappa: f64,
    /// Free thermal rotation of the socket about `d` per load, rad.
    pub x1t: f64,
    /// Free thermal rotation of the slider about `d` per load, rad.
    pub x2t: f64,
    /// alpha_r = x2t / x1t (NaN when x1t = 0).
    pub alpha_r: f64,
    /// Normal load through the seat at the reference state (compression +, N; the
    /// preload not included); 0 for fixed limits.
    pub normal_load: f64,
    /// Change of the normal load per unit load, N.
    pub normal_load_per_load: f64,
    /// Static moment limit at the reference normal load, N m.
    pub ms: f64,
    /// Kinetic moment limit at the reference normal load, N m.
    pub mk: f64,
    /// fk = Mk / Ms.
    pub fk: f64,
    /// Socket-side inertia, kg m^2 (NaN for a rigid socket).
    pub m1: f64,
    /// Slider-side inertia, kg m^2.
    pub m2: f64,
    /// sqrt(k1 / m1), rad/s (NaN for a rigid socket).
    pub omega1: f64,
    /// sqrt(k2 / m2), rad/s: the slider side's Rayleigh frequency.
    pub omega2: f64,
    /// Moment about `d` on the stuck seat at the reference state (pretension, offsets), N m.
    pub reference_moment: f64,
    /// The element's stuck moment per load, `k_series (x1t - x2t)`, N m.
    pub element_moment: f64,
    /// The full FE model's stuck thermal moment about `d` per load, N m.
    pub fe_moment: f64,
    /// Load factor (>= 0) of first slip with the load-dependent limit, from `fe`'s statics;
    /// infinite if the load never brings the seat to its limit.
    pub critical_load_factor: f64,
    /// The same for the reversed load (<= 0).
    pub critical_load_factor_reverse: f64,
}

/// A seat's moment about `d` and the socket and slider rotations about it in statics `r`.
fn about(r: &StaticsResult, ji: usize, pin: usize, slider: usize, d: &Vector3<f64>) -> [f64; 3] {
    let m = r.joints[ji].moment.unwrap_or_default();
    [
        m.dot(d),
        r.rotations[pin].dot(d),
        r.rotations[slider].dot(d),
    ]
}

/// The seat `joint` of `s` and its slip direction under the thermal moment `m_th` (or the
/// reference moment `m_ref` when the load puts none on it).
fn slip_direction(
    s: &Structure,
    ji: usize,
    m_th: Vector3<f64>,
    m_ref: Vector3<f64>,
) -> Result<Vector3<f64>, FeError> {
    let j = &s.friction_joints()[ji];
    if j.kind == SlipKind::Pin {
        return Ok(j.axis.into_inner());
    }
    [m_th, m_ref]
        .into_iter()
        .find(|m| m.norm() > 0.0)
        .map(|m| m / m.norm())
        .ok_or_else(|| FeError::BadInput {
            parameter: "load",
            message: format!(
                "the load puts no moment on ball seat `{}` and neither does the reference state: a ball's slip direction is its moment's (give a load that bends its members)",
                j.name
            ),
        })
}

/// Kinetic-energy weights `(side 1, side 2)`, `x^T M x`, of the statics `r` with `fe`'s
/// consistent mass: side 2 the slider's members and the slider node's own mass, side 1
/// everything else.
fn side_inertia(
    s: &Structure,
    r: &StaticsResult,
    path: &[MemberId],
    slider: usize,
) -> Result<(f64, f64), FeError> {
    let model = fe::Model::new(s, true)?;
    let mut slider_side = ElementMask::all(s);
    slider_side.cables.fill(false);
    for (i, on) in slider_side.members.iter_mut().enumerate() {
        *on = path.contains(&MemberId(i));
    }
    for (x, on) in slider_side.node_masses.iter_mut().enumerate() {
        *on = x == slider;
    }
    let mut socket_side = ElementMask::all(s);
    for (i, on) in socket_side.members.iter_mut().enumerate() {
        *on = !slider_side.members[i];
    }
    socket_side.node_masses[slider] = false;
    let weight = |mask: &ElementMask| {
        let m = model.mass(mask, MassModel::Consistent);
        let mx = m.mul_vec(&r.solution);
        r.solution.iter().zip(&mx).map(|(a, b)| a * b).sum::<f64>()
    };
    Ok((weight(&socket_side), weight(&slider_side)))
}

/// The seat `joint` of `s`, checked to be one a frame member holds.
fn seat_joint(s: &Structure, joint: FrictionJointId) -> Result<usize, FeError> {
    let j = super::joint_of(s, joint)?;
    if !j.kind.is_rotation() {
        return Err(FeError::BadInput {
            parameter: "joint",
            message: format!(
                "joint `{}` is an axial joint: reduce it with `reduce::reduce`",
                j.name
            ),
        });
    }
    let held = s.slider_path(joint).iter().any(|m| s.member(*m).is_frame());
    if !held {
        return Err(FeError::BadInput {
            parameter: "joint",
            message: format!(
                "seat `{}` has no frame member at its slider `{}`: nothing bends to load it in rotation",
                j.name,
                s.node(j.slider).name
            ),
        });
    }
    Ok(joint.0)
}

/// The reference state's statics (pretension, offsets) and the options of the linear
/// solves about it: no pretension, no slip offsets, the reference's taut cable set held.
fn linear_statics(s: &Structure) -> Result<(StaticsResult, StaticsOptions), FeError> {
    let reference = fe::statics(s, &ThermalLoad::zero(s), &StaticsOptions::default())?;
    let taut: Vec<bool> = reference.cables.iter().map(|c| !c.slack).collect();
    let linear = StaticsOptions {
        no_pretension: true,
        slip_offsets: Some(vec![0.0; s.friction_joints().len()]),
        taut_cables: Some(taut),
        ..Default::default()
    };
    Ok((reference, linear))
}

/// A seat's response to thermal loads about a fixed slip direction `d`, with the cables
/// held in the reference state's taut set: the linear part of [`reduce_seat`], for
/// influence coefficients (one statics per load, the unit slip solved once).
#[derive(Clone, Debug)]
pub struct SeatInfluence {
    ji: usize,
    pin: usize,
    slider: usize,
    d: Vector3<f64>,
    linear: StaticsOptions,
    /// The unit slip's statics (per `TRIAL_SLIP`).
    unit: StaticsResult,
    /// Moment, socket and slider rotations about `d` per radian of slip.
    per_slip: [f64; 3],
}

impl SeatInfluence {
    /// The influence of seat `joint` of `s` about the unit direction `direction`
    /// (structure frame; a pin's is its axis).
    pub fn new(
        s: &Structure,
        joint: FrictionJointId,
        direction: [f64; 3],
    ) -> Result<Self, FeError> {
        Self::with_linear(s, joint, direction, linear_statics(s)?.1)
    }

    /// [`SeatInfluence::new`] with the linear solves' options already known.
    fn with_linear(
        s: &Structure,
        joint: FrictionJointId,
        direction: [f64; 3],
        linear: StaticsOptions,
    ) -> Result<Self, FeError> {
        let ji = seat_joint(s, joint)?;
        let j = &s.friction_joints()[ji];
        let d = Vector3::from(direction);
        if !(d.iter().all(|x| x.is_finite()) && (d.norm() - 1.0).abs() < 1e-9) {
            return Err(FeError::BadInput {
                parameter: "direction",
                message: format!(
                    "the slip direction of seat `{}` must be a unit vector, got {direction:?}",
                    j.name
                ),
            });
        }
        let nj = s.friction_joints().len();
        let zero = ThermalLoad::zero(s);
        let mut offsets = vec![Vector3::zeros(); nj];
        offsets[ji] = d * TRIAL_SLIP;
        let unit = fe::statics(
            s,
            &zero,
            &StaticsOptions {
                seat_offsets: Some(offsets),
                ..linear.clone()
            },
        )?;
        let (pin, slider) = (j.pin.0, j.slider.0);
        let per_slip = about(&unit, ji, pin, slider, &d).map(|v| v / TRIAL_SLIP);
        let [m_unit, _, s_unit] = per_slip;
        if !(m_unit > 0.0 && m_unit.is_finite() && s_unit > 0.0) {
            return Err(FeError::BadInput {
                parameter: "joint",
                message: format!(
                    "seat `{}` carries no moment when it slips about ({:.6}, {:.6}, {:.6}) (moment {m_unit:.6e} N m/rad): its slider turns freely",
                    j.name, d.x, d.y, d.z
                ),
            });
        }
        Ok(Self {
            ji,
            pin,
            slider,
            d,
            linear,
            unit,
            per_slip,
        })
    }

    /// The free thermal rotations `x1t`, `x2t` (rad) of the socket and the slider about
    /// `d` under `load`, the stuck seat's thermal moment about `d` (N m) and the change of
    /// its normal load (compression +, N): `[x1t, x2t, moment, normal]`.
    pub fn rotations(&self, s: &Structure, load: &ThermalLoad) -> Result<[f64; 4], FeError> {
        let th = fe::statics(s, load, &self.linear)?;
        Ok(self.rotations_of(&th))
    }

    fn rotations_of(&self, th: &StaticsResult) -> [f64; 4] {
        let [m_unit, p_unit, s_unit] = self.per_slip;
        let [m_th, p_th, s_th] = about(th, self.ji, self.pin, self.slider, &self.d);
        let free = -m_th / m_unit;
        let normal = th.joints[self.ji].normal_load.unwrap_or(0.0);
        [p_th + free * p_unit, s_th + free * s_unit, m_th, normal]
    }
}

/// Reduce seat `joint` of `s` to rotational creak-element parameters under `load`
/// (default: uniform 1 K).
pub fn reduce_seat(
    s: &Structure,
    joint: FrictionJointId,
    load: Option<&ThermalLoad>,
) -> Result<SeatElementParams, FeError> {
    reduce_seat_with_influence(s, joint, load).map(|(p, _)| p)
}

/// [`reduce_seat`] with the seat's [`SeatInfluence`] about the element's slip direction
/// (its unit slip solved once, for influence coefficients of other loads).
pub fn reduce_seat_with_influence(
    s: &Structure,
    joint: FrictionJointId,
    load: Option<&ThermalLoad>,
) -> Result<(SeatElementParams, SeatInfluence), FeError> {
    let ji = seat_joint(s, joint)?;
    let j = &s.friction_joints()[ji];
    let uniform = ThermalLoad::uniform(s, 1.0);
    let load = load.unwrap_or(&uniform);
    // Reference state (pretension, offsets): its taut set is held in every solve below.
    let (reference, linear) = linear_statics(s)?;
    let th = fe::statics(s, load, &linear)?;
    let m_ref = reference.joints[ji].moment.unwrap_or_default();
    let d = slip_direction(s, ji, th.joints[ji].moment.unwrap_or_default(), m_ref)?;
    let influence = SeatInfluence::with_linear(s, joint, [d.x, d.y, d.z], linear.clone())?;
    let [m_unit, p_unit, s_unit] = influence.per_slip;
    let k2 = m_unit / s_unit;
    // The socket turns against the slider (p_unit < 0); at round-off of the slider's
    // rotation it is held rigidly.
    let k1 = if p_unit.abs() <= RIGID_SOCKET * s_unit {
        f64::INFINITY
    } else if p_unit < 0.0 {
        -m_unit / p_unit
    } else {
        return Err(FeError::BadInput {
            parameter: "joint",
            message: format!(
                "the socket of seat `{}` turns with its slider when the seat slips ({p_unit:.6e} against {s_unit:.6e} rad per rad): the structure couples the two sides, a creak element's split into socket and slider does not apply",
                j.name
            ),
        });
    };
    let k_series = if k1.is_finite() {
        k1 * k2 / (k1 + k2)
    } else {
        k2
    };
    // Free thermal rotations: the stuck state plus the slip that frees the moment about d.
    let [x1t, x2t, m_th, _] = influence.rotations_of(&th);
    let unit = &influence.unit;
    // Inertias from the unit-slip shape.
    let path = s.slider_path(joint);
    let (t1, t2) = side_inertia(s, unit, &path, j.slider.0)?;
    let scale = TRIAL_SLIP * TRIAL_SLIP;
    let m2 = t2 / scale / (s_unit * s_unit);
    let m1 = if k1.is_finite() {
        t1 / scale / (p_unit * p_unit)
    } else {
        f64::NAN
    };
    // Limits at the reference normal load; the load factors with the load-dependent one.
    let normal = reference.joints[ji].normal_load.unwrap_or(0.0);
    let normal_th = th.joints[ji].normal_load.unwrap_or(0.0);
    let (ms, mk) = (j.static_limit_at(normal), j.kinetic_limit_at(normal));
    let loaded = fe::statics(s, load, &StaticsOptions::default())?;
    let jr = &loaded.joints[ji];
    let params = SeatElementParams {
        joint,
        kind: j.kind,
        direction: [d.x, d.y, d.z],
        k1,
        k2,
        k_series,
        kappa: k2 / k1,
        x1t,
        x2t,
        alpha_r: if x1t != 0.0 { x2t / x1t } else { f64::NAN },
        normal_load: normal,
        normal_load_per_load: normal_th,
        ms,
        mk,
        fk: mk / ms,
        m1,
        m2,
        omega1: (k1 / m1).sqrt(),
        omega2: (k2 / m2).sqrt(),
        reference_moment: m_ref.dot(&d),
        element_moment: k_series * (x1t - x2t),
        fe_moment: m_th,
        critical_load_factor: jr.slip_factor.unwrap_or(f64::INFINITY),
        critical_load_factor_reverse: jr.slip_factor_reverse.unwrap_or(f64::NEG_INFINITY),
    };
    Ok((params, influence))
}
