//! The creak plugin for a user's own rapier loop.

use rapier3d_f64::prelude::{
    GenericJoint, GenericJointBuilder, ImpulseJointSet, IntegrationParameters, JointAxesMask,
    MultibodyJointSet, Pose, RigidBody, RigidBodyAdditionalMassProps, RigidBodySet, Rotation,
    Vector,
};

use super::creak_joint::{CreakJointBuilder, StepClock};
use super::creak_joint_set::{CreakJointHandle, CreakJointSet};
use super::energy::EnergyLedger;
use super::frame_chain::FrameChainSet;
use super::seat_joint::{NormalInputs, SeatJointBuilder};
use super::seat_joint_set::{SeatJointHandle, SeatJointSet};
use super::thermal_member::{JointRef, ThermalMemberBuilder};
use super::thermal_member_set::{ThermalMemberHandle, ThermalMemberSet};
use super::SceneError;

/// Thermal creak as two phases around `PhysicsPipeline::step`.
///
/// ```text
/// creak.before_step(&delta_t, &bodies, &mut impulse_joints, &mut multibody_joints)?;
/// physics_pipeline.step(/* ... your usual arguments ... */);
/// creak.after_step(&integration_parameters, &bodies, &impulse_joints)?;
/// ```
///
/// `before_step` moves every member's rest elongation to its free thermal elongation for
/// the temperature changes `delta_t` (K, one entry per channel, relative to the stress-free
/// reference temperature), switches cables slack/taut, accounts the thermal work, and
/// writes each friction joint's row (anchor or slip). `after_step` reads the friction
/// joints' impulses (the last substep's: force = impulse / (dt / substeps)), runs their
/// friction laws' trial/commit, switches rows, records slip events and the energy ledger.
///
/// Requirements on the user's scene: the bodies joined by members and friction joints
/// have locked rotations (or are multibody links whose tree locks them), sleeping is off
/// (`can_sleep(false)`), and `num_internal_pgs_iterations >= 4` so that rows hold. The
/// substep length is taken as `dt / num_solver_iterations`: do not give the bodies
/// `additional_solver_iterations` (rapier would then run more substeps than that and the
/// forces read back would be scaled wrongly).
#[derive(Clone, Debug, Default)]
pub struct CreakPipeline {
    members: ThermalMemberSet,
    joints: CreakJointSet,
    seats: SeatJointSet,
    frames: FrameChainSet,
    energy: EnergyLedger,
    drained: super::event_drain::EventCursor,
    started: bool,
    time: f64,
    step: u64,
    last_stored: f64,
}

impl CreakPipeline {
    /// An empty pipeline.
    pub fn new() -> Self {
        Self::default()
    }

    /// The slip events completed since the last call, with the handle of the joint or
    /// seat that slipped, by breakaway step. Draining does not remove them from the
    /// joints' own event lists ([`super::CreakJoint::events`]).
    pub fn drain_events(&mut self) -> Vec<super::DrainedEvent> {
        self.drained.drain(&self.joints, &self.seats)
    }

    /// The thermal members.
    pub fn members(&self) -> &ThermalMemberSet {
        &self.members
    }

    /// Mutable access to the thermal members (e.g. to insert one bound to your own joint).
    pub fn members_mut(&mut self) -> &mut ThermalMemberSet {
        &mut self.members
    }

    /// The friction joints.
    pub fn joints(&self) -> &CreakJointSet {
        &self.joints
    }

    /// Mutable access to the friction joints.
    pub fn joints_mut(&mut self) -> &mut CreakJointSet {
        &mut self.joints
    }

    /// The seats (friction joints that slip in rotation).
    pub fn seats(&self) -> &SeatJointSet {
        &self.seats
    }

    /// Mutable access to the seats.
    pub fn seats_mut(&mut self) -> &mut SeatJointSet {
        &mut self.seats
    }

    /// The frame members (segment chains).
    pub fn frames(&self) -> &FrameChainSet {
        &self.frames
    }

    /// Mutable access to the frame members (e.g. to prescribe a through-section gradient
    /// with [`super::FrameChain::set_gradient`]).
    pub fn frames_mut(&mut self) -> &mut FrameChainSet {
        &mut self.frames
    }

    /// Create the rapier impulse joint of a seat, insert it, and register the seat. The
    /// bodies must be at their reference poses; the slider's rotations must be free.
    pub fn insert_seat(
        &mut self,
        builder: SeatJointBuilder,
        bodies: &RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
    ) -> Result<SeatJointHandle, SceneError> {
        let (generic, mut seat) = builder.build(bodies)?;
        let handle = impulse_joints.insert(seat.slider(), seat.pin(), generic, true);
        seat.bind(handle);
        Ok(self.seats.insert(seat))
    }

    /// Start the clock, the step count and the energy ledger again from the bodies'
    /// current state (after a relaxation to equilibrium: its steps are not the run's).
    pub(crate) fn restart(&mut self, bodies: &RigidBodySet, impulse_joints: &ImpulseJointSet) {
        let u = self.stored_energy(bodies, impulse_joints);
        self.energy = EnergyLedger::default();
        self.energy.initial = u + Self::kinetic_energy(bodies);
        self.energy.stored = u;
        self.energy.kinetic = Self::kinetic_energy(bodies);
        self.started = true;
        self.last_stored = u;
        self.time = 0.0;
        self.step = 0;
    }

    /// The energy ledger after the last step.
    pub fn energy(&self) -> &EnergyLedger {
        &self.energy
    }

    /// Simulated time (s): the sum of the `dt` of the steps seen by `after_step`.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Number of completed steps.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Create the rapier impulse joint of a friction joint, insert it, and register the
    /// creak joint. The bodies must be at their reference poses.
    pub fn insert_joint(
        &mut self,
        builder: CreakJointBuilder,
        bodies: &RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
    ) -> Result<CreakJointHandle, SceneError> {
        let (generic, mut joint) = builder.build(bodies)?;
        let handle = impulse_joints.insert(joint.slider(), joint.pin(), generic, true);
        joint.bind(handle);
        Ok(self.joints.insert(joint))
    }

    /// Create the rapier impulse joint of a thermal member, a strut or a cable
    /// ([`ThermalMemberBuilder::new`], [`ThermalMemberBuilder::cable`]; frames on the
    /// member axis, no axis locked: the bodies' rotations must be locked), insert it, and
    /// register the member. The bodies must be at their reference poses.
    pub fn insert_member(
        &mut self,
        builder: ThermalMemberBuilder,
        bodies: &RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
    ) -> Result<ThermalMemberHandle, SceneError> {
        // Everything is checked before the rapier joint goes in.
        let (axis, length) = builder.checked_reference(bodies)?;
        let (body_a, body_b) = builder.bodies();
        let (anchor_a, anchor_b) = builder.attachment();
        let frame_length = if builder.has_frames_at_ends() {
            0.0
        } else {
            length
        };
        let generic = member_joint(
            anchor_a,
            anchor_b,
            axis,
            frame_length,
            JointAxesMask::empty(),
        );
        let handle = impulse_joints.insert(body_a, body_b, generic, true);
        let member = builder
            .geometry(axis, length)
            .build(bodies, JointRef::Impulse { handle, axis: 0 })?;
        Ok(self.members.insert(member))
    }

    fn check_temperatures(&self, delta_t: &[f64]) -> Result<(), SceneError> {
        let need = self
            .members
            .iter()
            .map(|(_, m)| m.channel + 1)
            .chain(self.frames.iter().map(|(_, f)| f.channel + 1))
            .max()
            .unwrap_or(0);
        if delta_t.len() < need {
            return Err(SceneError::TemperatureChannels {
                expected: need,
                got: delta_t.len(),
            });
        }
        if let Some((channel, &value)) = delta_t.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SceneError::NonFiniteTemperature { channel, value });
        }
        Ok(())
    }

    /// Stored elastic energy of members, frame members and interfaces for the bodies'
    /// current state.
    pub fn stored_energy(&self, bodies: &RigidBodySet, impulse_joints: &ImpulseJointSet) -> f64 {
        let mut u = 0.0;
        for (_, m) in self.members.iter() {
            if let Some((e, _)) = m.elongation(bodies) {
                u += m.stored_energy(e);
            }
        }
        for (_, j) in self.joints.iter() {
            u += j.stored_energy();
        }
        for (_, f) in self.frames.iter() {
            u += f
                .energy_and_damping(bodies, impulse_joints)
                .map_or(f64::NAN, |(e, _)| e);
        }
        u
    }

    /// Kinetic energy of all dynamic bodies.
    ///
    /// rapier computes a body's mass (`RigidBody::mass`) from its colliders and
    /// additional mass properties only inside `PhysicsPipeline::step`; before the first
    /// step a body given its mass by `additional_mass_properties` reports zero. The
    /// additional mass is used then, so that the energy of bodies set moving before the
    /// first step (a quasi-static placement) is counted.
    pub fn kinetic_energy(bodies: &RigidBodySet) -> f64 {
        bodies
            .iter()
            .filter(|(_, b)| b.is_dynamic())
            .map(|(_, b)| 0.5 * body_mass(b) * b.linvel().length_squared() + rotational(b))
            .sum()
    }

    /// Phase 1, before `PhysicsPipeline::step`: thermal rest offsets, cable slack, rows.
    pub fn before_step(
        &mut self,
        delta_t: &[f64],
        bodies: &RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
    ) -> Result<(), SceneError> {
        self.check_temperatures(delta_t)?;
        if !self.started {
            self.started = true;
            let u = self.stored_energy(bodies, impulse_joints);
            self.energy.initial = u + Self::kinetic_energy(bodies);
            self.last_stored = u;
        }
        let work = self.apply_rows(delta_t, bodies, impulse_joints, multibody_joints)?;
        self.energy.thermal_work += work;
        Ok(())
    }

    /// Move every member's rest elongation to `delta_t`'s, write the members' springs and
    /// the joints' rows into rapier; returns the thermal work of the moves (J).
    fn apply_rows(
        &mut self,
        delta_t: &[f64],
        bodies: &RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
    ) -> Result<f64, SceneError> {
        let mut work = 0.0;
        for m in self.members.as_mut_slice() {
            let (e, _) = m.elongation(bodies).ok_or(SceneError::StaleHandle {
                what: "thermal member rigid body",
            })?;
            let rest = m.rest_elongation(delta_t[m.channel]);
            work += m.update_rest(rest, e);
            m.apply(impulse_joints, multibody_joints)?;
        }
        for f in self.frames.as_mut_slice() {
            work += f.apply(delta_t, bodies, impulse_joints)?;
        }
        for j in self.joints.as_mut_slice() {
            j.apply(impulse_joints)?;
        }
        let members = self.members.as_mut_slice();
        let chains = self.frames.as_mut_slice();
        for j in self.seats.as_mut_slice() {
            j.prime_normal(&NormalInputs {
                bodies,
                impulse_joints,
                members,
                chains,
            });
            j.apply(impulse_joints)?;
        }
        Ok(work)
    }

    /// Re-initialise the creak state after the caller has moved the bodies to a
    /// quasi-static equilibrium (all joints stuck, bodies moving slowly) at time `time` with
    /// temperature changes `delta_t`: members take the rest elongations of `delta_t`
    /// without the step-wise work estimate, and the ledger books the exact quasi-static
    /// thermal work (the change of stored energy: the move is lossless); `dropped_kinetic`
    /// (the kinetic energy the caller removed by zeroing velocities) is booked as damping.
    pub(crate) fn place(
        &mut self,
        time: f64,
        delta_t: &[f64],
        bodies: &RigidBodySet,
        impulse_joints: &mut ImpulseJointSet,
        multibody_joints: &mut MultibodyJointSet,
        dropped_kinetic: f64,
    ) -> Result<(), SceneError> {
        self.check_temperatures(delta_t)?;
        // The exact quasi-static work is booked below, not the step-wise estimate.
        self.apply_rows(delta_t, bodies, impulse_joints, multibody_joints)?;
        let stored = self.stored_energy(bodies, impulse_joints);
        let kinetic = Self::kinetic_energy(bodies);
        if self.started {
            self.energy.thermal_work += stored + kinetic - self.energy.stored;
            self.energy.damping += dropped_kinetic;
        } else {
            self.started = true;
            self.energy.initial = stored + kinetic;
        }
        self.energy.stored = stored;
        self.energy.kinetic = kinetic;
        self.last_stored = stored;
        self.time = time;
        Ok(())
    }

    /// Phase 2, after `PhysicsPipeline::step`: friction laws, events, energy.
    pub fn after_step(
        &mut self,
        params: &IntegrationParameters,
        bodies: &RigidBodySet,
        impulse_joints: &ImpulseJointSet,
    ) -> Result<(), SceneError> {
        let dt = params.dt;
        let h = dt / params.num_solver_iterations.max(1) as f64;
        self.time += dt;
        let mut stored = 0.0;
        let mut damping = 0.0;
        for (_, m) in self.members.iter() {
            let (e, de) = m.elongation(bodies).ok_or(SceneError::StaleHandle {
                what: "thermal member rigid body",
            })?;
            if !(e.is_finite() && de.is_finite()) {
                return Err(SceneError::Diverged { step: self.step });
            }
            stored += m.stored_energy(e);
            if m.is_taut() {
                damping += m.damping * de * de * dt;
            }
        }
        for (_, f) in self.frames.iter() {
            let (e, power) = f.energy_and_damping(bodies, impulse_joints)?;
            if !e.is_finite() {
                return Err(SceneError::Diverged { step: self.step });
            }
            stored += e;
            damping += power * dt;
        }
        let mut friction = 0.0;
        let clock = StepClock {
            substep: h,
            dt,
            time: self.time,
            step: self.step,
        };
        let last = self.last_stored;
        for j in self.joints.as_mut_slice() {
            let stored_now = stored + j.stored_energy();
            friction += j.update(bodies, impulse_joints, &clock, stored_now)?;
            j.set_pending_energy(last);
        }
        for (_, j) in self.joints.iter() {
            stored += j.stored_energy();
        }
        let sources = NormalInputs {
            bodies,
            impulse_joints,
            members: self.members.as_mut_slice(),
            chains: self.frames.as_mut_slice(),
        };
        for j in self.seats.as_mut_slice() {
            friction += j.update(&sources, &clock, (stored, last))?;
        }
        self.energy.stored = stored;
        self.energy.kinetic = Self::kinetic_energy(bodies);
        self.energy.friction += friction;
        self.energy.damping += damping;
        self.last_stored = stored;
        self.step += 1;
        Ok(())
    }
}

/// The rotational kinetic energy of a body (J): exactly zero for a body that does not turn.
fn rotational(b: &RigidBody) -> f64 {
    let w = b.angvel();
    if w == Vector::ZERO {
        return 0.0;
    }
    let lin = 0.5 * b.mass() * b.linvel().length_squared();
    (b.kinetic_energy() - lin).max(0.0)
}

/// The mass of a body (kg), also before rapier's first step computed it.
fn body_mass(b: &RigidBody) -> f64 {
    let m = b.mass();
    if m > 0.0 {
        return m;
    }
    match b.mass_properties().additional_local_mprops.as_deref() {
        Some(RigidBodyAdditionalMassProps::MassProps(p)) => p.mass(),
        Some(RigidBodyAdditionalMassProps::Mass(m)) => *m,
        None => 0.0,
    }
}

/// The rapier joint of an axial member: frame 1 at `r1 + length * axis` on body 1, frame 2
/// at `r2` on body 2, both with their X axis on `axis`, with `locked` axes locked (none for
/// rotation-locked node bodies, the angular axes for a multibody tree joint). The spring
/// itself is written by the pipeline (motor or multibody spring on X).
pub(crate) fn member_joint(
    r1: [f64; 3],
    r2: [f64; 3],
    axis: [f64; 3],
    length: f64,
    locked: JointAxesMask,
) -> GenericJoint {
    let u = Vector::new(axis[0], axis[1], axis[2]);
    let rot = Rotation::from_rotation_arc(Vector::X, u);
    let f1 = Vector::new(r1[0], r1[1], r1[2]) + u * length;
    let f2 = Vector::new(r2[0], r2[1], r2[2]);
    GenericJointBuilder::new(locked)
        .local_frame1(Pose::from_parts(f1, rot))
        .local_frame2(Pose::from_parts(f2, rot))
        .build()
}
