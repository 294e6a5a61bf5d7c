//! Symmetric variable-band (skyline / envelope) matrices and their Cholesky factor.
//!
//! Truss stiffness and mass matrices in a bandwidth-reducing node order have a narrow
//! envelope, so an envelope Cholesky factorisation costs O(n b^2) and a solve O(n b).

/// A symmetric matrix stored by rows of its lower envelope: row `i` holds columns
/// `first[i]..=i` contiguously.
#[derive(Clone, Debug, PartialEq)]
pub struct SkylineMatrix {
    first: Vec<usize>,
    start: Vec<usize>,
    data: Vec<f64>,
}

/// Why a factorisation failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotPositiveDefinite {
    /// The equation whose pivot vanished.
    pub equation: usize,
    /// The pivot relative to the original diagonal.
    pub relative_pivot: f64,
}

impl SkylineMatrix {
    /// A zero matrix with the given first column of every row (`first[i] <= i`).
    pub fn new(first: Vec<usize>) -> Self {
        let mut start = Vec::with_capacity(first.len() + 1);
        let mut off = 0;
        for (i, &f) in first.iter().enumerate() {
            start.push(off);
            off += i + 1 - f.min(i);
        }
        start.push(off);
        let first = first.iter().enumerate().map(|(i, &f)| f.min(i)).collect();
        Self {
            first,
            start,
            data: vec![0.0; off],
        }
    }

    /// Order of the matrix.
    pub fn dim(&self) -> usize {
        self.first.len()
    }

    /// Number of stored entries.
    pub fn stored(&self) -> usize {
        self.data.len()
    }

    /// Add `v` to entry (i, j) (and by symmetry (j, i)). Panics if outside the envelope,
    /// which is a programming error (the envelope is computed from the same connectivity).
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        let (r, c) = if i >= j { (i, j) } else { (j, i) };
        let f = self.first[r];
        assert!(c >= f, "entry ({r}, {c}) outside the envelope");
        self.data[self.start[r] + c - f] += v;
    }

    /// Entry (i, j), zero outside the envelope.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let (r, c) = if i >= j { (i, j) } else { (j, i) };
        let f = self.first[r];
        if c < f {
            0.0
        } else {
            self.data[self.start[r] + c - f]
        }
    }

    /// y = A x.
    pub fn mul_vec(&self, x: &[f64]) -> Vec<f64> {
        let n = self.dim();
        let mut y = vec![0.0; n];
        for i in 0..n {
            let f = self.first[i];
            let row = &self.data[self.start[i]..self.start[i + 1]];
            let mut s = 0.0;
            for (k, &a) in row.iter().enumerate() {
                let j = f + k;
                s += a * x[j];
                if j != i {
                    y[j] += a * x[i];
                }
            }
            y[i] += s;
        }
        y
    }

    /// Multiply every entry by `alpha`.
    pub fn scale(&mut self, alpha: f64) {
        self.data.iter_mut().for_each(|v| *v *= alpha);
    }

    /// A copy with `alpha * other` added (same envelope required).
    pub fn add_scaled(&self, alpha: f64, other: &SkylineMatrix) -> SkylineMatrix {
        assert_eq!(self.first, other.first, "envelopes differ");
        let mut out = self.clone();
        for (a, b) in out.data.iter_mut().zip(&other.data) {
            *a += alpha * b;
        }
        out
    }

    /// Dense copy (for small problems and tests).
    pub fn to_dense(&self) -> nalgebra::DMatrix<f64> {
        let n = self.dim();
        let mut d = nalgebra::DMatrix::zeros(n, n);
        for i in 0..n {
            for j in self.first[i]..=i {
                let v = self.get(i, j);
                d[(i, j)] = v;
                d[(j, i)] = v;
            }
        }
        d
    }

    /// Cholesky factor A = L L^T in the same envelope. A pivot below
    /// `tolerance * A_ii` is reported as a singularity.
    pub fn cholesky(&self, tolerance: f64) -> Result<SkylineCholesky, NotPositiveDefinite> {
        let n = self.dim();
        let mut l = self.data.clone();
        for i in 0..n {
            let fi = self.first[i];
            let si = self.start[i];
            for j in fi..i {
                let fj = self.first[j];
                let sj = self.start[j];
                let k0 = fi.max(fj);
                let mut s = l[si + j - fi];
                let a = &l[si + k0 - fi..si + j - fi];
                let b = &l[sj + k0 - fj..sj + j - fj];
                s -= dot(a, b);
                let djj = l[sj + j - fj];
                l[si + j - fi] = s / djj;
            }
            let row = &l[si..si + i - fi];
            let d = l[si + i - fi] - dot(row, row);
            let orig = self.data[si + i - fi].abs().max(f64::MIN_POSITIVE);
            if d.is_nan() || d <= tolerance * orig || !d.is_finite() {
                return Err(NotPositiveDefinite {
                    equation: i,
                    relative_pivot: d / orig,
                });
            }
            l[si + i - fi] = d.sqrt();
        }
        Ok(SkylineCholesky {
            first: self.first.clone(),
            start: self.start.clone(),
            data: l,
        })
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut s0 = 0.0;
    let mut s1 = 0.0;
    let mut s2 = 0.0;
    let mut s3 = 0.0;
    let n = a.len().min(b.len());
    let chunks = n / 4;
    for c in 0..chunks {
        let k = 4 * c;
        s0 += a[k] * b[k];
        s1 += a[k + 1] * b[k + 1];
        s2 += a[k + 2] * b[k + 2];
        s3 += a[k + 3] * b[k + 3];
    }
    for k in 4 * chunks..n {
        s0 += a[k] * b[k];
    }
    (s0 + s1) + (s2 + s3)
}

/// The Cholesky factor of a [`SkylineMatrix`].
#[derive(Clone, Debug, PartialEq)]
pub struct SkylineCholesky {
    first: Vec<usize>,
    start: Vec<usize>,
    data: Vec<f64>,
}

impl SkylineCholesky {
    /// Order of the factor.
    pub fn dim(&self) -> usize {
        self.first.len()
    }

    /// Solve A x = b in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        let n = self.dim();
        // L y = b
        for i in 0..n {
            let f = self.first[i];
            let s = self.start[i];
            let row = &self.data[s..s + i - f];
            let v = b[i] - dot(row, &b[f..i]);
            b[i] = v / self.data[s + i - f];
        }
        // L^T x = y
        for i in (0..n).rev() {
            let f = self.first[i];
            let s = self.start[i];
            b[i] /= self.data[s + i - f];
            let xi = b[i];
            for (k, &a) in self.data[s..s + i - f].iter().enumerate() {
                b[f + k] -= a * xi;
            }
        }
    }

    /// Solve A x = b.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let mut x = b.to_vec();
        self.solve_in_place(&mut x);
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_banded_spd_system() {
        let n = 7;
        let first: Vec<usize> = (0..n).map(|i: usize| i.saturating_sub(2)).collect();
        let mut a = SkylineMatrix::new(first);
        for i in 0..n {
            a.add(i, i, 6.0 + i as f64);
            if i >= 1 {
                a.add(i, i - 1, -1.5);
            }
            if i >= 2 {
                a.add(i, i - 2, 0.5);
            }
        }
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let b = a.mul_vec(&x);
        let dense = a.to_dense();
        let bd = &dense * nalgebra::DVector::from_vec(x.clone());
        for i in 0..n {
            assert!((bd[i] - b[i]).abs() < 1e-12);
        }
        let c = a.cholesky(1e-12).unwrap();
        let y = c.solve(&b);
        for i in 0..n {
            assert!((y[i] - x[i]).abs() < 1e-12, "{i}: {} vs {}", y[i], x[i]);
        }
    }

    #[test]
    fn reports_a_singular_pivot() {
        let mut a = SkylineMatrix::new(vec![0, 0]);
        a.add(0, 0, 1.0);
        a.add(1, 1, 1.0);
        a.add(1, 0, 1.0);
        let e = a.cholesky(1e-12).unwrap_err();
        assert_eq!(e.equation, 1);
    }
}
