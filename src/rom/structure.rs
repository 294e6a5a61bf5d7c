//! Linear structures a creak element can be attached to: a single mass, a general MDOF
//! structure given by its matrices, or its (truncated) modes.

use nalgebra::{DMatrix, DVector};

use super::error::{non_negative, positive, RomError};

/// A linear structure `Ms q'' + Cs q' + Ks q = f` whose displacement at the joint is
/// `attach . q`. The coordinates are physical displacements (matrices) or modal
/// amplitudes (modes); the two are interchangeable for the creak models.
#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    /// Mass matrix (symmetric positive definite).
    pub mass: DMatrix<f64>,
    /// Damping matrix.
    pub damping: DMatrix<f64>,
    /// Stiffness matrix (may be singular: the coupling spring restrains it).
    pub stiffness: DMatrix<f64>,
    /// Displacement of the attachment point as a row over the coordinates.
    pub attach: DVector<f64>,
    /// `true` when the coordinates are modal amplitudes.
    pub modal: bool,
}

/// The spring (and damper) joining the pin to the structure's attachment point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Coupling {
    /// Coupling stiffness `K` (N/m).
    pub stiffness: f64,
    /// Coupling damping `C` (N s/m), acting on `x3' - x1'`.
    pub damping: f64,
}

impl Coupling {
    /// A coupling spring `K > 0` with damper `C >= 0`.
    pub fn new(stiffness: f64, damping: f64) -> Result<Self, RomError> {
        Ok(Self {
            stiffness: positive("K (coupling stiffness)", stiffness)?,
            damping: non_negative("C (coupling damping)", damping)?,
        })
    }
}

fn shape(name: &'static str, m: &DMatrix<f64>, r: usize, c: usize) -> Result<(), RomError> {
    if m.nrows() != r || m.ncols() != c {
        return Err(RomError::Shape {
            name,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: r,
            expected_cols: c,
        });
    }
    if m.iter().any(|x| !x.is_finite()) {
        return Err(RomError::Invalid {
            message: format!("matrix `{name}` has non-finite entries"),
        });
    }
    Ok(())
}

fn dof_check(attach_dof: usize, n: usize) -> Result<(), RomError> {
    if attach_dof >= n {
        return Err(RomError::OutOfRange {
            parameter: "attach_dof".into(),
            value: attach_dof as f64,
            range: "[0, number of DOFs)",
        });
    }
    Ok(())
}

impl Structure {
    /// A single mass `M` with a spring `Ks >= 0` and damper `Cs >= 0` to ground. The
    /// spec's SDOF attached structure is `Structure::sdof(M, 0, 0)` joined to the pin by
    /// a [`Coupling`] `(K, C)`.
    pub fn sdof(mass: f64, stiffness: f64, damping: f64) -> Result<Self, RomError> {
        let m = positive("M (structure mass)", mass)?;
        let k = non_negative("Ks (structure stiffness to ground)", stiffness)?;
        let c = non_negative("Cs (structure damping to ground)", damping)?;
        Ok(Self {
            mass: DMatrix::from_element(1, 1, m),
            damping: DMatrix::from_element(1, 1, c),
            stiffness: DMatrix::from_element(1, 1, k),
            attach: DVector::from_element(1, 1.0),
            modal: false,
        })
    }

    /// A general structure from its matrices, attached at DOF `attach_dof`.
    pub fn from_matrices(
        mass: DMatrix<f64>,
        damping: DMatrix<f64>,
        stiffness: DMatrix<f64>,
        attach_dof: usize,
    ) -> Result<Self, RomError> {
        let n = mass.nrows();
        shape("M", &mass, n, n)?;
        shape("C", &damping, n, n)?;
        shape("K", &stiffness, n, n)?;
        dof_check(attach_dof, n)?;
        if mass.clone().cholesky().is_none() {
            return Err(RomError::Invalid {
                message: "structure mass matrix is not symmetric positive definite".into(),
            });
        }
        let mut attach = DVector::zeros(n);
        attach[attach_dof] = 1.0;
        Ok(Self {
            mass,
            damping,
            stiffness,
            attach,
            modal: false,
        })
    }

    /// A structure from mass-normalised modes: natural frequencies `omega_j` (rad/s),
    /// shapes (`n_dof x n_modes`, `phi^T M phi = I`), modal damping ratios, attached at
    /// physical DOF `attach_dof`. Modal superposition: the coordinates are the modal
    /// amplitudes, `M = I, K = diag(omega^2), C = diag(2 zeta omega)`.
    pub fn from_modes(
        omega: &[f64],
        shapes: &DMatrix<f64>,
        zeta: &[f64],
        attach_dof: usize,
    ) -> Result<Self, RomError> {
        let nm = omega.len();
        if nm == 0 || zeta.len() != nm || shapes.ncols() != nm {
            return Err(RomError::Invalid {
                message: format!(
                    "modes: {} frequencies, {} damping ratios and {} shape columns must agree (and be > 0)",
                    nm,
                    zeta.len(),
                    shapes.ncols()
                ),
            });
        }
        shape("shapes", shapes, shapes.nrows(), nm)?;
        dof_check(attach_dof, shapes.nrows())?;
        for (j, (&w, &z)) in omega.iter().zip(zeta).enumerate() {
            non_negative(&format!("omega[{j}]"), w)?;
            non_negative(&format!("zeta[{j}]"), z)?;
        }
        Ok(Self {
            mass: DMatrix::identity(nm, nm),
            damping: DMatrix::from_diagonal(&DVector::from_iterator(
                nm,
                omega.iter().zip(zeta).map(|(w, z)| 2.0 * z * w),
            )),
            stiffness: DMatrix::from_diagonal(&DVector::from_iterator(
                nm,
                omega.iter().map(|w| w * w),
            )),
            attach: shapes.row(attach_dof).transpose(),
            modal: true,
        })
    }

    /// The modal model of a structure given by matrices: mass-normalised modes of
    /// `(K, M)`, the lowest `n_modes` kept, modal damping ratios from the diagonal of
    /// `phi^T C phi` (exact for proportional damping; off-diagonal terms are dropped).
    pub fn modal_from_matrices(
        mass: &DMatrix<f64>,
        damping: &DMatrix<f64>,
        stiffness: &DMatrix<f64>,
        attach_dof: usize,
        n_modes: usize,
    ) -> Result<Self, RomError> {
        let (omega, shapes) = normal_modes(mass, stiffness)?;
        let keep = n_modes.clamp(1, omega.len());
        let shapes = shapes.columns(0, keep).into_owned();
        let cm = shapes.transpose() * damping * &shapes;
        let zeta: Vec<f64> = (0..keep)
            .map(|j| {
                if omega[j] > 0.0 {
                    cm[(j, j)] / (2.0 * omega[j])
                } else {
                    0.0
                }
            })
            .collect();
        let mut s = Self::from_modes(&omega[..keep], &shapes, &zeta, attach_dof)?;
        // A zero-frequency mode with damping keeps its (absolute) damping coefficient.
        for j in 0..keep {
            if omega[j] == 0.0 {
                s.damping[(j, j)] = cm[(j, j)].max(0.0);
            }
        }
        Ok(s)
    }

    /// Number of coordinates.
    pub fn dofs(&self) -> usize {
        self.mass.nrows()
    }
}

/// Mass-normalised normal modes of `(K, M)`, ascending frequency (rad/s).
pub fn normal_modes(
    mass: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<(Vec<f64>, DMatrix<f64>), RomError> {
    let n = mass.nrows();
    shape("M", mass, n, n)?;
    shape("K", stiffness, n, n)?;
    let chol = mass.clone().cholesky().ok_or_else(|| RomError::Invalid {
        message: "structure mass matrix is not symmetric positive definite".into(),
    })?;
    let l = chol.l();
    let linv = l.clone().try_inverse().ok_or_else(|| RomError::Invalid {
        message: "structure mass matrix is singular".into(),
    })?;
    let a = &linv * stiffness * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = a.symmetric_eigen();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| {
        eig.eigenvalues[i]
            .partial_cmp(&eig.eigenvalues[j])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let scale = eig.eigenvalues.amax().max(f64::MIN_POSITIVE);
    let mut omega = Vec::with_capacity(n);
    let mut cols = Vec::with_capacity(n);
    for &i in &order {
        let lam = eig.eigenvalues[i];
        if lam < -1e-9 * scale {
            return Err(RomError::Invalid {
                message: format!(
                    "structure stiffness is not positive semi-definite (eigenvalue {lam})"
                ),
            });
        }
        omega.push(if lam <= 1e-12 * scale {
            0.0
        } else {
            lam.sqrt()
        });
        cols.push(linv.transpose() * eig.eigenvectors.column(i));
    }
    Ok((omega, DMatrix::from_columns(&cols)))
}
