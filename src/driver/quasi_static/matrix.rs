//! The quasi-static model's matrices: dense (small models, the arithmetic the shipped
//! results were measured with) or skyline (large models: a box truss in bay order is
//! banded, so storage and a factorisation grow with the DOFs times the band, not with
//! their square).

use nalgebra::{Cholesky, DMatrix, DVector, Dyn};

use crate::fe::{SkylineCholesky, SkylineMatrix};
use crate::scene::linear::{add_axial, add_coupling, Coupling, LinearAssembly, Spring};

/// Models with more DOFs than this use skyline matrices. Every shipped structure is below
/// it (the largest, `ipex_all_joints`, has 112 nodes: at most 336 DOFs), so they keep the
/// dense arithmetic; a 300-bay box truss (3600 DOFs) is above it.
pub(crate) const DENSE_LIMIT: usize = 1500;

/// A symmetric matrix on the quasi-static DOFs.
#[derive(Clone, Debug)]
pub(crate) enum QsMatrix {
    Dense(DMatrix<f64>),
    Skyline(SkylineMatrix),
}

/// Cholesky factor of a [`QsMatrix`].
#[derive(Clone, Debug)]
pub(crate) enum QsFactor {
    Dense(Cholesky<f64, Dyn>),
    Skyline(SkylineCholesky),
}

/// Lower envelope of the springs of `asm`: the first DOF each DOF is coupled to.
fn envelope(asm: &LinearAssembly) -> Vec<usize> {
    let mut first: Vec<usize> = (0..asm.ndof()).collect();
    for s in asm.springs() {
        let lo = match (s.a, s.b) {
            (Some(a), Some(b)) => a.min(b),
            (Some(a), None) | (None, Some(a)) => a,
            (None, None) => continue,
        };
        for d in [s.a, s.b].into_iter().flatten() {
            for f in &mut first[d..d + 3] {
                *f = (*f).min(lo);
            }
        }
    }
    for c in asm.couplings() {
        let Some(lo) = c.terms.iter().map(|t| t.0).min() else {
            continue;
        };
        for &(d, _) in &c.terms {
            first[d] = first[d].min(lo);
        }
    }
    first
}

/// Add an axial spring `kk` along unit `u` between the blocks at `a` and `b` to the
/// skyline `k` (its lower triangle: the entries [`add_axial`] puts in both).
fn add_axial_skyline(
    k: &mut SkylineMatrix,
    a: Option<usize>,
    b: Option<usize>,
    u: [f64; 3],
    kk: f64,
) {
    for p in 0..3 {
        for q in 0..=p {
            let v = kk * u[p] * u[q];
            if let Some(a) = a {
                k.add(a + p, a + q, v);
            }
            if let Some(b) = b {
                k.add(b + p, b + q, v);
            }
        }
    }
    if let (Some(a), Some(b)) = (a, b) {
        for p in 0..3 {
            for q in 0..3 {
                k.add(a + p, b + q, -kk * u[p] * u[q]);
            }
        }
    }
}

impl QsMatrix {
    /// A zero matrix for `asm`: dense up to [`DENSE_LIMIT`] DOFs, else skyline on the
    /// springs' envelope.
    pub fn zeros(asm: &LinearAssembly) -> Self {
        let n = asm.ndof();
        if n <= DENSE_LIMIT {
            QsMatrix::Dense(DMatrix::zeros(n, n))
        } else {
            QsMatrix::Skyline(SkylineMatrix::new(envelope(asm)))
        }
    }

    /// Whether the matrix is stored as a skyline.
    pub fn is_skyline(&self) -> bool {
        matches!(self, QsMatrix::Skyline(_))
    }

    /// Add an axial spring (see [`add_axial`]).
    pub fn add_axial(&mut self, a: Option<usize>, b: Option<usize>, u: [f64; 3], kk: f64) {
        match self {
            QsMatrix::Dense(k) => add_axial(k, a, b, u, kk),
            QsMatrix::Skyline(k) => add_axial_skyline(k, a, b, u, kk),
        }
    }

    /// Add `value(spring)` of every spring of `asm`, in assembly order.
    pub fn add_springs(&mut self, asm: &LinearAssembly, value: impl Fn(&Spring) -> Option<f64>) {
        for s in asm.springs() {
            if let Some(kk) = value(s) {
                self.add_axial(s.a, s.b, s.axis, kk);
            }
        }
    }

    /// Add `value(coupling)` of every coupling of `asm` (`k g g^T`), in assembly order.
    pub fn add_couplings(
        &mut self,
        asm: &LinearAssembly,
        value: impl Fn(&Coupling) -> Option<f64>,
    ) {
        for c in asm.couplings() {
            let Some(kk) = value(c) else { continue };
            match self {
                QsMatrix::Dense(k) => add_coupling(k, c, kk),
                QsMatrix::Skyline(k) => {
                    for &(p, gp) in &c.terms {
                        for &(q, gq) in &c.terms {
                            if q <= p {
                                k.add(p, q, kk * gp * gq);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Diagonal entry `i`.
    pub fn diagonal(&self, i: usize) -> f64 {
        match self {
            QsMatrix::Dense(k) => k[(i, i)],
            QsMatrix::Skyline(k) => k.get(i, i),
        }
    }

    /// Add `v` to diagonal entry `i`.
    pub fn add_diagonal(&mut self, i: usize, v: f64) {
        match self {
            QsMatrix::Dense(k) => k[(i, i)] += v,
            QsMatrix::Skyline(k) => k.add(i, i, v),
        }
    }

    /// `self + alpha other` (the same storage).
    pub fn plus_scaled(&self, alpha: f64, other: &QsMatrix) -> QsMatrix {
        match (self, other) {
            (QsMatrix::Dense(a), QsMatrix::Dense(b)) => QsMatrix::Dense(a + b * alpha),
            (QsMatrix::Skyline(a), QsMatrix::Skyline(b)) => {
                QsMatrix::Skyline(a.add_scaled(alpha, b))
            }
            _ => unreachable!("the quasi-static matrices share one storage"),
        }
    }

    /// `A x`.
    pub fn mul(&self, x: &DVector<f64>) -> DVector<f64> {
        match self {
            QsMatrix::Dense(k) => k * x,
            QsMatrix::Skyline(k) => DVector::from_vec(k.mul_vec(x.as_slice())),
        }
    }

    /// The Cholesky factor (`None`: not positive definite).
    pub fn cholesky(&self) -> Option<QsFactor> {
        match self {
            QsMatrix::Dense(k) => k.clone().cholesky().map(QsFactor::Dense),
            QsMatrix::Skyline(k) => k.cholesky(0.0).ok().map(QsFactor::Skyline),
        }
    }

    /// A dense copy.
    pub fn to_dense(&self) -> DMatrix<f64> {
        match self {
            QsMatrix::Dense(k) => k.clone(),
            QsMatrix::Skyline(k) => k.to_dense(),
        }
    }

    /// Number of stored entries (dense: all of them).
    pub fn stored(&self) -> usize {
        match self {
            QsMatrix::Dense(k) => k.len(),
            QsMatrix::Skyline(k) => k.stored(),
        }
    }
}

impl QsFactor {
    /// `A^-1 b`.
    pub fn solve(&self, b: &DVector<f64>) -> DVector<f64> {
        match self {
            QsFactor::Dense(c) => c.solve(b),
            QsFactor::Skyline(c) => DVector::from_vec(c.solve(b.as_slice())),
        }
    }
}
