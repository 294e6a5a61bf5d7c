//! The `creak check / statics / modes / reduce / generate` commands.

use std::path::PathBuf;
use std::process::Command;

fn creak(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = creak(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out}"))
}

#[test]
fn check_json_lists_the_friction_joints() {
    let v = json(&["check", "urdf/ipex.urdf", "--json"]);
    assert_eq!(
        v["friction_joints"],
        serde_json::json!(["bay1_longeron_ball"])
    );
    assert_eq!(v["cables"], 72);
    assert_eq!(v["nodes"], 41);
}

#[test]
fn statics_json_reports_members_joints_and_slip_temperature() {
    let v = json(&[
        "statics",
        "urdf/creak_element.urdf",
        "--delta-t",
        "1",
        "--json",
    ]);
    let m = &v["members"][0];
    assert_eq!(m["name"], "k1_bar");
    assert_eq!(m["group"], "pin_path");
    // Pin bar compressed by k1 k2/(k1+k2) alpha dT L = 5 N.
    assert!((m["force"].as_f64().unwrap() + 5.0).abs() < 1e-9, "{m}");
    let j = &v["joints"][0];
    assert!((j["interface_force"].as_f64().unwrap() - 5.0).abs() < 1e-9);
    assert_eq!(j["static_limit"], 10.0);
    assert!(
        (j["slip_delta_t"].as_f64().unwrap() - 2.0).abs() < 1e-9,
        "{j}"
    );
    // A slip offset (slider - pin) of 1e-5 m adds to the thermal mismatch:
    // F = k1 k2/(k1+k2) (x1t - x2t - dx), dx = -slip: 5e5 (1e-5 + 1e-5) = 10 N.
    let v = json(&[
        "statics",
        "urdf/creak_element.urdf",
        "--delta-t",
        "1",
        "--slip",
        "element=1e-5",
        "--json",
    ]);
    assert!((v["joints"][0]["interface_force"].as_f64().unwrap() - 10.0).abs() < 1e-9);
}

#[test]
fn statics_reads_a_temperature_csv() {
    let dir = tempfile::tempdir().unwrap();
    let p: PathBuf = dir.path().join("t.csv");
    std::fs::write(&p, "name,temperature\ngroup:pin_path,295.15\n*,293.15\n").unwrap();
    let v = json(&[
        "statics",
        "urdf/creak_element.urdf",
        "--temps",
        p.to_str().unwrap(),
        "--json",
    ]);
    assert!((v["joints"][0]["interface_force"].as_f64().unwrap() - 10.0).abs() < 1e-9);
    // No uniform dT: the slip point is given as a load factor only.
    assert!(v["joints"][0]["slip_delta_t"].is_null());
    assert!((v["joints"][0]["slip_load_factor"].as_f64().unwrap() - 1.0).abs() < 1e-9);
    std::fs::write(&p, "name,temperature\nk1_bar,295\n").unwrap();
    let (code, _, err) = creak(&[
        "statics",
        "urdf/creak_element.urdf",
        "--temps",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("no temperature for `k2_bar`"), "{err}");
}

#[test]
fn modes_and_reduce_json() {
    let v = json(&["modes", "urdf/mode.urdf", "--count", "8", "--json"]);
    assert_eq!(v["frequencies_hz"].as_array().unwrap().len(), 8);
    assert!(v["modal_masses"][0].as_f64().unwrap() > 0.0);
    let v = json(&[
        "reduce",
        "urdf/creak_element.urdf",
        "--joint",
        "element",
        "--json",
    ]);
    for key in [
        "kappa", "alpha_r", "fk", "mu", "omega", "k1", "k2", "fs", "x_star", "xi1t_cr",
    ] {
        assert!(v[key].is_number(), "{key}: {v}");
    }
    assert!((v["kappa"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!((v["xi1t_cr"].as_f64().unwrap() - 2.0).abs() < 1e-12);
}

#[test]
fn bad_input_exits_with_status_2() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.urdf");
    std::fs::write(&p, "<robot name=\"x\"><link name=\"a\"></robot>").unwrap();
    let (code, _, err) = creak(&["check", p.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("bad.urdf:1:"), "{err}");
    let (code, _, err) = creak(&["reduce", "urdf/creak_element.urdf", "--joint", "nope"]);
    assert_eq!(code, 2);
    assert!(err.contains("no friction joint `nope`"), "{err}");
    let (code, _, _) = creak(&["modes", "urdf/creak_element.urdf", "--count", "0"]);
    assert_eq!(code, 2);
}

#[test]
fn generate_box_truss_writes_a_loadable_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("g.urdf");
    let (code, _, err) = creak(&[
        "generate",
        "box-truss",
        "--bays",
        "3",
        "--width",
        "0.3",
        "--bay-length",
        "0.26",
        "--diagonal",
        "E=5.62e10,d=3.175e-3,cte=1.53e-5,rho=7900",
        "--diagonals",
        "x",
        "--cable-diagonals",
        "--longeron-preload",
        "500",
        "--friction-joint",
        "member=longeron_b0_c0,end=b,fs=900,fk=0.9,name=fj",
        "-o",
        p.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&["check", p.to_str().unwrap(), "--json"]);
    assert_eq!(v["friction_joints"], serde_json::json!(["fj"]));
    assert_eq!(v["cables"], 24);
    let (code, _, err) = creak(&[
        "generate",
        "box-truss",
        "--bays",
        "0",
        "--width",
        "1",
        "--bay-length",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("bays"), "{err}");
    let (code, _, err) = creak(&[
        "generate",
        "box-truss",
        "--bays",
        "2",
        "--width",
        "1",
        "--bay-length",
        "1",
        "--longeron",
        "E=70e9,cte=1e-5,rho=2700",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("missing A or d"), "{err}");
}

#[test]
fn reduce_with_a_rigid_pin_side_is_a_clear_error() {
    // The pin fixed in x as well: nothing on the pin side moves along the slip axis (the
    // dense eigen solve used to panic on the empty matrix).
    let text = std::fs::read_to_string(
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("urdf/creak_element.urdf"),
    )
    .unwrap();
    let from = "<creak:support ref=\"pin\" fix=\"yz\"/>";
    assert!(text.contains(from));
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("pin_fixed.urdf");
    std::fs::write(
        &p,
        text.replace(from, "<creak:support ref=\"pin\" fix=\"xyz\"/>"),
    )
    .unwrap();
    let (code, _, err) = creak(&["reduce", p.to_str().unwrap(), "--joint", "element"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("pin side of `element`") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn generate_friction_joint_classes_with_seeded_scatter() {
    let dir = tempfile::tempdir().unwrap();
    let gen = |name: &str, extra: &[&str]| {
        let p = dir.path().join(name);
        let mut args = vec![
            "generate",
            "box-truss",
            "--bays",
            "2",
            "--width",
            "0.3",
            "--bay-length",
            "0.3",
            "--friction-joint",
            "member=longeron_b0_c0,end=b,fs=900,fk=0.9,name=fj",
        ];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["-o", p.to_str().unwrap()]);
        let (code, _, err) = creak(&args);
        (code, err, p)
    };
    let scatter = [
        "--friction-joints",
        "longerons",
        "--joint-limits",
        "fs=50,fk=0.9",
        "--friction-scatter",
        "0.2",
        "--seed",
        "7",
    ];
    let (code, err, a) = gen("a.urdf", &scatter);
    assert_eq!(code, 0, "{err}");
    let v = json(&["check", a.to_str().unwrap(), "--json"]);
    // 8 longerons x 2 ends; the given joint keeps its end (and its name).
    let joints = v["friction_joints"].as_array().unwrap();
    assert_eq!(joints.len(), 16);
    assert!(joints.contains(&serde_json::json!("fj")));
    assert!(joints.contains(&serde_json::json!("longeron_b1_c3_a")));
    // The same seed writes the same file; another seed other values.
    let (_, _, b) = gen("b.urdf", &scatter);
    let text = |p: &PathBuf| std::fs::read_to_string(p).unwrap();
    assert_eq!(text(&a), text(&b));
    assert!(text(&a).contains("sigma 0.2 on Fs (seed 7)"));
    let mut other = scatter;
    other[7] = "8";
    let (_, _, c) = gen("c.urdf", &other);
    assert_ne!(text(&a), text(&c));
    // Bad input: exit 2 naming the parameter.
    let mut bad = scatter;
    bad[5] = "3";
    let (code, err, _) = gen("d.urdf", &bad);
    assert_eq!(code, 2);
    assert!(err.contains("friction-scatter"), "{err}");
    let (code, err, _) = gen("e.urdf", &["--friction-joints", "longerons"]);
    assert_eq!(code, 2);
    assert!(err.contains("--joint-limits"), "{err}");
}
