//! Virtual instruments in runs of the creak element (urdf/creak_element.urdf): records
//! triggered at the slips, their pre-trigger fraction and channels, raw values against
//! closed forms, and bit-identical repeat runs, for the fixed and the multi-rate driver.
//!
//! The element: k1 = k2 = 1e6 N/m, Fs = 10 N, Fk = 8 N, CTE 1e-5 /K on the pin path,
//! x1t = 1e-5 m per K; stuck, the interface force is k x1t / 2, so the pin path's
//! mechanical strain is -alpha dT / 2 and the slider moves alpha dT L / 2. At breakaway
//! the slider (1 kg fitting + half of a 0.01 kg bar) is pushed by Fs - Fk = 2 N.

use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::rundir::RecordIndex;

const RATE: f64 = 51_200.0;
const POINTS: usize = 1024;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn load_file(dir: &Path, dt: f64) -> PathBuf {
    let text = format!(
        r#"title = "creak element with instruments"
t_end = 0.3
[temperature]
uniform = "ramp:rate=10"
[run]
dt = {dt}
substeps = 4

[[sensors]]
name = "a_slider"          # ideal accelerometer on the slider
kind = "accelerometer"
link = "slider"
direction = [1.0, 0.0, 0.0]

[[sensors]]
name = "a_pin"             # piezoelectric, with a noise floor
kind = "accelerometer"
link = "pin"
direction = [1.0, 0.0, 0.0]
band = [5.0, 8000.0]
noise_rms = 0.001

[[sensors]]
name = "d_k2_mid"          # ideal displacement at the middle of the slider path
kind = "displacement_gauge"
link = "k2_bar"
at = 0.5
direction = [1.0, 0.0, 0.0]

[[sensors]]
name = "sg_k1"
kind = "strain_gauge"
link = "k1_bar"

[[sensors]]
name = "tc_pin"
kind = "thermocouple"
link = "pin"

[[sensors]]
name = "tc_pin_10hz"
kind = "thermocouple"
link = "pin"
band = [0.0, 10.0]

[analyser]
sample_rate = {RATE}
record_points = {POINTS}
pre_trigger = 0.1
threshold = 0.5
source = "any"
"#
    );
    let p = dir.join("element_sensors.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn run(load: &Path, integrator: &str, out: &Path) {
    run_with(load, integrator, out, &[]);
}

fn run_with(load: &Path, integrator: &str, out: &Path, extra: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(["run", "urdf/creak_element.urdf", "--load"])
        .arg(load)
        .args(["--quiet", "--integrator", integrator, "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Every file of a run directory except the wall-clock summary.
fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = Vec::new();
    for sub in ["", "records"] {
        let mut names: Vec<_> = std::fs::read_dir(dir.join(sub))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_file() && !p.ends_with("summary.json"))
            .collect();
        names.sort();
        for p in names {
            let name = p.strip_prefix(dir).unwrap().display().to_string();
            v.push((name, std::fs::read(&p).unwrap()));
        }
    }
    v
}

const CHANNELS: [&str; 6] = [
    "a_slider_m_s2",
    "a_pin_m_s2",
    "d_k2_mid_m",
    "sg_k1_strain",
    "tc_pin_K",
    "tc_pin_10hz_K",
];

/// Checks shared by both drivers; returns the number of records.
fn check_run(out: &Path, dt: f64) -> usize {
    let events = json(&out.join("events.json"));
    let events = events.as_array().unwrap();
    assert_eq!(events.len(), 2, "slips at dT = 2 K and 2.8 K");
    let index = json(&out.join("records/index.json"));
    let records = index["records"].as_array().unwrap();
    assert_eq!(index["pre_trigger_points"], 102);
    assert_eq!(index["channels"].as_array().unwrap().len(), 6);
    // Above the step rate 1/dt the analyser's samples are interpolated between steps.
    assert_eq!(index["interpolated"], RATE > 1.0 / dt);
    // One record per slip, triggered on the slider's ideal accelerometer within one
    // analyser sample (plus the step that carries the velocity change) of breakaway.
    assert_eq!(records.len(), events.len(), "{records:?}");
    let tol = 1.0 / RATE + dt;
    for (i, (r, e)) in records.iter().zip(events).enumerate() {
        let t_break = e["t_s"].as_f64().unwrap();
        let trigger = r["trigger_time_s"].as_f64().unwrap();
        let lag = trigger - t_break;
        assert!(
            (0.0..=tol).contains(&lag),
            "trigger {trigger} s vs breakaway {t_break} s: lag {lag} s (bound {tol} s)"
        );
        assert_eq!(r["nearest_event"]["t_s"].as_f64().unwrap(), t_break);
        assert_eq!(r["trigger_channel"], "a_slider");
        let rec = RecordIndex::read(&out.join("records/index.json"))
            .unwrap()
            .read_record(&out.join("records"), i)
            .unwrap();
        assert_eq!(rec.trigger_time, trigger);
        // The pre-trigger fraction: 10 % of 1024 points before the trigger sample.
        let pre = (rec.trigger_time - rec.start_time) * rec.sample_rate;
        assert!((pre - 102.0).abs() < 1e-6, "pre-trigger {pre} samples");
        assert_eq!(rec.sample_rate, RATE);
        let cols: Vec<String> = (0..rec.channels.len())
            .map(|c| rec.column_name(c))
            .collect();
        assert_eq!(cols, CHANNELS);
        assert_eq!(rec.data.len(), 6);
        let full = rec.len() == POINTS;
        assert_eq!(r["complete"].as_bool().unwrap(), full);
        // The second record runs into the end of the run (0.3 s) only if it started late.
        if !full {
            assert!(rec.start_time + POINTS as f64 / RATE > 0.3 - 1e-9);
        }
        // The trigger sample is the first above threshold on an accelerometer.
        let k = 102;
        assert!(rec.data[0][k].abs() > 0.5);
        assert!(rec.data[0][..k].iter().all(|v| v.abs() <= 0.5));
        // After breakaway the slider feels (Fs - Fk) / m = 2 N / 1.005 kg (the trigger
        // sample itself may be interpolated from the last stuck step).
        let a = rec.data[0][k..k + 4].iter().copied().fold(0.0f64, |m, v| {
            if v.abs() > m.abs() {
                v
            } else {
                m
            }
        });
        assert!(
            (a.abs() - 2.0 / 1.005).abs() < 0.01 * 2.0,
            "slider acceleration {a} m/s²"
        );
        // The pin's thermocouple reads the pin path's temperature (its only member).
        let t0 = rec.start_time;
        let dtemp = 10.0 * t0;
        assert!((rec.data[4][0] - (293.15 + dtemp)).abs() < 1e-9);
        // The 10 Hz thermocouple lags the 10 K/s ramp by sqrt(2) / (2 pi 10 Hz) = 22.5 ms.
        let lag_k = rec.data[4][0] - rec.data[5][0];
        assert!(
            (lag_k - 10.0 * 2f64.sqrt() / (2.0 * std::f64::consts::PI * 10.0)).abs() < 0.01,
            "thermocouple lag {lag_k} K"
        );
        if i > 0 {
            continue;
        }
        // Before the first slip (stuck from the reference state): strain -alpha dT / 2,
        // the slider path's middle alpha dT L / 4.
        let strain = rec.data[3][0];
        assert!(
            (strain + 1e-5 * dtemp / 2.0).abs() < 2e-3 * 1e-5 * dtemp,
            "strain {strain} at dT {dtemp}"
        );
        let d = rec.data[2][0];
        let expect = 1e-5 * dtemp / 4.0;
        assert!(
            (d - expect).abs() < 2e-3 * expect,
            "displacement {d} vs {expect}"
        );
    }
    // Histories carry every sensor, with units.
    let text = std::fs::read_to_string(out.join("histories.csv")).unwrap();
    let header = text.lines().next().unwrap();
    for c in CHANNELS {
        assert!(header.contains(&format!("sensor_{c}")), "{header}");
    }
    records.len()
}

#[test]
fn fixed_run_records_each_slip_and_is_bit_identical() {
    let dir = tempfile::tempdir().unwrap();
    // The fixed driver starts from equilibrium; dt = 4e-5 s is the element's shipped step.
    let dt = 4e-5;
    let load = load_file(dir.path(), dt);
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run(&load, "fixed", &a);
    run(&load, "fixed", &b);
    check_run(&a, dt);
    let index = json(&a.join("records/index.json"));
    assert!(index["quasi_static_s"].as_array().unwrap().is_empty());
    assert!(index["skipped_s"].as_array().unwrap().is_empty());
    assert!(files(&a) == files(&b), "two runs of the same input differ");
}

#[test]
fn multirate_run_records_each_slip_without_stitching_across_gaps() {
    let dir = tempfile::tempdir().unwrap();
    let dt = 1e-5;
    let load = load_file(dir.path(), dt);
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    run(&load, "multirate", &a);
    run(&load, "multirate", &b);
    check_run(&a, dt);
    assert!(files(&a) == files(&b), "two runs of the same input differ");
    let index = json(&a.join("records/index.json"));
    let skipped: Vec<[f64; 2]> = index["skipped_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| [s[0].as_f64().unwrap(), s[1].as_f64().unwrap()])
        .collect();
    assert!(
        skipped.len() >= 2,
        "the gaps before both windows are skipped: {skipped:?}"
    );
    for (k, r) in index["records"].as_array().unwrap().iter().enumerate() {
        let (s, e) = (
            r["start_time_s"].as_f64().unwrap(),
            r["end_time_s"].as_f64().unwrap(),
        );
        for g in &skipped {
            assert!(
                !(s < g[1] && e > g[0]),
                "record [{s}, {e}] spans the skipped interval {g:?}"
            );
        }
        // The window starts 20 steps before the predicted breakaway: the first part of
        // the pre-trigger samples is the quasi-static continuation, and says so.
        let qs = r["quasi_static_s"].as_array().unwrap();
        assert!(!qs.is_empty(), "{r}");
        assert!((qs[0][0].as_f64().unwrap() - s).abs() < 1e-12);
        // After the trigger every sample is rapier's: the window lasts until the record is
        // complete, so its ring-down is measured rather than padded.
        let trigger = r["trigger_time_s"].as_f64().unwrap();
        for q in qs {
            assert!(
                q[1].as_f64().unwrap() <= trigger,
                "padded after the trigger: {r}"
            );
        }
        let rec = RecordIndex::read(&a.join("records/index.json"))
            .unwrap()
            .read_record(&a.join("records"), k)
            .unwrap();
        // Consecutive sample times: no jump inside a record.
        assert!((rec.start_time - s).abs() < 1e-12);
        assert!((e - s - (rec.len() - 1) as f64 / RATE).abs() < 1e-9);
    }
}

/// A dynamic window shorter than a record (`--max-window 2 ms` against 1024 points at
/// 51.2 kHz, 18 ms after the trigger) lasts until the record is complete: after the
/// trigger every sample is rapier's, so the record holds the ring-down, not the
/// quasi-static continuation.
#[test]
fn multirate_windows_outlast_the_records_they_trigger() {
    let dir = tempfile::tempdir().unwrap();
    let load = load_file(dir.path(), 1e-5);
    let out = dir.path().join("short");
    run_with(&load, "multirate", &out, &["--max-window", "0.002"]);
    let index = json(&out.join("records/index.json"));
    let records = index["records"].as_array().unwrap();
    assert!(!records.is_empty());
    for r in records {
        let trigger = r["trigger_time_s"].as_f64().unwrap();
        let end = r["end_time_s"].as_f64().unwrap();
        // Complete, or cut by the run's end (t_end = 0.3 s).
        assert!(r["complete"] == true || end > 0.3 - 2.0 / RATE, "{r}");
        assert!(end - trigger > 0.01, "{r}");
        for q in r["quasi_static_s"].as_array().unwrap() {
            assert!(
                q[1].as_f64().unwrap() <= trigger,
                "padded after the trigger: {r}"
            );
        }
    }
}
