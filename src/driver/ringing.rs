//! Residual vibration carried across a quasi-static phase.
//!
//! A dynamic window ends once every joint has re-stuck and the kinetic energy has decayed
//! (or the window reached its maximum length), but a lightly damped truss keeps ringing in
//! its low modes for seconds, and that ringing moves the next breakaway (the holding
//! force oscillates about its quasi-static value). While every joint is stuck the
//! structure is linear, so the residual motion (the scene's state minus the quasi-static
//! state at the end of the window) is carried as a superposition of the stuck structure's
//! damped modes: mass-normalised modes of the quasi-static stiffness (penalty anchors
//! included) with the lumped masses, modal damping `phi^T C phi` from the members' and
//! suspensions' dampers, and each mode's eigenvalue mapped through the scene's backward
//! Euler substep (`z = 1 / (1 - h s)`, so the carried ringing decays and detunes exactly
//! as rapier's would). The driver adds the modal holding forces to the quasi-static ones
//! when it searches the next breakaway and places the scene with the modal displacement
//! and velocity at the next window's start.
//!
//! Modes that the substep damps by more than half per substep (the stiff anchor and
//! lateral-lock modes: constraints, not vibration) and modes whose holding-force
//! amplitude falls below `tolerance * Fs` at every joint are dropped.

use nalgebra::{Complex, DVector};

use crate::scene::linear::mass_scaled_eigen;

use super::quasi_static::{QsMatrix, QuasiStatic};

mod lowest;

/// One carried mode.
#[derive(Clone, Debug)]
struct Mode {
    /// Mass-normalised shape (per DOF).
    shape: DVector<f64>,
    /// Decay rate (1/s).
    sigma: f64,
    /// Damped angular frequency (rad/s).
    omega: f64,
    /// Coordinate and rate at `t0`.
    q0: f64,
    v0: f64,
    /// Holding force of each joint per unit coordinate (N).
    gains: Vec<f64>,
}

impl Mode {
    /// Coordinate and rate at `tau` after `t0`.
    fn at(&self, tau: f64) -> (f64, f64) {
        let (s, w) = (self.sigma, self.omega);
        let e = (-s * tau).exp();
        let (sn, cs) = (w * tau).sin_cos();
        let b = (self.v0 + s * self.q0) / w;
        let q = e * (self.q0 * cs + b * sn);
        let v = e * ((-s * self.q0 + w * b) * cs + (-s * b - w * self.q0) * sn);
        (q, v)
    }

    /// Envelope of the coordinate at `tau` after `t0`.
    fn envelope(&self, tau: f64) -> f64 {
        let b = (self.v0 + self.sigma * self.q0) / self.omega;
        (self.q0.hypot(b)) * (-self.sigma * tau).exp()
    }

    /// Largest `|gain| envelope / Fs` over the joints.
    fn significance(&self, tau: f64, limits: &[f64]) -> f64 {
        let a = self.envelope(tau);
        self.gains
            .iter()
            .zip(limits)
            .map(|(g, fs)| (g * a).abs() / fs)
            .fold(0.0, f64::max)
    }
}

/// One mode of a [`ModalBasis`].
#[derive(Clone, Debug)]
struct BasisMode {
    /// Mass-normalised shape (per DOF).
    shape: DVector<f64>,
    /// Projection weights: the modal coordinate of a residual `r` is `weights . r`.
    weights: Vec<f64>,
    sigma: f64,
    omega: f64,
    gains: Vec<f64>,
}

/// The ringing modes of the stuck structure for one set of taut cables and one substep:
/// what [`Ringing::new`] decomposes a residual into. It depends only on the structure, so
/// the multi-rate driver computes it once per taut set and reuses it at every window end.
#[derive(Clone, Debug)]
pub struct ModalBasis {
    modes: Vec<BasisMode>,
    /// For a basis of the lowest modes only: what the modes left out can add.
    rest: Option<lowest::RestBound>,
}

impl ModalBasis {
    /// The modes of `qs`'s stuck structure (its current taut set) that ring under a
    /// backward-Euler substep `h`: penalty modes the substep kills (`|z| < 0.5`) and
    /// overdamped modes are left out. All of them, by a dense eigen-decomposition (a
    /// large model's matrices are made dense for it: see [`ModalBasis::lowest`]).
    pub fn new(qs: &QuasiStatic, h: f64) -> Self {
        let mut basis = Self::empty();
        let n = qs.ndof();
        if n == 0 || !(h > 0.0) {
            return basis;
        }
        let (k, c, mass) = qs.dynamics();
        if mass.iter().any(|m| !(*m > 0.0)) {
            return basis; // massless DOFs: no vibration to carry
        }
        let (eig, sq) = mass_scaled_eigen(&k.to_dense(), mass);
        for (m, &lambda) in eig.eigenvalues.iter().enumerate() {
            let y = eig.eigenvectors.column(m);
            let shape = DVector::from_fn(n, |i, _| y[i] / sq[i]);
            let weights = (0..n).map(|i| y[i] * sq[i]).collect();
            basis.push(qs, &c, h, lambda, shape, weights);
        }
        basis
    }

    fn empty() -> Self {
        Self {
            modes: Vec::new(),
            rest: None,
        }
    }

    /// Keep the mode `(lambda, shape)` (mass-normalised; `weights = M shape`) if it rings
    /// under the substep `h` with the damping `c`.
    fn push(
        &mut self,
        qs: &QuasiStatic,
        c: &QsMatrix,
        h: f64,
        lambda: f64,
        shape: DVector<f64>,
        weights: Vec<f64>,
    ) {
        let cm = c.mul(&shape).dot(&shape);
        let w2 = lambda.max(0.0);
        // Continuous root s of s^2 + c s + w^2 = 0 (upper half plane), then the
        // backward-Euler substep's z = 1 / (1 - h s) and s_eff = ln z / h.
        let disc = w2 - 0.25 * cm * cm;
        if !(disc > 0.0) {
            return; // overdamped: decays without ringing
        }
        let s = Complex::new(-0.5 * cm, disc.sqrt());
        let z = Complex::new(1.0, 0.0) / (Complex::new(1.0, 0.0) - s * h);
        if z.norm() < 0.5 {
            return; // a constraint-like mode the substep kills at once
        }
        let s_eff = z.ln() / h;
        if !(s_eff.im > 0.0) {
            return;
        }
        let mut gains = Vec::new();
        qs.shape_forces(&shape, &mut gains);
        self.modes.push(BasisMode {
            weights,
            shape,
            sigma: -s_eff.re,
            omega: s_eff.im,
            gains,
        });
    }

    /// Number of ringing modes.
    pub fn len(&self) -> usize {
        self.modes.len()
    }

    /// Whether no mode rings.
    pub fn is_empty(&self) -> bool {
        self.modes.is_empty()
    }
}

/// The residual vibration of a stuck structure (see the module documentation): what the
/// multi-rate driver carries across a quasi-static phase. Public so that it can be checked
/// against the rapier scene (`tests/ringing.rs`).
#[derive(Clone, Debug)]
pub struct Ringing {
    t0: f64,
    modes: Vec<Mode>,
    limits: Vec<f64>,
    tolerance: f64,
}

impl Ringing {
    /// The ringing of the residual displacement `r` and velocity `rv` (per DOF, the scene's
    /// state minus the quasi-static one) at `t0`, for a scene integrated with substep `h`.
    /// `limits` are the joints' static limits (N).
    pub fn new(
        qs: &QuasiStatic,
        r: &DVector<f64>,
        rv: &DVector<f64>,
        t0: f64,
        h: f64,
        limits: &[f64],
        tolerance: f64,
    ) -> Self {
        Self::from_basis(&ModalBasis::new(qs, h), r, rv, t0, limits, tolerance)
    }

    /// [`Ringing::new`] from the modes of the stuck structure computed once
    /// ([`ModalBasis::new`]): the same ringing, without the eigen-decomposition.
    pub fn from_basis(
        basis: &ModalBasis,
        r: &DVector<f64>,
        rv: &DVector<f64>,
        t0: f64,
        limits: &[f64],
        tolerance: f64,
    ) -> Self {
        let mut ringing = Self {
            t0,
            modes: Vec::new(),
            limits: limits.to_vec(),
            tolerance,
        };
        for b in &basis.modes {
            let q0: f64 = b.weights.iter().zip(r.iter()).map(|(w, x)| w * x).sum();
            let v0: f64 = b.weights.iter().zip(rv.iter()).map(|(w, x)| w * x).sum();
            let mode = Mode {
                shape: b.shape.clone(),
                sigma: b.sigma,
                omega: b.omega,
                q0,
                v0,
                gains: b.gains.clone(),
            };
            if mode.significance(0.0, limits) > tolerance {
                ringing.modes.push(mode);
            }
        }
        ringing
    }

    /// Whether nothing is carried.
    pub fn is_empty(&self) -> bool {
        self.modes.is_empty()
    }

    /// Number of carried modes.
    pub fn len(&self) -> usize {
        self.modes.len()
    }

    /// Damped frequencies of the carried modes (Hz), in decomposition order.
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.modes
            .iter()
            .map(|m| m.omega / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Drop the modes that have become insignificant by `t`.
    pub(crate) fn prune(&mut self, t: f64) {
        let tau = t - self.t0;
        let (limits, tol) = (&self.limits, self.tolerance);
        self.modes.retain(|m| m.significance(tau, limits) > tol);
    }

    /// Add the ringing holding forces at `t >= t0` (N) to `out`.
    pub fn add_forces(&self, t: f64, out: &mut [f64]) {
        self.add_forces_before(t, f64::INFINITY, out);
    }

    /// Add the ringing holding forces at `t` (N) to `out`; before `t0` only the modes that
    /// grow by less than `max_growth` on the way back are included.
    pub(crate) fn add_forces_before(&self, t: f64, max_growth: f64, out: &mut [f64]) {
        let tau = t - self.t0;
        for m in &self.modes {
            if (-m.sigma * tau).exp() > max_growth {
                continue;
            }
            let q = m.at(tau).0;
            for (o, g) in out.iter_mut().zip(&m.gains) {
                *o += g * q;
            }
        }
    }

    /// Upper bound of the ringing holding force of each joint over `[t, inf)` (N).
    pub(crate) fn force_bound(&self, t: f64, out: &mut Vec<f64>) {
        self.bound(t, |_| 1.0, out);
    }

    /// Upper bound of the rate of the ringing holding force of each joint over
    /// `[t, inf)` (N/s).
    pub(crate) fn rate_bound(&self, t: f64, out: &mut Vec<f64>) {
        self.bound(t, |m| m.omega + m.sigma, out);
    }

    /// `sum over modes of |gain| envelope(t) rate(mode)` per joint.
    fn bound(&self, t: f64, rate: impl Fn(&Mode) -> f64, out: &mut Vec<f64>) {
        out.clear();
        out.resize(self.limits.len(), 0.0);
        let tau = (t - self.t0).max(0.0);
        for m in &self.modes {
            let a = m.envelope(tau) * rate(m);
            for (o, g) in out.iter_mut().zip(&m.gains) {
                *o += (g * a).abs();
            }
        }
    }

    /// Shortest period (s) of the carried modes.
    pub(crate) fn shortest_period(&self) -> f64 {
        self.modes
            .iter()
            .map(|m| 2.0 * std::f64::consts::PI / m.omega)
            .fold(f64::INFINITY, f64::min)
    }

    /// Residual displacement and velocity (`n` DOFs, the quasi-static model's) at `t`.
    pub fn state(&self, t: f64, n: usize) -> (DVector<f64>, DVector<f64>) {
        let tau = t - self.t0;
        let (mut u, mut v) = (DVector::zeros(n), DVector::zeros(n));
        for m in &self.modes {
            let (q, qd) = m.at(tau);
            u.axpy(q, &m.shape, 1.0);
            v.axpy(qd, &m.shape, 1.0);
        }
        (u, v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_mode_follows_its_damped_free_vibration() {
        let m = Mode {
            shape: DVector::from_element(1, 1.0),
            sigma: 0.3,
            omega: 7.0,
            q0: 0.2,
            v0: -1.1,
            gains: vec![1.0],
        };
        // Check the ODE q'' + 2 sigma q' + (sigma^2 + omega^2) q = 0 and the start values by
        // finite differences.
        let (q, v) = m.at(0.0);
        assert!((q - 0.2).abs() < 1e-15 && (v + 1.1).abs() < 1e-14);
        let d = 1e-4;
        for tau in [0.1, 0.7, 2.3] {
            let (qm, vm) = m.at(tau - d);
            let (q, v) = m.at(tau);
            let (qp, vp) = m.at(tau + d);
            assert!(((qp - qm) / (2.0 * d) - v).abs() < 1e-6);
            let acc = (vp - vm) / (2.0 * d);
            let res = acc + 2.0 * 0.3 * v + (0.09 + 49.0) * q;
            assert!(res.abs() < 1e-5, "residual {res}");
            assert!(q.abs() <= m.envelope(tau) * (1.0 + 1e-12));
        }
    }
}
