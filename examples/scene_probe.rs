use thermal_creak::friction::Coulomb;
use thermal_creak::scene::*;

fn element(m1: f64, m2: f64, mode: AssemblyMode, dt: f64) -> (SceneModel, NodeId, NodeId) {
    let mut b = SceneModel::builder();
    let g1 = b.add_fixed_node([-1.0, 0.0, 0.0]);
    let pin = b.add_node([0.0, 0.0, 0.0], m1);
    let g2 = b.add_fixed_node([-1.0, 0.0, 0.0 + 1e-3]);
    let slider = b.add_node([0.0, 0.0, 1e-3], m2);
    b.add_member(Member::strut(g1, pin, 1e6).thermal(1.0, 0));
    b.add_member(Member::strut(g2, slider, 1e6).thermal(1.0, 1));
    let law = Coulomb::new(100.0, 80.0).unwrap();
    b.add_friction_joint(
        FrictionJointModel::new(pin, slider, [1.0, 0.0, 0.0], Box::new(law)).lateral(Lateral::Free),
    );
    let b = b.solver(SolverSettings {
        dt,
        substeps: 4,
        pgs_iterations: 4,
        stabilization_iterations: 1,
        assembly: mode,
    });
    (b.build().unwrap(), pin, slider)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = if args.get(1).map(|s| s.as_str()) == Some("imp") {
        AssemblyMode::ImpulseOnly
    } else {
        AssemblyMode::MultibodyTree
    };
    let m: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let dt = 1e-5;
    let (model, _pin, _slider) = element(m, m, mode, dt);
    let mut w = CreakWorld::new(&model).unwrap();
    println!("{:?} counts {:?}", w, w.counts());
    let xs = 1e-4; // x*
    let omega = 1000.0;
    let ct = 1e-3;
    let rate = ct * xs * omega;
    let t_end = 4.5 / (ct * omega);
    let n = (t_end / dt) as u64;
    let start = std::time::Instant::now();
    w.run(n, |t, out| {
        out[0] = rate * t;
        out[1] = 0.0;
    })
    .unwrap();
    let el = start.elapsed().as_secs_f64();
    println!("{} steps, {:.2} us/step", n, el / n as f64 * 1e6);
    for e in w.events() {
        println!(
            "xi1t at breakaway {:.5}  step/x* {:.5} f_before {:.3} f_after {:.3} E {:.3e} W {:.3e}",
            rate * e.breakaway_time / xs,
            e.step / xs,
            e.force_before / 100.0,
            e.force_after / 100.0,
            e.energy_released,
            e.friction_work
        );
    }
    let en = w.energy();
    println!(
        "{:?} residual {:.3e} rel {:.3e}",
        en,
        en.residual(),
        en.residual() / en.thermal_work
    );
}
