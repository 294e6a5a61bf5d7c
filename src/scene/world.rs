//! A self-contained creak scene: rapier sets, physics pipeline and creak pipeline.

use rapier3d_f64::prelude::{
    BroadPhaseBvh, CCDSolver, ColliderSet, ImpulseJointSet, IntegrationParameters, IslandManager,
    MultibodyJointSet, NarrowPhase, PhysicsPipeline, RigidBodyHandle, RigidBodySet, SoftBodySet,
    Vector,
};

use super::creak_joint_set::CreakJointSet;
use super::energy::EnergyLedger;
use super::events::SlipEvent;
use super::model::SceneModel;
use super::pipeline::CreakPipeline;
use super::rapier_assembly::assemble;
use super::solver::AssemblyMode;
use super::SceneError;
use crate::structure::NodeId;

/// A [`SceneModel`] brought to life: owns the rapier bodies and joints, rapier's
/// `PhysicsPipeline` and the [`CreakPipeline`]. Zero gravity; sleeping off.
pub struct CreakWorld {
    model: SceneModel,
    params: IntegrationParameters,
    pub(super) bodies: RigidBodySet,
    colliders: ColliderSet,
    pub(super) impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    ccd: CCDSolver,
    physics: PhysicsPipeline,
    pub(super) creak: CreakPipeline,
    ground: RigidBodyHandle,
    node_bodies: Vec<Option<RigidBodyHandle>>,
    /// Each split node's rotor (empty in a truss).
    pub(super) rotors: Vec<Option<RigidBodyHandle>>,
    temperatures: Vec<f64>,
}

impl std::fmt::Debug for CreakWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CreakWorld")
            .field("time", &self.creak.time())
            .field("steps", &self.creak.steps())
            .field("bodies", &self.bodies.len())
            .field("impulse_joints", &self.impulse_joints.len())
            .finish_non_exhaustive()
    }
}

impl CreakWorld {
    /// Build the rapier scene for `model`.
    pub fn new(model: &SceneModel) -> Result<Self, SceneError> {
        let a = assemble(model)?;
        let s = model.solver;
        let params = IntegrationParameters {
            dt: s.dt,
            num_solver_iterations: s.substeps,
            num_internal_pgs_iterations: s.pgs_iterations,
            num_internal_stabilization_iterations: s.stabilization_iterations,
            max_ccd_substeps: 0,
            ..IntegrationParameters::default()
        };
        Ok(Self {
            model: model.clone(),
            params,
            bodies: a.bodies,
            colliders: ColliderSet::new(),
            impulse_joints: a.impulse_joints,
            multibody_joints: a.multibody_joints,
            soft_bodies: SoftBodySet::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            ccd: CCDSolver::new(),
            physics: PhysicsPipeline::new(),
            creak: a.creak,
            ground: a.ground,
            node_bodies: a.node_bodies,
            rotors: a.rotors,
            temperatures: vec![0.0; model.channels()],
        })
    }

    /// The model this world was built from.
    pub fn model(&self) -> &SceneModel {
        &self.model
    }

    /// Advance one step with temperature changes `delta_t` (K, one per channel, relative
    /// to the stress-free reference) held over the step.
    pub fn step(&mut self, delta_t: &[f64]) -> Result<(), SceneError> {
        if delta_t.len() != self.model.channels() {
            return Err(SceneError::TemperatureChannels {
                expected: self.model.channels(),
                got: delta_t.len(),
            });
        }
        self.creak.before_step(
            delta_t,
            &self.bodies,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
        )?;
        self.physics.step(
            Vector::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        self.creak
            .after_step(&self.params, &self.bodies, &self.impulse_joints)?;
        Ok(())
    }

    /// Advance one step, asking `source(t, out)` for the temperature changes at the end of
    /// the step (`t` = current time + dt).
    pub fn step_with<F: FnMut(f64, &mut [f64])>(
        &mut self,
        source: &mut F,
    ) -> Result<(), SceneError> {
        let mut buf = std::mem::take(&mut self.temperatures);
        source(self.creak.time() + self.params.dt, &mut buf);
        let r = self.step(&buf);
        self.temperatures = buf;
        r
    }

    /// Run `steps` steps from a temperature source (see [`CreakWorld::step_with`]).
    pub fn run<F: FnMut(f64, &mut [f64])>(
        &mut self,
        steps: u64,
        mut source: F,
    ) -> Result<(), SceneError> {
        for _ in 0..steps {
            self.step_with(&mut source)?;
        }
        Ok(())
    }

    /// Place the scene in a quasi-static state at `time` (s): every free node at its
    /// reference position plus `displacements[node]` (m) moving at `velocities[node]`
    /// (m/s: the slow quasi-static motion; zeros for rest), members at the rest
    /// elongations of `delta_t` (K per channel), friction joints stuck at their current
    /// anchors holding `holding_forces` (N, one per joint, as the quasi-static model
    /// computes them). Used by the multi-rate driver between dynamic windows; the energy ledger
    /// books the quasi-static thermal work exactly. Only for [`AssemblyMode::ImpulseOnly`]
    /// scenes (multibody links are positioned by their tree, not by their bodies).
    pub fn place_quasi_static(
        &mut self,
        time: f64,
        delta_t: &[f64],
        displacements: &[[f64; 3]],
        velocities: &[[f64; 3]],
        holding_forces: &[f64],
    ) -> Result<(), SceneError> {
        if self.model.solver().assembly != AssemblyMode::ImpulseOnly {
            return Err(SceneError::BadTopology {
                element: "scene".into(),
                message: "quasi-static placement needs the impulse-only assembly".into(),
            });
        }
        if displacements.len() != self.model.nodes().len()
            || velocities.len() != self.model.nodes().len()
        {
            return Err(SceneError::OutOfRange {
                parameter: "displacements / velocities (one per node)".into(),
                value: displacements.len() as f64,
                range: "the number of nodes",
            });
        }
        if self.joints().iter().any(|(_, j)| j.state().is_slipping()) {
            return Err(SceneError::BadTopology {
                element: "scene".into(),
                message: "quasi-static placement while a friction joint is slipping".into(),
            });
        }
        let dropped = CreakPipeline::kinetic_energy(&self.bodies);
        for (i, node) in self.model.nodes().iter().enumerate() {
            if let Some(h) = self.node_bodies[i] {
                let u = displacements[i];
                let v = velocities[i];
                if !u.iter().chain(&v).all(|x| x.is_finite()) {
                    return Err(SceneError::Diverged { step: self.steps() });
                }
                let b = self.bodies.get_mut(h).ok_or(SceneError::StaleHandle {
                    what: "node rigid body",
                })?;
                let p = node.position;
                b.set_translation(Vector::new(p[0] + u[0], p[1] + u[1], p[2] + u[2]), true);
                b.set_linvel(Vector::new(v[0], v[1], v[2]), true);
            }
        }
        self.finish_placement(time, delta_t, holding_forces, dropped)
    }

    /// The end of a quasi-static placement (bodies placed): the friction joints' holding
    /// forces, then the pipeline's rows and energy ledger (`dropped`: the kinetic energy
    /// the placement removed).
    pub(super) fn finish_placement(
        &mut self,
        time: f64,
        delta_t: &[f64],
        holding_forces: &[f64],
        dropped: f64,
    ) -> Result<(), SceneError> {
        for (j, f) in self
            .creak
            .joints_mut()
            .as_mut_slice()
            .iter_mut()
            .zip(holding_forces)
        {
            j.set_holding_force(*f);
        }
        self.creak.place(
            time,
            delta_t,
            &self.bodies,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            dropped,
        )
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.creak.time()
    }

    /// Completed steps.
    pub fn steps(&self) -> u64 {
        self.creak.steps()
    }

    /// Position of a node (m): the body's for a free node, the reference for a fixed one.
    pub fn node_position(&self, node: NodeId) -> Option<[f64; 3]> {
        let n = self.model.nodes().get(node.0)?;
        match self.node_bodies[node.0] {
            Some(h) => {
                let p = self.bodies.get(h)?.translation();
                Some([p.x, p.y, p.z])
            }
            None => Some(n.position),
        }
    }

    /// Displacement of a node from its reference position (m).
    pub fn node_displacement(&self, node: NodeId) -> Option<[f64; 3]> {
        let p = self.node_position(node)?;
        let r = self.model.nodes()[node.0].position;
        Some([p[0] - r[0], p[1] - r[1], p[2] - r[2]])
    }

    /// Velocity of a node (m/s); zero for a fixed node.
    pub fn node_velocity(&self, node: NodeId) -> Option<[f64; 3]> {
        self.model.nodes().get(node.0)?;
        match self.node_bodies[node.0] {
            Some(h) => {
                let b = self.bodies.get(h)?;
                // A rotating node body's centre of mass may be off the node.
                let v = if self.model.has_rotations() {
                    b.velocity_at_point(b.translation())
                } else {
                    b.linvel()
                };
                Some([v.x, v.y, v.z])
            }
            None => Some([0.0; 3]),
        }
    }

    /// Elastic axial force of model member `i` (N, tension positive), from the state.
    pub fn member_force(&self, i: usize) -> Option<f64> {
        let (_, m) = self.creak.members().iter().nth(i)?;
        let (e, _) = m.elongation(&self.bodies)?;
        Some(m.elastic_force(e))
    }

    /// Elongation of model member `i` (m).
    pub fn member_elongation(&self, i: usize) -> Option<f64> {
        let (_, m) = self.creak.members().iter().nth(i)?;
        Some(m.elongation(&self.bodies)?.0)
    }

    /// The friction joints (model order).
    pub fn joints(&self) -> &CreakJointSet {
        self.creak.joints()
    }

    /// Give stuck joint `index` the law state `law` (a compliant law carried through a
    /// quasi-static phase by a driver): the joint takes its committed slip and force.
    pub(crate) fn set_joint_law(
        &mut self,
        index: usize,
        law: Box<dyn crate::friction::FrictionLaw>,
    ) {
        if let Some(j) = self.creak.joints_mut().as_mut_slice().get_mut(index) {
            j.set_law(law);
        }
    }

    /// The slip events completed since the last call, with the handle of the joint or
    /// seat that slipped ([`CreakPipeline::drain_events`]); [`CreakWorld::event_id`] or
    /// [`super::NamedHandles::name_of`] name it.
    pub fn drain_events(&mut self) -> Vec<super::DrainedEvent> {
        self.creak.drain_events()
    }

    /// The event id of an event source: the index of the structure joint it lowers
    /// ([`SceneModel::joint_id`], [`super::SceneSeat::id`]).
    pub fn event_id(&self, source: super::EventSource) -> Option<usize> {
        match source {
            super::EventSource::Joint(h) => {
                (h.index() < self.model.joints().len()).then(|| self.model.joint_id(h.index()))
            }
            super::EventSource::Seat(h) => self.model.seats().get(h.index()).map(|s| s.id),
        }
    }

    /// Number of completed slip events of the friction joints and seats (cheap:
    /// [`CreakWorld::events`] collects and sorts).
    pub fn event_count(&self) -> usize {
        self.creak.joints().event_count()
            + self
                .creak
                .seats()
                .iter()
                .map(|(_, s)| s.events().len())
                .sum::<usize>()
    }

    /// Every event source in a fixed order (the friction joints, then the seats): its
    /// event id (the structure joint it lowers, [`SceneModel::joint_id`],
    /// [`super::SceneSeat::id`]) and its completed events so far (their `joint` field is
    /// the index in their own set).
    pub fn event_sources(&self) -> Vec<(usize, &[SlipEvent])> {
        let joints = self
            .creak
            .joints()
            .iter()
            .map(|(h, j)| (self.model.joint_id(h.index()), j.events()));
        let seats = self
            .creak
            .seats()
            .iter()
            .map(|(h, s)| (self.model.seats()[h.index()].id, s.events()));
        joints.chain(seats).collect()
    }

    /// All completed slip events, by breakaway step; in a scene with seats (or joints
    /// given event ids) each event's `joint` is its event id.
    pub fn events(&self) -> Vec<SlipEvent> {
        if self.model.seats().is_empty() && self.model.joint_ids.is_empty() {
            return self.creak.joints().events();
        }
        let mut all: Vec<SlipEvent> = self
            .event_sources()
            .into_iter()
            .flat_map(|(id, ev)| {
                ev.iter().map(move |e| SlipEvent {
                    joint: id,
                    ..e.clone()
                })
            })
            .collect();
        super::events::sort_events(&mut all);
        all
    }

    /// Prescribe frame member `index`'s through-section temperature differences (K,
    /// [`super::FrameChain::set_gradient`]); taken up at the next step.
    pub fn set_frame_gradient(
        &mut self,
        index: usize,
        gradient: [f64; 2],
    ) -> Result<(), SceneError> {
        self.creak
            .frames_mut()
            .as_mut_slice()
            .get_mut(index)
            .ok_or(SceneError::StaleHandle {
                what: "frame chain",
            })?
            .set_gradient(gradient)
    }

    /// The energy ledger.
    pub fn energy(&self) -> &EnergyLedger {
        self.creak.energy()
    }

    /// The creak pipeline.
    pub fn creak(&self) -> &CreakPipeline {
        &self.creak
    }

    /// rapier's integration parameters.
    pub fn integration_parameters(&self) -> &IntegrationParameters {
        &self.params
    }

    /// The rigid bodies (read-only).
    pub fn bodies(&self) -> &RigidBodySet {
        &self.bodies
    }

    /// The impulse joints (read-only).
    pub fn impulse_joints(&self) -> &ImpulseJointSet {
        &self.impulse_joints
    }

    /// The rigid bodies, mutable (e.g. to give them an initial velocity field).
    pub fn bodies_mut(&mut self) -> &mut RigidBodySet {
        &mut self.bodies
    }

    /// The ground body.
    pub fn ground(&self) -> RigidBodyHandle {
        self.ground
    }

    /// The body of a free node.
    pub fn node_body(&self, node: NodeId) -> Option<RigidBodyHandle> {
        *self.node_bodies.get(node.0)?
    }

    /// Number of rapier rigid bodies (ground included), impulse joints, multibody links.
    pub fn counts(&self) -> (usize, usize, usize) {
        let links = self
            .multibody_joints
            .multibodies()
            .map(|m| m.num_links())
            .sum();
        (self.bodies.len(), self.impulse_joints.len(), links)
    }
}
