//! Assembly of the linear system of each phase (stuck / slipping) from the full mass,
//! damping and stiffness matrices of a creak element and its attached structure.
//!
//! Full coordinates are `r = [x1 (pin), x2 (slider), structure...]`. The inputs are
//! `w = [x1t, x2t, dx, F]` (thermal displacements, the stuck offset, the slip force),
//! entering the equations as `M r'' + C r' + K r = E w`. Stuck, `x1 = u + dx, x2 = u`;
//! a massless element's coordinates are condensed out statically. Every observable is a
//! linear map of the phase state `z = [rho; rho']` and the inputs with their first two
//! derivatives ([`Lin`]).

use nalgebra::{DMatrix, DVector};

use super::error::RomError;
use super::modal::{Modal, Output, NI};

/// A linear map `y = Z z + W0 w + W1 w' + W2 w''` (one row per output).
#[derive(Clone, Debug)]
pub(crate) struct Lin {
    pub z: DMatrix<f64>,
    pub w: [DMatrix<f64>; 3],
}

impl Lin {
    fn zeros(rows: usize, nz: usize) -> Self {
        Self {
            z: DMatrix::zeros(rows, nz),
            w: [
                DMatrix::zeros(rows, NI),
                DMatrix::zeros(rows, NI),
                DMatrix::zeros(rows, NI),
            ],
        }
    }

    /// `m * self`.
    fn left(&self, m: &DMatrix<f64>) -> Self {
        Self {
            z: m * &self.z,
            w: [m * &self.w[0], m * &self.w[1], m * &self.w[2]],
        }
    }

    fn add(&self, o: &Lin, scale: f64) -> Self {
        Self {
            z: &self.z + &o.z * scale,
            w: [
                &self.w[0] + &o.w[0] * scale,
                &self.w[1] + &o.w[1] * scale,
                &self.w[2] + &o.w[2] * scale,
            ],
        }
    }

    fn row(&self, i: usize) -> Self {
        Self {
            z: self.z.rows(i, 1).into_owned(),
            w: [
                self.w[0].rows(i, 1).into_owned(),
                self.w[1].rows(i, 1).into_owned(),
                self.w[2].rows(i, 1).into_owned(),
            ],
        }
    }

    /// Time derivative along `z' = A z + B w`.
    fn derivative(&self, a: &DMatrix<f64>, b: &DMatrix<f64>) -> Self {
        debug_assert!(self.w[2].iter().all(|&x| x == 0.0));
        Self {
            z: &self.z * a,
            w: [&self.z * b, self.w[0].clone(), self.w[1].clone()],
        }
    }

    /// Evaluate row-wise.
    pub fn eval(&self, z: &DVector<f64>, w: &[[f64; NI]; 3]) -> DVector<f64> {
        let mut y = &self.z * z;
        for (m, wd) in self.w.iter().zip(w) {
            for (i, &x) in wd.iter().enumerate() {
                if x != 0.0 {
                    y += m.column(i) * x;
                }
            }
        }
        y
    }

    /// Row 0 as an [`Output`].
    fn output(&self, modal: &Modal) -> Output {
        let mut lw = [[0.0; NI]; 3];
        for (d, row) in lw.iter_mut().enumerate() {
            for (i, v) in row.iter_mut().enumerate() {
                *v = self.w[d][(0, i)];
            }
        }
        Output::new(self.z.row(0).transpose(), lw, modal)
    }
}

/// The full (unreduced) linear model.
#[derive(Clone, Debug)]
pub(crate) struct FullSystem {
    pub m: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub k: DMatrix<f64>,
    /// Input matrix (`n x NI`).
    pub e: DMatrix<f64>,
    pub k1: f64,
    pub k2: f64,
    pub m1: f64,
    pub m2: f64,
    /// Pin and slider are massless (static element).
    pub massless: bool,
    /// Attachment row: the structure's displacement at the joint is `attach . r`.
    pub attach: Option<DVector<f64>>,
}

/// Which phase a [`PhaseSystem`] describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum PhaseKind {
    Stick,
    Slip,
}

impl PhaseKind {
    fn name(self) -> &'static str {
        match self {
            PhaseKind::Stick => "stick",
            PhaseKind::Slip => "slip",
        }
    }
}

/// Observables of a phase (each a scalar output).
#[derive(Clone, Debug)]
pub(crate) struct Observables {
    pub dx: Output,
    pub dx_dot: Output,
    /// The force the interface would need to stay (or get) stuck.
    pub hold: Output,
}

/// Output pairs whose products are the powers: thermal work `sum gain * a * b` and
/// damping dissipation `sum a * b`.
#[derive(Clone, Debug)]
pub(crate) struct PowerOutputs {
    /// `(x_it - x_i, x_it', k_i)`.
    pub thermal: Vec<(Output, Output, f64)>,
    /// `(r_i', (C r')_i)` for the damped rows.
    pub damping: Vec<(Output, Output)>,
}

/// One phase's reduced linear system with its outputs.
#[derive(Clone, Debug)]
pub(crate) struct PhaseSystem {
    pub modal: Modal,
    /// Full coordinates, velocities, accelerations.
    pub r: Lin,
    pub rd: Lin,
    pub rdd: Lin,
    /// Interface force actually carried.
    pub force: Lin,
    pub obs: Observables,
    pub power: PowerOutputs,
    /// Full positions / velocities to phase state: `z = [Pp r; Pv r']`.
    pub from_pos: DMatrix<f64>,
    pub from_vel: DMatrix<f64>,
    /// Massive reduced coordinates' count.
    pub nm: usize,
    /// `K~^-1 E~` for static equilibrium (nm x NI).
    pub static_gain: DMatrix<f64>,
}

fn invalid(message: impl Into<String>) -> RomError {
    RomError::Invalid {
        message: message.into(),
    }
}

fn select(m: &DMatrix<f64>, rows: &[usize], cols: &[usize]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), cols.len(), |i, j| m[(rows[i], cols[j])])
}

/// A one-row map with `scale` on input column `col` of the inputs' values.
fn unit_input(nz: usize, col: usize, scale: f64) -> Lin {
    let mut l = Lin::zeros(1, nz);
    l.w[0][(0, col)] = scale;
    l
}

/// The constraint transform of a phase, `r = T rho + t dx`: stuck, the pin and slider
/// move together (one coordinate fewer) and `dx` enters as an input; slipping, identity.
fn constraint_transform(kind: PhaseKind, n: usize) -> (DMatrix<f64>, DVector<f64>) {
    match kind {
        PhaseKind::Stick => {
            let mut t = DMatrix::zeros(n, n - 1);
            t[(0, 0)] = 1.0;
            t[(1, 0)] = 1.0;
            for i in 2..n {
                t[(i, i - 1)] = 1.0;
            }
            let mut tdx = DVector::zeros(n);
            tdx[0] = 1.0;
            (t, tdx)
        }
        PhaseKind::Slip => (DMatrix::identity(n, n), DVector::zeros(n)),
    }
}

/// The holding force a stuck interface would carry, as a map of the phase state and
/// inputs: the interface force while stuck; while slipping, the force that would hold the
/// pin and slider together (from the stuck phase's force map for a massless element).
#[allow(clippy::too_many_arguments)]
fn hold_force(
    kind: PhaseKind,
    full: &FullSystem,
    stick_force: Option<&Lin>,
    r: &Lin,
    r1: &Lin,
    r2: &Lin,
    force: &Lin,
    nz: usize,
) -> Result<Lin, RomError> {
    Ok(match kind {
        PhaseKind::Stick => force.clone(),
        PhaseKind::Slip if full.massless => {
            let sf = stick_force.ok_or_else(|| invalid("internal: stuck force map missing"))?;
            let dx = r.row(0).add(&r.row(1), -1.0);
            let coef = sf.w[0][(0, 2)];
            let mut h = sf.clone();
            for d in 0..3 {
                h.w[d][(0, 2)] = 0.0;
            }
            if h.z.ncols() != nz {
                return Err(invalid("internal: phase state mismatch"));
            }
            h.add(&dx, coef)
        }
        PhaseKind::Slip => {
            let tot = full.m1 + full.m2;
            let mut h = r1.clone();
            h.z *= full.m2 / tot;
            for d in 0..3 {
                h.w[d] *= full.m2 / tot;
            }
            h.add(r2, -full.m1 / tot)
        }
    })
}

/// The outputs the energy balance needs: each spring's thermal elongation and its rate,
/// and each damped coordinate's velocity with its damping force.
fn power_outputs(full: &FullSystem, r: &Lin, rd: &Lin, modal: &Modal, nz: usize) -> PowerOutputs {
    let n = full.m.nrows();
    let mut thermal = Vec::new();
    for (i, k) in [(0usize, full.k1), (1, full.k2)] {
        let rel = unit_input(nz, i, 1.0).add(&r.row(i), -1.0);
        let mut rate = Lin::zeros(1, nz);
        rate.w[1][(0, i)] = 1.0;
        thermal.push((rel.output(modal), rate.output(modal), k));
    }
    let crd = rd.left(&full.c);
    let damping = (0..n)
        .filter(|&i| full.c.row(i).iter().any(|&x| x != 0.0))
        .map(|i| (rd.row(i).output(modal), crd.row(i).output(modal)))
        .collect();
    PowerOutputs { thermal, damping }
}

/// The maps from full positions and velocities to the phase's dynamic coordinates
/// (stuck: the slider's position and the momentum-weighted common velocity).
fn state_projection(
    kind: PhaseKind,
    full: &FullSystem,
    nr: usize,
    idxm: &[usize],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = full.m.nrows();
    let mut pp = DMatrix::zeros(nr, n);
    let mut pv = DMatrix::zeros(nr, n);
    match kind {
        PhaseKind::Stick => {
            pp[(0, 1)] = 1.0;
            let tot = full.m1 + full.m2;
            if tot > 0.0 {
                pv[(0, 0)] = full.m1 / tot;
                pv[(0, 1)] = full.m2 / tot;
            }
            for i in 1..nr {
                pp[(i, i + 1)] = 1.0;
                pv[(i, i + 1)] = 1.0;
            }
        }
        PhaseKind::Slip => {
            pp = DMatrix::identity(n, n);
            pv = DMatrix::identity(n, n);
        }
    }
    let from_pos = select(&pp, idxm, &(0..n).collect::<Vec<_>>());
    let from_vel = select(&pv, idxm, &(0..n).collect::<Vec<_>>());
    (from_pos, from_vel)
}

impl PhaseSystem {
    /// Build the phase `kind` of `full`; the slip phase of a massless element needs the
    /// stuck phase's force map (`stick_force`).
    pub fn build(
        full: &FullSystem,
        kind: PhaseKind,
        stick_force: Option<&Lin>,
    ) -> Result<Self, RomError> {
        let n = full.m.nrows();
        let name = kind.name();
        // Constraint transform r = T rho + t dx.
        let (t_mat, t_dx) = constraint_transform(kind, n);
        let tt = t_mat.transpose();
        let mr = &tt * &full.m * &t_mat;
        let cr = &tt * &full.c * &t_mat;
        let kr = &tt * &full.k * &t_mat;
        let mut er = &tt * &full.e;
        if kind == PhaseKind::Stick {
            let col = -(&tt * &full.k * &t_dx);
            er.set_column(2, &col);
        }
        let nr = mr.nrows();
        let idx0: Vec<usize> = match (full.massless, kind) {
            (true, PhaseKind::Stick) => vec![0],
            (true, PhaseKind::Slip) => vec![0, 1],
            (false, _) => vec![],
        };
        let idxm: Vec<usize> = (0..nr).filter(|i| !idx0.contains(i)).collect();
        let nm = idxm.len();
        for &i in &idx0 {
            for j in 0..nr {
                if mr[(i, j)] != 0.0 || cr[(i, j)] != 0.0 || cr[(j, i)] != 0.0 {
                    return Err(invalid(
                        "a static (massless) element cannot carry mass or damping on the pin or slider, \
                         nor be coupled to the structure through a damper",
                    ));
                }
            }
        }
        let all: Vec<usize> = (0..NI).collect();
        let k00 = select(&kr, &idx0, &idx0);
        let k0m = select(&kr, &idx0, &idxm);
        let km0 = select(&kr, &idxm, &idx0);
        let kmm = select(&kr, &idxm, &idxm);
        let e0 = select(&er, &idx0, &all);
        let em = select(&er, &idxm, &all);
        let s = if idx0.is_empty() {
            DMatrix::zeros(0, 0)
        } else {
            k00.clone()
                .try_inverse()
                .ok_or_else(|| invalid("singular stiffness of the massless element"))?
        };
        let kt = &kmm - &km0 * &s * &k0m;
        let et = &em - &km0 * &s * &e0;
        let mm = select(&mr, &idxm, &idxm);
        let cm = select(&cr, &idxm, &idxm);
        let minv = if nm == 0 {
            DMatrix::zeros(0, 0)
        } else {
            mm.clone()
                .cholesky()
                .ok_or_else(|| {
                    invalid(format!(
                        "mass matrix of the {name} phase is not positive definite"
                    ))
                })?
                .inverse()
        };
        let nz = 2 * nm;
        let mut a = DMatrix::zeros(nz, nz);
        let mut b = DMatrix::zeros(nz, NI);
        if nm > 0 {
            a.view_mut((0, nm), (nm, nm))
                .copy_from(&DMatrix::identity(nm, nm));
            a.view_mut((nm, 0), (nm, nm)).copy_from(&(-(&minv * &kt)));
            a.view_mut((nm, nm), (nm, nm)).copy_from(&(-(&minv * &cm)));
            b.view_mut((nm, 0), (nm, NI)).copy_from(&(&minv * &et));
        }
        let modal = Modal::new(&a, &b, name)?;
        // rho (nr rows).
        let mut rho = Lin::zeros(nr, nz);
        for (k, &i) in idxm.iter().enumerate() {
            rho.z[(i, k)] = 1.0;
        }
        if !idx0.is_empty() {
            let zpart = -(&s * &k0m);
            let wpart = &s * &e0;
            for (k, &i) in idx0.iter().enumerate() {
                for j in 0..nm {
                    rho.z[(i, j)] = zpart[(k, j)];
                }
                for j in 0..NI {
                    rho.w[0][(i, j)] = wpart[(k, j)];
                }
            }
        }
        let mut r = rho.left(&t_mat);
        for i in 0..n {
            r.w[0][(i, 2)] += t_dx[i];
        }
        let rd = r.derivative(&a, &b);
        let rdd = rd.derivative(&a, &b);
        let pin = |l: &Lin| l.row(0);
        let unit = |col: usize, scale: f64| unit_input(nz, col, scale);
        let kr0 = full.k.rows(0, 1).into_owned();
        let kr1 = full.k.rows(1, 1).into_owned();
        let cr0 = full.c.rows(0, 1).into_owned();
        let cr1 = full.c.rows(1, 1).into_owned();
        // R1, R2: pin and slider right-hand sides without the interface force.
        let r1 = unit(0, full.k1)
            .add(&r.left(&kr0), -1.0)
            .add(&rd.left(&cr0), -1.0);
        let r2 = unit(1, full.k2)
            .add(&r.left(&kr1), -1.0)
            .add(&rd.left(&cr1), -1.0);
        let force = match kind {
            PhaseKind::Stick => r1.add(&pin(&rdd), -full.m1),
            PhaseKind::Slip => unit(3, 1.0),
        };
        let hold_lin = hold_force(kind, full, stick_force, &r, &r1, &r2, &force, nz)?;
        let dx = r.row(0).add(&r.row(1), -1.0);
        let dxd = rd.row(0).add(&rd.row(1), -1.0);
        let obs = Observables {
            dx: dx.output(&modal),
            dx_dot: dxd.output(&modal),
            hold: hold_lin.output(&modal),
        };
        let power = power_outputs(full, &r, &rd, &modal, nz);
        // Full -> phase state.
        let (from_pos, from_vel) = state_projection(kind, full, nr, &idxm);
        let static_gain = if nm == 0 {
            DMatrix::zeros(0, NI)
        } else {
            kt.clone()
                .lu()
                .solve(&et)
                .ok_or_else(|| invalid(format!("stiffness of the {name} phase is singular")))?
        };
        Ok(Self {
            modal,
            r,
            rd,
            rdd,
            force,
            obs,
            power,
            from_pos,
            from_vel,
            nm,
            static_gain,
        })
    }

    /// Phase state from full positions and velocities.
    pub fn state_from_full(&self, r: &DVector<f64>, rd: &DVector<f64>) -> DVector<f64> {
        let mut z = DVector::zeros(2 * self.nm);
        z.rows_mut(0, self.nm).copy_from(&(&self.from_pos * r));
        z.rows_mut(self.nm, self.nm)
            .copy_from(&(&self.from_vel * rd));
        z
    }

    /// Static equilibrium state for inputs `w` (zero velocities).
    pub fn equilibrium(&self, w: &[f64; NI]) -> DVector<f64> {
        let mut z = DVector::zeros(2 * self.nm);
        let wv = DVector::from_row_slice(w);
        z.rows_mut(0, self.nm).copy_from(&(&self.static_gain * wv));
        z
    }
}
