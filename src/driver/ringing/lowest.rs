//! The ringing basis of a large model: its lowest modes only, by the shift-invert
//! Lanczos of `fe` on the skyline stiffness, as many as the residuals met need.
//!
//! What the modes left out can add to a joint's holding force is bounded by the residual's
//! energy outside the basis: with mass-normalised modes `phi_i`, a joint's force from them
//! is `F = sum (g . phi_i) q_i`, and by Cauchy-Schwarz
//! `|F| <= sqrt(sum (g . phi_i)^2 / omega_i^2) sqrt(sum omega_i^2 q_i^2)`, where the first
//! sum over the left-out modes is `g^T K^-1 g` less the kept modes' `(g . phi_i)^2 /
//! omega_i^2` and the second is at most `2 E_rest`, at every later time too (damping only
//! removes energy). The driver grows the basis
//! until that bound is below the ringing's tolerance for the residual at hand.

use nalgebra::DVector;

use crate::fe::{Model, SkylineMatrix};
use crate::structure::Structure;

use super::super::quasi_static::{QsMatrix, QuasiStatic};
use super::ModalBasis;

/// Most modes a basis of the lowest modes is grown to.
pub(crate) const MAX_LOWEST_MODES: usize = 256;

/// What the modes left out of a basis of the lowest modes can add (module documentation).
#[derive(Clone, Debug)]
pub(crate) struct RestBound {
    /// The dynamics stiffness (N/m) and lumped masses (kg).
    k: SkylineMatrix,
    mass: Vec<f64>,
    /// `g_j^T K^-1 g_j` of each joint's holding-force functional less the kept modes'
    /// share (N/m): the left-out modes' part.
    compliance: Vec<f64>,
    /// Modes asked for (the basis keeps those that ring).
    pub count: usize,
    /// Whether the basis cannot grow further.
    pub complete: bool,
}

impl ModalBasis {
    /// The lowest `count` modes of `qs`'s stuck structure that ring under the substep `h`
    /// (a large model: skyline matrices; otherwise [`ModalBasis::new`]). `structure` is
    /// the one the scene was lowered from (`fe`'s eigen-solver takes its DOF numbering
    /// for its error messages; the matrices are the quasi-static model's own).
    pub fn lowest(qs: &QuasiStatic, h: f64, structure: &Structure, count: usize) -> Self {
        let (k, c, mass) = qs.dynamics();
        let QsMatrix::Skyline(ks) = &k else {
            return Self::new(qs, h);
        };
        let mut basis = Self::empty();
        let n = qs.ndof();
        if n == 0 || !(h > 0.0) || mass.iter().any(|m| !(*m > 0.0)) {
            return basis;
        }
        let Ok(chol) = ks.cholesky(crate::fe::SINGULAR_PIVOT) else {
            return basis; // a mechanism: nothing to carry (the dense path finds none either)
        };
        let count = count.clamp(1, MAX_LOWEST_MODES.min(n.saturating_sub(1) / 3).max(1));
        let complete = count >= MAX_LOWEST_MODES.min(n.saturating_sub(1) / 3);
        let mut m = SkylineMatrix::new((0..n).collect());
        for (i, &mi) in mass.iter().enumerate() {
            m.add(i, i, mi);
        }
        let pairs = Model::new(structure, false).ok().and_then(|model| {
            crate::fe::modes::eigenpairs(&model, ks, &m, count, false, 0)
                .ok()
                .map(|(p, _)| p)
        });
        let Some(pairs) = pairs else {
            return basis;
        };
        let mut compliance = Vec::new();
        let mut forces = Vec::new();
        for j in 0..qs.joint_count() {
            let g = qs.shape_functional(j);
            let w = DVector::from_vec(chol.solve(g.as_slice()));
            qs.shape_forces(&w, &mut forces);
            compliance.push(forces[j].abs());
        }
        let full = compliance.clone();
        for (lambda, q) in pairs {
            let weights = q.iter().zip(mass).map(|(x, mi)| x * mi).collect();
            let kept = basis.modes.len();
            basis.push(qs, &c, h, lambda, DVector::from_vec(q), weights);
            if basis.modes.len() > kept && lambda > 0.0 {
                for (c, g) in compliance.iter_mut().zip(&basis.modes[kept].gains) {
                    *c -= g * g / lambda;
                }
            }
        }
        // Round-off of the subtraction: never below 1e-12 of the whole.
        for (c, f) in compliance.iter_mut().zip(&full) {
            *c = c.max(1e-12 * f);
        }
        basis.rest = Some(RestBound {
            k: ks.clone(),
            mass: mass.to_vec(),
            compliance,
            count,
            complete,
        });
        basis
    }

    /// For a basis of the lowest modes: the largest bound, relative to the joint's `Fs`
    /// (`limits`), of the holding force the residual `r`, `rv` carries in the modes left
    /// out (zero for a complete basis).
    pub fn uncovered(&self, r: &DVector<f64>, rv: &DVector<f64>, limits: &[f64]) -> f64 {
        let Some(rest) = &self.rest else {
            return 0.0;
        };
        let (mut ru, mut rvel) = (r.clone(), rv.clone());
        for b in &self.modes {
            let q: f64 = b.weights.iter().zip(r.iter()).map(|(w, x)| w * x).sum();
            let v: f64 = b.weights.iter().zip(rv.iter()).map(|(w, x)| w * x).sum();
            ru.axpy(-q, &b.shape, 1.0);
            rvel.axpy(-v, &b.shape, 1.0);
        }
        let ku = rest.k.mul_vec(ru.as_slice());
        let strain: f64 = ku.iter().zip(ru.iter()).map(|(a, b)| a * b).sum();
        let kinetic: f64 = rvel.iter().zip(&rest.mass).map(|(v, m)| m * v * v).sum();
        let energy2 = (strain + kinetic).max(0.0); // 2 E_rest
        rest.compliance
            .iter()
            .zip(limits)
            .map(|(c, fs)| (c * energy2).sqrt() / fs)
            .fold(0.0, f64::max)
    }

    /// The modes asked for, if this is a basis of the lowest modes that can still grow.
    pub fn growable(&self) -> Option<usize> {
        self.rest.as_ref().filter(|r| !r.complete).map(|r| r.count)
    }
}
