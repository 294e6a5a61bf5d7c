//! dt study: frequency error and numerical damping of one member (a 1 kg node on a
//! 1 kHz axial spring to ground) versus omega h (h = dt / substeps), both assembly modes,
//! against backward Euler's theory: frequency ratio atan(omega h) / (omega h), damping
//! ratio ln(1 + (omega h)^2) / (2 atan(omega h)) (about omega h / 2).
//!
//! `cargo run --release --example scene_dt_study` prints the Markdown table of
//! `docs/dt-study.md`.

use std::f64::consts::PI;
use thermal_creak::scene::{AssemblyMode, CreakWorld, SceneMember, SceneModel, SolverSettings};

struct Row {
    freq_ratio: f64,
    zeta: f64,
}

fn measure(assembly: AssemblyMode, omega: f64, dt: f64) -> Result<Row, Box<dyn std::error::Error>> {
    let mut b = SceneModel::builder();
    let g = b.add_fixed_node([0.0, 0.0, 0.0]);
    let n = b.add_node([1.0, 0.0, 0.0], 1.0);
    b.add_member(SceneMember::strut(g, n, omega * omega).thermal(1e-3, 0));
    let model = b
        .solver(SolverSettings {
            dt,
            substeps: 4,
            pgs_iterations: 4,
            stabilization_iterations: 1,
            assembly,
        })
        .build()?;
    let mut w = CreakWorld::new(&model)?;
    // A thermal step of 1 mm: free vibration about x = 1 mm.
    let period = 2.0 * PI / omega;
    let steps = ((10.0 * period) / dt).ceil() as u64;
    let mut xs = Vec::with_capacity(steps as usize);
    for _ in 0..steps {
        w.step(&[1.0])?;
        xs.push((w.time(), w.member_elongation(0).ok_or("member")? - 1e-3));
    }
    let mut ups = Vec::new();
    let mut peaks = Vec::new();
    for k in 1..xs.len() {
        let (t0, x0) = xs[k - 1];
        let (t1, x1) = xs[k];
        if x0 < 0.0 && x1 >= 0.0 {
            ups.push(t0 + (t1 - t0) * (-x0) / (x1 - x0));
        }
        if k + 1 < xs.len() && x1 > x0 && x1 >= xs[k + 1].1 && x1 > 0.0 {
            peaks.push(x1);
        }
    }
    let freq_ratio = if ups.len() >= 2 {
        let p = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
        period / p
    } else {
        f64::NAN
    };
    let zeta = if peaks.len() >= 2 {
        let cycles = (peaks.len() - 1) as f64;
        (peaks[0] / peaks[peaks.len() - 1]).ln() / (2.0 * PI * cycles)
    } else {
        f64::NAN
    };
    Ok(Row { freq_ratio, zeta })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let omega = 2.0 * PI * 1000.0;
    println!(
        "| omega h | dt (s) | mode | frequency ratio | theory | numerical damping ratio | theory |"
    );
    println!("|---|---|---|---|---|---|---|");
    for &wh in &[0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5] {
        let h: f64 = wh / omega;
        let dt = 4.0 * h;
        let f_th = wh.atan() / wh;
        let z_th = (1.0 + wh * wh).ln() / (2.0 * wh.atan());
        for (name, mode) in [
            ("impulse", AssemblyMode::ImpulseOnly),
            ("multibody", AssemblyMode::MultibodyTree),
        ] {
            let r = measure(mode, omega, dt)?;
            println!(
                "| {wh} | {dt:.3e} | {name} | {:.5} | {f_th:.5} | {:.5} | {z_th:.5} |",
                r.freq_ratio, r.zeta
            );
        }
    }
    Ok(())
}
