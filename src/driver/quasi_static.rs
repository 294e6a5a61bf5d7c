//! The quasi-static model of a scene: linear statics of the scene's own springs with the
//! friction joints stuck at given slips, precomputed so that the interface forces are an
//! affine function of the channel temperatures.

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use crate::scene::linear_add_axial as add_axial;
use crate::scene::{Lateral, MemberKind, SceneModel, Support};

use super::DriverError;

/// Penalty stiffness of a rigid anchor and of locked lateral directions, relative to the
/// stiffest member (the rapier anchor is a hard constraint): the interface-force error is
/// about the structure's stiffness over this, ~1e-6 relative, while the regularisation
/// below stays 50x above the penalty's round-off (eps * PENALTY). Measured on the 60 s MODE
/// heating against rapier: 1e4 put the quasi-static breakaways 1.2 ms per slip late
/// (0.03 % of the window after 15 slips), 1e5 0.11 ms early, 1e6 0.02 ms.
const PENALTY: f64 = 1e6;

/// Penalty of the same springs in the linear dynamics of the stuck structure (the carried
/// ringing's modes), relative to the stiffest member. A symmetric eigen-decomposition has
/// absolute eigenvalue errors of `eps ||K||`: with the statics' 1e6 the petal's 0.1 Hz
/// mode came out 0.54 % low (1e4: 6e-5 against `fe::modes`), while the stiff modes the
/// penalty creates are dropped anyway (the substep kills them).
const PENALTY_DYNAMICS: f64 = 1e4;

/// Grounded stiffness on every DOF, relative to the stiffest member.
const REGULARISATION: f64 = 1e-8;

#[derive(Clone, Debug)]
struct JointRow {
    pin: Option<usize>,
    slider: Option<usize>,
    axis: [f64; 3],
    stiffness: f64,
    /// `stiffness` in the linear dynamics (a rigid anchor's penalty is `PENALTY_DYNAMICS`).
    stiffness_dynamics: f64,
    initial_slip: f64,
    lateral: bool,
}

/// The quasi-static model (see the module documentation).
#[derive(Clone, Debug)]
pub struct QuasiStatic {
    dof_of: Vec<Option<usize>>,
    ndof: usize,
    /// Stiffness of the current set of taut cables as factored (with the regularisation
    /// fallback, if it was needed) and its Cholesky factor.
    k_now: DMatrix<f64>,
    chol: Option<Cholesky<f64, Dyn>>,
    /// Stiffness without the cables and without the penalty springs.
    k_base: DMatrix<f64>,
    /// The penalty springs (anchors, locked lateral directions, restraints) per unit of
    /// penalty (stiffness `k_max` each).
    k_penalty: DMatrix<f64>,
    /// Which cables are taut.
    taut: Vec<bool>,
    /// Load per unit temperature change of each channel (ndof x channels).
    thermal: DMatrix<f64>,
    /// Load of the cable pretensions.
    pretension: DVector<f64>,
    joints: Vec<JointRow>,
    /// Penalty stiffness of rigid anchors (N/m).
    penalty: f64,
    /// The cable members.
    cables: Vec<CableRow>,
    /// Lumped mass of each DOF (kg).
    mass: Vec<f64>,
    /// Viscous damping matrix without the cables (N s/m).
    c_base: DMatrix<f64>,
    /// DOFs locked by restraints (rollers).
    restrained: Vec<usize>,
    /// Grounded stiffness added to every DOF when the stiffness is otherwise singular.
    regularisation: f64,
}

/// A cable of the scene as the quasi-static model sees it.
#[derive(Clone, Copy, Debug)]
struct CableRow {
    a: Option<usize>,
    b: Option<usize>,
    axis: [f64; 3],
    k: f64,
    /// Free thermal elongation per kelvin (m/K).
    al: f64,
    channel: usize,
    /// Pretension (N).
    p0: f64,
    /// Axial damping (N s/m).
    c: f64,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn perpendiculars(s: [f64; 3]) -> ([f64; 3], [f64; 3]) {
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

impl QuasiStatic {
    /// Assemble and factor the quasi-static model of `model`.
    pub fn new(model: &SceneModel) -> Result<Self, DriverError> {
        let mut dof_of = vec![None; model.nodes().len()];
        let mut ndof = 0;
        for (i, n) in model.nodes().iter().enumerate() {
            if n.support == Support::Free {
                dof_of[i] = Some(ndof);
                ndof += 3;
            }
        }
        let kmax = model
            .members()
            .iter()
            .map(|m| m.stiffness)
            .fold(0.0, f64::max)
            .max(1e-300);
        let mut mass = vec![0.0; ndof];
        for (i, n) in model.nodes().iter().enumerate() {
            if let Some(d) = dof_of[i] {
                mass[d..d + 3].iter_mut().for_each(|m| *m = n.mass);
            }
        }
        let mut c_base = DMatrix::zeros(ndof, ndof);
        let mut k = DMatrix::zeros(ndof, ndof);
        let mut kp = DMatrix::zeros(ndof, ndof);
        let mut add = |a: Option<usize>, b: Option<usize>, u: [f64; 3], kk: f64| {
            add_axial(&mut k, a, b, u, kk)
        };
        let channels = model.channels();
        let mut thermal = DMatrix::zeros(ndof, channels);
        let mut pretension = DVector::zeros(ndof);
        let mut cables = Vec::new();
        for (i, m) in model.members().iter().enumerate() {
            let Some((_, u)) = model.member_geometry(i) else {
                continue;
            };
            let (a, b) = (dof_of[m.a.0], dof_of[m.b.0]);
            if m.kind == MemberKind::Strut {
                add(a, b, u, m.stiffness);
                add_axial(&mut c_base, a, b, u, m.damping);
            }
            let n_per_k = m.stiffness * m.thermal_elongation;
            let p0 = match m.kind {
                MemberKind::Strut => 0.0,
                MemberKind::Cable { pretension } => pretension,
            };
            for p in 0..3 {
                if let Some(a) = a {
                    thermal[(a + p, m.channel)] -= n_per_k * u[p];
                    pretension[a + p] += p0 * u[p];
                }
                if let Some(b) = b {
                    thermal[(b + p, m.channel)] += n_per_k * u[p];
                    pretension[b + p] -= p0 * u[p];
                }
            }
            if let MemberKind::Cable { pretension } = m.kind {
                cables.push(CableRow {
                    a,
                    b,
                    axis: u,
                    k: m.stiffness,
                    al: m.thermal_elongation,
                    channel: m.channel,
                    p0: pretension,
                    c: m.damping,
                });
            }
        }
        for s in model.suspensions() {
            for d in 0..3 {
                let mut u = [0.0; 3];
                u[d] = 1.0;
                add(dof_of[s.node.0], None, u, s.stiffness);
                add_axial(&mut c_base, dof_of[s.node.0], None, u, s.damping);
            }
        }
        // Roller-type restraints: the locked world axes of partially fixed nodes, held like
        // the rigid anchors (and projected exactly on placement).
        let mut restrained = Vec::new();
        for rs in model.restraints() {
            let Some(d0) = dof_of[rs.node.0] else {
                continue;
            };
            for (d, &fixed) in rs.fixed.iter().enumerate() {
                if fixed {
                    let mut u = [0.0; 3];
                    u[d] = 1.0;
                    add_axial(&mut kp, Some(d0), None, u, kmax);
                    restrained.push(d0 + d);
                }
            }
        }
        let mut joints = Vec::new();
        for j in model.joints() {
            let s = j.axis;
            let kj = j.tangential_stiffness.unwrap_or(PENALTY * kmax);
            // Spring from slider (a) to pin (b) along s: energy k/2 ((u_p - u_s).s - d)^2.
            match j.tangential_stiffness {
                Some(kt) => add(dof_of[j.slider.0], dof_of[j.pin.0], s, kt),
                None => add_axial(&mut kp, dof_of[j.slider.0], dof_of[j.pin.0], s, kmax),
            }
            if j.lateral == Lateral::Locked {
                let (t1, t2) = perpendiculars(s);
                add_axial(&mut kp, dof_of[j.slider.0], dof_of[j.pin.0], t1, kmax);
                add_axial(&mut kp, dof_of[j.slider.0], dof_of[j.pin.0], t2, kmax);
            }
            joints.push(JointRow {
                pin: dof_of[j.pin.0],
                slider: dof_of[j.slider.0],
                axis: s,
                stiffness: kj,
                stiffness_dynamics: j.tangential_stiffness.unwrap_or(PENALTY_DYNAMICS * kmax),
                initial_slip: j.initial_slip,
                lateral: j.lateral == Lateral::Locked,
            });
        }
        // Regularise directions that nothing holds (e.g. the lateral DOFs of a
        // one-dimensional element): they carry no load, so a tiny grounded stiffness leaves
        // them at zero. Only DOFs whose own stiffness is negligible get it, so that a soft
        // structure (a petal's tip: ~1 N/m beside a 1e7 N/m latch) is not stiffened;
        // [`QuasiStatic::refactor`] regularises every DOF if that is not enough.
        let regularisation = REGULARISATION * kmax;
        for i in 0..ndof {
            if k[(i, i)] + PENALTY * kp[(i, i)] < 1e-3 * kmax * REGULARISATION.sqrt() {
                k[(i, i)] += regularisation;
            }
        }
        let taut = vec![true; cables.len()];
        let mut qs = Self {
            dof_of,
            ndof,
            k_now: DMatrix::zeros(0, 0),
            chol: None,
            k_base: k,
            k_penalty: kp,
            taut,
            thermal,
            pretension,
            joints,
            penalty: PENALTY * kmax,
            cables,
            mass,
            c_base,
            restrained,
            regularisation,
        };
        qs.refactor()?;
        Ok(qs)
    }

    /// Stiffness (N/m, with the penalty anchors) and viscous damping (N s/m) matrices of
    /// the current taut set, and the lumped mass of each DOF (kg): the linear dynamics of
    /// the stuck structure about its quasi-static state.
    pub(crate) fn dynamics(&self) -> (DMatrix<f64>, DMatrix<f64>, &[f64]) {
        let mut c = self.c_base.clone();
        for (i, cr) in self.cables.iter().enumerate() {
            if self.taut[i] {
                add_axial(&mut c, cr.a, cr.b, cr.axis, cr.c);
            }
        }
        (self.stiffness_with(PENALTY_DYNAMICS), c, &self.mass)
    }

    /// Stiffness of the current taut set (N/m, with the penalty anchors).
    fn stiffness(&self) -> DMatrix<f64> {
        self.stiffness_with(PENALTY)
    }

    /// Stiffness of the current taut set with the penalty springs at `penalty` (relative
    /// to the stiffest member).
    fn stiffness_with(&self, penalty: f64) -> DMatrix<f64> {
        let mut k = &self.k_base + &self.k_penalty * penalty;
        for (i, cr) in self.cables.iter().enumerate() {
            if self.taut[i] {
                add_axial(&mut k, cr.a, cr.b, cr.axis, cr.k);
            }
        }
        k
    }

    /// Number of DOFs (three per free node).
    pub(crate) fn ndof(&self) -> usize {
        self.ndof
    }

    /// The DOF vector of per-node vectors (fixed nodes dropped).
    pub(crate) fn dof_vector(&self, nodes: &[[f64; 3]]) -> DVector<f64> {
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

    /// Holding force of each joint (N) per unit of the displacement shape `phi` (a mode
    /// shape: the joints' anchors do not move).
    pub(crate) fn shape_forces(&self, phi: &DVector<f64>, out: &mut Vec<f64>) {
        out.clear();
        out.extend(
            self.joints
                .iter()
                .map(|j| j.stiffness_dynamics * self.rel(j, phi)),
        );
    }

    /// Invert the stiffness of the current taut set (regularising every DOF if it is
    /// singular as it stands: a mechanism of several DOFs).
    fn refactor(&mut self) -> Result<(), DriverError> {
        let mut k = self.stiffness();
        if self.ndof == 0 {
            self.k_now = DMatrix::zeros(0, 0);
            self.chol = None;
            return Ok(());
        }
        let chol = match k.clone().cholesky() {
            Some(c) => Some(c),
            None => {
                for i in 0..self.ndof {
                    k[(i, i)] += self.regularisation;
                }
                k.clone().cholesky()
            }
        };
        self.chol = Some(chol.ok_or_else(|| DriverError::Input {
            message: "the quasi-static stiffness is singular (a mechanism: a node held by no member, support or suspension in some direction, e.g. after cables went slack); use --integrator fixed".into(),
        })?);
        self.k_now = k;
        Ok(())
    }

    /// Tension of cable `c` in state `u` if it were taut (N).
    fn cable_tension(&self, c: usize, u: &DVector<f64>, delta_t: &[f64]) -> f64 {
        let CableRow {
            a,
            b,
            axis,
            k,
            al,
            channel: ch,
            p0,
            ..
        } = self.cables[c];
        let get = |d: Option<usize>| d.map_or([0.0; 3], |d| [u[d], u[d + 1], u[d + 2]]);
        let (ua, ub) = (get(a), get(b));
        let e = dot([ub[0] - ua[0], ub[1] - ua[1], ub[2] - ua[2]], axis);
        k * (e - al * delta_t[ch]) + p0
    }

    /// Find the set of taut cables consistent with `delta_t` and `slips` (active-set
    /// iteration: a taut cable in compression goes slack, a slack one stretched beyond its
    /// rest length becomes taut). Returns whether the set changed.
    pub fn settle_cables(&mut self, delta_t: &[f64], slips: &[f64]) -> Result<bool, DriverError> {
        let mut changed = false;
        for _ in 0..4 * self.cables.len().max(1) {
            let u = self.solve(delta_t, slips);
            // Flip the worst violation first; a small tolerance keeps a cable at zero
            // tension from chattering between the two sets.
            let mut flip: Option<(usize, f64)> = None;
            for c in 0..self.cables.len() {
                let n = self.cable_tension(c, &u, delta_t);
                let violation = if self.taut[c] { -n } else { n };
                let tol = 1e-3 * self.cables[c].p0.abs() + 1e-9;
                if violation > tol && flip.is_none_or(|(_, v)| violation > v) {
                    flip = Some((c, violation));
                }
            }
            let flip = flip.map(|(c, _)| c);
            match flip {
                Some(c) => {
                    self.taut[c] = !self.taut[c];
                    self.refactor()?;
                    changed = true;
                }
                None => return Ok(changed),
            }
        }
        // No consistent set within the iteration budget (near a mechanism: slack
        // diagonals leave shear modes held only by the regularisation): keep the last set;
        // the dynamic windows resolve slack exactly.
        Ok(changed)
    }

    /// Displacements (one vector per DOF) for channel temperature changes `delta_t` and
    /// joint slips `slips` (the stuck anchors' `dx`).
    pub fn solve(&self, delta_t: &[f64], slips: &[f64]) -> DVector<f64> {
        let mut f = &self.thermal * DVector::from_column_slice(delta_t) + &self.pretension;
        // Slack cables carry nothing: remove their thermal and pretension loads.
        for (c, cr) in self.cables.iter().enumerate() {
            let (a, b, axis, k, al, ch, p0) = (cr.a, cr.b, cr.axis, cr.k, cr.al, cr.channel, cr.p0);
            if self.taut[c] {
                continue;
            }
            let n0 = k * al * delta_t[ch] - p0;
            for p in 0..3 {
                if let Some(a) = a {
                    f[a + p] += n0 * axis[p];
                }
                if let Some(b) = b {
                    f[b + p] -= n0 * axis[p];
                }
            }
        }
        for (j, &slip) in self.joints.iter().zip(slips) {
            let d = slip - j.initial_slip;
            for p in 0..3 {
                if let Some(b) = j.pin {
                    f[b + p] += j.stiffness * d * j.axis[p];
                }
                if let Some(a) = j.slider {
                    f[a + p] -= j.stiffness * d * j.axis[p];
                }
            }
        }
        let Some(chol) = &self.chol else {
            return DVector::zeros(self.ndof);
        };
        // A Cholesky solve and one step of iterative refinement: the penalty anchors make
        // the stiffness ill-conditioned (1e11 N/m beside 24 N/m suspensions), and a joint's
        // holding force is the small difference `k (rel - slip)` of large terms. An explicit
        // inverse left round-off noise of ~2e-4 Fs in it once a joint had slipped.
        let mut u = chol.solve(&f);
        let r = &f - &self.k_now * &u;
        u += chol.solve(&r);
        u
    }

    /// [`QuasiStatic::solve`] with every rigid joint projected onto its anchor: the
    /// state to place a rapier scene in.
    pub fn placement(&self, delta_t: &[f64], slips: &[f64]) -> DVector<f64> {
        self.placement_and_forces(delta_t, slips).0
    }

    /// The placement state (per-node displacements) and the joints' holding forces, from
    /// one solve.
    pub fn placement_and_forces(&self, delta_t: &[f64], slips: &[f64]) -> (DVector<f64>, Vec<f64>) {
        let mut u = self.solve(delta_t, slips);
        let mut forces = Vec::new();
        self.joint_forces(&u, slips, &mut forces);
        self.project(&mut u, slips);
        (u, forces)
    }

    /// Move each joint's slider so that the joint's relative displacement is exactly its
    /// anchor (slip axis) and zero across it (locked lateral directions): the penalty
    /// springs leave residuals of `F / k_penalty` that a rigid rapier anchor would correct
    /// in one substep with a large impulse.
    pub(crate) fn project(&self, u: &mut DVector<f64>, slips: &[f64]) {
        for &d in &self.restrained {
            u[d] = 0.0;
        }
        for (j, &slip) in self.joints.iter().zip(slips) {
            if j.stiffness < self.penalty {
                continue; // a physical tangential spring: its deflection is real
            }
            let Some(sd) = j.slider else { continue };
            let p = j.pin.map_or([0.0; 3], |d| [u[d], u[d + 1], u[d + 2]]);
            // Slider displacement that makes (u_p - u_s) = d s exactly.
            let d = slip - j.initial_slip;
            let lateral_locked = j.lateral;
            let s_now = [u[sd], u[sd + 1], u[sd + 2]];
            let rel = [p[0] - s_now[0], p[1] - s_now[1], p[2] - s_now[2]];
            let along = dot(rel, j.axis);
            let target = if lateral_locked {
                [
                    p[0] - d * j.axis[0],
                    p[1] - d * j.axis[1],
                    p[2] - d * j.axis[2],
                ]
            } else {
                let c = along - d;
                [
                    s_now[0] + c * j.axis[0],
                    s_now[1] + c * j.axis[1],
                    s_now[2] + c * j.axis[2],
                ]
            };
            for q in 0..3 {
                u[sd + q] = target[q];
            }
        }
    }

    fn rel(&self, j: &JointRow, u: &DVector<f64>) -> f64 {
        let get = |d: Option<usize>| d.map_or([0.0; 3], |d| [u[d], u[d + 1], u[d + 2]]);
        let (p, s) = (get(j.pin), get(j.slider));
        dot([p[0] - s[0], p[1] - s[1], p[2] - s[2]], j.axis)
    }

    /// Interface (holding) forces of the joints (N, the friction sign convention) in the
    /// state `u` with slips `slips`.
    pub fn joint_forces(&self, u: &DVector<f64>, slips: &[f64], out: &mut Vec<f64>) {
        out.clear();
        for (j, &slip) in self.joints.iter().zip(slips) {
            out.push(j.stiffness * (self.rel(j, u) - (slip - j.initial_slip)));
        }
    }

    /// Per-node displacement vectors (fixed nodes zero).
    pub fn node_displacements(&self, u: &DVector<f64>) -> Vec<[f64; 3]> {
        self.dof_of
            .iter()
            .map(|d| d.map_or([0.0; 3], |d| [u[d], u[d + 1], u[d + 2]]))
            .collect()
    }
}
