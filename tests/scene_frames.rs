//! Frame members in the truss scene (issue 12): the shipped struts lowered from URDF
//! through `scene_from_structure` ring at the Euler-Bernoulli frequencies, and a
//! cantilever under a through-section gradient turns its tip by `alpha dT L / d`.

use std::f64::consts::PI;

use rapier3d_f64::prelude::Vector;
use thermal_creak::scene::{scene_from_structure, CreakWorld, FrameEndJoint, SolverSettings};

const E: f64 = 6.9e10;
const RHO: f64 = 2700.0;
const D: f64 = 0.02;
const L: f64 = 1.0;
const ALPHA: f64 = 2.36e-5;

fn world(file: &str, dt: f64) -> CreakWorld {
    let s = thermal_creak::urdf::load_file(file).unwrap();
    let solver = SolverSettings {
        dt,
        substeps: 4,
        ..SolverSettings::default()
    };
    let scene = scene_from_structure(&s, solver).unwrap();
    assert_eq!(scene.model.frames().len(), 1);
    CreakWorld::new(&scene.model).unwrap()
}

/// `(arc position, body)` of every body of the world's only chain (a merged end: its
/// node's body, at the node).
fn stations(w: &CreakWorld) -> Vec<(f64, rapier3d_f64::prelude::RigidBodyHandle, f64)> {
    let (_, f) = w.creak().frames().iter().next().unwrap();
    let ends = w.model().frames()[0].ends;
    let n = f.bodies().len();
    f.bodies()
        .iter()
        .zip(f.chain().bodies())
        .enumerate()
        .map(|(k, (&h, b))| {
            // A merged end's body is its node's (origin at the node).
            let x = match k {
                0 if ends[0] == FrameEndJoint::Merged => 0.0,
                _ if k + 1 == n && ends[1] == FrameEndJoint::Merged => L,
                _ => b.center,
            };
            (x, h, b.mass)
        })
        .collect()
}

/// Frequency (Hz) of the free vibration started with the velocity field `v(x)` along
/// `axis` (0 = x: axial, 2 = z: bending about y, with the rotation `-v'(x)`), measured
/// from the zero crossings of the modal coordinate `sum m v(x) u(x)` over `periods`
/// periods of `guess` Hz.
fn ring(
    w: &mut CreakWorld,
    axis: usize,
    v: &dyn Fn(f64) -> f64,
    dv: &dyn Fn(f64) -> f64,
    guess: f64,
    periods: f64,
) -> f64 {
    let st = stations(w);
    let amp = 1e-3;
    for &(x, h, _) in &st {
        let b = w.bodies_mut().get_mut(h).unwrap();
        let mut lin = Vector::ZERO;
        lin[axis] = amp * v(x);
        b.set_linvel(lin, true);
        if axis == 2 {
            b.set_angvel(Vector::new(0.0, -amp * dv(x), 0.0), true);
        }
    }
    let r0: Vec<f64> = st
        .iter()
        .map(|&(_, h, _)| w.bodies().get(h).unwrap().translation()[axis])
        .collect();
    let dt = w.integration_parameters().dt;
    let steps = (periods / (guess * dt)).ceil() as u64;
    let mut last = 0.0;
    let mut crossings = Vec::new();
    for k in 0..steps {
        w.step(&[0.0]).unwrap();
        let q: f64 = st
            .iter()
            .zip(&r0)
            .map(|(&(x, h, m), r)| m * v(x) * (w.bodies().get(h).unwrap().translation()[axis] - r))
            .sum();
        let t = (k + 1) as f64 * dt;
        if k > 0 && (q > 0.0) != (last > 0.0) {
            crossings.push(t - dt * q / (q - last));
        }
        last = q;
    }
    assert!(crossings.len() >= 3, "{crossings:?}");
    (crossings.len() - 1) as f64 / (2.0 * (crossings[crossings.len() - 1] - crossings[0]))
}

fn bending_scale() -> f64 {
    let i = PI * D.powi(4) / 64.0;
    let a = PI * D * D / 4.0;
    (E * i / (RHO * a)).sqrt() / (2.0 * PI)
}

#[test]
fn pinned_strut_rings_at_euler_bernoulli() {
    for n in 1..=3 {
        let exact = (n as f64 * PI / L).powi(2) * bending_scale();
        let mut w = world("urdf/strut_pinned.urdf", 1e-5);
        let k = n as f64 * PI / L;
        let f = ring(
            &mut w,
            2,
            &|x| (k * x).sin(),
            &|x| k * (k * x).cos(),
            exact,
            3.0,
        );
        let err = f / exact - 1.0;
        eprintln!(
            "pinned bending {n}: {f:.4} Hz vs {exact:.4} Hz ({:+.3} %)",
            100.0 * err
        );
        assert!(err.abs() < 5e-3, "pinned bending {n}: {f} vs {exact}");
    }
    let exact = (E / RHO).sqrt() / (2.0 * L);
    let mut w = world("urdf/strut_pinned.urdf", 1e-5);
    let f = ring(&mut w, 0, &|x| (PI * x / L).sin(), &|_| 0.0, exact, 6.0);
    let err = f / exact - 1.0;
    eprintln!(
        "pinned axial: {f:.2} Hz vs {exact:.2} Hz ({:+.3} %)",
        100.0 * err
    );
    assert!(err.abs() < 5e-3, "pinned axial: {f} vs {exact}");
}

/// Cantilever mode shape `n` (clamped at 0) and its slope.
fn cantilever_shape(beta_l: f64) -> (impl Fn(f64) -> f64, impl Fn(f64) -> f64) {
    let b = beta_l / L;
    let s = (beta_l.cosh() + beta_l.cos()) / (beta_l.sinh() + beta_l.sin());
    let v = move |x: f64| (b * x).cosh() - (b * x).cos() - s * ((b * x).sinh() - (b * x).sin());
    let dv =
        move |x: f64| b * ((b * x).sinh() + (b * x).sin() - s * ((b * x).cosh() - (b * x).cos()));
    (v, dv)
}

#[test]
fn cantilever_rings_at_euler_bernoulli() {
    for (n, beta_l) in [1.875_104_07, 4.694_091_13, 7.854_757_44]
        .into_iter()
        .enumerate()
    {
        let exact = (beta_l / L).powi(2) * bending_scale();
        let (v, dv) = cantilever_shape(beta_l);
        let mut w = world("urdf/strut_cantilever.urdf", 1e-5);
        let f = ring(&mut w, 2, &v, &dv, exact, 3.0);
        let err = f / exact - 1.0;
        eprintln!(
            "cantilever bending {}: {f:.4} Hz vs {exact:.4} Hz ({:+.3} %)",
            n + 1,
            100.0 * err
        );
        assert!(
            err.abs() < 5e-3,
            "cantilever bending {}: {f} vs {exact}",
            n + 1
        );
    }
    let exact = (E / RHO).sqrt() / (4.0 * L);
    let mut w = world("urdf/strut_cantilever.urdf", 1e-5);
    let f = ring(
        &mut w,
        0,
        &|x| (PI * x / (2.0 * L)).sin(),
        &|_| 0.0,
        exact,
        6.0,
    );
    let err = f / exact - 1.0;
    eprintln!(
        "cantilever axial: {f:.2} Hz vs {exact:.2} Hz ({:+.3} %)",
        100.0 * err
    );
    assert!(err.abs() < 5e-3, "cantilever axial: {f} vs {exact}");
}

#[test]
fn cantilever_tip_turns_under_a_gradient() {
    // 10 K across the section's local z (global -Y for a member along X): the free
    // curvature alpha dT / d about local y (global Z), tip rotation alpha dT L / d.
    let g = 10.0;
    let exact = ALPHA * g * L / D;
    let dt = 2e-5;
    let mut w = world("urdf/strut_cantilever.urdf", dt);
    let tip = w.node_body(thermal_creak::scene::NodeId(1)).unwrap();
    let ramp = 0.5;
    let hold = 1.0 / 14.144; // one period of the first bending mode
    let steps = ((ramp + hold) / dt).round() as u64;
    let mut mean = 0.0;
    let mut count = 0.0;
    for k in 0..steps {
        let t = (k + 1) as f64 * dt;
        let s = if t < ramp {
            0.5 * (1.0 - (PI * t / ramp).cos())
        } else {
            1.0
        };
        w.set_frame_gradient(0, [0.0, g * s]).unwrap();
        w.step(&[0.0]).unwrap();
        if t >= ramp {
            let r = w.bodies().get(tip).unwrap().rotation().to_scaled_axis();
            mean += r.z;
            count += 1.0;
        }
    }
    let theta = mean / count;
    let err = theta / exact - 1.0;
    eprintln!(
        "cantilever tip rotation: {theta:.6e} rad vs alpha dT L / d = {exact:.6e} ({:+.4} %)",
        100.0 * err
    );
    assert!(err.abs() < 5e-3, "{theta} vs {exact}");
}
