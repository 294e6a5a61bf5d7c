//! `creak report SWEEP`: the distributions of a sweep, against the case records.

mod sweep_support;

use sweep_support::{creak, creak_ok, plan, root};
use thermal_creak::sweep::{write_sweep_report, CaseRecord, CycleBasis};

/// Two heat/cool cycles of the creak element (first slip at dT = 2 K heating; the
/// 6 K cycle also slips back while cooling).
const CYCLE_LOAD: &str = r#"title = "creak element, two 6 K heat/cool cycles"
t_end = 1.6

[temperature]
uniform = "cycle:amp=6,t_on=0.4,tc=0.1,t_off=0.4,cycles=2"

[run]
dt = 4e-5
substeps = 4
"#;

#[test]
fn sweep_report_counts_events_per_cycle_from_the_records() {
    let dir = tempfile::tempdir().unwrap();
    let load = dir.path().join("cycle.toml");
    std::fs::write(&load, CYCLE_LOAD).unwrap();
    let sweep = dir.path().join("sweep");
    let element = root().join("urdf/creak_element.urdf");
    plan(
        element.to_str().unwrap(),
        load.to_str().unwrap(),
        6,
        11,
        &["joints.*.static_force=lognormal(sigma=0.2)"],
        &sweep,
    );
    creak_ok(&["sweep", "run", sweep.to_str().unwrap(), "--quiet"]);
    let out = creak_ok(&["report", sweep.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("6 of 6 cases completed"), "{stdout}");

    let r = write_sweep_report(&sweep, Some("t")).unwrap();
    assert_eq!(
        r.basis,
        CycleBasis::Profile {
            period: 0.8,
            cycles: 2
        }
    );
    // Independently: each case's record, events over the two cycles it spans.
    let mut expected = Vec::new();
    let (mut heating, mut cooling) = (0, 0);
    for i in 0..6 {
        let rec =
            CaseRecord::read(&sweep.join(format!("cases/case_{i:06}/sweep_case.json"))).unwrap();
        expected.push(rec.events.len() as f64 / 2.0);
        heating += rec
            .events
            .iter()
            .filter(|e| e.mean_temperature_rate_k_per_s > 0.0)
            .count();
        cooling += rec
            .events
            .iter()
            .filter(|e| e.mean_temperature_rate_k_per_s < 0.0)
            .count();
    }
    assert_eq!(r.events_per_cycle, expected);
    assert!(expected.iter().all(|&n| n >= 1.0), "{expected:?}");
    assert!(
        heating > 0 && cooling > 0,
        "heating {heating}, cooling {cooling}"
    );
    let total = (heating + cooling) as f64;
    let hf = r.stats.heating_fraction.unwrap();
    assert!((hf - heating as f64 / total).abs() < 1e-12, "{hf}");

    let html = std::fs::read_to_string(&r.html).unwrap();
    for id in [
        "id=\"plan\"",
        "id=\"split\"",
        "id=\"distributions\"",
        "id=\"joints\"",
        "id=\"sensitivity\"",
    ] {
        assert!(html.contains(id), "missing {id}");
    }
    assert!(html.contains("events per thermal cycle"));
    assert!(html.contains("period 0.8 s, 2 cycle(s)"));
    assert_eq!(
        html.matches("data:image/png;base64,").count(),
        r.plots.len()
    );
    assert!(r.plots.len() >= 5, "{:?}", r.plots);
    for p in &r.plots {
        assert!(
            std::fs::metadata(p).unwrap().len() > 2000,
            "{}",
            p.display()
        );
    }
}

#[test]
fn a_malformed_plan_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("plan.toml"), "format = 1\nseed = \"x\"\n").unwrap();
    let out = creak()
        .args(["report", dir.path().to_str().unwrap()])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("plan.toml") && !err.contains("panicked"),
        "{err}"
    );
}

/// The creak element with a noisy accelerometer on the slider.
const NOISY_LOAD: &str = r#"title = "creak element, ramp, noisy accelerometer"
t_end = 0.5

[temperature]
uniform = "ramp:rate=10"

[run]
dt = 4e-5
substeps = 4

[[sensors]]
name = "acc_slider"
kind = "accelerometer"
link = "slider"
direction = [1.0, 0.0, 0.0]
band = [5.0, 8000.0]
noise_rms = 0.5
"#;

#[test]
fn each_case_draws_its_own_sensor_noise() {
    let dir = tempfile::tempdir().unwrap();
    let load = dir.path().join("noisy.toml");
    std::fs::write(&load, NOISY_LOAD).unwrap();
    let sweep = dir.path().join("sweep");
    let element = root().join("urdf/creak_element.urdf");
    let mut a = sweep_support::plan_args(
        element.to_str().unwrap(),
        load.to_str().unwrap(),
        1,
        5,
        &["joints.*.static_force=lognormal(sigma=0.2)"],
        &sweep,
    );
    a.extend(["--integrator".to_string(), "fixed".to_string()]);
    creak_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
    creak_ok(&["sweep", "run", sweep.to_str().unwrap(), "--quiet"]);
    // The same case inputs through `creak run`: the same motion, the file's own noise.
    let case = sweep.join("cases/case_000000");
    let rerun = dir.path().join("rerun");
    creak_ok(&[
        "run",
        case.join("inputs/structure.urdf").to_str().unwrap(),
        "--load",
        case.join("inputs/load.toml").to_str().unwrap(),
        "--integrator",
        "fixed",
        "--out",
        rerun.to_str().unwrap(),
        "--quiet",
    ]);
    let read = |p: &std::path::Path| std::fs::read(p).unwrap();
    assert_eq!(
        read(&case.join("events.json")),
        read(&rerun.join("events.json"))
    );
    let (ra, rb) = (
        read(&case.join("records/record_0001.csv")),
        read(&rerun.join("records/record_0001.csv")),
    );
    assert_eq!(ra.len() > 1000, rb.len() > 1000);
    assert_ne!(ra, rb, "the case's record carries the file's default noise");
}
