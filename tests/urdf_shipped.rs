//! The shipped URDF files: they load, pass check_urdf and urdf-rs, with expected counts.

use std::path::PathBuf;
use std::process::Command;

use thermal_creak::reduce::{reduce, ReduceOptions};
use thermal_creak::structure::Structure;
use thermal_creak::urdf;

fn path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("urdf")
        .join(name)
}

fn load(name: &str) -> Structure {
    let p = path(name);
    urdf_rs::read_file(&p).unwrap_or_else(|e| panic!("urdf-rs rejects {name}: {e}"));
    urdf::load_file(&p).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn every_shipped_file_passes_check_urdf() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("urdf");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "urdf"))
        .collect();
    files.sort();
    assert!(files.len() >= 5, "{files:?}");
    let have_tool = Command::new("check_urdf").arg("--help").output().is_ok();
    for f in &files {
        urdf_rs::read_file(f).unwrap_or_else(|e| panic!("urdf-rs rejects {}: {e}", f.display()));
        urdf::load_file(f).unwrap_or_else(|e| panic!("{e}"));
        if have_tool {
            let out = Command::new("check_urdf").arg(f).output().unwrap();
            assert!(
                out.status.success(),
                "check_urdf {}: {}{}",
                f.display(),
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
        } else {
            eprintln!("check_urdf not installed: only urdf-rs and the loader checked");
        }
    }
}

#[test]
fn creak_element_reduces_to_its_nice_numbers() {
    let s = load("creak_element.urdf");
    assert_eq!(s.nodes().len(), 3);
    assert_eq!(s.members().len(), 2);
    assert_eq!(s.friction_joints().len(), 1);
    let j = s.friction_joint_by_name("element").unwrap();
    let r = reduce(&s, j, &ReduceOptions::default()).unwrap();
    assert!((r.k1 - 1e6).abs() < 1e-6, "k1 {}", r.k1);
    assert!((r.k2 - 1e6).abs() < 1e-6, "k2 {}", r.k2);
    assert!((r.kappa - 1.0).abs() < 1e-12);
    assert!(r.alpha_r.abs() < 1e-15);
    assert!((r.fs - 10.0).abs() < 1e-12);
    assert!((r.fk - 0.8).abs() < 1e-12);
    assert!((r.x_star - 1e-5).abs() < 1e-15);
    assert!((r.xi1t - 1.0).abs() < 1e-9, "xi1t per K {}", r.xi1t);
    assert!((r.xi1t_cr - 2.0).abs() < 1e-12);
    // m1 = pin fitting 1 kg + consistent share of the 0.01 kg bar (m/3).
    assert!((r.m1 - (1.0 + 0.01 / 3.0)).abs() < 1e-9, "m1 {}", r.m1);
    // m2: bar 0.01 kg with a 1 kg tip: beta tan beta = 0.01.
    assert!((r.m2 - 1.0033).abs() < 1e-3, "m2 {}", r.m2);
    assert!((r.omega - (1e6 / r.m1).sqrt()).abs() < 1e-9);
    // Element and full FE agree on the stuck interface force: k/2 * 1e-5 per K.
    assert!((r.element_force - 5.0).abs() < 1e-9, "{}", r.element_force);
    assert!((r.fe_force - 5.0).abs() < 1e-9, "{}", r.fe_force);
}

#[test]
fn slip_joint_springs_match_spec_b() {
    let s = load("slip_joint.urdf");
    assert_eq!(s.members().len(), 3);
    assert_eq!(
        s.groups(),
        vec!["aluminum".to_string(), "composite".to_string()]
    );
    let j = s.friction_joint_by_name("right_bolt").unwrap();
    let r = reduce(&s, j, &ReduceOptions::default()).unwrap();
    let l = 0.1524;
    let k1 = 2.0 * 69e9 * (0.0254 * 0.003175) / l;
    let k2 = 92e9 * (0.0254 * 0.001016) / l;
    assert!((r.k1 - k1).abs() < 1e-9 * k1, "{} vs {k1}", r.k1);
    assert!((r.k2 - k2).abs() < 1e-9 * k2, "{} vs {k2}", r.k2);
    assert!(r.alpha_r.abs() < 1e-15);
    assert!((r.x1t - 23.6e-6 * l).abs() < 1e-15);
    assert!((r.fk - 0.99).abs() < 1e-12);
    let fs = 0.063 * 1779.29;
    assert!((r.fs - fs).abs() < 1e-9);
    assert!((r.fe_force - r.element_force).abs() < 1e-9 * r.fe_force.abs());
}

#[test]
fn generated_reference_files_are_up_to_date() {
    for name in thermal_creak::generate::REFERENCE_NAMES {
        let text = thermal_creak::generate::reference_layout(name)
            .unwrap()
            .to_urdf()
            .unwrap();
        let shipped = std::fs::read_to_string(path(&format!("{name}.urdf"))).unwrap();
        assert!(
            text == shipped,
            "urdf/{name}.urdf differs from `creak generate reference {name}`"
        );
    }
}

#[test]
fn generated_all_joints_files_are_up_to_date() {
    use thermal_creak::generate::{reference_layout_with, ClassJoints, JointClass};
    for name in ["mode", "ipex"] {
        let own = thermal_creak::generate::reference_layout(name)
            .unwrap()
            .joints[0]
            .limits;
        let class = ClassJoints {
            class: JointClass::Longerons,
            limits: own,
            tangential_stiffness: None,
            scatter: 0.2,
            seed: 7,
        };
        let layout = reference_layout_with(name, Some(&class)).unwrap();
        // Every longeron end live: two per longeron (16 on MODE, 36 on IPEX).
        assert_eq!(layout.joints.len(), if name == "mode" { 32 } else { 72 });
        let text = layout.to_urdf().unwrap();
        let shipped = std::fs::read_to_string(path(&format!("{name}_all_joints.urdf"))).unwrap();
        assert!(
            text == shipped,
            "urdf/{name}_all_joints.urdf differs from `creak generate reference {name} --friction-joints longerons --friction-scatter 0.2 --seed 7`"
        );
    }
}

#[test]
fn mode_truss_counts_preload_and_suspension() {
    let s = load("mode.urdf");
    // 5 frames x 4 fittings + 1 slider node.
    assert_eq!(s.nodes().len(), 21);
    // 16 longerons + 20 battens + 5 frame diagonals; 4 bays x 4 faces x 2 cables.
    assert_eq!(s.members().len(), 41);
    assert_eq!(s.cables().len(), 32);
    assert_eq!(s.groups(), vec!["batten", "diagonal", "longeron"]);
    let r = thermal_creak::fe::statics(
        &s,
        &thermal_creak::fe::ThermalLoad::zero(&s),
        &Default::default(),
    )
    .unwrap();
    let mean: f64 = r.cables.iter().map(|c| c.tension).sum::<f64>() / r.cables.len() as f64;
    assert!((mean - 111.0).abs() < 1e-6, "mean cable tension {mean}");
    let m = thermal_creak::fe::modes(&s, &Default::default()).unwrap();
    // Six suspension modes near 2 Hz, then the elastic modes far above.
    for x in &m.modes[..6] {
        assert!(
            x.frequency_hz > 1.5 && x.frequency_hz < 3.5,
            "{}",
            x.frequency_hz
        );
    }
    assert!(m.modes[6].frequency_hz > 50.0);
}

#[test]
fn ipex_counts_and_longeron_preload() {
    let s = load("ipex.urdf");
    assert_eq!(s.nodes().len(), 41);
    assert_eq!(s.members().len(), 36 + 40 + 2);
    assert_eq!(s.cables().len(), 72);
    assert!(
        s.nodes()
            .iter()
            .filter(|n| n.group.as_deref() == Some("fitting"))
            .count()
            == 40
    );
    assert_eq!(s.friction_joints().len(), 1);
    let r = thermal_creak::fe::statics(
        &s,
        &thermal_creak::fe::ThermalLoad::zero(&s),
        &Default::default(),
    )
    .unwrap();
    let max_c = s
        .members()
        .iter()
        .zip(&r.members)
        .filter(|(m, _)| m.group == "longeron")
        .map(|(_, f)| -f.force)
        .fold(0.0, f64::max);
    assert!((max_c - 1780.0).abs() < 1e-6, "{max_c}");
    let j = s.friction_joint_by_name("bay1_longeron_ball").unwrap();
    let red = reduce(&s, j, &ReduceOptions::default()).unwrap();
    assert!((red.fk - 0.9).abs() < 1e-12);
    assert!((red.fe_force - red.element_force).abs() < 1e-6 * red.fe_force.abs().max(1.0));
}

#[test]
fn petal_is_a_tenth_of_a_hertz_and_slips_at_its_tip() {
    let s = load("petal.urdf");
    let j = s.friction_joint_by_name("tip_latch").unwrap();
    assert!((s.friction_joint(j).static_force - 0.125).abs() < 1e-15);
    // Bare cantilever (latch removed): first mode 0.1 Hz.
    let latch = s.member_by_name("latch").unwrap();
    let m = thermal_creak::fe::modes(
        &s,
        &thermal_creak::fe::ModeOptions {
            count: 1,
            removed_members: vec![latch],
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        (m.modes[0].frequency_hz - 0.1).abs() < 1e-6,
        "{}",
        m.modes[0].frequency_hz
    );
    // A through-thickness difference (+1 K on top, -1 K at the bottom) bends the tip.
    let t0 = s.reference_temperature();
    let temps: Vec<f64> = s
        .members()
        .iter()
        .map(|mm| {
            // Section 0.1 m deep, z from 0 to 0.1: top above 0.05, bottom below.
            let z = 0.5 * (s.node(mm.a).position.z + s.node(mm.b).position.z) - 0.05;
            t0 + if z > 1e-9 {
                1.0
            } else if z < -1e-9 {
                -1.0
            } else {
                0.0
            }
        })
        .collect();
    let load = thermal_creak::fe::ThermalLoad::from_temperatures(&s, &temps, &[]).unwrap();
    let r = reduce(
        &s,
        j,
        &ReduceOptions {
            load: Some(load),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(r.kappa > 1e5, "kappa {}", r.kappa);
    // Spec E's Rayleigh-Ritz reduction of a cantilever slipping at its tip:
    // q_t = alpha dT_m l^2 / (2 h) for dT_m = 2 K through h = 0.1 m (exact for the truss).
    let qt = 20e-6 * 2.0 * 64.0 / (2.0 * 0.1);
    assert!(
        (r.x1t.abs() - qt).abs() < 1e-9 * qt,
        "x1t {} vs {qt}",
        r.x1t
    );
    // K = 3 E I / l^3 with I = 4 A (h/2)^2 of the longerons; the truss is a little softer
    // (diagonal shear flexibility): within 5 %.
    let e = s
        .member(s.member_by_name("longeron_b0_c0").unwrap())
        .section
        .youngs_modulus;
    let a = std::f64::consts::PI * 0.004f64.powi(2) / 4.0;
    let k_rr = 3.0 * e * 4.0 * a * 0.05f64.powi(2) / 512.0;
    assert!(r.k1 < k_rr && r.k1 > 0.95 * k_rr, "k1 {} vs {k_rr}", r.k1);
    // M = sum of m phi^2 with the cubic shape phi = (3 xi^2 - xi^3)/2: frames of four 0.2 kg
    // fittings plus 0.24 of the member mass (latch excluded): within 5 %.
    let phi = |xi: f64| (3.0 * xi * xi - xi.powi(3)) / 2.0;
    let frames: f64 = (1..=8).map(|k| 0.8 * phi(k as f64 / 8.0).powi(2)).sum();
    let members: f64 = s
        .members()
        .iter()
        .filter(|m| m.group != "latch")
        .map(|m| m.mass())
        .sum();
    let m_rr = frames + 0.24 * members;
    assert!((r.m1 - m_rr).abs() < 0.05 * m_rr, "m1 {} vs {m_rr}", r.m1);
    // The element's omega is close to the petal's 0.628 rad/s.
    assert!((r.omega - 0.628).abs() < 0.05 * 0.628, "omega {}", r.omega);
    assert!(r.alpha_r.abs() < 1e-12);
    assert!(r.x1t.abs() > 0.0);
    assert!((r.fk - 0.5).abs() < 1e-12);
}

/// The complete example in docs/urdf-extension.md loads and reduces like the shipped file.
#[test]
fn documented_example_loads() {
    let doc = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/urdf-extension.md"),
    )
    .unwrap();
    let start = doc.find("```xml\n<?xml").expect("complete example") + "```xml\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let text = &doc[start..end];
    urdf_rs::read_from_string(text).unwrap();
    let s = urdf::load_str(text, "docs example").unwrap();
    assert_eq!(s.members()[0].thermal.absorptivity, Some(0.3));
    let r = reduce(
        &s,
        s.friction_joint_by_name("element").unwrap(),
        &ReduceOptions::default(),
    )
    .unwrap();
    assert!((r.k1 - 1e6).abs() < 1e-6 && (r.k2 - 1e6).abs() < 1e-6);
    assert!((r.xi1t_cr - 2.0).abs() < 1e-12);
}
