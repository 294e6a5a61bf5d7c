//! Partially fixed (roller) supports and anisotropic support springs in the rapier scene:
//! two small redundant trusses with mixed CTEs settle under a uniform temperature change
//! on the member forces of the linear statics of `fe` (an independent assembly that
//! removes fixed DOFs and adds per-axis springs), in both assembly modes.

use thermal_creak::fe::{statics, StaticsOptions, ThermalLoad};
use thermal_creak::scene::{
    scene_from_structure_damped, AssemblyMode, CreakWorld, LoweredScene, SolverSettings,
};
use thermal_creak::structure::{
    FixedDofs, MemberDesc, NodeDesc, NodeId, Section, Structure, StructureBuilder, SupportDesc,
};

/// Aluminium-like and composite-like sections: the CTE mismatch strains the redundant
/// truss under a uniform temperature change.
fn sections() -> (Section, Section) {
    (
        Section::new(7e10, 1e-4, 2.3e-5, 2700.0),
        Section::new(1e11, 1e-4, 1e-6, 1600.0),
    )
}

/// Base A (fixed) B, C; top D, E; ten members (redundancy 2 with the supports below).
fn truss(name: &str, supports: impl FnOnce(&mut StructureBuilder, NodeId, NodeId)) -> Structure {
    let (al, cf) = sections();
    let mut b = StructureBuilder::new(name);
    let p = [
        ("a", [0.0, 0.0, 0.0]),
        ("b", [1.0, 0.0, 0.0]),
        ("c", [0.0, 1.0, 0.0]),
        ("d", [0.3, 0.3, 0.8]),
        ("e", [0.8, 0.6, 0.6]),
    ];
    let ids: Vec<_> = p
        .iter()
        .map(|(n, x)| b.add_node(NodeDesc::new(*n, *x).mass(0.5)))
        .collect();
    let members = [
        (0, 1, al),
        (0, 2, cf),
        (1, 2, al),
        (0, 3, cf),
        (1, 3, al),
        (2, 3, cf),
        (0, 4, al),
        (1, 4, cf),
        (2, 4, al),
        (3, 4, cf),
    ];
    for (k, (i, j, sec)) in members.into_iter().enumerate() {
        b.add_member(MemberDesc::new(format!("m{k}"), ids[i], ids[j], sec));
    }
    b.add_support(SupportDesc::fixed(ids[0], FixedDofs::ALL));
    supports(&mut b, ids[1], ids[2]);
    b.build().unwrap()
}

fn node(s: &Structure, i: usize) -> NodeId {
    s.node_by_name(["a", "b", "c", "d", "e"][i]).unwrap()
}

/// Settle the scene at `dt_k` (applied at once, damped) and return the worst member-force
/// error relative to the largest `fe` force.
fn settle(s: &Structure, assembly: AssemblyMode, dt_k: f64) -> (f64, f64, LoweredScene) {
    let fe = statics(
        s,
        &ThermalLoad::uniform(s, dt_k),
        &StaticsOptions::default(),
    )
    .unwrap();
    let solver = SolverSettings {
        dt: 2e-5,
        assembly,
        ..SolverSettings::default()
    };
    // Stiffness-proportional damping beta = 1e-3 s on members and support springs: the
    // softest mode (the 5e4 N/m spring on ~1 kg, ~200 rad/s) has a damping ratio of about
    // 0.1 and decays by e^-16 over the 0.4 s held; the stiff ones are overdamped.
    let scene = scene_from_structure_damped(s, solver, 1e-3).unwrap();
    let mut world = CreakWorld::new(&scene.model).unwrap();
    let channels = vec![dt_k; scene.model.channels()];
    for _ in 0..20_000 {
        world.step(&channels).unwrap();
    }
    let fmax = fe.members.iter().map(|m| m.force.abs()).fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for (i, m) in fe.members.iter().enumerate() {
        let k = scene.member_scene_index[i].unwrap();
        let f = world.member_force(k).unwrap();
        worst = worst.max((f - m.force).abs() / fmax);
    }
    (worst, fmax, scene)
}

#[test]
fn roller_supports_carry_their_reactions() {
    // B rolls along x (y, z fixed), C along y (x, z fixed).
    let s = truss("rollers", |b, nb, nc| {
        b.add_support(SupportDesc::fixed(nb, FixedDofs::parse("yz").unwrap()));
        b.add_support(SupportDesc::fixed(nc, FixedDofs::parse("xz").unwrap()));
    });
    let fe = statics(
        &s,
        &ThermalLoad::uniform(&s, 20.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    // The rollers do carry load: a reaction across the rolling direction.
    let rb = fe.reactions.iter().find(|r| r.node == node(&s, 1)).unwrap();
    assert!(rb.force.norm() > 1.0, "reaction at b {:?}", rb.force);
    for mode in [AssemblyMode::ImpulseOnly, AssemblyMode::MultibodyTree] {
        let (worst, fmax, scene) = settle(&s, mode, 20.0);
        assert_eq!(
            scene.partial_supports,
            vec!["b".to_string(), "c".to_string()]
        );
        assert_eq!(scene.model.restraints().len(), 2);
        println!("rollers, {mode:?}: worst member-force error {worst:.3e} of {fmax:.1} N");
        assert!(worst < 0.01, "{mode:?}: {worst:.3e} of {fmax:.1} N");
    }
}

#[test]
fn anisotropic_support_springs_act_per_axis() {
    // B: z fixed, springs 2e6 (x) and 5e5 (y); C: free, springs 1e6, 3e6, 5e4 N/m.
    let s = truss("springs", |b, nb, nc| {
        b.add_support(
            SupportDesc::fixed(nb, FixedDofs::parse("z").unwrap()).with_springs([2e6, 5e5, 0.0]),
        );
        b.add_support(SupportDesc::springs(nc, [1e6, 3e6, 5e4]));
    });
    for mode in [AssemblyMode::ImpulseOnly, AssemblyMode::MultibodyTree] {
        let (worst, fmax, scene) = settle(&s, mode, 20.0);
        assert_eq!(
            scene.anisotropic_springs,
            vec!["b".to_string(), "c".to_string()]
        );
        // Two spring axes at b (z is fixed), three at c.
        assert_eq!(scene.ground_springs.len(), 5);
        assert!(scene.model.suspensions().is_empty());
        println!(
            "anisotropic springs, {mode:?}: worst member-force error {worst:.3e} of {fmax:.1} N"
        );
        assert!(worst < 0.01, "{mode:?}: {worst:.3e} of {fmax:.1} N");
    }
    // The mean isotropic rate (what the scene used to do) gives other forces: the test
    // can tell the two apart.
    let iso = truss("iso", |b, nb, nc| {
        b.add_support(
            SupportDesc::fixed(nb, FixedDofs::parse("z").unwrap())
                .with_springs([1.25e6, 1.25e6, 0.0]),
        );
        let m = (1e6 + 3e6 + 5e4) / 3.0;
        b.add_support(SupportDesc::springs(nc, [m, m, m]));
    });
    let a = statics(
        &s,
        &ThermalLoad::uniform(&s, 20.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    let b = statics(
        &iso,
        &ThermalLoad::uniform(&iso, 20.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    let fmax = a.members.iter().map(|m| m.force.abs()).fold(0.0, f64::max);
    let diff = a
        .members
        .iter()
        .zip(&b.members)
        .map(|(x, y)| (x.force - y.force).abs() / fmax)
        .fold(0.0, f64::max);
    assert!(
        diff > 0.05,
        "isotropic and per-axis springs differ by {diff:.3e} only"
    );
}
