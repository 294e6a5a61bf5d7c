//! Every CSV file a run (and its catalogue) writes starts with its header line, so a
//! plain CSV reader (`pandas.read_csv`, the `csv` crate) reads it; the slip events have
//! one set of key names in `events.json`, `catalog.json`, `events.csv` and
//! `records/index.json`, each listed in `docs/run-directory.md`.

use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::rundir::{read_events, RecordIndex};

fn creak() -> Command {
    Command::new(env!("CARGO_BIN_EXE_creak"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The creak element's ramp for 0.3 s (one slip) with an accelerometer and a
/// thermocouple, so the run writes records; then `creak report` (catalogue, events.csv).
fn run_with_records(dir: &Path) -> PathBuf {
    let load = dir.join("load.toml");
    std::fs::write(
        &load,
        r#"t_end = 0.3
[temperature]
uniform = "ramp:rate=10"
[run]
dt = 4e-5
substeps = 4
[[sensors]]
name = "a_slider"
kind = "accelerometer"
link = "slider"
direction = [1.0, 0.0, 0.0]
[[sensors]]
name = "tc_pin"
kind = "thermocouple"
link = "k1_bar"
[analyser]
sample_rate = 25000.0
record_points = 256
"#,
    )
    .unwrap();
    let out = dir.join("run");
    let o = creak()
        .current_dir(root())
        .args(["run", "urdf/creak_element.urdf", "--load"])
        .arg(&load)
        .args(["--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = creak()
        .current_dir(root())
        .arg("report")
        .arg(&out)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    out
}

fn csv_files(dir: &Path, found: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            csv_files(&p, found);
        } else if p.extension().is_some_and(|x| x == "csv") {
            found.push(p);
        }
    }
}

/// The header of a CSV file read as a plain CSV reader does: its first line, every field
/// a name (not a number), every row as long as it.
fn plain_header(path: &Path) -> Vec<String> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_path(path)
        .unwrap();
    let header: Vec<String> = rdr.headers().unwrap().iter().map(str::to_string).collect();
    assert!(!header.is_empty(), "{}: no header", path.display());
    for h in &header {
        assert!(
            !h.starts_with('#') && !h.is_empty() && h.parse::<f64>().is_err(),
            "{}: header field `{h}` is not a column name",
            path.display()
        );
    }
    let mut rows = 0;
    for r in rdr.records() {
        let r = r.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(
            r.len(),
            header.len(),
            "{}: row {}",
            path.display(),
            rows + 2
        );
        rows += 1;
    }
    assert!(rows > 0, "{}: no rows", path.display());
    header
}

#[test]
fn every_csv_starts_with_its_header_and_event_keys_agree() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_with_records(dir.path());
    let mut files = Vec::new();
    csv_files(&out, &mut files);
    files.sort();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.strip_prefix(&out).unwrap().display().to_string())
        .collect();
    for want in ["histories.csv", "events.csv", "records/record_0001.csv"] {
        assert!(names.iter().any(|n| n == want), "no {want} in {names:?}");
    }
    let mut headers = std::collections::BTreeMap::new();
    for (p, n) in files.iter().zip(&names) {
        headers.insert(n.clone(), plain_header(p));
    }

    // The records: the header names the index's channel columns; the trigger time and
    // sample rate come from the index and match the time column.
    let index = RecordIndex::read(&out.join("records/index.json")).unwrap();
    let mut want = vec!["t_s".to_string()];
    want.extend(index.channels.iter().map(|c| c.column.clone()));
    assert_eq!(headers["records/record_0001.csv"], want);
    let rec = index.read_record(&out.join("records"), 0).unwrap();
    let entry = &index.records[0];
    assert_eq!(rec.trigger_time, entry.trigger_time_s);
    assert_eq!(rec.sample_rate, index.sample_rate_hz);
    assert_eq!(rec.start_time, entry.start_time_s);
    assert_eq!(rec.channels[rec.trigger_channel], entry.trigger_channel);
    // A record file of an earlier version (a `#` metadata line first) still reads.
    let file = out.join("records").join(&entry.file);
    let text = std::fs::read_to_string(&file).unwrap();
    std::fs::write(
        &file,
        format!("# trigger_time_s=0 sample_rate_hz=1\n{text}"),
    )
    .unwrap();
    assert_eq!(index.read_record(&out.join("records"), 0).unwrap(), rec);
    std::fs::write(&file, text).unwrap();

    // One set of event key names: events.json's keys are the first columns of events.csv
    // (after `index`), in order; catalog.json's events carry them too.
    let events: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(out.join("events.json")).unwrap()).unwrap();
    assert!(!events.is_empty());
    let keys: Vec<String> = events[0].as_object().unwrap().keys().cloned().collect();
    let csv = &headers["events.csv"];
    assert_eq!(csv[0], "index");
    assert_eq!(&csv[1..=keys.len()], &keys[..], "events.csv vs events.json");
    let catalog: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("catalog.json")).unwrap()).unwrap();
    let cat_event = catalog["events"][0].as_object().unwrap();
    for k in &keys {
        assert!(cat_event.contains_key(k), "catalog.json events lack `{k}`");
    }
    let index_json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("records/index.json")).unwrap())
            .unwrap();
    let nearest = &index_json["records"][0]["nearest_event"];
    assert_eq!(
        nearest["t_s"],
        events[nearest["index"].as_u64().unwrap() as usize]["t_s"]
    );
    // Each key has its unit suffix, and the docs list it.
    let docs = std::fs::read_to_string(root().join("docs/run-directory.md")).unwrap();
    for k in &keys {
        assert!(
            ["joint", "direction"].contains(&k.as_str())
                || ["_s", "_m", "_n", "_j", "_k"]
                    .iter()
                    .any(|u| k.ends_with(u)),
            "`{k}` has no unit suffix"
        );
        assert!(
            docs.contains(&format!("| `{k}` |")),
            "docs/run-directory.md lacks `{k}`"
        );
    }
}

#[test]
fn event_records_of_older_versions_still_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("events.json");
    std::fs::write(
        &path,
        r#"[{"joint": "element", "t": 0.2, "stick_time": 0.201, "duration": 0.001,
            "step": 8e-6, "direction": 1.0, "force_before": 10.0, "force_after": 6.0,
            "energy_released": 1e-5, "friction_work": 9e-6, "mean_temperature_k": 295.0}]"#,
    )
    .unwrap();
    let e = read_events(&path).unwrap();
    assert_eq!(e.len(), 1);
    assert_eq!((e[0].t, e[0].step, e[0].force_after), (0.2, 8e-6, 6.0));
    assert_eq!(e[0].stick_time, Some(0.201));
    assert_eq!(e[0].friction_work, 9e-6);
}
