//! Exact propagation of a linear time-invariant system `z' = A z + B w(s)` under
//! exponential-polynomial inputs, by eigen-decomposition of `A`.
//!
//! Each input is, on one load segment, `w_i(s) = c0 + c1 s + c2 exp(-r s)`. In modal
//! coordinates `y = V^-1 z` every mode obeys the scalar equation `y' = lambda y + g(s)`,
//! whose solution is exactly `a exp(lambda s) + P0 + P1 s + sum_i P2_i exp(-r_i s)`. The
//! state, every observable and every event function are then closed-form signals
//! ([`ExpSignal`]), evaluated anywhere in the piece at the cost of one complex exponential
//! per mode. Repeated eigenvalues are allowed when `A` is diagonalisable (two identical
//! oscillators, e.g. the dynamic element with `kappa = mu`); defective matrices and zero
//! eigenvalues (free rigid-body modes) are rejected with a typed error.

use nalgebra::{Complex, DMatrix, DVector};

use super::error::RomError;
use super::signal::ExpSignal;

type C64 = Complex<f64>;

/// Number of inputs: `x1t`, `x2t`, the stuck offset `dx`, the slip force `F`.
pub(crate) const NI: usize = 4;

/// One input on one load segment: `c0 + c1 s + c2 exp(-rate s)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct InputSeg {
    pub c0: f64,
    pub c1: f64,
    pub c2: f64,
    pub rate: f64,
}

impl InputSeg {
    /// A constant input.
    pub fn constant(c0: f64) -> Self {
        Self {
            c0,
            ..Default::default()
        }
    }

    /// Derivative of order `d` (0, 1, 2) at `s`.
    pub fn eval(&self, d: usize, s: f64) -> f64 {
        let e = if self.c2 != 0.0 {
            self.c2 * (-self.rate * s).exp()
        } else {
            0.0
        };
        match d {
            0 => self.c0 + self.c1 * s + e,
            1 => self.c1 - self.rate * e,
            _ => self.rate * self.rate * e,
        }
    }
}

/// The eigen-decomposition of a phase's state matrix.
#[derive(Clone, Debug)]
pub(crate) struct Modal {
    /// State dimension.
    pub n: usize,
    /// Kept eigenvalues (one of each conjugate pair).
    pub lambda: Vec<C64>,
    /// 1 for a real eigenvalue, 2 for a kept member of a conjugate pair.
    pub weight: Vec<f64>,
    /// Kept eigenvectors (columns), `n x m`.
    pub v: DMatrix<C64>,
    /// Rows of `V^-1` for the kept modes times `B`: `m x NI`.
    pub g: DMatrix<C64>,
    /// Rows of `V^-1` for the kept modes, `m x n`.
    pub vinv: DMatrix<C64>,
    /// Largest modulus of an eigenvalue (rad per unit time).
    pub omega_max: f64,
}

fn prop_err(phase: &'static str, message: impl Into<String>) -> RomError {
    RomError::Propagator {
        phase,
        message: message.into(),
    }
}

/// The eigenvalues of the (balanced) state matrix `a` that represent its modes: the real
/// ones and those with a positive imaginary part, (near-)repeated ones clustered with
/// their multiplicity.
fn clustered_eigenvalues(
    a: &DMatrix<f64>,
    norm: f64,
    phase: &'static str,
) -> Result<Vec<(C64, usize)>, RomError> {
    let schur = nalgebra::linalg::Schur::try_new(a.clone(), 1e-15 * norm, 100_000)
        .ok_or_else(|| prop_err(phase, "eigenvalue iteration did not converge"))?;
    let eig = schur.complex_eigenvalues();
    // Representatives: real eigenvalues and those with positive imaginary part.
    let tol_im = 1e-10 * norm;
    let mut reps: Vec<C64> = eig
        .iter()
        .copied()
        .filter(|l| l.im >= -tol_im)
        .map(|l| {
            if l.im.abs() <= tol_im {
                C64::new(l.re, 0.0)
            } else {
                l
            }
        })
        .collect();
    reps.sort_by(|x, y| {
        (x.im, x.re)
            .partial_cmp(&(y.im, y.re))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    // Cluster (near-)repeated eigenvalues.
    let tol_cl = 1e-9 * norm;
    let mut clusters: Vec<(C64, usize)> = Vec::new();
    for l in reps {
        match clusters.iter_mut().find(|(c, _)| (*c - l).norm() <= tol_cl) {
            Some((c, m)) => {
                *c = (*c * (*m as f64) + l) / ((*m + 1) as f64);
                *m += 1;
            }
            None => clusters.push((l, 1)),
        }
    }
    Ok(clusters)
}

/// For each eigenvalue cluster, its eigenvectors (the null space of `A - lambda I`, from
/// the SVD), with the modes' weights (2 for a complex pair, 1 for a real mode); a zero,
/// unstable or defective eigenvalue is an error.
#[allow(clippy::type_complexity)]
fn eigenvectors(
    ac: &DMatrix<C64>,
    clusters: &[(C64, usize)],
    norm: f64,
    phase: &'static str,
) -> Result<(Vec<C64>, Vec<f64>, Vec<DVector<C64>>), RomError> {
    let n = ac.nrows();
    let mut lambda = Vec::new();
    let mut weight = Vec::new();
    let mut cols: Vec<DVector<C64>> = Vec::new();
    for &(l, m) in clusters {
        if l.norm() <= 1e-11 * norm {
            return Err(prop_err(
                phase,
                "zero eigenvalue (a free rigid-body motion or a singular stiffness)",
            ));
        }
        if l.re > 1e-9 * l.norm().max(norm * 1e-6) {
            return Err(prop_err(phase, format!("unstable eigenvalue {l}")));
        }
        let shifted = ac - DMatrix::<C64>::identity(n, n) * l;
        let svd = nalgebra::linalg::SVD::try_new(shifted, false, true, 1e-15 * norm, 100_000)
            .ok_or_else(|| prop_err(phase, "SVD of an eigenvalue shift did not converge"))?;
        let v_t = svd
            .v_t
            .as_ref()
            .ok_or_else(|| prop_err(phase, "SVD without right singular vectors"))?;
        let sv = &svd.singular_values;
        if sv[n - m] > 1e-6 * norm {
            return Err(prop_err(
                phase,
                format!("defective eigenvalue {l} (multiplicity {m}, not diagonalisable)"),
            ));
        }
        for k in 0..m {
            let row = v_t.row(n - 1 - k);
            let col: DVector<C64> = row.transpose().map(|x| x.conj());
            cols.push(col.normalize());
            lambda.push(l);
            weight.push(if l.im == 0.0 { 1.0 } else { 2.0 });
        }
    }
    Ok((lambda, weight, cols))
}

impl Modal {
    /// Decompose `A` (`n x n`) with input matrix `B` (`n x NI`).
    pub fn new(a: &DMatrix<f64>, b: &DMatrix<f64>, phase: &'static str) -> Result<Self, RomError> {
        let n = a.nrows();
        if n == 0 {
            return Ok(Self {
                n,
                lambda: vec![],
                weight: vec![],
                v: DMatrix::zeros(0, 0),
                g: DMatrix::zeros(0, NI),
                vinv: DMatrix::zeros(0, 0),
                omega_max: 0.0,
            });
        }
        if a.iter().any(|x| !x.is_finite()) {
            return Err(prop_err(phase, "non-finite state matrix"));
        }
        // Balance first: A = D A_b D^-1 with D diagonal (powers of two, exact). A stiff,
        // light path (omega ~ 1e7 rad/s beside 1e3) otherwise makes the displacement and
        // velocity parts of its eigenvector differ by omega, the eigenvector matrix
        // singular to working precision, and the slow modes look like zero eigenvalues
        // against ||A||.
        let d = balance(a);
        let b_in = b;
        let a = &DMatrix::from_fn(n, n, |i, j| a[(i, j)] * d[j] / d[i]);
        let b = &DMatrix::from_fn(b_in.nrows(), b_in.ncols(), |i, j| b_in[(i, j)] / d[i]);
        let norm = a.norm().max(f64::MIN_POSITIVE);
        let clusters = clustered_eigenvalues(a, norm, phase)?;
        let ac: DMatrix<C64> = a.map(|x| C64::new(x, 0.0));
        let (lambda, weight, cols) = eigenvectors(&ac, &clusters, norm, phase)?;
        // Full basis: kept columns plus conjugates of the complex ones.
        let mut full: Vec<DVector<C64>> = cols.clone();
        for (c, l) in cols.iter().zip(&lambda) {
            if l.im != 0.0 {
                full.push(c.map(|x| x.conj()));
            }
        }
        if full.len() != n {
            return Err(prop_err(
                phase,
                format!(
                    "eigenvector count {} does not match the dimension {n}",
                    full.len()
                ),
            ));
        }
        let vfull = DMatrix::from_columns(&full);
        let vinv_full = vfull
            .clone()
            .try_inverse()
            .ok_or_else(|| prop_err(phase, "eigenvector matrix is singular"))?;
        let cond = vfull.norm() * vinv_full.norm();
        if cond.is_nan() || cond >= 1e6 {
            return Err(prop_err(
                phase,
                format!(
                    "eigenvector matrix is ill-conditioned (condition ~{cond:.1e}): the phase is \
                     (nearly) defective, e.g. exactly critically damped; change the damping slightly"
                ),
            ));
        }
        let m = cols.len();
        let v = DMatrix::from_columns(&cols);
        let vinv = vinv_full.rows(0, m).into_owned();
        // Check the decomposition: A V = V Lambda.
        let lam = DMatrix::from_diagonal(&DVector::from_vec(lambda.clone()));
        let resid = (&ac * &v - &v * lam).norm();
        if resid > 1e-8 * norm * (m as f64).sqrt() {
            return Err(prop_err(
                phase,
                format!("eigen-decomposition residual {resid:.1e}"),
            ));
        }
        let bc = b.map(|x| C64::new(x, 0.0));
        let g = &vinv * bc;
        // Back from the balanced coordinates: V = D V_b, V^-1 = V_b^-1 D^-1 (G = V_b^-1 B_b
        // is the same either way).
        let v = DMatrix::from_fn(n, m, |i, j| v[(i, j)] * d[i]);
        let vinv = DMatrix::from_fn(m, n, |i, j| vinv[(i, j)] / d[j]);
        let omega_max = lambda.iter().map(|l| l.norm()).fold(0.0, f64::max);
        Ok(Self {
            n,
            lambda,
            weight,
            v,
            g,
            vinv,
            omega_max,
        })
    }

    /// Start a piece from state `z0` with inputs `w`.
    pub fn piece(&self, z0: &DVector<f64>, w: &[InputSeg; NI]) -> Result<ModalPiece, RomError> {
        let m = self.lambda.len();
        let mut a = Vec::with_capacity(m);
        let mut p0 = Vec::with_capacity(m);
        let mut p1 = Vec::with_capacity(m);
        let mut p2 = Vec::with_capacity(m);
        for j in 0..m {
            let l = self.lambda[j];
            let mut y0 = C64::new(0.0, 0.0);
            for i in 0..self.n {
                y0 += self.vinv[(j, i)] * z0[i];
            }
            let (mut g0, mut g1) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
            let mut q2 = [C64::new(0.0, 0.0); NI];
            for (i, seg) in w.iter().enumerate() {
                let gj = self.g[(j, i)];
                g0 += gj * seg.c0;
                g1 += gj * seg.c1;
                if seg.c2 != 0.0 {
                    let den = l + seg.rate;
                    if den.norm() <= 1e-9 * l.norm() {
                        return Err(RomError::Propagator {
                            phase: "load",
                            message: format!(
                                "load time constant {} resonates with the real mode {l}",
                                1.0 / seg.rate
                            ),
                        });
                    }
                    q2[i] = -gj * seg.c2 / den;
                }
            }
            let pp1 = -g1 / l;
            let pp0 = (pp1 - g0) / l;
            let sum2: C64 = q2.iter().sum();
            a.push(y0 - pp0 - sum2);
            p0.push(pp0);
            p1.push(pp1);
            p2.push(q2);
        }
        Ok(ModalPiece {
            a,
            p0,
            p1,
            p2,
            w: *w,
        })
    }
}

/// The closed-form solution on one piece (see the module documentation).
#[derive(Clone, Debug)]
pub(crate) struct ModalPiece {
    a: Vec<C64>,
    p0: Vec<C64>,
    p1: Vec<C64>,
    p2: Vec<[C64; NI]>,
    /// The inputs on this piece.
    pub w: [InputSeg; NI],
}

/// A real output `y = lz . z + sum_d lw[d] . w^(d)`, with its modal row `lz V` cached.
#[derive(Clone, Debug)]
pub(crate) struct Output {
    pub lz: DVector<f64>,
    pub lw: [[f64; NI]; 3],
    /// `lz V` times the mode weights.
    pub lzv: Vec<C64>,
}

impl Output {
    /// Cache the modal row for `modal`.
    pub fn new(lz: DVector<f64>, lw: [[f64; NI]; 3], modal: &Modal) -> Self {
        let m = modal.lambda.len();
        let mut lzv = vec![C64::new(0.0, 0.0); m];
        for (j, out) in lzv.iter_mut().enumerate() {
            let mut acc = C64::new(0.0, 0.0);
            for i in 0..modal.n {
                acc += modal.v[(i, j)] * lz[i];
            }
            *out = acc * modal.weight[j];
        }
        Self { lz, lw, lzv }
    }
}

impl ModalPiece {
    /// The modal coordinates at `s`.
    fn y(&self, modal: &Modal, s: f64) -> Vec<C64> {
        (0..modal.lambda.len())
            .map(|j| {
                let mut y = self.a[j] * (modal.lambda[j] * s).exp() + self.p0[j] + self.p1[j] * s;
                for (i, seg) in self.w.iter().enumerate() {
                    if seg.c2 != 0.0 {
                        y += self.p2[j][i] * (-seg.rate * s).exp();
                    }
                }
                y
            })
            .collect()
    }

    /// The state at `s`.
    pub fn state(&self, modal: &Modal, s: f64) -> DVector<f64> {
        let y = self.y(modal, s);
        let mut z = DVector::zeros(modal.n);
        for (j, yj) in y.iter().enumerate() {
            let wj = modal.weight[j];
            for i in 0..modal.n {
                z[i] += wj * (modal.v[(i, j)] * yj).re;
            }
        }
        z
    }

    /// The forced (steady) part of the state at `s`, i.e. the state with every free
    /// modal amplitude set to zero.
    pub fn steady_state(&self, modal: &Modal, s: f64) -> DVector<f64> {
        let mut free = self.clone();
        for a in free.a.iter_mut() {
            *a = C64::new(0.0, 0.0);
        }
        free.state(modal, s)
    }

    /// Evaluate `out` at `s` (state and inputs given).
    pub fn eval(out: &Output, z: &DVector<f64>, w: &[[f64; NI]; 3]) -> f64 {
        let mut v = out.lz.dot(z);
        for (lw, wd) in out.lw.iter().zip(w) {
            for (l, x) in lw.iter().zip(wd) {
                v += l * x;
            }
        }
        v
    }

    /// The closed-form signal of `out` on this piece.
    pub fn signal(&self, modal: &Modal, out: &Output) -> ExpSignal {
        let mut sig = ExpSignal::default();
        let mut exp_coef = [0.0; NI];
        for j in 0..modal.lambda.len() {
            let r = out.lzv[j];
            if r.norm() == 0.0 {
                continue;
            }
            let beta = r * self.a[j];
            if beta.norm() != 0.0 {
                sig.modes.push((beta, modal.lambda[j]));
            }
            sig.c0 += (r * self.p0[j]).re;
            sig.c1 += (r * self.p1[j]).re;
            for (i, c) in exp_coef.iter_mut().enumerate() {
                *c += (r * self.p2[j][i]).re;
            }
        }
        for (i, seg) in self.w.iter().enumerate() {
            let (l0, l1, l2) = (out.lw[0][i], out.lw[1][i], out.lw[2][i]);
            sig.c0 += l0 * seg.c0 + l1 * seg.c1;
            sig.c1 += l0 * seg.c1;
            if seg.c2 != 0.0 {
                let c = exp_coef[i] + seg.c2 * (l0 - l1 * seg.rate + l2 * seg.rate * seg.rate);
                if c != 0.0 {
                    sig.exps.push((c, seg.rate));
                }
            }
        }
        sig
    }
}

/// Diagonal scaling `d` (powers of two) that balances the row and column norms of `a`
/// (Parlett and Reinsch, as LAPACK's `gebal` without permutations): `D^-1 A D` has
/// `a_ij d_j / d_i`.
fn balance(a: &DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0f64; n];
    for _ in 0..100 {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += (a[(j, i)] * d[i] / d[j]).abs();
                    r += (a[(i, j)] * d[j] / d[i]).abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let (mut f, s) = (1.0, c + r);
            let (mut c2, mut r2) = (c, r);
            while c2 < r2 / 2.0 {
                c2 *= 2.0;
                r2 /= 2.0;
                f *= 2.0;
            }
            while c2 >= r2 * 2.0 {
                c2 /= 2.0;
                r2 *= 2.0;
                f /= 2.0;
            }
            if c2 + r2 < 0.95 * s {
                d[i] *= f;
                converged = false;
            }
        }
        if converged {
            break;
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oscillator(omega: f64, zeta: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -omega * omega, -2.0 * zeta * omega]);
        let mut b = DMatrix::zeros(2, NI);
        b[(1, 0)] = omega * omega;
        (a, b)
    }

    #[test]
    fn damped_oscillator_step_and_ramp_response_is_exact() {
        let (omega, zeta) = (2.0, 0.1);
        let (a, b) = oscillator(omega, zeta);
        let modal = Modal::new(&a, &b, "test").unwrap();
        // Unit step from rest: x = 1 - e^{-zw t}(cos wd t + zw/wd sin wd t).
        let mut w = [InputSeg::default(); NI];
        w[0] = InputSeg::constant(1.0);
        let piece = modal.piece(&DVector::zeros(2), &w).unwrap();
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        for &t in &[0.1, 1.0, 3.7, 20.0] {
            let x = piece.state(&modal, t)[0];
            let e = 1.0
                - (-zeta * omega * t).exp() * ((wd * t).cos() + zeta * omega / wd * (wd * t).sin());
            assert!((x - e).abs() < 1e-13, "{t}: {x} vs {e}");
        }
        let out = Output::new(DVector::from_vec(vec![1.0, 0.0]), [[0.0; NI]; 3], &modal);
        let sig = piece.signal(&modal, &out);
        assert!((sig.value(3.7) - piece.state(&modal, 3.7)[0]).abs() < 1e-13);
    }

    #[test]
    fn repeated_undamped_modes_are_handled() {
        // Two identical, uncoupled oscillators: A has +-i twice.
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        a[(2, 0)] = -1.0;
        a[(3, 1)] = -1.0;
        let b = DMatrix::zeros(4, NI);
        let modal = Modal::new(&a, &b, "test").unwrap();
        let z0 = DVector::from_vec(vec![1.0, -2.0, 0.5, 0.0]);
        let piece = modal.piece(&z0, &[InputSeg::default(); NI]).unwrap();
        let t = 2.3f64;
        let z = piece.state(&modal, t);
        assert!((z[0] - (t.cos() + 0.5 * t.sin())).abs() < 1e-12);
        assert!((z[1] + 2.0 * t.cos()).abs() < 1e-12);
    }

    #[test]
    fn a_stiff_light_path_beside_a_soft_one_is_exact() {
        // Two undamped oscillators 1e3 and 1e7 rad/s (a 1e-8 kg slider on 1e6 N/m beside
        // a 1 kg pin): unbalanced, the fast mode's eigenvector is (1e-7, i), the
        // eigenvector matrix has a condition of ~1e7, and the slow eigenvalue is 1e-11 of
        // ||A||. Both used to be refused.
        let (w1, w2) = (1e3f64, 1e7f64);
        let mut a = DMatrix::zeros(4, 4);
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        a[(2, 0)] = -w1 * w1;
        a[(3, 1)] = -w2 * w2;
        a[(2, 1)] = 1e-3 * w1 * w1; // a weak coupling, so the balance is not trivial
        a[(3, 0)] = 1e-3 * w2 * w2;
        let mut b = DMatrix::zeros(4, NI);
        b[(2, 0)] = w1 * w1;
        b[(3, 0)] = w2 * w2;
        let modal = Modal::new(&a, &b, "test").unwrap();
        // The propagated state starts at z0 and satisfies z' = A z + B w (central
        // differences 1e-10 s apart: 1e-3 rad of the fast mode): with the initial value
        // that is the exact solution.
        let z0 = DVector::from_vec(vec![1e-6, -2e-6, 3e-3, 0.5]);
        let mut w = [InputSeg::default(); NI];
        w[0] = InputSeg::constant(1.0);
        let piece = modal.piece(&z0, &w).unwrap();
        assert!((piece.state(&modal, 0.0) - &z0).norm() < 1e-12 * z0.norm());
        let u = DVector::from_fn(NI, |i, _| if i == 0 { 1.0 } else { 0.0 });
        let d = 1e-10;
        for t in [1e-4, 7.3e-4, 2e-3] {
            let z = piece.state(&modal, t);
            let rate = (piece.state(&modal, t + d) - piece.state(&modal, t - d)) / (2.0 * d);
            let rhs = &a * &z + &b * &u;
            let scale = a.abs() * z.abs() + b.abs() * &u;
            for i in 0..4 {
                assert!(
                    (rate[i] - rhs[i]).abs() < 1e-5 * scale[i],
                    "t {t}, component {i}: rate {} vs A z + B w {} (scale {})",
                    rate[i],
                    rhs[i],
                    scale[i]
                );
            }
        }
    }

    #[test]
    fn rejects_a_free_mass() {
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b = DMatrix::zeros(2, NI);
        assert!(Modal::new(&a, &b, "test").is_err());
    }
}
