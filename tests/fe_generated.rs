//! Generated box trusses: URDF round trip, dense vs Lanczos modes, free-free trusses.

use thermal_creak::fe::{self, ModeOptions, StaticsOptions, ThermalLoad};
use thermal_creak::generate::{
    box_truss, BoxBoundary, BoxTrussParams, ClassJoints, Diagonals, FrictionJointSpec,
    FrictionLimits, JointClass,
};
use thermal_creak::urdf;

fn params(bays: usize) -> BoxTrussParams {
    let mut p = BoxTrussParams::new("gen");
    p.bays = bays;
    p.width = 0.5;
    p.bay_length = 0.6;
    p.fitting_mass = 0.05;
    p.diagonal.cte = 5e-6;
    p
}

#[test]
fn urdf_round_trip_matches_the_direct_structure() {
    let mut p = params(5);
    p.diagonals = Diagonals::Crossing;
    p.diagonal_cables = true;
    p.pretension = 200.0;
    p.friction_joints.push(FrictionJointSpec {
        name: "fj".into(),
        member: "longeron_b2_c1".into(),
        end_b: false,
        axis: None,
        limits: FrictionLimits::Forces { fs: 50.0, fk: 0.9 },
        tangential_stiffness: Some(1e7),
        seat: None,
    });
    let layout = box_truss(&p).unwrap();
    let direct = layout.to_structure().unwrap();
    let text = layout.to_urdf().unwrap();
    urdf_rs::read_from_string(&text).unwrap();
    let loaded = urdf::load_str(&text, "gen.urdf").unwrap();
    assert_eq!(direct.nodes().len(), loaded.nodes().len());
    assert_eq!(direct.members().len(), loaded.members().len());
    assert_eq!(direct.cables().len(), loaded.cables().len());
    assert!(!loaded.closures().is_empty());
    for (a, b) in direct.nodes().iter().zip(loaded.nodes()) {
        assert_eq!(a.name, b.name);
        assert!(
            (a.position - b.position).norm() < 1e-12,
            "{}: {} vs {}",
            a.name,
            a.position,
            b.position
        );
        assert_eq!(a.mass, b.mass);
    }
    for (a, b) in direct.members().iter().zip(loaded.members()) {
        assert_eq!(a.name, b.name);
        assert_eq!((a.a, a.b), (b.a, b.b));
        assert!((a.length - b.length).abs() < 1e-12);
    }
    let ja = &direct.friction_joints()[0];
    let jb = &loaded.friction_joints()[0];
    assert_eq!((ja.pin, ja.slider), (jb.pin, jb.slider));
    assert!((ja.axis.into_inner() - jb.axis.into_inner()).norm() < 1e-12);
    assert_eq!(jb.tangential_stiffness, Some(1e7));
    let load = ThermalLoad::uniform(&direct, 20.0);
    let ra = fe::statics(&direct, &load, &StaticsOptions::default()).unwrap();
    let rb = fe::statics(
        &loaded,
        &ThermalLoad::uniform(&loaded, 20.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    for (x, y) in ra.members.iter().zip(&rb.members) {
        assert!((x.force - y.force).abs() < 1e-6 * (1.0 + x.force.abs()));
    }
}

/// Friction joints at every longeron and batten end (`--friction-joints all`): the fittings
/// of one parity class (corner + frame odd) are reached by no diagonal and only through
/// sliders, so the spanning tree enters some joints from the slider side (parent the
/// slider, axis negated). The loaded structure has each such joint with pin and slider
/// swapped and its axis negated, and the same statics as the direct one.
#[test]
fn every_longeron_and_batten_end_a_joint_round_trips_through_urdf() {
    let mut p = params(3);
    p.diagonals = Diagonals::Crossing;
    ClassJoints {
        class: JointClass::All,
        limits: FrictionLimits::Forces { fs: 30.0, fk: 0.8 },
        tangential_stiffness: None,
        scatter: 0.1,
        seed: 7,
    }
    .add_to(&mut p)
    .unwrap();
    let layout = box_truss(&p).unwrap();
    let direct = layout.to_structure().unwrap();
    let text = layout.to_urdf().unwrap();
    urdf_rs::read_from_string(&text).unwrap();
    let loaded = urdf::load_str(&text, "all.urdf").unwrap();
    assert_eq!(direct.friction_joints().len(), 8 * 3 + 8 * 4);
    assert_eq!(
        direct.friction_joints().len(),
        loaded.friction_joints().len()
    );
    let mut reversed = 0;
    for a in direct.friction_joints() {
        let b = loaded
            .friction_joints()
            .iter()
            .find(|b| b.name == a.name)
            .unwrap();
        let ends = |s: &thermal_creak::structure::Structure, pin, slider| {
            (s.node(pin).name.clone(), s.node(slider).name.clone())
        };
        let ea = ends(&direct, a.pin, a.slider);
        let same = ea == ends(&loaded, b.pin, b.slider);
        let swapped = ea == ends(&loaded, b.slider, b.pin);
        let sign = if same { 1.0 } else { -1.0 };
        assert!(same || swapped, "joint {}", a.name);
        assert!((a.axis.into_inner() - sign * b.axis.into_inner()).norm() < 1e-12);
        reversed += usize::from(swapped);
    }
    assert!(reversed > 0 && reversed < direct.friction_joints().len());
    let ra = fe::statics(
        &direct,
        &ThermalLoad::uniform(&direct, 20.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    let rb = fe::statics(
        &loaded,
        &ThermalLoad::uniform(&loaded, 20.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    assert_eq!(ra.members.len(), rb.members.len());
    for (x, y) in ra.members.iter().zip(&rb.members) {
        assert!((x.force - y.force).abs() < 1e-6 * (1.0 + x.force.abs()));
    }
}

#[test]
fn lanczos_agrees_with_dense_eigen() {
    let mut p = params(30);
    p.diagonals = Diagonals::Crossing;
    let s = box_truss(&p).unwrap().to_structure().unwrap();
    let dense = fe::modes(
        &s,
        &ModeOptions {
            count: 15,
            dense_limit: 100_000,
            ..Default::default()
        },
    )
    .unwrap();
    let lanczos = fe::modes(
        &s,
        &ModeOptions {
            count: 15,
            dense_limit: 0,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!dense.lanczos && lanczos.lanczos);
    for (a, b) in dense.modes.iter().zip(&lanczos.modes) {
        assert!(
            (a.eigenvalue - b.eigenvalue).abs() < 1e-8 * a.eigenvalue,
            "{} vs {}",
            a.eigenvalue,
            b.eigenvalue
        );
        assert!(
            (a.modal_mass - b.modal_mass).abs() < 1e-4 * a.modal_mass
                || (a.frequency_hz - b.frequency_hz).abs() < 1e-9 * a.frequency_hz
        );
    }
}

#[test]
fn free_free_box_truss_has_six_rigid_modes() {
    let mut p = params(12);
    p.boundary = BoxBoundary::Free;
    p.diagonals = Diagonals::Crossing;
    let s = box_truss(&p).unwrap().to_structure().unwrap();
    for dense_limit in [100_000, 0] {
        let m = fe::modes(
            &s,
            &ModeOptions {
                count: 10,
                dense_limit,
                ..Default::default()
            },
        )
        .unwrap();
        let top = m.modes.last().unwrap().eigenvalue;
        let rigid = m
            .modes
            .iter()
            .filter(|x| x.eigenvalue.abs() < 1e-6 * top)
            .count();
        assert_eq!(
            rigid,
            6,
            "dense_limit {dense_limit}: {:?}",
            m.frequencies_hz()
        );
    }
    // Uniform temperature on a free truss with one CTE per family still stresses it
    // (diagonals differ), but the reactions of the 3-2-1 restraint vanish.
    let r = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, 30.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    assert!(r.members.iter().any(|m| m.force.abs() > 1.0));
    let fmax = r.members.iter().map(|m| m.force.abs()).fold(0.0, f64::max);
    for re in &r.reactions {
        assert!(re.force.norm() < 1e-8 * fmax);
    }
}
