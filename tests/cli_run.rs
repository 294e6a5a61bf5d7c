//! End-to-end runs of the `creak` binary: run, compare and thermal on shipped files.

use std::path::{Path, PathBuf};
use std::process::Command;

fn creak() -> Command {
    Command::new(env!("CARGO_BIN_EXE_creak"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run `creak ARGS` in the crate root, require success and parse its JSON stdout.
fn creak_json(args: &[&str]) -> serde_json::Value {
    let out = creak().current_dir(root()).args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn run_writes_events_histories_and_summary_and_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    let mut outputs = Vec::new();
    for k in 0..2 {
        let out = dir.path().join(format!("run{k}"));
        let status = creak()
            .current_dir(root())
            .args([
                "run",
                "urdf/creak_element.urdf",
                "--load",
                "scenarios/creak_element_ramp.toml",
                "--quiet",
                "--out",
            ])
            .arg(&out)
            .status()
            .unwrap();
        assert!(status.success());
        let summary = json(&out.join("summary.json"));
        for key in [
            "simulated_seconds",
            "wall_seconds",
            "steps",
            "events",
            "energy",
        ] {
            assert!(summary.get(key).is_some(), "summary lacks {key}");
        }
        // dT ramps at 10 K/s to 10 K; slips at 2 K then every 2 A_c = 0.8 K (kappa/mu = 1).
        let events = json(&out.join("events.json"));
        let n = events.as_array().unwrap().len();
        assert_eq!(n, 10, "expected 10 slips, got {n}");
        assert_eq!(summary["events"].as_u64().unwrap() as usize, n);
        let rel = summary["energy_residual_relative"].as_f64().unwrap();
        assert!(rel.abs() < 0.01, "energy residual {rel}");
        outputs.push((
            std::fs::read(out.join("events.json")).unwrap(),
            std::fs::read(out.join("histories.csv")).unwrap(),
        ));
    }
    assert!(
        outputs[0] == outputs[1],
        "two runs of the same input differ"
    );
    let header = String::from_utf8(outputs[0].1.clone()).unwrap();
    let header = header.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,")
            && header.contains("slip_element_m")
            && header.contains("force_element_N"),
        "{header}"
    );
}

#[test]
fn compare_reproduces_the_rom_within_the_acceptance_bounds() {
    for (load, min_slips) in [
        ("scenarios/creak_element_ramp.toml", 5),
        ("scenarios/creak_element_exp.toml", 2),
        ("scenarios/creak_element_groups.toml", 5),
    ] {
        compare_case(load, min_slips);
    }
}

fn compare_case(load: &str, min_slips: u64) {
    let dir = tempfile::tempdir().unwrap();
    let extra = dir.path().to_str().unwrap().to_string();
    let v = creak_json(&[
        "compare",
        "urdf/creak_element.urdf",
        "--load",
        load,
        "--json",
        "--out",
        &extra,
    ]);
    let e = &v["errors"];
    assert_eq!(e["count_rapier"], e["count_rom"]);
    assert!(e["count_rom"].as_u64().unwrap() >= min_slips, "{load}: {e}");
    assert!(e["first_slip_rel"].as_f64().unwrap() < 0.005, "{e}");
    assert!(e["step_rel_max"].as_f64().unwrap() < 0.02, "{e}");
    assert_eq!(e["direction_mismatches"], 0);
    for side in ["rapier", "rom"] {
        let s = &v[side]["slips"][0];
        for key in ["t_s", "step_m", "direction"] {
            assert!(s.get(key).is_some(), "{side} slip lacks {key}");
        }
    }
    assert!(dir.path().join("compare.png").exists());
}

#[test]
fn thermal_at_time_gives_member_and_fitting_temperatures() {
    let v = creak_json(&[
        "thermal",
        "urdf/ipex.urdf",
        "--env",
        "scenarios/ipex_sunrise.toml",
        "--at",
        "100",
        "--json",
    ]);
    assert_eq!(v["t"].as_f64(), Some(100.0));
    let members = v["members"].as_array().unwrap();
    let fittings = v["fittings"].as_array().unwrap();
    assert!(!members.is_empty() && !fittings.is_empty());
    assert!(fittings.iter().all(|f| f["group"] == "fitting"));
    // Sunrise at 40 s: by 100 s the black graphite longerons are warmer than the -35 degC start.
    let longeron = members.iter().find(|m| m["group"] == "longeron").unwrap();
    assert!(
        longeron["temperature_k"].as_f64().unwrap() > 238.15 + 1.0,
        "{longeron}"
    );
}

#[test]
fn bad_inputs_exit_with_status_2_and_name_the_problem() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        "t_end = 1\n[temperature]\nuniform = \"ramp:rate=1\"\n[run]\nsubsteps = 0\n",
    )
    .unwrap();
    let out = creak()
        .current_dir(root())
        .args(["run", "urdf/creak_element.urdf", "--load"])
        .arg(&bad)
        .arg("--out")
        .arg(dir.path().join("o"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("run.substeps") && err.contains("bad.toml"),
        "{err}"
    );
    let out = creak()
        .current_dir(root())
        .args([
            "compare",
            "urdf/creak_element.urdf",
            "--load",
            "scenarios/creak_element_ramp.toml",
            "--joint",
            "nope",
            "--out",
        ])
        .arg(dir.path().join("c"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("nope"));
    let out = creak()
        .current_dir(root())
        .args([
            "thermal",
            "urdf/ipex.urdf",
            "--env",
            "scenarios/missing.toml",
            "--at",
            "1",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.toml"));
}

#[test]
fn thermal_snapshot_drives_the_statics() {
    let dir = tempfile::tempdir().unwrap();
    let temps = dir.path().join("ipex_120.csv");
    let status = creak()
        .current_dir(root())
        .args([
            "thermal",
            "urdf/ipex.urdf",
            "--env",
            "scenarios/ipex_sunrise.toml",
            "--at",
            "120",
            "--temps-out",
        ])
        .arg(&temps)
        .output()
        .unwrap()
        .status;
    assert!(status.success());
    let out = creak()
        .current_dir(root())
        .args(["statics", "urdf/ipex.urdf", "--json", "--temps"])
        .arg(&temps)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Non-uniform temperatures after sunrise: the joint's thermal force differs from the
    // uniform -35 degC shadow state's.
    let shadow = creak()
        .current_dir(root())
        .args(["statics", "urdf/ipex.urdf", "--json", "--delta-t"])
        .arg(format!("{}", 238.15 - 293.15))
        .output()
        .unwrap();
    let w: serde_json::Value = serde_json::from_slice(&shadow.stdout).unwrap();
    let f = v["joints"][0]["interface_force"].as_f64().unwrap();
    let f0 = w["joints"][0]["interface_force"].as_f64().unwrap();
    assert!(f.is_finite() && (f - f0).abs() > 1.0, "{f} vs {f0}");
    assert_eq!(
        v["members"].as_array().unwrap().len(),
        w["members"].as_array().unwrap().len()
    );
}

#[test]
fn compare_accepts_a_thermal_environment() {
    let dir = tempfile::tempdir().unwrap();
    let extra = dir.path().to_str().unwrap().to_string();
    let v = creak_json(&[
        "compare",
        "urdf/mode.urdf",
        "--load",
        "scenarios/mode_convection.toml",
        "--t-end",
        "0.01",
        "--json",
        "--out",
        &extra,
    ]);
    // 10 ms of a chamber day: nothing slips in either model.
    assert_eq!(v["errors"]["count_rapier"], 0);
    assert_eq!(v["errors"]["count_rom"], 0);
    assert!(v["element"]["x1t_per_k"].as_f64().unwrap().is_finite());
}
