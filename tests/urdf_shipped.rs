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
