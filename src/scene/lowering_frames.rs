//! Lowering a structure's frame members and seats (mirrors `fe`'s mapping, see
//! `src/fe/frame_parts.rs`): which nodes rotate, how each frame end joins its node, the
//! chains, and the seats with their normal-load sources.

use super::beam_chain::{BeamChainSpec, ChainEnd};
use super::frame_member::{FrameEndJoint, SceneFrame};
use super::seat_joint::SeatKind;
use super::seat_model::{SceneSeat, SeatNormal};
use super::SceneError;
use crate::friction::{Coulomb, FrictionLaw, LawSpec};
use crate::structure::{EndConnection, MemberId, SlipKind, Structure};

/// Which nodes rotate: `(needed, fixed)` per node, the rotation axes a frame end or seat
/// needs (all three: rapier bodies rotate as a whole) and those a support fixes.
pub(crate) fn node_rotation_needs(s: &Structure) -> (Vec<bool>, Vec<[bool; 3]>) {
    let n = s.nodes().len();
    let mut need = vec![false; n];
    for m in s.members() {
        let Some(f) = &m.frame else { continue };
        for (end, node) in [(0, m.a), (1, m.b)] {
            if !matches!(f.ends[end], EndConnection::Ball) {
                need[node.0] = true;
            }
        }
    }
    for j in s.friction_joints() {
        if j.kind.is_rotation() && need[j.slider.0] {
            need[j.pin.0] = true;
        }
    }
    let mut fixed = vec![[false; 3]; n];
    for sp in s.supports() {
        for (f, r) in fixed[sp.node.0].iter_mut().zip(sp.rotations.as_array()) {
            *f |= r;
        }
    }
    (need, fixed)
}

/// How end `end` of frame member `m` joins its node (`ground`: the node is a ground anchor).
fn end_joint(c: &EndConnection, ground: bool) -> FrameEndJoint {
    match c {
        EndConnection::Pinned { axis } => FrameEndJoint::Pinned {
            axis: [axis.x, axis.y, axis.z],
        },
        EndConnection::Ball => FrameEndJoint::Ball,
        _ if ground => FrameEndJoint::Clamped,
        _ => FrameEndJoint::Merged,
    }
}

/// The scene frame of structure member `i` (a frame member), `ground[node]` telling which
/// nodes are ground anchors, with stiffness-proportional damping `beta`.
pub(crate) fn scene_frame(
    s: &Structure,
    i: usize,
    ground: &[bool],
    beta: f64,
) -> Result<Option<SceneFrame>, SceneError> {
    let m = &s.members()[i];
    let Some(f) = &m.frame else { return Ok(None) };
    let ends = [
        end_joint(&f.ends[0], ground[m.a.0]),
        end_joint(&f.ends[1], ground[m.b.0]),
    ];
    let chain_end = |e: FrameEndJoint| match e {
        FrameEndJoint::Clamped => ChainEnd::Clamped,
        _ => ChainEnd::Free,
    };
    let p = |n: crate::structure::NodeId| {
        let x = s.node(n).position;
        [x.x, x.y, x.z]
    };
    let chain = BeamChainSpec::new(p(m.a), p(m.b), f.section)
        .segments(f.segments)
        .ends(chain_end(ends[0]), chain_end(ends[1]))
        .stiffness_damping(beta)
        .build()
        .map_err(|e| SceneError::BadTopology {
            element: format!("member `{}`", m.name),
            message: e.to_string(),
        })?;
    Ok(Some(SceneFrame {
        a: m.a,
        b: m.b,
        chain,
        ends,
        channel: i,
    }))
}

/// The scene seat of structure joint `ji` (a pin or ball seat). `frame_of[member]` is the
/// scene frame index of a frame member, `member_of[member]` the scene member index of an
/// axial one.
pub(crate) fn scene_seat(
    s: &Structure,
    ji: usize,
    need: &[bool],
    frame_of: &[Option<usize>],
    member_of: &[Option<usize>],
) -> Result<SceneSeat, SceneError> {
    let j = &s.friction_joints()[ji];
    let element = || format!("friction joint `{}`", j.name);
    if !need[j.slider.0] {
        return Err(SceneError::BadTopology {
            element: element(),
            message: "a seat whose slider has no moment-connected or pinned frame member: nothing turns in it".into(),
        });
    }
    let law: Box<dyn FrictionLaw> = match j.normal_load {
        Some(nl) if j.law == LawSpec::Coulomb => Box::new(Coulomb::load_dependent(nl, 0.0)),
        Some(_) => {
            return Err(SceneError::BadTopology {
                element: element(),
                message: "load-dependent limits are lowered with the Coulomb law only".into(),
            })
        }
        None => super::lowering::joint_law(j)?,
    };
    let mut normal = SeatNormal::default();
    if j.normal_load.is_some() {
        let list: Vec<MemberId> = if j.slipping_members.is_empty() {
            s.members_at(j.slider)
        } else {
            j.slipping_members.clone()
        };
        for id in list {
            let m = &s.members()[id.0];
            let end = usize::from(m.a != j.slider);
            match (frame_of[id.0], member_of[id.0]) {
                (Some(f), _) => normal.frames.push((f, end)),
                (None, Some(k)) => normal.members.push(k),
                (None, None) => {}
            }
        }
    }
    let a = j.axis.into_inner();
    let kind = match j.kind {
        SlipKind::Ball => SeatKind::Ball,
        _ => SeatKind::Pin {
            axis: [a.x, a.y, a.z],
        },
    };
    Ok(SceneSeat {
        pin: j.pin,
        slider: j.slider,
        kind,
        law,
        normal,
        id: ji,
    })
}
