//! Influence coefficients of one taut set: every joint's holding force as an affine
//! function of the channel temperature changes and the joints' slips, so that the
//! breakaway scan evaluates a few dot products per point instead of a solve of the whole
//! structure; and for every cable a bound of how fast its tension (if taut) can change
//! with them, so that the slack check solves the structure only where a cable's tension
//! may have crossed zero.
//!
//! A holding force is a linear functional of the displacements, `F_j = g_j . u - k_j s_j`
//! (`s_j` the slip past the initial one), and `u = K^-1 f(dT, s)` with a load that is
//! affine in the temperatures and slips. So `F_j = w_j . f(dT, s) - k_j s_j` with the
//! adjoint `w_j = K^-1 g_j` (one solve per joint and per cable, with a step of iterative
//! refinement as for the states), and `w_j . f` is summed element by element from the
//! loads' own rows (a member's thermal push, its pretension, a slack cable's removed pull,
//! an anchor's slip load).
//!
//! A cable's full row is not kept: a generated truss has a thermal channel per member, so
//! the rows of all cables would be `cables x channels` (2400 x 4804 on the 300-bay box
//! truss, 92 MB per taut set, and that many multiplications per scan point). Its sum of
//! `|coefficient|` over the channels and its slip coefficients bound the change of its
//! tension: `|dN| <= sum |a| max |d dT| + sum |b_j| |d s_j|`.

use nalgebra::DVector;

use super::seats::SeatRows;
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
    /// Computed at the first slack check that needs them (not during the active-set
    /// iteration, whose intermediate sets only need the joints' rows).
    cables: Option<Vec<CableBound>>,
    /// Each seat's moment and pressing-force rows.
    seats: Vec<SeatRows>,
}

/// How fast a cable's tension can change (module documentation).
#[derive(Clone, Debug)]
struct CableBound {
    /// `sum |dN / d dT_channel|` (N/K).
    per_kelvin: f64,
    /// `|dN / d s_j|` per joint (N/m).
    per_slip: Vec<f64>,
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
            cables: None,
            seats: Vec::new(),
        }
    }

    /// The coefficients of `qs`'s current taut set (`qs` factored).
    pub fn new(qs: &QuasiStatic) -> Self {
        let channels = qs.channels;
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
        Self {
            taut: qs.taut.clone(),
            channels,
            joints,
            cables: None,
            seats: qs.seat_rows(),
        }
    }

    /// Whether the cables' bounds are there.
    pub fn has_cable_bounds(&self) -> bool {
        self.cables.is_some()
    }

    /// Compute the cables' bounds of `qs`'s current taut set (`qs` factored).
    pub fn add_cable_bounds(&mut self, qs: &QuasiStatic) {
        let channels = self.channels;
        let mut cables = Vec::with_capacity(qs.cables.len());
        for c in 0..qs.cables.len() {
            // N = k (e(u) - alpha_l dT) + P0 with e(u) = (u_b - u_a) . axis.
            let cr = qs.cable(c);
            let mut g = DVector::zeros(qs.ndof());
            put(&mut g, cr.b, cr.axis, cr.stiffness);
            put(&mut g, cr.a, cr.axis, -cr.stiffness);
            let mut row = qs.load_coefficients(&qs.refined_solve(g));
            row[1 + cr.channel] -= cr.stiffness * cr.thermal_elongation;
            let (t, sl) = row[1..].split_at(channels);
            cables.push(CableBound {
                per_kelvin: t.iter().map(|a| a.abs()).sum(),
                per_slip: sl.iter().map(|b| b.abs()).collect(),
            });
        }
        self.cables = Some(cables);
    }

    /// The seats' rows.
    pub fn seat_rows(&self) -> &[SeatRows] {
        &self.seats
    }

    /// A row at inputs `x` and slips past the initial ones `s`.
    pub fn evaluate(&self, row: &[f64], x: &[f64], s: &[f64]) -> f64 {
        self.eval(row, x, s)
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

    /// Largest change of cable `c`'s tension (N) for temperature changes that differ by
    /// at most `max_dt` (K) on every channel and slips that differ by `ds`.
    pub fn cable_change_bound(&self, c: usize, max_dt: f64, ds: &[f64]) -> f64 {
        let Some(b) = self.cables.as_ref().map(|b| &b[c]) else {
            return f64::INFINITY;
        };
        b.per_kelvin * max_dt
            + b.per_slip
                .iter()
                .zip(ds)
                .map(|(a, d)| a * d.abs())
                .sum::<f64>()
    }
}

impl QuasiStatic {
    /// `w . f(dT, s)` as coefficients `[constant, per channel..., per slip...]`: the same
    /// load rows as [`QuasiStatic::solve`] assembles, dotted with `w`.
    pub(super) fn load_coefficients(&self, w: &DVector<f64>) -> Vec<f64> {
        let channels = self.channels;
        let mut row = vec![0.0; 1 + channels + self.slip_count()];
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
        for c in self.assembly.couplings() {
            let Some(k) = c.stiffness else { continue };
            let wg: f64 = c.terms.iter().map(|&(d, g)| g * w[d]).sum();
            for &(input, r) in &c.rest {
                row[1 + input] += k * r * wg;
            }
        }
        let nj = self.joints.len();
        for (r, h) in self.seat_rows.iter().enumerate() {
            let c = &self.assembly.couplings()[h.coupling];
            let wg: f64 = c.terms.iter().map(|&(d, g)| g * w[d]).sum();
            row[1 + channels + nj + r] += h.stiffness * wg;
        }
        row
    }
}
