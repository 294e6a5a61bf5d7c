//! The small-motion linearisation of a [`BeamChain`]: stiffness and mass in body
//! coordinates (centre-of-mass displacement and rotation vector, world axes, six per body)
//! and its natural modes. This is what both rapier forms integrate (up to the time
//! discretisation), so it separates the chain's discretisation error from the solver's.

use std::f64::consts::PI;

use nalgebra::{DMatrix, Matrix3, Matrix6, Vector3};

use super::layout::{AxisSpring, BeamChain, ChainJoint};
use crate::fe::dense_eigen::generalized_symmetric;
use crate::scene::SceneError;

/// A locked axis is a spring this many times the chain's stiffest spring of its kind
/// (linear or angular) in the linear model (and for the one locked angular axis of a
/// multibody joint, which rapier cannot lock alone).
pub const LOCK_FACTOR: f64 = 1e4;

/// What a chain mode mostly is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChainModeKind {
    /// Lateral translation and bending rotation.
    Bending,
    /// Translation along the member.
    Axial,
    /// Rotation about the member axis.
    Torsion,
}

/// One natural mode of the linearised chain.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainMode {
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// omega^2 ((rad/s)^2).
    pub eigenvalue: f64,
    /// Per body `[ux, uy, uz, rx, ry, rz]` (world axes), mass-normalised.
    pub shape: Vec<[f64; 6]>,
    /// The dominant kind (largest share of the modal mass).
    pub kind: ChainModeKind,
}

/// The linearised chain.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainLinear {
    /// Stiffness (6 per body).
    pub stiffness: DMatrix<f64>,
    /// Mass (6 per body, block diagonal).
    pub mass: DMatrix<f64>,
}

fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

impl BeamChain {
    /// Stiffness of the joint axes in the chain's local axes, locked axes as
    /// [`LOCK_FACTOR`] penalties.
    pub(crate) fn axis_stiffness(&self, axes: &[AxisSpring; 6]) -> [f64; 6] {
        let lock = [
            LOCK_FACTOR * self.largest_stiffness(false),
            LOCK_FACTOR * self.largest_stiffness(true),
        ];
        let mut k = [0.0; 6];
        for (i, a) in axes.iter().enumerate() {
            k[i] = match a {
                AxisSpring::Locked => lock[i / 3],
                AxisSpring::Free => 0.0,
                AxisSpring::Spring { stiffness, .. } => *stiffness,
            };
        }
        k
    }

    /// The linearisation of chain joint `j`: its stiffness `D` (6x6, world axes: the
    /// linear axes' block, then the angular axes') and, per body it joins, the signed map
    /// `B` from that body's six DOFs (translation of its origin, rotation vector; world
    /// axes) to the relative motion at the joint (`B_b q_b - B_a q_a`,
    /// `B = [I, -[r]x; 0, I]` with `r` the joint point less the body's origin, which
    /// `origin(body)` gives). The joint's energy is `sum_pq q_p^T B_p^T D B_q q_q / 2`.
    pub(crate) fn joint_linear(
        &self,
        j: &ChainJoint,
        origin: impl Fn(usize) -> Vector3<f64>,
    ) -> (Matrix6<f64>, Vec<(usize, Matrix6<f64>)>) {
        let r = self.rotation();
        let ks = self.axis_stiffness(&j.axes);
        let kl = r.transpose() * Matrix3::from_diagonal(&Vector3::new(ks[0], ks[1], ks[2])) * r;
        let ka = r.transpose() * Matrix3::from_diagonal(&Vector3::new(ks[3], ks[4], ks[5])) * r;
        let mut d = Matrix6::zeros();
        d.fixed_view_mut::<3, 3>(0, 0).copy_from(&kl);
        d.fixed_view_mut::<3, 3>(3, 3).copy_from(&ka);
        let x = self.point(j.position);
        let ends = [(j.a, -1.0), (j.b, 1.0)]
            .into_iter()
            .filter_map(|(body, sign)| {
                body.map(|bi| {
                    let rc = x - origin(bi);
                    let mut bm = Matrix6::identity();
                    bm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(&rc)));
                    (bi, bm * sign)
                })
            })
            .collect();
        (d, ends)
    }

    /// The linearised stiffness and mass.
    pub fn linear(&self) -> ChainLinear {
        let nb = self.bodies().len();
        let mut k = DMatrix::zeros(6 * nb, 6 * nb);
        let mut m = DMatrix::zeros(6 * nb, 6 * nb);
        let r = self.rotation();
        for (i, b) in self.bodies().iter().enumerate() {
            let inertia = r.transpose() * Matrix3::from_diagonal(&Vector3::from(b.inertia)) * r;
            for a in 0..3 {
                m[(6 * i + a, 6 * i + a)] = b.mass;
            }
            m.view_mut((6 * i + 3, 6 * i + 3), (3, 3))
                .copy_from(&inertia);
        }
        for j in self.joints() {
            let (d, ends) = self.joint_linear(j, |bi| self.point(self.bodies()[bi].center));
            for (p, bp) in &ends {
                for (q, bq) in &ends {
                    let kpq = bp.transpose() * d * bq;
                    let mut blk = k.view_mut((6 * p, 6 * q), (6, 6));
                    blk += kpq;
                }
            }
        }
        ChainLinear {
            stiffness: k,
            mass: m,
        }
    }

    /// The lowest `count` modes of the linearised chain.
    pub fn linear_modes(&self, count: usize) -> Result<Vec<ChainMode>, SceneError> {
        let lin = self.linear();
        let pairs = generalized_symmetric(&lin.stiffness, &lin.mass).map_err(|e| {
            SceneError::BadTopology {
                element: "beam_chain".into(),
                message: format!("linear modes: {e}"),
            }
        })?;
        let r = self.rotation();
        Ok(pairs
            .into_iter()
            .take(count)
            .map(|(lambda, x)| {
                let shape: Vec<[f64; 6]> = (0..self.bodies().len())
                    .map(|i| std::array::from_fn(|a| x[6 * i + a]))
                    .collect();
                let mut share = [0.0; 3]; // axial, bending, torsion
                for (i, s) in shape.iter().enumerate() {
                    let b = &self.bodies()[i];
                    let u = r * Vector3::new(s[0], s[1], s[2]);
                    let w = r * Vector3::new(s[3], s[4], s[5]);
                    share[0] += b.mass * u.x * u.x;
                    share[1] += b.mass * (u.y * u.y + u.z * u.z)
                        + b.inertia[1] * w.y * w.y
                        + b.inertia[2] * w.z * w.z;
                    share[2] += b.inertia[0] * w.x * w.x;
                }
                let kind = if share[1] >= share[0] && share[1] >= share[2] {
                    ChainModeKind::Bending
                } else if share[0] >= share[2] {
                    ChainModeKind::Axial
                } else {
                    ChainModeKind::Torsion
                };
                ChainMode {
                    frequency_hz: lambda.max(0.0).sqrt() / (2.0 * PI),
                    eigenvalue: lambda,
                    shape,
                    kind,
                }
            })
            .collect())
    }
}
