//! Quasi-static seat slips and the modal content of the moment they release.
//!
//! [`relax_seats`]: a seat whose demand reaches its static limit (`mu_s N r`) slips along
//! its moment (a ball; a pin about its axis) until the moment has fallen to the kinetic
//! limit at the new normal load (the Coulomb drop of a creak event); seats are relaxed
//! one at a time, the most overloaded first, until none is over its static limit. Each
//! slip is exact for the linear model: the moment and the normal load are affine in the
//! slip angle (two solves per slip).
//!
//! [`seat_release_response`]: a slip is a step in the seat's rest angle (the seat sticks
//! again at once, at the new angle): the structure starts from its old equilibrium and
//! rings about the new one, `u(t) = u_1 + sum_n phi_n (phi_n^T M (u_0 - u_1)) cos(w_n t)`.
//! With `K (u_1 - u_0) = F`, `F = k B^T theta` the load of the slip rotation `theta` on the
//! tie, mode `n`'s acceleration is `Gamma_n phi_n cos(w_n t)`, `Gamma_n = phi_n^T F`
//! (mass-normalised `phi_n`): an undamped, instantaneous slip. The amplitude per mode at
//! chosen nodes says which frequencies a sensor there sees.

use nalgebra::Vector3;

use super::model::Model;
use super::statics::{statics, StaticsOptions, StaticsResult, ThermalLoad};
use super::{FeError, Modes};
use crate::structure::{FrictionJointId, NodeId, SlipKind, Structure};

/// The trial slip (rad) whose response gives a seat's moment per radian of slip (the
/// response is linear with the cables held in their taut set: the size only sets the
/// round-off of the difference).
const TRIAL_SLIP: f64 = 1e-3;

/// Largest number of seat slips in one relaxation.
pub const MAX_SEAT_SLIPS: usize = 10_000;

/// One quasi-static seat slip.
#[derive(Clone, Debug, PartialEq)]
pub struct SeatSlip {
    /// The seat.
    pub joint: FrictionJointId,
    /// The slip rotation taken (rad, structure frame).
    pub rotation: Vector3<f64>,
    /// Demand (|M| of a ball, |M . axis| of a pin) before the slip, N m.
    pub demand_before: f64,
    /// Demand after the slip (the kinetic limit), N m.
    pub demand_after: f64,
    /// Static limit before the slip, N m.
    pub static_limit: f64,
    /// Kinetic limit at the normal load after the slip, N m.
    pub kinetic_limit: f64,
    /// Normal load before the slip, N.
    pub normal_load: f64,
    /// The moment the seat stops carrying (before minus after), N m.
    pub released_moment: Vector3<f64>,
    /// Strain energy the drop frees beyond the friction work, `(M_before - M_after) theta
    /// / 2`, J: what the event can radiate.
    pub energy: f64,
}

/// The projection of a moment on what a seat's limit sees.
fn project(kind: SlipKind, axis: &Vector3<f64>, m: &Vector3<f64>) -> Vector3<f64> {
    match kind {
        SlipKind::Pin => axis * m.dot(axis),
        _ => *m,
    }
}

/// Relax every seat over its static limit under `load` (pretension and the current
/// offsets in `opts`); the slip rotations are added to `opts.seat_offsets`. Returns the
/// final statics and the slips in the order they happened.
pub fn relax_seats(
    s: &Structure,
    load: &ThermalLoad,
    opts: &mut StaticsOptions,
) -> Result<(StaticsResult, Vec<SeatSlip>), FeError> {
    let nj = s.friction_joints().len();
    let mut offsets = opts
        .seat_offsets
        .take()
        .unwrap_or_else(|| vec![Vector3::zeros(); nj]);
    let mut slips = Vec::new();
    loop {
        opts.seat_offsets = Some(offsets.clone());
        let r = statics(s, load, opts)?;
        let worst = r
            .joints
            .iter()
            .enumerate()
            .filter(|(ji, j)| {
                s.friction_joints()[*ji].kind.is_rotation()
                    && j.moment.is_some()
                    && j.demand > j.static_limit
            })
            .max_by(|a, b| {
                (a.1.demand / a.1.static_limit).total_cmp(&(b.1.demand / b.1.static_limit))
            })
            .map(|(ji, _)| ji);
        let Some(ji) = worst else {
            return Ok((r, slips));
        };
        if slips.len() >= MAX_SEAT_SLIPS {
            return Err(FeError::BadInput {
                parameter: "seat slips",
                message: format!(
                    "more than {MAX_SEAT_SLIPS} quasi-static slips in one relaxation (seat `{}` keeps slipping: is its kinetic limit above the moment it can shed?)",
                    s.friction_joints()[ji].name
                ),
            });
        }
        let slip = slip_one(s, load, opts, &mut offsets, &r, ji)?;
        slips.push(slip);
    }
}

/// Slip seat `ji` of state `r` along its moment until the demand equals the kinetic limit.
fn slip_one(
    s: &Structure,
    load: &ThermalLoad,
    opts: &mut StaticsOptions,
    offsets: &mut [Vector3<f64>],
    r: &StaticsResult,
    ji: usize,
) -> Result<SeatSlip, FeError> {
    let j = &s.friction_joints()[ji];
    let axis = j.axis.into_inner();
    let res = &r.joints[ji];
    let m0 = res.moment.unwrap_or_default();
    let n0 = res.normal_load.unwrap_or(0.0);
    let pm0 = project(j.kind, &axis, &m0);
    // The socket holds the slider with `m0`; the members drive it the other way: the
    // seat slips against `m0` (the direction that sheds it).
    let dir = -pm0 / pm0.norm();
    // The response to a small trial slip along `dir`, cables held in the current taut
    // set (the response is then linear: the slope per radian is exact).
    let mut trial = offsets.to_vec();
    trial[ji] += dir * TRIAL_SLIP;
    let mut trial_opts = opts.clone();
    trial_opts.seat_offsets = Some(trial);
    trial_opts.taut_cables = Some(r.cables.iter().map(|c| !c.slack).collect());
    let r1 = statics(s, load, &trial_opts)?;
    let m1 = r1.joints[ji].moment.unwrap_or_default();
    let n1 = r1.joints[ji].normal_load.unwrap_or(0.0);
    // Per radian of slip.
    let g = project(j.kind, &axis, &(m0 - m1)) / TRIAL_SLIP;
    let dm_per_rad = (m0 - m1) / TRIAL_SLIP;
    let dn = (n1 - n0) / TRIAL_SLIP;
    // |pm0 - d g| = mu_k r (n0 + d dn + preload): the smallest d > 0.
    let (mk0, kslope) = match j.normal_load {
        Some(nl) => (j.kinetic_limit_at(n0), nl.mu_kinetic * nl.arm * dn),
        None => (j.kinetic_force, 0.0),
    };
    let qa = g.norm_squared() - kslope * kslope;
    let qb = -2.0 * (pm0.dot(&g) + mk0 * kslope);
    let qc = pm0.norm_squared() - mk0 * mk0;
    let disc = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
    let d = [(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)]
        .into_iter()
        .filter(|d| d.is_finite() && *d > 0.0)
        .reduce(f64::min)
        .ok_or_else(|| FeError::BadInput {
            parameter: "seat slip",
            message: format!(
                "seat `{}` cannot shed its moment by slipping (moment {:.6e} N m, kinetic limit {:.6e} N m, its stiffness against the slip {:.6e} N m/rad)",
                j.name,
                pm0.norm(),
                mk0,
                -g.dot(&dir)
            ),
        })?;
    offsets[ji] += dir * d;
    let after = pm0 - g * d;
    let demand_after = after.norm();
    Ok(SeatSlip {
        joint: FrictionJointId(ji),
        rotation: dir * d,
        demand_before: res.demand,
        demand_after,
        static_limit: res.static_limit,
        kinetic_limit: j.kinetic_limit_at(n0 + d * dn),
        normal_load: n0,
        released_moment: dm_per_rad * d,
        energy: 0.5 * (res.demand - demand_after) * d,
    })
}

/// One mode's share of a seat release.
#[derive(Clone, Debug, PartialEq)]
pub struct ReleaseMode {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// `Gamma = phi^T F`, with `phi` the mass-normalised mode (kg^-1/2) and `F` the load of
    /// the slip on the seat's tie: the mode's acceleration is `Gamma phi`.
    pub participation: f64,
    /// Acceleration amplitude of this mode at the chosen nodes (root sum of squares over
    /// their translations), m/s^2.
    pub acceleration: f64,
}

/// The modal content of slip rotation `rotation` (rad) at seat `joint`, seen at `nodes`:
/// one entry per mode of `modes` (computed on the same structure, seats stuck).
pub fn seat_release_response(
    s: &Structure,
    modes: &Modes,
    joint: FrictionJointId,
    rotation: &Vector3<f64>,
    nodes: &[NodeId],
) -> Result<Vec<ReleaseMode>, FeError> {
    let model = Model::new(s, false)?;
    let fp = model.frames.as_ref().ok_or_else(|| FeError::BadInput {
        parameter: "joint",
        message: "a seat release needs frame members (a seat's moment)".into(),
    })?;
    let tie = fp
        .seats
        .iter()
        .find(|t| t.joint == joint.0)
        .ok_or_else(|| FeError::BadInput {
            parameter: "joint",
            message: format!(
                "joint `{}` is not a seat held by a frame member",
                s.friction_joints()
                    .get(joint.0)
                    .map_or("?", |j| j.name.as_str())
            ),
        })?;
    let cols = tie.columns(&fp.node_rotations, &fp.node_rot_eq);
    let mut out = Vec::with_capacity(modes.modes.len());
    for m in &modes.modes {
        if m.q.len() != model.equations() {
            return Err(FeError::BadInput {
                parameter: "modes",
                message: "the modes were computed on another structure".into(),
            });
        }
        let gamma: f64 = tie.k
            * cols
                .iter()
                .map(|(q, d)| m.q[*q] * d.dot(rotation))
                .sum::<f64>();
        let mut sq = 0.0;
        for node in nodes {
            for axis in 0..3 {
                if let Some(eq) = model.equation(*node, axis) {
                    sq += (gamma * m.q[eq]).powi(2);
                }
            }
        }
        out.push(ReleaseMode {
            frequency_hz: m.frequency_hz,
            participation: gamma,
            acceleration: sq.sqrt(),
        });
    }
    Ok(out)
}
