//! The run-directory format (`thermal_creak::rundir`): every file a run writes reads back
//! into its type and writes again with the same fields in the same order and the same
//! numbers (to the JSON parser's rounding: serde_json without its `float_roundtrip`
//! feature reads a decimal to within one unit in the last place, not always to the
//! nearest double); the histories writer's rows read back exactly; malformed files name
//! the file, line and column.

use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::rundir::{
    read_events, sensor_column, write_events, EventRecord, Histories, HistoryRow, HistoryWriter,
    RecordIndex, RunDirError, RunStatus, RunSummary,
};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `creak run urdf/creak_element.urdf` for 0.3 s of a 10 K/s ramp with two sensors (an
/// accelerometer and a strain gauge), so that events, records and sensor columns exist.
fn instrumented_run(dir: &Path, integrator: &str) -> PathBuf {
    let load = dir.join("load.toml");
    std::fs::write(
        &load,
        r#"t_end = 0.3
[temperature]
uniform = "ramp:rate=10"
[run]
dt = 4e-5
[[sensors]]
name = "a_slider"
kind = "accelerometer"
link = "slider"
direction = [1.0, 0.0, 0.0]
[[sensors]]
name = "sg_k1"
kind = "strain_gauge"
link = "k1_bar"
[analyser]
sample_rate = 20000.0
record_points = 512
threshold = 0.5
"#,
    )
    .unwrap();
    let out = dir.join(integrator);
    let o = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(["run", "urdf/creak_element.urdf", "--quiet", "--load"])
        .arg(&load)
        .args(["--integrator", integrator, "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

/// `a` and `b` have the same keys in the same order, the same strings and the same
/// numbers to two units in the last place.
fn same_json(a: &serde_json::Value, b: &serde_json::Value, at: &str) {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let (kx, ky): (Vec<_>, Vec<_>) = (x.keys().collect(), y.keys().collect());
            assert_eq!(kx, ky, "{at}");
            for (k, v) in x {
                same_json(v, &y[k], &format!("{at}.{k}"));
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                same_json(v, w, &format!("{at}[{i}]"));
            }
        }
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= 2.0 * f64::EPSILON * x.abs().max(y.abs()),
                "{at}: {x} vs {y}"
            );
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

#[test]
fn a_run_directory_reads_back_into_its_types_and_writes_again_identically() {
    let dir = tempfile::tempdir().unwrap();
    for integrator in ["fixed", "multirate"] {
        let out = instrumented_run(dir.path(), integrator);
        let again = dir.path().join(format!("{integrator}_again"));
        std::fs::create_dir_all(&again).unwrap();

        let events = read_events(&out.join("events.json")).unwrap();
        assert!(events.len() >= 2, "{integrator}: {} events", events.len());
        assert!(events.iter().all(|e| e.joint == "element"));
        write_events(&again.join("events.json"), &events).unwrap();

        let summary = RunSummary::read(&out.join("summary.json")).unwrap();
        assert_eq!(summary.status, RunStatus::Completed);
        assert_eq!(summary.integrator.name(), integrator);
        assert_eq!(summary.events, events.len());
        summary.write(&again.join("summary.json")).unwrap();

        let index = RecordIndex::read(&out.join("records/index.json")).unwrap();
        assert!(!index.records.is_empty(), "{integrator}: no records");
        assert_eq!(index.channels.len(), 2);
        index.write(&again.join("index.json")).unwrap();

        for (a, b) in [
            ("events.json", "events.json"),
            ("summary.json", "summary.json"),
            ("records/index.json", "index.json"),
        ] {
            let json = |p: PathBuf| -> serde_json::Value {
                serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
            };
            same_json(
                &json(out.join(a)),
                &json(again.join(b)),
                &format!("{integrator}: {a}"),
            );
        }

        // The histories carry each sensor's column and every row reads as numbers.
        let h = Histories::read_dir(&out).unwrap();
        for c in [
            sensor_column("a_slider", "m_s2"),
            sensor_column("sg_k1", "strain"),
        ] {
            assert!(h.index(&c).is_some(), "{integrator}: no {c}");
        }
        let declared: Vec<String> = h.declared_sensors().into_iter().map(|s| s.node).collect();
        assert_eq!(declared, ["a_slider", "sg_k1"]);
        assert!(h.len() > 100, "{integrator}: {} rows", h.len());
        // The last row is at most one history sample (10 steps) before the end.
        let gap = summary.simulated_seconds - h.time()[h.len() - 1];
        assert!(
            gap > -1e-9 && gap <= 10.0 * summary.dt + 1e-9,
            "{integrator}: {gap}"
        );
    }
}

#[test]
fn history_rows_read_back_exactly() {
    let s = thermal_creak::urdf::load_file(root().join("urdf/creak_element.urdf")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let sensors = [sensor_column("tc", "K")];
    let mut w = HistoryWriter::create(dir.path(), &s, &["pin".to_string()], &sensors).unwrap();
    let nm = s.members().len();
    let rows: Vec<(f64, f64, f64)> = (0..50)
        .map(|k| {
            let t = k as f64 * 1e-3 / 3.0;
            (t, 293.15 + 0.1 * t.sin(), -1e-7 * (7.0 * t).cos())
        })
        .collect();
    for &(t, temp, slip) in &rows {
        w.write(&HistoryRow {
            t,
            member_temps: &vec![temp; nm],
            cable_temps: &[],
            joints: &[(slip, 1.0 / 3.0 + t)],
            accelerations: &[[t, -t, f64::NAN]],
            sensors: &[temp],
            kinetic: 1e-300,
            stored: 0.1 + 0.2,
        })
        .unwrap();
    }
    w.flush().unwrap();
    let h = Histories::read_dir(dir.path()).unwrap();
    assert_eq!(h.len(), rows.len());
    let groups: Vec<String> = h.temperature_columns().into_iter().map(|g| g.0).collect();
    assert_eq!(groups, s.groups());
    let nodes = h.node_sensors();
    assert_eq!(nodes.len(), 1);
    assert_eq!(nodes[0].node, "pin");
    for (k, &(t, temp, slip)) in rows.iter().enumerate() {
        assert_eq!(h.time()[k], t);
        assert_eq!(h.get("slip_element_m").unwrap()[k], slip);
        assert_eq!(h.get("force_element_N").unwrap()[k], 1.0 / 3.0 + t);
        assert_eq!(h.get("acc_pin_y_m_s2").unwrap()[k], -t);
        assert!(h.get("acc_pin_z_m_s2").unwrap()[k].is_nan());
        assert_eq!(h.get("sensor_tc_K").unwrap()[k], temp);
        assert_eq!(h.get("kinetic_J").unwrap()[k], 1e-300);
        assert_eq!(h.get("stored_J").unwrap()[k], 0.1 + 0.2);
        for (g, c) in h.temperature_columns() {
            assert_eq!(h.columns[c][k], temp, "{g}");
        }
    }
}

#[test]
fn malformed_files_name_the_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let events = dir.path().join("events.json");
    // A record without `step`: a typed error, not a silently defaulted value.
    std::fs::write(&events, "[\n  {\"joint\": \"element\", \"t\": 1.0}\n]\n").unwrap();
    match read_events(&events) {
        Err(RunDirError::Json {
            path,
            line,
            message,
            ..
        }) => {
            assert_eq!(path, events);
            assert_eq!(line, 2);
            assert!(message.contains("step"), "{message}");
        }
        other => panic!("expected a JSON error, got {other:?}"),
    }
    let summary = dir.path().join("summary.json");
    std::fs::write(
        &summary,
        "{\"structure\": \"x\",\n \"status\": \"exploded\"}",
    )
    .unwrap();
    let e = RunSummary::read(&summary).unwrap_err();
    assert!(
        matches!(&e, RunDirError::Json { line: 2, .. }) && e.to_string().contains("exploded"),
        "{e}"
    );
    assert!(matches!(
        RunSummary::read_dir(&dir.path().join("none")),
        Ok(None)
    ));

    let csv = dir.path().join("histories.csv");
    std::fs::write(&csv, "t_s,slip_j_m\n0,1e-6\n1e-3,1e-6\n2e-3,x\n").unwrap();
    match Histories::read(&csv) {
        Err(RunDirError::Malformed { line, column, .. }) => {
            assert_eq!((line, column.as_str()), (4, "slip_j_m"));
        }
        other => panic!("expected a malformed value, got {other:?}"),
    }
    std::fs::write(&csv, "time,slip_j_m\n0,1\n").unwrap();
    assert!(matches!(
        Histories::read(&csv),
        Err(RunDirError::MissingColumn { column, .. }) if column == "t_s"
    ));
    let ok = EventRecord {
        joint: "j".into(),
        t: 1.0,
        stick_time: None,
        duration: None,
        step: 1e-6,
        direction: 1.0,
        force_before: 10.0,
        force_after: 8.0,
        energy_released: 1e-6,
        friction_work: 1e-6,
        mean_temperature_k: 300.0,
        kind: None,
    };
    write_events(&events, std::slice::from_ref(&ok)).unwrap();
    let text = std::fs::read_to_string(&events).unwrap();
    assert!(text.contains("\"stick_time_s\": null"), "{text}");
    assert_eq!(read_events(&events).unwrap(), [ok]);
}
