//! The conduction Laplacian of a network in a bandwidth-reducing node order (reverse
//! Cuthill-McKee), stored as a skyline matrix: the Newton systems `h L + D` of the
//! implicit schemes are factored by an envelope Cholesky in O(n b^2) instead of a dense
//! one in O(n^3) (a truss's network is a chain of members and fittings).

use std::collections::VecDeque;

use nalgebra::DVector;

use crate::fe::{SkylineCholesky, SkylineMatrix};

/// The Laplacian `L` (W/K) in the permuted order.
#[derive(Clone, Debug)]
pub(crate) struct Conduction {
    /// `order[k]` is the network node at position `k`.
    order: Vec<usize>,
    laplacian: SkylineMatrix,
}

/// Reverse Cuthill-McKee order of a graph (each component from a node of least degree).
fn rcm(adj: &[Vec<usize>]) -> Vec<usize> {
    let n = adj.len();
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    let mut by_degree: Vec<usize> = (0..n).collect();
    by_degree.sort_by_key(|&i| (adj[i].len(), i));
    for &root in &by_degree {
        if seen[root] {
            continue;
        }
        seen[root] = true;
        let mut queue = VecDeque::from([root]);
        while let Some(i) = queue.pop_front() {
            order.push(i);
            let mut next: Vec<usize> = adj[i].iter().copied().filter(|&j| !seen[j]).collect();
            next.sort_by_key(|&j| (adj[j].len(), j));
            next.dedup();
            for j in next {
                if !seen[j] {
                    seen[j] = true;
                    queue.push_back(j);
                }
            }
        }
    }
    order.reverse();
    order
}

impl Conduction {
    /// The Laplacian of `n` nodes joined by conductances `(a, b, g)`.
    pub fn new(n: usize, conductances: impl Iterator<Item = (usize, usize, f64)> + Clone) -> Self {
        let mut adj = vec![Vec::new(); n];
        for (a, b, _) in conductances.clone() {
            if a != b {
                adj[a].push(b);
                adj[b].push(a);
            }
        }
        let order = rcm(&adj);
        let mut pos = vec![0; n];
        for (k, &i) in order.iter().enumerate() {
            pos[i] = k;
        }
        let mut first: Vec<usize> = (0..n).collect();
        for (a, b, _) in conductances.clone() {
            let (pa, pb) = (pos[a], pos[b]);
            let (r, c) = (pa.max(pb), pa.min(pb));
            first[r] = first[r].min(c);
        }
        let mut laplacian = SkylineMatrix::new(first);
        for (a, b, g) in conductances {
            let (pa, pb) = (pos[a], pos[b]);
            laplacian.add(pa, pa, g);
            laplacian.add(pb, pb, g);
            if pa != pb {
                laplacian.add(pa, pb, -g);
            }
        }
        Self { order, laplacian }
    }

    /// `L T` (W) in the network's node order.
    pub fn apply(&self, temps: &DVector<f64>) -> DVector<f64> {
        let x: Vec<f64> = self.order.iter().map(|&i| temps[i]).collect();
        let y = self.laplacian.mul_vec(&x);
        let mut out = DVector::zeros(temps.len());
        for (k, &i) in self.order.iter().enumerate() {
            out[i] = y[k];
        }
        out
    }

    /// The factor of `h L + diag(d)` (`d` in the network's node order), or `None` if it is
    /// not positive definite.
    pub fn factor(&self, h: f64, d: &DVector<f64>) -> Option<SkylineCholesky> {
        let mut jac = self.laplacian.clone();
        jac.scale(h);
        for (k, &i) in self.order.iter().enumerate() {
            jac.add(k, k, d[i]);
        }
        jac.cholesky(1e-14).ok()
    }

    /// Solve with a factor from [`Conduction::factor`] (network node order in and out).
    pub fn solve(&self, chol: &SkylineCholesky, r: &DVector<f64>) -> DVector<f64> {
        let mut x: Vec<f64> = self.order.iter().map(|&i| r[i]).collect();
        chol.solve_in_place(&mut x);
        let mut out = DVector::zeros(r.len());
        for (k, &i) in self.order.iter().enumerate() {
            out[i] = x[k];
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skyline_newton_system_matches_the_dense_one() {
        // A ring of 7 nodes with a chord: not banded in the given numbering.
        let edges: Vec<(usize, usize, f64)> = (0..7)
            .map(|i| (i, (i + 1) % 7, 1.0 + i as f64))
            .chain([(0, 4, 0.5)])
            .collect();
        let c = Conduction::new(7, edges.iter().copied());
        let mut dense = nalgebra::DMatrix::<f64>::zeros(7, 7);
        for &(a, b, g) in &edges {
            dense[(a, a)] += g;
            dense[(b, b)] += g;
            dense[(a, b)] -= g;
            dense[(b, a)] -= g;
        }
        let t = DVector::from_fn(7, |i, _| 250.0 + 3.0 * i as f64);
        assert!((c.apply(&t) - &dense * &t).amax() < 1e-12);
        let d = DVector::from_fn(7, |i, _| 0.1 + 0.01 * i as f64);
        let chol = c.factor(2.0, &d).unwrap();
        let x = c.solve(&chol, &t);
        let mut jac = dense * 2.0;
        for i in 0..7 {
            jac[(i, i)] += d[i];
        }
        assert!((&jac * &x - &t).amax() < 1e-9 * t.amax());
    }
}
