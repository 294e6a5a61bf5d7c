//! `creak compare` on the creak element in both variants, under the spec's ramp and
//! exponential example: the acceptance numbers of the rapier-scene issue (rapier vs ROM
//! first slip within 0.5 %, every step within 2 %, same number of slips).
//!
//! * `urdf/creak_element_static.urdf` (stiff, light: omega ~ 8.7e6 rad/s, omega h ~ 87 at
//!   the scenarios' dt = 4e-5 s with 4 substeps): `--rom auto` must pick the static
//!   (massless) element and `--assembly auto` the multibody tree.
//! * `urdf/creak_element.urdf` (1 kg fittings, omega ~ 1000 rad/s, omega h = 0.01): the
//!   dynamic element on impulse joints.

use std::path::PathBuf;
use std::process::Command;

/// x* = Fs / k1 of both files (m).
const X_STAR: f64 = 1e-5;
/// Static slip step A_c = (1 + 1/kappa)(1 - fk) = 0.4 x* (kappa = 1, fk = 0.8).
const A_C: f64 = 0.4 * X_STAR;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn compare(urdf: &str, load: &str, extra: &[&str]) -> serde_json::Value {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(["compare", urdf, "--load", load, "--json", "--out"])
        .arg(dir.path())
        .args(extra)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.path().join("compare.png").exists());
    assert!(dir.path().join("rapier").join("events.json").exists());
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The acceptance bounds; returns the rapier steps (m).
fn accept(label: &str, v: &serde_json::Value, min_slips: u64) -> Vec<f64> {
    let e = &v["errors"];
    println!("{label}: setup {}, errors {e}", v["setup"]);
    assert_eq!(e["count_rapier"], e["count_rom"], "{label}: {e}");
    assert!(
        e["count_rom"].as_u64().unwrap() >= min_slips,
        "{label}: {e}"
    );
    let first = e["first_slip_rel"].as_f64().unwrap();
    assert!(first < 0.005, "{label}: first slip {first}");
    let step = e["step_rel_max"].as_f64().unwrap();
    assert!(step < 0.02, "{label}: steps {step}");
    assert_eq!(e["direction_mismatches"], 0, "{label}");
    v["rapier"]["slips"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["step_m"].as_f64().unwrap())
        .collect()
}

#[test]
fn static_variant_under_the_ramp() {
    // 10 K/s: slips at dT = 2 K then every 0.4 K. The scenario's t_end = 1 s (10 K) puts
    // the 21st static slip exactly on the end time, where a slip count is ill-posed (the
    // scene's slips lag 0.2 % each, so it lands just after the end): end halfway between
    // two slips instead (9.8 K, 20 slips).
    let v = compare(
        "urdf/creak_element_static.urdf",
        "scenarios/creak_element_ramp.toml",
        &["--t-end", "0.98"],
    );
    assert_eq!(v["setup"]["rom_element"], "static");
    assert_eq!(v["setup"]["assembly"], "multibody");
    assert!(v["setup"]["omega_h_pin"].as_f64().unwrap() >= 10.0);
    let steps = accept("static ramp", &v, 20);
    assert_eq!(steps.len(), 20);
    // The static jump A_c, not the dynamic element's overshoot 2 A_c.
    for s in steps {
        assert!((s / A_C - 1.0).abs() < 0.02, "step {} x*", s / X_STAR);
    }
}

#[test]
fn static_variant_under_the_spec_exponential() {
    // dT = 1.78 + 2 (1 - exp(-t / 0.1 s)) K to t = 0.2 s (3.51 K): slips at 2.0, 2.4, 2.8,
    // 3.2 K.
    let v = compare(
        "urdf/creak_element_static.urdf",
        "scenarios/creak_element_exp.toml",
        &[],
    );
    assert_eq!(v["setup"]["rom_element"], "static");
    assert_eq!(v["setup"]["assembly"], "multibody");
    let steps = accept("static exp", &v, 4);
    assert_eq!(steps.len(), 4);
    for s in steps {
        assert!((s / A_C - 1.0).abs() < 0.02, "step {} x*", s / X_STAR);
    }
}

#[test]
fn dynamic_variant_under_the_ramp_and_the_spec_exponential() {
    for (load, min_slips) in [
        ("scenarios/creak_element_ramp.toml", 10),
        ("scenarios/creak_element_exp.toml", 2),
    ] {
        let v = compare("urdf/creak_element.urdf", load, &[]);
        assert_eq!(v["setup"]["rom_element"], "dynamic", "{load}");
        assert_eq!(v["setup"]["assembly"], "impulse", "{load}");
        let steps = accept(load, &v, min_slips);
        // kappa / mu = 1: the dynamic step is 2 A_c for a load at rest, slightly more under
        // a load that keeps rising during the slip (measured up to 2.07 A_c under the
        // exponential's 18 K/s at the first slip); never the static A_c.
        for s in steps {
            assert!((1.95..2.15).contains(&(s / A_C)), "step {} x*", s / X_STAR);
        }
    }
}

#[test]
fn the_explicit_choice_overrides_the_rule() {
    // The dynamic element's scene with the static ROM forced: the scene overshoots to about
    // 2 A_c, so the steps disagree by about 100 % (the comparison reports it, it does not
    // hide it).
    let v = compare(
        "urdf/creak_element.urdf",
        "scenarios/creak_element_exp.toml",
        &["--rom", "static", "--assembly", "impulse"],
    );
    assert_eq!(v["setup"]["rom_element"], "static");
    assert_eq!(v["setup"]["assembly"], "impulse");
    let step = v["errors"]["step_rel_max"].as_f64().unwrap();
    assert!(
        step > 0.5,
        "static ROM vs dynamic scene: steps differ by {step}"
    );
}

/// The dynamic element of the static file (both masses ~1e-8 kg, omega ~ 8.7e6 rad/s):
/// undamped, a slip overshoots to 2 Fk - Fs whatever the masses, so every step is twice
/// the static one, 2 (Fs - Fk) (1/k1 + 1/k2) = 2 A_c. (Its modal propagator used to fail
/// with a singular eigenvector matrix; the state matrix is balanced first now.) rapier on
/// impulse joints does not slip this file at all (omega h = 86), so only the ROM side is
/// checked.
#[test]
fn dynamic_rom_of_the_stiff_light_file_steps_twice_the_static_element() {
    let v = compare(
        "urdf/creak_element_static.urdf",
        "scenarios/creak_element_ramp.toml",
        &["--rom", "dynamic", "--quiet"],
    );
    assert_eq!(v["setup"]["rom_element"], "dynamic");
    let slips = v["rom"]["slips"].as_array().unwrap();
    // The ramp to 10 K loads the joint by 5 N/K: the first slip at 2 K (Fs = 10 N), then
    // one every 0.8 K (each drops the force by 2 (Fs - Fk) = 4 N): 11 by 10 K.
    assert_eq!(slips.len(), 11, "{slips:?}");
    for s in slips {
        let step = s["step_m"].as_f64().unwrap();
        assert!(
            (step / (2.0 * A_C) - 1.0).abs() < 1e-3,
            "step {step} m vs {} m",
            2.0 * A_C
        );
    }
}
