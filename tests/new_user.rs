//! A new user's first structure, written from `docs/urdf-extension.md` and
//! `docs/run-files.md` alone: a one-bay planar truss (aluminium chords and posts, a steel
//! diagonal strut, a pretensioned steel cable, two friction joints, an accelerometer and
//! a strain gauge) through `check`, `statics`, `modes`, `reduce`, `run`, `compare` and
//! `report`: every command succeeds and none prints a warning.

use std::path::Path;
use std::process::Command;

const URDF: &str = r#"<?xml version="1.0"?>
<!-- A one-bay planar truss in the x-z plane, written from docs/urdf-extension.md:
     aluminium chords and posts, a steel diagonal strut and a pretensioned steel cable
     crossing it, two friction joints (the top chord's right end, the diagonal's top end),
     an accelerometer and a strain gauge. -->
<robot name="planar" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15" boundary="supported"/>
  <link name="base_l"/>
  <link name="base_r"/>
  <link name="top_l"><creak:fitting mass="0.05" group="fitting"/></link>
  <link name="top_r">
    <creak:fitting mass="0.05" group="fitting"/>
    <creak:accelerometer name="acc_top_r" direction="1 0 0" band="5 8000"/>
  </link>
  <link name="top_slider"><creak:fitting mass="0.01" group="fitting"/></link>
  <link name="diag_slider"><creak:fitting mass="0.01" group="fitting"/></link>
  <link name="bottom">
    <creak:member group="aluminium" youngs_modulus="69e9" area="1e-4" cte="23.6e-6" density="2700" length="1"/>
  </link>
  <link name="post_l">
    <creak:member group="aluminium" youngs_modulus="69e9" area="1e-4" cte="23.6e-6" density="2700" length="1"/>
  </link>
  <link name="post_r">
    <creak:member group="aluminium" youngs_modulus="69e9" area="1e-4" cte="23.6e-6" density="2700" length="1"/>
  </link>
  <link name="top">
    <creak:member group="aluminium" youngs_modulus="69e9" area="1e-4" cte="23.6e-6" density="2700" length="1"/>
  </link>
  <link name="diag">
    <creak:member group="steel" youngs_modulus="200e9" area="5e-5" cte="12e-6" density="7900"/>
    <creak:strain_gauge name="sg_diag" band="0 100"/>
  </link>
  <link name="cable">
    <creak:cable group="cable" youngs_modulus="200e9" diameter="2e-3" cte="12e-6" density="7900" pretension="200"/>
  </link>
  <joint name="base_l_to_bottom" type="fixed"><parent link="base_l"/><child link="bottom"/></joint>
  <joint name="bottom_to_base_r" type="fixed"><origin xyz="1 0 0"/><parent link="bottom"/><child link="base_r"/></joint>
  <joint name="base_l_to_post_l" type="fixed"><parent link="base_l"/><child link="post_l"/></joint>
  <joint name="post_l_to_top_l" type="fixed"><origin xyz="0 0 1"/><parent link="post_l"/><child link="top_l"/></joint>
  <joint name="base_r_to_post_r" type="fixed"><parent link="base_r"/><child link="post_r"/></joint>
  <joint name="post_r_to_top_r" type="fixed"><origin xyz="0 0 1"/><parent link="post_r"/><child link="top_r"/></joint>
  <joint name="top_slip" type="prismatic">
    <parent link="top_r"/><child link="top_slider"/><axis xyz="1 0 0"/>
    <limit lower="-0.001" upper="0.001" effort="100" velocity="1"/>
    <creak:friction static_force="150" kinetic_ratio="0.8"/>
  </joint>
  <joint name="top_slider_to_top" type="fixed"><origin xyz="-1 0 0"/><parent link="top_slider"/><child link="top"/></joint>
  <creak:closure id="top_to_top_l" a="top" b="top_l"/>
  <joint name="diag_slip" type="prismatic">
    <parent link="top_r"/><child link="diag_slider"/><axis xyz="0.70710678 0 0.70710678"/>
    <limit lower="-0.001" upper="0.001" effort="100" velocity="1"/>
    <creak:friction static_force="220" kinetic_ratio="0.9"/>
  </joint>
  <joint name="diag_slider_to_diag" type="fixed"><origin xyz="-1 0 -1"/><parent link="diag_slider"/><child link="diag"/></joint>
  <creak:closure id="diag_to_base_l" a="diag" b="base_l"/>
  <joint name="base_r_to_cable" type="fixed"><parent link="base_r"/><child link="cable"/></joint>
  <creak:closure id="cable_to_top_l" a="cable" b="top_l" at_a="-1 0 1"/>
  <creak:support ref="base_l" fix="xyz"/>
  <creak:support ref="base_r" fix="yz"/>
  <creak:support ref="top_l" fix="y"/>
  <creak:support ref="top_r" fix="y"/>
</robot>
"#;

const LOAD: &str = r#"title = "planar truss, 50 K/s"
t_end = 0.1
[temperature]
uniform = "ramp:rate=50"
[run]
dt = 1e-5
substeps = 4
damping_ratio = 0.02
damping_frequency_hz = 1000.0
"#;

/// Run `creak args` in `dir`: exit 0 and no warning on stderr; returns stdout.
fn creak(dir: &Path, args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "creak {args:?} failed: {stderr}");
    assert!(
        !stderr.to_lowercase().contains("warning"),
        "creak {args:?} warns: {stderr}"
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn a_structure_written_from_the_docs_goes_through_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("planar.urdf"), URDF).unwrap();
    std::fs::write(d.join("heat.toml"), LOAD).unwrap();
    let check = creak(d, &["check", "planar.urdf"]);
    assert!(
        check.contains("2 friction joints") && check.contains("1 cables"),
        "{check}"
    );
    let statics = creak(d, &["statics", "planar.urdf", "--delta-t", "1"]);
    assert!(
        statics.contains("joint top_slip") && statics.contains("joint diag_slip"),
        "{statics}"
    );
    let modes = creak(d, &["modes", "planar.urdf"]);
    assert!(modes.contains("frequency (Hz)"), "{modes}");
    let reduce = creak(
        d,
        &["reduce", "planar.urdf", "--joint", "top_slip", "--json"],
    );
    let r: serde_json::Value = serde_json::from_str(&reduce).unwrap();
    // The element and the full model agree on the stuck force per kelvin.
    let (el, fe) = (
        r["element_interface_force"].as_f64().unwrap(),
        r["fe_interface_force"].as_f64().unwrap(),
    );
    assert!((el - fe).abs() <= 1e-9 * fe.abs(), "{el} vs {fe}");
    // The pretension's force at T_ref plus 8.65 N/K of heating: first slip at 3.62 K,
    // 0.072 s into the 50 K/s ramp.
    let lambda = r["critical_load_factor"].as_f64().unwrap();
    assert!(lambda > 1.0 && lambda / 50.0 < 0.1, "{lambda}");
    creak(
        d,
        &[
            "run",
            "planar.urdf",
            "--load",
            "heat.toml",
            "--out",
            "run",
            "--quiet",
        ],
    );
    let events: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(d.join("run/events.json")).unwrap()).unwrap();
    // docs/run-directory.md: `events.json` is the list of slip events.
    let list = events.as_array().expect("an event list");
    assert!(!list.is_empty(), "no slip in the run");
    assert_eq!(list[0]["joint"], "top_slip");
    assert!(
        d.join("run/records/index.json").exists(),
        "the sensors' records"
    );
    let cmp = creak(
        d,
        &[
            "compare",
            "planar.urdf",
            "--load",
            "heat.toml",
            "--joint",
            "top_slip",
            "--out",
            "cmp",
            "--json",
        ],
    );
    let c: serde_json::Value = serde_json::from_str(&cmp).unwrap();
    let (rapier, rom) = (
        c["rapier"]["slips"].as_array().unwrap(),
        c["rom"]["slips"].as_array().unwrap(),
    );
    assert!(!rapier.is_empty() && rapier.len() == rom.len(), "{cmp}");
    let (ta, tb) = (
        rapier[0]["t_s"].as_f64().unwrap(),
        rom[0]["t_s"].as_f64().unwrap(),
    );
    assert!((ta - tb).abs() < 1e-3 * tb, "first slip {ta} vs {tb}");
    creak(d, &["report", "run", "--quiet"]);
    assert!(d.join("run/report.html").exists());
}
