//! Seats: friction joints whose slip is a rotation (a pin in a clevis, a ball in a
//! spherical socket), with limits that may follow the normal load through the seat.

use rapier3d_f64::prelude::{
    GenericJoint, GenericJointBuilder, ImpulseJointHandle, ImpulseJointSet, JointAxesMask,
    JointAxis, MotorModel, Pose, RigidBodyHandle, RigidBodySet, Rotation, Vector,
};

use super::creak_joint::StepClock;
use super::events::SlipEvent;
use super::frame_chain::FrameChain;
use super::thermal_member::ThermalMember;
use super::SceneError;
use crate::friction::{FrictionInput, FrictionLaw, StickSlip};
use crate::structure::SlipKind;

/// Stiffness of the rigid angle anchor (an `AccelerationBased` motor this stiff is a hard
/// angle constraint with a moment cap), as the axial joints' anchor.
const RIGID_ANCHOR: f64 = 1e20;
/// Damping of the slip rows (hard zero-relative-angular-velocity rows with moment caps).
const HARD_DAMPING: f64 = 1e20;
/// A row is saturated when its moment is this close (relative) to its cap.
const SATURATION: f64 = 1e-9;
/// The moment cap of a held seat's anchors (N m): no seat reaches it.
const HELD_CAP: f64 = 1e30;
/// Steps a seat is held after a quasi-static placement: the solver builds the anchors'
/// moments up from its warm start over the first steps, and a seat near its limit read
/// them as a saturation (measured: a ball seat 0.2 % below its limit slipped at the first
/// step of every window, 19 steps before the fixed run's breakaway).
pub(crate) const PLACEMENT_HOLD_STEPS: u32 = 5;

/// What rotates at a seat.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SeatKind {
    /// A pin in a clevis: rotation about the unit world axis `axis`; the other two relative
    /// rotations and the translations are locked.
    Pin {
        /// Unit pin axis (normalised by the builder).
        axis: [f64; 3],
    },
    /// A ball in a socket: three rotations, translations locked; the limit is on the
    /// magnitude of the moment vector.
    Ball,
}

impl SeatKind {
    /// The structure's slip kind of this seat.
    pub fn slip_kind(self) -> SlipKind {
        match self {
            SeatKind::Pin { .. } => SlipKind::Pin,
            SeatKind::Ball => SlipKind::Ball,
        }
    }

    fn axes(self) -> usize {
        match self {
            SeatKind::Pin { .. } => 1,
            SeatKind::Ball => 3,
        }
    }
}

/// Where a seat's normal load comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum NormalSource {
    /// The law's limits are fixed (or its normal load is set by the caller).
    Fixed,
    /// The axial forces of these thermal members (indices in the pipeline's member set),
    /// each step: a ball's normal load is their compression, a pin's the magnitude of the
    /// resultant they carry through it.
    Members(Vec<usize>),
    /// Thermal members (indices in the pipeline's member set) and frame members (indices
    /// in its frame set, with the end at the seat: its axial force near that end), as
    /// [`NormalSource::Members`].
    Scene {
        /// Thermal member indices.
        members: Vec<usize>,
        /// `(frame index, end 0 or 1)`.
        frames: Vec<(usize, usize)>,
    },
}

/// The rows a seat currently has in rapier's solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SeatRow {
    /// Stuck: angle anchors holding rapier's joint angles at `angles` (rad; frame-1 axes),
    /// each capped at the static limit.
    Anchor {
        /// Held angles about the joint's X, Y, Z axes (a pin uses X only).
        angles: [f64; 3],
    },
    /// Slipping: zero-relative-angular-velocity rows whose caps add up to the kinetic
    /// moment along the unit slip direction `direction` (frame-1 axes).
    Slip {
        /// Unit slip direction.
        direction: [f64; 3],
    },
}

/// A seat between a slider body (rapier body 1, e.g. a member's ball end) and a pin body
/// (body 2, the socket or clevis), both at the seat: a stick-slip joint in rotation with
/// angle memory while stuck. Relative rotation: the pin's relative to the slider, measured
/// as rapier measures its joint angles (`2 asin` of the relative quaternion's imaginary
/// parts in the joint frame). The moment `M` is the angular rows' impulse over the substep
/// (frame-1 axes). The friction law sees the pin's moment about its axis (signed), or the
/// ball's moment magnitude `|M|` (isotropic) with the slip measured along the path.
#[derive(Clone, Debug)]
pub struct SeatJoint {
    slider: RigidBodyHandle,
    pin: RigidBodyHandle,
    kind: SeatKind,
    frame: Rotation,
    /// The seat's centre on the pin body, relative to its origin (world axes at build).
    pin_anchor: [f64; 3],
    law: Box<dyn FrictionLaw>,
    normal_source: NormalSource,
    joint: Option<ImpulseJointHandle>,
    pub(crate) index: usize,
    row: SeatRow,
    applied: Option<(SeatRow, f64)>,
    angles: [f64; 3],
    velocity: [f64; 3],
    moment: [f64; 3],
    slip: f64,
    normal: Option<f64>,
    lifts: usize,
    /// Held stuck whatever the moment (a relaxation to equilibrium before a run).
    held: bool,
    /// Steps still held after a quasi-static placement ([`PLACEMENT_HOLD_STEPS`]).
    settle: u32,
    pending: Option<SlipEvent>,
    events: Vec<SlipEvent>,
    friction_work: f64,
}

/// Builds a [`SeatJoint`] and the rapier [`GenericJoint`] it drives.
#[derive(Clone, Debug)]
pub struct SeatJointBuilder {
    joint: SeatJoint,
}

fn v3(a: [f64; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

fn norm3(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

impl SeatJointBuilder {
    /// A seat between `pin` and `slider` (rapier bodies; the slider's rotations must be
    /// free where the seat slips) of kind `kind`, with law `law` (its limits are moments,
    /// N m).
    pub fn new(
        pin: RigidBodyHandle,
        slider: RigidBodyHandle,
        kind: SeatKind,
        law: Box<dyn FrictionLaw>,
    ) -> Self {
        Self {
            joint: SeatJoint {
                slider,
                pin,
                kind,
                frame: Rotation::IDENTITY,
                pin_anchor: [0.0; 3],
                law,
                normal_source: NormalSource::Fixed,
                joint: None,
                index: 0,
                row: SeatRow::Anchor { angles: [0.0; 3] },
                applied: None,
                angles: [0.0; 3],
                velocity: [0.0; 3],
                moment: [0.0; 3],
                slip: 0.0,
                normal: None,
                lifts: 0,
                held: false,
                settle: 0,
                pending: None,
                events: Vec::new(),
                friction_work: 0.0,
            },
        }
    }

    /// Where the normal load comes from (default [`NormalSource::Fixed`]).
    #[must_use]
    pub fn normal_source(mut self, source: NormalSource) -> Self {
        self.joint.normal_source = source;
        self
    }

    /// The seat's centre on the pin body relative to the body's origin (m, world axes;
    /// default the origin): a socket on the ground body sits at its node's position.
    #[must_use]
    pub fn pin_anchor(mut self, anchor: [f64; 3]) -> Self {
        self.joint.pin_anchor = anchor;
        self
    }

    /// The rapier joint for the bodies' current (reference) poses and the seat (not yet
    /// bound). Insert with `insert(slider, pin, generic, true)` and [`SeatJoint::bind`], or
    /// use [`super::CreakPipeline::insert_seat`].
    pub fn build(self, bodies: &RigidBodySet) -> Result<(GenericJoint, SeatJoint), SceneError> {
        let mut j = self.joint;
        let stale = SceneError::StaleHandle {
            what: "seat rigid body",
        };
        let s = bodies.get(j.slider).ok_or(stale.clone())?;
        let p = bodies.get(j.pin).ok_or(stale)?;
        if let SeatKind::Pin { axis } = j.kind {
            let l = norm3(axis);
            if !(l.is_finite() && l > 0.0) {
                return Err(SceneError::OutOfRange {
                    parameter: "seat.axis".into(),
                    value: l,
                    range: "finite, non-zero length",
                });
            }
            let a = [axis[0] / l, axis[1] / l, axis[2] / l];
            j.kind = SeatKind::Pin { axis: a };
            j.frame = Rotation::from_rotation_arc(Vector::X, v3(a));
        }
        // The joint frames coincide at the pin's centre in the reference state, with the
        // same world orientation: every joint angle starts at zero.
        let anchor = v3(j.pin_anchor);
        let offset = p.translation() + anchor - s.translation();
        let f1 = Pose::from_parts(
            s.rotation().inverse() * offset,
            s.rotation().inverse() * j.frame,
        );
        let f2 = Pose::from_parts(
            p.rotation().inverse() * anchor,
            p.rotation().inverse() * j.frame,
        );
        let locked = match j.kind {
            SeatKind::Pin { .. } => JointAxesMask::LOCKED_REVOLUTE_AXES,
            SeatKind::Ball => JointAxesMask::LOCKED_SPHERICAL_AXES,
        };
        let generic = GenericJointBuilder::new(locked)
            .local_frame1(f1)
            .local_frame2(f2)
            .build();
        if j.law.committed_state().is_slipping() {
            j.row = SeatRow::Slip {
                direction: [1.0, 0.0, 0.0],
            };
        }
        Ok((generic, j))
    }
}

const ANGULAR: [JointAxis; 3] = [JointAxis::AngX, JointAxis::AngY, JointAxis::AngZ];

/// What a seat reads its normal load from: the bodies, the joints and the pipeline's
/// thermal members and frame chains.
pub(crate) struct NormalInputs<'a> {
    pub bodies: &'a RigidBodySet,
    pub impulse_joints: &'a ImpulseJointSet,
    pub members: &'a [ThermalMember],
    pub chains: &'a [FrameChain],
}

/// What the solver's rows tell the law after a step.
struct Reading {
    angles: [f64; 3],
    velocity: [f64; 3],
    moment: [f64; 3],
    /// The caps the rows had in this step (N m).
    caps: [f64; 3],
}

impl SeatJoint {
    /// Bind the seat to the rapier impulse joint that carries its rows.
    pub fn bind(&mut self, handle: ImpulseJointHandle) {
        self.joint = Some(handle);
        self.applied = None;
    }

    /// Slider body (rapier body 1).
    pub fn slider(&self) -> RigidBodyHandle {
        self.slider
    }

    /// Pin body (rapier body 2).
    pub fn pin(&self) -> RigidBodyHandle {
        self.pin
    }

    /// Pin or ball.
    pub fn kind(&self) -> SeatKind {
        self.kind
    }

    /// The friction law (its limits are moments, N m).
    pub fn law(&self) -> &dyn FrictionLaw {
        self.law.as_ref()
    }

    /// Committed stick/slip state.
    pub fn state(&self) -> StickSlip {
        self.law.committed_state()
    }

    /// The rows currently in the solver.
    pub fn row(&self) -> SeatRow {
        self.row
    }

    /// rapier's joint angles at the end of the last step (rad, joint X, Y, Z axes; a pin
    /// uses X, its axis).
    pub fn angles(&self) -> [f64; 3] {
        self.angles
    }

    /// Relative angular velocity (pin minus slider) at the end of the last step (rad/s,
    /// joint axes).
    pub fn angular_velocity(&self) -> [f64; 3] {
        self.velocity
    }

    /// The seat's moment in the last substep of the last step (N m, joint axes).
    pub fn moment(&self) -> [f64; 3] {
        self.moment
    }

    /// The slip the law sees (rad): a pin's angle; a ball's rotation accumulated along
    /// its slip directions.
    pub fn slip(&self) -> f64 {
        self.slip
    }

    /// The normal load used in the last step (N), for a load-dependent law.
    pub fn normal_load(&self) -> Option<f64> {
        self.normal
    }

    /// How many times the seat lifted (its normal load fell to zero: it carried nothing).
    pub fn lift_count(&self) -> usize {
        self.lifts
    }

    /// Completed slip events, oldest first (`joint` is the seat's index in its set; `slip`
    /// and `force` fields are rotations, rad, and moments, N m).
    pub fn events(&self) -> &[SlipEvent] {
        &self.events
    }

    /// The slip in progress, if slipping.
    pub fn pending_event(&self) -> Option<&SlipEvent> {
        self.pending.as_ref()
    }

    /// Work dissipated by the seat so far (J).
    pub fn friction_work(&self) -> f64 {
        self.friction_work
    }

    /// rapier's joint angles and the relative angular velocity (joint axes) now.
    pub fn measure(
        &self,
        bodies: &RigidBodySet,
        impulse_joints: &ImpulseJointSet,
    ) -> Option<([f64; 3], [f64; 3])> {
        let j = impulse_joints.get(self.joint?)?;
        self.measure_with(bodies, &j.data)
    }

    fn measure_with(
        &self,
        bodies: &RigidBodySet,
        generic: &GenericJoint,
    ) -> Option<([f64; 3], [f64; 3])> {
        let s = bodies.get(self.slider)?;
        let p = bodies.get(self.pin)?;
        let r1 = s.rotation() * generic.local_frame1.rotation;
        let r2 = p.rotation() * generic.local_frame2.rotation;
        let mut q = r1.inverse() * r2;
        if r1.dot(r2) < 0.0 {
            q = -q;
        }
        let angle = |c: f64| 2.0 * c.clamp(-1.0, 1.0).asin();
        let w = r1.inverse() * (p.angvel() - s.angvel());
        Some(([angle(q.x), angle(q.y), angle(q.z)], [w.x, w.y, w.z]))
    }

    /// The normal load from the members of `source` (N, compressive positive for a ball).
    fn normal_from(&self, sources: &NormalInputs<'_>) -> Option<f64> {
        let (list, frames): (&[usize], &[(usize, usize)]) = match &self.normal_source {
            NormalSource::Fixed => return None,
            NormalSource::Members(list) => (list, &[]),
            NormalSource::Scene { members, frames } => (members, frames),
        };
        let (members, bodies) = (sources.members, sources.bodies);
        let mut forces = Vec::with_capacity(frames.len() + list.len());
        for &(f, end) in frames {
            let c = sources.chains.get(f)?;
            let n = c.axial_force(end, bodies, sources.impulse_joints)?;
            // The member's axis pointing away from the seat (at its end `end`).
            let a = c.axis();
            forces.push((n, if end == 0 { a } else { a.map(|x| -x) }));
        }
        for &i in list {
            let m = members.get(i)?;
            let (e, _) = m.elongation(bodies)?;
            // Unit vector of the member pointing away from the slider.
            let away = if m.body_a == self.slider {
                m.axis
            } else {
                m.axis.map(|x| -x)
            };
            forces.push((m.elastic_force(e), away));
        }
        Some(self.kind.slip_kind().normal_load(forces))
    }

    /// Write the rows for the committed state (and the law's current limits) into the
    /// rapier joint, if they changed.
    pub(crate) fn apply(&mut self, impulse_joints: &mut ImpulseJointSet) -> Result<(), SceneError> {
        let cap = match self.row {
            SeatRow::Anchor { .. } if self.held || self.settle > 0 => HELD_CAP,
            SeatRow::Anchor { .. } => self.law.static_limit(),
            SeatRow::Slip { .. } => self.law.kinetic_limit(),
        };
        if self.applied == Some((self.row, cap)) {
            return Ok(());
        }
        let handle = self.joint.ok_or(SceneError::StaleHandle {
            what: "unbound seat",
        })?;
        let j = impulse_joints
            .get_mut(handle, false)
            .ok_or(SceneError::StaleHandle {
                what: "seat impulse joint",
            })?;
        for (i, &ax) in ANGULAR.iter().enumerate().take(self.kind.axes()) {
            match self.row {
                SeatRow::Anchor { angles } => {
                    j.data.set_motor(ax, angles[i], 0.0, RIGID_ANCHOR, 0.0);
                    j.data.set_motor_model(ax, MotorModel::AccelerationBased);
                    j.data.set_motor_max_force(ax, cap);
                }
                SeatRow::Slip { direction } => {
                    j.data.set_motor(ax, 0.0, 0.0, 0.0, HARD_DAMPING);
                    j.data.set_motor_model(ax, MotorModel::ForceBased);
                    j.data.set_motor_max_force(ax, cap * direction[i].abs());
                }
            }
        }
        self.applied = Some((self.row, cap));
        Ok(())
    }

    fn read(
        &self,
        bodies: &RigidBodySet,
        impulse_joints: &ImpulseJointSet,
        substep: f64,
    ) -> Result<Reading, SceneError> {
        let handle = self.joint.ok_or(SceneError::StaleHandle {
            what: "unbound seat",
        })?;
        let j = impulse_joints.get(handle).ok_or(SceneError::StaleHandle {
            what: "seat impulse joint",
        })?;
        let (angles, velocity) =
            self.measure_with(bodies, &j.data)
                .ok_or(SceneError::StaleHandle {
                    what: "seat rigid body",
                })?;
        let mut moment = [0.0; 3];
        let mut caps = [0.0; 3];
        for i in 0..self.kind.axes() {
            let m = j.data.motors[3 + i];
            moment[i] = m.impulse / substep;
            caps[i] = m.max_force;
        }
        Ok(Reading {
            angles,
            velocity,
            moment,
            caps,
        })
    }

    /// The law's input from a reading: the slip direction (unit, joint axes), the moment
    /// the seat would have to carry to stay stuck, and the slip velocity along the
    /// direction. A saturated anchor means the demand is at least its cap; an unsaturated
    /// slip row means the solver arrested the slip.
    fn law_input(&self, r: &Reading) -> ([f64; 3], f64, f64) {
        let n = self.kind.axes();
        let sat = |i: usize| r.moment[i].abs() >= r.caps[i] * (1.0 - SATURATION);
        let mag = norm3(r.moment);
        let along =
            |d: [f64; 3]| d[0] * r.velocity[0] + d[1] * r.velocity[1] + d[2] * r.velocity[2];
        let moment_dir = if mag > 0.0 {
            [r.moment[0] / mag, r.moment[1] / mag, r.moment[2] / mag]
        } else {
            [1.0, 0.0, 0.0]
        };
        match (self.kind, self.row) {
            (SeatKind::Pin { .. }, SeatRow::Anchor { .. }) if sat(0) => {
                let m = r.moment[0];
                (
                    [1.0, 0.0, 0.0],
                    m.signum() * m.abs().max(r.caps[0]),
                    r.velocity[0],
                )
            }
            (SeatKind::Pin { .. }, _) if matches!(self.row, SeatRow::Slip { .. }) && sat(0) => {
                ([1.0, 0.0, 0.0], r.moment[0], r.velocity[0])
            }
            (SeatKind::Pin { .. }, _) => ([1.0, 0.0, 0.0], r.moment[0], 0.0),
            (SeatKind::Ball, SeatRow::Anchor { .. }) if (0..n).any(sat) => {
                let cap = r.caps.iter().copied().fold(0.0, f64::max);
                (moment_dir, mag.max(cap), along(moment_dir))
            }
            (SeatKind::Ball, SeatRow::Anchor { .. }) => (moment_dir, mag, 0.0),
            (SeatKind::Ball, SeatRow::Slip { direction }) => {
                let cap = self.applied.map_or(0.0, |(_, c)| c);
                if mag >= cap * (1.0 - SATURATION) {
                    (direction, mag, along(direction))
                } else {
                    (direction, mag, 0.0)
                }
            }
        }
    }

    /// After a rapier step: read the moment, update the normal load, run the law's
    /// trial/commit, switch the rows, record slip events. `members` are the pipeline's
    /// thermal members (the normal load's source), `stored` the scene's stored elastic
    /// energy now and `stored_before` the last step's. Returns the friction work (J).
    pub(crate) fn update(
        &mut self,
        sources: &NormalInputs<'_>,
        clock: &StepClock,
        stored: (f64, f64),
    ) -> Result<f64, SceneError> {
        let (bodies, impulse_joints) = (sources.bodies, sources.impulse_joints);
        let r = self.read(bodies, impulse_joints, clock.substep)?;
        if self.held || self.settle > 0 {
            self.settle = self.settle.saturating_sub(1);
            self.angles = r.angles;
            self.velocity = r.velocity;
            self.moment = r.moment;
            return Ok(0.0);
        }
        self.refresh_normal(sources);
        let (direction, hold, velocity) = self.law_input(&r);
        let (prev_slip, prev_moment) = (self.slip, self.held());
        let step_slip = match self.kind {
            SeatKind::Pin { .. } => r.angles[0] - self.angles[0],
            SeatKind::Ball => (0..3)
                .map(|i| direction[i] * (r.angles[i] - self.angles[i]))
                .sum(),
        };
        let slip = prev_slip + step_slip;
        let was = self.law.committed_state();
        let out = self.law.trial(&FrictionInput {
            slip,
            velocity,
            hold_force: hold,
            dt: clock.dt,
        });
        self.law.commit();
        let now = out.state;
        let work: f64 = (0..3)
            .map(|i| r.moment[i] * (r.angles[i] - self.angles[i]))
            .sum();
        self.friction_work += work;
        if let Some(p) = self.pending.as_mut() {
            p.friction_work += work;
        }
        let (time, step) = (clock.time, clock.step);
        match (was.is_slipping(), now.is_slipping()) {
            (false, true) => {
                self.open(now, time, step, prev_slip, prev_moment, stored.1);
                self.row = SeatRow::Slip { direction };
            }
            (true, false) => {
                self.row = SeatRow::Anchor { angles: r.angles };
                self.close(time, step, slip, hold, stored.0);
            }
            (true, true) => {
                if now != was {
                    self.close(time, step, slip, hold, stored.0);
                    self.open(now, time, step, slip, hold, stored.0);
                }
                // Slide along the motion (which follows the moment), or along the moment
                // where the motion stopped while the demand still exceeds the limit.
                let w = norm3(r.velocity);
                let next = if velocity > 0.0 && w > 0.0 {
                    [r.velocity[0] / w, r.velocity[1] / w, r.velocity[2] / w]
                } else {
                    direction
                };
                self.row = match self.kind {
                    SeatKind::Ball => SeatRow::Slip { direction: next },
                    SeatKind::Pin { .. } => SeatRow::Slip {
                        direction: [now.direction(), 0.0, 0.0],
                    },
                };
            }
            (false, false) => {}
        }
        self.angles = r.angles;
        self.velocity = r.velocity;
        self.moment = r.moment;
        self.slip = slip;
        Ok(work)
    }

    /// After a quasi-static placement: held for the next `steps` steps (the anchors'
    /// moments build up in the solver), then back to its law.
    pub(crate) fn settle_after_placement(&mut self, steps: u32) {
        self.settle = steps;
    }

    /// Hold the seat stuck on its anchors whatever the moment (`true`), or give it back to
    /// its law (`false`: its normal load is read again before the next step).
    pub(crate) fn set_held(&mut self, held: bool) {
        self.held = held;
        if !held {
            self.normal = None;
        }
    }

    /// Set the law's normal load from the seat's sources (nothing for fixed limits).
    fn refresh_normal(&mut self, sources: &NormalInputs<'_>) {
        if let Some(n) = self.normal_from(sources) {
            let was_lifted = self.lifted();
            self.law.set_normal_load(n);
            self.normal = Some(n);
            if self.lifted() && !was_lifted {
                self.lifts += 1;
            }
        }
    }

    /// Before the first step: the normal load of the state the scene starts in (a
    /// load-dependent seat would otherwise start at the limits it was built with).
    pub(crate) fn prime_normal(&mut self, sources: &NormalInputs<'_>) {
        if self.normal.is_none() {
            self.refresh_normal(sources);
        }
    }

    /// `true` while a load-dependent seat carries nothing (its normal load is gone).
    pub fn lifted(&self) -> bool {
        match (self.law.normal_dependence(), self.normal) {
            (Some(d), Some(n)) => d.lifted(n),
            _ => false,
        }
    }

    /// The held moment the law saw last: a pin's signed moment, a ball's magnitude (N m).
    pub fn held(&self) -> f64 {
        match self.kind {
            SeatKind::Pin { .. } => self.moment[0],
            SeatKind::Ball => norm3(self.moment),
        }
    }

    fn open(
        &mut self,
        direction: StickSlip,
        time: f64,
        step: u64,
        slip: f64,
        moment: f64,
        stored: f64,
    ) {
        self.pending = Some(SlipEvent {
            joint: self.index,
            direction,
            breakaway_time: time,
            breakaway_step: step,
            stick_time: f64::NAN,
            stick_step: 0,
            slip_before: slip,
            slip_after: f64::NAN,
            step: f64::NAN,
            force_before: moment,
            force_after: f64::NAN,
            // Holds the stored energy before the slip until the event closes.
            energy_released: stored,
            friction_work: 0.0,
        });
    }

    fn close(&mut self, time: f64, step: u64, slip: f64, moment: f64, stored: f64) {
        if let Some(mut p) = self.pending.take() {
            p.stick_time = time;
            p.stick_step = step;
            p.slip_after = slip;
            p.step = slip - p.slip_before;
            p.force_after = moment;
            p.energy_released -= stored;
            self.events.push(p);
        }
    }
}
