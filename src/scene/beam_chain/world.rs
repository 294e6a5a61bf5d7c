//! A [`BeamChain`] in rapier3d-f64: impulse joints with `ForceBased` motors, or a multibody
//! (reduced coordinates) with implicit per-DOF joint springs.

use rapier3d_f64::prelude::{
    GenericJoint, GenericJointBuilder, ImpulseJointHandle, IntegrationParameters, JointAxesMask,
    JointAxis, MassProperties, Matrix, MotorModel, MultibodyJointHandle, Pose, RigidBodyBuilder,
    RigidBodyHandle, Rotation, Vector,
};

use super::layout::{AxisSpring, BeamChain, ChainJoint};
use super::linear::LOCK_FACTOR;
use crate::fe::FrameThermal;
use crate::scene::rapier_sets::RapierSets;
use crate::scene::{AssemblyMode, SceneError, SolverSettings};

/// The six joint axes in rapier's order (linear X, Y, Z, angular X, Y, Z).
pub(crate) const AXES: [JointAxis; 6] = [
    JointAxis::LinX,
    JointAxis::LinY,
    JointAxis::LinZ,
    JointAxis::AngX,
    JointAxis::AngY,
    JointAxis::AngZ,
];
/// Their lock bits.
pub(crate) const BITS: [JointAxesMask; 6] = [
    JointAxesMask::LIN_X,
    JointAxesMask::LIN_Y,
    JointAxesMask::LIN_Z,
    JointAxesMask::ANG_X,
    JointAxesMask::ANG_Y,
    JointAxesMask::ANG_Z,
];

/// The rapier joint of a chain joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Handle {
    Impulse(ImpulseJointHandle),
    Multibody(MultibodyJointHandle),
}

/// A segmented frame member simulated in rapier: rigid segments joined by joints whose
/// linear X axis is the axial spring, whose lateral translations are locked (no shear
/// flexibility: Euler-Bernoulli) and whose angular axes are the torsion and bending springs.
///
/// [`AssemblyMode::ImpulseOnly`]: every joint an impulse joint, springs as `ForceBased`
/// position motors (`stiffness`, `damping = beta stiffness`, target = rest value).
/// [`AssemblyMode::MultibodyTree`]: the chain from end 0 is one multibody (its springs the
/// joints' implicit per-DOF springs, damping the multibody's per-DOF damping), a support
/// at end 1 closes the loop as an impulse joint. A multibody joint with one locked angular
/// axis (a pinned end's torsion) is not supported by rapier: that axis becomes a stiff
/// implicit spring ([`LOCK_FACTOR`] x the stiffest angular spring).
pub struct BeamChainWorld {
    chain: BeamChain,
    solver: SolverSettings,
    params: IntegrationParameters,
    sets: RapierSets,
    handles: Vec<RigidBodyHandle>,
    reference: Vec<(Vector, Rotation)>,
    joints: Vec<Handle>,
    /// Spring stiffness per joint axis as realised (0 = none).
    stiffness: Vec<[f64; 6]>,
    rest: Vec<[f64; 6]>,
    steps: u64,
}

impl std::fmt::Debug for BeamChainWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BeamChainWorld")
            .field("bodies", &self.handles.len())
            .field("joints", &self.joints.len())
            .field("assembly", &self.solver.assembly)
            .field("steps", &self.steps)
            .finish_non_exhaustive()
    }
}

fn v3(v: nalgebra::Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

impl BeamChainWorld {
    /// Build the rapier scene of `chain` with `solver` (its `assembly` picks the form).
    pub fn new(chain: &BeamChain, solver: SolverSettings) -> Result<Self, SceneError> {
        if !(solver.dt.is_finite() && solver.dt > 0.0) {
            return Err(SceneError::OutOfRange {
                parameter: "solver.dt".into(),
                value: solver.dt,
                range: "(0, inf) s",
            });
        }
        if solver.substeps == 0 || solver.pgs_iterations == 0 {
            return Err(SceneError::OutOfRange {
                parameter: "solver.substeps / pgs_iterations".into(),
                value: 0.0,
                range: "1 or more",
            });
        }
        if solver.assembly == AssemblyMode::MultibodyTree && chain.mass_damping() > 0.0 {
            return Err(SceneError::OutOfRange {
                parameter: "beam_chain.mass_damping (multibody form)".into(),
                value: chain.mass_damping(),
                range: "0: rapier 0.36 applies no body damping to multibody links",
            });
        }
        let params = IntegrationParameters {
            dt: solver.dt,
            num_solver_iterations: solver.substeps,
            num_internal_pgs_iterations: solver.pgs_iterations,
            num_internal_stabilization_iterations: solver.stabilization_iterations,
            max_ccd_substeps: 0,
            ..IntegrationParameters::default()
        };
        let mut sets = RapierSets::new();
        let r = chain.rotation();
        let axes = Matrix::from_cols(
            v3(r.row(0).transpose()),
            v3(r.row(1).transpose()),
            v3(r.row(2).transpose()),
        );
        let rot = Rotation::from_mat3(&axes);
        let ground = sets.bodies.insert(RigidBodyBuilder::fixed().build());
        let mut handles = Vec::with_capacity(chain.bodies().len());
        let mut reference = Vec::with_capacity(chain.bodies().len());
        for b in chain.bodies() {
            let c = v3(chain.point(b.center));
            let body = RigidBodyBuilder::dynamic()
                .pose(Pose::from_parts(c, rot))
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    b.mass,
                    Vector::new(b.inertia[0], b.inertia[1], b.inertia[2]),
                ))
                .linear_damping(chain.mass_damping())
                .angular_damping(chain.mass_damping())
                .can_sleep(false)
                .build();
            handles.push(sets.bodies.insert(body));
            reference.push((c, rot));
        }
        let mut world = Self {
            chain: chain.clone(),
            solver,
            params,
            sets,
            handles,
            reference,
            joints: Vec::new(),
            stiffness: Vec::new(),
            rest: chain.rest_values(&FrameThermal::default()),
            steps: 0,
        };
        world.insert_joints(ground, rot)?;
        Ok(world)
    }

    /// The locked mask and spring stiffness of a joint's axes in this form.
    fn realise(&self, j: &ChainJoint, tree: bool) -> (JointAxesMask, [f64; 6]) {
        let mut locked = JointAxesMask::empty();
        let mut k = [0.0; 6];
        let ang_locked = (3..6).filter(|&i| j.axes[i] == AxisSpring::Locked).count();
        for (i, a) in j.axes.iter().enumerate() {
            match *a {
                AxisSpring::Locked if tree && i >= 3 && ang_locked == 1 => {
                    k[i] = LOCK_FACTOR * self.chain.largest_stiffness(true);
                }
                AxisSpring::Locked => locked |= BITS[i],
                AxisSpring::Free => {}
                AxisSpring::Spring { stiffness, .. } => k[i] = stiffness,
            }
        }
        (locked, k)
    }

    fn insert_joints(&mut self, ground: RigidBodyHandle, rot: Rotation) -> Result<(), SceneError> {
        let multibody = self.solver.assembly == AssemblyMode::MultibodyTree;
        let beta = self.chain.damping();
        let joints: Vec<ChainJoint> = self.chain.joints().to_vec();
        for (ji, j) in joints.iter().enumerate() {
            // A multibody tree grows from end 0: a joint whose child is a body.
            let tree = multibody && j.b.is_some();
            let (locked, k) = self.realise(j, tree);
            let frame = |body: Option<usize>| -> (RigidBodyHandle, Pose) {
                match body {
                    Some(i) => {
                        let dx = j.position - self.chain.bodies()[i].center;
                        (
                            self.handles[i],
                            Pose::from_translation(Vector::new(dx, 0.0, 0.0)),
                        )
                    }
                    None => (
                        ground,
                        Pose::from_parts(v3(self.chain.point(j.position)), rot),
                    ),
                }
            };
            let (ba, fa) = frame(j.a);
            let (bb, fb) = frame(j.b);
            let mut builder = GenericJointBuilder::new(locked)
                .local_frame1(fa)
                .local_frame2(fb);
            if !tree {
                for (i, &ki) in k.iter().enumerate() {
                    if ki > 0.0 {
                        builder = builder
                            .set_motor(AXES[i], self.rest[ji][i], 0.0, ki, beta * ki)
                            .motor_model(AXES[i], MotorModel::ForceBased);
                    }
                }
            }
            let joint: GenericJoint = builder.build();
            let handle = if tree {
                let h = self
                    .sets
                    .multibody_joints
                    .insert(ba, bb, joint, true)
                    .ok_or_else(|| SceneError::Rapier {
                        element: format!("beam_chain.joint[{ji}]"),
                        message: "multibody joint insertion returned None".into(),
                    })?;
                Handle::Multibody(h)
            } else {
                Handle::Impulse(self.sets.impulse_joints.insert(ba, bb, joint, true))
            };
            self.joints.push(handle);
            self.stiffness.push(k);
        }
        if multibody {
            self.init_multibody_springs()?;
        }
        Ok(())
    }

    /// Zero every multibody DOF's damping (rapier's default 0.1 on angular DOFs), then set
    /// the springs and their `beta k` damping.
    fn init_multibody_springs(&mut self) -> Result<(), SceneError> {
        for h in &self.joints {
            if let Handle::Multibody(h) = *h {
                if let Some((mb, _)) = self.sets.multibody_joints.get_mut(h) {
                    mb.damping_mut().fill(0.0);
                }
            }
        }
        self.apply_multibody_springs(true)
    }

    fn apply_multibody_springs(&mut self, damping: bool) -> Result<(), SceneError> {
        let beta = self.chain.damping();
        for (ji, h) in self.joints.iter().enumerate() {
            let Handle::Multibody(h) = *h else { continue };
            let (mb, link_id) =
                self.sets
                    .multibody_joints
                    .get_mut(h)
                    .ok_or(SceneError::StaleHandle {
                        what: "beam chain multibody joint",
                    })?;
            let link = mb.link_mut(link_id).ok_or(SceneError::StaleHandle {
                what: "beam chain multibody link",
            })?;
            let locked = link.joint.data.locked_axes;
            let mut dof = link.assembly_id();
            let mut dampers = Vec::new();
            for (i, bit) in BITS.iter().enumerate() {
                if locked.contains(*bit) {
                    continue;
                }
                let k = self.stiffness[ji][i];
                link.joint.set_spring(i, k, self.rest[ji][i]);
                dampers.push((dof, beta * k));
                dof += 1;
            }
            if damping {
                for (d, c) in dampers {
                    if let Some(x) = mb.damping_mut().get_mut(d) {
                        *x = c;
                    }
                }
            }
        }
        Ok(())
    }

    /// Move every spring's rest value to the thermal state `t` (held until changed).
    pub fn set_thermal(&mut self, t: &FrameThermal) -> Result<(), SceneError> {
        if !t.is_finite() {
            return Err(SceneError::OutOfRange {
                parameter: "beam_chain.thermal".into(),
                value: f64::NAN,
                range: "finite mean and gradients",
            });
        }
        self.rest = self.chain.rest_values(t);
        let beta = self.chain.damping();
        for (ji, h) in self.joints.iter().enumerate() {
            let Handle::Impulse(h) = *h else { continue };
            let j = self
                .sets
                .impulse_joints
                .get_mut(h, false)
                .ok_or(SceneError::StaleHandle {
                    what: "beam chain impulse joint",
                })?;
            for (i, &k) in self.stiffness[ji].iter().enumerate() {
                if k > 0.0 {
                    j.data
                        .set_motor(AXES[i], self.rest[ji][i], 0.0, k, beta * k);
                }
            }
        }
        self.apply_multibody_springs(false)
    }

    /// Advance one step.
    pub fn step(&mut self) -> Result<(), SceneError> {
        self.sets.step(&self.params);
        let s = &self.sets;
        self.steps += 1;
        let finite = self.handles.iter().all(|&h| {
            s.bodies
                .get(h)
                .is_some_and(|b| b.translation().is_finite() && b.linvel().is_finite())
        });
        if finite {
            Ok(())
        } else {
            Err(SceneError::Diverged { step: self.steps })
        }
    }

    /// Hold a force and torque `[Fx, Fy, Fz, Tx, Ty, Tz]` (N, N m; world axes) on every
    /// body until [`BeamChainWorld::clear_forces`] (e.g. one step of it is an impulse).
    pub fn apply_forces(&mut self, forces: &[[f64; 6]]) -> Result<(), SceneError> {
        if forces.len() != self.handles.len() {
            return Err(SceneError::OutOfRange {
                parameter: "beam_chain.forces (one per body)".into(),
                value: forces.len() as f64,
                range: "the number of bodies",
            });
        }
        for (&h, f) in self.handles.iter().zip(forces) {
            let b = self.sets.bodies.get_mut(h).ok_or(SceneError::StaleHandle {
                what: "beam chain body",
            })?;
            b.add_force(Vector::new(f[0], f[1], f[2]), true);
            b.add_torque(Vector::new(f[3], f[4], f[5]), true);
        }
        Ok(())
    }

    /// Remove the forces of [`BeamChainWorld::apply_forces`].
    pub fn clear_forces(&mut self) {
        for &h in &self.handles {
            if let Some(b) = self.sets.bodies.get_mut(h) {
                b.reset_forces(true);
                b.reset_torques(true);
            }
        }
    }

    /// Every body's centre-of-mass displacement and rotation vector from its reference pose
    /// `[ux, uy, uz, rx, ry, rz]` (m, rad; world axes): the coordinates of
    /// [`BeamChain::linear`].
    pub fn displacements(&self) -> Vec<[f64; 6]> {
        self.handles
            .iter()
            .zip(&self.reference)
            .map(|(&h, (c, q))| match self.sets.bodies.get(h) {
                Some(b) => {
                    let u = b.translation() - *c;
                    let w = (*b.rotation() * q.inverse()).to_scaled_axis();
                    [u.x, u.y, u.z, w.x, w.y, w.z]
                }
                None => [f64::NAN; 6],
            })
            .collect()
    }

    /// Every body's linear and angular velocity `[vx, vy, vz, wx, wy, wz]` (world axes).
    pub fn velocities(&self) -> Vec<[f64; 6]> {
        self.handles
            .iter()
            .map(|&h| match self.sets.bodies.get(h) {
                Some(b) => {
                    let (v, w) = (b.linvel(), b.angvel());
                    [v.x, v.y, v.z, w.x, w.y, w.z]
                }
                None => [f64::NAN; 6],
            })
            .collect()
    }

    /// The chain.
    pub fn chain(&self) -> &BeamChain {
        &self.chain
    }

    /// The solver settings.
    pub fn solver(&self) -> &SolverSettings {
        &self.solver
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.solver.dt
    }

    /// Completed steps.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Rigid bodies (ground included), impulse joints, multibody links.
    pub fn counts(&self) -> (usize, usize, usize) {
        let links = self
            .sets
            .multibody_joints
            .multibodies()
            .map(|m| m.num_links())
            .sum();
        (
            self.sets.bodies.len(),
            self.sets.impulse_joints.len(),
            links,
        )
    }
}
