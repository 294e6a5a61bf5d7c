//! Natural modes: dense symmetric eigen for small models, shift-invert Lanczos for large.

use nalgebra::{DMatrix, DVector, Vector3};

use super::model::{ElementMask, MassModel, Model, SINGULAR_PIVOT};
use super::skyline::SkylineMatrix;
use super::{describe_mechanism, FeError};
use crate::structure::{Boundary, MemberId, Structure};

/// Options of a modal analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeOptions {
    /// Number of modes (lowest first).
    pub count: usize,
    /// Mass distribution along members.
    pub mass_model: MassModel,
    /// Members removed from the structure (e.g. a slipping path).
    pub removed_members: Vec<MemberId>,
    /// Use the dense solver up to this many equations (else Lanczos).
    pub dense_limit: usize,
}

impl Default for ModeOptions {
    fn default() -> Self {
        Self {
            count: 10,
            mass_model: MassModel::Consistent,
            removed_members: Vec::new(),
            dense_limit: 600,
        }
    }
}

/// One natural mode.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Natural frequency, Hz (0 for rigid-body modes, computed as sqrt(max(lambda, 0))).
    pub frequency_hz: f64,
    /// Eigenvalue omega^2, (rad/s)^2.
    pub eigenvalue: f64,
    /// Mode shape: displacement of every node, scaled so the largest nodal displacement
    /// has magnitude 1.
    pub shape: Vec<Vector3<f64>>,
    /// Displacement of the interior stations of the frame members with the same scaling
    /// (member by member, end a to end b; empty without frame members). The largest
    /// displacement over nodes and stations is 1.
    pub interior: Vec<Vector3<f64>>,
    /// Modal mass phi^T M phi with that scaling, kg. A frame model's mode without
    /// translation (pure torsion: translations at round-off, below 1e-12 of the modal
    /// mass) has a zero `shape` and `interior` and keeps the mass-normalised vector:
    /// modal mass 1.
    pub modal_mass: f64,
    /// Effective masses along x, y, z, kg: (phi^T M r)^2 / (phi^T M phi).
    pub effective_mass: [f64; 3],
    /// The shape in equation space (mass-normalised), for reductions.
    pub(crate) q: Vec<f64>,
}

/// The result of a modal analysis.
#[derive(Clone, Debug, PartialEq)]
pub struct Modes {
    /// Modes, lowest frequency first.
    pub modes: Vec<Mode>,
    /// Number of equations of the model.
    pub equations: usize,
    /// Whether the Lanczos (sparse) path was used.
    pub lanczos: bool,
}

impl Mode {
    /// The share of the mode's translations along x, y and z (sums of squares over nodes
    /// and interior stations, normalised to sum 1; zeros for a mode without translation,
    /// e.g. pure torsion of a frame member).
    pub fn direction_shares(&self) -> [f64; 3] {
        let mut d = [0.0; 3];
        for v in self.shape.iter().chain(&self.interior) {
            for k in 0..3 {
                d[k] += v[k] * v[k];
            }
        }
        let sum: f64 = d.iter().sum();
        if sum > 0.0 {
            d.map(|x| x / sum)
        } else {
            d
        }
    }
}

impl Modes {
    /// The frequencies in Hz.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency_hz).collect()
    }
}

/// The lowest `opts.count` modes with all cables taut and the friction joints stuck.
pub fn modes(s: &Structure, opts: &ModeOptions) -> Result<Modes, FeError> {
    let model = Model::new(s, false)?;
    let mut mask = ElementMask::all(s);
    for m in &opts.removed_members {
        if m.0 >= mask.members.len() {
            return Err(FeError::BadInput {
                parameter: "removed_members",
                message: format!("member index {} does not exist", m.0),
            });
        }
        mask.members[m.0] = false;
    }
    let k = model.stiffness(&mask);
    let m = model.mass(&mask, opts.mass_model);
    let n = model.equations();
    if opts.count == 0 || n == 0 {
        return Ok(Modes {
            modes: Vec::new(),
            equations: n,
            lanczos: false,
        });
    }
    let count = opts.count.min(n);
    for i in 0..n {
        if m.get(i, i).is_nan() || m.get(i, i) <= 0.0 {
            return Err(FeError::BadInput {
                parameter: "mass",
                message: format!("equation {i} has no mass (a massless node)"),
            });
        }
    }
    let free = s.boundary() == Boundary::Free;
    let (pairs, lanczos) = eigenpairs(&model, &k, &m, count, free, opts.dense_limit)?;
    let mut modes = Vec::with_capacity(count);
    let zero = vec![Vector3::zeros(); s.nodes().len()];
    let rigid: Vec<Vec<f64>> = (0..3)
        .map(|axis| {
            let mut r = vec![0.0; n];
            for node in 0..s.nodes().len() {
                if model.master[node] == node {
                    if let Some(e) = model.eq[node][axis] {
                        r[e] = 1.0;
                    }
                }
            }
            if let Some(fp) = &model.frames {
                for &q in &fp.interior_eq {
                    r[q + axis] = 1.0;
                }
            }
            r
        })
        .collect();
    for (lambda, q) in pairs.into_iter().take(count) {
        let shape = model.node_displacements(&q, &zero);
        let interior = model.interior_displacements(&q);
        let umax = shape
            .iter()
            .chain(&interior)
            .map(|v| v.norm())
            .fold(0.0, f64::max);
        let mq = m.mul_vec(&q);
        let qmq: f64 = q.iter().zip(&mq).map(|(a, b)| a * b).sum();
        // A frame model's pure torsion mode has only round-off translations: it keeps
        // its mass-normalised scaling and a zero translation shape.
        let translating = model.frames.is_none() || translation_share(&rigid, &q, &mq, qmq) > 1e-12;
        let scale = match (translating, umax > 0.0) {
            (true, true) => 1.0 / umax,
            (true, false) => 1.0,
            (false, _) => 0.0,
        };
        let mut eff = [0.0; 3];
        for (axis, r) in rigid.iter().enumerate() {
            let p: f64 = r.iter().zip(&mq).map(|(a, b)| a * b).sum();
            eff[axis] = p * p / qmq;
        }
        modes.push(Mode {
            frequency_hz: lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
            eigenvalue: lambda,
            shape: shape.iter().map(|v| v * scale).collect(),
            interior: interior.iter().map(|v| v * scale).collect(),
            modal_mass: if translating {
                qmq * scale * scale
            } else {
                qmq
            },
            effective_mass: eff,
            q,
        });
    }
    Ok(Modes {
        modes,
        equations: n,
        lanczos,
    })
}

/// The share of `q^T M q` in the translation equations (`rigid`: the unit translation
/// vectors along x, y, z).
fn translation_share(rigid: &[Vec<f64>], q: &[f64], mq: &[f64], qmq: f64) -> f64 {
    let mut t = 0.0;
    for (i, (a, b)) in q.iter().zip(mq).enumerate() {
        if rigid.iter().any(|r| r[i] != 0.0) {
            t += a * b;
        }
    }
    (t / qmq).abs()
}

/// An eigenvalue and its mass-normalised vector in equation space.
pub(crate) type EigenPair = (f64, Vec<f64>);

/// The lowest `count` eigenpairs (lambda, mass-normalised q) of K q = lambda M q, and
/// whether Lanczos was used.
pub(crate) fn eigenpairs(
    model: &Model<'_>,
    k: &SkylineMatrix,
    m: &SkylineMatrix,
    count: usize,
    free: bool,
    dense_limit: usize,
) -> Result<(Vec<EigenPair>, bool), FeError> {
    let n = k.dim();
    if n == 0 {
        return Ok((Vec::new(), false)); // every DOF restrained: no modes
    }
    let count = count.min(n);
    let (mut pairs, lanczos) = if n <= dense_limit || 3 * count >= n {
        (dense_eigen(model, k, m, free)?, false)
    } else {
        (lanczos(model, k, m, count, free)?, true)
    };
    pairs.truncate(count);
    // Mass-normalise (Lanczos vectors already are, up to rounding).
    for (_, q) in pairs.iter_mut() {
        let mq = m.mul_vec(q);
        let nrm = dot(q, &mq).sqrt();
        if nrm > 0.0 {
            scale(q, 1.0 / nrm);
        }
    }
    Ok((pairs, lanczos))
}

fn dense_eigen(
    model: &Model<'_>,
    k: &SkylineMatrix,
    m: &SkylineMatrix,
    free: bool,
) -> Result<Vec<(f64, Vec<f64>)>, FeError> {
    if !free {
        if let Err(e) = k.cholesky(SINGULAR_PIVOT) {
            return Err(FeError::Structure(describe_mechanism(model, k, e.equation)));
        }
    }
    let kd = k.to_dense();
    let md = m.to_dense();
    let n = kd.nrows();
    let chol = nalgebra::Cholesky::new(md)
        .ok_or_else(|| FeError::Eigen("mass matrix is not positive definite".into()))?;
    let l = chol.l();
    let linv = l
        .clone()
        .try_inverse()
        .ok_or_else(|| FeError::Eigen("mass factor is singular".into()))?;
    let a = &linv * kd * linv.transpose();
    let a = (&a + a.transpose()) * 0.5;
    let eig = nalgebra::SymmetricEigen::new(a);
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&x, &y| eig.eigenvalues[x].total_cmp(&eig.eigenvalues[y]));
    let lt_inv = linv.transpose();
    Ok(idx
        .into_iter()
        .map(|i| {
            let y = eig.eigenvectors.column(i).clone_owned();
            let q = &lt_inv * y;
            (eig.eigenvalues[i], q.iter().copied().collect())
        })
        .collect())
}

/// Shift-invert Lanczos with full M-reorthogonalisation on the skyline factor of
/// K - sigma M. Restarts with a longer basis until the wanted Ritz pairs converge.
fn lanczos(
    model: &Model<'_>,
    k: &SkylineMatrix,
    m: &SkylineMatrix,
    count: usize,
    free: bool,
) -> Result<Vec<(f64, Vec<f64>)>, FeError> {
    let n = k.dim();
    // Shift: 0 for supported structures; slightly negative for free ones (rigid modes).
    let sigma = if free {
        let kd: f64 = (0..n).map(|i| k.get(i, i)).sum::<f64>();
        let md: f64 = (0..n).map(|i| m.get(i, i)).sum::<f64>();
        -1e-6 * kd / md
    } else {
        0.0
    };
    let shifted = if sigma != 0.0 {
        k.add_scaled(-sigma, m)
    } else {
        k.clone()
    };
    let chol = match shifted.cholesky(SINGULAR_PIVOT) {
        Ok(c) => c,
        Err(e) => return Err(FeError::Structure(describe_mechanism(model, k, e.equation))),
    };
    let mut steps = (2 * count + 20).min(n);
    loop {
        // Deterministic start vector.
        let mut seed: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut v: Vec<f64> = (0..n)
            .map(|_| {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect();
        let mut basis: Vec<Vec<f64>> = Vec::with_capacity(steps);
        let mut mbasis: Vec<Vec<f64>> = Vec::with_capacity(steps);
        let mut alpha = Vec::with_capacity(steps);
        let mut beta: Vec<f64> = Vec::with_capacity(steps);
        // Put the start vector in the range of the operator and M-normalise it.
        let mv = m.mul_vec(&v);
        v = chol.solve(&mv);
        let mut mv = m.mul_vec(&v);
        let nrm = dot(&v, &mv).sqrt();
        scale(&mut v, 1.0 / nrm);
        scale(&mut mv, 1.0 / nrm);
        let mut last_beta = 0.0;
        for j in 0..steps {
            basis.push(v.clone());
            mbasis.push(mv.clone());
            let mut w = chol.solve(&mv);
            let a = dot(&w, &mv);
            alpha.push(a);
            // Full reorthogonalisation (twice) against the M-orthonormal basis.
            for _ in 0..2 {
                for (b, mb) in basis.iter().zip(&mbasis) {
                    let c = dot(&w, mb);
                    axpy(&mut w, -c, b);
                }
            }
            let mw = m.mul_vec(&w);
            let b = dot(&w, &mw).max(0.0).sqrt();
            last_beta = b;
            if j + 1 == steps || b < 1e-14 * a.abs().max(f64::MIN_POSITIVE) {
                break;
            }
            beta.push(b);
            v = w;
            scale(&mut v, 1.0 / b);
            mv = mw;
            scale(&mut mv, 1.0 / b);
        }
        let mm = alpha.len();
        let mut t = DMatrix::zeros(mm, mm);
        for i in 0..mm {
            t[(i, i)] = alpha[i];
            if i + 1 < mm {
                t[(i, i + 1)] = beta[i];
                t[(i + 1, i)] = beta[i];
            }
        }
        let eig = nalgebra::SymmetricEigen::new(t);
        let mut idx: Vec<usize> = (0..mm).collect();
        // Largest theta = smallest lambda.
        idx.sort_by(|&x, &y| eig.eigenvalues[y].total_cmp(&eig.eigenvalues[x]));
        let want = count.min(mm);
        let mut converged = true;
        for &i in idx.iter().take(want) {
            let theta = eig.eigenvalues[i];
            let resid = (last_beta * eig.eigenvectors[(mm - 1, i)]).abs();
            if theta.is_nan() || theta <= 0.0 || resid > 1e-10 * theta.abs() {
                converged = false;
            }
        }
        if converged || mm < steps || steps >= n {
            if !converged && steps >= n && mm >= n {
                // Exhausted space: the pairs are exact up to rounding.
            }
            let mut out = Vec::with_capacity(want);
            for &i in idx.iter().take(want) {
                let theta = eig.eigenvalues[i];
                let y: DVector<f64> = eig.eigenvectors.column(i).clone_owned();
                let mut q = vec![0.0; n];
                for (jj, b) in basis.iter().enumerate().take(mm) {
                    axpy(&mut q, y[jj], b);
                }
                let lambda = sigma + 1.0 / theta;
                out.push((lambda, q));
            }
            if out.len() < count.min(n) && mm < steps {
                return Err(FeError::Eigen(format!(
                    "Lanczos broke down after {mm} steps with {} of {count} modes",
                    out.len()
                )));
            }
            return Ok(out);
        }
        steps = (steps * 3 / 2 + 10).min(n);
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

fn scale(x: &mut [f64], a: f64) {
    for v in x.iter_mut() {
        *v *= a;
    }
}
