//! Friction laws in structures and in the scene integrators: `<creak:friction law=...>`
//! with located errors, run-file `[[friction]]` overrides, `creak hysteresis FILE
//! --joint`, and a compliant (Iwan) joint through `creak compare` (rapier vs ROM) and the
//! multi-rate driver against the fixed-step one.

use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::friction::LawSpec;
use thermal_creak::scenario::LoadFile;
use thermal_creak::urdf::{load_str, LoadError, LoadErrorKind};

/// The creak element (`urdf/creak_element.urdf`): Fs = 10 N, fk = 0.8, k1 = k2 = 1e6 N/m.
fn element() -> String {
    std::fs::read_to_string(root().join("urdf/creak_element.urdf")).unwrap()
}

const COULOMB: &str = r#"<creak:friction static_force="10" kinetic_ratio="0.8"/>"#;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn with_friction(element: &str) -> String {
    let t = self::element();
    assert!(t.contains(COULOMB));
    t.replacen(COULOMB, element, 1)
}

fn err(text: &str) -> LoadError {
    match load_str(text, "t.urdf") {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

/// 1-based (line, column) of the value of the attribute `attr="` in `text` (where the
/// loader places a bad value).
fn value_pos(text: &str, attr: &str) -> (u32, u32) {
    let at = text.find(attr).unwrap() + attr.len();
    line_col(text, at)
}

fn line_col(text: &str, at: usize) -> (u32, u32) {
    let line = text[..at].matches('\n').count() as u32 + 1;
    let col = (at - text[..at].rfind('\n').map_or(0, |i| i + 1)) as u32 + 1;
    (line, col)
}

#[test]
fn law_attribute_builds_each_law_and_coulomb_is_the_default() {
    let s = load_str(&element(), "t.urdf").unwrap();
    assert_eq!(s.friction_joints()[0].law, LawSpec::Coulomb);
    let cases = [
        (r#"law="jenkins" k="1e7""#, "jenkins"),
        (r#"law="iwan" kt="1e7" chi="-0.5" beta="0.1""#, "iwan"),
        (
            r#"law="lugre" sigma0="1e7" sigma1="1e3" vs="1e-3""#,
            "lugre",
        ),
    ];
    for (attrs, name) in cases {
        let t = with_friction(&format!(
            r#"<creak:friction static_force="10" kinetic_ratio="0.8" {attrs}/>"#
        ));
        let s = load_str(&t, "t.urdf").unwrap_or_else(|e| panic!("{attrs}: {e}"));
        let j = &s.friction_joints()[0];
        let law = j.friction_law().unwrap();
        assert_eq!(law.name(), name);
        assert_eq!(law.static_limit(), 10.0);
        assert!(law.presliding().is_compliant());
    }
    // Dahl has one level, the static force; a kinetic attribute is refused.
    let t = with_friction(r#"<creak:friction static_force="10" law="dahl" sigma0="1e7"/>"#);
    let s = load_str(&t, "t.urdf").unwrap();
    assert_eq!(
        s.friction_joints()[0].law,
        LawSpec::Dahl {
            sigma0: 1e7,
            alpha: 1.0
        }
    );
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="dahl" sigma0="1e7"/>"#,
    );
    assert!(
        err(&t).to_string().contains("no kinetic level"),
        "{}",
        err(&t)
    );
}

#[test]
fn bad_law_parameters_are_located_on_their_attribute() {
    // chi outside (-1, 0].
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="iwan" kt="1e7" chi="0.5" beta="0.1"/>"#,
    );
    let e = err(&t);
    assert_eq!((e.line, e.column), value_pos(&t, "chi=\""), "{e}");
    match &e.kind {
        LoadErrorKind::NonPhysical {
            attribute, value, ..
        } => assert_eq!((attribute.as_str(), *value), ("chi", 0.5)),
        k => panic!("{k:?}"),
    }
    assert!(e.to_string().contains("(-1, 0]"), "{e}");
    // A negative stiffness.
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="jenkins" k="-5"/>"#,
    );
    let e = err(&t);
    assert_eq!((e.line, e.column), value_pos(&t, " k=\""), "{e}");
    // LuGre with Fc > Fs: the kinetic level is the Coulomb level.
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_force="12" law="lugre" sigma0="1e7" vs="1e-3"/>"#,
    );
    let e = err(&t);
    assert_eq!((e.line, e.column), value_pos(&t, "kinetic_force=\""), "{e}");
    // Unknown law, a parameter of another law, a missing one, a compliant law with a
    // tangential stiffness.
    let t =
        with_friction(r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="stribeck"/>"#);
    let e = err(&t);
    assert_eq!((e.line, e.column), value_pos(&t, "law=\""), "{e}");
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="jenkins" k="1e7" chi="-0.5"/>"#,
    );
    assert!(err(&t)
        .to_string()
        .contains("`chi` is not a parameter of law=\"jenkins\""));
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="iwan" kt="1e7" beta="0.1"/>"#,
    );
    assert!(matches!(
        err(&t).kind,
        LoadErrorKind::MissingAttribute { .. }
    ));
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="jenkins" k="1e7" tangential_stiffness="1e7"/>"#,
    );
    let e = err(&t);
    assert_eq!(
        (e.line, e.column),
        value_pos(&t, "tangential_stiffness=\""),
        "{e}"
    );
}

#[test]
fn bad_law_in_a_file_exits_2_with_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="iwan" kt="1e7" chi="-1.5" beta="0.1"/>"#,
    );
    let file = dir.path().join("bad.urdf");
    std::fs::write(&file, &t).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .arg("check")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&out.stderr);
    let (l, c) = value_pos(&t, "chi=\"");
    assert!(msg.contains(&format!("bad.urdf:{l}:{c}")), "{msg}");
    assert!(msg.contains("chi"), "{msg}");
}

const RAMP: &str = "t_end = 1.0\n[temperature]\nuniform = \"ramp:rate=10\"\n";

fn load(extra: &str) -> Result<LoadFile, thermal_creak::scenario::ScenarioError> {
    LoadFile::from_toml_str(&format!("{RAMP}{extra}"), Path::new("study.toml"))
}

#[test]
fn run_file_overrides_a_joints_law_with_located_errors() {
    let s = load_str(&element(), "t.urdf").unwrap();
    let l = load("\n[[friction]]\njoint = \"element\"\nlaw = \"iwan\"\nkt = 1e7\nchi = -0.5\nbeta = 0.1\nstatic_force = 12\n")
        .unwrap();
    let s2 = l.apply_friction(&s).unwrap();
    let j = &s2.friction_joints()[0];
    assert_eq!(
        j.law,
        LawSpec::Iwan {
            kt: 1e7,
            chi: -0.5,
            beta: 0.1
        }
    );
    assert_eq!((j.static_force, j.kinetic_force), (12.0, 8.0));
    // The original is untouched.
    assert_eq!(s.friction_joints()[0].law, LawSpec::Coulomb);
    // An unknown joint, a bad value, a foreign parameter, an unknown law: file:line:col.
    let extra = "\n[[friction]]\njoint = \"nope\"\nlaw = \"jenkins\"\nk = 1e7\n";
    let e = load(extra)
        .unwrap()
        .apply_friction(&s)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("study.toml:5:"), "{e}");
    assert!(e.contains("no friction joint `nope`"), "{e}");
    let extra =
        "\n[[friction]]\njoint = \"element\"\nlaw = \"iwan\"\nkt = 1e7\nchi = 0.2\nbeta = 0.1\n";
    let e = load(extra)
        .unwrap()
        .apply_friction(&s)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("study.toml:5:") && e.contains("chi"), "{e}");
    let extra = "\n[[friction]]\njoint = \"element\"\nlaw = \"jenkins\"\nk = 1e7\nvs = 1\n";
    let e = load(extra).unwrap_err().to_string();
    assert!(
        e.contains("`vs` is not a parameter of law `jenkins`"),
        "{e}"
    );
    let extra = "\n[[friction]]\njoint = \"element\"\nlaw = \"stribeck\"\n";
    assert!(load(extra).unwrap_err().to_string().contains("stribeck"));
}

fn creak(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn hysteresis_drives_a_files_joint_with_its_law() {
    let dir = tempfile::tempdir().unwrap();
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="1" law="iwan" kt="1e6" chi="-0.5" beta="0.1"/>"#,
    );
    let file = dir.path().join("iwan.urdf");
    std::fs::write(&file, &t).unwrap();
    let f = file.to_str().unwrap();
    let out = creak(&[
        "hysteresis",
        f,
        "--joint",
        "element",
        "--amplitudes",
        "2e-6,4e-6",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["law"]["name"], "iwan");
    // The same law given on the command line gives the same loops.
    let alone = creak(&[
        "hysteresis",
        "--law",
        "iwan",
        "--fs",
        "10",
        "--kt",
        "1e6",
        "--chi",
        "-0.5",
        "--beta",
        "0.1",
        "--amplitudes",
        "2e-6,4e-6",
        "--json",
    ]);
    let w: serde_json::Value = serde_json::from_slice(&alone.stdout).unwrap();
    assert_eq!(v["dissipation_per_cycle"], w["dissipation_per_cycle"]);
    let d = v["dissipation_per_cycle"][0].as_f64().unwrap();
    let c = v["closed_form_dissipation"][0].as_f64().unwrap();
    assert!(((d - c) / c).abs() < 1e-9, "{d} {c}");
    // A rigid Coulomb joint has no loop; an unknown joint is named.
    let out = creak(&[
        "hysteresis",
        "urdf/creak_element.urdf",
        "--joint",
        "element",
        "--amplitudes",
        "1e-6",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("rigid Coulomb"));
    let out = creak(&[
        "hysteresis",
        "urdf/creak_element.urdf",
        "--joint",
        "nope",
        "--amplitudes",
        "1e-6",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no friction joint `nope`"));
}

/// The creak element's ramp with the joint as an Iwan joint (run-file override).
fn iwan_ramp(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/creak_element_ramp.toml")).unwrap()
        + "\n[[friction]]\njoint = \"element\"\nlaw = \"iwan\"\nkt = 1e7\nchi = -0.5\nbeta = 0.1\n";
    let p = dir.join("iwan_ramp.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn iwan_creak_element_rapier_matches_the_rom() {
    let dir = tempfile::tempdir().unwrap();
    let load = iwan_ramp(dir.path());
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(["compare", "urdf/creak_element.urdf", "--load"])
        .arg(&load)
        .arg("--json")
        .arg("--out")
        .arg(dir.path().join("cmp"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let e = &v["errors"];
    println!("{e}");
    assert_eq!(e["count_rapier"], e["count_rom"], "{e}");
    assert!(e["count_rom"].as_u64().unwrap() >= 8, "{e}");
    assert!(e["first_slip_rel"].as_f64().unwrap() < 0.005, "{e}");
    assert!(e["step_rel_max"].as_f64().unwrap() < 0.02, "{e}");
    // The Iwan joint's microslip delays the first slip past Coulomb's (dT = 2 K at 0.2 s)
    // by phi_max of slip at the load rate.
    let first = v["rapier"]["slips"][0]["t_s"].as_f64().unwrap();
    assert!(first > 0.205, "{first}");
}

fn events(dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("events.json")).unwrap();
    serde_json::from_str::<Vec<serde_json::Value>>(&text).unwrap()
}

#[test]
fn iwan_creak_element_multirate_matches_fixed() {
    let dir = tempfile::tempdir().unwrap();
    let load = iwan_ramp(dir.path());
    let mut runs = Vec::new();
    for integrator in ["fixed", "multirate"] {
        let out_dir = dir.path().join(integrator);
        let out = Command::new(env!("CARGO_BIN_EXE_creak"))
            .current_dir(root())
            .args([
                "run",
                "urdf/creak_element.urdf",
                "--quiet",
                "--integrator",
                integrator,
            ])
            .arg("--load")
            .arg(&load)
            .arg("--out")
            .arg(&out_dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        runs.push(events(&out_dir));
    }
    let (fixed, multi) = (&runs[0], &runs[1]);
    assert_eq!(fixed.len(), multi.len());
    assert!(fixed.len() >= 8);
    for (a, b) in fixed.iter().zip(multi) {
        let (ta, tb) = (a["t_s"].as_f64().unwrap(), b["t_s"].as_f64().unwrap());
        let (sa, sb) = (a["step_m"].as_f64().unwrap(), b["step_m"].as_f64().unwrap());
        assert!((ta - tb).abs() < 2e-3 * ta, "{ta} {tb}");
        assert!(((sa - sb) / sa).abs() < 0.02, "{sa} {sb}");
    }
}
