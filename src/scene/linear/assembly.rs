//! The one linear (small-strain) assembly of a [`SceneModel`], shared by the linear
//! reference model ([`super::LinearTruss`]) and the multi-rate driver's quasi-static model
//! (`driver::QuasiStatic`).
//!
//! It numbers the DOFs (three per free node, in node order), lumps the masses and lists
//! every axial spring of the model as an element row on those DOFs: members (struts,
//! cables, per-axis ground springs), the three axes of each suspension, the locked axes of
//! each restraint and, per friction joint, its slip axis and (laterally locked) its two
//! lateral directions. Consumers assemble their matrices from the rows with their own
//! policy (which rows, what stiffness: the penalty of a rigid anchor, cables taut or
//! slack) by [`LinearAssembly::add_springs`]; the thermal and pretension loads come from
//! the member rows as an affine map of the channel temperatures
//! ([`LinearAssembly::thermal_loads`]). The rows are the element list a sparse assembly
//! would read as well; the dense helpers are what the consumers use today.
//!
//! Row order is fixed (members in model order, suspensions, restraints, joints with the
//! slip axis before the lateral directions) and every matrix entry is accumulated in that
//! order, so results are bit-reproducible.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::rotations::{couplings, Coupling, RotatingLayout};
use crate::scene::{Lateral, MemberKind, NodeSupport, SceneModel};

/// What an axial spring of the assembly is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SpringKind {
    /// A strut (or per-axis ground spring) of the model: member `member`.
    Strut { member: usize },
    /// A tension-only cable of the model: member `member`.
    Cable { member: usize },
    /// One world axis of a suspension.
    Suspension,
    /// A locked world axis of a restraint (a constraint).
    Restraint,
    /// The slip axis of friction joint `joint`: its tangential stiffness, or a constraint
    /// (a rigid anchor).
    SlipAxis { joint: usize },
    /// A locked lateral direction of friction joint `joint` (a constraint).
    Lateral { joint: usize },
}

/// An axial spring between the 3-DOF blocks starting at `a` and `b` (`None`: the ground).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Spring {
    pub a: Option<usize>,
    pub b: Option<usize>,
    /// Unit axis.
    pub axis: [f64; 3],
    pub kind: SpringKind,
    /// Physical stiffness (N/m); `None` for a constraint (held by a consumer's penalty).
    pub stiffness: Option<f64>,
    /// Viscous damping (N s/m).
    pub damping: f64,
}

impl Spring {
    /// Whether the spring is a constraint (restraint, rigid anchor, lateral lock).
    pub fn is_constraint(&self) -> bool {
        self.stiffness.is_none()
    }
}

/// A member of the model on the DOFs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MemberRow {
    pub a: Option<usize>,
    pub b: Option<usize>,
    /// Unit axis from a to b in the reference state.
    pub axis: [f64; 3],
    /// Axial stiffness (N/m).
    pub stiffness: f64,
    /// Free thermal elongation per kelvin (m/K).
    pub thermal_elongation: f64,
    pub channel: usize,
    /// Cable pretension (N; zero for a strut).
    pub pretension: f64,
    /// Axial damping (N s/m).
    pub damping: f64,
    pub cable: bool,
}

impl MemberRow {
    /// Axial force (N, tension positive) in the displacement state `u` for temperature
    /// change `delta_t` of its channel: `k (e - alpha_l dT) + P0`.
    pub fn force(&self, u: &DVector<f64>, delta_t: f64) -> f64 {
        let (ua, ub) = (block(u, self.a), block(u, self.b));
        let e: f64 = (0..3).map(|p| (ub[p] - ua[p]) * self.axis[p]).sum();
        self.stiffness * (e - self.thermal_elongation * delta_t) + self.pretension
    }
}

/// A friction joint of the model on the DOFs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct JointDofs {
    pub pin: Option<usize>,
    pub slider: Option<usize>,
    /// Unit slip axis.
    pub axis: [f64; 3],
    /// The two lateral directions, if they are locked.
    pub lateral: Option<([f64; 3], [f64; 3])>,
    /// Tangential stiffness of the stuck interface (N/m); `None`: a rigid anchor.
    pub tangential_stiffness: Option<f64>,
    /// Residual slip at the start (m).
    pub initial_slip: f64,
}

impl JointDofs {
    /// Relative displacement `(u_pin - u_slider) . s` along the slip axis in state `u`.
    pub fn relative(&self, u: &DVector<f64>) -> f64 {
        let (p, s) = (block(u, self.pin), block(u, self.slider));
        dot([p[0] - s[0], p[1] - s[1], p[2] - s[2]], self.axis)
    }
}

/// The linear assembly of a scene model (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct LinearAssembly {
    dof_of: Vec<Option<usize>>,
    ndof: usize,
    mass: Vec<f64>,
    members: Vec<MemberRow>,
    springs: Vec<Spring>,
    joints: Vec<JointDofs>,
    restrained: Vec<usize>,
    channels: usize,
    stiffest: f64,
    /// The rotating bodies' DOFs (a scene with frame members or seats; `None`: a truss).
    rotating: Option<RotatingLayout>,
    /// The rows coupling rotating bodies (empty for a truss).
    couplings: Vec<Coupling>,
}

impl LinearAssembly {
    /// The assembly of `model`.
    pub fn new(model: &SceneModel) -> Self {
        let rotating = model.has_rotations().then(|| RotatingLayout::new(model));
        let (dof_of, ndof) = match &rotating {
            Some(l) => (l.dof_of.clone(), l.ndof),
            None => {
                let mut dof_of = vec![None; model.nodes().len()];
                let mut ndof = 0;
                for (i, n) in model.nodes().iter().enumerate() {
                    if n.support == NodeSupport::Free {
                        dof_of[i] = Some(ndof);
                        ndof += 3;
                    }
                }
                (dof_of, ndof)
            }
        };
        let mut mass = vec![0.0; ndof];
        for (i, n) in model.nodes().iter().enumerate() {
            if let Some(d) = dof_of[i] {
                mass[d..d + 3].iter_mut().for_each(|m| *m = n.mass);
            }
        }
        if let Some(l) = &rotating {
            for b in &l.bodies {
                for p in 0..6 {
                    mass[b.dof + p] = b.mass[(p, p)];
                }
            }
        }
        let chains = model
            .frames()
            .iter()
            .map(|f| f.chain.largest_stiffness(false))
            .fold(0.0, f64::max);
        let stiffest = model
            .members()
            .iter()
            .map(|m| m.stiffness)
            .fold(chains, f64::max)
            .max(1e-300);
        let mut asm = Self {
            dof_of,
            ndof,
            mass,
            members: Vec::new(),
            springs: Vec::new(),
            joints: Vec::new(),
            restrained: Vec::new(),
            channels: model.channels(),
            stiffest,
            couplings: Vec::new(),
            rotating,
        };
        asm.add_members(model);
        asm.add_supports(model);
        asm.add_joints(model);
        if let Some(l) = &asm.rotating {
            asm.couplings = couplings(model, l, stiffest);
            asm.channels = model.channels() + 2 * model.frames().len();
        }
        asm
    }

    fn add_members(&mut self, model: &SceneModel) {
        for (i, m) in model.members().iter().enumerate() {
            let Some((_, axis)) = model.member_geometry(i) else {
                continue;
            };
            let (a, b) = (self.dof_of[m.a.0], self.dof_of[m.b.0]);
            let cable = matches!(m.kind, MemberKind::Cable { .. });
            self.members.push(MemberRow {
                a,
                b,
                axis,
                stiffness: m.stiffness,
                thermal_elongation: m.thermal_elongation,
                channel: m.channel,
                pretension: m.pretension(),
                damping: m.damping,
                cable,
            });
            let kind = if cable {
                SpringKind::Cable { member: i }
            } else {
                SpringKind::Strut { member: i }
            };
            self.springs.push(Spring {
                a,
                b,
                axis,
                kind,
                stiffness: Some(m.stiffness),
                damping: m.damping,
            });
        }
    }

    fn add_supports(&mut self, model: &SceneModel) {
        for s in model.suspensions() {
            for d in 0..3 {
                self.springs.push(Spring {
                    a: self.dof_of[s.node.0],
                    b: None,
                    axis: unit(d),
                    kind: SpringKind::Suspension,
                    stiffness: Some(s.stiffness),
                    damping: s.damping,
                });
            }
        }
        for r in model.restraints() {
            let Some(d0) = self.dof_of[r.node.0] else {
                continue;
            };
            for (d, &fixed) in r.fixed.iter().enumerate() {
                if fixed {
                    self.springs.push(Spring {
                        a: Some(d0),
                        b: None,
                        axis: unit(d),
                        kind: SpringKind::Restraint,
                        stiffness: None,
                        damping: 0.0,
                    });
                    self.restrained.push(d0 + d);
                }
            }
        }
    }

    /// Each joint's springs run from the slider (`a`) to the pin (`b`): energy
    /// `k/2 ((u_p - u_s) . s - d)^2` along the slip axis `s`.
    fn add_joints(&mut self, model: &SceneModel) {
        for (i, j) in model.joints().iter().enumerate() {
            let (pin, slider) = (self.dof_of[j.pin.0], self.dof_of[j.slider.0]);
            let lateral = (j.lateral == Lateral::Locked).then(|| perpendiculars(j.axis));
            let spring = |axis, kind, stiffness| Spring {
                a: slider,
                b: pin,
                axis,
                kind,
                stiffness,
                damping: 0.0,
            };
            self.springs.push(spring(
                j.axis,
                SpringKind::SlipAxis { joint: i },
                j.tangential_stiffness,
            ));
            if let Some((t1, t2)) = lateral {
                for t in [t1, t2] {
                    self.springs
                        .push(spring(t, SpringKind::Lateral { joint: i }, None));
                }
            }
            self.joints.push(JointDofs {
                pin,
                slider,
                axis: j.axis,
                lateral,
                tangential_stiffness: j.tangential_stiffness,
                initial_slip: j.initial_slip,
            });
        }
    }

    /// Number of DOFs (three per free node).
    pub fn ndof(&self) -> usize {
        self.ndof
    }

    /// First DOF of each node (`None`: a fixed node), node order.
    pub fn dof_of(&self) -> &[Option<usize>] {
        &self.dof_of
    }

    /// Lumped mass of each DOF (kg).
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }

    /// The members, model order.
    pub fn members(&self) -> &[MemberRow] {
        &self.members
    }

    /// The friction joints, model order.
    pub fn joints(&self) -> &[JointDofs] {
        &self.joints
    }

    /// The DOFs locked by restraints (rollers).
    pub fn restrained(&self) -> &[usize] {
        &self.restrained
    }

    /// Axial stiffness of the stiffest member (N/m; at least 1e-300): the scale of
    /// penalties and regularisations.
    pub fn stiffest_member(&self) -> f64 {
        self.stiffest
    }

    /// The rotating bodies' layout (`None`: a truss).
    pub fn rotating(&self) -> Option<&RotatingLayout> {
        self.rotating.as_ref()
    }

    /// The coupling rows of the rotating bodies, in assembly order (empty for a truss).
    pub fn couplings(&self) -> &[Coupling] {
        &self.couplings
    }

    /// Number of inputs the loads are affine in: the temperature channels, then (a scene
    /// with frame members) each frame's two through-section differences `[y, z]` (K, its
    /// section axes).
    pub fn inputs(&self) -> usize {
        self.channels
    }

    /// Every axial spring, in assembly order (for consumers with their own storage).
    pub fn springs(&self) -> &[Spring] {
        &self.springs
    }

    /// Add `value(spring)` (N/m or N s/m; `None`: leave the spring out) of every spring,
    /// in assembly order, to the dense matrix `k`.
    pub fn add_springs(&self, k: &mut DMatrix<f64>, value: impl Fn(&Spring) -> Option<f64>) {
        for s in &self.springs {
            if let Some(kk) = value(s) {
                add_axial(k, s.a, s.b, s.axis, kk);
            }
        }
    }

    /// The loads of the members as an affine map of the channel temperature changes: the
    /// load per kelvin of each channel (ndof x channels: each member pushes its ends apart
    /// by `k alpha_l` per kelvin) and the load of the cable pretensions (pulling the ends
    /// together), cables taut.
    pub fn thermal_loads(&self) -> (DMatrix<f64>, DVector<f64>) {
        let mut thermal = DMatrix::zeros(self.ndof, self.channels);
        let mut pretension = DVector::zeros(self.ndof);
        for m in &self.members {
            let n_per_k = m.stiffness * m.thermal_elongation;
            let mut column = thermal.column_mut(m.channel);
            add_axial_load(column.as_mut_slice(), m.a, m.b, m.axis, n_per_k);
            // The pretension pulls the ends together: the push of `P0` from b to a.
            add_axial_load(pretension.as_mut_slice(), m.b, m.a, m.axis, m.pretension);
        }
        for c in &self.couplings {
            let Some(k) = c.stiffness else { continue };
            for &(input, r) in &c.rest {
                for &(d, g) in &c.terms {
                    thermal[(d, input)] += k * r * g;
                }
            }
        }
        (thermal, pretension)
    }

    /// The DOF vector of per-node vectors (fixed nodes dropped).
    pub fn dof_vector(&self, nodes: &[[f64; 3]]) -> DVector<f64> {
        let mut u = DVector::zeros(self.ndof);
        for (d, v) in self.dof_of.iter().zip(nodes) {
            if let Some(d) = *d {
                u[d] = v[0];
                u[d + 1] = v[1];
                u[d + 2] = v[2];
            }
        }
        u
    }

    /// Per-node vectors of the DOF vector `u` (fixed nodes zero).
    pub fn node_vectors(&self, u: &DVector<f64>) -> Vec<[f64; 3]> {
        self.dof_of.iter().map(|&d| block(u, d)).collect()
    }
}

/// The 3-vector of the block starting at DOF `d` of `u` (`None`: zero).
pub(crate) fn block(u: &DVector<f64>, d: Option<usize>) -> [f64; 3] {
    d.map_or([0.0; 3], |d| [u[d], u[d + 1], u[d + 2]])
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn unit(d: usize) -> [f64; 3] {
    let mut u = [0.0; 3];
    u[d] = 1.0;
    u
}

/// Two unit vectors perpendicular to the unit `s` and to each other.
pub(crate) fn perpendiculars(s: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let t = if s[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let c = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let n = |v: [f64; 3]| {
        let l = dot(v, v).sqrt();
        [v[0] / l, v[1] / l, v[2] / l]
    };
    let t1 = n(c(s, t));
    let t2 = n(c(s, t1));
    (t1, t2)
}

/// Add an axial spring `kk` along unit `u` between the 3-DOF blocks starting at `a` and
/// `b` (`None`: grounded) to the dense stiffness `k`.
pub(crate) fn add_axial(
    k: &mut DMatrix<f64>,
    a: Option<usize>,
    b: Option<usize>,
    u: [f64; 3],
    kk: f64,
) {
    for p in 0..3 {
        for q in 0..3 {
            let v = kk * u[p] * u[q];
            if let Some(a) = a {
                k[(a + p, a + q)] += v;
            }
            if let Some(b) = b {
                k[(b + p, b + q)] += v;
            }
            if let (Some(a), Some(b)) = (a, b) {
                k[(a + p, b + q)] -= v;
                k[(b + p, a + q)] -= v;
            }
        }
    }
}

/// Add `kk g g^T` of coupling `c` to the dense stiffness `k`.
pub(crate) fn add_coupling(k: &mut DMatrix<f64>, c: &Coupling, kk: f64) {
    for &(p, gp) in &c.terms {
        for &(q, gq) in &c.terms {
            k[(p, q)] += kk * gp * gq;
        }
    }
}

/// Add the load of an axial force `n` along unit `u` between the blocks at `a` and `b`:
/// `-n u` at `a`, `+n u` at `b` (the ends pushed apart; swap `a` and `b` to pull them
/// together).
pub(crate) fn add_axial_load(
    f: &mut [f64],
    a: Option<usize>,
    b: Option<usize>,
    u: [f64; 3],
    n: f64,
) {
    for p in 0..3 {
        if let Some(a) = a {
            f[a + p] -= n * u[p];
        }
        if let Some(b) = b {
            f[b + p] += n * u[p];
        }
    }
}

/// The symmetric eigen-decomposition of the mass-scaled stiffness `M^-1/2 K M^-1/2`
/// (lumped masses `mass`), and the square roots of the masses.
pub(crate) fn mass_scaled_eigen(
    k: &DMatrix<f64>,
    mass: &[f64],
) -> (SymmetricEigen<f64, nalgebra::Dyn>, Vec<f64>) {
    let n = mass.len();
    let sq: Vec<f64> = mass.iter().map(|m| m.sqrt()).collect();
    let a = DMatrix::from_fn(n, n, |i, j| k[(i, j)] / (sq[i] * sq[j]));
    (SymmetricEigen::new(a), sq)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::Coulomb;
    use crate::scene::{FrictionJointModel, SceneMember};

    /// A node on a strut and a cable, suspended, a roller on two axes and a laterally
    /// locked joint with a tangential stiffness to a second node.
    fn model() -> SceneModel {
        let mut b = SceneModel::builder();
        let g = b.add_fixed_node([0.0; 3]);
        let n = b.add_node([1.0, 0.0, 0.0], 2.0);
        let m = b.add_node([0.0, 1.0, 0.0], 3.0);
        b.add_member(SceneMember::strut(g, n, 1e6).thermal(2e-5, 1).damping(4.0));
        b.add_member(SceneMember::cable(g, m, 5e5, 30.0).thermal(1e-5, 0));
        b.add_suspension(m, 10.0, 0.5);
        b.add_restraint(n, [true, false, true]);
        let law = Coulomb::new(10.0, 8.0).unwrap();
        b.add_friction_joint(
            FrictionJointModel::new(n, m, [0.0, 0.0, 2.0], Box::new(law)).tangential_stiffness(7e4),
        );
        b.build().unwrap()
    }

    #[test]
    fn rows_come_in_assembly_order() {
        let asm = LinearAssembly::new(&model());
        assert_eq!(
            (asm.ndof(), asm.dof_of()),
            (6, &[None, Some(0), Some(3)][..])
        );
        assert_eq!(asm.mass(), &[2.0, 2.0, 2.0, 3.0, 3.0, 3.0]);
        let kinds: Vec<SpringKind> = asm.springs.iter().map(|s| s.kind).collect();
        use SpringKind as K;
        assert_eq!(
            kinds,
            [
                K::Strut { member: 0 },
                K::Cable { member: 1 },
                K::Suspension,
                K::Suspension,
                K::Suspension,
                K::Restraint,
                K::Restraint,
                K::SlipAxis { joint: 0 },
                K::Lateral { joint: 0 },
                K::Lateral { joint: 0 },
            ]
        );
        let constraints: Vec<bool> = asm.springs.iter().map(Spring::is_constraint).collect();
        let expect = [
            false, false, false, false, false, true, true, false, true, true,
        ];
        assert_eq!(constraints, expect);
        assert_eq!(asm.restrained(), &[0, 2]);
        // Joint rows run from the slider to the pin; the lateral directions are unit and
        // perpendicular to the normalised slip axis and to each other.
        let j = asm.joints()[0];
        assert_eq!(
            (j.pin, j.slider, j.axis),
            (Some(0), Some(3), [0.0, 0.0, 1.0])
        );
        let (t1, t2) = j.lateral.unwrap();
        for (a, b) in [(t1, t2), (t1, j.axis), (t2, j.axis)] {
            assert!(dot(a, b).abs() < 1e-15);
        }
        assert!((dot(t1, t1) - 1.0).abs() < 1e-15 && (dot(t2, t2) - 1.0).abs() < 1e-15);
        assert_eq!(asm.stiffest_member(), 1e6);
    }

    #[test]
    fn loads_are_the_members_thermal_and_pretension_forces() {
        let model = model();
        let asm = LinearAssembly::new(&model);
        let (thermal, pretension) = asm.thermal_loads();
        assert_eq!(thermal.shape(), (6, 2));
        // The strut (channel 1) pushes node n along +x by k alpha_l per kelvin; the cable
        // (channel 0) pushes node m along +y, and its pretension pulls m towards the ground.
        let mut expect = DMatrix::zeros(6, 2);
        expect[(0, 1)] = 1e6 * 2e-5;
        expect[(4, 0)] = 5e5 * 1e-5;
        assert_eq!(thermal, expect);
        let mut p = DVector::zeros(6);
        p[4] = -30.0;
        assert_eq!(pretension, p);
        // A member's force in a displacement state: k (e - alpha_l dT) + P0.
        let mut u = DVector::zeros(6);
        u[4] = 1e-4;
        let cable = asm.members()[1];
        assert!(cable.cable);
        assert!((cable.force(&u, 2.0) - (5e5 * (1e-4 - 2e-5) + 30.0)).abs() < 1e-9);
        assert_eq!(asm.node_vectors(&u)[2], [0.0, 1e-4, 0.0]);
        assert_eq!(asm.dof_vector(&asm.node_vectors(&u)), u);
    }

    #[test]
    fn dense_assembly_is_symmetric_with_the_springs_on_their_axes() {
        let asm = LinearAssembly::new(&model());
        let mut k = DMatrix::zeros(6, 6);
        asm.add_springs(&mut k, |s| s.stiffness);
        assert_eq!(k, k.transpose());
        // Node n: the strut on x; node m: the cable on y plus the suspension; the
        // tangential spring on z between them; the constraints left out.
        assert_eq!(k[(0, 0)], 1e6);
        assert_eq!(k[(4, 4)], 5e5 + 10.0);
        assert_eq!((k[(2, 2)], k[(5, 5)], k[(2, 5)]), (7e4, 7e4 + 10.0, -7e4));
        assert_eq!(k[(1, 1)], 0.0);
    }
}
