//! Frame members and seats of a [`SceneModel`] in rapier: node bodies that rotate (with the
//! end half-segments merged into them), the chains' bodies and spring joints, the pinned
//! and ball end joints, and the seats.

use nalgebra::{Matrix3, Vector3};
use rapier3d_f64::prelude::{
    GenericJointBuilder, ImpulseJointSet, JointAxesMask, MassProperties, Matrix, MotorModel, Pose,
    RigidBodyBuilder, RigidBodyHandle, RigidBodySet, Rotation, Vector,
};

use super::beam_chain::{AxisSpring, BeamChain, ChainBody, AXES, BITS};
use super::frame_chain::FrameChainHandle;
use super::frame_chain::{ChainSpring, FrameChain};
use super::frame_member::{FrameEndJoint, SceneFrame};
use super::model::SceneModel;
use super::pipeline::CreakPipeline;
use super::seat_joint::{NormalSource, SeatJointBuilder, SeatKind};
use super::seat_joint_set::SeatJointHandle;
use super::SceneError;

fn v3(v: Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

fn arr(v: [f64; 3]) -> Vector {
    Vector::new(v[0], v[1], v[2])
}

/// The end (0 or 1) whose half-segment chain body `k` (of `n`) is, if that end is merged
/// into its node's body.
fn merged_end(f: &SceneFrame, k: usize, n: usize) -> Option<usize> {
    let end = if k == 0 {
        Some(0)
    } else if k + 1 == n {
        Some(1)
    } else {
        None
    };
    end.filter(|&e| f.ends[e] == FrameEndJoint::Merged)
}

/// The member axes of a chain as a rotation (local = member axes).
pub(crate) fn chain_rotation(chain: &BeamChain) -> Rotation {
    let r = chain.rotation();
    Rotation::from_mat3(&Matrix::from_cols(
        v3(r.row(0).transpose()),
        v3(r.row(1).transpose()),
        v3(r.row(2).transpose()),
    ))
}

/// Inertia matrix (world axes) of a chain body about the point `about` (m), with its mass.
fn inertia_about(chain: &BeamChain, b: &ChainBody, about: Vector3<f64>) -> Matrix3<f64> {
    let r = chain.rotation();
    let local = Matrix3::from_diagonal(&Vector3::from(b.inertia));
    let d = chain.point(b.center) - about;
    r.transpose() * local * r
        + b.mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
}

/// The mass properties of free node `i`'s body (origin at the node, world axes): its
/// point mass plus the end half-segments merged into it; a node that rotates without any
/// gets the rotary inertia of the half-segments that meet it (lumped, about the node).
pub(crate) fn node_mass_properties(
    model: &SceneModel,
    i: usize,
    point_mass: f64,
) -> Result<MassProperties, SceneError> {
    let node = &model.nodes[i];
    let p = Vector3::from(node.position);
    let mut props = MassProperties::new(Vector::ZERO, point_mass, Vector::ZERO);
    let mut lumped = Matrix3::zeros();
    let mut merged = false;
    for f in &model.frames {
        for end in 0..2 {
            if f.node(end).0 != i {
                continue;
            }
            let b = &f.chain.bodies()[f.end_body(end)];
            if f.ends[end] == FrameEndJoint::Merged {
                merged = true;
                props += MassProperties::with_principal_inertia_frame(
                    v3(f.chain.point(b.center) - p),
                    b.mass,
                    arr(b.inertia),
                    chain_rotation(&f.chain),
                );
            } else {
                lumped += inertia_about(&f.chain, b, p);
            }
        }
    }
    let rotates = model.node_rotations(i).iter().any(|x| *x);
    if merged || !rotates {
        return Ok(props);
    }
    // A socket turned only by its seat: the slider's merged inertia.
    if lumped.norm() == 0.0 {
        for s in model.seats.iter().filter(|s| s.pin.0 == i) {
            for f in &model.frames {
                for end in 0..2 {
                    if f.node(end) == s.slider && f.ends[end] == FrameEndJoint::Merged {
                        let b = &f.chain.bodies()[f.end_body(end)];
                        lumped += inertia_about(&f.chain, b, p);
                    }
                }
            }
        }
    }
    if !(lumped.norm() > 0.0) {
        return Err(SceneError::BadTopology {
            element: format!("node[{i}]"),
            message: "it rotates (a frame end or a seat turns it) but no frame member gives it rotary inertia".into(),
        });
    }
    let m = Matrix::from_cols(
        arr([lumped[(0, 0)], lumped[(1, 0)], lumped[(2, 0)]]),
        arr([lumped[(0, 1)], lumped[(1, 1)], lumped[(2, 1)]]),
        arr([lumped[(0, 2)], lumped[(1, 2)], lumped[(2, 2)]]),
    );
    Ok(MassProperties::with_inertia_matrix(
        Vector::ZERO,
        point_mass,
        m,
    ))
}

/// Whether node `i` has translational attachments of the truss kind (axial members,
/// cables, suspensions, restraints, axial friction joints).
fn has_axial_attachments(model: &SceneModel, i: usize) -> bool {
    model.members.iter().any(|m| m.a.0 == i || m.b.0 == i)
        || model.suspensions.iter().any(|s| s.node.0 == i)
        || model.restraints.iter().any(|r| r.node.0 == i)
        || model.joints.iter().any(|j| j.pin.0 == i || j.slider.0 == i)
}

/// Whether node `i` is split into a rotation-locked point body (its mass; the truss's
/// axial members, supports and sliders attach to it exactly as in a truss) and a rotor
/// (the merged half-segments; frame members and seats attach to it) joined at the node
/// by a spherical joint. An axial member on a body that rotates would measure its
/// elongation along a frame that turns with the body: a member in tension `F` of length
/// `L` would be a negative rotational stiffness `-F L` on that body.
pub(crate) fn split_node(model: &SceneModel, i: usize) -> bool {
    model.node_rotations(i).iter().any(|x| *x)
        && model.nodes[i].mass > 0.0
        && has_axial_attachments(model, i)
}

/// The body of a node that rotates (or carries merged half-segments).
pub(crate) fn rotating_node_body(
    model: &SceneModel,
    i: usize,
    point_mass: f64,
) -> Result<RigidBodyBuilder, SceneError> {
    let p = model.nodes[i].position;
    let r = model.node_rotations(i);
    Ok(RigidBodyBuilder::dynamic()
        .translation(arr(p))
        .additional_mass_properties(node_mass_properties(model, i, point_mass)?)
        .enabled_rotations(r[0], r[1], r[2])
        .can_sleep(false))
}

/// The rotors of the split nodes ([`split_node`]), each joined to its node's point body
/// by a spherical joint at the node; `None` elsewhere.
pub(crate) fn insert_rotors(
    model: &SceneModel,
    bodies: &mut RigidBodySet,
    impulse_joints: &mut ImpulseJointSet,
    node_bodies: &[Option<RigidBodyHandle>],
) -> Result<Vec<Option<RigidBodyHandle>>, SceneError> {
    let mut out = vec![None; model.nodes.len()];
    for (i, slot) in out.iter_mut().enumerate() {
        let Some(point) = node_bodies[i].filter(|_| split_node(model, i)) else {
            continue;
        };
        let rotor = bodies.insert(rotating_node_body(model, i, 0.0)?.build());
        let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_SPHERICAL_AXES).build();
        impulse_joints.insert(point, rotor, joint, true);
        *slot = Some(rotor);
    }
    Ok(out)
}

/// The rapier sets and what is known of the scene's bodies while the frames go in.
pub(crate) struct FrameSets<'a> {
    pub bodies: &'a mut RigidBodySet,
    pub impulse_joints: &'a mut ImpulseJointSet,
    pub creak: &'a mut CreakPipeline,
    pub ground: RigidBodyHandle,
    pub node_bodies: &'a [Option<RigidBodyHandle>],
    /// The rotors of split nodes (frame members and seats attach to them).
    pub rotors: &'a [Option<RigidBodyHandle>],
}

impl FrameSets<'_> {
    /// (body, attachment offset from its origin) of a node: its body, or the ground at the
    /// node's position.
    fn attach(&self, model: &SceneModel, node: usize) -> (RigidBodyHandle, Vector) {
        match self.rotors[node].or(self.node_bodies[node]) {
            Some(h) => (h, Vector::ZERO),
            None => (self.ground, arr(model.nodes[node].position)),
        }
    }

    /// Every frame member: chain bodies, spring joints, end joints; registered in the
    /// pipeline.
    pub fn insert_frames(
        &mut self,
        model: &SceneModel,
    ) -> Result<Vec<FrameChainHandle>, SceneError> {
        let mut out = Vec::with_capacity(model.frames.len());
        for (fi, f) in model.frames.iter().enumerate() {
            let bodies = self.chain_bodies(f)?;
            let springs = self.chain_joints(f, &bodies, fi)?;
            for end in 0..2 {
                self.end_joint(model, f, &bodies, end);
            }
            let chain = FrameChain::new(f.chain.clone(), springs, bodies, f.channel);
            out.push(self.creak.frames_mut().insert(chain));
        }
        Ok(out)
    }

    fn chain_bodies(&mut self, f: &SceneFrame) -> Result<Vec<RigidBodyHandle>, SceneError> {
        let rot = chain_rotation(&f.chain);
        let n = f.chain.bodies().len();
        let mut out = Vec::with_capacity(n);
        for (k, b) in f.chain.bodies().iter().enumerate() {
            if let Some(e) = merged_end(f, k, n) {
                let node = f.node(e).0;
                let h = self.rotors[node].or(self.node_bodies[node]).ok_or(
                    SceneError::BadTopology {
                        element: "frame".into(),
                        message: "a merged end on a fixed node".into(),
                    },
                )?;
                out.push(h);
                continue;
            }
            let body = RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(v3(f.chain.point(b.center)), rot))
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    b.mass,
                    arr(b.inertia),
                ))
                .can_sleep(false)
                .build();
            out.push(self.bodies.insert(body));
        }
        Ok(out)
    }

    /// The frame of a chain joint at arc position `s` on chain body `k` (`None`: the
    /// ground): the body, and the frame in its local coordinates (member axes).
    fn chain_frame(
        &self,
        f: &SceneFrame,
        bodies: &[RigidBodyHandle],
        k: Option<usize>,
        s: f64,
    ) -> (RigidBodyHandle, Pose) {
        let rot = chain_rotation(&f.chain);
        let n = bodies.len();
        match k {
            None => (self.ground, Pose::from_parts(v3(f.chain.point(s)), rot)),
            Some(k) => {
                match merged_end(f, k, n) {
                    Some(e) => {
                        // The node's body: origin at the node, world axes.
                        let node = if e == 0 {
                            f.chain.point(0.0)
                        } else {
                            f.chain.point(f.chain.length())
                        };
                        (
                            bodies[k],
                            Pose::from_parts(v3(f.chain.point(s) - node), rot),
                        )
                    }
                    None => {
                        let c = f.chain.bodies()[k].center;
                        (
                            bodies[k],
                            Pose::from_translation(Vector::new(s - c, 0.0, 0.0)),
                        )
                    }
                }
            }
        }
    }

    fn chain_joints(
        &mut self,
        f: &SceneFrame,
        bodies: &[RigidBodyHandle],
        fi: usize,
    ) -> Result<Vec<ChainSpring>, SceneError> {
        let rest = f.chain.rest_values(&crate::fe::FrameThermal::default());
        let beta = f.chain.damping();
        let mut out = Vec::with_capacity(f.chain.joints().len());
        for (ji, j) in f.chain.joints().iter().enumerate() {
            let (ba, fa) = self.chain_frame(f, bodies, j.a, j.position);
            let (bb, fb) = self.chain_frame(f, bodies, j.b, j.position);
            if ba == bb {
                return Err(SceneError::BadTopology {
                    element: format!("frame[{fi}]"),
                    message: "a chain joint between a body and itself (one segment with both ends merged into one node)".into(),
                });
            }
            let mut locked = JointAxesMask::empty();
            let mut k = [0.0; 6];
            for (i, a) in j.axes.iter().enumerate() {
                match *a {
                    AxisSpring::Locked => locked |= BITS[i],
                    AxisSpring::Free => {}
                    AxisSpring::Spring { stiffness, .. } => k[i] = stiffness,
                }
            }
            let mut builder = GenericJointBuilder::new(locked)
                .local_frame1(fa)
                .local_frame2(fb);
            for (i, &ki) in k.iter().enumerate() {
                if ki > 0.0 {
                    builder = builder
                        .set_motor(AXES[i], rest[ji][i], 0.0, ki, beta * ki)
                        .motor_model(AXES[i], MotorModel::ForceBased);
                }
            }
            let handle = self.impulse_joints.insert(ba, bb, builder.build(), true);
            out.push(ChainSpring {
                handle,
                stiffness: k,
            });
        }
        Ok(out)
    }

    /// The joint of a pinned or ball end to its node (translations locked at the node; a
    /// pin also locks the two rotations normal to its axis).
    fn end_joint(
        &mut self,
        model: &SceneModel,
        f: &SceneFrame,
        bodies: &[RigidBodyHandle],
        end: usize,
    ) {
        let (locked, frame) = match f.ends[end] {
            FrameEndJoint::Pinned { axis } => (
                JointAxesMask::LOCKED_REVOLUTE_AXES,
                Rotation::from_rotation_arc(Vector::X, arr(axis)),
            ),
            FrameEndJoint::Ball => (JointAxesMask::LOCKED_SPHERICAL_AXES, Rotation::IDENTITY),
            _ => return,
        };
        let node = f.node(end).0;
        let (bn, anchor) = self.attach(model, node);
        let k = f.end_body(end);
        let s = if end == 0 { 0.0 } else { f.chain.length() };
        let c = f.chain.bodies()[k].center;
        let rot = chain_rotation(&f.chain);
        let joint = GenericJointBuilder::new(locked)
            .local_frame1(Pose::from_parts(anchor, frame))
            .local_frame2(Pose::from_parts(
                Vector::new(s - c, 0.0, 0.0),
                rot.inverse() * frame,
            ))
            .build();
        self.impulse_joints.insert(bn, bodies[k], joint, true);
    }

    /// Every seat: a [`super::SeatJoint`] between the slider's and the pin's bodies (the
    /// ground at the pin's position for a fixed socket).
    pub fn insert_seats(
        &mut self,
        model: &SceneModel,
        frames: &[FrameChainHandle],
    ) -> Result<Vec<SeatJointHandle>, SceneError> {
        let mut out = Vec::with_capacity(model.seats.len());
        for (i, s) in model.seats.iter().enumerate() {
            let (bp, anchor) = self.attach(model, s.pin.0);
            let slider = self.rotors[s.slider.0]
                .or(self.node_bodies[s.slider.0])
                .ok_or(SceneError::BadTopology {
                    element: format!("seat[{i}]"),
                    message: "its slider node is fixed".into(),
                })?;
            let source = if s.normal.is_empty() {
                NormalSource::Fixed
            } else {
                NormalSource::Scene {
                    members: s.normal.members.clone(),
                    frames: s
                        .normal
                        .frames
                        .iter()
                        .map(|&(f, end)| (frames[f].index(), end))
                        .collect(),
                }
            };
            let kind = match s.kind {
                SeatKind::Pin { axis } => SeatKind::Pin { axis },
                SeatKind::Ball => SeatKind::Ball,
            };
            let builder = SeatJointBuilder::new(bp, slider, kind, s.law.clone())
                .normal_source(source)
                .pin_anchor([anchor.x, anchor.y, anchor.z]);
            out.push(
                self.creak
                    .insert_seat(builder, self.bodies, self.impulse_joints)?,
            );
        }
        Ok(out)
    }
}
