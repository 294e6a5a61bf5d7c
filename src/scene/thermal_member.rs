//! Thermally driven axial springs (struts, cables, suspensions) bound to rapier joints.

use rapier3d_f64::prelude::{
    ImpulseJointHandle, ImpulseJointSet, JointAxis, MotorModel, MultibodyJointHandle,
    MultibodyJointSet, RigidBodyHandle, RigidBodySet, Vector,
};

use super::error::{non_negative, positive, range};
use super::member::MemberKind;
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
    /// Added to the rest elongation in the motor's target: the reference distance of the
    /// joint frames when both sit at the attachment points (bodies that rotate), zero when
    /// frame 1 sits a member length from body a.
    pub(crate) target_offset: f64,
}

/// Builds a [`ThermalMember`] (and, through
/// [`CreakPipeline::insert_member`](super::CreakPipeline::insert_member), the rapier impulse
/// joint carrying its spring).
///
/// ```
/// use rapier3d_f64::prelude::*;
/// use thermal_creak::scene::{CreakPipeline, ThermalMemberBuilder};
/// let mut bodies = RigidBodySet::new();
/// let mut joints = ImpulseJointSet::new();
/// let g = bodies.insert(RigidBodyBuilder::fixed());
/// let n = bodies.insert(RigidBodyBuilder::dynamic().translation(Vector::new(2.0, 0.0, 0.0)).lock_rotations());
/// let mut creak = CreakPipeline::new();
/// let strut = ThermalMemberBuilder::new(g, n, 1e6).thermal(2.0 * 23e-6, 0).damping(5.0);
/// let h = creak.insert_member(strut, &bodies, &mut joints).unwrap();
/// let m = creak.members().get(h).unwrap();
/// assert_eq!((m.length, m.axis), (2.0, [1.0, 0.0, 0.0]));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ThermalMemberBuilder {
    body_a: RigidBodyHandle,
    body_b: RigidBodyHandle,
    anchor_a: [f64; 3],
    anchor_b: [f64; 3],
    geometry: Option<([f64; 3], f64)>,
    stiffness: f64,
    damping: f64,
    thermal_elongation: f64,
    channel: usize,
    kind: MemberKind,
    frames_at_ends: bool,
}

impl ThermalMemberBuilder {
    /// A thermally inert, undamped strut of axial stiffness `stiffness` (N/m) from body a
    /// to body b, attached at the body centres, its axis and length taken from the bodies'
    /// poses when it is built.
    pub fn new(body_a: RigidBodyHandle, body_b: RigidBodyHandle, stiffness: f64) -> Self {
        Self {
            body_a,
            body_b,
            anchor_a: [0.0; 3],
            anchor_b: [0.0; 3],
            geometry: None,
            stiffness,
            damping: 0.0,
            thermal_elongation: 0.0,
            channel: 0,
            kind: MemberKind::Strut,
            frames_at_ends: false,
        }
    }

    /// A tension-only cable of axial stiffness `stiffness` (N/m) with `pretension` (N, the
    /// tension at the reference temperature with its ends at their reference poses) from
    /// body a to body b: [`ThermalMemberBuilder::new`] with
    /// [`MemberKind::Cable`]; it goes slack (carries nothing) when its elongation falls
    /// below its rest elongation `alpha L dT - pretension / stiffness`, and takes up again
    /// when it is stretched back. Insert it with [`super::CreakPipeline::insert_member`].
    pub fn cable(
        body_a: RigidBodyHandle,
        body_b: RigidBodyHandle,
        stiffness: f64,
        pretension: f64,
    ) -> Self {
        Self::new(body_a, body_b, stiffness).kind(MemberKind::Cable { pretension })
    }

    /// Put both joint frames at the attachment points (the motor targets the reference
    /// length plus the rest elongation) instead of frame 1 a member length from body a:
    /// for bodies that rotate, whose frame 1 would otherwise swing by the rotation times
    /// the length and turn the axial force into a moment on body a.
    #[must_use]
    pub fn frames_at_ends(mut self, on: bool) -> Self {
        self.frames_at_ends = on;
        self
    }

    /// Whether the joint frames sit at the attachment points.
    pub(crate) fn has_frames_at_ends(&self) -> bool {
        self.frames_at_ends
    }

    /// Attachment points relative to the body centres, world axes (m).
    #[must_use]
    pub fn anchors(mut self, anchor_a: [f64; 3], anchor_b: [f64; 3]) -> Self {
        self.anchor_a = anchor_a;
        self.anchor_b = anchor_b;
        self
    }

    /// The reference unit axis (a to b) and the reference distance of the attachment
    /// points along it (m), instead of the bodies' poses (a zero length with a given axis
    /// is a spring to the point itself, as a suspension's three axes are).
    #[must_use]
    pub fn geometry(mut self, axis: [f64; 3], length: f64) -> Self {
        self.geometry = Some((axis, length));
        self
    }

    /// Free thermal elongation `alpha L` per kelvin (m/K) driven by temperature `channel`.
    #[must_use]
    pub fn thermal(mut self, elongation_per_kelvin: f64, channel: usize) -> Self {
        self.thermal_elongation = elongation_per_kelvin;
        self.channel = channel;
        self
    }

    /// Strut or tension-only cable (with its pretension).
    #[must_use]
    pub fn kind(mut self, kind: MemberKind) -> Self {
        self.kind = kind;
        self
    }

    /// Axial viscous damping (N s/m).
    #[must_use]
    pub fn damping(mut self, damping: f64) -> Self {
        self.damping = damping;
        self
    }

    /// The bodies.
    pub(crate) fn bodies(&self) -> (RigidBodyHandle, RigidBodyHandle) {
        (self.body_a, self.body_b)
    }

    /// The attachment points.
    pub(crate) fn attachment(&self) -> ([f64; 3], [f64; 3]) {
        (self.anchor_a, self.anchor_b)
    }

    /// The parameters checked (stiffness, damping); the reference axis and length.
    pub(crate) fn checked_reference(
        &self,
        bodies: &RigidBodySet,
    ) -> Result<([f64; 3], f64), SceneError> {
        positive("thermal_member.stiffness", self.stiffness)?;
        non_negative("thermal_member.damping", self.damping)?;
        if let MemberKind::Cable { pretension } = self.kind {
            non_negative("thermal_member.pretension", pretension)?;
        }
        self.reference(bodies)
    }

    /// Reference axis and length: as given, or from the bodies' current poses.
    fn reference(&self, bodies: &RigidBodySet) -> Result<([f64; 3], f64), SceneError> {
        if let Some(g) = self.geometry {
            return Ok(g);
        }
        let stale = SceneError::StaleHandle {
            what: "thermal member rigid body",
        };
        let pa = bodies.get(self.body_a).ok_or(stale.clone())?.translation();
        let pb = bodies.get(self.body_b).ok_or(stale)?.translation();
        let d = (pb + v3(self.anchor_b)) - (pa + v3(self.anchor_a));
        let l = d.length();
        if !(l.is_finite() && l > 0.0) {
            return Err(range(
                "thermal_member.length",
                l,
                "(0, inf) m (the attachment points coincide)",
            ));
        }
        let u = d / l;
        Ok(([u.x, u.y, u.z], l))
    }

    /// The member bound to `joint`, the rapier joint carrying its spring (`bodies` give the
    /// reference geometry unless [`ThermalMemberBuilder::geometry`] set it).
    pub fn build(
        self,
        bodies: &RigidBodySet,
        joint: JointRef,
    ) -> Result<ThermalMember, SceneError> {
        let (axis, length) = self.checked_reference(bodies)?;
        Ok(ThermalMember {
            body_a: self.body_a,
            body_b: self.body_b,
            anchor_a: self.anchor_a,
            anchor_b: self.anchor_b,
            axis,
            length,
            stiffness: self.stiffness,
            damping: self.damping,
            thermal_elongation: self.thermal_elongation,
            channel: self.channel,
            kind: self.kind,
            joint,
            rest: 0.0,
            taut: true,
            applied: None,
            target_offset: if self.frames_at_ends { length } else { 0.0 },
        })
    }
}

fn v3(a: [f64; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

impl ThermalMember {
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
        let u = v3(self.axis);
        let e = ((pb + v3(self.anchor_b)) - (pa + v3(self.anchor_a))).dot(u) - self.length;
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
                j.data
                    .set_motor(ax, self.rest + self.target_offset, 0.0, k, c);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::CreakPipeline;
    use rapier3d_f64::prelude::RigidBodyBuilder;

    #[test]
    fn insert_member_rejects_coincident_bodies_and_bad_stiffness() {
        let mut bodies = RigidBodySet::new();
        let mut joints = ImpulseJointSet::new();
        let a = bodies.insert(RigidBodyBuilder::fixed());
        let b = bodies.insert(RigidBodyBuilder::dynamic().lock_rotations());
        let c = bodies.insert(
            RigidBodyBuilder::dynamic()
                .translation(Vector::new(0.0, 3.0, 4.0))
                .lock_rotations(),
        );
        let mut creak = CreakPipeline::new();
        let parameter = |r: Result<_, SceneError>| match r {
            Err(SceneError::OutOfRange { parameter, .. }) => parameter,
            other => panic!("{other:?}"),
        };
        let same = creak.insert_member(ThermalMemberBuilder::new(a, b, 1e3), &bodies, &mut joints);
        assert_eq!(parameter(same), "thermal_member.length");
        let soft = ThermalMemberBuilder::new(a, c, -1.0);
        let soft = creak.insert_member(soft, &bodies, &mut joints);
        assert_eq!(parameter(soft), "thermal_member.stiffness");
        let damped = ThermalMemberBuilder::new(a, c, 1.0).damping(f64::NAN);
        let damped = creak.insert_member(damped, &bodies, &mut joints);
        assert_eq!(parameter(damped), "thermal_member.damping");
        assert!(creak.members().is_empty());
        // Attachment points offset the geometry; the axis is normalised.
        let ok = ThermalMemberBuilder::new(a, c, 1e3)
            .anchors([0.0, 0.0, 1.0], [0.0; 3])
            .thermal(1e-5, 2)
            .kind(MemberKind::Cable { pretension: 5.0 });
        let h = creak.insert_member(ok, &bodies, &mut joints).unwrap();
        let m = creak.members().get(h).unwrap();
        assert!((m.length - 3.0 * 2f64.sqrt()).abs() < 1e-15);
        assert!((m.axis[1] - 0.5f64.sqrt()).abs() < 1e-15 && (m.axis[2] - m.axis[1]).abs() < 1e-15);
        assert_eq!((m.channel, m.rest_elongation(0.0)), (2, -5.0 / 1e3));
        assert_eq!(joints.len(), 1);
    }
}
