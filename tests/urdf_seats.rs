//! Seats in URDF: `<creak:friction>` on a continuous (or revolute) joint between two node
//! links is a pin in a clevis; with `seat="ball"` a ball in a socket. Load-dependent limits
//! (`mu_static` + `radius` without `normal_load`), fixed moments, and located errors.

use std::process::Command;

use thermal_creak::structure::{SlipKind, StructureError};
use thermal_creak::urdf::{load_str, LoadError, LoadErrorKind};

const BASE: &str = r#"<?xml version="1.0"?>
<robot name="t" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15"/>
  <link name="ground"/>
  <link name="bar1">
    <creak:member group="g" youngs_modulus="1e10" area="1e-4" cte="1e-5" density="100" length="1"/>
  </link>
  <link name="socket"><creak:fitting mass="1"/></link>
  <link name="ball"><creak:fitting mass="1"/></link>
  <link name="bar2">
    <creak:member group="g" youngs_modulus="1e10" area="1e-4" cte="0" density="100"/>
  </link>
  <joint name="j1" type="fixed"><parent link="ground"/><child link="bar1"/></joint>
  <joint name="j2" type="fixed"><origin xyz="1 0 0"/><parent link="bar1"/><child link="socket"/></joint>
  <joint name="seat" type="continuous">
    <parent link="socket"/><child link="ball"/><axis xyz="0 0 1"/>
    <creak:friction seat="ball" mu_static="0.2" mu_kinetic="0.16" radius="0.005" contact_half_angle="0.7853981633974483" preload="50"/>
  </joint>
  <joint name="j3" type="fixed"><origin xyz="-1 0 0"/><parent link="ball"/><child link="bar2"/></joint>
  <creak:closure id="c" a="bar2" b="ground"/>
  <creak:support ref="ground" fix="xyz"/>
  <creak:support ref="socket" fix="yz"/>
</robot>
"#;

fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "`{from}` not in BASE");
    BASE.replacen(from, to, 1)
}

fn err(text: &str) -> LoadError {
    match load_str(text, "test.urdf") {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

/// 1-based (line, column) of the first occurrence of `needle`.
fn pos(text: &str, needle: &str) -> (u32, u32) {
    let at = text.find(needle).unwrap();
    let line = text[..at].matches('\n').count() as u32 + 1;
    let col = (at - text[..at].rfind('\n').map(|i| i + 1).unwrap_or(0)) as u32 + 1;
    (line, col)
}

#[test]
fn ball_seat_with_load_dependent_limits() {
    let s = load_str(BASE, "test.urdf").unwrap();
    let j = &s.friction_joints()[0];
    assert_eq!(j.kind, SlipKind::Ball);
    let n = j.normal_load.expect("load-dependent");
    let r_eff = 0.005 * std::f64::consts::FRAC_PI_4.sin();
    assert_eq!(n.mu_static, 0.2);
    assert_eq!(n.mu_kinetic, 0.16);
    assert!((n.arm - r_eff).abs() < 1e-15);
    assert_eq!(n.preload, 50.0);
    // With 1780 N through the seat: Ms = mu_s (N + preload) r_eff.
    let ms = j.static_limit_at(1780.0);
    assert!((ms - 0.2 * 1830.0 * r_eff).abs() < 1e-12);
    assert!((j.kinetic_limit_at(1780.0) - 0.16 * 1830.0 * r_eff).abs() < 1e-12);
    // Without load only the preload presses it.
    assert!((j.static_force - 0.2 * 50.0 * r_eff).abs() < 1e-15);
    assert!((j.friction_ratio() - 0.8).abs() < 1e-15);
    // A ball's normal load is its members' compression; tension lifts it.
    let e = nalgebra::Vector3::x();
    assert_eq!(j.normal_from_members(&[(-1780.0, e)]), 1780.0);
    assert!(j.normal_from_members(&[(10.0, e)]) < 0.0);
}

#[test]
fn pin_seat_with_a_fixed_moment() {
    let t = edit(
        r#"<creak:friction seat="ball" mu_static="0.2" mu_kinetic="0.16" radius="0.005" contact_half_angle="0.7853981633974483" preload="50"/>"#,
        r#"<creak:friction static_moment="2.5" kinetic_ratio="0.9"/>"#,
    );
    let s = load_str(&t, "test.urdf").unwrap();
    let j = &s.friction_joints()[0];
    assert_eq!(j.kind, SlipKind::Pin);
    assert!(j.normal_load.is_none());
    assert_eq!(j.static_force, 2.5);
    assert!((j.kinetic_force - 2.25).abs() < 1e-15);
    assert_eq!(j.axis.into_inner(), nalgebra::Vector3::z());
    // A pin's normal load is the magnitude of the force through it.
    let e = nalgebra::Vector3::x();
    assert_eq!(j.normal_from_members(&[(-300.0, e)]), 300.0);
    // Fixed coefficients: mu N r with a stated normal load.
    let t = edit(
        r#"<creak:friction seat="ball" mu_static="0.2" mu_kinetic="0.16" radius="0.005" contact_half_angle="0.7853981633974483" preload="50"/>"#,
        r#"<creak:friction mu_static="0.2" mu_kinetic="0.1" radius="0.004" normal_load="1000"/>"#,
    );
    let s = load_str(&t, "test.urdf").unwrap();
    let j = &s.friction_joints()[0];
    assert!((j.static_force - 0.8).abs() < 1e-15);
    assert!((j.kinetic_force - 0.4).abs() < 1e-15);
}

#[test]
fn negative_radius_is_located() {
    let t = edit(r#"radius="0.005""#, r#"radius="-0.005""#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::NonPhysical { attribute, .. } if attribute == "radius"),
        "{e}"
    );
    // Errors point at the attribute's value.
    let (l, c) = pos(&t, "radius=\"-0.005\"");
    assert_eq!((e.line, e.column), (l, c + 8));
}

#[test]
fn kinetic_above_static_is_located() {
    let t = edit(r#"mu_kinetic="0.16""#, r#"mu_kinetic="0.3""#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::NonPhysical { attribute, .. } if attribute == "mu_kinetic"),
        "{e}"
    );
    let (l, c) = pos(&t, "mu_kinetic=\"0.3\"");
    assert_eq!((e.line, e.column), (l, c + 12));
    assert!(e.to_string().contains("mu_static"), "{e}");
}

#[test]
fn seat_with_no_compressive_path_is_located() {
    // Its only slipping member is not at the ball.
    let t = edit(
        r#"preload="50"/>"#,
        r#"preload="50" slipping_members="bar1"/>"#,
    );
    let e = err(&t);
    assert!(
        matches!(
            &e.kind,
            LoadErrorKind::Structure(StructureError::NoCompressivePath { node, .. }) if node == "ball"
        ),
        "{e}"
    );
    assert_eq!(e.line, pos(&t, "<joint name=\"seat\"").0);
}

#[test]
fn seat_attribute_mistakes_are_located() {
    for (from, to, needle) in [
        (r#"seat="ball""#, r#"seat="cup""#, "seat=\"cup\""),
        (
            r#"contact_half_angle="0.7853981633974483""#,
            r#"contact_half_angle="2""#,
            "contact_half_angle=\"2\"",
        ),
        (r#"preload="50""#, r#"preload="-1""#, "preload=\"-1\""),
    ] {
        let t = edit(from, to);
        let e = err(&t);
        assert_eq!(e.line, pos(&t, needle).0, "{to}: {e}");
    }
    // A force limit on a seat, a missing radius.
    let t = edit(r#"mu_static="0.2""#, r#"static_force="10""#);
    let e = err(&t);
    assert!(e.to_string().contains("static_moment"), "{e}");
    let t = edit(
        r#" radius="0.005" contact_half_angle="0.7853981633974483""#,
        "",
    );
    let e = err(&t);
    assert!(e.to_string().contains("radius"), "{e}");
    // A seat on a fixed joint is not a seat: friction needs a moving joint type.
    let t = edit(r#"type="continuous""#, r#"type="fixed""#);
    let e = err(&t);
    assert!(e.to_string().contains("revolute"), "{e}");
}

#[test]
fn check_exits_2_on_a_bad_seat() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad_seat.urdf");
    std::fs::write(&p, edit(r#"radius="0.005""#, r#"radius="-1""#)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .args(["check", p.to_str().unwrap()])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let (line, col) = pos(
        &edit(r#"radius="0.005""#, r#"radius="-1""#),
        "radius=\"-1\"",
    );
    assert!(
        stderr.contains(&format!("bad_seat.urdf:{line}:{}", col + 8)),
        "{stderr}"
    );
    let ok = dir.path().join("seat.urdf");
    std::fs::write(&ok, BASE).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .args(["check", ok.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
