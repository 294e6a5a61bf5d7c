//! The immutable, backend-facing description of a truss scene.

use crate::friction::FrictionLaw;

/// Index of a node in a [`SceneModel`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct NodeId(pub usize);

/// How a node is held.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Support {
    /// A free point mass (three translational DOFs).
    #[default]
    Free,
    /// Fixed to the ground (an anchor on the ground body, no DOF).
    Fixed,
}

/// A point-mass node.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// Position in the stress-free state at the reference temperature (m).
    pub position: [f64; 3],
    /// Lumped mass (kg); positive for a free node, ignored for a fixed one.
    pub mass: f64,
    /// Free or fixed.
    pub support: Support,
}

/// What kind of axial element a [`Member`] is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MemberKind {
    /// A strut: carries tension and compression.
    Strut,
    /// A cable: tension only (no force while slack), with a pretension set at the
    /// reference temperature.
    Cable {
        /// Tension at the reference temperature in the assembled (undeformed) state (N), `>= 0`.
        pretension: f64,
    },
}

/// An axial element between two nodes.
///
/// Its axial force (tension positive) is
/// `N = k (e - alpha_l dT[channel]) + P0` with `e = (x_b - x_a) . u - L0` the elongation
/// (`u` the unit vector from node a to node b in the reference state, `L0` the reference
/// length), `P0` the cable pretension (zero for a strut), plus `c e'` when damped.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    /// First node.
    pub a: NodeId,
    /// Second node.
    pub b: NodeId,
    /// Axial stiffness `k = E A / L` (N/m).
    pub stiffness: f64,
    /// Free thermal elongation per unit temperature change, `alpha L` (m/K).
    pub thermal_elongation: f64,
    /// Temperature channel whose change `dT` drives this member.
    pub channel: usize,
    /// Axial viscous damping (N s/m), `>= 0`.
    pub damping: f64,
    /// Strut or cable.
    pub kind: MemberKind,
}

/// A soft isotropic spring from a node to its reference position on the ground (e.g. the
/// bungee suspension of a free-free test article). A spring along one direction only
/// (anisotropic supports) is a grounded strut, see
/// [`SceneModelBuilder::add_ground_spring`](super::SceneModelBuilder::add_ground_spring).
#[derive(Clone, Debug, PartialEq)]
pub struct Suspension {
    /// The suspended node (must be free).
    pub node: NodeId,
    /// Stiffness in each of the three directions (N/m), `> 0`.
    pub stiffness: f64,
    /// Viscous damping in each direction (N s/m), `>= 0`.
    pub damping: f64,
}

/// A ground lock of some of the translations of a free node: a roller, slotted or
/// partially fixed support. The locked world axes are hard constraints (an impulse joint
/// to the ground body with only those translations locked); the others stay free.
#[derive(Clone, Debug, PartialEq)]
pub struct Restraint {
    /// The restrained node (must be free).
    pub node: NodeId,
    /// Which world translations (x, y, z) are locked; at least one.
    pub fixed: [bool; 3],
}

/// Whether a friction joint also holds the two nodes together across the slip axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Lateral {
    /// The two perpendicular translations are locked (a pin in a clevis, a latch).
    #[default]
    Locked,
    /// Only the slip axis is coupled; the nodes are otherwise independent.
    Free,
}

/// A friction (stick-slip) joint between a pin node and a slider node.
///
/// Sign convention (that of [`crate::friction`]): the slip is `dx = (x_pin - x_slider) . s
/// - d0 + initial_slip` along the unit slip axis `s` (`d0` the reference offset of the two
/// nodes along `s`); the interface force `F` acts as `-F s` on the pin and `+F s` on the
/// slider; slipping, `F = Fk sign(dx')`.
#[derive(Clone, Debug)]
pub struct FrictionJointModel {
    /// The pin node ("1" in the creak element).
    pub pin: NodeId,
    /// The slider node ("2" in the creak element).
    pub slider: NodeId,
    /// Unit slip axis (normalised by the builder).
    pub axis: [f64; 3],
    /// The friction law (its committed state is the joint's initial state).
    pub law: Box<dyn FrictionLaw>,
    /// Physical tangential (presliding) stiffness of the stuck interface (N/m); `None` for
    /// a rigid anchor.
    pub tangential_stiffness: Option<f64>,
    /// Residual slip at the start (m): the stuck anchor's initial target. A non-zero value
    /// is an assembly misfit that the first steps close against the structure.
    pub initial_slip: f64,
    /// Lateral coupling.
    pub lateral: Lateral,
}

/// How the scene is assembled from rapier joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AssemblyMode {
    /// A spanning tree of multibody joints rooted at the ground (one multibody), with the
    /// loop-closing members and every friction joint as impulse joints. Tree springs are
    /// solved exactly (stiff/light scenes and `omega h >> 1` stay accurate), but every
    /// loop-closing joint is a dense generic constraint: measured 11 ms per step on the
    /// 9-bay box truss. For small scenes and quasi-static runs at large `dt`.
    MultibodyTree,
    /// Every member, suspension and friction joint is an impulse joint (the default):
    /// measured 0.13 ms per step on the 9-bay box truss; needs `omega h <~ 1` for the PGS
    /// to converge.
    #[default]
    ImpulseOnly,
}

/// Time step and solver settings of a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    /// Step length (s).
    pub dt: f64,
    /// rapier substeps per step (`num_solver_iterations`).
    pub substeps: usize,
    /// PGS iterations per substep (`num_internal_pgs_iterations`); four or more keep a
    /// friction row holding.
    pub pgs_iterations: usize,
    /// Stabilisation (unbiased) iterations per substep.
    pub stabilization_iterations: usize,
    /// How the scene is assembled.
    pub assembly: AssemblyMode,
}

impl Default for SolverSettings {
    /// `dt = 1e-4 s`, 4 substeps, 4 PGS iterations, 1 stabilisation iteration, impulse joints only.
    fn default() -> Self {
        Self {
            dt: 1e-4,
            substeps: 4,
            pgs_iterations: 4,
            stabilization_iterations: 1,
            assembly: AssemblyMode::ImpulseOnly,
        }
    }
}

impl SolverSettings {
    /// The substep length `dt / substeps` (s): the `h` of `omega h`.
    pub fn substep_dt(&self) -> f64 {
        self.dt / self.substeps as f64
    }
}

/// The lowered description of a truss scene: nodes, members (struts and cables),
/// suspension springs and friction joints, plus the solver settings. Immutable once built
/// (MuJoCo's model/data split: the mutable state lives in a [`super::CreakWorld`]).
#[derive(Clone, Debug)]
pub struct SceneModel {
    pub(crate) nodes: Vec<Node>,
    pub(crate) members: Vec<Member>,
    pub(crate) suspensions: Vec<Suspension>,
    pub(crate) restraints: Vec<Restraint>,
    pub(crate) joints: Vec<FrictionJointModel>,
    pub(crate) channels: usize,
    pub(crate) solver: SolverSettings,
}

impl SceneModel {
    /// Start building a model.
    pub fn builder() -> super::SceneModelBuilder {
        super::SceneModelBuilder::new()
    }

    /// The nodes, indexed by [`NodeId`].
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }

    /// The members (struts and cables) in insertion order.
    pub fn members(&self) -> &[Member] {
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
    pub fn with_solver(&self, solver: SolverSettings) -> Result<Self, super::SceneError> {
        super::builder::validate_solver(&solver)?;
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
