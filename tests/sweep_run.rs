//! `creak sweep run` and `creak sweep merge` on all cores, in shards, killed and resumed;
//! the Parquet tables read back with the `parquet` crate.

mod sweep_support;

use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};

use arrow_schema::DataType;
use sweep_support::{
    bytes, case_entries, complete_cases, copy_plan, creak, creak_ok, plan, read_table,
    same_cases_but_wall_time,
};
use thermal_creak::sweep::CaseRecord;

const ELEMENT: &str = "urdf/creak_element.urdf";
const RAMP: &str = "scenarios/creak_element_ramp.toml";
const VARY: [&str; 2] = [
    "joints.*.static_force=lognormal(sigma=0.2)",
    "joints.element.kinetic_ratio=uniform(0.85,0.98)",
];

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn shards_and_threads_give_the_same_tables_and_a_case_reruns_by_hand() {
    let dir = tempfile::tempdir().unwrap();
    let (all, sharded) = (dir.path().join("all"), dir.path().join("sharded"));
    plan(ELEMENT, RAMP, 5, 4, &VARY, &all);
    copy_plan(&all, &sharded);
    creak_ok(&["sweep", "run", s(&all), "--threads", "2", "--quiet"]);
    creak_ok(&[
        "sweep",
        "run",
        s(&sharded),
        "--shard",
        "1/2",
        "--threads",
        "1",
        "--quiet",
    ]);
    let o = creak_ok(&[
        "sweep",
        "run",
        s(&sharded),
        "--cases",
        "0..5",
        "--threads",
        "1",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("5 cases selected: 2 complete before, 3 run and completed, 0 failed"),
        "{stdout}"
    );
    for d in [&all, &sharded] {
        creak_ok(&["sweep", "merge", s(d)]);
    }
    for f in ["events.parquet", "stats.json"] {
        assert!(
            bytes(&all.join(f)) == bytes(&sharded.join(f)),
            "{f} differs"
        );
    }
    // The Parquet tables: types, units, one row per event.
    let events = read_table(&all.join("events.parquet"));
    let schema = events.schema();
    for (name, dt, unit) in [
        ("case", DataType::Int64, None),
        ("joint", DataType::Utf8, None),
        ("t", DataType::Float64, Some("s")),
        ("direction", DataType::Int8, None),
        ("step", DataType::Float64, Some("m")),
        ("force_before", DataType::Float64, Some("N")),
        ("energy_released", DataType::Float64, Some("J")),
        ("abs_dT", DataType::Float64, Some("K")),
        ("mean_temperature_rate", DataType::Float64, Some("K/s")),
        ("heating", DataType::Boolean, None),
        ("temperature_pin_path", DataType::Float64, Some("K")),
    ] {
        let f = schema.field_with_name(name).unwrap();
        assert_eq!(f.data_type(), &dt, "{name}");
        assert_eq!(f.metadata().get("unit").map(String::as_str), unit, "{name}");
    }
    let cases = read_table(&all.join("cases.parquet"));
    let f = cases
        .schema()
        .field_with_name("joints.element.static_force")
        .unwrap()
        .clone();
    assert_eq!(f.metadata()["unit"], "N");
    assert_eq!(f.metadata()["spec"], VARY[0]);
    assert_eq!(cases.num_rows(), 5);
    let mut total = 0;
    let t = events
        .column_by_name("t")
        .unwrap()
        .as_any()
        .downcast_ref::<arrow_array::Float64Array>()
        .unwrap()
        .clone();
    for k in 0..5 {
        let r = CaseRecord::read(&all.join(format!("cases/case_{k:06}/sweep_case.json"))).unwrap();
        assert!(!r.events.is_empty(), "every case of the ramp slips");
        for (i, e) in r.events.iter().enumerate() {
            assert_eq!(t.value(total + i).to_bits(), e.event.t.to_bits());
            assert!(
                e.mean_temperature_rate_k_per_s > 9.99 && e.mean_temperature_rate_k_per_s < 10.01
            );
        }
        total += r.events.len();
    }
    assert_eq!(events.num_rows(), total);
    // A case's inputs are plain files: `creak run` on them writes the same events.
    let case = all.join("cases/case_000003");
    let again = dir.path().join("again");
    let o = creak()
        .current_dir(&case)
        .args([
            "run",
            "inputs/structure.urdf",
            "--load",
            "inputs/load.toml",
            "--quiet",
            "--out",
            s(&again),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(bytes(&case.join("events.json")) == bytes(&again.join("events.json")));
}

#[test]
fn a_killed_run_resumes_with_the_remaining_cases_only() {
    let dir = tempfile::tempdir().unwrap();
    let (killed, whole) = (dir.path().join("killed"), dir.path().join("whole"));
    let n = 8;
    plan(ELEMENT, RAMP, n, 21, &VARY, &killed);
    copy_plan(&killed, &whole);
    creak_ok(&["sweep", "run", s(&whole), "--threads", "2", "--quiet"]);
    creak_ok(&["sweep", "merge", s(&whole)]);

    let mut child = creak()
        .args(["sweep", "run", s(&killed), "--threads", "1", "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(300);
    while complete_cases(&killed).len() < 2 {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it was killed"
        );
        assert!(Instant::now() < deadline, "no case completed in 300 s");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let done = complete_cases(&killed);
    assert!(
        done.len() >= 2 && done.len() < n,
        "killed mid-way: {done:?}"
    );

    let o = creak_ok(&["sweep", "run", s(&killed), "--threads", "1"]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    let expect = format!(
        "{n} cases selected: {} complete before, {} run and completed, 0 failed",
        done.len(),
        n - done.len()
    );
    assert!(stdout.contains(&expect), "{stdout}");
    let rerun: Vec<String> = String::from_utf8_lossy(&o.stderr)
        .lines()
        .filter_map(|l| {
            l.strip_prefix("case ")?
                .split(':')
                .next()
                .map(|k| format!("case_{:06}", k.parse::<usize>().unwrap()))
        })
        .collect();
    assert_eq!(rerun.len(), n - done.len());
    assert!(
        rerun.iter().all(|c| !done.contains(c)),
        "complete cases are not rerun: {rerun:?}"
    );
    assert!(
        case_entries(&killed)
            .iter()
            .all(|e| !e.contains(".partial-")),
        "the interrupted case's partial folder is gone: {:?}",
        case_entries(&killed)
    );
    creak_ok(&["sweep", "merge", s(&killed)]);
    assert!(bytes(&killed.join("events.parquet")) == bytes(&whole.join("events.parquet")));
    assert!(bytes(&killed.join("stats.json")) == bytes(&whole.join("stats.json")));
    same_cases_but_wall_time(
        &read_table(&killed.join("cases.parquet")),
        &read_table(&whole.join("cases.parquet")),
    );
}

const INSTRUMENTED: &str = r#"title = "creak element ramp with an accelerometer on the pin"
t_end = 0.4

[temperature]
uniform = "ramp:rate=10"

[run]
dt = 4e-5
substeps = 4

[[sensors]]
name = "acc_pin"
kind = "accelerometer"
link = "pin"
direction = [1.0, 0.0, 0.0]
band = [5.0, 8000.0]
"#;

#[test]
fn sensor_peaks_and_failed_cases() {
    let dir = tempfile::tempdir().unwrap();
    let load = dir.path().join("instrumented.toml");
    std::fs::write(&load, INSTRUMENTED).unwrap();
    let sweep = dir.path().join("sensors");
    plan(ELEMENT, s(&load), 2, 1, &VARY[..1], &sweep);
    creak_ok(&["sweep", "run", s(&sweep), "--quiet", "--lean"]);
    creak_ok(&["sweep", "merge", s(&sweep)]);
    let events = read_table(&sweep.join("events.parquet"));
    let f = events
        .schema()
        .field_with_name("peak_acc_pin")
        .unwrap()
        .clone();
    assert_eq!(f.metadata()["unit"], "m/s^2");
    let peaks = events
        .column_by_name("peak_acc_pin")
        .unwrap()
        .as_any()
        .downcast_ref::<arrow_array::Float64Array>()
        .unwrap()
        .clone();
    assert!(events.num_rows() > 0 && peaks.iter().all(|p| p.is_some_and(|p| p > 0.0)));
    assert!(
        !sweep.join("cases/case_000000/histories.csv").exists(),
        "--lean drops the histories"
    );

    // Time steps whose Nyquist frequency is below the 8 kHz band edge: every case fails
    // in the driver, the exit status counts them, a rerun runs them again.
    let failing = dir.path().join("failing");
    plan(
        ELEMENT,
        s(&load),
        3,
        1,
        &["run.dt=uniform(1e-4,2e-4)"],
        &failing,
    );
    for _ in 0..2 {
        let o = creak()
            .args(["sweep", "run", s(&failing), "--quiet"])
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(103),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(String::from_utf8_lossy(&o.stderr).contains("Nyquist"));
        assert!(String::from_utf8_lossy(&o.stdout)
            .contains("3 cases selected: 0 complete before, 0 run and completed, 3 failed"));
    }
    let out = creak_ok(&["sweep", "merge", s(&failing)]);
    assert!(
        String::from_utf8_lossy(&out.stdout).contains("3 cases: 0 completed, 3 failed, 0 missing")
    );
    let cases = read_table(&failing.join("cases.parquet"));
    let status = cases
        .column_by_name("status")
        .unwrap()
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap()
        .clone();
    assert!(status.iter().all(|s| s == Some("failed")));
    assert_eq!(cases.column_by_name("events").unwrap().null_count(), 3);
}

#[test]
fn bad_run_arguments_and_changed_inputs_exit_2_before_anything_runs() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("element.urdf");
    std::fs::copy(sweep_support::root().join(ELEMENT), &urdf).unwrap();
    let sweep = dir.path().join("sweep");
    plan(s(&urdf), RAMP, 3, 1, &VARY, &sweep);
    for (args, needle) in [
        (vec!["--shard", "2/2"], "--shard"),
        (vec!["--cases", "2..9"], "within 0..3"),
        (vec!["--cases", "3..1"], "--cases"),
        (vec!["--threads", "0"], "--threads"),
    ] {
        let o = creak()
            .args(["sweep", "run", s(&sweep)])
            .args(&args)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(needle),
            "{args:?}"
        );
    }
    // A hand-edited plan with a value the loader refuses.
    let plan_path = sweep.join("plan.toml");
    let text = std::fs::read_to_string(&plan_path).unwrap();
    let edited = text.replacen(
        "\"joints.element.static_force\" = ",
        "\"joints.element.static_force\" = -",
        1,
    );
    std::fs::write(&plan_path, &edited).unwrap();
    let o = creak().args(["sweep", "run", s(&sweep)]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("case 0") && err.contains("static_force"),
        "{err}"
    );
    std::fs::write(&plan_path, &text).unwrap();
    // The base structure edited after planning.
    let t = std::fs::read_to_string(&urdf).unwrap();
    std::fs::write(&urdf, t.replace("density=\"100\"", "density=\"101\"")).unwrap();
    let o = creak().args(["sweep", "run", s(&sweep)]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("changed since the plan was written"), "{err}");
    assert!(!sweep.join("cases").exists(), "nothing ran");
}
