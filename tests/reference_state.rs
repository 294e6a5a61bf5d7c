//! The joint's interface force at T_ref (cable pretension, initial offsets) in `reduce`,
//! the ROM and `compare`; what `compare` says it left out; energy residuals with their
//! bound.

use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::fe::{self, StaticsOptions, ThermalLoad};
use thermal_creak::friction::{Coulomb, Jenkins};
use thermal_creak::load::LoadProfile;
use thermal_creak::reduce::{reduce, ReduceOptions};
use thermal_creak::rom::{CreakElement, CreakModel, RunOptions};
use thermal_creak::structure::Structure;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn load(name: &str) -> Structure {
    thermal_creak::urdf::load_file(root().join("urdf").join(name)).unwrap()
}

fn creak(args: &[&str]) -> std::process::Output {
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn reduce_first_slip_equals_the_statics_slip_factor_with_pretension() {
    let s = load("mode.urdf");
    let j = s.friction_joint_by_name("end_bay_longeron_pin").unwrap();
    let r = reduce(&s, j, &ReduceOptions::default()).unwrap();
    let st = fe::statics(
        &s,
        &ThermalLoad::uniform(&s, 1.0),
        &StaticsOptions::default(),
    )
    .unwrap();
    let jr = &st.joints[j.0];
    let pre = jr.interface_force - jr.thermal_interface_force;
    assert!(pre.abs() > 100.0, "pretension puts {pre} N on the joint");
    assert!(
        ((r.reference_force - pre) / pre).abs() < 1e-9,
        "{} vs {pre}",
        r.reference_force
    );
    let fwd = jr.slip_factor.unwrap();
    let rev = jr.slip_factor_reverse.unwrap();
    assert!(
        ((r.critical_load_factor - fwd) / fwd).abs() < 1e-6,
        "reduce {} vs statics {fwd}",
        r.critical_load_factor
    );
    assert!(
        ((r.critical_load_factor_reverse - rev) / rev).abs() < 1e-6,
        "reduce {} vs statics {rev}",
        r.critical_load_factor_reverse
    );
    // Without the reference force it would be Fs / |F per K|, five times later.
    assert!(r.xi1t_cr / r.xi1t.abs() > 4.0 * r.critical_load_factor);
}

#[test]
fn reduce_of_unstressed_joints_is_unchanged() {
    for (file, joint) in [
        ("creak_element.urdf", "element"),
        ("slip_joint.urdf", "right_bolt"),
    ] {
        let s = load(file);
        let j = s.friction_joint_by_name(joint).unwrap();
        let r = reduce(&s, j, &ReduceOptions::default()).unwrap();
        assert_eq!(r.reference_force, 0.0, "{file}");
        assert_eq!(r.critical_load_factor, r.xi1t_cr / r.xi1t.abs(), "{file}");
        assert_eq!(r.critical_load_factor_reverse, -r.critical_load_factor);
    }
}

/// A pre-stressed static element under a ramp: the first slip is where
/// `|F0 + k1 k2/(k1+k2) (1 - alpha_r) x1t| = Fs`, and the run starts carrying `F0`.
#[test]
fn rom_starts_from_the_reference_force() {
    let (k1, k2, fs, fk, alpha_r, f0) = (2e5, 8e5, 200.0, 190.0, -0.5, -150.0);
    let ks = k1 * k2 / (k1 + k2);
    let rate = -0.1; // x1t per s: the force goes negative, towards -Fs
    let x1t_cr = (-fs - f0) / (ks * (1.0 - alpha_r));
    let t_cr = x1t_cr / rate;
    let t_end = 2.0 * t_cr;
    let laws: [(&str, CreakModel); 2] = [
        (
            "coulomb",
            CreakModel::builder(CreakElement::static_element(k1, k2).unwrap())
                .coulomb(fs, fk)
                .x1t(LoadProfile::ramp(rate, 0.0))
                .alpha_r(alpha_r)
                .reference_force(f0)
                .build()
                .unwrap(),
        ),
        (
            "jenkins",
            CreakModel::builder(CreakElement::dynamic(k1, k2, 0.05, 0.01).unwrap())
                .friction(Box::new(
                    Jenkins::new(Coulomb::new(fs, fk).unwrap(), 1e9).unwrap(),
                ))
                .x1t(LoadProfile::ramp(rate, 0.0))
                .alpha_r(alpha_r)
                .reference_force(f0)
                .build()
                .unwrap(),
        ),
    ];
    for (name, model) in laws {
        let run = model
            .run(t_end, RunOptions::default().sample_dt(t_end / 200.0))
            .unwrap();
        let s0 = &run.samples[0];
        assert!(
            (s0.force - f0).abs() < 1e-6 * fs,
            "{name}: starts at {}",
            s0.force
        );
        assert_eq!(
            s0.x1t, 0.0,
            "{name}: x1t reported without the reference offset"
        );
        let first = run
            .slips
            .first()
            .unwrap_or_else(|| panic!("{name}: no slip"));
        assert!(
            ((first.x1t - x1t_cr) / x1t_cr).abs() < 1e-3,
            "{name}: first slip at x1t {} vs {x1t_cr}",
            first.x1t
        );
        assert_eq!(first.direction, -1.0, "{name}");
        assert!(
            run.energy.relative_residual < 1e-6,
            "{name}: {:?}",
            run.energy
        );
    }
}

#[test]
fn compare_starts_the_rom_from_the_pretensioned_state() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = creak(&[
        "compare",
        "urdf/mode.urdf",
        "--load",
        "scenarios/mode_heating_fast.toml",
        "--t-end",
        "0.56",
        "--quiet",
        "--out",
        out,
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let v = json(&dir.path().join("compare.json"));
    let e = &v["errors"];
    // Both slip first at dT 10.44 K (t 0.522 s at 20 K/s); without the pretension the ROM
    // would not slip before dT 51.9 K.
    assert!(e["count_rapier"].as_u64().unwrap() >= 1, "{e}");
    assert!(e["count_rom"].as_u64().unwrap() >= 1, "{e}");
    assert!(e["first_slip_rel"].as_f64().unwrap() < 1e-3, "{e}");
    assert!(v["element"]["reference_force"].as_f64().unwrap() < -100.0);
    let notes = v["notes"].as_array().unwrap();
    assert!(notes[0].as_str().unwrap().contains("pretension"), "{v}");
    assert!(
        stderr.contains("note: the interface force at T_ref"),
        "{stderr}"
    );
    assert!(v.get("warnings").is_none(), "one joint: no warning");
    // The energy residuals are printed with their bound.
    assert!(
        stdout.contains("energy residual: rapier") && stdout.contains("5e-2 bound"),
        "{stdout}"
    );
}

#[test]
fn compare_warns_about_other_joints_that_slipped() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let o = creak(&[
        "compare",
        "urdf/mode_all_joints.urdf",
        "--load",
        "scenarios/mode_heating_fast.toml",
        "--t-end",
        "0.002",
        "--quiet",
        "--out",
        out,
    ]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    let v = json(&dir.path().join("compare.json"));
    let events = json(&dir.path().join("rapier/events.json"));
    let joint = v["joint"].as_str().unwrap();
    let others = v["other_joints"].as_array().unwrap();
    assert!(!others.is_empty(), "{v}");
    let warnings = v["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), others.len());
    for (o, w) in others.iter().zip(warnings) {
        let name = o["joint"].as_str().unwrap();
        assert_ne!(name, joint);
        let n = events
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["joint"] == name)
            .count();
        assert_eq!(o["slips"].as_u64().unwrap() as usize, n, "{name}");
        let w = w.as_str().unwrap();
        assert!(
            w.contains(name) && w.contains(&format!("{n} slip(s)")),
            "{w}"
        );
        assert!(stderr.contains(&format!("warning: {w}")), "{stderr}");
    }
}

#[test]
fn run_prints_its_energy_residual_with_the_bound() {
    let dir = tempfile::tempdir().unwrap();
    let o = creak(&[
        "run",
        "urdf/creak_element.urdf",
        "--load",
        "scenarios/creak_element_ramp.toml",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("(within the 5e-2 bound)"), "{stdout}");
}
