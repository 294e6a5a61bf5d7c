//! The structure's linear buckling load factor (`fe::stability`) against Euler's closed
//! forms on the shipped struts, and on a strut that nothing compresses.

use std::f64::consts::PI;

use thermal_creak::fe::{self, StaticsOptions, ThermalLoad};

const E: f64 = 6.9e10;
const D: f64 = 0.02;
const ALPHA: f64 = 2.36e-5;
const L: f64 = 1.0;

fn load_factor(file: &str, dt: f64) -> Option<f64> {
    let s = thermal_creak::urdf::load_file(file).unwrap();
    let r = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, dt),
        &StaticsOptions::default(),
    )
    .unwrap();
    fe::stability(&s, &r).unwrap().load_factor
}

#[test]
fn a_heated_pinned_strut_buckles_at_the_euler_load() {
    // Both clevises fixed: heating by dT compresses the strut by E A alpha dT. Pinned
    // about y at both ends: it buckles in the x-z plane at pi^2 E I / L^2.
    let (a, i) = (PI * D * D / 4.0, PI * D.powi(4) / 64.0);
    let euler = PI * PI * E * i / (L * L);
    for dt in [1.0, 4.0] {
        let lambda = load_factor("urdf/strut_pinned.urdf", dt).expect("a compressed strut");
        let dt_crit = lambda * dt;
        let closed = euler / (E * a * ALPHA);
        let err = dt_crit / closed - 1.0;
        eprintln!(
            "dT {dt} K: buckles at {dt_crit:.6} K against {closed:.6} K ({:+.2e})",
            err
        );
        assert!(err.abs() < 1e-3, "{dt_crit} vs {closed}");
    }
    // Cooled, the strut is in tension: nothing buckles.
    assert_eq!(load_factor("urdf/strut_pinned.urdf", -2.0), None);
}

#[test]
fn a_free_cantilever_has_no_force_and_no_buckling_load() {
    assert_eq!(load_factor("urdf/strut_cantilever.urdf", 10.0), None);
}

#[test]
fn statics_reports_the_load_factor_in_json_and_warns_past_it() {
    let run = |dt: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_creak"))
            .args([
                "statics",
                "urdf/strut_pinned.urdf",
                "--delta-t",
                dt,
                "--json",
            ])
            .output()
            .unwrap()
    };
    let out = run("4");
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let lambda = v["stability"]["load_factor"].as_f64().unwrap();
    let (a, i) = (PI * D * D / 4.0, PI * D.powi(4) / 64.0);
    let closed = PI * PI * E * i / (L * L) / (E * a * ALPHA);
    assert!((4.0 * lambda / closed - 1.0).abs() < 1e-3, "{lambda}");
    assert!(String::from_utf8_lossy(&out.stderr).is_empty());
    // Past the Euler load the linear statics state is not stable: a warning says so.
    let out = run("12");
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning: the structure is not stable"),
        "{err}"
    );
}
