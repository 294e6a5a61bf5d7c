//! Linear statics under thermal loads, pretension and slip offsets.

use nalgebra::Vector3;

use super::frame_parts::{EndAt, FrameParts};
use super::model::{ElementMask, Model, SINGULAR_PIVOT};
use super::seat_statics::{demand, member_normal, seat_moment, seat_slip_factors, SeatParts};
use super::{describe_mechanism, FeError};
use crate::structure::{CableId, FrictionJointId, MemberId, NodeId, Structure};

/// Temperature changes dT = T - T_ref (K) of every member and cable.
#[derive(Clone, Debug, PartialEq)]
pub struct ThermalLoad {
    /// One per member.
    pub members: Vec<f64>,
    /// One per cable.
    pub cables: Vec<f64>,
    /// The uniform value when the load is uniform (used to express slip in kelvin).
    pub uniform: Option<f64>,
    /// Through-section gradient of every member (K, structure frame, pointing to the hot
    /// face: its component along a section axis is `T(+face) - T(-face)` across that
    /// axis); used by frame members only. Empty: no gradients.
    pub gradients: Vec<Vector3<f64>>,
}

impl ThermalLoad {
    /// The same temperature change `dt` (K) everywhere.
    pub fn uniform(s: &Structure, dt: f64) -> Self {
        Self {
            members: vec![dt; s.members().len()],
            cables: vec![dt; s.cables().len()],
            uniform: Some(dt),
            gradients: Vec::new(),
        }
    }
    /// No temperature change.
    pub fn zero(s: &Structure) -> Self {
        Self::uniform(s, 0.0)
    }
    /// Absolute temperatures (K) of every member and cable.
    pub fn from_temperatures(
        s: &Structure,
        members: &[f64],
        cables: &[f64],
    ) -> Result<Self, FeError> {
        if members.len() != s.members().len() || cables.len() != s.cables().len() {
            return Err(FeError::BadInput {
                parameter: "temperatures",
                message: format!(
                    "expected {} member and {} cable temperatures, got {} and {}",
                    s.members().len(),
                    s.cables().len(),
                    members.len(),
                    cables.len()
                ),
            });
        }
        let t0 = s.reference_temperature();
        Ok(Self {
            members: members.iter().map(|t| t - t0).collect(),
            cables: cables.iter().map(|t| t - t0).collect(),
            uniform: None,
            gradients: Vec::new(),
        })
    }
}

/// Options of a statics run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StaticsOptions {
    /// Slip offset (m, slider minus pin along the axis) of every friction joint; `None`
    /// uses the joints' initial offsets.
    pub slip_offsets: Option<Vec<f64>>,
    /// Leave out cable pretension (thermal response of the bare structure).
    pub no_pretension: bool,
    /// Members removed from the structure (e.g. a slipping path), by index.
    pub removed_members: Vec<MemberId>,
    /// A fixed set of taut cables (true = taut) instead of the tension-only iteration,
    /// e.g. the reference state's set for a linear increment.
    pub taut_cables: Option<Vec<bool>>,
    /// Slip rotation (rad, structure frame; the slider's rotation relative to its pin
    /// node that the seat has taken up by slipping) of every friction joint; axial joints
    /// ignore theirs. `None`: zero. Enters with the pretension and offsets (the `pre` case).
    pub seat_offsets: Option<Vec<Vector3<f64>>>,
}

/// Force in one member.
#[derive(Clone, Debug, PartialEq)]
pub struct MemberResult {
    /// The member.
    pub id: MemberId,
    /// Axial force, N, tension positive.
    pub force: f64,
    /// The part of `force` due to the thermal load alone.
    pub thermal_force: f64,
    /// A frame member's element end forces (local axes, the forces the nodes exert on
    /// each segment: see [`super::FrameElement::end_forces`]), from end a to end b;
    /// empty for an axial member.
    pub end_forces: Vec<super::Vector12>,
}

/// Tension of one cable.
#[derive(Clone, Debug, PartialEq)]
pub struct CableResult {
    /// The cable.
    pub id: CableId,
    /// Tension, N (zero when slack).
    pub tension: f64,
    /// The part due to the thermal load alone (with the final active set).
    pub thermal_tension: f64,
    /// Whether the cable is slack at this load.
    pub slack: bool,
    /// Load factor lambda (load = lambda x applied thermal load) at which the tension
    /// reaches zero, from the linear response with the final active set; None if the
    /// thermal load does not change the tension.
    pub slack_factor: Option<f64>,
}

/// Interface force at one friction joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointResult {
    /// The joint.
    pub id: FrictionJointId,
    /// Interface force along the slip axis, N (acts +F on the slider, -F on the pin).
    pub interface_force: f64,
    /// The part due to the thermal load alone.
    pub thermal_interface_force: f64,
    /// Magnitude of the interface force normal to the axis, N (carried by the joint's rigid
    /// directions).
    pub transverse_force: f64,
    /// Static limit Fs, N (a seat: Ms, N m), at the current normal load for a
    /// load-dependent joint.
    pub static_limit: f64,
    /// Smallest load factor lambda >= 0 at which the demand reaches the limit (0 if
    /// already reached); None if the thermal load never brings it there. The load factor
    /// scales the thermal case; pretension and offsets stay.
    pub slip_factor: Option<f64>,
    /// The same for the reversed load (lambda <= 0).
    pub slip_factor_reverse: Option<f64>,
    /// A seat's moment: what the socket exerts on the slider (N m, structure frame) while
    /// the seat sticks; `None` for an axial joint.
    pub moment: Option<Vector3<f64>>,
    /// The normal load through a seat or a load-dependent joint (compressive positive, N;
    /// a ball: its slipping members' compression, a pin: the force they carry through it,
    /// a load-dependent slider: the force across it); `None` for fixed limits on an axial
    /// joint.
    pub normal_load: Option<f64>,
    /// What the limit is compared with: |F| of an axial joint, |M . axis| of a pin, |M| of
    /// a ball (N or N m).
    pub demand: f64,
}

/// Euler buckling check of one strut with buckling data.
#[derive(Clone, Debug, PartialEq)]
pub struct BucklingCheck {
    /// The member.
    pub id: MemberId,
    /// Euler load pi^2 E I / (K L)^2, N.
    pub euler_load: f64,
    /// Compressive force, N (>= 0).
    pub compression: f64,
    /// compression / euler_load (>= 1 means buckled).
    pub load_ratio: f64,
}

/// Force exerted by the supports on a supported node.
#[derive(Clone, Debug, PartialEq)]
pub struct Reaction {
    /// The node.
    pub node: NodeId,
    /// Force on the node from its fixed DOFs and springs, N.
    pub force: Vector3<f64>,
}

/// Everything a statics run computes.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticsResult {
    /// Member forces, in member order.
    pub members: Vec<MemberResult>,
    /// Cable tensions, in cable order.
    pub cables: Vec<CableResult>,
    /// Interface forces, in joint order.
    pub joints: Vec<JointResult>,
    /// Support reactions, in support order (one per supported node).
    pub reactions: Vec<Reaction>,
    /// Buckling checks of the members with buckling data.
    pub buckling: Vec<BucklingCheck>,
    /// Displacement of every node, m.
    pub displacements: Vec<Vector3<f64>>,
    /// The thermal part of the displacements, m.
    pub thermal_displacements: Vec<Vector3<f64>>,
    /// Rotation of every node, rad (zero at nodes without rotational DOFs: every node of
    /// a truss-only structure).
    pub rotations: Vec<Vector3<f64>>,
    /// Translation of the interior stations of the frame members, m (member by member,
    /// from end a to end b; empty without frame members).
    pub interior_displacements: Vec<Vector3<f64>>,
    /// Active-set iterations used for the cables.
    pub cable_iterations: usize,
    /// The solution in the equations of `Model::new(structure, true)` (translations and
    /// rotations), for energy and mass products.
    pub(crate) solution: Vec<f64>,
}

struct Solution {
    member_force: Vec<f64>,
    cable_force: Vec<f64>,
    u: Vec<Vector3<f64>>,
    /// Equation-space solution.
    x: Vec<f64>,
    /// End forces of every frame element (local).
    frame_forces: Vec<super::Vector12>,
}

/// The checked inputs of a statics run: the slip offsets, the seat offsets, the element
/// mask (removed members, a given taut set) and whether the taut set is fixed.
struct Inputs {
    slips: Vec<f64>,
    seat_offsets: Vec<Vector3<f64>>,
    mask: ElementMask,
    fixed_set: bool,
}

fn checked_inputs(
    s: &Structure,
    load: &ThermalLoad,
    opts: &StaticsOptions,
) -> Result<Inputs, FeError> {
    if load.members.len() != s.members().len() || load.cables.len() != s.cables().len() {
        return Err(FeError::BadInput {
            parameter: "thermal load",
            message: "one temperature change per member and per cable is required".into(),
        });
    }
    if !load.gradients.is_empty() && load.gradients.len() != s.members().len() {
        return Err(FeError::BadInput {
            parameter: "thermal load gradients",
            message: format!(
                "expected none or one per member ({}), got {}",
                s.members().len(),
                load.gradients.len()
            ),
        });
    }
    let nj = s.friction_joints().len();
    let slips: Vec<f64> = match &opts.slip_offsets {
        Some(v) if v.len() != nj => {
            return Err(FeError::BadInput {
                parameter: "slip_offsets",
                message: format!("expected {nj} offsets, got {}", v.len()),
            })
        }
        Some(v) => v.clone(),
        None => s
            .friction_joints()
            .iter()
            .map(|j| j.initial_offset)
            .collect(),
    };
    let seat_offsets = match &opts.seat_offsets {
        Some(v) if v.len() != nj => {
            return Err(FeError::BadInput {
                parameter: "seat_offsets",
                message: format!("expected {nj} seat rotations, got {}", v.len()),
            })
        }
        Some(v) => v.clone(),
        None => vec![Vector3::zeros(); nj],
    };
    let mut mask = ElementMask::all(s);
    for m in &opts.removed_members {
        if m.0 >= mask.members.len() {
            return Err(FeError::BadInput {
                parameter: "removed_members",
                message: format!("member index {} does not exist", m.0),
            });
        }
        mask.members[m.0] = false;
    }
    let fixed_set = match &opts.taut_cables {
        Some(v) if v.len() != s.cables().len() => {
            return Err(FeError::BadInput {
                parameter: "taut_cables",
                message: format!("expected {} flags, got {}", s.cables().len(), v.len()),
            })
        }
        Some(v) => {
            mask.cables = v.clone();
            true
        }
        None => false,
    };
    Ok(Inputs {
        slips,
        seat_offsets,
        mask,
        fixed_set,
    })
}

/// Linear statics: thermal load plus pretension and slip offsets, with tension-only
/// cables (active-set iteration; slack cables carry nothing).
pub fn statics(
    s: &Structure,
    load: &ThermalLoad,
    opts: &StaticsOptions,
) -> Result<StaticsResult, FeError> {
    let Inputs {
        slips,
        seat_offsets,
        mut mask,
        fixed_set,
    } = checked_inputs(s, load, opts)?;
    let model = Model::new(s, true)?;
    let zero_dt = ThermalLoad::zero(s);
    let offsets = model.offsets(&slips);
    let zero_off = vec![Vector3::zeros(); s.nodes().len()];
    let max_iter = 50 + 2 * s.cables().len();
    let mut iterations = 0;
    let (chol, pre, th) = loop {
        iterations += 1;
        let k = model.stiffness(&mask);
        let chol = match k.cholesky(SINGULAR_PIVOT) {
            Ok(c) => c,
            Err(e) => {
                let cause = describe_mechanism(&model, &k, e.equation);
                let slack: Vec<&str> = mask
                    .cables
                    .iter()
                    .enumerate()
                    .filter(|(_, t)| !**t)
                    .map(|(i, _)| s.cables()[i].name.as_str())
                    .collect();
                if slack.is_empty() {
                    return Err(FeError::Structure(cause));
                }
                return Err(FeError::SlackMechanism {
                    slack: slack.len(),
                    example: slack[0].to_string(),
                    cause,
                });
            }
        };
        let pre = solve(
            &model,
            &chol,
            &mask,
            &zero_dt,
            (&offsets, &seat_offsets),
            !opts.no_pretension,
        );
        let zero_seats = vec![Vector3::zeros(); s.friction_joints().len()];
        let th = solve(&model, &chol, &mask, load, (&zero_off, &zero_seats), false);
        // Would-be tension of every cable (slack ones too).
        let mut changed = false;
        for c in 0..s.cables().len() {
            if fixed_set {
                break;
            }
            let t = pre.cable_force[c] + th.cable_force[c];
            let taut = t > 0.0;
            if taut != mask.cables[c] {
                mask.cables[c] = taut;
                changed = true;
            }
        }
        if !changed {
            break (chol, pre, th);
        }
        if iterations >= max_iter {
            return Err(FeError::CablesNotConverged { iterations });
        }
    };
    drop(chol);
    let members = (0..s.members().len())
        .map(|i| MemberResult {
            id: MemberId(i),
            force: if mask.members[i] {
                pre.member_force[i] + th.member_force[i]
            } else {
                0.0
            },
            thermal_force: if mask.members[i] {
                th.member_force[i]
            } else {
                0.0
            },
            end_forces: frame_end_forces(&model, &mask, i, &pre, &th),
        })
        .collect();
    let cables = (0..s.cables().len())
        .map(|i| {
            let active = mask.cables[i];
            let (p, t) = (pre.cable_force[i], th.cable_force[i]);
            CableResult {
                id: CableId(i),
                tension: if active { p + t } else { 0.0 },
                thermal_tension: if active { t } else { 0.0 },
                slack: !active,
                slack_factor: if t != 0.0 { Some(-p / t) } else { None },
            }
        })
        .collect();
    // Element end forces on nodes, total and thermal.
    let node_forces = |sol: &Solution| {
        let mut f = vec![Vector3::zeros(); s.nodes().len()];
        for (ei, e) in model.elements.iter().enumerate() {
            if !model.is_active(&mask, ei) {
                continue;
            }
            let nm = s.members().len();
            let force = if ei < nm {
                sol.member_force[ei]
            } else {
                sol.cable_force[ei - nm]
            };
            if model.is_frame(ei) {
                continue;
            }
            f[e.a] += e.n * force;
            f[e.b] -= e.n * force;
        }
        frame_node_forces(&model, &mask, sol, &mut f);
        f
    };
    let f_pre = node_forces(&pre);
    let f_th = node_forces(&th);
    let joints = joint_results(&model, (&f_pre, &f_th), (&pre, &th), &seat_offsets);
    let reactions = reactions(&model, &f_pre, &f_th);
    let buckling = buckling_checks(s, &mask, &pre, &th);
    let displacements = pre.u.iter().zip(&th.u).map(|(a, b)| a + b).collect();
    let x: Vec<f64> = pre.x.iter().zip(&th.x).map(|(a, b)| a + b).collect();
    let rotations = model.node_rotations(&x);
    let interior_displacements = model.interior_displacements(&x);
    Ok(StaticsResult {
        members,
        cables,
        joints,
        reactions,
        buckling,
        displacements,
        thermal_displacements: th.u,
        rotations,
        interior_displacements,
        cable_iterations: iterations,
        solution: x,
    })
}

/// The force the supports exert on each supported node (once per node).
fn reactions(model: &Model<'_>, f_pre: &[Vector3<f64>], f_th: &[Vector3<f64>]) -> Vec<Reaction> {
    let s = model.structure();
    let mut reactions = Vec::new();
    let mut done = std::collections::BTreeSet::new();
    for sp in s.supports() {
        if !done.insert(sp.node.0) {
            continue;
        }
        let mut r = Vector3::zeros();
        for x in 0..s.nodes().len() {
            if model.master[x] == sp.node.0 {
                r -= f_pre[x] + f_th[x];
            }
        }
        reactions.push(Reaction {
            node: sp.node,
            force: r,
        });
    }
    reactions
}

/// The Euler check of every member with buckling data.
fn buckling_checks(
    s: &Structure,
    mask: &ElementMask,
    pre: &Solution,
    th: &Solution,
) -> Vec<BucklingCheck> {
    let mut buckling = Vec::new();
    for (i, m) in s.members().iter().enumerate() {
        if let Some(pcr) = m.euler_load() {
            let f = if mask.members[i] {
                pre.member_force[i] + th.member_force[i]
            } else {
                0.0
            };
            let c = (-f).max(0.0);
            buckling.push(BucklingCheck {
                id: MemberId(i),
                euler_load: pcr,
                compression: c,
                load_ratio: c / pcr,
            });
        }
    }
    buckling
}

/// The interface force (and a seat's moment and normal load) of every friction joint from
/// the element end forces on the nodes (`f`: pretension case, thermal case) and the two
/// solutions.
fn joint_results(
    model: &Model<'_>,
    (f_pre, f_th): (&[Vector3<f64>], &[Vector3<f64>]),
    (pre, th): (&Solution, &Solution),
    seat_offsets: &[Vector3<f64>],
) -> Vec<JointResult> {
    let s = model.structure();
    let mut joints = Vec::with_capacity(s.friction_joints().len());
    for (ji, j) in s.friction_joints().iter().enumerate() {
        // Nodes carried by this joint: the slider and everything hanging from it.
        let mut fp = Vector3::zeros();
        let mut ft = Vector3::zeros();
        for x in 0..s.nodes().len() {
            if model.chain[x].contains(&ji) {
                fp -= f_pre[x];
                ft -= f_th[x];
            }
        }
        let e = j.axis.into_inner();
        let (f0, f1) = (fp.dot(&e), ft.dot(&e));
        let ftot = fp + ft;
        let fax = ftot.dot(&e);
        let transverse = (ftot - e * fax).norm();
        let id = FrictionJointId(ji);
        if !j.kind.is_rotation() && j.normal_load.is_none() {
            let fs = j.static_force;
            let (fwd, rev) = slip_factors(f0, f1, fs);
            joints.push(JointResult {
                id,
                interface_force: fax,
                thermal_interface_force: f1,
                transverse_force: transverse,
                static_limit: fs,
                slip_factor: fwd,
                slip_factor_reverse: rev,
                moment: None,
                normal_load: None,
                demand: fax.abs(),
            });
            continue;
        }
        let parts = if j.kind.is_rotation() {
            SeatParts {
                moment_pre: seat_moment(model, ji, &pre.x, &seat_offsets[ji]),
                moment_th: seat_moment(model, ji, &th.x, &Vector3::zeros()),
                normal_pre: member_normal(s, id, j, &pre.member_force),
                normal_th: member_normal(s, id, j, &th.member_force),
            }
        } else {
            // A load-dependent slider: the force across it (linearised in the load factor
            // through the pretension case's transverse force).
            let n_pre = (fp - e * f0).norm();
            SeatParts {
                normal_pre: n_pre,
                normal_th: transverse - n_pre,
                ..Default::default()
            }
        };
        let moment = parts.moment_pre + parts.moment_th;
        let normal = parts.normal_pre + parts.normal_th;
        let (fwd, rev) = seat_slip_factors(j, &parts, f0, f1);
        joints.push(JointResult {
            id,
            interface_force: fax,
            thermal_interface_force: f1,
            transverse_force: transverse,
            static_limit: j.static_limit_at(normal),
            slip_factor: fwd,
            slip_factor_reverse: rev,
            moment: j.kind.is_rotation().then_some(moment),
            normal_load: Some(normal),
            demand: demand(j, &moment, fax),
        });
    }
    joints
}

/// The end forces of frame member `i` (pretension/offset case plus thermal case).
fn frame_end_forces(
    model: &Model<'_>,
    mask: &ElementMask,
    i: usize,
    pre: &Solution,
    th: &Solution,
) -> Vec<super::Vector12> {
    match &model.frames {
        Some(fp) if mask.members[i] => fp.member_elements[i]
            .clone()
            .map(|e| pre.frame_forces[e] + th.frame_forces[e])
            .collect(),
        _ => Vec::new(),
    }
}

/// Add the forces the frame elements exert on the structure nodes.
fn frame_node_forces(
    model: &Model<'_>,
    mask: &ElementMask,
    sol: &Solution,
    f: &mut [Vector3<f64>],
) {
    let Some(fp) = &model.frames else { return };
    for (e, el) in fp.elements.iter().enumerate() {
        if !mask.members[fp.element_member[e]] {
            continue;
        }
        let rt = el.rotation().transpose();
        let fe = &sol.frame_forces[e];
        for (k, at) in fp.ends[e].iter().enumerate() {
            if let EndAt::Node(node) = at {
                let local = Vector3::new(fe[6 * k], fe[6 * k + 1], fe[6 * k + 2]);
                f[*node] -= rt * local;
            }
        }
    }
}

/// The thermal state of frame element `e` under `load`.
fn element_thermal(fp: &FrameParts, load: &ThermalLoad, e: usize) -> super::FrameThermal {
    let m = fp.element_member[e];
    let g = load
        .gradients
        .get(m)
        .copied()
        .unwrap_or_else(Vector3::zeros);
    fp.thermal(e, load.members[m], &g)
}

/// Load factors at which F0 + lambda F1 reaches +-Fs: (smallest lambda >= 0, largest
/// lambda <= 0).
fn slip_factors(f0: f64, f1: f64, fs: f64) -> (Option<f64>, Option<f64>) {
    if f0.abs() >= fs {
        return (Some(0.0), Some(0.0));
    }
    if f1 == 0.0 {
        return (None, None);
    }
    let a = (fs - f0) / f1;
    let b = (-fs - f0) / f1;
    (Some(a.max(b)), Some(a.min(b)))
}

/// Solve one load case with a fixed active set: thermal strains, slip offsets and
/// (optionally) pretension.
fn solve(
    model: &Model<'_>,
    chol: &super::SkylineCholesky,
    mask: &ElementMask,
    load: &ThermalLoad,
    (offsets, seat_offsets): (&[Vector3<f64>], &[Vector3<f64>]),
    pretension: bool,
) -> Solution {
    let s = model.structure();
    let nm = s.members().len();
    // Free elongation (what the element would take with no force) minus imposed offsets.
    let c: Vec<f64> = model
        .elements
        .iter()
        .enumerate()
        .map(|(ei, e)| {
            let (cte, l, dt, pre) = if ei < nm {
                let m = &s.members()[ei];
                (m.section.cte, m.length, load.members[ei], 0.0)
            } else {
                let cb = &s.cables()[ei - nm];
                let p = if pretension {
                    cb.preload_elongation()
                } else {
                    0.0
                };
                (cb.section.cte, cb.length, load.cables[ei - nm], p)
            };
            e.n.dot(&(offsets[e.b] - offsets[e.a])) - (cte * dt * l - pre)
        })
        .collect();
    let mut rhs = vec![0.0; model.equations()];
    for (ei, e) in model.elements.iter().enumerate() {
        if !model.is_active(mask, ei) || c[ei] == 0.0 || model.is_frame(ei) {
            continue;
        }
        let f = e.n * (e.k * c[ei]);
        model.scatter(&mut rhs, e.a, &f);
        model.scatter(&mut rhs, e.b, &(-f));
    }
    let zero = vec![0.0; model.equations()];
    if let Some(fp) = &model.frames {
        for (e, el) in fp.elements.iter().enumerate() {
            if !mask.members[fp.element_member[e]] {
                continue;
            }
            let t = element_thermal(fp, load, e);
            let u_off = fp.element_displacements(e, &model.eq, &zero, offsets);
            let f = el.thermal_load(&t) - el.stiffness() * u_off;
            fp.scatter(e, &model.eq, &f, &mut rhs);
        }
        for tie in &fp.seats {
            if mask.seat_held(tie.joint) {
                tie.scatter_offset(
                    &fp.node_rotations,
                    &fp.node_rot_eq,
                    &seat_offsets[tie.joint],
                    &mut rhs,
                );
            }
        }
    }
    chol.solve_in_place(&mut rhs);
    let u = model.node_displacements(&rhs, offsets);
    let mut frame_forces = Vec::new();
    if let Some(fp) = &model.frames {
        for (e, el) in fp.elements.iter().enumerate() {
            let t = element_thermal(fp, load, e);
            let ue = fp.element_displacements(e, &model.eq, &rhs, offsets);
            frame_forces.push(el.end_forces(&ue, &t));
        }
    }
    let mut member_force = vec![0.0; nm];
    let mut cable_force = vec![0.0; s.cables().len()];
    for (ei, e) in model.elements.iter().enumerate() {
        // Elongation from nodal displacements (offsets included) minus the free elongation.
        let free = c[ei] - e.n.dot(&(offsets[e.b] - offsets[e.a]));
        let elong = e.n.dot(&(u[e.b] - u[e.a]));
        let f = e.k * (elong + free);
        if ei < nm {
            member_force[ei] = match &model.frames {
                // A frame member's axial force (tension +) from its first segment.
                Some(fp) if model.is_frame(ei) => frame_forces[fp.member_elements[ei].start][6],
                _ => f,
            };
        } else {
            cable_force[ei - nm] = f;
        }
    }
    Solution {
        member_force,
        cable_force,
        u,
        x: rhs,
        frame_forces,
    }
}
