//! A small linear (small-strain) truss model of a [`SceneModel`]: stiffness and mass
//! matrices, statics under a temperature change and natural frequencies. It is the
//! independent reference the rapier scene is checked against; its assembly
//! ([`LinearAssembly`]) is the one the multi-rate driver's quasi-static model uses.

mod assembly;
mod rotations;

use nalgebra::{DMatrix, DVector};

pub(crate) use assembly::{
    add_axial, add_axial_load, add_coupling, block, dot, mass_scaled_eigen, JointDofs,
    LinearAssembly, MemberRow, Spring, SpringKind,
};
pub(crate) use rotations::{BodyKey, Coupling, CouplingKind};

use super::{SceneError, SceneModel};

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
    assembly: LinearAssembly,
}

impl LinearTruss {
    /// Assemble from a model. `joint_stiffness` is the penalty stiffness of the stuck
    /// friction joints and of the restraints (N/m).
    pub fn new(model: &SceneModel, joint_stiffness: f64) -> Self {
        let assembly = LinearAssembly::new(model);
        let mut dofs = Vec::with_capacity(assembly.ndof());
        for (i, d) in assembly.dof_of().iter().enumerate() {
            if d.is_some() {
                dofs.extend((0..3).map(|c| (i, c)));
            }
        }
        let nd = assembly.ndof();
        let mut stiffness = DMatrix::zeros(nd, nd);
        assembly.add_springs(&mut stiffness, |s| match s.kind {
            SpringKind::Strut { .. } | SpringKind::Cable { .. } | SpringKind::Suspension => {
                s.stiffness
            }
            SpringKind::Restraint | SpringKind::SlipAxis { .. } | SpringKind::Lateral { .. } => {
                Some(joint_stiffness)
            }
        });
        let mass = DVector::from_column_slice(assembly.mass());
        Self {
            dofs,
            stiffness,
            mass,
            assembly,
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
        for m in self.assembly.members() {
            let n0 = m.stiffness * m.thermal_elongation * delta_t[m.channel] - m.pretension;
            add_axial_load(f.as_mut_slice(), m.a, m.b, m.axis, n0);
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
        model.members().get(i)?;
        let m = self.assembly.members().get(i)?;
        Some(m.force(u, delta_t.get(m.channel).copied().unwrap_or(0.0)))
    }

    /// Natural angular frequencies (rad/s), ascending; rigid-body and massless modes
    /// excluded (eigenvalues below `1e-9` of the largest).
    pub fn angular_frequencies(&self) -> Vec<f64> {
        self.modes().into_iter().map(|(w, _)| w).collect()
    }

    /// Natural modes `(omega, phi)` ascending, `phi` mass-normalised (`phi^T M phi = 1`);
    /// the same exclusions as [`LinearTruss::angular_frequencies`].
    pub fn modes(&self) -> Vec<(f64, DVector<f64>)> {
        let n = self.dofs.len();
        let (eig, sq) = mass_scaled_eigen(&self.stiffness, self.assembly.mass());
        let top = eig.eigenvalues.iter().copied().fold(0.0, f64::max);
        let mut modes: Vec<(f64, DVector<f64>)> = (0..n)
            .filter(|&k| eig.eigenvalues[k] > 1e-9 * top)
            .map(|k| {
                let v = eig.eigenvectors.column(k);
                let phi = DVector::from_iterator(n, (0..n).map(|i| v[i] / sq[i]));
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
        self.assembly
            .dof_of()
            .get(node)
            .copied()
            .flatten()
            .map(|d| d + direction)
    }
}
