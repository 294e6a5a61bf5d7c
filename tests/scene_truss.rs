//! A small statically indeterminate 3D truss (closed loops) as a rapier scene, against
//! an independent linear (nalgebra) solve: settled member forces under a uniform
//! temperature change, and the first natural frequency. Both assembly modes.

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use thermal_creak::scene::{
    AssemblyMode, CreakWorld, LinearTruss, NodeId, SceneMember, SceneModel, SolverSettings,
};

const NODE_MASS: f64 = 1.0;

/// Four fixed corners, two free apex nodes, nine members (three redundant). Members to
/// node 4 are "steel" (alpha 1.2e-5 /K), members to node 5 and the tie 4-5 "graphite"
/// (alpha 1e-6 /K), so a uniform temperature change stresses the truss.
fn truss(assembly: AssemblyMode, dt: f64, damping_ratio: f64) -> SceneModel {
    let mut b = SceneModel::builder();
    let corners = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let c: Vec<NodeId> = corners.iter().map(|&p| b.add_fixed_node(p)).collect();
    let e = b.add_node([0.3, 0.4, 1.0], NODE_MASS);
    let f = b.add_node([0.8, 0.6, 1.1], NODE_MASS);
    let pos = |n: NodeId| -> [f64; 3] {
        match n.0 {
            0..=3 => corners[n.0],
            4 => [0.3, 0.4, 1.0],
            _ => [0.8, 0.6, 1.1],
        }
    };
    let add =
        |b: &mut thermal_creak::scene::SceneModelBuilder, a: NodeId, z: NodeId, alpha: f64| {
            let (pa, pz) = (pos(a), pos(z));
            let l = ((pa[0] - pz[0]).powi(2) + (pa[1] - pz[1]).powi(2) + (pa[2] - pz[2]).powi(2))
                .sqrt();
            let k = 2e11 * 1e-4 / l; // E A / L
            let c = 2.0 * damping_ratio * (k * NODE_MASS).sqrt();
            b.add_member(SceneMember::strut(a, z, k).thermal(alpha * l, 0).damping(c));
        };
    for &ci in &c {
        add(&mut b, ci, e, 1.2e-5);
    }
    for &ci in &c {
        add(&mut b, ci, f, 1e-6);
    }
    add(&mut b, e, f, 1e-6);
    b.solver(SolverSettings {
        dt,
        substeps: 4,
        pgs_iterations: 4,
        stabilization_iterations: 1,
        assembly,
    })
    .build()
    .unwrap()
}

fn settled_forces(assembly: AssemblyMode) {
    let dt_k = 50.0;
    let model = truss(assembly, 1e-4, 0.05);
    let mut w = CreakWorld::new(&model).unwrap();
    // Smooth 20 ms ramp to +50 K, then 80 ms to settle.
    let t_ramp = 0.02;
    w.run(1000, |t, out| {
        out[0] = if t < t_ramp {
            dt_k * 0.5 * (1.0 - (std::f64::consts::PI * t / t_ramp).cos())
        } else {
            dt_k
        }
    })
    .unwrap();
    let lin = LinearTruss::new(&model, 0.0);
    let u = lin.solve_static(&model, &[dt_k]).unwrap().unwrap();
    let mut worst: f64 = 0.0;
    let n_max = (0..model.members().len())
        .map(|i| lin.member_force(&model, i, &u, &[dt_k]).unwrap().abs())
        .fold(0.0, f64::max);
    for i in 0..model.members().len() {
        let f_lin = lin.member_force(&model, i, &u, &[dt_k]).unwrap();
        let f_sim = w.member_force(i).unwrap();
        let err = (f_sim - f_lin).abs() / f_lin.abs().max(1e-3 * n_max);
        println!(
            "{assembly:?} member {i}: rapier {f_sim:.4} N, linear {f_lin:.4} N, rel err {err:.2e}"
        );
        worst = worst.max(err);
    }
    assert!(n_max > 100.0, "the load must stress the truss ({n_max} N)");
    assert!(
        worst < 0.01,
        "{assembly:?}: worst member force error {worst}"
    );
}

#[test]
fn settled_member_forces_multibody_tree() {
    settled_forces(AssemblyMode::MultibodyTree);
}

#[test]
fn settled_member_forces_impulse_only() {
    settled_forces(AssemblyMode::ImpulseOnly);
}

/// First natural frequency from the free vibration after a thermal step: the response
/// projected on the first mode shape is a pure sinusoid; its period from zero crossings.
fn first_frequency(assembly: AssemblyMode, dt: f64) -> (f64, f64) {
    let model = truss(assembly, dt, 0.0);
    let lin = LinearTruss::new(&model, 0.0);
    let n = lin.dofs.len();
    let mut a = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in 0..n {
            a[(i, j)] = lin.stiffness[(i, j)] / (lin.mass[i] * lin.mass[j]).sqrt();
        }
    }
    let eig = SymmetricEigen::new(a);
    let (i1, &l1) = eig
        .eigenvalues
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .unwrap();
    let w1 = l1.sqrt();
    // Mass-normalised mode shape phi = M^-1/2 v; modal coordinate q = phi^T M u.
    let v = eig.eigenvectors.column(i1);
    let proj = DVector::from_iterator(n, (0..n).map(|i| v[i] * lin.mass[i].sqrt()));
    let dt_k = 20.0;
    let u_static = lin.solve_static(&model, &[dt_k]).unwrap().unwrap();
    let q_static = proj.dot(&u_static);
    let mut w = CreakWorld::new(&model).unwrap();
    let periods = 20.0;
    let steps = (periods * 2.0 * std::f64::consts::PI / w1 / dt).ceil() as u64;
    let mut crossings = Vec::new();
    let mut prev: Option<(f64, f64)> = None;
    for _ in 0..steps {
        w.step(&[dt_k]).unwrap();
        let mut u = DVector::zeros(n);
        for (k, &(node, d)) in lin.dofs.iter().enumerate() {
            u[k] = w.node_displacement(NodeId(node)).unwrap()[d];
        }
        let q = proj.dot(&u) - q_static;
        let t = w.time();
        if let Some((tp, qp)) = prev {
            if qp < 0.0 && q >= 0.0 {
                crossings.push(tp + (t - tp) * (-qp) / (q - qp));
            }
        }
        prev = Some((t, q));
    }
    assert!(
        crossings.len() >= 10,
        "{} upward zero crossings",
        crossings.len()
    );
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    (2.0 * std::f64::consts::PI / period, w1)
}

#[test]
fn first_natural_frequency_both_modes() {
    // dt = 1e-5 s, 4 substeps: omega_1 h ~ 0.01 (see docs/dt-study.md).
    for assembly in [AssemblyMode::MultibodyTree, AssemblyMode::ImpulseOnly] {
        let (w_sim, w_lin) = first_frequency(assembly, 1e-5);
        let err = (w_sim - w_lin) / w_lin;
        println!(
            "{assembly:?}: first mode {:.2} Hz (rapier) vs {:.2} Hz (eigen), error {err:.2e}",
            w_sim / (2.0 * std::f64::consts::PI),
            w_lin / (2.0 * std::f64::consts::PI)
        );
        assert!(err.abs() < 0.02, "{assembly:?}: frequency error {err}");
    }
}

#[test]
fn cable_goes_slack_when_heated() {
    // A node held between two pretensioned cables along x; heating the left cable makes
    // it longer, unloading it until it goes slack, after which it carries nothing.
    let mut b = SceneModel::builder();
    let g1 = b.add_fixed_node([-1.0, 0.0, 0.0]);
    let g2 = b.add_fixed_node([1.0, 0.0, 0.0]);
    let n = b.add_node([0.0, 0.0, 0.0], 1.0);
    b.add_suspension(n, 1e3, 50.0);
    let k = 1e6;
    b.add_member(
        SceneMember::cable(g1, n, k, 100.0)
            .thermal(1e-5, 0)
            .damping(500.0),
    );
    b.add_member(SceneMember::cable(n, g2, k, 100.0).damping(500.0));
    let model = b
        .solver(SolverSettings {
            dt: 1e-4,
            ..SolverSettings::default()
        })
        .build()
        .unwrap();
    let mut w = CreakWorld::new(&model).unwrap();
    let hold = |w: &mut CreakWorld, dtk: f64| w.run(2000, |_, out| out[0] = dtk).unwrap();
    hold(&mut w, 0.0);
    assert!((w.member_force(0).unwrap() - 100.0).abs() < 1e-6 * 100.0);
    // +5 K: 5e-5 m of free elongation; both taut: left tension 100 - k/2 * 5e-5 (almost).
    hold(&mut w, 5.0);
    let t_left = w.member_force(0).unwrap();
    let expect = 100.0 - 5e-5 * k * (k + 1e3) / (2.0 * k + 1e3);
    assert!(
        (t_left - expect).abs() < 0.01 * expect,
        "left tension {t_left}, expected {expect}"
    );
    // +30 K: 3e-4 m; the pretension offset is only 1e-4 m: the left cable is slack.
    hold(&mut w, 30.0);
    assert_eq!(w.member_force(0).unwrap(), 0.0);
    let right = w.member_force(1).unwrap();
    // The right cable pulls the node towards g2 until the suspension balances it:
    // tension k_s u with u = (P0 / k) k / (k + k_s).
    let expect = 1e3 * 1e-4 * k / (k + 1e3);
    assert!(
        (right - expect).abs() < 0.01 * expect,
        "right tension {right}, expected {expect}"
    );
}

#[test]
fn friction_joint_in_a_truss_slips_at_the_predicted_temperature() {
    // The truss above with the tie 4-5 cut at mid-length into a pin node and a slider node
    // held by a laterally locked friction joint along the tie (each half twice as stiff).
    // Stuck, it is the original truss; it must break away when the tie force computed by
    // the linear solve reaches Fs.
    let mut b = SceneModel::builder();
    let corners = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let pe = [0.3, 0.4, 1.0];
    let pf = [0.8, 0.6, 1.1];
    let mid = [0.55, 0.5, 1.05];
    let c: Vec<NodeId> = corners.iter().map(|&p| b.add_fixed_node(p)).collect();
    let e = b.add_node(pe, NODE_MASS);
    let f = b.add_node(pf, NODE_MASS);
    let pin = b.add_node(mid, 0.1);
    let slider = b.add_node(mid, 0.1);
    let len = |a: [f64; 3], z: [f64; 3]| {
        ((a[0] - z[0]).powi(2) + (a[1] - z[1]).powi(2) + (a[2] - z[2]).powi(2)).sqrt()
    };
    let zeta = 0.05;
    let mut add = |a: NodeId, pa: [f64; 3], z: NodeId, pz: [f64; 3], alpha: f64| {
        let l = len(pa, pz);
        let k = 2e11 * 1e-4 / l;
        let cd = 2.0 * zeta * (k * NODE_MASS).sqrt();
        b.add_member(
            SceneMember::strut(a, z, k)
                .thermal(alpha * l, 0)
                .damping(cd),
        );
    };
    for (i, &ci) in c.iter().enumerate() {
        add(ci, corners[i], e, pe, 1.2e-5);
    }
    for (i, &ci) in c.iter().enumerate() {
        add(ci, corners[i], f, pf, 1e-6);
    }
    add(e, pe, pin, mid, 1e-6);
    add(slider, mid, f, pf, 1e-6);
    let l_tie = len(pe, pf);
    let axis = [
        (pf[0] - pe[0]) / l_tie,
        (pf[1] - pe[1]) / l_tie,
        (pf[2] - pe[2]) / l_tie,
    ];
    let fs = 200.0;
    let law = thermal_creak::friction::Coulomb::new(fs, 150.0).unwrap();
    b.add_friction_joint(thermal_creak::scene::FrictionJointModel::new(
        pin,
        slider,
        axis,
        Box::new(law),
    ));
    let model = b
        .solver(SolverSettings {
            dt: 1e-5,
            substeps: 4,
            pgs_iterations: 4,
            stabilization_iterations: 1,
            assembly: AssemblyMode::ImpulseOnly,
        })
        .build()
        .unwrap();
    // Linear solve with the joint stuck (penalty 1e12 N/m): tie force per kelvin.
    let lin = LinearTruss::new(&model, 1e12);
    let u = lin.solve_static(&model, &[1.0]).unwrap().unwrap();
    let n_tie = lin.member_force(&model, 8, &u, &[1.0]).unwrap();
    let dt_cr = fs / n_tie.abs();
    // Heat slowly to 1.5 dT_cr.
    let mut w = CreakWorld::new(&model).unwrap();
    let rate = dt_cr / 0.2; // K/s: breakaway after 0.2 s
    w.run(30_000, |t, out| out[0] = rate * t).unwrap();
    let events = w.events();
    assert!(!events.is_empty(), "no slip (tie force per K {n_tie} N)");
    let t_cr = events[0].breakaway_time * rate;
    println!(
        "tie force {n_tie:.3} N/K: predicted breakaway at {dt_cr:.4} K, rapier {t_cr:.4} K; step {:.3e} m",
        events[0].step
    );
    assert!(
        (t_cr - dt_cr).abs() < 0.005 * dt_cr,
        "breakaway at {t_cr} K, predicted {dt_cr} K"
    );
    // A tie in tension pulls the pin towards node 4 (-axis) and the slider towards node 5:
    // the interface force on the pin, -F axis, balances it, so F = -N and the slip
    // direction is -sign(N).
    assert_eq!(events[0].direction.direction(), -n_tie.signum());
    assert!((events[0].force_before + n_tie.signum() * fs).abs() < 0.01 * fs);
}
