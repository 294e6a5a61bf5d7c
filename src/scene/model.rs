//! The immutable, backend-facing description of a truss scene.

use super::frame_member::SceneFrame;
use super::friction_joint::FrictionJointModel;
use super::member::SceneMember;
use super::node::SceneNode;
use super::seat_model::SceneSeat;
use super::solver::SolverSettings;
use super::supports::{Restraint, Suspension};
use super::SceneError;

/// The lowered description of a truss scene: nodes, members (struts and cables),
/// suspension springs and friction joints, plus the solver settings. Immutable once built
/// (MuJoCo's model/data split: the mutable state lives in a [`super::CreakWorld`]); build
/// it with [`super::SceneModelBuilder`] (`SceneModel::builder()`).
#[derive(Clone, Debug)]
pub struct SceneModel {
    pub(crate) nodes: Vec<SceneNode>,
    pub(crate) members: Vec<SceneMember>,
    pub(crate) suspensions: Vec<Suspension>,
    pub(crate) restraints: Vec<Restraint>,
    pub(crate) joints: Vec<FrictionJointModel>,
    pub(crate) frames: Vec<SceneFrame>,
    pub(crate) seats: Vec<SceneSeat>,
    /// Free rotation axes (world x, y, z) per node; empty when no node rotates (a truss).
    pub(crate) rotations: Vec<[bool; 3]>,
    /// The event id of each friction joint (empty: its index).
    pub(crate) joint_ids: Vec<usize>,
    pub(crate) channels: usize,
    pub(crate) solver: SolverSettings,
}

impl SceneModel {
    /// The nodes, indexed by [`NodeId`](crate::structure::NodeId).
    pub fn nodes(&self) -> &[SceneNode] {
        &self.nodes
    }

    /// The members (struts and cables) in insertion order.
    pub fn members(&self) -> &[SceneMember] {
        &self.members
    }

    /// The suspension springs.
    pub fn suspensions(&self) -> &[Suspension] {
        &self.suspensions
    }

    /// The ground locks of partially fixed nodes.
    pub fn restraints(&self) -> &[Restraint] {
        &self.restraints
    }

    /// The friction joints in insertion order (the order of the world's creak joints).
    pub fn joints(&self) -> &[FrictionJointModel] {
        &self.joints
    }

    /// The frame members (segment chains) in insertion order.
    pub fn frames(&self) -> &[SceneFrame] {
        &self.frames
    }

    /// The seats (friction joints that slip in rotation) in insertion order.
    pub fn seats(&self) -> &[SceneSeat] {
        &self.seats
    }

    /// Whether the scene has frame members or seats (bodies that rotate): such a scene has
    /// no three-DOF quasi-static model.
    pub fn has_rotations(&self) -> bool {
        !(self.frames.is_empty() && self.seats.is_empty())
    }

    /// Free rotation axes (world x, y, z) of node `i`; all locked in a truss.
    pub fn node_rotations(&self, i: usize) -> [bool; 3] {
        self.rotations.get(i).copied().unwrap_or([false; 3])
    }

    /// The event id of friction joint `i` (the index of the structure joint it lowers; its
    /// model index unless the builder was told otherwise).
    pub fn joint_id(&self, i: usize) -> usize {
        self.joint_ids.get(i).copied().unwrap_or(i)
    }

    /// Static friction limit `Fs` of each friction joint (N, model order).
    pub fn static_limits(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.law.static_limit()).collect()
    }

    /// Number of temperature channels the model reads (one past the highest channel used;
    /// at least one).
    pub fn channels(&self) -> usize {
        self.channels
    }

    /// Time step and solver settings.
    pub fn solver(&self) -> &SolverSettings {
        &self.solver
    }

    /// A copy with other solver settings (validated like the builder's).
    pub fn with_solver(&self, solver: SolverSettings) -> Result<Self, SceneError> {
        solver.validate()?;
        let mut m = self.clone();
        m.solver = solver;
        Ok(m)
    }

    /// Reference length and unit vector (a to b) of member `i`.
    pub fn member_geometry(&self, i: usize) -> Option<(f64, [f64; 3])> {
        let m = self.members.get(i)?;
        let pa = self.nodes[m.a.0].position;
        let pb = self.nodes[m.b.0].position;
        let d = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        Some((l, [d[0] / l, d[1] / l, d[2] / l]))
    }
}
