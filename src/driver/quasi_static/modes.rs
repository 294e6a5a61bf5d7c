//! The natural frequencies of the quasi-static model's linear dynamics with the rotating
//! bodies' 6x6 mass blocks (rotary inertia in world axes, the centre-of-mass offset of a
//! node body with merged half-segments): a check of the six-DOF model against closed forms,
//! `fe` and the scene.

use nalgebra::DMatrix;

use super::{QuasiStatic, PENALTY_DYNAMICS};
use crate::fe::dense_eigen::generalized_symmetric;

impl QuasiStatic {
    /// The mass matrix (kg; kg m and kg m^2 on rotations): the lumped point masses, and
    /// each rotating body's 6x6 block about its origin.
    pub(crate) fn mass_matrix(&self) -> DMatrix<f64> {
        let mut m =
            DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(self.assembly.mass()));
        if let Some(l) = self.assembly.rotating() {
            for b in &l.bodies {
                m.view_mut((b.dof, b.dof), (6, 6)).copy_from(&b.mass);
            }
        }
        m
    }

    /// The lowest `count` natural frequencies (Hz) of the stuck structure (the stiffness
    /// of the current taut set with the dynamics' penalty, the mass matrix), ascending;
    /// `None` if the mass matrix is singular (a massless DOF).
    pub fn lowest_frequencies(&self, count: usize) -> Option<Vec<f64>> {
        let k = self.stiffness_with(PENALTY_DYNAMICS).to_dense();
        let pairs = generalized_symmetric(&k, &self.mass_matrix()).ok()?;
        Some(
            pairs
                .into_iter()
                .take(count)
                .map(|(l, _)| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
                .collect(),
        )
    }
}
