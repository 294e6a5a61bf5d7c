//! The petal scenario (scenarios/petal_groups.toml on urdf/petal.urdf): the numbers its
//! comments quote, and short runs of the rapier scene under it.

use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::fe::{statics, StaticsOptions, ThermalLoad};
use thermal_creak::reduce::{reduce, ReduceOptions};
use thermal_creak::structure::Structure;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn petal() -> Structure {
    thermal_creak::urdf::load_file(root().join("urdf/petal.urdf")).unwrap()
}

/// x1t (m) at the tip latch for member temperature changes `dt(member)` (K).
fn x1t(s: &Structure, dt: impl Fn(&thermal_creak::structure::Member) -> f64) -> f64 {
    let load = ThermalLoad {
        members: s.members().iter().map(dt).collect(),
        cables: vec![0.0; s.cables().len()],
        uniform: None,
        gradients: Vec::new(),
    };
    let j = s.friction_joint_by_name("tip_latch").unwrap();
    let opts = ReduceOptions {
        load: Some(load),
        attached_modes: 0,
        ..ReduceOptions::default()
    };
    reduce(s, j, &opts).unwrap().x1t
}

#[test]
fn the_scenario_comments_hold() {
    let s = petal();
    let j = s.friction_joint_by_name("tip_latch").unwrap();
    let p = reduce(&s, j, &ReduceOptions::default()).unwrap();
    assert!((p.x_star - 0.134).abs() < 1e-3, "x* {}", p.x_star);
    // Through-thickness difference: top longerons +1/2, bottom -1/2 per K of dT_m gives
    // the spec's alpha l^2 / (2 h) at the tip.
    // The faces' groups hold the top (z = 0.1 m) and the bottom (z = 0) longerons.
    for m in s.members() {
        let (za, zb) = (s.node(m.a).position.z, s.node(m.b).position.z);
        match m.group.as_str() {
            "longeron_top" => assert!(za > 0.05 && zb > 0.05, "{}", m.name),
            "longeron_bottom" => assert!(za < 0.05 && zb < 0.05, "{}", m.name),
            _ => {}
        }
    }
    let q = x1t(&s, |m| match m.group.as_str() {
        "longeron_top" => 0.5,
        "longeron_bottom" => -0.5,
        _ => 0.0,
    });
    let spec = 2e-5 * 8.0f64.powi(2) / (2.0 * 0.1);
    assert!((q.abs() / spec - 1.0).abs() < 1e-3, "q_t {q} vs {spec}");
    let dt_first = p.x_star * p.xi1t_cr / q.abs();
    assert!(
        (dt_first - 21.0).abs() < 0.1,
        "first slip at dT_m = {dt_first}"
    );
    // Whole member sets: tiny tip displacements (both faces alike).
    for (g, expect) in [
        ("longeron", 4.1e-8),
        ("batten", -1.0e-6),
        ("diagonal", -4.2e-8),
    ] {
        let x = x1t(&s, |m| if m.group.starts_with(g) { 1.0 } else { 0.0 });
        assert!((x / expect - 1.0).abs() < 0.05, "{g}: {x:e} m/K");
    }
    // The scenario at t = 600 s: the latch holds ~3900 times below Fs.
    let t: f64 = 600.0;
    let dt = |tau: f64| 40.0 * (1.0 - (-t / tau).exp());
    let load = ThermalLoad {
        members: s
            .members()
            .iter()
            .map(|m| match m.group.as_str() {
                "longeron_top" | "longeron_bottom" => dt(120.0),
                "batten" => dt(300.0),
                "diagonal" => dt(60.0),
                _ => 0.0,
            })
            .collect(),
        cables: vec![],
        uniform: None,
        gradients: Vec::new(),
    };
    let r = statics(&s, &load, &StaticsOptions::default()).unwrap();
    let f = r.joints[0].interface_force;
    assert!((f.abs() - 3.2e-5).abs() < 0.05e-5, "{f}");
    assert!(r.joints[0].static_limit / f.abs() > 3800.0);
}

/// `creak run urdf/petal.urdf --load LOAD`; returns summary.json.
fn run_load(load: &str, extra: &[&str], out: &Path) -> serde_json::Value {
    let o = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(["run", "urdf/petal.urdf", "--load", load, "--quiet", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

fn run(extra: &[&str], out: &Path) -> serde_json::Value {
    run_load("scenarios/petal_groups.toml", extra, out)
}

#[test]
fn the_petal_scene_runs_the_scenario_and_the_latch_holds() {
    let dir = tempfile::tempdir().unwrap();
    // The whole 600 s with the default multirate integrator (no slip: one scan).
    let s = run(&[], &dir.path().join("multirate"));
    assert_eq!(s["status"], "completed");
    assert_eq!(s["events"], 0);
    assert_eq!(s["simulated_seconds"].as_f64(), Some(600.0));
    // Its quasi-static latch force at 600 s is the linear statics' -3.22e-5 N (above):
    // the quasi-static model's regularisation must not stiffen the soft petal.
    let text = std::fs::read_to_string(dir.path().join("multirate/histories.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "force_tip_latch_N")
        .unwrap();
    let last = text.lines().last().unwrap();
    let f: f64 = last.split(',').nth(col).unwrap().parse().unwrap();
    assert!(
        (f + 3.22e-5).abs() < 0.02e-5,
        "quasi-static latch force {f} N"
    );
    // A dynamic window of 0.2 s (2000 steps of the rapier scene from the quasi-static
    // start): stable, no slip, energy balanced.
    let s = run(
        &["--integrator", "fixed", "--t-end", "0.2"],
        &dir.path().join("fixed"),
    );
    assert_eq!(s["status"], "completed");
    assert_eq!(s["events"], 0);
    assert_eq!(s["steps"], 2000);
    let rel = s["energy_residual_relative"].as_f64().unwrap();
    assert!(rel.abs() < 0.01, "energy residual {rel}");
    let text = std::fs::read_to_string(dir.path().join("fixed/histories.csv")).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "force_tip_latch_N")
        .unwrap();
    let fmax = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(col).unwrap().parse::<f64>().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(fmax < 1e-3 * 0.125, "largest latch force {fmax} N");
}

/// The spec's load (scenarios/petal_through_thickness.toml: the faces at +-dT_m/2, dT_m
/// approaching 30 K with a 120 s time constant) with the default multirate integrator: one
/// slip, where and as large as the reduced creak element of the latch says.
#[test]
fn the_through_thickness_difference_slips_the_latch_once() {
    let s = petal();
    let j = s.friction_joint_by_name("tip_latch").unwrap();
    let p = reduce(&s, j, &ReduceOptions::default()).unwrap();
    // dT_m of the first slip from the element (x1t per K of dT_m from the faces' groups),
    // and its time under the scenario's dT_m(t) = 30 (1 - exp(-t / 120)).
    let q = x1t(&s, |m| match m.group.as_str() {
        "longeron_top" => 0.5,
        "longeron_bottom" => -0.5,
        _ => 0.0,
    });
    let dt_first = p.x_star * p.xi1t_cr / q.abs();
    let t_first = -120.0 * (1.0 - dt_first / 30.0).ln();
    // A kappa >> 1 element slips from Fs to 2 Fk - Fs: a step of 2 (Fs - Fk) / k1 in half a
    // period of its pin-side mode.
    let step = 2.0 * (p.fs - p.fk_force) / (p.k1 * p.k2 / (p.k1 + p.k2));
    let half_period = std::f64::consts::PI / p.omega;
    let dir = tempfile::tempdir().unwrap();
    let summary = run_load("scenarios/petal_through_thickness.toml", &[], dir.path());
    assert_eq!(summary["status"], "completed");
    let events: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("events.json")).unwrap())
            .unwrap();
    let events = events.as_array().unwrap();
    assert_eq!(events.len(), 1, "{events:?}");
    let e = &events[0];
    let (t, d, dur) = (
        e["t_s"].as_f64().unwrap(),
        e["step_m"].as_f64().unwrap().abs(),
        e["duration_s"].as_f64().unwrap(),
    );
    eprintln!(
        "first slip at dT_m = {dt_first:.3} K: t {t:.3} s vs {t_first:.3} s; step {d:.5} m vs {step:.5} m; duration {dur:.3} s vs {half_period:.3} s"
    );
    assert!(
        (t / t_first - 1.0).abs() < 1e-3,
        "breakaway {t} s vs {t_first} s"
    );
    assert!((d / step - 1.0).abs() < 5e-3, "step {d} m vs {step} m");
    // The element has one pin-side mode; the truss has more (measured: 1.3 % short).
    assert!(
        (dur / half_period - 1.0).abs() < 0.03,
        "slip lasts {dur} s vs {half_period} s"
    );
    let rel = summary["energy_residual_relative"].as_f64().unwrap();
    assert!(rel.abs() < 0.01, "energy residual {rel}");
}
