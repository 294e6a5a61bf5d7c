//! MDOF structures: modal superposition with all modes equals direct integration of the
//! same M, C, K system; a one-DOF structure equals the SDOF coupled model; and the exact
//! propagator agrees with an independent fixed-step RK4 integrator with bisected events.

use nalgebra::DMatrix;

use thermal_creak::load::LoadProfile;
use thermal_creak::rom::{
    Coupling, CreakElement, CreakModel, Dimensionless, Initial, RomRun, RunOptions, Structure,
};

fn chain() -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 0.5, 2.0]));
    let k = DMatrix::from_row_slice(3, 3, &[5.0, -2.0, 0.0, -2.0, 3.5, -1.5, 0.0, -1.5, 1.5]);
    let c = &m * 0.01 + &k * 0.002;
    (m, c, k)
}

fn compare(a: &RomRun, b: &RomRun, tol: f64) {
    assert_eq!(a.slips.len(), b.slips.len());
    assert!(a.slips.len() >= 3);
    for (x, y) in a.slips.iter().zip(&b.slips) {
        assert!(
            (x.t - y.t).abs() < tol * x.t.abs().max(1.0),
            "{} vs {}",
            x.t,
            y.t
        );
        assert!((x.step - y.step).abs() < tol, "{} vs {}", x.step, y.step);
        assert!(
            (x.duration - y.duration).abs() < tol,
            "{} vs {}",
            x.duration,
            y.duration
        );
        assert_eq!(x.direction, y.direction);
    }
    assert_eq!(a.samples.len(), b.samples.len());
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert!(
            (x.x3 - y.x3).abs() < tol,
            "x3 at t = {}: {} vs {}",
            x.t,
            x.x3,
            y.x3
        );
        assert!(
            (x.a3 - y.a3).abs() < tol * 10.0,
            "a3 at t = {}: {} vs {}",
            x.t,
            x.a3,
            y.a3
        );
        assert!((x.force - y.force).abs() < tol);
    }
}

#[test]
fn modal_superposition_with_all_modes_equals_direct_integration() {
    let (m, c, k) = chain();
    let direct = Structure::from_matrices(m.clone(), c.clone(), k.clone(), 1).unwrap();
    let modal = Structure::modal_from_matrices(&m, &c, &k, 1, 3).unwrap();
    let coupling = Coupling::new(0.8, 0.05).unwrap();
    let el = CreakElement::dynamic(1.0, 1.5, 1.0, 0.7)
        .unwrap()
        .with_damping(0.01, 0.0)
        .unwrap();
    let build = |s: Structure| {
        CreakModel::builder(el.clone())
            .coulomb(1.0, 0.7)
            .alpha_r(0.2)
            .structure(s, coupling)
            .x1t(LoadProfile::ramp(5e-3, 0.0))
            .build()
            .unwrap()
    };
    let opts = RunOptions::default().sample_dt(0.5);
    let rd = build(direct).run(1500.0, opts.clone()).unwrap();
    let rm = build(modal.clone()).run(1500.0, opts.clone()).unwrap();
    compare(&rd, &rm, 1e-8);
    assert!(rd.energy.relative_residual < 1e-6 && rm.energy.relative_residual < 1e-6);
    // Truncation to two modes changes the answer (the comparison above can fail).
    let (m2, c2, k2) = chain();
    let trunc = Structure::modal_from_matrices(&m2, &c2, &k2, 1, 2).unwrap();
    let rt = build(trunc).run(1500.0, opts).unwrap();
    let differs = rt
        .samples
        .iter()
        .zip(&rd.samples)
        .any(|(a, b)| (a.x3 - b.x3).abs() > 1e-6);
    assert!(differs);

    // The static element on the same structure (damping to ground only).
    let sel = CreakElement::static_element(1.0, 1.5).unwrap();
    let sbuild = |s: Structure| {
        CreakModel::builder(sel.clone())
            .coulomb(1.0, 0.7)
            .structure(s, Coupling::new(0.8, 0.0).unwrap())
            .x1t(LoadProfile::ramp(5e-3, 0.0))
            .build()
            .unwrap()
    };
    let opts = RunOptions::default().sample_dt(0.5);
    let sd = sbuild(Structure::from_matrices(m.clone(), c.clone(), k.clone(), 1).unwrap())
        .run(1500.0, opts.clone())
        .unwrap();
    let sm = sbuild(modal).run(1500.0, opts).unwrap();
    compare(&sd, &sm, 1e-8);
}

#[test]
fn one_dof_structure_equals_the_sdof_coupled_model() {
    let d = Dimensionless::dynamic(1.0, 0.0, 0.8, 1.0)
        .structure(1.0, Some(2.0))
        .zeta(0.01)
        .gammas(0.5, 0.0);
    let load = LoadProfile::ramp(1e-2, 0.0);
    let sdof = d.model(load.clone()).unwrap();
    let modal = Structure::modal_from_matrices(
        &DMatrix::from_element(1, 1, 2.0),
        &DMatrix::zeros(1, 1),
        &DMatrix::zeros(1, 1),
        0,
        1,
    )
    .unwrap();
    let el = CreakElement::dynamic(1.0, 1.0, 1.0, 1.0)
        .unwrap()
        .with_damping(0.02, 0.01)
        .unwrap();
    let mdof = CreakModel::builder(el)
        .coulomb(1.0, 0.8)
        .structure(modal, Coupling::new(1.0, 0.0).unwrap())
        .x1t(load)
        .build()
        .unwrap();
    let opts = RunOptions::default().sample_dt(0.25);
    compare(
        &sdof.run(800.0, opts.clone()).unwrap(),
        &mdof.run(800.0, opts).unwrap(),
        1e-9,
    );
}

/// Dynamic element + SDOF structure, integrated by classical RK4 with a fixed step and
/// events located by bisection of the step — nothing shared with the exact propagator.
struct Rk4 {
    m: [f64; 3],
    k1: f64,
    k2: f64,
    kc: f64,
    c1: f64,
    c2: f64,
    cc: f64,
    fs: f64,
    fk: f64,
    rate: f64,
    alpha: f64,
}

impl Rk4 {
    /// Accelerations of (x1, x2, x3) given the state, the time and the phase.
    /// `slip = Some(F)` slipping with force F; `None` stuck. Returns (acc, F).
    fn acc(&self, s: &[f64; 6], t: f64, slip: Option<f64>) -> ([f64; 3], f64) {
        let x1t = self.rate * t;
        let x2t = self.alpha * x1t;
        let [x1, x2, x3, v1, v2, v3] = *s;
        let r1 = -self.k1 * (x1 - x1t) - self.c1 * v1 + self.kc * (x3 - x1) + self.cc * (v3 - v1);
        let r2 = -self.k2 * (x2 - x2t) - self.c2 * v2;
        let a3 = (-self.kc * (x3 - x1) - self.cc * (v3 - v1)) / self.m[2];
        match slip {
            Some(f) => ([(r1 - f) / self.m[0], (r2 + f) / self.m[1], a3], f),
            None => {
                let a = (r1 + r2) / (self.m[0] + self.m[1]);
                ([a, a, a3], r1 - self.m[0] * a)
            }
        }
    }

    fn step(&self, s: &[f64; 6], t: f64, h: f64, slip: Option<f64>) -> [f64; 6] {
        let f = |s: &[f64; 6], t: f64| {
            let (a, _) = self.acc(s, t, slip);
            [s[3], s[4], s[5], a[0], a[1], a[2]]
        };
        let add = |s: &[f64; 6], d: &[f64; 6], c: f64| std::array::from_fn(|i| s[i] + c * d[i]);
        let k1 = f(s, t);
        let k2 = f(&add(s, &k1, h / 2.0), t + h / 2.0);
        let k3 = f(&add(s, &k2, h / 2.0), t + h / 2.0);
        let k4 = f(&add(s, &k3, h), t + h);
        std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    fn event(&self, s: &[f64; 6], t: f64, slip: Option<f64>) -> f64 {
        match slip {
            None => self.fs - self.acc(s, t, None).1.abs(),
            Some(f) => f.signum() * (s[3] - s[4]),
        }
    }

    /// (breakaway time, step, duration) of the first `n` slips.
    fn slips(&self, n: usize, h: f64) -> Vec<(f64, f64, f64)> {
        let mut s = [0.0; 6];
        let mut t = 0.0;
        let mut slip: Option<f64> = None;
        let mut out = Vec::new();
        let mut start = (0.0, 0.0);
        while out.len() < n {
            let next = self.step(&s, t, h, slip);
            if self.event(&next, t + h, slip) <= 0.0 {
                let (mut lo, mut hi) = (0.0, h);
                for _ in 0..80 {
                    let mid = 0.5 * (lo + hi);
                    if self.event(&self.step(&s, t, mid, slip), t + mid, slip) > 0.0 {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                s = self.step(&s, t, hi, slip);
                t += hi;
                match slip {
                    None => {
                        let f = self.acc(&s, t, None).1;
                        slip = Some(self.fk * f.signum());
                        start = (t, s[0] - s[1]);
                    }
                    Some(_) => {
                        // Re-stick (the cases used here never reverse).
                        let v = (self.m[0] * s[3] + self.m[1] * s[4]) / (self.m[0] + self.m[1]);
                        s[3] = v;
                        s[4] = v;
                        slip = None;
                        out.push((start.0, s[0] - s[1] - start.1, t - start.0));
                    }
                }
            } else {
                s = next;
                t += h;
            }
        }
        out
    }
}

#[test]
fn exact_propagator_agrees_with_independent_rk4() {
    let p = Rk4 {
        m: [1.0, 1.0, 1.5],
        k1: 1.0,
        k2: 1.0,
        kc: 0.7,
        c1: 0.02,
        c2: 0.01,
        cc: 0.03,
        fs: 1.0,
        fk: 0.8,
        rate: 0.02,
        alpha: 0.3,
    };
    let el = CreakElement::dynamic(p.k1, p.k2, p.m[0], p.m[1])
        .unwrap()
        .with_damping(p.c1, p.c2)
        .unwrap();
    let model = CreakModel::builder(el)
        .coulomb(p.fs, p.fk)
        .alpha_r(p.alpha)
        .structure(
            Structure::sdof(p.m[2], 0.0, 0.0).unwrap(),
            Coupling::new(p.kc, p.cc).unwrap(),
        )
        .x1t(LoadProfile::ramp(p.rate, 0.0))
        .build()
        .unwrap();
    let run = model
        .run(400.0, RunOptions::default().initial(Initial::Rest))
        .unwrap();
    let reference = p.slips(4, 2e-3);
    assert!(run.slips.len() >= 4);
    for (s, r) in run.slips.iter().zip(&reference) {
        assert!((s.t - r.0).abs() < 1e-9 * r.0, "t {} vs {}", s.t, r.0);
        assert!((s.step - r.1).abs() < 1e-9, "step {} vs {}", s.step, r.1);
        assert!(
            (s.duration - r.2).abs() < 1e-9,
            "duration {} vs {}",
            s.duration,
            r.2
        );
    }
}
