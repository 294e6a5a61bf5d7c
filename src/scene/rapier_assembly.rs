//! Lowering a [`SceneModel`] to rapier bodies and joints.
//!
//! Insertion order is part of the result (rapier solves its joints in handle order): the
//! ground body, one body per free node in node order; in multibody mode the spanning tree's
//! joints in breadth-first order; then the members' impulse joints in member order, the
//! suspensions', the restraints' and the friction joints'.

use std::collections::VecDeque;

use rapier3d_f64::prelude::{
    GenericJoint, GenericJointBuilder, ImpulseJointHandle, ImpulseJointSet, JointAxesMask,
    MassProperties, MultibodyJointSet, Pose, RigidBodyBuilder, RigidBodyHandle, RigidBodySet,
    Vector,
};

use super::creak_joint::CreakJointBuilder;
use super::creak_joint_set::CreakJointHandle;
use super::frame_assembly::{insert_rotors, rotating_node_body, split_node, FrameSets};
use super::handles::SceneHandles;
use super::model::SceneModel;
use super::node::NodeSupport;
use super::pipeline::{member_joint, CreakPipeline};
use super::solver::AssemblyMode;
use super::thermal_member::{JointRef, ThermalMemberBuilder};
use super::thermal_member_set::ThermalMemberHandle;
use super::SceneError;

/// What the assembly produced.
pub(crate) struct Assembled {
    pub bodies: RigidBodySet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub creak: CreakPipeline,
    pub ground: RigidBodyHandle,
    pub node_bodies: Vec<Option<RigidBodyHandle>>,
    pub rotors: Vec<Option<RigidBodyHandle>>,
}

/// One edge of the graph the spanning tree is taken from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Edge {
    Member(usize),
    Suspension(usize),
}

/// A node of the spanning tree, parents before children: the child node and the edge to
/// its parent vertex (`None`: the root of a component without a path to the ground).
type TreeLink = (usize, Option<(Edge, usize)>);

/// The tree joint carrying each member's and suspension's spring (`None`: not in the tree).
struct TreeJoints {
    members: Vec<Option<JointRef>>,
    suspensions: Vec<Option<JointRef>>,
}

/// Ground is vertex `n` (all fixed nodes collapse onto it).
fn vertex(model: &SceneModel, node: usize) -> usize {
    match model.nodes[node].support {
        NodeSupport::Fixed => model.nodes.len(),
        NodeSupport::Free => node,
    }
}

/// A joint from the ground body with frame 1 at `p` (world axes), `locked` axes locked.
fn ground_joint(locked: JointAxesMask, p: [f64; 3]) -> GenericJoint {
    GenericJointBuilder::new(locked)
        .local_frame1(Pose::from_translation(Vector::new(p[0], p[1], p[2])))
        .build()
}

pub(crate) fn assemble(model: &SceneModel) -> Result<Assembled, SceneError> {
    let mut bodies = RigidBodySet::new();
    let mut impulse_joints = ImpulseJointSet::new();
    let mut multibody_joints = MultibodyJointSet::new();
    let mut creak = CreakPipeline::new();
    let h = assemble_into(
        model,
        &mut bodies,
        &mut impulse_joints,
        &mut multibody_joints,
        &mut creak,
    )?;
    Ok(Assembled {
        bodies,
        impulse_joints,
        multibody_joints,
        creak,
        ground: h.ground,
        node_bodies: h.nodes,
        rotors: h.rotors,
    })
}

/// Insert `model` into the given sets (see the module documentation for the order).
pub(crate) fn assemble_into(
    model: &SceneModel,
    bodies: &mut RigidBodySet,
    impulse_joints: &mut ImpulseJointSet,
    multibody_joints: &mut MultibodyJointSet,
    creak: &mut CreakPipeline,
) -> Result<SceneHandles, SceneError> {
    let mut a = Assembler::with_bodies(model, bodies, impulse_joints, multibody_joints, creak)?;
    let tree = match model.solver.assembly {
        AssemblyMode::MultibodyTree => spanning_tree(model),
        AssemblyMode::ImpulseOnly => Vec::new(),
    };
    let tree_joints = a.insert_tree(model, &tree)?;
    let members = a.insert_members(model, &tree_joints.members)?;
    let suspensions = a.insert_suspensions(model, &tree_joints.suspensions)?;
    let restraints = a.insert_restraints(model);
    let joints = a.insert_friction_joints(model)?;
    let (frames, seats, rotors) = if model.has_rotations() {
        let rotors = insert_rotors(model, a.bodies, a.impulse_joints, &a.node_bodies)?;
        let mut f = FrameSets {
            bodies: a.bodies,
            impulse_joints: a.impulse_joints,
            creak: a.creak,
            ground: a.ground,
            node_bodies: &a.node_bodies,
            rotors: &rotors,
        };
        let frames = f.insert_frames(model)?;
        let seats = f.insert_seats(model, &frames)?;
        (frames, seats, rotors)
    } else {
        (Vec::new(), Vec::new(), Vec::new())
    };
    Ok(SceneHandles {
        ground: a.ground,
        nodes: a.node_bodies,
        members,
        suspensions,
        restraints,
        joints,
        frames,
        seats,
        rotors,
    })
}

/// The sets being filled and the bodies inserted so far.
struct Assembler<'a> {
    bodies: &'a mut RigidBodySet,
    impulse_joints: &'a mut ImpulseJointSet,
    multibody_joints: &'a mut MultibodyJointSet,
    creak: &'a mut CreakPipeline,
    ground: RigidBodyHandle,
    node_bodies: Vec<Option<RigidBodyHandle>>,
}

/// Breadth-first from the ground over members and suspensions, in insertion order;
/// components without a ground path get a root of their own.
fn spanning_tree(model: &SceneModel) -> Vec<TreeLink> {
    let n = model.nodes.len();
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
        if node.support == NodeSupport::Fixed {
            visited[i] = true;
        }
    }
    let mut order = Vec::new();
    let mut queue = VecDeque::from([n]);
    let mut next_root = 0;
    loop {
        while let Some(u) = queue.pop_front() {
            for &(e, v) in &adj[u] {
                if !visited[v] {
                    visited[v] = true;
                    order.push((v, Some((e, u))));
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
    order
}

impl<'a> Assembler<'a> {
    /// The ground body and one rotation-locked (impulse-only mode) point-mass body per free
    /// node; no joints yet.
    fn with_bodies(
        model: &SceneModel,
        bodies: &'a mut RigidBodySet,
        impulse_joints: &'a mut ImpulseJointSet,
        multibody_joints: &'a mut MultibodyJointSet,
        creak: &'a mut CreakPipeline,
    ) -> Result<Self, SceneError> {
        let ground = bodies.insert(RigidBodyBuilder::fixed().build());
        let mut node_bodies = Vec::with_capacity(model.nodes.len());
        for (i, node) in model.nodes.iter().enumerate() {
            match node.support {
                NodeSupport::Fixed => node_bodies.push(None),
                NodeSupport::Free if model.has_rotations() && !split_node(model, i) => {
                    let b = rotating_node_body(model, i, node.mass)?;
                    node_bodies.push(Some(bodies.insert(b.build())));
                }
                NodeSupport::Free => {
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
                    if model.solver.assembly == AssemblyMode::ImpulseOnly {
                        b = b.lock_rotations();
                    }
                    let _ = i;
                    node_bodies.push(Some(bodies.insert(b.build())));
                }
            }
        }
        Ok(Self {
            bodies,
            impulse_joints,
            multibody_joints,
            creak,
            ground,
            node_bodies,
        })
    }

    /// (body, attachment offset) of a node: free nodes at their body centre, fixed nodes
    /// as anchors on the ground body (at the origin).
    fn attach(&self, model: &SceneModel, node: usize) -> (RigidBodyHandle, [f64; 3]) {
        match self.node_bodies[node] {
            Some(h) => (h, [0.0; 3]),
            None => (self.ground, model.nodes[node].position),
        }
    }

    /// The spanning tree's multibody joints (parents before children).
    fn insert_tree(
        &mut self,
        model: &SceneModel,
        tree: &[TreeLink],
    ) -> Result<TreeJoints, SceneError> {
        let mut member_refs: Vec<Option<JointRef>> = vec![None; model.members.len()];
        let mut suspension_refs: Vec<Option<JointRef>> = vec![None; model.suspensions.len()];
        let refuse = |element: String| SceneError::Rapier {
            element,
            message: "multibody joint insertion returned None".into(),
        };
        for &(child, link) in tree {
            let child_body = self.node_bodies[child].ok_or(SceneError::BadTopology {
                element: format!("node[{child}]"),
                message: "fixed node in the spanning tree".into(),
            })?;
            let p = model.nodes[child].position;
            let (parent, joint, element) = match link {
                None => (
                    self.ground,
                    ground_joint(JointAxesMask::ANG_AXES, p),
                    format!("free root joint of node[{child}]"),
                ),
                Some((Edge::Member(i), _)) => {
                    let m = &model.members[i];
                    let (l, u) = model.member_geometry(i).unwrap_or((0.0, [1.0, 0.0, 0.0]));
                    // The parent is the end that is not the child.
                    let (pa, pb, axis) = if vertex(model, m.b.0) == child {
                        (m.a.0, m.b.0, u)
                    } else {
                        (m.b.0, m.a.0, [-u[0], -u[1], -u[2]])
                    };
                    let (b1, r1) = self.attach(model, pa);
                    let (_, r2) = self.attach(model, pb);
                    let j = member_joint(r1, r2, axis, l, JointAxesMask::ANG_AXES);
                    (b1, j, format!("member[{i}]"))
                }
                Some((Edge::Suspension(i), _)) => (
                    self.ground,
                    ground_joint(JointAxesMask::ANG_AXES, p),
                    format!("suspension[{i}]"),
                ),
            };
            let h = self
                .multibody_joints
                .insert(parent, child_body, joint, true)
                .ok_or_else(|| refuse(element))?;
            let r = Some(JointRef::Multibody { handle: h, axis: 0 });
            match link {
                Some((Edge::Member(i), _)) => member_refs[i] = r,
                Some((Edge::Suspension(i), _)) => suspension_refs[i] = r,
                None => {}
            }
        }
        Ok(TreeJoints {
            members: member_refs,
            suspensions: suspension_refs,
        })
    }

    /// Every member as a thermal member: on its tree joint, or on an impulse joint of its own.
    fn insert_members(
        &mut self,
        model: &SceneModel,
        tree_refs: &[Option<JointRef>],
    ) -> Result<Vec<ThermalMemberHandle>, SceneError> {
        let mut handles = Vec::with_capacity(model.members.len());
        for (i, m) in model.members.iter().enumerate() {
            let (l, u) = model.member_geometry(i).unwrap_or((0.0, [1.0, 0.0, 0.0]));
            let (ba, ra) = self.attach(model, m.a.0);
            let (bb, rb) = self.attach(model, m.b.0);
            let builder = ThermalMemberBuilder::new(ba, bb, m.stiffness)
                .anchors(ra, rb)
                .geometry(u, l)
                .thermal(m.thermal_elongation, m.channel)
                .damping(m.damping)
                .kind(m.kind);
            let h = match tree_refs[i] {
                Some(r) => {
                    let member = builder.build(self.bodies, r)?;
                    self.creak.members_mut().insert(member)
                }
                None => self
                    .creak
                    .insert_member(builder, self.bodies, self.impulse_joints)?,
            };
            handles.push(h);
        }
        Ok(handles)
    }

    /// Every suspension: one joint (its tree joint or an impulse joint from the ground)
    /// carrying three thermally inert springs, one per world axis.
    fn insert_suspensions(
        &mut self,
        model: &SceneModel,
        tree_refs: &[Option<JointRef>],
    ) -> Result<Vec<[ThermalMemberHandle; 3]>, SceneError> {
        let mut handles = Vec::with_capacity(model.suspensions.len());
        for (i, s) in model.suspensions.iter().enumerate() {
            let (b, _) = self.attach(model, s.node.0);
            let p = model.nodes[s.node.0].position;
            let base = match tree_refs[i] {
                Some(r) => r,
                None => JointRef::Impulse {
                    handle: self.impulse_joints.insert(
                        self.ground,
                        b,
                        ground_joint(JointAxesMask::empty(), p),
                        true,
                    ),
                    axis: 0,
                },
            };
            let mut springs = [ThermalMemberHandle(usize::MAX); 3];
            for (axis, spring) in springs.iter_mut().enumerate() {
                let mut dir = [0.0; 3];
                dir[axis] = 1.0;
                let joint = match base {
                    JointRef::Impulse { handle, .. } => JointRef::Impulse { handle, axis },
                    JointRef::Multibody { handle, .. } => JointRef::Multibody { handle, axis },
                };
                let member = ThermalMemberBuilder::new(self.ground, b, s.stiffness)
                    .anchors(p, [0.0; 3])
                    .geometry(dir, 0.0)
                    .damping(s.damping)
                    .build(self.bodies, joint)?;
                *spring = self.creak.members_mut().insert(member);
            }
            handles.push(springs);
        }
        Ok(handles)
    }

    /// Ground locks of partially fixed nodes: an impulse joint from the ground (frame at
    /// the node's reference position, world axes) to the node body with only the fixed
    /// translations locked.
    fn insert_restraints(&mut self, model: &SceneModel) -> Vec<ImpulseJointHandle> {
        let mut handles = Vec::with_capacity(model.restraints.len());
        for r in &model.restraints {
            let (b, _) = self.attach(model, r.node.0);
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
            handles.push(
                self.impulse_joints
                    .insert(self.ground, b, ground_joint(mask, p), true),
            );
        }
        handles
    }

    /// The friction joints, each on an impulse joint of its own.
    fn insert_friction_joints(
        &mut self,
        model: &SceneModel,
    ) -> Result<Vec<CreakJointHandle>, SceneError> {
        let mut handles = Vec::with_capacity(model.joints.len());
        for (i, fj) in model.joints.iter().enumerate() {
            let (bp, rp) = self.attach(model, fj.pin.0);
            let (bs, rs) = self.attach(model, fj.slider.0);
            let builder = CreakJointBuilder::new(bp, bs, fj.axis, fj.law.clone())
                .anchors(rp, rs)
                .tangential_stiffness(fj.tangential_stiffness)
                .initial_slip(fj.initial_slip)
                .lateral(fj.lateral);
            let h = self
                .creak
                .insert_joint(builder, self.bodies, self.impulse_joints)
                .map_err(|e| SceneError::Rapier {
                    element: format!("friction_joint[{i}]"),
                    message: e.to_string(),
                })?;
            handles.push(h);
        }
        Ok(handles)
    }
}
