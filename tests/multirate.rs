//! The multi-rate driver against brute force, and anchors across quasi-static intervals.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run(integrator: &str, out: &Path) -> (serde_json::Value, serde_json::Value) {
    let status = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args([
            "run",
            "urdf/creak_element.urdf",
            "--load",
            "scenarios/creak_element_ramp.toml",
            "--quiet",
            "--integrator",
            integrator,
            "--out",
        ])
        .arg(out)
        .status()
        .unwrap();
    assert!(status.success());
    let read = |f: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join(f)).unwrap()).unwrap()
    };
    (read("events.json"), read("summary.json"))
}

#[test]
fn multirate_and_fixed_give_the_same_events_on_the_creak_element() {
    let dir = tempfile::tempdir().unwrap();
    let (fixed, fs) = run("fixed", &dir.path().join("fixed"));
    let (multi, ms) = run("multirate", &dir.path().join("multi"));
    assert_eq!(ms["integrator"], "multirate");
    let (a, b) = (fixed.as_array().unwrap(), multi.as_array().unwrap());
    assert_eq!(a.len(), b.len());
    assert!(a.len() >= 5);
    let window = fs["simulated_seconds"].as_f64().unwrap();
    for (x, y) in a.iter().zip(b) {
        assert_eq!(x["joint"], y["joint"]);
        assert_eq!(x["direction"], y["direction"]);
        let dt = (x["t_s"].as_f64().unwrap() - y["t_s"].as_f64().unwrap()).abs();
        assert!(dt < 1e-3 * window, "breakaway {} vs {}", x["t_s"], y["t_s"]);
        let (sx, sy) = (x["step_m"].as_f64().unwrap(), y["step_m"].as_f64().unwrap());
        assert!(((sx - sy) / sx).abs() < 0.02, "step {sx} vs {sy}");
    }
    // The multirate run steps the dynamics only inside windows.
    assert!(ms["steps"].as_u64().unwrap() < fs["steps"].as_u64().unwrap());
}

#[test]
fn stuck_anchors_keep_their_offsets_exactly_across_quasi_static_intervals() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("multi");
    run("multirate", &out);
    let mut rdr = csv::Reader::from_path(out.join("histories.csv")).unwrap();
    let headers = rdr.headers().unwrap().clone();
    let col = |name: &str| headers.iter().position(|h| h == name).unwrap();
    let (slip, ke) = (col("slip_element_m"), col("kinetic_J"));
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    // Quasi-static rows (no kinetic energy) following each other hold the same slip, bit
    // for bit; there are many of them.
    let mut pairs = 0;
    for w in rows.windows(2) {
        if w[0][ke].parse::<f64>().unwrap() == 0.0 && w[1][ke].parse::<f64>().unwrap() == 0.0 {
            assert_eq!(
                &w[0][slip], &w[1][slip],
                "slip drifted in a quasi-static interval"
            );
            pairs += 1;
        }
    }
    assert!(pairs > 100, "only {pairs} consecutive quasi-static rows");
}

fn run_mode(integrator: &str, extra: &[&str], out: &Path) -> (Vec<serde_json::Value>, f64) {
    let status = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args([
            "run",
            "urdf/mode.urdf",
            "--load",
            "scenarios/mode_heating_fast.toml",
            "--quiet",
            "--integrator",
            integrator,
            "--out",
        ])
        .arg(out)
        .args(extra)
        .status()
        .unwrap();
    assert!(status.success());
    let events: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("events.json")).unwrap()).unwrap();
    let mut rdr = csv::Reader::from_path(out.join("histories.csv")).unwrap();
    let acc: Vec<usize> = rdr
        .headers()
        .unwrap()
        .iter()
        .enumerate()
        .filter(|(_, h)| h.starts_with("acc_"))
        .map(|(i, _)| i)
        .collect();
    let peak = rdr
        .records()
        .map(|r| {
            let r = r.unwrap();
            acc.iter()
                .map(|&i| r[i].parse::<f64>().unwrap().abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max);
    (events.as_array().unwrap().clone(), peak)
}

#[test]
fn multirate_matches_fixed_on_a_time_compressed_mode_heating() {
    let dir = tempfile::tempdir().unwrap();
    let (fixed, peak_f) = run_mode("fixed", &[], &dir.path().join("fixed"));
    let (multi, peak_m) = run_mode("multirate", &[], &dir.path().join("multi"));
    // A coarse scan (0.5 s, a third of the window) must find the same breakaways: with
    // ringing carried, a scan interval is searched from its start even when the force at
    // its end is already beyond Fs.
    let (coarse, _) = run_mode(
        "multirate",
        &["--scan-dt", "0.5"],
        &dir.path().join("coarse"),
    );
    assert_eq!(coarse.len(), multi.len());
    for (x, y) in multi.iter().zip(&coarse) {
        let d = (x["t_s"].as_f64().unwrap() - y["t_s"].as_f64().unwrap()).abs();
        assert!(
            d < 1e-3 * 1.5,
            "coarse scan: breakaway {} vs {}",
            x["t_s"],
            y["t_s"]
        );
    }
    assert_eq!(fixed.len(), multi.len());
    assert!(fixed.len() >= 4, "{} slips", fixed.len());
    let window = 1.5;
    for (x, y) in fixed.iter().zip(&multi) {
        assert_eq!(x["joint"], y["joint"]);
        assert_eq!(x["direction"], y["direction"]);
        let (sx, sy) = (x["step_m"].as_f64().unwrap(), y["step_m"].as_f64().unwrap());
        assert!(((sx - sy) / sx).abs() < 0.02, "step {sx} vs {sy}");
    }
    // Every breakaway, not only the first: later ones start, in the fixed run, from a
    // structure still ringing from the previous slip (its low modes decay over seconds);
    // the multi-rate driver carries that ringing across its quasi-static phases as modes.
    for (x, y) in fixed.iter().zip(&multi) {
        let d = (x["t_s"].as_f64().unwrap() - y["t_s"].as_f64().unwrap()).abs();
        assert!(
            d < 1e-3 * window,
            "breakaway {} vs {}: {d} s apart",
            x["t_s"],
            y["t_s"]
        );
    }
    assert!(
        ((peak_f - peak_m) / peak_f).abs() < 0.05,
        "peak acceleration {peak_f} vs {peak_m}"
    );
}

/// A small generated box truss (3 bays of 0.3 m, IPEX's materials, x diagonals) with the
/// friction joints `joints` (extra `creak generate box-truss` arguments), under a uniform
/// ramp of 50 K/s for `t_end`; both integrators run. Returns (fixed events, summary),
/// (multi-rate events, summary).
fn generated_box_truss_runs(
    dir: &Path,
    joints: &[&str],
    t_end: f64,
) -> (
    (Vec<serde_json::Value>, serde_json::Value),
    (Vec<serde_json::Value>, serde_json::Value),
) {
    let urdf = dir.join("truss.urdf");
    let status = Command::new(env!("CARGO_BIN_EXE_creak"))
        .args([
            "generate",
            "box-truss",
            "--bays",
            "3",
            "--width",
            "0.3",
            "--bay-length",
            "0.3",
            "--longeron",
            "E=2.34e11,d=0.0116,cte=-4.3e-7,rho=1605",
            "--batten",
            "E=2.34e11,d=0.0116,cte=-8.55e-7,rho=1605",
            "--diagonal",
            "E=5.62e10,d=3.175e-3,cte=1.53e-5,rho=7900",
            "--diagonals",
            "x",
            "--fitting-mass",
            "0.05",
        ])
        .args(joints)
        .arg("-o")
        .arg(&urdf)
        .status()
        .unwrap();
    assert!(status.success());
    let load = dir.join("ramp.toml");
    std::fs::write(
        &load,
        format!("t_end = {t_end}\n[temperature]\nuniform = \"ramp:rate=50\"\n[run]\ndt = 1e-5\nsubsteps = 4\ndamping_ratio = 0.015\ndamping_frequency_hz = 1000.0\n"),
    )
    .unwrap();
    let run = |integrator: &str| -> (Vec<serde_json::Value>, serde_json::Value) {
        let out = dir.join(integrator);
        let status = Command::new(env!("CARGO_BIN_EXE_creak"))
            .arg("run")
            .arg(&urdf)
            .arg("--load")
            .arg(&load)
            .args(["--quiet", "--integrator", integrator, "--out"])
            .arg(&out)
            .status()
            .unwrap();
        assert!(status.success());
        let read = |f: &str| -> serde_json::Value {
            serde_json::from_str(&std::fs::read_to_string(out.join(f)).unwrap()).unwrap()
        };
        (
            read("events.json").as_array().unwrap().clone(),
            read("summary.json"),
        )
    };
    (run("fixed"), run("multirate"))
}

/// Event by event: same joint and direction, breakaway within 0.1 % of the window, step
/// within 2 %.
fn assert_same_events(fixed: &[serde_json::Value], multi: &[serde_json::Value], window: f64) {
    assert_eq!(fixed.len(), multi.len());
    for (i, (x, y)) in fixed.iter().zip(multi).enumerate() {
        assert_eq!(x["joint"], y["joint"], "event {i}");
        assert_eq!(x["direction"], y["direction"], "event {i}");
        let d = (x["t_s"].as_f64().unwrap() - y["t_s"].as_f64().unwrap()).abs();
        assert!(
            d < 1e-3 * window,
            "event {i}: breakaway {} vs {}",
            x["t_s"],
            y["t_s"]
        );
        let (sx, sy) = (x["step_m"].as_f64().unwrap(), y["step_m"].as_f64().unwrap());
        assert!(
            ((sx - sy) / sx).abs() < 0.02,
            "event {i}: step {sx} vs {sy}"
        );
    }
}

/// Slips of one joint followed within 1 ms by a slip of another: cascades.
fn cascades(events: &[serde_json::Value]) -> usize {
    events
        .windows(2)
        .filter(|w| {
            w[0]["joint"] != w[1]["joint"]
                && w[1]["t_s"].as_f64().unwrap() - w[0]["t_s"].as_f64().unwrap() < 1e-3
        })
        .count()
}

/// Two friction joints in a small generated box truss under a fast uniform ramp: a slip
/// of one triggers the other 0.6 ms later and the second chatters (two slips 0.2 ms apart),
/// all inside one dynamic window. The multi-rate driver must give brute force's events.
/// (Beyond ~20 slips this case is chaotic: the fixed integrator at dt / 2 already departs
/// from itself at the fifth slip, so the comparison stops at 0.17 s, ten slips.)
#[test]
fn multirate_matches_fixed_on_cascading_slips_of_two_joints() {
    let dir = tempfile::tempdir().unwrap();
    let joints = [
        "--friction-joint",
        "member=longeron_b0_c0,end=b,fs=50,fk=0.9",
        "--friction-joint",
        "member=longeron_b2_c2,end=a,fs=50,fk=0.9",
    ];
    let ((fixed, fs), (multi, ms)) = generated_box_truss_runs(dir.path(), &joints, 0.17);
    assert!(fixed.len() >= 8, "{} slips", fixed.len());
    let joints: std::collections::BTreeSet<&str> =
        fixed.iter().map(|e| e["joint"].as_str().unwrap()).collect();
    assert_eq!(joints.len(), 2, "both joints slip");
    assert!(cascades(&fixed) > 0);
    assert_same_events(&fixed, &multi, 0.17);
    assert!(ms["steps"].as_u64().unwrap() < fs["steps"].as_u64().unwrap());
}

/// Many live joints (issue 13): every batten end of the 3-bay truss a friction joint (32,
/// Fs 30 N median with log-normal scatter 0.1, fk 0.8, seed 7), 0.12 s of the 50 K/s
/// ramp. Measured: 64 slips of 12 joints, 30 of them within 1 ms of another joint's slip;
/// the multi-rate breakaways within 4.4e-4 of the window of brute force's (one joint's
/// drift 13-52 us, growing with its slips; the others within 11 us), steps within 0.15 %.
#[test]
fn multirate_matches_fixed_with_many_live_joints_and_cascades() {
    let dir = tempfile::tempdir().unwrap();
    let joints = [
        "--friction-joints",
        "battens",
        "--joint-limits",
        "fs=30,fk=0.8",
        "--friction-scatter",
        "0.1",
        "--seed",
        "7",
    ];
    let window = 0.12;
    let ((fixed, fs), (multi, ms)) = generated_box_truss_runs(dir.path(), &joints, window);
    let text = std::fs::read_to_string(dir.path().join("truss.urdf")).unwrap();
    assert_eq!(text.matches("<creak:friction ").count(), 32, "live joints");
    let slipped: std::collections::BTreeSet<&str> =
        fixed.iter().map(|e| e["joint"].as_str().unwrap()).collect();
    assert!(slipped.len() >= 10, "{} joints slipped", slipped.len());
    assert!(fixed.len() >= 40, "{} slips", fixed.len());
    assert!(cascades(&fixed) >= 10, "{} cascades", cascades(&fixed));
    assert_same_events(&fixed, &multi, window);
    assert!(ms["steps"].as_u64().unwrap() < fs["steps"].as_u64().unwrap());
}

/// The bolted slip joint (spec B) through the start of its heater cycle: the thermal
/// environment solved by the thermal network, nine slips of the right bolt in its first
/// 14 s (the whole 1800 s cycle has 5302). Multi-rate against brute force on a second
/// structure and a load the MODE cases do not have (an environment file).
#[test]
fn multirate_matches_fixed_on_the_slip_joint_heater_start() {
    let dir = tempfile::tempdir().unwrap();
    let window = 14.0;
    let events = |integrator: &str| {
        let out = dir.path().join(integrator);
        let status = Command::new(env!("CARGO_BIN_EXE_creak"))
            .current_dir(root())
            .args([
                "run",
                "urdf/slip_joint.urdf",
                "--load",
                "scenarios/slip_joint_heater.toml",
                "--t-end",
                "14",
                "--dt",
                "1e-5",
                "--quiet",
                "--integrator",
                integrator,
                "--out",
            ])
            .arg(&out)
            .status()
            .unwrap();
        assert!(status.success());
        let text = std::fs::read_to_string(out.join("events.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v.as_array().unwrap().clone()
    };
    let (fixed, multi) = (events("fixed"), events("multirate"));
    assert!(fixed.len() >= 5, "{} slips", fixed.len());
    assert_same_events(&fixed, &multi, window);
}
