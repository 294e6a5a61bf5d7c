//! The quasi-static model of a scene: linear statics of the scene's own springs with the
//! friction joints stuck at given slips, precomputed so that the interface forces are an
//! affine function of the channel temperatures.
//!
//! Its matrices come from the scene's [`LinearAssembly`] (the rows `scene::LinearTruss`
//! assembles as well) with this model's policy: rigid anchors, locked lateral directions
//! and restraints as penalty springs, cables per taut set, a grounded regularisation of
//! the DOFs nothing holds.

use nalgebra::{DMatrix, DVector};

use crate::scene::linear::{
    add_axial_load, block, dot, JointDofs, LinearAssembly, MemberRow, SpringKind,
};
use crate::scene::{CreakWorld, PlacedBody, SceneModel};

use super::DriverError;

mod influence;
mod matrix;
mod modes;
mod seats;
use influence::Influence;
use matrix::QsFactor;
pub(crate) use matrix::QsMatrix;
pub(crate) use seats::seat_breaks_away;
use seats::{HeldRow, HeldSeat};

/// Taut sets whose influence coefficients are kept.
const INFLUENCE_CACHE: usize = 16;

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

/// A friction joint as the quasi-static model holds it.
#[derive(Clone, Debug)]
struct HeldJoint {
    dofs: JointDofs,
    /// Stiffness of the stuck interface in the statics: the tangential stiffness, or the
    /// penalty of a rigid anchor (N/m).
    stiffness: f64,
    /// `stiffness` in the linear dynamics (a rigid anchor's penalty is `PENALTY_DYNAMICS`).
    stiffness_dynamics: f64,
}

/// The quasi-static model (see the module documentation).
#[derive(Clone, Debug)]
pub struct QuasiStatic {
    /// The scene's linear assembly: DOFs, masses, springs.
    assembly: LinearAssembly,
    /// Stiffness of the current set of taut cables as factored (with the regularisation
    /// fallback, if it was needed) and its Cholesky factor.
    k_now: QsMatrix,
    chol: Option<QsFactor>,
    /// Stiffness without the cables and without the penalty springs.
    k_base: QsMatrix,
    /// The penalty springs (anchors, locked lateral directions, restraints) per unit of
    /// penalty (stiffness `k_max` each).
    k_penalty: QsMatrix,
    /// The cables (indices into the assembly's members) and which are taut.
    cables: Vec<usize>,
    taut: Vec<bool>,
    /// Load per unit temperature change of each channel (ndof x channels).
    /// (Dense models only: a large model has a channel per member, and the loads are
    /// summed from the members' rows instead.)
    thermal: Option<DMatrix<f64>>,
    /// Number of temperature channels.
    channels: usize,
    /// Load of the cable pretensions.
    pretension: DVector<f64>,
    joints: Vec<HeldJoint>,
    /// Penalty stiffness of rigid anchors (N/m).
    penalty: f64,
    /// Viscous damping matrix without the cables (N s/m).
    c_base: QsMatrix,
    /// Grounded stiffness added to every DOF when the stiffness is otherwise singular.
    regularisation: f64,
    /// Influence coefficients of the current taut set, and of the last sets met.
    influence: Influence,
    influences: Vec<Influence>,
    /// The cables' violations at the last slack check of the current taut set.
    cable_check: Option<CableCheck>,
    /// The seats' anchored slip rotations (their slips follow the axial joints'), and
    /// the seats (empty in a truss).
    seat_rows: Vec<HeldRow>,
    seats: Vec<HeldSeat>,
}

/// The state of the last slack check: the temperatures, the slips past the initial ones
/// and each cable's violation (compression of a taut cable, stretch of a slack one; N).
#[derive(Clone, Debug)]
struct CableCheck {
    delta_t: Vec<f64>,
    s: Vec<f64>,
    violations: Vec<f64>,
}

impl QuasiStatic {
    /// Assemble and factor the quasi-static model of `model`.
    pub fn new(model: &SceneModel) -> Result<Self, DriverError> {
        let assembly = LinearAssembly::new(model);
        let ndof = assembly.ndof();
        let kmax = assembly.stiffest_member();
        let zero = QsMatrix::zeros(&assembly);
        let zeros = || zero.clone();
        // The structure's own springs; the penalty springs per unit of penalty; the
        // dampers. Cables are added per taut set.
        let (mut k, mut kp, mut c_base) = (zeros(), zeros(), zeros());
        k.add_springs(&assembly, |s| match s.kind {
            SpringKind::Strut { .. } | SpringKind::Suspension => s.stiffness,
            SpringKind::SlipAxis { .. } => s.stiffness,
            _ => None,
        });
        kp.add_springs(&assembly, |s| s.is_constraint().then_some(kmax));
        c_base.add_springs(&assembly, |s| match s.kind {
            SpringKind::Strut { .. } | SpringKind::Suspension => Some(s.damping),
            _ => None,
        });
        k.add_couplings(&assembly, |c| c.stiffness);
        kp.add_couplings(&assembly, |c| c.stiffness.is_none().then_some(c.scale));
        c_base.add_couplings(&assembly, |c| c.stiffness.map(|_| c.damping));
        let (thermal, pretension) = if k.is_skyline() {
            let mut p = DVector::zeros(ndof);
            for m in assembly.members() {
                add_axial_load(p.as_mut_slice(), m.b, m.a, m.axis, m.pretension);
            }
            (None, p)
        } else {
            let (t, p) = assembly.thermal_loads();
            (Some(t), p)
        };
        let cables: Vec<usize> = (0..assembly.members().len())
            .filter(|&i| assembly.members()[i].cable)
            .collect();
        let joints = assembly
            .joints()
            .iter()
            .map(|j| HeldJoint {
                dofs: *j,
                stiffness: j.tangential_stiffness.unwrap_or(PENALTY * kmax),
                stiffness_dynamics: j.tangential_stiffness.unwrap_or(PENALTY_DYNAMICS * kmax),
            })
            .collect();
        let (seat_rows, seats) =
            seats::held_seats(model, &assembly, assembly.joints().len(), PENALTY);
        // Regularise directions that nothing holds (e.g. the lateral DOFs of a
        // one-dimensional element): they carry no load, so a tiny grounded stiffness leaves
        // them at zero. Only DOFs whose own stiffness is negligible get it, so that a soft
        // structure (a petal's tip: ~1 N/m beside a 1e7 N/m latch) is not stiffened;
        // [`QuasiStatic::refactor`] regularises every DOF if that is not enough.
        let regularisation = REGULARISATION * kmax;
        for i in 0..ndof {
            if k.diagonal(i) + PENALTY * kp.diagonal(i) < 1e-3 * kmax * REGULARISATION.sqrt() {
                k.add_diagonal(i, regularisation);
            }
        }
        let channels = assembly.inputs();
        let mut qs = Self {
            taut: vec![true; cables.len()],
            cables,
            assembly,
            k_now: zeros(),
            chol: None,
            k_base: k,
            k_penalty: kp,
            thermal,
            channels,
            pretension,
            joints,
            penalty: PENALTY * kmax,
            c_base,
            regularisation,
            influence: Influence::empty(),
            influences: Vec::new(),
            cable_check: None,
            seat_rows,
            seats,
        };
        qs.refactor()?;
        Ok(qs)
    }

    /// The cable of taut-set entry `c`.
    fn cable(&self, c: usize) -> &MemberRow {
        &self.assembly.members()[self.cables[c]]
    }

    /// Stiffness (N/m, with the penalty anchors) and viscous damping (N s/m) matrices of
    /// the current taut set, and the lumped mass of each DOF (kg): the linear dynamics of
    /// the stuck structure about its quasi-static state.
    pub(crate) fn dynamics(&self) -> (QsMatrix, QsMatrix, &[f64]) {
        let mut c = self.c_base.clone();
        for (i, &t) in self.taut.iter().enumerate() {
            if t {
                let cr = self.cable(i);
                c.add_axial(cr.a, cr.b, cr.axis, cr.damping);
            }
        }
        (
            self.stiffness_with(PENALTY_DYNAMICS),
            c,
            self.assembly.mass(),
        )
    }

    /// Stiffness of the current taut set (N/m, with the penalty anchors).
    fn stiffness(&self) -> QsMatrix {
        self.stiffness_with(PENALTY)
    }

    /// Stiffness of the current taut set with the penalty springs at `penalty` (relative
    /// to the stiffest member).
    fn stiffness_with(&self, penalty: f64) -> QsMatrix {
        let mut k = self.k_base.plus_scaled(penalty, &self.k_penalty);
        for (i, &t) in self.taut.iter().enumerate() {
            if t {
                let cr = self.cable(i);
                k.add_axial(cr.a, cr.b, cr.axis, cr.stiffness);
            }
        }
        k
    }

    /// Whether the model's matrices are skylines (a large model) rather than dense.
    pub fn is_sparse(&self) -> bool {
        self.k_base.is_skyline()
    }

    /// Entries stored per matrix (the skyline's envelope, or `ndof^2`).
    pub fn stored_entries(&self) -> usize {
        self.k_base.stored()
    }

    /// Which cables are taut in the current set (structure order of the cables).
    pub fn taut_set(&self) -> &[bool] {
        &self.taut
    }

    /// Number of DOFs (three per free node).
    pub fn ndof(&self) -> usize {
        self.assembly.ndof()
    }

    /// The DOF vector of per-node vectors (fixed nodes dropped).
    pub(crate) fn dof_vector(&self, nodes: &[[f64; 3]]) -> DVector<f64> {
        self.assembly.dof_vector(nodes)
    }

    /// Number of friction joints.
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// The functional `g` of joint `j`'s holding force in the linear dynamics
    /// (`g . phi` is [`QuasiStatic::shape_forces`]' entry `j`).
    pub(crate) fn shape_functional(&self, j: usize) -> DVector<f64> {
        let mut g = DVector::zeros(self.ndof());
        let jd = &self.joints[j];
        for (d, sign) in [(jd.dofs.pin, 1.0), (jd.dofs.slider, -1.0)] {
            if let Some(d) = d {
                for p in 0..3 {
                    g[d + p] += sign * jd.stiffness_dynamics * jd.dofs.axis[p];
                }
            }
        }
        g
    }

    /// Holding force of each joint (N) per unit of the displacement shape `phi` (a mode
    /// shape: the joints' anchors do not move).
    pub(crate) fn shape_forces(&self, phi: &DVector<f64>, out: &mut Vec<f64>) {
        out.clear();
        out.extend(
            self.joints
                .iter()
                .map(|j| j.stiffness_dynamics * j.dofs.relative(phi)),
        );
    }

    /// Invert the stiffness of the current taut set (regularising every DOF if it is
    /// singular as it stands: a mechanism of several DOFs).
    fn refactor(&mut self) -> Result<(), DriverError> {
        let mut k = self.stiffness();
        let ndof = self.ndof();
        if ndof == 0 {
            self.k_now = k;
            self.chol = None;
            self.update_influence();
            return Ok(());
        }
        let chol = match k.cholesky() {
            Some(c) => Some(c),
            None => {
                for i in 0..ndof {
                    k.add_diagonal(i, self.regularisation);
                }
                k.cholesky()
            }
        };
        self.chol = Some(chol.ok_or_else(|| DriverError::Input {
            message: "the quasi-static stiffness is singular (a mechanism: a node held by no member, support or suspension in some direction, e.g. after cables went slack); use --integrator fixed".into(),
        })?);
        self.k_now = k;
        self.update_influence();
        Ok(())
    }

    /// Make the current taut set's influence coefficients current (from the cache, or
    /// computed).
    fn update_influence(&mut self) {
        self.cable_check = None;
        let inf = match self.influences.iter().find(|i| i.taut == self.taut) {
            Some(i) => i.clone(),
            None => {
                if self.influences.len() >= INFLUENCE_CACHE {
                    self.influences.remove(0);
                }
                let inf = Influence::new(self);
                self.influences.push(inf.clone());
                inf
            }
        };
        self.influence = inf;
    }

    /// Holding force of each joint (N, the friction sign convention) at channel
    /// temperature changes `delta_t` with slips `slips`, from the influence coefficients
    /// of the current taut set (the forces of [`QuasiStatic::solve`]'s state to
    /// round-off).
    pub fn holding_forces(&self, delta_t: &[f64], slips: &[f64], out: &mut Vec<f64>) {
        let s = self.slips_past_initial(slips);
        self.influence.joint_forces(delta_t, &s, out);
    }

    fn slips_past_initial(&self, slips: &[f64]) -> Vec<f64> {
        let mut s: Vec<f64> = self
            .joints
            .iter()
            .zip(slips)
            .map(|(j, s)| s - j.dofs.initial_slip)
            .collect();
        if !self.seat_rows.is_empty() {
            let nj = self.joints.len();
            s.extend((0..self.seat_rows.len()).map(|r| slips.get(nj + r).copied().unwrap_or(0.0)));
        }
        s
    }

    /// Number of slip entries: the axial joints', then the seats' anchor angles (a pin's
    /// one, a ball's three).
    pub fn slip_count(&self) -> usize {
        self.joints.len() + self.seat_rows.len()
    }

    /// Find the set of taut cables consistent with `delta_t` and `slips` (active-set
    /// iteration: a taut cable in compression goes slack, a slack one stretched beyond its
    /// rest length becomes taut). Returns whether the set changed. The tensions come from
    /// a solve of the structure, and only where a cable's tension may have come within
    /// its tolerance of flipping since the last check (the influence bounds).
    pub fn settle_cables(&mut self, delta_t: &[f64], slips: &[f64]) -> Result<bool, DriverError> {
        let mut changed = false;
        if self.cables.is_empty() {
            return Ok(false);
        }
        let s = self.slips_past_initial(slips);
        if self.cables_clear(delta_t, &s) {
            return Ok(false);
        }
        for _ in 0..4 * self.cables.len() {
            let violations = self.cable_violations(delta_t, slips);
            // Flip the worst violation first; a small tolerance keeps a cable at zero
            // tension from chattering between the two sets.
            let mut flip: Option<(usize, f64)> = None;
            for (c, &v) in violations.iter().enumerate() {
                if v > Self::cable_tolerance(self.cable(c)) && flip.is_none_or(|(_, w)| v > w) {
                    flip = Some((c, v));
                }
            }
            let Some((c, _)) = flip else {
                self.ensure_cable_bounds();
                self.cable_check = Some(CableCheck {
                    delta_t: delta_t.to_vec(),
                    s,
                    violations,
                });
                return Ok(changed);
            };
            self.taut[c] = !self.taut[c];
            self.refactor()?;
            changed = true;
        }
        // No consistent set within the iteration budget (near a mechanism: slack
        // diagonals leave shear modes held only by the regularisation): keep the last set;
        // the dynamic windows resolve slack exactly.
        Ok(changed)
    }

    /// Each cable's violation of its state in the current taut set at `delta_t` and
    /// `slips` (N, from a solve of the structure): the compression of a taut cable, the
    /// stretch a slack one would carry if it were taut. A consistent set has every
    /// violation below `1e-3` of the cable's pretension (plus 1e-9 N).
    pub fn cable_violations(&self, delta_t: &[f64], slips: &[f64]) -> Vec<f64> {
        let u = self.solve(delta_t, slips);
        (0..self.cables.len())
            .map(|c| {
                let cable = self.cable(c);
                // Tension of the cable in state `u` if it were taut (N).
                let n = cable.force(&u, delta_t[cable.channel]);
                if self.taut[c] {
                    -n
                } else {
                    n
                }
            })
            .collect()
    }

    /// Give the current taut set's influence coefficients their cable bounds (and the
    /// cached copy of the set).
    fn ensure_cable_bounds(&mut self) {
        if self.influence.has_cable_bounds() {
            return;
        }
        let mut inf = std::mem::replace(&mut self.influence, Influence::empty());
        inf.add_cable_bounds(self);
        if let Some(cached) = self.influences.iter_mut().find(|i| i.taut == inf.taut) {
            *cached = inf.clone();
        }
        self.influence = inf;
    }

    /// The tension a cable may be off zero before its taut state flips (N).
    fn cable_tolerance(cable: &MemberRow) -> f64 {
        1e-3 * cable.pretension.abs() + 1e-9
    }

    /// Whether no cable can have reached its flip since the last check (same taut set):
    /// each cable's violation then plus the bound of its change is within its tolerance.
    fn cables_clear(&self, delta_t: &[f64], s: &[f64]) -> bool {
        let Some(check) = &self.cable_check else {
            return false;
        };
        let max_dt = delta_t
            .iter()
            .zip(&check.delta_t)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let ds: Vec<f64> = s.iter().zip(&check.s).map(|(a, b)| a - b).collect();
        check.violations.iter().enumerate().all(|(c, v)| {
            let bound = self.influence.cable_change_bound(c, max_dt, &ds);
            v + bound <= Self::cable_tolerance(self.cable(c))
        })
    }

    /// Displacements (one vector per DOF) for channel temperature changes `delta_t` and
    /// joint slips `slips` (the stuck anchors' `dx`).
    pub fn solve(&self, delta_t: &[f64], slips: &[f64]) -> DVector<f64> {
        let f = self.thermal_load(delta_t) + &self.pretension;
        let s = self.slips_past_initial(slips);
        self.refined_solve(self.add_loads(f, delta_t, &s, -1.0))
    }

    /// The members' thermal load (all cables taut) at channel temperature changes
    /// `delta_t`: each pushes its ends apart by `k alpha_l dT`.
    fn thermal_load(&self, delta_t: &[f64]) -> DVector<f64> {
        match &self.thermal {
            Some(t) => t * DVector::from_column_slice(delta_t),
            None => {
                let mut f = DVector::zeros(self.ndof());
                for m in self.assembly.members() {
                    let n = m.stiffness * m.thermal_elongation * delta_t[m.channel];
                    add_axial_load(f.as_mut_slice(), m.a, m.b, m.axis, n);
                }
                for c in self.assembly.couplings() {
                    let Some(k) = c.stiffness else { continue };
                    let r = c.rest_at(delta_t);
                    for &(d, g) in &c.terms {
                        f[d] += k * r * g;
                    }
                }
                f
            }
        }
    }

    /// `f` plus the loads of the slack cables at `delta_t` (their pretension weighted by
    /// `pretension`: -1 for the state, 0 for a change of state) and of the anchors at
    /// slips past the initial ones `s`.
    fn add_loads(
        &self,
        mut f: DVector<f64>,
        delta_t: &[f64],
        s: &[f64],
        pretension: f64,
    ) -> DVector<f64> {
        // Slack cables carry nothing: remove their thermal and pretension loads (the pull
        // of `k alpha_l dT - P0`).
        for (c, &taut) in self.taut.iter().enumerate() {
            if taut {
                continue;
            }
            let cr = self.cable(c);
            let n0 = cr.stiffness * cr.thermal_elongation * delta_t[cr.channel]
                + pretension * cr.pretension;
            add_axial_load(f.as_mut_slice(), cr.b, cr.a, cr.axis, n0);
        }
        // A stuck anchor at slip `d` pulls pin and slider apart along the slip axis.
        for (j, &d) in self.joints.iter().zip(s) {
            let (pin, slider) = (j.dofs.pin, j.dofs.slider);
            add_axial_load(f.as_mut_slice(), slider, pin, j.dofs.axis, j.stiffness * d);
        }
        // A seat's anchor at angle `a` turns the pin against the slider.
        let nj = self.joints.len();
        for (r, row) in self.seat_rows.iter().enumerate() {
            let a = s[nj + r];
            for &(d, g) in &self.assembly.couplings()[row.coupling].terms {
                f[d] += row.stiffness * a * g;
            }
        }
        f
    }

    /// `K^-1 f`: a Cholesky solve and one step of iterative refinement. The penalty
    /// anchors make the stiffness ill-conditioned (1e11 N/m beside 24 N/m suspensions),
    /// and a joint's holding force is the small difference `k (rel - slip)` of large
    /// terms. An explicit inverse left round-off noise of ~2e-4 Fs in it once a joint had
    /// slipped.
    fn refined_solve(&self, f: DVector<f64>) -> DVector<f64> {
        let Some(chol) = &self.chol else {
            return DVector::zeros(self.ndof());
        };
        let mut u = chol.solve(&f);
        let r = &f - self.k_now.mul(&u);
        u += chol.solve(&r);
        u
    }

    /// The quasi-static velocity (per DOF, anchors projected) of a change of the channel
    /// temperatures by `d_delta_t` and of the slips by `d_slips` over `h` seconds: one
    /// solve of the load's change. (The difference of two states' solves instead carried
    /// their round-off: in the soft directions of an ill-conditioned structure it is
    /// `cond(K) eps |u|`, on the petal up to 8e-6 m, which over a 1e-4 s step placed the
    /// scene at 0.08 m/s and slipped its latch 5 % too far.)
    pub fn placement_rate(&self, d_delta_t: &[f64], d_slips: &[f64], h: f64) -> DVector<f64> {
        let f = self.thermal_load(d_delta_t);
        let mut v = self.refined_solve(self.add_loads(f, d_delta_t, d_slips, 0.0)) / h;
        let rates: Vec<f64> = d_slips.iter().map(|d| d / h).collect();
        self.project_offsets(&mut v, &rates);
        v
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
    /// anchor (slip axis) and zero across it (locked lateral directions), and zero the
    /// restrained DOFs: the penalty springs leave residuals of `F / k_penalty` that a rigid
    /// rapier anchor would correct in one substep with a large impulse.
    pub fn project(&self, u: &mut DVector<f64>, slips: &[f64]) {
        let s = self.slips_past_initial(slips);
        self.project_offsets(u, &s);
    }

    /// [`QuasiStatic::project`] with the anchors' offsets past the initial slips `s`.
    fn project_offsets(&self, u: &mut DVector<f64>, s: &[f64]) {
        for &d in self.assembly.restrained() {
            u[d] = 0.0;
        }
        for (j, &d) in self.joints.iter().zip(s) {
            if j.stiffness < self.penalty {
                continue; // a physical tangential spring: its deflection is real
            }
            let Some(sd) = j.dofs.slider else { continue };
            let axis = j.dofs.axis;
            let p = block(u, j.dofs.pin);
            // Slider displacement that makes (u_p - u_s) = d s exactly.
            let s_now = [u[sd], u[sd + 1], u[sd + 2]];
            let rel = [p[0] - s_now[0], p[1] - s_now[1], p[2] - s_now[2]];
            let along = dot(rel, axis);
            let target = if j.dofs.lateral.is_some() {
                [p[0] - d * axis[0], p[1] - d * axis[1], p[2] - d * axis[2]]
            } else {
                let c = along - d;
                [
                    s_now[0] + c * axis[0],
                    s_now[1] + c * axis[1],
                    s_now[2] + c * axis[2],
                ]
            };
            for q in 0..3 {
                u[sd + q] = target[q];
            }
        }
    }

    /// Interface (holding) forces of the joints (N, the friction sign convention) in the
    /// state `u` with slips `slips`.
    pub fn joint_forces(&self, u: &DVector<f64>, slips: &[f64], out: &mut Vec<f64>) {
        out.clear();
        for (j, &slip) in self.joints.iter().zip(slips) {
            out.push(j.stiffness * (j.dofs.relative(u) - (slip - j.dofs.initial_slip)));
        }
    }

    /// Per-node displacement vectors (fixed nodes zero).
    pub fn node_displacements(&self, u: &DVector<f64>) -> Vec<[f64; 3]> {
        self.assembly.node_vectors(u)
    }

    /// The small rotation vector (rad, world axes) of node `node`'s rotating body (its
    /// rotor, or its own body) in the displacements `u`; `None` where the node does not
    /// rotate.
    pub fn node_rotation(&self, u: &DVector<f64>, node: usize) -> Option<[f64; 3]> {
        let d = self.assembly.rotating()?.rotating_block(node)?;
        Some([u[d + 3], u[d + 4], u[d + 5]])
    }

    /// Place `world` (built from the model this one was) at rest in the static state of
    /// inputs `x` (the channels, then each frame's two through-section differences) with
    /// slips `slips` (the axial joints', then the seats' anchor angles), at `time`: the
    /// bodies (rotating ones with their orientations), the chains' gradients, the
    /// joints' holding forces.
    pub fn place_static(
        &self,
        world: &mut CreakWorld,
        time: f64,
        x: &[f64],
        slips: &[f64],
    ) -> Result<(), DriverError> {
        let channels = world.model().channels();
        let frames = world.model().frames().len();
        for fi in 0..frames {
            let g = [x[channels + 2 * fi], x[channels + 2 * fi + 1]];
            world.set_frame_gradient(fi, g)?;
        }
        let (u, forces) = self.placement_and_forces(x, slips);
        let v = DVector::zeros(self.ndof());
        let now = self.node_displacements(&u);
        let rest = self.node_displacements(&v);
        if self.rotates() {
            let bodies = self.placed_bodies(&u, &v);
            world.place_rotating(time, &x[..channels], (&now, &rest), &bodies, &forces)?;
        } else {
            world.place_quasi_static(time, &x[..channels], &now, &rest, &forces)?;
        }
        Ok(())
    }

    /// Axial force (N, tension positive) of every model member in the displacements `u`
    /// at inputs `x` (cables as if taut), model order.
    pub fn member_forces(&self, u: &DVector<f64>, x: &[f64]) -> Vec<f64> {
        self.assembly
            .members()
            .iter()
            .map(|m| m.force(u, x[m.channel]))
            .collect()
    }

    /// Axial force (N, tension positive) of every frame member near its ends 0 and 1 (the
    /// axial spring of the chain joint nearest each end) in the displacements `u` at
    /// inputs `x`, frame order.
    pub fn frame_axial_forces(&self, u: &DVector<f64>, x: &[f64]) -> Vec<[f64; 2]> {
        use crate::scene::linear::CouplingKind;
        let cs = self.assembly.couplings();
        let mut out: Vec<[f64; 2]> = Vec::new();
        for c in cs {
            let CouplingKind::ChainAxis { frame, axis: 0, .. } = c.kind else {
                continue;
            };
            let Some(k) = c.stiffness else { continue };
            let f = k * (c.value(u.as_slice()) - c.rest_at(x));
            if out.len() <= frame {
                out.resize(frame + 1, [f64::NAN; 2]);
                out[frame][0] = f;
            }
            out[frame][1] = f;
        }
        out
    }

    /// Whether the model has rotating bodies (frame members or seats).
    pub fn rotates(&self) -> bool {
        self.assembly.rotating().is_some()
    }

    /// The rotating bodies' states in the displacements `u` and velocities `v` (empty for
    /// a truss).
    pub(crate) fn placed_bodies(&self, u: &DVector<f64>, v: &DVector<f64>) -> Vec<PlacedBody> {
        let Some(l) = self.assembly.rotating() else {
            return Vec::new();
        };
        l.bodies
            .iter()
            .map(|b| PlacedBody {
                key: b.key,
                origin: [b.origin.x, b.origin.y, b.origin.z],
                displacement: std::array::from_fn(|p| u[b.dof + p]),
                velocity: std::array::from_fn(|p| v[b.dof + p]),
            })
            .collect()
    }
}
