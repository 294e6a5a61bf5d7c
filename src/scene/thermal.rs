//! Thermally driven axial springs (struts, cables, suspensions) bound to rapier joints.

use rapier3d_f64::prelude::{
    ImpulseJointHandle, ImpulseJointSet, JointAxis, MotorModel, MultibodyJointHandle,
    MultibodyJointSet, RigidBodyHandle, RigidBodySet, Vector,
};

use super::model::MemberKind;
use super::SceneError;

/// The rapier joint that carries a thermal member's spring.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointRef {
    /// An impulse joint: the spring is a `ForceBased` position motor on the joint's
    /// local axis `axis` (0 = X, 1 = Y, 2 = Z).
    Impulse {
        /// The joint.
        handle: ImpulseJointHandle,
        /// The joint's local linear axis carrying the spring.
        axis: usize,
    },
    /// A multibody joint: the spring is the joint's implicit per-DOF spring on local
    /// linear axis `axis`.
    Multibody {
        /// The joint (its child link).
        handle: MultibodyJointHandle,
        /// The joint's local linear axis carrying the spring.
        axis: usize,
    },
}

/// A thermally driven axial spring between two rigid bodies along a fixed world axis
/// (the bodies' rotations must be locked, as node bodies are).
///
/// Axial force (tension positive) `N = k (e - e_rest) + c e'`, with the elongation
/// `e = ((x_b + r_b) - (x_a + r_a)) . u - L0` and the rest elongation
/// `e_rest = alpha_l dT[channel] - P0 / k` (`P0` a cable's pretension). A cable whose
/// tension would be negative is slack: its spring is switched off.
#[derive(Clone, Debug, PartialEq)]
pub struct ThermalMember {
    /// Body at end a.
    pub body_a: RigidBodyHandle,
    /// Body at end b.
    pub body_b: RigidBodyHandle,
    /// Attachment point on body a relative to its centre, world axes (m).
    pub anchor_a: [f64; 3],
    /// Attachment point on body b relative to its centre, world axes (m).
    pub anchor_b: [f64; 3],
    /// Unit axis from a to b in the reference state.
    pub axis: [f64; 3],
    /// Reference distance of the attachment points along `axis` (m).
    pub length: f64,
    /// Axial stiffness (N/m).
    pub stiffness: f64,
    /// Axial damping (N s/m).
    pub damping: f64,
    /// Free thermal elongation per kelvin (m/K).
    pub thermal_elongation: f64,
    /// Temperature channel.
    pub channel: usize,
    /// Strut or cable.
    pub kind: MemberKind,
    /// The rapier joint carrying the spring.
    pub joint: JointRef,
    pub(crate) rest: f64,
    pub(crate) taut: bool,
    pub(crate) applied: Option<(f64, f64, f64)>,
}

impl ThermalMember {
    /// A member bound to `joint`; see the type's documentation for the meaning of the fields.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        body_a: RigidBodyHandle,
        body_b: RigidBodyHandle,
        anchor_a: [f64; 3],
        anchor_b: [f64; 3],
        axis: [f64; 3],
        length: f64,
        stiffness: f64,
        joint: JointRef,
    ) -> Self {
        Self {
            body_a,
            body_b,
            anchor_a,
            anchor_b,
            axis,
            length,
            stiffness,
            damping: 0.0,
            thermal_elongation: 0.0,
            channel: 0,
            kind: MemberKind::Strut,
            joint,
            rest: 0.0,
            taut: true,
            applied: None,
        }
    }

    /// The pretension offset `P0 / k` (zero for a strut).
    fn pre_offset(&self) -> f64 {
        match self.kind {
            MemberKind::Strut => 0.0,
            MemberKind::Cable { pretension } => pretension / self.stiffness,
        }
    }

    /// Rest elongation for a temperature change `dt` of this member's channel.
    pub fn rest_elongation(&self, delta_t: f64) -> f64 {
        self.thermal_elongation * delta_t - self.pre_offset()
    }

    /// The current rest elongation (set by the last `before_step`).
    pub fn rest(&self) -> f64 {
        self.rest
    }

    /// `false` while a cable is slack.
    pub fn is_taut(&self) -> bool {
        self.taut
    }

    /// Elongation `e` and its rate `e'` from the bodies' current state.
    pub fn elongation(&self, bodies: &RigidBodySet) -> Option<(f64, f64)> {
        let a = bodies.get(self.body_a)?;
        let b = bodies.get(self.body_b)?;
        let pa = a.translation();
        let pb = b.translation();
        let va = a.linvel();
        let vb = b.linvel();
        let u = Vector::new(self.axis[0], self.axis[1], self.axis[2]);
        let ra = Vector::new(self.anchor_a[0], self.anchor_a[1], self.anchor_a[2]);
        let rb = Vector::new(self.anchor_b[0], self.anchor_b[1], self.anchor_b[2]);
        let e = ((pb + rb) - (pa + ra)).dot(u) - self.length;
        let de = (vb - va).dot(u);
        Some((e, de))
    }

    /// Elastic axial force `k (e - e_rest)` for elongation `e` (zero while a cable is slack).
    pub fn elastic_force(&self, e: f64) -> f64 {
        if self.taut {
            self.stiffness * (e - self.rest)
        } else {
            0.0
        }
    }

    /// Stored elastic energy for elongation `e`.
    pub fn stored_energy(&self, e: f64) -> f64 {
        if self.taut {
            0.5 * self.stiffness * (e - self.rest) * (e - self.rest)
        } else {
            0.0
        }
    }

    /// Move the rest elongation to `rest` and decide slack/taut from elongation `e`;
    /// returns the thermal work done on the member by the move (J).
    pub(crate) fn update_rest(&mut self, rest: f64, e: f64) -> f64 {
        let old = self.rest;
        let was_taut = self.taut;
        self.rest = rest;
        if let MemberKind::Cable { .. } = self.kind {
            self.taut = e > rest;
        }
        if was_taut && self.taut {
            // Exact stored-energy change of an instantaneous move of the rest elongation.
            -self.stiffness * (e - 0.5 * (old + rest)) * (rest - old)
        } else if self.taut {
            // Becoming taut at elongation e: stored energy appears from zero.
            0.5 * self.stiffness * (e - rest) * (e - rest)
        } else if was_taut {
            -0.5 * self.stiffness * (e - old) * (e - old)
        } else {
            0.0
        }
    }

    /// Write the spring (stiffness, rest, damping) into the rapier joint if it changed.
    pub(crate) fn apply(
        &mut self,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
    ) -> Result<(), SceneError> {
        let (k, c) = if self.taut {
            (self.stiffness, self.damping)
        } else {
            (0.0, 0.0)
        };
        let want = (k, self.rest, c);
        if self.applied == Some(want) {
            return Ok(());
        }
        match self.joint {
            JointRef::Impulse { handle, axis } => {
                let j = impulse_joints
                    .get_mut(handle, false)
                    .ok_or(SceneError::StaleHandle {
                        what: "thermal member impulse joint",
                    })?;
                let ax = lin_axis(axis);
                j.data.set_motor(ax, self.rest, 0.0, k, c);
                j.data.set_motor_model(ax, MotorModel::ForceBased);
                // A motor with zero stiffness and damping would be a hard zero-velocity
                // row: a slack cable's motor gets a zero force cap instead.
                let cap = if k == 0.0 && c == 0.0 {
                    0.0
                } else {
                    f64::INFINITY
                };
                j.data.set_motor_max_force(ax, cap);
            }
            JointRef::Multibody { handle, axis } => {
                let (mb, link_id) =
                    multibody_joints
                        .get_mut(handle)
                        .ok_or(SceneError::StaleHandle {
                            what: "thermal member multibody joint",
                        })?;
                let link = mb.link_mut(link_id).ok_or(SceneError::StaleHandle {
                    what: "thermal member multibody link",
                })?;
                link.joint.set_spring(axis, k, self.rest);
                let dof = link.assembly_id() + axis;
                if let Some(d) = mb.damping_mut().get_mut(dof) {
                    *d = c;
                }
            }
        }
        self.applied = Some(want);
        Ok(())
    }
}

pub(crate) fn lin_axis(axis: usize) -> JointAxis {
    match axis {
        0 => JointAxis::LinX,
        1 => JointAxis::LinY,
        _ => JointAxis::LinZ,
    }
}

/// Handle of a [`ThermalMember`] in a [`ThermalMemberSet`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ThermalMemberHandle(pub(crate) usize);

impl ThermalMemberHandle {
    /// The member's index in insertion order.
    pub fn index(self) -> usize {
        self.0
    }
}

/// The thermal members of a scene, in insertion order.
#[derive(Clone, Debug, Default)]
pub struct ThermalMemberSet {
    members: Vec<ThermalMember>,
}

impl ThermalMemberSet {
    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Insert a member; its initial rest elongation is that at `dT = 0`.
    pub fn insert(&mut self, mut member: ThermalMember) -> ThermalMemberHandle {
        member.rest = member.rest_elongation(0.0);
        member.taut = true;
        member.applied = None;
        self.members.push(member);
        ThermalMemberHandle(self.members.len() - 1)
    }

    /// The member behind `handle`.
    pub fn get(&self, handle: ThermalMemberHandle) -> Option<&ThermalMember> {
        self.members.get(handle.0)
    }

    /// Mutable access to the member behind `handle`.
    pub fn get_mut(&mut self, handle: ThermalMemberHandle) -> Option<&mut ThermalMember> {
        self.members.get_mut(handle.0)
    }

    /// Number of members.
    pub fn len(&self) -> usize {
        self.members.len()
    }

    /// `true` if there are no members.
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Iterate in insertion order.
    pub fn iter(&self) -> impl Iterator<Item = (ThermalMemberHandle, &ThermalMember)> {
        self.members
            .iter()
            .enumerate()
            .map(|(i, m)| (ThermalMemberHandle(i), m))
    }

    pub(crate) fn as_mut_slice(&mut self) -> &mut [ThermalMember] {
        &mut self.members
    }
}
