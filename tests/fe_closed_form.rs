//! Linear statics and modes against hand calculations.

use thermal_creak::fe::{self, MassModel, ModeOptions, StaticsOptions, ThermalLoad};
use thermal_creak::structure::{
    Boundary, CableDesc, FixedDofs, FrictionJointDesc, MemberDesc, NodeDesc, Section,
    StructureBuilder, StructureError, SupportDesc,
};

fn yz() -> FixedDofs {
    FixedDofs::parse("yz").unwrap()
}

#[test]
fn restrained_bar_force_is_e_a_alpha_dt() {
    let (e, a, alpha, dt) = (70e9, 2e-4, 23.6e-6, 12.5);
    let sec = Section::new(e, a, alpha, 2700.0);
    let mut b = StructureBuilder::new("bar");
    let n0 = b.add_node(NodeDesc::new("n0", [0.0, 0.0, 0.0]));
    let n1 = b.add_node(NodeDesc::new("n1", [0.4, 0.0, 0.0]));
    let n2 = b.add_node(NodeDesc::new("n2", [1.0, 0.0, 0.0]));
    b.add_member(MemberDesc::new("left", n0, n1, sec));
    b.add_member(MemberDesc::new("right", n1, n2, sec));
    b.add_support(SupportDesc::fixed(n0, FixedDofs::ALL));
    b.add_support(SupportDesc::fixed(n1, yz()));
    b.add_support(SupportDesc::fixed(n2, FixedDofs::ALL));
    let s = b.build().unwrap();
    let r = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, dt),
        &StaticsOptions::default(),
    )
    .unwrap();
    let expect = -e * a * alpha * dt;
    for m in &r.members {
        assert!(
            (m.force - expect).abs() < 1e-9 * expect.abs(),
            "{} vs {expect}",
            m.force
        );
        assert!((m.thermal_force - expect).abs() < 1e-9 * expect.abs());
    }
    // The middle node does not move; the walls push inward.
    assert!(r.displacements[1].norm() < 1e-15);
    assert!((r.reactions[0].force.x + expect).abs() < 1e-6);
    assert!((r.reactions[2].force.x - expect).abs() < 1e-6);
}

/// Planar a x b rectangle with both diagonals (one redundant), different CTEs and
/// rigidities per member family; the unit-load method gives the redundant force
/// X = -delta_10 / delta_11 and every member force X n_i.
#[test]
fn braced_rectangle_matches_the_unit_load_method() {
    let (a, bh): (f64, f64) = (1.2, 0.5);
    let d = (a * a + bh * bh).sqrt();
    let (eh, ah, alh) = (70e9, 3e-4, 23e-6);
    let (ev, av, alv) = (120e9, 2e-4, 4e-6);
    let (ed, ad, ald) = (200e9, 1e-4, 13e-6);
    let dt = -40.0;
    let mut b = StructureBuilder::new("rect");
    let p = [[0.0, 0.0], [a, 0.0], [a, bh], [0.0, bh]];
    let n: Vec<_> = p
        .iter()
        .enumerate()
        .map(|(i, q)| b.add_node(NodeDesc::new(format!("n{i}"), [q[0], q[1], 0.0])))
        .collect();
    let h = Section::new(eh, ah, alh, 1000.0);
    let v = Section::new(ev, av, alv, 1000.0);
    let dg = Section::new(ed, ad, ald, 1000.0);
    b.add_member(MemberDesc::new("bottom", n[0], n[1], h));
    b.add_member(MemberDesc::new("top", n[3], n[2], h));
    b.add_member(MemberDesc::new("right", n[1], n[2], v));
    b.add_member(MemberDesc::new("left", n[0], n[3], v));
    b.add_member(MemberDesc::new("d02", n[0], n[2], dg));
    b.add_member(MemberDesc::new("d13", n[1], n[3], dg));
    b.add_support(SupportDesc::fixed(n[0], FixedDofs::ALL));
    b.add_support(SupportDesc::fixed(n[1], yz()));
    b.add_support(SupportDesc::fixed(n[2], FixedDofs::parse("z").unwrap()));
    b.add_support(SupportDesc::fixed(n[3], FixedDofs::parse("z").unwrap()));
    let s = b.build().unwrap();
    let r = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, dt),
        &StaticsOptions::default(),
    )
    .unwrap();
    let nh = -a / d;
    let nv = -bh / d;
    let d10 = dt * (2.0 * nh * alh * a + 2.0 * nv * alv * bh + 2.0 * ald * d);
    let d11 = 2.0 * nh * nh * a / (eh * ah) + 2.0 * nv * nv * bh / (ev * av) + 2.0 * d / (ed * ad);
    let x = -d10 / d11;
    let expect = [x * nh, x * nh, x * nv, x * nv, x, x];
    for (m, e) in r.members.iter().zip(expect) {
        assert!(
            (m.force - e).abs() < 1e-8 * x.abs(),
            "{:?}: {} vs {e}",
            m.id,
            m.force
        );
    }
    // Self-equilibrated: no reactions.
    for re in &r.reactions {
        assert!(re.force.norm() < 1e-8 * x.abs());
    }
}

fn cantilever(nel: usize, len: f64) -> thermal_creak::structure::Structure {
    let sec = Section::new(70e9, 1e-4, 0.0, 2700.0);
    let mut b = StructureBuilder::new("rod");
    let nodes: Vec<_> = (0..=nel)
        .map(|i| {
            b.add_node(NodeDesc::new(
                format!("n{i}"),
                [len * i as f64 / nel as f64, 0.0, 0.0],
            ))
        })
        .collect();
    for i in 0..nel {
        b.add_member(MemberDesc::new(
            format!("e{i}"),
            nodes[i],
            nodes[i + 1],
            sec,
        ));
    }
    b.add_support(SupportDesc::fixed(nodes[0], FixedDofs::ALL));
    for &n in &nodes[1..] {
        b.add_support(SupportDesc::fixed(n, yz()));
    }
    b.build().unwrap()
}

/// Fixed-free rod: the discrete modes are sin(j theta_n), theta_n = (2n-1) pi / (2N), with
/// omega^2 = 6 c^2 (1 - cos theta) / (h^2 (2 + cos theta)) (consistent mass) and
/// 4 c^2 sin^2(theta/2) / h^2 (lumped); both tend to (2n-1) pi c / (2 L).
#[test]
fn cantilever_rod_axial_modes() {
    let (nel, len) = (40, 2.0);
    let s = cantilever(nel, len);
    let c2 = 70e9 / 2700.0;
    let h = len / nel as f64;
    for (mass_model, dense_limit) in [
        (MassModel::Consistent, 600),
        (MassModel::Lumped, 600),
        (MassModel::Consistent, 0),
    ] {
        let m = fe::modes(
            &s,
            &ModeOptions {
                count: 4,
                mass_model,
                dense_limit,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(m.lanczos, dense_limit == 0);
        for (i, mode) in m.modes.iter().enumerate() {
            let theta = (2 * i + 1) as f64 * std::f64::consts::PI / (2.0 * nel as f64);
            let w2 = match mass_model {
                MassModel::Consistent => {
                    6.0 * c2 * (1.0 - theta.cos()) / (h * h * (2.0 + theta.cos()))
                }
                MassModel::Lumped => 4.0 * c2 * (theta / 2.0).sin().powi(2) / (h * h),
            };
            assert!(
                (mode.eigenvalue - w2).abs() < 1e-8 * w2,
                "mode {i}: {} vs {w2}",
                mode.eigenvalue
            );
            let cont = (2 * i + 1) as f64 * std::f64::consts::PI * c2.sqrt()
                / (2.0 * len)
                / (2.0 * std::f64::consts::PI);
            assert!((mode.frequency_hz - cont).abs() < 0.2 * theta * theta * cont);
        }
    }
}

#[test]
fn cables_go_slack_and_report_their_slack_temperature() {
    // A strut held in compression by a parallel pretensioned cable between fixed walls:
    // strut n0-n1 (both walls fixed at n0; n1 free along x), cable n0-n1.
    let strut = Section::new(70e9, 1e-4, 23e-6, 2700.0);
    let wire = Section::new(200e9, 1e-6, 0.0, 7900.0);
    let mut b = StructureBuilder::new("pre");
    let n0 = b.add_node(NodeDesc::new("n0", [0.0, 0.0, 0.0]));
    let n1 = b.add_node(NodeDesc::new("n1", [1.0, 0.0, 0.0]).mass(0.1));
    b.add_member(MemberDesc::new("strut", n0, n1, strut));
    b.add_cable(
        CableDesc::new("wire", n0, n1, wire)
            .pretension(100.0)
            .group("diagonal"),
    );
    b.add_support(SupportDesc::fixed(n0, FixedDofs::ALL));
    b.add_support(SupportDesc::fixed(n1, yz()));
    let s = b.build().unwrap();
    let (k1, k2) = (70e9 * 1e-4, 200e9 * 1e-6);
    // Preload: cable lack of fit P/k2 shared in series -> tension P k1/(k1+k2).
    let r0 = fe::statics(&s, &ThermalLoad::zero(&s), &StaticsOptions::default()).unwrap();
    let t0 = 100.0 * k1 / (k1 + k2);
    assert!((r0.cables[0].tension - t0).abs() < 1e-9 * t0);
    assert!((r0.members[0].force + t0).abs() < 1e-9 * t0);
    // Heating the strut stretches the cable: dT_slack is negative (cooling slackens it).
    let dt = 1.0;
    let r1 = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, dt),
        &StaticsOptions::default(),
    )
    .unwrap();
    let per_k = k1 * k2 / (k1 + k2) * 23e-6;
    assert!((r1.cables[0].thermal_tension - per_k).abs() < 1e-9 * per_k);
    let slack_dt = r1.cables[0].slack_factor.unwrap() * dt;
    assert!((slack_dt + t0 / per_k).abs() < 1e-9 * slack_dt.abs());
    let r2 = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, 1.5 * slack_dt),
        &StaticsOptions::default(),
    )
    .unwrap();
    assert!(r2.cables[0].slack);
    assert_eq!(r2.cables[0].tension, 0.0);
    assert!(r2.members[0].force.abs() < 1e-9);
}

/// The creak element's two springs: F = k1 k2 / (k1 + k2) (x1t - x2t - dx), dx = -slip.
#[test]
fn friction_joint_interface_force_and_slip_temperature() {
    let (k1, k2) = (1e6, 4e6);
    let (a1, a2) = (1e-5, 0.3e-5);
    let mut b = StructureBuilder::new("element");
    let g = b.add_node(NodeDesc::new("ground", [0.0, 0.0, 0.0]));
    let pin = b.add_node(NodeDesc::new("pin", [1.0, 0.0, 0.0]).mass(1.0));
    let sl = b.add_node(NodeDesc::new("slider", [1.0, 0.0, 0.0]).mass(1.0));
    b.add_member(MemberDesc::new(
        "k1",
        g,
        pin,
        Section::new(k1, 1.0, a1, 1.0),
    ));
    b.add_member(MemberDesc::new("k2", g, sl, Section::new(k2, 1.0, a2, 1.0)));
    b.add_friction_joint(FrictionJointDesc::new(
        "fj",
        pin,
        sl,
        [1.0, 0.0, 0.0],
        10.0,
        8.0,
    ));
    b.add_support(SupportDesc::fixed(g, FixedDofs::ALL));
    b.add_support(SupportDesc::fixed(pin, yz()));
    let s = b.build().unwrap();
    let ks = k1 * k2 / (k1 + k2);
    let dt = 3.0;
    let slip = 2e-6;
    let r = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, dt),
        &StaticsOptions {
            slip_offsets: Some(vec![slip]),
            ..Default::default()
        },
    )
    .unwrap();
    let f = ks * (a1 * dt - a2 * dt + slip);
    let j = &r.joints[0];
    assert!(
        (j.interface_force - f).abs() < 1e-9 * f,
        "{} vs {f}",
        j.interface_force
    );
    assert!(j.transverse_force < 1e-9);
    let slip_dt = j.slip_factor.unwrap() * dt;
    let expect = (10.0 - ks * slip) / (ks * (a1 - a2));
    assert!((slip_dt - expect).abs() < 1e-9 * expect);
}

#[test]
fn mechanism_is_reported_with_its_free_node() {
    let sec = Section::new(70e9, 1e-4, 0.0, 2700.0);
    let mut b = StructureBuilder::new("mech");
    let n0 = b.add_node(NodeDesc::new("n0", [0.0, 0.0, 0.0]));
    let n1 = b.add_node(NodeDesc::new("n1", [1.0, 0.0, 0.0]));
    b.add_member(MemberDesc::new("bar", n0, n1, sec));
    b.add_support(SupportDesc::fixed(n0, FixedDofs::ALL));
    b.add_support(SupportDesc::fixed(n1, FixedDofs::parse("z").unwrap()));
    let s = b.build().unwrap();
    match fe::check_stability(&s) {
        Err(fe::FeError::Structure(StructureError::Mechanism {
            node, direction, ..
        })) => {
            assert_eq!(node, "n1");
            assert!((direction[1].abs() - 1.0).abs() < 1e-9, "{direction:?}");
        }
        other => panic!("expected a mechanism, got {other:?}"),
    }
}

#[test]
fn free_free_tetrahedron_has_six_rigid_modes_and_no_thermal_reactions() {
    let sec = Section::new(70e9, 1e-4, 23e-6, 2700.0);
    let mut b = StructureBuilder::new("tet").boundary(Boundary::Free);
    let p = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let n: Vec<_> = p
        .iter()
        .enumerate()
        .map(|(i, q)| b.add_node(NodeDesc::new(format!("n{i}"), *q).mass(0.1)))
        .collect();
    let mut k = 0;
    for i in 0..4 {
        for j in i + 1..4 {
            b.add_member(MemberDesc::new(format!("m{k}"), n[i], n[j], sec));
            k += 1;
        }
    }
    let s = b.build().unwrap();
    fe::check_stability(&s).unwrap();
    let r = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, 50.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    for m in &r.members {
        assert!(
            m.force.abs() < 1e-6,
            "uniform CTE: statically determinate, no force"
        );
    }
    let m = fe::modes(
        &s,
        &ModeOptions {
            count: 12,
            ..Default::default()
        },
    )
    .unwrap();
    let fmax = m.modes.last().unwrap().frequency_hz;
    let rigid = m
        .modes
        .iter()
        .filter(|x| x.frequency_hz < 1e-6 * fmax)
        .count();
    assert_eq!(rigid, 6);
}
