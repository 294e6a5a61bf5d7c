//! Stick-slip friction joints: per-joint state and the rapier row they drive.

use rapier3d_f64::prelude::{
    GenericJoint, GenericJointBuilder, ImpulseJointHandle, ImpulseJointSet, JointAxesMask,
    JointAxis, MotorModel, Pose, RigidBodyHandle, RigidBodySet, Rotation, Vector,
};

use super::events::SlipEvent;
use super::friction_joint::Lateral;
use super::SceneError;
use crate::friction::{FrictionInput, FrictionLaw, FrictionOutput, Presliding, StickSlip};

/// Stiffness of the rigid position anchor (an `AccelerationBased` motor this stiff is a
/// hard position constraint with a force cap: error gain `1/h`, compliance `1/(h^2 S)`).
const RIGID_ANCHOR: f64 = 1e20;
/// Damping of the slip row (a hard zero-relative-velocity row with a force cap).
const HARD_DAMPING: f64 = 1e20;
/// A row is saturated when its impulse is this close (relative) to its cap.
const SATURATION: f64 = 1e-9;

/// The step a joint update belongs to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StepClock {
    /// Substep length (s): the joint force is the last substep's impulse over it.
    pub substep: f64,
    /// Step length (s).
    pub dt: f64,
    /// Time at the end of the step (s).
    pub time: f64,
    /// Index of the step (the first is 0).
    pub step: u64,
}

/// The row a friction joint currently has in rapier's solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointRow {
    /// Stuck: a position anchor holding the slip at `slip` (m), capped at `Fs`.
    Anchor {
        /// The slip `dx` the anchor holds.
        slip: f64,
    },
    /// Slipping: a zero-relative-velocity row capped at `Fk`.
    Slip {
        /// `+1` or `-1`.
        direction: f64,
    },
    /// A compliant law (presliding): a spring row of the law's consistent tangent
    /// `stiffness` about `slip`, chosen so that it gives the law's force `force` at the
    /// slip where the law was last committed (`F ~ force + stiffness (dx - dx_c)`),
    /// re-linearised every step. A zero tangent (the law yields at a constant force) is a
    /// zero-relative-velocity row capped at `|force|`.
    Compliant {
        /// The slip at which the spring row gives no force (m).
        slip: f64,
        /// The law's tangent `dF/d(slip)` (N/m); zero for a yield at constant force.
        stiffness: f64,
        /// The law's committed force (N).
        force: f64,
    },
}

/// A compliant law's tangent below this fraction of its presliding stiffness is a yield
/// at constant force (a capped velocity row instead of a spring about a far anchor).
const ZERO_TANGENT: f64 = 1e-9;

/// Below this `k h^2 (1/m1 + 1/m2)` (the square of the joint mode's `omega h` on its own
/// two bodies) a compliant spring row is integrated explicitly; the explicit limit is 4.
const EXPLICIT_SPRING_LIMIT: f64 = 1.0;

/// The fraction of the implicit term `k h v_new` a compliant spring row keeps when it is
/// integrated explicitly (exactly zero would make rapier's row rigid).
const EXPLICIT_SPRING_THETA: f64 = 1e-6;

/// The motor damping (N s/m) that makes a rate-independent compliant law's spring row of
/// stiffness `k` integrate the joint's own mode without numerical damping.
///
/// rapier's force-based motor is implicit Euler in the spring: with damping `c` the row
/// gives `F = k (x0 - x - h v_new) - c v_new` over a substep `h`, which damps the mode at
/// `omega h / 2` (measured: 1.1 % at h = 5e-6 s on a 711 Hz joint, where the reduced-order
/// model keeps its ringing). `c = -(1 - theta) k h` leaves `F = k (x0 - x - theta h
/// v_new)`, a scheme whose amplitude per step is `(1 + theta a)^(-1/2)` with `a = (omega
/// h)^2`, stable while `a / (1 + theta a) <= 4`. With `a` (estimated on the joint's own two
/// bodies) below [`EXPLICIT_SPRING_LIMIT`] the row is explicit (`theta` 1e-6: no damping
/// to round-off); above it `theta = 1/4`, stable at any step (damping `omega h / 8`).
/// Zero `h` (before the first step, or a rate-dependent law whose tangent already carries
/// its own rate terms) leaves rapier's implicit row.
fn spring_damping(k: f64, h: f64, inv_mass: f64) -> f64 {
    -(1.0 - spring_theta(k * h * h * inv_mass)) * k * h
}

/// The implicit fraction `theta` of a compliant spring row whose mode has `a = (omega
/// h)^2` on its own two bodies ([`spring_damping`]); the row damps that mode numerically at
/// `zeta = theta omega h / 2`.
pub(crate) fn spring_theta(a: f64) -> f64 {
    if a < EXPLICIT_SPRING_LIMIT {
        EXPLICIT_SPRING_THETA
    } else {
        0.25
    }
}

/// A stick-slip friction joint between a slider body (rapier body 1) and a pin body
/// (body 2) along a fixed world slip axis `s` (the bodies' rotations must be locked).
///
/// Slip `dx = ((x_pin + r_pin) - (x_slider + r_slider)) . s - d0 + initial_slip`; the
/// interface force `F` acts `+F s` on the slider and `-F s` on the pin.
#[derive(Clone, Debug)]
pub struct CreakJoint {
    slider: RigidBodyHandle,
    pin: RigidBodyHandle,
    anchor_slider: [f64; 3],
    anchor_pin: [f64; 3],
    axis: [f64; 3],
    offset: f64,
    initial_slip: f64,
    lateral: Lateral,
    tangential_stiffness: Option<f64>,
    law: Box<dyn FrictionLaw>,
    joint: Option<ImpulseJointHandle>,
    pub(crate) index: usize,
    // State.
    row: JointRow,
    /// The row written into rapier and the substep it was written for.
    applied: Option<(JointRow, f64)>,
    /// The solver substep (s) of the last step for a rate-independent compliant law (zero
    /// before the first step and for a rate-dependent law): see [`spring_damping`].
    substep: f64,
    /// `1 / m_slider + 1 / m_pin` (1/kg) of the dynamic bodies, read at the last step.
    inv_mass: f64,
    slip: f64,
    velocity: f64,
    force: f64,
    pending: Option<SlipEvent>,
    pending_energy: f64,
    events: Vec<SlipEvent>,
    friction_work: f64,
}

/// Builds a [`CreakJoint`] and the rapier [`GenericJoint`] it drives.
#[derive(Clone, Debug)]
pub struct CreakJointBuilder {
    joint: CreakJoint,
}

impl CreakJointBuilder {
    /// A joint between `pin` and `slider` (the order of
    /// [`FrictionJointModel::new`](super::FrictionJointModel::new)) slipping along the unit
    /// world axis `axis`, with the law `law` (its committed state is the joint's initial
    /// state). Attachment points default to the body centres; the reference offset `d0` to
    /// zero.
    pub fn new(
        pin: RigidBodyHandle,
        slider: RigidBodyHandle,
        axis: [f64; 3],
        law: Box<dyn FrictionLaw>,
    ) -> Self {
        Self {
            joint: CreakJoint {
                slider,
                pin,
                anchor_slider: [0.0; 3],
                anchor_pin: [0.0; 3],
                axis,
                offset: 0.0,
                initial_slip: 0.0,
                lateral: Lateral::Locked,
                tangential_stiffness: None,
                law,
                joint: None,
                index: 0,
                row: JointRow::Anchor { slip: 0.0 },
                applied: None,
                substep: 0.0,
                inv_mass: 0.0,
                slip: 0.0,
                velocity: 0.0,
                force: 0.0,
                pending: None,
                pending_energy: 0.0,
                events: Vec::new(),
                friction_work: 0.0,
            },
        }
    }

    /// Attachment points relative to the body centres, world axes (m), pin first: the
    /// joint acts between `x_pin + r_pin` and `x_slider + r_slider`.
    #[must_use]
    pub fn anchors(mut self, r_pin: [f64; 3], r_slider: [f64; 3]) -> Self {
        self.joint.anchor_pin = r_pin;
        self.joint.anchor_slider = r_slider;
        self
    }

    /// Physical tangential stiffness of the stuck interface (N/m) instead of a rigid anchor.
    #[must_use]
    pub fn tangential_stiffness(mut self, stiffness: Option<f64>) -> Self {
        self.joint.tangential_stiffness = stiffness;
        self
    }

    /// Residual slip at the start (m).
    #[must_use]
    pub fn initial_slip(mut self, slip: f64) -> Self {
        self.joint.initial_slip = slip;
        self
    }

    /// Lateral coupling across the slip axis.
    #[must_use]
    pub fn lateral(mut self, lateral: Lateral) -> Self {
        self.joint.lateral = lateral;
        self
    }

    /// The rapier joint for the bodies' current (reference) poses, and the finished creak
    /// joint (not yet bound to a rapier handle). Insert the generic joint into an
    /// `ImpulseJointSet` with `insert(slider, pin, generic, true)` and bind the handle with
    /// [`CreakJoint::bind`] (or use [`super::CreakPipeline::insert_joint`]).
    pub fn build(self, bodies: &RigidBodySet) -> Result<(GenericJoint, CreakJoint), SceneError> {
        let mut j = self.joint;
        let stale = SceneError::StaleHandle {
            what: "creak joint rigid body",
        };
        let ps = bodies.get(j.slider).ok_or(stale.clone())?.translation();
        let pp = bodies.get(j.pin).ok_or(stale)?.translation();
        let s = Vector::new(j.axis[0], j.axis[1], j.axis[2]);
        let l = s.length();
        if !(l.is_finite() && l > 0.0) {
            return Err(SceneError::OutOfRange {
                parameter: "creak_joint.axis".into(),
                value: l,
                range: "finite, non-zero length",
            });
        }
        let s = s / l;
        j.axis = [s.x, s.y, s.z];
        let rs = v3(j.anchor_slider);
        let rp = v3(j.anchor_pin);
        // Frame 1 (on the slider) sits at the pin's reference attachment point, so the
        // joint's relative translation is zero in the reference state.
        let frame_offset = (pp + rp) - ps;
        j.offset = (frame_offset - rs).dot(s);
        let rot = Rotation::from_rotation_arc(Vector::X, s);
        let locked = match j.lateral {
            Lateral::Locked => JointAxesMask::LIN_Y | JointAxesMask::LIN_Z,
            Lateral::Free => JointAxesMask::empty(),
        };
        let generic = GenericJointBuilder::new(locked)
            .local_frame1(Pose::from_parts(frame_offset, rot))
            .local_frame2(Pose::from_parts(rp, rot))
            .build();
        j.slip = j.initial_slip;
        j.row = JointRow::Anchor {
            slip: j.initial_slip,
        };
        if j.law.committed_state().is_slipping() {
            j.row = JointRow::Slip {
                direction: j.law.committed_state().direction(),
            };
        }
        if j.law.presliding().is_compliant() {
            j.relinearise();
        }
        Ok((generic, j))
    }
}

fn v3(a: [f64; 3]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

impl CreakJoint {
    /// Bind the joint to the rapier impulse joint that carries its row.
    pub fn bind(&mut self, handle: ImpulseJointHandle) {
        self.joint = Some(handle);
        self.applied = None;
    }

    /// The rapier impulse joint, once bound.
    pub fn impulse_joint(&self) -> Option<ImpulseJointHandle> {
        self.joint
    }

    /// Slider body (rapier body 1).
    pub fn slider(&self) -> RigidBodyHandle {
        self.slider
    }

    /// Pin body (rapier body 2).
    pub fn pin(&self) -> RigidBodyHandle {
        self.pin
    }

    /// Unit slip axis.
    pub fn axis(&self) -> [f64; 3] {
        self.axis
    }

    /// The friction law (committed state = the joint's state).
    pub fn law(&self) -> &dyn FrictionLaw {
        self.law.as_ref()
    }

    /// Committed stick/slip state.
    pub fn state(&self) -> StickSlip {
        self.law.committed_state()
    }

    /// The row currently in the solver.
    pub fn row(&self) -> JointRow {
        self.row
    }

    /// Relative slip `dx` at the end of the last step (m).
    pub fn slip(&self) -> f64 {
        self.slip
    }

    /// Relative slip velocity `dx'` at the end of the last step (m/s).
    pub fn velocity(&self) -> f64 {
        self.velocity
    }

    /// Interface force `F` of the last substep of the last step (N).
    pub fn force(&self) -> f64 {
        self.force
    }

    /// Completed slip events, oldest first.
    pub fn events(&self) -> &[SlipEvent] {
        &self.events
    }

    /// The slip in progress, if slipping.
    pub fn pending_event(&self) -> Option<&SlipEvent> {
        self.pending.as_ref()
    }

    /// Total work dissipated by this interface so far (J).
    pub fn friction_work(&self) -> f64 {
        self.friction_work
    }

    /// Elastic energy stored in the tangential stiffness of a stuck interface (J).
    pub fn stored_energy(&self) -> f64 {
        match (self.row, self.tangential_stiffness) {
            (JointRow::Anchor { slip }, Some(kt)) => 0.5 * kt * (self.slip - slip).powi(2),
            _ => 0.0,
        }
    }

    /// Slip and slip velocity from the bodies' state.
    pub fn measure(&self, bodies: &RigidBodySet) -> Option<(f64, f64)> {
        let s = bodies.get(self.slider)?;
        let p = bodies.get(self.pin)?;
        let axis = v3(self.axis);
        let g = ((p.translation() + v3(self.anchor_pin))
            - (s.translation() + v3(self.anchor_slider)))
        .dot(axis)
            - self.offset;
        let v = (p.linvel() - s.linvel()).dot(axis);
        Some((g + self.initial_slip, v))
    }

    /// Write the row for the committed state into the rapier joint (if it changed).
    pub(crate) fn apply(&mut self, impulse_joints: &mut ImpulseJointSet) -> Result<(), SceneError> {
        if self.applied == Some((self.row, self.substep)) {
            return Ok(());
        }
        let handle = self.joint.ok_or(SceneError::StaleHandle {
            what: "unbound creak joint",
        })?;
        let j = impulse_joints
            .get_mut(handle, false)
            .ok_or(SceneError::StaleHandle {
                what: "creak joint impulse joint",
            })?;
        let ax = JointAxis::LinX;
        match self.row {
            JointRow::Anchor { slip } => {
                let target = slip - self.initial_slip;
                match self.tangential_stiffness {
                    Some(kt) => {
                        j.data.set_motor(ax, target, 0.0, kt, 0.0);
                        j.data.set_motor_model(ax, MotorModel::ForceBased);
                    }
                    None => {
                        j.data.set_motor(ax, target, 0.0, RIGID_ANCHOR, 0.0);
                        j.data.set_motor_model(ax, MotorModel::AccelerationBased);
                    }
                }
                j.data.set_motor_max_force(ax, self.law.static_limit());
            }
            JointRow::Slip { .. } => {
                j.data.set_motor(ax, 0.0, 0.0, 0.0, HARD_DAMPING);
                j.data.set_motor_model(ax, MotorModel::ForceBased);
                j.data.set_motor_max_force(ax, self.law.kinetic_limit());
            }
            JointRow::Compliant {
                slip,
                stiffness,
                force,
            } => {
                j.data.set_motor_model(ax, MotorModel::ForceBased);
                if stiffness > 0.0 {
                    let damping = spring_damping(stiffness, self.substep, self.inv_mass);
                    j.data
                        .set_motor(ax, slip - self.initial_slip, 0.0, stiffness, damping);
                    j.data.set_motor_max_force(ax, f64::MAX);
                } else {
                    j.data.set_motor(ax, 0.0, 0.0, 0.0, HARD_DAMPING);
                    j.data.set_motor_max_force(ax, force.abs());
                }
            }
        }
        self.applied = Some((self.row, self.substep));
        Ok(())
    }

    /// After a rapier step: read the interface force, run the law's trial/commit and
    /// switch the row. `stored` is the scene's stored elastic energy now. Returns the
    /// friction work of this step (J).
    pub(crate) fn update(
        &mut self,
        bodies: &RigidBodySet,
        impulse_joints: &ImpulseJointSet,
        clock: &StepClock,
        stored: f64,
    ) -> Result<f64, SceneError> {
        let handle = self.joint.ok_or(SceneError::StaleHandle {
            what: "unbound creak joint",
        })?;
        let j = impulse_joints.get(handle).ok_or(SceneError::StaleHandle {
            what: "creak joint impulse joint",
        })?;
        let motor = j.data.motors[0];
        let (dx, v) = self.measure(bodies).ok_or(SceneError::StaleHandle {
            what: "creak joint rigid body",
        })?;
        let force = motor.impulse / clock.substep;
        let cap = motor.max_force;
        let saturated = force.abs() >= cap * (1.0 - SATURATION);
        let prev_slip = self.slip;
        let prev_force = self.force;
        let was = self.law.committed_state();

        let compliant = self.law.presliding().is_compliant();
        let mut law_dx = dx;
        let out = if compliant {
            // The law carries the interface: it answers the force at the measured slip.
            // An unsaturated yield row means the solver arrested the slip: no motion
            // (the row's residual drift is not a slip increment).
            let arrested = matches!(self.row, JointRow::Compliant { stiffness, .. } if stiffness == 0.0)
                && !saturated;
            let x = match self.law.committed_slip() {
                Some(c) if arrested => c,
                _ => dx - self.initial_slip,
            };
            law_dx = x + self.initial_slip;
            let vel = if arrested { 0.0 } else { v };
            self.law
                .trial(&FrictionInput::displacement(x, vel, clock.dt))
        } else {
            self.law.trial(&Self::rigid_input(
                self.row,
                saturated,
                force,
                v,
                dx,
                clock.dt,
                self.law.static_limit(),
            ))
        };
        self.law.commit();
        let now = out.state;
        let force = if compliant { out.force } else { force };

        // Interface work of this step (the tangential spring of a stuck interface is
        // conservative and counted as stored energy instead).
        let work = match (self.row, self.tangential_stiffness) {
            _ if compliant => 0.5 * (prev_force + force) * (dx - prev_slip),
            (JointRow::Anchor { .. }, Some(_)) => 0.0,
            _ => force * (dx - prev_slip),
        };
        let mut released_spring = 0.0;
        self.friction_work += work;
        if let Some(p) = self.pending.as_mut() {
            p.friction_work += work;
        }

        let (time, step) = (clock.time, clock.step);
        self.substep = if out.damping == 0.0 {
            clock.substep
        } else {
            0.0
        };
        self.inv_mass = [self.slider, self.pin]
            .iter()
            .filter_map(|h| bodies.get(*h))
            .filter(|b| b.is_dynamic())
            .map(|b| 1.0 / b.mass())
            .filter(|x| x.is_finite())
            .sum();
        match (was.is_slipping(), now.is_slipping()) {
            (false, true) => {
                released_spring = self.stored_energy_at(dx);
                self.open_event(now, time, step, prev_slip, prev_force, work);
                self.pending_energy = f64::NAN;
            }
            (true, false) => {
                self.row = JointRow::Anchor { slip: dx };
                self.close_event(time, step, dx, force, stored);
            }
            (true, true) if now != was => {
                // Reversal without an intermediate stick: close the event and open another.
                self.close_event(time, step, dx, force, stored);
                self.open_event(now, time, step, dx, force, 0.0);
                self.pending_energy = stored;
            }
            _ => {}
        }
        if compliant {
            self.row = Self::compliant_row(&out, law_dx, self.law.presliding());
        }
        self.slip = dx;
        self.velocity = v;
        self.force = force;
        Ok(work + released_spring)
    }

    /// What the solver tells a rigid law: a saturated anchor means the force needed to
    /// stay stuck is at least `fs`; an unsaturated slip row means the solver arrested the
    /// slip.
    fn rigid_input(
        row: JointRow,
        saturated: bool,
        force: f64,
        v: f64,
        dx: f64,
        dt: f64,
        fs: f64,
    ) -> FrictionInput {
        let (velocity, hold_force) = match row {
            JointRow::Anchor { .. } if saturated => (v, force.signum() * force.abs().max(fs)),
            JointRow::Anchor { .. } => (0.0, force),
            JointRow::Slip { .. } if saturated => (v, force),
            _ => (0.0, force),
        };
        FrictionInput {
            slip: dx,
            velocity,
            hold_force,
            dt,
        }
    }

    /// The row of a compliant law whose trial `out` was committed at slip `dx`.
    fn compliant_row(out: &FrictionOutput, dx: f64, presliding: Presliding) -> JointRow {
        let k0 = match presliding {
            Presliding::Compliant { stiffness } => stiffness,
            Presliding::Rigid => f64::INFINITY,
        };
        let k = out.stiffness;
        if k.is_finite() && k > ZERO_TANGENT * k0 {
            JointRow::Compliant {
                slip: dx - out.force / k,
                stiffness: k,
                force: out.force,
            }
        } else {
            JointRow::Compliant {
                slip: dx,
                stiffness: 0.0,
                force: out.force,
            }
        }
    }

    /// Re-linearise a compliant law at its committed state (an instantaneous trial at
    /// rest, reverted): the row, slip and force of the joint. A placement or a new law
    /// state calls it.
    fn relinearise(&mut self) {
        let x = self.law.committed_slip().unwrap_or(0.0);
        // The tangent along the committed branch (an instantaneous query moving in the
        // branch's direction), not the one of a reversal.
        let probe = FrictionInput::displacement(x, 1.0, 0.0);
        let branch = self.law.reversal_function(&probe).map_or(0.0, f64::signum);
        let out = self.law.trial(&FrictionInput::displacement(
            x,
            branch * f64::MIN_POSITIVE,
            0.0,
        ));
        self.law.revert_to_last_commit();
        let dx = x + self.initial_slip;
        self.row = Self::compliant_row(&out, dx, self.law.presliding());
        self.slip = dx;
        self.force = self.law.committed_force().unwrap_or(out.force);
        self.applied = None;
    }

    /// Replace a stuck joint's law state (a compliant law carried through a quasi-static
    /// phase): the joint takes the law's committed slip and force.
    pub(crate) fn set_law(&mut self, law: Box<dyn FrictionLaw>) {
        self.law = law;
        if self.law.presliding().is_compliant() {
            self.relinearise();
        }
    }

    /// Start a slip event in direction `direction` at the end of step `step` (time `time`)
    /// from slip `slip` and holding force `force`; the row becomes a slip row.
    fn open_event(
        &mut self,
        direction: StickSlip,
        time: f64,
        step: u64,
        slip: f64,
        force: f64,
        work: f64,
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
            force_before: force,
            force_after: f64::NAN,
            energy_released: 0.0,
            friction_work: work,
        });
        self.row = JointRow::Slip {
            direction: direction.direction(),
        };
    }

    /// Complete the pending slip event at slip `slip` and force `force` (`stored`: the
    /// scene's stored energy now).
    fn close_event(&mut self, time: f64, step: u64, slip: f64, force: f64, stored: f64) {
        if let Some(mut p) = self.pending.take() {
            p.stick_time = time;
            p.stick_step = step;
            p.slip_after = slip;
            p.step = slip - p.slip_before;
            p.force_after = force;
            p.energy_released = self.pending_energy - stored;
            self.events.push(p);
        }
    }

    /// Set the holding force of a stuck joint placed in a quasi-static state (N), so that
    /// an event breaking away in the first step reports the right force before.
    pub(crate) fn set_holding_force(&mut self, force: f64) {
        self.force = force;
        self.velocity = 0.0;
    }

    /// Record the stored energy of the last stuck step (called by the pipeline with the
    /// previous step's total when a breakaway is seen).
    pub(crate) fn set_pending_energy(&mut self, stored_before: f64) {
        if self.pending.is_some() && self.pending_energy.is_nan() {
            self.pending_energy = stored_before;
        }
    }

    fn stored_energy_at(&self, dx: f64) -> f64 {
        match (self.row, self.tangential_stiffness) {
            (JointRow::Anchor { slip }, Some(kt)) => 0.5 * kt * (dx - slip).powi(2),
            _ => 0.0,
        }
    }
}
