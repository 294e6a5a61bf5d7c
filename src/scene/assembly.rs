//! Lowering a [`SceneModel`] to rapier bodies and joints.

use std::collections::VecDeque;

use rapier3d_f64::prelude::{
    GenericJointBuilder, ImpulseJointSet, JointAxesMask, MassProperties, MultibodyJointSet, Pose,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, Vector,
};

use super::joint_set::CreakJointBuilder;
use super::model::{AssemblyMode, SceneModel, Support};
use super::pipeline::{member_joint, CreakPipeline};
use super::thermal::{JointRef, ThermalMember};
use super::SceneError;

/// What the assembly produced.
pub(crate) struct Assembled {
    pub bodies: RigidBodySet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub creak: CreakPipeline,
    pub ground: RigidBodyHandle,
    pub node_bodies: Vec<Option<RigidBodyHandle>>,
}

/// One edge of the graph the spanning tree is taken from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Edge {
    Member(usize),
    Suspension(usize),
}

/// Ground is vertex `n` (all fixed nodes collapse onto it).
fn vertex(model: &SceneModel, node: usize) -> usize {
    match model.nodes[node].support {
        Support::Fixed => model.nodes.len(),
        Support::Free => node,
    }
}

pub(crate) fn assemble(model: &SceneModel) -> Result<Assembled, SceneError> {
    let mut bodies = RigidBodySet::new();
    let mut impulse_joints = ImpulseJointSet::new();
    let mut multibody_joints = MultibodyJointSet::new();
    let mut creak = CreakPipeline::new();
    let mode = model.solver.assembly;

    let ground = bodies.insert(RigidBodyBuilder::fixed().build());
    let mut node_bodies = Vec::with_capacity(model.nodes.len());
    for node in &model.nodes {
        match node.support {
            Support::Fixed => node_bodies.push(None),
            Support::Free => {
                let p = node.position;
                let inertia = node.mass * 1e-4;
                let mut b = RigidBodyBuilder::dynamic()
                    .translation(Vector::new(p[0], p[1], p[2]))
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        node.mass,
                        Vector::splat(inertia),
                    ))
                    .can_sleep(false);
                if mode == AssemblyMode::ImpulseOnly {
                    b = b.lock_rotations();
                }
                node_bodies.push(Some(bodies.insert(b.build())));
            }
        }
    }
    // (body, attachment offset) of a node: free nodes at their body centre, fixed nodes
    // as anchors on the ground body (at the origin).
    let attach = |i: usize| -> (RigidBodyHandle, [f64; 3]) {
        match node_bodies[i] {
            Some(h) => (h, [0.0; 3]),
            None => (ground, model.nodes[i].position),
        }
    };

    // Spanning tree (multibody mode): breadth-first from the ground over members and
    // suspensions, in insertion order; components without a ground path hang from the
    // ground on a free translational joint.
    let n = model.nodes.len();
    let mut tree_edge: Vec<Option<Edge>> =
        vec![None; model.members.len() + model.suspensions.len()];
    let mut order: Vec<(usize, Option<(Edge, usize)>)> = Vec::new(); // (child, (edge, parent))
    if mode == AssemblyMode::MultibodyTree {
        let mut adj: Vec<Vec<(Edge, usize)>> = vec![Vec::new(); n + 1];
        for (i, m) in model.members.iter().enumerate() {
            let (a, b) = (vertex(model, m.a.0), vertex(model, m.b.0));
            adj[a].push((Edge::Member(i), b));
            adj[b].push((Edge::Member(i), a));
        }
        for (i, s) in model.suspensions.iter().enumerate() {
            let v = vertex(model, s.node.0);
            adj[n].push((Edge::Suspension(i), v));
            adj[v].push((Edge::Suspension(i), n));
        }
        let mut visited = vec![false; n + 1];
        visited[n] = true;
        for (i, node) in model.nodes.iter().enumerate() {
            if node.support == Support::Fixed {
                visited[i] = true;
            }
        }
        let mut queue = VecDeque::from([n]);
        let mut next_root = 0;
        loop {
            while let Some(u) = queue.pop_front() {
                for &(e, v) in &adj[u] {
                    if !visited[v] {
                        visited[v] = true;
                        order.push((v, Some((e, u))));
                        let idx = match e {
                            Edge::Member(i) => i,
                            Edge::Suspension(i) => model.members.len() + i,
                        };
                        tree_edge[idx] = Some(e);
                        queue.push_back(v);
                    }
                }
            }
            while next_root < n && visited[next_root] {
                next_root += 1;
            }
            if next_root >= n {
                break;
            }
            visited[next_root] = true;
            order.push((next_root, None));
            queue.push_back(next_root);
        }
    }

    // Members: multibody tree joints first (parents before children), then the rest.
    let mut member_refs: Vec<Option<JointRef>> = vec![None; model.members.len()];
    let mut suspension_refs: Vec<Option<JointRef>> = vec![None; model.suspensions.len()];
    for &(child, link) in &order {
        let child_body = node_bodies[child].ok_or(SceneError::BadTopology {
            element: format!("node[{child}]"),
            message: "fixed node in the spanning tree".into(),
        })?;
        let refuse = |element: String| SceneError::Rapier {
            element,
            message: "multibody joint insertion returned None".into(),
        };
        match link {
            None => {
                let p = model.nodes[child].position;
                let j = GenericJointBuilder::new(JointAxesMask::ANG_AXES)
                    .local_frame1(Pose::from_translation(Vector::new(p[0], p[1], p[2])))
                    .build();
                multibody_joints
                    .insert(ground, child_body, j, true)
                    .ok_or_else(|| refuse(format!("free root joint of node[{child}]")))?;
            }
            Some((Edge::Member(i), _)) => {
                let m = &model.members[i];
                let (l, u) = model.member_geometry(i).unwrap_or((0.0, [1.0, 0.0, 0.0]));
                // The parent is the end that is not the child.
                let (pa, pb, axis) = if vertex(model, m.b.0) == child {
                    (m.a.0, m.b.0, u)
                } else {
                    (m.b.0, m.a.0, [-u[0], -u[1], -u[2]])
                };
                let (b1, r1) = attach(pa);
                let (b2, r2) = attach(pb);
                let j = member_joint(r1, r2, axis, l, JointAxesMask::ANG_AXES);
                let h = multibody_joints
                    .insert(b1, b2, j, true)
                    .ok_or_else(|| refuse(format!("member[{i}]")))?;
                member_refs[i] = Some(JointRef::Multibody { handle: h, axis: 0 });
            }
            Some((Edge::Suspension(i), _)) => {
                let s = &model.suspensions[i];
                let p = model.nodes[s.node.0].position;
                let j = GenericJointBuilder::new(JointAxesMask::ANG_AXES)
                    .local_frame1(Pose::from_translation(Vector::new(p[0], p[1], p[2])))
                    .build();
                let h = multibody_joints
                    .insert(ground, child_body, j, true)
                    .ok_or_else(|| refuse(format!("suspension[{i}]")))?;
                suspension_refs[i] = Some(JointRef::Multibody { handle: h, axis: 0 });
            }
        }
    }

    for (i, m) in model.members.iter().enumerate() {
        let (l, u) = model.member_geometry(i).unwrap_or((0.0, [1.0, 0.0, 0.0]));
        let (ba, ra) = attach(m.a.0);
        let (bb, rb) = attach(m.b.0);
        let joint = match member_refs[i] {
            Some(r) => r,
            None => {
                let j = member_joint(ra, rb, u, l, JointAxesMask::empty());
                JointRef::Impulse {
                    handle: impulse_joints.insert(ba, bb, j, true),
                    axis: 0,
                }
            }
        };
        let mut tm = ThermalMember::new(ba, bb, ra, rb, u, l, m.stiffness, joint);
        tm.damping = m.damping;
        tm.thermal_elongation = m.thermal_elongation;
        tm.channel = m.channel;
        tm.kind = m.kind;
        creak.members_mut().insert(tm);
    }
    for (i, s) in model.suspensions.iter().enumerate() {
        let (b, _) = attach(s.node.0);
        let p = model.nodes[s.node.0].position;
        let base = match suspension_refs[i] {
            Some(r) => r,
            None => {
                let j = GenericJointBuilder::new(JointAxesMask::empty())
                    .local_frame1(Pose::from_translation(Vector::new(p[0], p[1], p[2])))
                    .build();
                JointRef::Impulse {
                    handle: impulse_joints.insert(ground, b, j, true),
                    axis: 0,
                }
            }
        };
        for axis in 0..3 {
            let mut dir = [0.0; 3];
            dir[axis] = 1.0;
            let joint = match base {
                JointRef::Impulse { handle, .. } => JointRef::Impulse { handle, axis },
                JointRef::Multibody { handle, .. } => JointRef::Multibody { handle, axis },
            };
            let mut tm = ThermalMember::new(ground, b, p, [0.0; 3], dir, 0.0, s.stiffness, joint);
            tm.damping = s.damping;
            creak.members_mut().insert(tm);
        }
    }

    // Ground locks of partially fixed nodes: an impulse joint from the ground (frame at the
    // node's reference position, world axes) to the node body with only the fixed
    // translations locked.
    for r in &model.restraints {
        let (b, _) = attach(r.node.0);
        let p = model.nodes[r.node.0].position;
        let mut mask = JointAxesMask::empty();
        for (axis, bit) in [
            JointAxesMask::LIN_X,
            JointAxesMask::LIN_Y,
            JointAxesMask::LIN_Z,
        ]
        .into_iter()
        .enumerate()
        {
            if r.fixed[axis] {
                mask |= bit;
            }
        }
        let j = GenericJointBuilder::new(mask)
            .local_frame1(Pose::from_translation(Vector::new(p[0], p[1], p[2])))
            .build();
        impulse_joints.insert(ground, b, j, true);
    }

    for (i, fj) in model.joints.iter().enumerate() {
        let (bs, rs) = attach(fj.slider.0);
        let (bp, rp) = attach(fj.pin.0);
        let builder = CreakJointBuilder::new(bs, bp, fj.axis, fj.law.clone())
            .anchors(rs, rp)
            .tangential_stiffness(fj.tangential_stiffness)
            .initial_slip(fj.initial_slip)
            .lateral(fj.lateral);
        creak
            .insert_joint(builder, &bodies, &mut impulse_joints)
            .map_err(|e| SceneError::Rapier {
                element: format!("friction_joint[{i}]"),
                message: e.to_string(),
            })?;
    }

    Ok(Assembled {
        bodies,
        impulse_joints,
        multibody_joints,
        creak,
        ground,
        node_bodies,
    })
}
