//! Influence coefficients of one taut set: every joint's holding force and every cable's
//! tension (if taut) as an affine function of the channel temperature changes and the
//! joints' slips, so that the breakaway scan evaluates a few dot products per point
//! instead of a solve of the whole structure.
//!
//! A holding force is a linear functional of the displacements, `F_j = g_j . u - k_j s_j`
//! (`s_j` the slip past the initial one), and `u = K^-1 f(dT, s)` with a load that is
//! affine in the temperatures and slips. So `F_j = w_j . f(dT, s) - k_j s_j` with the
//! adjoint `w_j = K^-1 g_j` (one solve per joint and per cable, with a step of iterative
//! refinement as for the states), and `w_j . f` is summed element by element from the
//! loads' own rows (a member's thermal push, its pretension, a slack cable's removed pull,
//! an anchor's slip load).

use nalgebra::DVector;

use super::QuasiStatic;
use crate::scene::linear::block;

/// The influence coefficients (see the module documentation). Coefficients are laid out
/// per output: `[constant, per channel..., per slip...]`.
#[derive(Clone, Debug)]
pub(super) struct Influence {
    /// The taut set they are for.
    pub taut: Vec<bool>,
    channels: usize,
    joints: Vec<Vec<f64>>,
    cables: Vec<Vec<f64>>,
}

/// `(w_b - w_a) . u`: the work of a unit axial push between blocks `a` and `b`.
fn push(w: &DVector<f64>, a: Option<usize>, b: Option<usize>, u: [f64; 3]) -> f64 {
    let (wa, wb) = (block(w, a), block(w, b));
    (0..3).map(|p| (wb[p] - wa[p]) * u[p]).sum()
}

/// Put `v` on the three DOFs of block `d` along `u`, scaled by `s`.
fn put(g: &mut DVector<f64>, d: Option<usize>, u: [f64; 3], s: f64) {
    if let Some(d) = d {
        for p in 0..3 {
            g[d + p] += s * u[p];
        }
    }
}

impl Influence {
    /// No coefficients (before the first factorisation).
    pub fn empty() -> Self {
        Self {
            taut: Vec::new(),
            channels: 0,
            joints: Vec::new(),
            cables: Vec::new(),
        }
    }

    /// The coefficients of `qs`'s current taut set (`qs` factored).
    pub fn new(qs: &QuasiStatic) -> Self {
        let channels = qs.thermal.ncols();
        let nj = qs.joints.len();
        let mut joints = Vec::with_capacity(nj);
        for j in &qs.joints {
            // F = k (rel(u) - s): rel(u) = (u_pin - u_slider) . axis.
            let mut g = DVector::zeros(qs.ndof());
            put(&mut g, j.dofs.pin, j.dofs.axis, j.stiffness);
            put(&mut g, j.dofs.slider, j.dofs.axis, -j.stiffness);
            joints.push(qs.load_coefficients(&qs.refined_solve(g)));
        }
        for (k, (row, j)) in joints.iter_mut().zip(&qs.joints).enumerate() {
            row[1 + channels + k] -= j.stiffness;
        }
        let mut cables = Vec::with_capacity(qs.cables.len());
        for c in 0..qs.cables.len() {
            // N = k (e(u) - alpha_l dT) + P0 with e(u) = (u_b - u_a) . axis.
            let cr = qs.cable(c);
            let mut g = DVector::zeros(qs.ndof());
            put(&mut g, cr.b, cr.axis, cr.stiffness);
            put(&mut g, cr.a, cr.axis, -cr.stiffness);
            let mut row = qs.load_coefficients(&qs.refined_solve(g));
            row[0] += cr.pretension;
            row[1 + cr.channel] -= cr.stiffness * cr.thermal_elongation;
            cables.push(row);
        }
        Self {
            taut: qs.taut.clone(),
            channels,
            joints,
            cables,
        }
    }

    fn eval(&self, row: &[f64], delta_t: &[f64], s: &[f64]) -> f64 {
        let (c, rest) = row.split_at(1);
        let (ch, sl) = rest.split_at(self.channels);
        let t: f64 = ch.iter().zip(delta_t).map(|(a, x)| a * x).sum();
        let d: f64 = sl.iter().zip(s).map(|(a, x)| a * x).sum();
        c[0] + t + d
    }

    /// Holding force of each joint (N) at `delta_t` with slips past the initial ones `s`.
    pub fn joint_forces(&self, delta_t: &[f64], s: &[f64], out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.joints.iter().map(|r| self.eval(r, delta_t, s)));
    }

    /// Tension of cable `c` if it were taut (N).
    pub fn cable_tension(&self, c: usize, delta_t: &[f64], s: &[f64]) -> f64 {
        self.eval(&self.cables[c], delta_t, s)
    }
}

impl QuasiStatic {
    /// `w . f(dT, s)` as coefficients `[constant, per channel..., per slip...]`: the same
    /// load rows as [`QuasiStatic::solve`] assembles, dotted with `w`.
    fn load_coefficients(&self, w: &DVector<f64>) -> Vec<f64> {
        let channels = self.thermal.ncols();
        let mut row = vec![0.0; 1 + channels + self.joints.len()];
        for m in self.assembly.members() {
            let n_per_k = m.stiffness * m.thermal_elongation;
            row[1 + m.channel] += n_per_k * push(w, m.a, m.b, m.axis);
            row[0] += m.pretension * push(w, m.b, m.a, m.axis);
        }
        for (c, &taut) in self.taut.iter().enumerate() {
            if taut {
                continue;
            }
            let cr = self.cable(c);
            let pull = push(w, cr.b, cr.a, cr.axis);
            row[1 + cr.channel] += cr.stiffness * cr.thermal_elongation * pull;
            row[0] -= cr.pretension * pull;
        }
        for (k, j) in self.joints.iter().enumerate() {
            row[1 + channels + k] += j.stiffness * push(w, j.dofs.slider, j.dofs.pin, j.dofs.axis);
        }
        row
    }
}
