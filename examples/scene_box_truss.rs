//! The 9-bay box truss in both assembly modes: body/joint counts, static accuracy under a
//! uniform temperature change against the linear solve, first frequency against the
//! eigen solve, and wall-clock microseconds per step.
//!
//! `cargo run --release --example scene_box_truss`

use thermal_creak::scene::reference::{box_truss, BoxTrussSpec};
use thermal_creak::scene::{AssemblyMode, CreakWorld, LinearTruss, NodeId, SolverSettings};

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
        let w1 = lin.angular_frequencies()[0];
        println!(
            "{assembly:?}: {bodies} bodies, {joints} impulse joints, {links} multibody links; \
             {us:.1} us/step; max member force {n_max:.1} N, worst error {worst:.2e} of it; \
             tip displacement {tip:?} m; first mode {:.1} Hz",
            w1 / (2.0 * std::f64::consts::PI)
        );
    }
    Ok(())
}
