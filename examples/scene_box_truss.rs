//! The 9-bay box truss in both assembly modes: body/joint counts, static accuracy under a
//! uniform temperature change against the linear solve, first frequency against the
//! eigen solve, and wall-clock microseconds per step.
//!
//! `cargo run --release --example scene_box_truss`

use nalgebra::DVector;
use thermal_creak::scene::reference::{box_truss, BoxTrussSpec};
use thermal_creak::scene::{AssemblyMode, CreakWorld, LinearTruss, NodeId, SolverSettings};

/// Frequency of the lowest mode the thermal step excites (the uniform load is symmetric,
/// so bending modes are not excited) from free vibration (undamped, dt = 1e-4 s): the
/// response projected on that mass-normalised mode, period from zero crossings. Returns
/// (measured, eigen, mode number).
fn first_mode(assembly: AssemblyMode) -> Result<(f64, f64, usize), Box<dyn std::error::Error>> {
    let solver = SolverSettings {
        dt: 1e-4,
        substeps: 4,
        pgs_iterations: 4,
        stabilization_iterations: 1,
        assembly,
    };
    let model = box_truss(&BoxTrussSpec::default(), solver)?;
    let lin = LinearTruss::new(&model, 0.0);
    let modes = lin.modes();
    let dtk = [0.0, 10.0];
    let u_static = lin.solve_static(&model, &dtk)?.ok_or("singular")?;
    let qs: Vec<f64> = modes
        .iter()
        .map(|(_, phi)| lin.modal_coordinate(phi, &u_static))
        .collect();
    let q_max = qs.iter().fold(0.0f64, |a, q| a.max(q.abs()));
    let index = qs
        .iter()
        .position(|q| q.abs() > 0.05 * q_max)
        .ok_or("no excited mode")?;
    let (w1, phi) = &modes[index];
    let q_static = qs[index];
    let mut w = CreakWorld::new(&model)?;
    let steps = (10.0 * 2.0 * std::f64::consts::PI / w1 / 1e-4).ceil() as u64;
    let mut ups = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    let mut u = DVector::zeros(lin.dofs.len());
    for _ in 0..steps {
        w.step(&dtk)?;
        for (k, &(node, d)) in lin.dofs.iter().enumerate() {
            u[k] = w.node_displacement(NodeId(node)).ok_or("node")?[d];
        }
        let q = lin.modal_coordinate(phi, &u) - q_static;
        let t = w.time();
        if let Some((tp, qp)) = prev {
            if qp < 0.0 && q >= 0.0 {
                ups.push(tp + (t - tp) * (-qp) / (q - qp));
            }
        }
        prev = Some((t, q));
    }
    if ups.len() < 2 {
        return Err("no oscillation".into());
    }
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    Ok((2.0 * std::f64::consts::PI / period, *w1, index + 1))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for assembly in [AssemblyMode::MultibodyTree, AssemblyMode::ImpulseOnly] {
        let solver = SolverSettings {
            dt: 1e-5,
            substeps: 4,
            pgs_iterations: 4,
            stabilization_iterations: 1,
            assembly,
        };
        let spec = BoxTrussSpec {
            damping_ratio: 0.5,
            ..BoxTrussSpec::default()
        };
        let model = box_truss(&spec, solver)?;
        let mut w = CreakWorld::new(&model)?;
        let (bodies, joints, links) = w.counts();
        // +10 K on the diagonals only (CTE mismatch stresses the truss), smooth 2 ms ramp.
        let dtk = [0.0, 10.0];
        let t_ramp = 2e-3;
        let steps = 3000;
        let start = std::time::Instant::now();
        w.run(steps, |t, out| {
            let s = if t < t_ramp {
                0.5 * (1.0 - (std::f64::consts::PI * t / t_ramp).cos())
            } else {
                1.0
            };
            out[0] = dtk[0] * s;
            out[1] = dtk[1] * s;
        })?;
        let us = start.elapsed().as_secs_f64() / steps as f64 * 1e6;
        let lin = LinearTruss::new(&model, 0.0);
        let u = lin.solve_static(&model, &dtk)?.ok_or("singular")?;
        let n_max = (0..model.members().len())
            .filter_map(|i| lin.member_force(&model, i, &u, &dtk))
            .fold(0.0f64, |a, f| a.max(f.abs()));
        let mut worst = 0.0f64;
        for i in 0..model.members().len() {
            let f_lin = lin.member_force(&model, i, &u, &dtk).ok_or("member")?;
            let f_sim = w.member_force(i).ok_or("member")?;
            worst = worst.max((f_sim - f_lin).abs() / n_max);
        }
        let tip = w.node_displacement(NodeId(39)).ok_or("node")?;
        let (w_sim, w1, mode) = first_mode(assembly)?;
        let hz = 1.0 / (2.0 * std::f64::consts::PI);
        println!(
            "{assembly:?}: {bodies} bodies, {joints} impulse joints, {links} multibody links; \
             {us:.1} us/step; max member force {n_max:.1} N, worst error {worst:.2e} of it; \
             tip displacement {tip:?} m; first mode {:.1} Hz; lowest thermally excited mode \
             (mode {mode}) {:.3} Hz (rapier, dt 1e-4) vs {:.3} Hz (eigen), error {:.2e}",
            lin.angular_frequencies()[0] * hz,
            w_sim * hz,
            w1 * hz,
            (w_sim - w1) / w1
        );
    }
    Ok(())
}
