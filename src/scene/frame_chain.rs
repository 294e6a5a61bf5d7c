//! Frame members in a running scene: the chain joints' springs, their rest values from the
//! member's temperature (and through-section gradient), their energy and the axial force.

use rapier3d_f64::prelude::{ImpulseJointHandle, ImpulseJointSet, RigidBodyHandle, RigidBodySet};

use super::beam_chain::{BeamChain, AXES};
use super::set::element_set;
use super::SceneError;
use crate::fe::FrameThermal;

/// A joint's six relative coordinates (or velocities) in its frame 1.
type Coordinates = [f64; 6];

/// One spring-carrying joint of a chain in rapier.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ChainSpring {
    pub handle: ImpulseJointHandle,
    /// Stiffness per joint axis (0 = no spring).
    pub stiffness: [f64; 6],
}

/// A frame member of a running scene: the impulse joints of its chain (in the chain's
/// joint order) whose axes are `ForceBased` springs of the section's stiffness, with rest
/// values following the member's mean temperature change (channel) and its
/// through-section gradient ([`FrameChain::set_gradient`]; zero unless set).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameChain {
    chain: BeamChain,
    pub(crate) springs: Vec<ChainSpring>,
    /// The chain's bodies (a merged end: the node's body).
    pub(crate) bodies: Vec<RigidBodyHandle>,
    /// Temperature channel of the mean temperature change.
    pub channel: usize,
    gradient: [f64; 2],
    beta: f64,
    rest: Vec<[f64; 6]>,
    thermal: Option<FrameThermal>,
    /// The spring whose axial (X) row is the member's axial force near end 0 / end 1.
    axial: [usize; 2],
}

element_set! {
    /// Handle of a [`FrameChain`] in a [`FrameChainSet`].
    handle FrameChainHandle;
    /// The frame members of a scene, in insertion order.
    set FrameChainSet of FrameChain;
}

impl FrameChainSet {
    /// Insert a chain.
    pub fn insert(&mut self, chain: FrameChain) -> FrameChainHandle {
        self.push(chain)
    }
}

/// Relative coordinates and velocities `[x, y, z, ax, ay, az]` of a joint's frame 2 in its
/// frame 1 (translations; rotations as rapier measures its joint angles, `2 asin` of the
/// relative quaternion's imaginary parts).
pub(crate) fn joint_coordinates(
    bodies: &RigidBodySet,
    impulse_joints: &ImpulseJointSet,
    handle: ImpulseJointHandle,
) -> Option<([f64; 6], [f64; 6])> {
    let j = impulse_joints.get(handle)?;
    let b1 = bodies.get(j.body1())?;
    let b2 = bodies.get(j.body2())?;
    let f1 = *b1.position() * j.data.local_frame1;
    let f2 = *b2.position() * j.data.local_frame2;
    let d = f1.rotation.inverse() * (f2.translation - f1.translation);
    let mut q = f1.rotation.inverse() * f2.rotation;
    if f1.rotation.dot(f2.rotation) < 0.0 {
        q = -q;
    }
    let angle = |c: f64| 2.0 * c.clamp(-1.0, 1.0).asin();
    let v = f1.rotation.inverse()
        * (b2.velocity_at_point(f2.translation) - b1.velocity_at_point(f2.translation));
    let w = f1.rotation.inverse() * (b2.angvel() - b1.angvel());
    Some((
        [d.x, d.y, d.z, angle(q.x), angle(q.y), angle(q.z)],
        [v.x, v.y, v.z, w.x, w.y, w.z],
    ))
}

impl FrameChain {
    pub(crate) fn new(
        chain: BeamChain,
        springs: Vec<ChainSpring>,
        bodies: Vec<RigidBodyHandle>,
        channel: usize,
    ) -> Self {
        let rest = chain.rest_values(&FrameThermal::default());
        let beta = chain.damping();
        // The first and last joints that carry an axial spring.
        let axial_spring = |i: &usize| springs[*i].stiffness[0] > 0.0;
        let first = (0..springs.len()).find(axial_spring).unwrap_or(0);
        let last = (0..springs.len()).rev().find(axial_spring).unwrap_or(0);
        Self {
            chain,
            springs,
            bodies,
            channel,
            gradient: [0.0; 2],
            beta,
            rest,
            thermal: None,
            axial: [first, last],
        }
    }

    /// The chain layout.
    pub fn chain(&self) -> &BeamChain {
        &self.chain
    }

    /// The chain's rigid bodies from end 0 to end 1 (a merged end is its node's body).
    pub fn bodies(&self) -> &[RigidBodyHandle] {
        &self.bodies
    }

    /// Prescribe the through-section temperature differences `[T(+y) - T(-y), T(+z) -
    /// T(-z)]` (K, the section axes of `fe::FrameElement`), held until changed: the joints'
    /// bending rest angles become the free curvature `alpha dT_grad / h` times the member
    /// length they lump (taken up at the next step).
    pub fn set_gradient(&mut self, gradient: [f64; 2]) -> Result<(), SceneError> {
        if !gradient.iter().all(|g| g.is_finite()) {
            return Err(SceneError::OutOfRange {
                parameter: "frame.gradient".into(),
                value: gradient[0] + gradient[1],
                range: "finite K",
            });
        }
        self.gradient = gradient;
        Ok(())
    }

    /// The prescribed through-section differences (K).
    pub fn gradient(&self) -> [f64; 2] {
        self.gradient
    }

    /// Elastic energy of the springs `sum k (q - rest)^2 / 2` at coordinates `q` (J).
    fn energy(&self, q: &[[f64; 6]], rest: &[[f64; 6]]) -> f64 {
        let mut u = 0.0;
        for ((s, q), r) in self.springs.iter().zip(q).zip(rest) {
            for i in 0..6 {
                let e = q[i] - r[i];
                u += 0.5 * s.stiffness[i] * e * e;
            }
        }
        u
    }

    fn coordinates(
        &self,
        bodies: &RigidBodySet,
        impulse_joints: &ImpulseJointSet,
    ) -> Result<(Vec<Coordinates>, Vec<Coordinates>), SceneError> {
        let mut q = Vec::with_capacity(self.springs.len());
        let mut v = Vec::with_capacity(self.springs.len());
        for s in &self.springs {
            let (a, b) = joint_coordinates(bodies, impulse_joints, s.handle).ok_or(
                SceneError::StaleHandle {
                    what: "frame chain joint",
                },
            )?;
            q.push(a);
            v.push(b);
        }
        Ok((q, v))
    }

    /// Move the rest values to the thermal state of `delta_t` (the channel's mean) and the
    /// prescribed gradient, writing the springs where they changed; returns the thermal
    /// work of the move (the change of the stored energy at the current coordinates, J).
    pub(crate) fn apply(
        &mut self,
        delta_t: &[f64],
        bodies: &RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
    ) -> Result<f64, SceneError> {
        let t = FrameThermal {
            mean: delta_t[self.channel],
            gradient_y: self.gradient[0],
            gradient_z: self.gradient[1],
        };
        if self.thermal == Some(t) {
            return Ok(0.0);
        }
        let rest = self.chain.rest_values(&t);
        let (q, _) = self.coordinates(bodies, impulse_joints)?;
        let work = self.energy(&q, &rest) - self.energy(&q, &self.rest);
        for (k, s) in self.springs.iter().enumerate() {
            let j = impulse_joints
                .get_mut(s.handle, false)
                .ok_or(SceneError::StaleHandle {
                    what: "frame chain joint",
                })?;
            for (i, &ki) in s.stiffness.iter().enumerate() {
                if ki > 0.0 && (self.thermal.is_none() || rest[k][i] != self.rest[k][i]) {
                    j.data
                        .set_motor(AXES[i], rest[k][i], 0.0, ki, self.beta * ki);
                }
            }
        }
        self.rest = rest;
        self.thermal = Some(t);
        Ok(work)
    }

    /// Stored elastic energy and damping power `sum c qdot^2` (J, W) now.
    pub(crate) fn energy_and_damping(
        &self,
        bodies: &RigidBodySet,
        impulse_joints: &ImpulseJointSet,
    ) -> Result<(f64, f64), SceneError> {
        let (q, v) = self.coordinates(bodies, impulse_joints)?;
        let mut power = 0.0;
        if self.beta > 0.0 {
            for (s, v) in self.springs.iter().zip(&v) {
                for (k, vi) in s.stiffness.iter().zip(v) {
                    power += self.beta * k * vi * vi;
                }
            }
        }
        Ok((self.energy(&q, &self.rest), power))
    }

    /// The member's axial force near end `end` (N, tension positive): the elastic force of
    /// the axial spring of the chain joint nearest that end.
    pub fn axial_force(
        &self,
        end: usize,
        bodies: &RigidBodySet,
        impulse_joints: &ImpulseJointSet,
    ) -> Option<f64> {
        let k = self.axial[end.min(1)];
        let s = self.springs.get(k)?;
        let (q, _) = joint_coordinates(bodies, impulse_joints, s.handle)?;
        Some(s.stiffness[0] * (q[0] - self.rest[k][0]))
    }

    /// The unit axis of the member from end 0 to end 1 (world).
    pub fn axis(&self) -> [f64; 3] {
        let r = self.chain.rotation();
        [r[(0, 0)], r[(0, 1)], r[(0, 2)]]
    }
}
