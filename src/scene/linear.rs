//! A small linear (small-strain) truss model of a [`SceneModel`]: stiffness and mass
//! matrices, statics under a temperature change and natural frequencies. It is the
//! independent reference the rapier scene is checked against.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::model::{MemberKind, SceneModel, Support};
use super::SceneError;

/// The linearised truss: friction joints stuck (modelled as rigid along the slip axis
/// and, when laterally locked, across it, by a penalty stiffness), ground locks of
/// partially fixed nodes by the same penalty, cables taut.
#[derive(Clone, Debug)]
pub struct LinearTruss {
    /// Map from free-node DOF index to (node, direction).
    pub dofs: Vec<(usize, usize)>,
    /// Stiffness matrix (N/m).
    pub stiffness: DMatrix<f64>,
    /// Lumped mass matrix (kg), diagonal.
    pub mass: DVector<f64>,
    dof_of: Vec<Option<usize>>,
}

impl LinearTruss {
    /// Assemble from a model. `joint_stiffness` is the penalty stiffness of the stuck
    /// friction joints (N/m).
    pub fn new(model: &SceneModel, joint_stiffness: f64) -> Self {
        let mut dof_of = vec![None; model.nodes().len()];
        let mut dofs = Vec::new();
        for (i, n) in model.nodes().iter().enumerate() {
            if n.support == Support::Free {
                dof_of[i] = Some(dofs.len());
                for d in 0..3 {
                    dofs.push((i, d));
                }
            }
        }
        let nd = dofs.len();
        let mut k = DMatrix::zeros(nd, nd);
        let mut mass = DVector::zeros(nd);
        for (i, n) in model.nodes().iter().enumerate() {
            if let Some(d0) = dof_of[i] {
                for d in 0..3 {
                    mass[d0 + d] = n.mass;
                }
            }
        }
        let mut add_axial = |a: Option<usize>, b: Option<usize>, u: [f64; 3], kk: f64| {
            add_axial(&mut k, a, b, u, kk)
        };
        for (i, m) in model.members().iter().enumerate() {
            if let Some((_, u)) = model.member_geometry(i) {
                add_axial(dof_of[m.a.0], dof_of[m.b.0], u, m.stiffness);
            }
        }
        for s in model.suspensions() {
            for d in 0..3 {
                let mut u = [0.0; 3];
                u[d] = 1.0;
                add_axial(dof_of[s.node.0], None, u, s.stiffness);
            }
        }
        for r in model.restraints() {
            for d in 0..3 {
                if r.fixed[d] {
                    let mut u = [0.0; 3];
                    u[d] = 1.0;
                    add_axial(dof_of[r.node.0], None, u, joint_stiffness);
                }
            }
        }
        for j in model.joints() {
            let s = j.axis;
            let mut dirs = vec![s];
            if j.lateral == super::model::Lateral::Locked {
                let (t1, t2) = perpendiculars(s);
                dirs.push(t1);
                dirs.push(t2);
            }
            for u in dirs {
                add_axial(dof_of[j.slider.0], dof_of[j.pin.0], u, joint_stiffness);
            }
        }
        Self {
            dofs,
            stiffness: k,
            mass,
            dof_of,
        }
    }

    /// Thermal load vector for temperature changes `delta_t` (one per channel): each
    /// member contributes `k alpha_l dT` (plus pretension) pushing its ends apart.
    pub fn thermal_load(
        &self,
        model: &SceneModel,
        delta_t: &[f64],
    ) -> Result<DVector<f64>, SceneError> {
        if delta_t.len() < model.channels() {
            return Err(SceneError::TemperatureChannels {
                expected: model.channels(),
                got: delta_t.len(),
            });
        }
        let mut f = DVector::zeros(self.dofs.len());
        for (i, m) in model.members().iter().enumerate() {
            let (_, u) = match model.member_geometry(i) {
                Some(g) => g,
                None => continue,
            };
            let pre = match m.kind {
                MemberKind::Strut => 0.0,
                MemberKind::Cable { pretension } => pretension,
            };
            let n0 = m.stiffness * m.thermal_elongation * delta_t[m.channel] - pre;
            for p in 0..3 {
                if let Some(a) = self.dof_of[m.a.0] {
                    f[a + p] -= n0 * u[p];
                }
                if let Some(b) = self.dof_of[m.b.0] {
                    f[b + p] += n0 * u[p];
                }
            }
        }
        Ok(f)
    }

    /// Static displacements for temperature changes `delta_t`; `None` if the stiffness
    /// matrix is singular (a mechanism).
    pub fn solve_static(
        &self,
        model: &SceneModel,
        delta_t: &[f64],
    ) -> Result<Option<DVector<f64>>, SceneError> {
        let f = self.thermal_load(model, delta_t)?;
        Ok(self.stiffness.clone().lu().solve(&f))
    }

    /// Axial force of member `i` (tension positive) for displacements `u`.
    pub fn member_force(
        &self,
        model: &SceneModel,
        i: usize,
        u: &DVector<f64>,
        delta_t: &[f64],
    ) -> Option<f64> {
        let m = model.members().get(i)?;
        let (_, dir) = model.member_geometry(i)?;
        let disp = |node: usize| -> [f64; 3] {
            match self.dof_of[node] {
                Some(d) => [u[d], u[d + 1], u[d + 2]],
                None => [0.0; 3],
            }
        };
        let (ua, ub) = (disp(m.a.0), disp(m.b.0));
        let e: f64 = (0..3).map(|p| (ub[p] - ua[p]) * dir[p]).sum();
        let pre = match m.kind {
            MemberKind::Strut => 0.0,
            MemberKind::Cable { pretension } => pretension,
        };
        Some(
            m.stiffness
                * (e - m.thermal_elongation * delta_t.get(m.channel).copied().unwrap_or(0.0))
                + pre,
        )
    }

    /// Natural angular frequencies (rad/s), ascending; rigid-body and massless modes
    /// excluded (eigenvalues below `1e-9` of the largest).
    pub fn angular_frequencies(&self) -> Vec<f64> {
        let n = self.dofs.len();
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = self.stiffness[(i, j)] / (self.mass[i] * self.mass[j]).sqrt();
            }
        }
        let eig = SymmetricEigen::new(a);
        let mut w: Vec<f64> = eig.eigenvalues.iter().copied().collect();
        w.sort_by(|x, y| x.total_cmp(y));
        let top = w.last().copied().unwrap_or(0.0);
        w.into_iter()
            .filter(|&l| l > 1e-9 * top)
            .map(f64::sqrt)
            .collect()
    }

    /// Natural modes `(omega, phi)` ascending, `phi` mass-normalised (`phi^T M phi = 1`);
    /// the same exclusions as [`LinearTruss::angular_frequencies`].
    pub fn modes(&self) -> Vec<(f64, DVector<f64>)> {
        let n = self.dofs.len();
        let mut a = DMatrix::zeros(n, n);
        for i in 0..n {
            for j in 0..n {
                a[(i, j)] = self.stiffness[(i, j)] / (self.mass[i] * self.mass[j]).sqrt();
            }
        }
        let eig = SymmetricEigen::new(a);
        let top = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
        let mut modes: Vec<(f64, DVector<f64>)> = (0..n)
            .filter(|&k| eig.eigenvalues[k] > 1e-9 * top)
            .map(|k| {
                let v = eig.eigenvectors.column(k);
                let phi = DVector::from_iterator(n, (0..n).map(|i| v[i] / self.mass[i].sqrt()));
                (eig.eigenvalues[k].sqrt(), phi)
            })
            .collect();
        modes.sort_by(|x, y| x.0.total_cmp(&y.0));
        modes
    }

    /// Modal coordinate `q = phi^T M u` of displacements `u` for a mass-normalised `phi`.
    pub fn modal_coordinate(&self, phi: &DVector<f64>, u: &DVector<f64>) -> f64 {
        (0..self.dofs.len())
            .map(|i| phi[i] * self.mass[i] * u[i])
            .sum()
    }

    /// DOF index of (node, direction), if the node is free.
    pub fn dof(&self, node: usize, direction: usize) -> Option<usize> {
        self.dof_of
            .get(node)
            .copied()
            .flatten()
            .map(|d| d + direction)
    }
}

fn perpendiculars(s: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let a = if s[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let mut t1 = [
        s[1] * a[2] - s[2] * a[1],
        s[2] * a[0] - s[0] * a[2],
        s[0] * a[1] - s[1] * a[0],
    ];
    let l = (t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]).sqrt();
    for x in &mut t1 {
        *x /= l;
    }
    let t2 = [
        s[1] * t1[2] - s[2] * t1[1],
        s[2] * t1[0] - s[0] * t1[2],
        s[0] * t1[1] - s[1] * t1[0],
    ];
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
