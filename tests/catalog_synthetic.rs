//! The event catalogue on synthetic run directories whose answers are known: a decaying
//! 3 kHz sine arriving at two sensors 0.5 ms apart, linear temperature ramps, and broken
//! inputs (no events, missing and malformed columns, unknown joints).

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use thermal_creak::catalog::{plots, Catalog, CatalogError, CatalogOptions};
use thermal_creak::rundir::{write_events, EventRecord, RunDirError, RunStatus, RunSummary};
use thermal_creak::scene::EnergyLedger;
use thermal_creak::structure::Structure;

const FS: f64 = 51_200.0;
const F0: f64 = 3000.0;
const TAU: f64 = 5e-3;
const DELAY: f64 = 0.5e-3;
const T1: f64 = 0.05;
const T2: f64 = 0.09;
const ROWS: usize = 5120; // 0.1 s

fn structure() -> Structure {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    thermal_creak::urdf::load_file(root.join("urdf/creak_element.urdf")).unwrap()
}

/// A decaying sine starting at `t0` with amplitude `a`.
fn burst(t: f64, t0: f64, a: f64) -> f64 {
    if t < t0 {
        0.0
    } else {
        let s = t - t0;
        a * (-s / TAU).exp() * (2.0 * PI * F0 * s).sin()
    }
}

fn event(t: f64, direction: f64, energy: f64) -> EventRecord {
    EventRecord {
        joint: "element".into(),
        t,
        stick_time: Some(t + 0.001),
        duration: Some(0.001),
        step: direction * 8e-6,
        direction,
        force_before: 10.0,
        force_after: 6.0,
        energy_released: energy,
        friction_work: 1e-5,
        mean_temperature_k: 295.0,
        kind: None,
    }
}

/// Columns: `late` (delayed by 0.5 ms, along y) before `early` (along x) so that the
/// arrival order is not the file order. Events at T1 (+1) and T2 (-1, more energy).
fn write_run(dir: &Path, drop_column: Option<&str>) {
    let mut names = vec![
        "t_s",
        "T_pin_path_K",
        "T_slider_path_K",
        "slip_element_m",
        "force_element_N",
        "acc_late_x_m_s2",
        "acc_late_y_m_s2",
        "acc_late_z_m_s2",
        "acc_early_x_m_s2",
        "acc_early_y_m_s2",
        "acc_early_z_m_s2",
        "kinetic_J",
        "stored_J",
    ];
    let keep: Vec<bool> = names.iter().map(|n| Some(*n) != drop_column).collect();
    let mut csv = String::new();
    names.retain(|n| Some(*n) != drop_column);
    csv.push_str(&names.join(","));
    csv.push('\n');
    for k in 0..ROWS {
        let t = k as f64 / FS;
        let both = |t0: f64, a: f64| burst(t, t0, a) + burst(t, t0 + T2 - T1, a);
        let row = [
            t,
            290.0 + 100.0 * t,
            300.0 + 100.0 * t,
            1e-6 * t,
            100.0 * t,
            0.0,
            both(T1 + DELAY, 2.0),
            0.0,
            both(T1, 5.0),
            0.0,
            0.0,
            0.0,
            0.0,
        ];
        let fields: Vec<String> = row
            .iter()
            .zip(&keep)
            .filter(|(_, k)| **k)
            .map(|(v, _)| format!("{v}"))
            .collect();
        let _ = writeln!(csv, "{}", fields.join(","));
    }
    std::fs::write(dir.join("histories.csv"), csv).unwrap();
    write_events(
        &dir.join("events.json"),
        &[event(T1, 1.0, 1e-4), event(T2, -1.0, 3e-4)],
    )
    .unwrap();
    RunSummary {
        structure: "creak_element".into(),
        load: "synthetic.toml".into(),
        structure_file: None,
        load_file: None,
        integrator: thermal_creak::rundir::Integrator::Fixed,
        status: RunStatus::Completed,
        simulated_seconds: 0.1,
        wall_seconds: 0.0,
        steps: 10_000,
        events: 2,
        dt: 1e-5,
        substeps: 4,
        energy: EnergyLedger::default(),
        energy_residual_relative: 0.0,
        message: None,
    }
    .write(&dir.join("summary.json"))
    .unwrap();
}

#[test]
fn dominant_frequency_arrival_order_and_run_figures_are_computed() {
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), None);
    let cat = Catalog::build(dir.path(), &structure(), &CatalogOptions::default()).unwrap();
    assert_eq!(cat.events.len(), 2);
    assert_eq!(cat.sensors, ["late", "early"]);
    assert_eq!(cat.load.as_deref(), Some("synthetic.toml"));
    assert_eq!(cat.dt, Some(1e-5));
    assert_eq!(cat.substeps, Some(4));
    assert!((cat.sample_rate_hz.unwrap() - FS).abs() < 1e-6 * FS);

    for e in &cat.events {
        assert_eq!(e.arrival_order, ["early", "late"], "event {}", e.index);
        let early = &e.sensors[1];
        let late = &e.sensors[0];
        assert_eq!(
            (early.node.as_str(), early.arrival_rank),
            ("early", Some(1))
        );
        assert_eq!((late.node.as_str(), late.arrival_rank), ("late", Some(2)));
        // Arrival delay within one sample of the known 0.5 ms.
        let dt = late.arrival_time.unwrap() - early.arrival_time.unwrap();
        assert!((dt - DELAY).abs() < 1.0 / FS, "delay {dt}");
        // Early sensor: 10 % of the peak is reached within the first ~6 us of the sine.
        let lag = early.arrival_time.unwrap() - e.event.t;
        assert!((0.0..2.0 / FS).contains(&lag), "arrival lag {lag}");
        // Peak of a*exp(-s/tau)*sin: at the first crest, a*exp(-1/(4 f tau)) = 0.983 a.
        let crest = (-1.0 / (4.0 * F0 * TAU)).exp();
        assert!(
            (early.peak - 5.0 * crest).abs() < 0.01 * 5.0,
            "{}",
            early.peak
        );
        assert!(
            (late.peak - 2.0 * crest).abs() < 0.01 * 2.0,
            "{}",
            late.peak
        );
        assert_eq!(early.component_peaks[1], Some(0.0));
        assert!((early.component_peaks[0].unwrap() - early.peak).abs() < 1e-12);
        for s in [early, late] {
            let f = s.dominant_frequencies[0].frequency;
            assert!((f - F0).abs() < 10.0, "{}: dominant {f} Hz", s.node);
        }
        // Temperatures of both groups at breakaway.
        let t = e.event.t;
        assert!((e.temperatures_k["pin_path"] - (290.0 + 100.0 * t)).abs() < 1e-9);
        assert!((e.temperatures_k["slider_path"] - (300.0 + 100.0 * t)).abs() < 1e-9);
    }
    // The first window is cut at the second event.
    assert_eq!(cat.events[0].window, [T1 - 2e-3, T2]);
    assert!((cat.events[1].window[1] - (T2 + 0.05)).abs() < 1e-12);

    let run = &cat.run;
    let t_last = (ROWS - 1) as f64 / FS;
    assert_eq!(run.per_joint.len(), 1);
    let j = &run.per_joint[0];
    assert_eq!((j.positive, j.negative, j.total), (1, 1, 2));
    assert_eq!(j.static_force, 10.0);
    assert!((j.energy_released - 4e-4).abs() < 1e-15);
    // Both slips while the mean temperature rises at 100 K/s; the first is 100 T1 kelvin
    // above the start.
    assert_eq!((j.heating, j.cooling), (2, 0));
    assert!((j.critical_delta_t_k.unwrap() - 100.0 * T1).abs() < 1e-9);
    assert_eq!(run.largest_event, Some(1));
    assert!((run.duration_s - t_last).abs() < 1e-12);
    let variation = 100.0 * t_last;
    assert!((run.mean_temperature_variation_k.unwrap() - variation).abs() < 1e-9);
    assert!((run.events_per_kelvin.unwrap() - 2.0 / variation).abs() < 1e-9);
    assert!((run.events_per_hour.unwrap() - 2.0 / t_last * 3600.0).abs() < 1e-6);
    assert!((run.temperature_rate_k_per_h.unwrap() - 100.0 * 3600.0).abs() < 1e-6);
    let [lo, hi] = run.event_temperature_range_k.unwrap();
    assert!((lo - (295.0 + 100.0 * T1)).abs() < 1e-9 && (hi - (295.0 + 100.0 * T2)).abs() < 1e-9);

    // Files: catalog.json round-trips the numbers, events.csv has units and a row per event.
    cat.write(dir.path()).unwrap();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("catalog.json")).unwrap())
            .unwrap();
    assert_eq!(json["events"][1]["arrival_order"][0], "early");
    assert_eq!(json["run"]["per_joint"][0]["negative"], 1);
    let csv = std::fs::read_to_string(dir.path().join("events.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3);
    let header: Vec<&str> = lines[0].split(',').collect();
    for col in [
        "t_s",
        "energy_released_j",
        "T_pin_path_K",
        "peak_early_m_s2",
        "arrival_late_s",
        "f1_early_Hz",
    ] {
        assert!(header.contains(&col), "{col} not in {header:?}");
    }
    let row: Vec<&str> = lines[2].split(',').collect();
    let rank = header
        .iter()
        .position(|h| *h == "arrival_rank_late")
        .unwrap();
    assert_eq!(row[rank], "2");
    let f1 = header.iter().position(|h| *h == "f1_early_Hz").unwrap();
    assert!((row[f1].parse::<f64>().unwrap() - F0).abs() < 10.0);
    assert_eq!(*row.last().unwrap(), "early late");
}

#[test]
fn plots_are_written_for_every_figure() {
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), None);
    let s = structure();
    let cat = Catalog::build(dir.path(), &s, &CatalogOptions::default()).unwrap();
    let files = plots::write_plots(dir.path(), &s, &cat).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in [
        "temperatures.png",
        "forces.png",
        "slip.png",
        "event_1_response.png",
        "event_1_bandpass.png",
        "event_2_response.png",
        "event_2_bandpass.png",
        "spectrogram_late.png",
        "spectrogram_early.png",
        "events_vs_temperature.png",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 5000,
            "{}",
            f.display()
        );
    }
}

#[test]
fn a_run_without_events_is_catalogued_and_plotted() {
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), None);
    std::fs::write(dir.path().join("events.json"), "[]").unwrap();
    let s = structure();
    let cat = Catalog::build(dir.path(), &s, &CatalogOptions::default()).unwrap();
    assert!(cat.events.is_empty());
    assert_eq!(cat.run.per_joint[0].total, 0);
    assert_eq!(cat.run.events_per_kelvin, Some(0.0));
    assert_eq!(cat.run.largest_event, None);
    assert_eq!(cat.run.event_temperature_range_k, None);
    assert!(cat.chosen_events().is_empty());
    cat.write(dir.path()).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("events.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1);
    let files = plots::write_plots(dir.path(), &s, &cat).unwrap();
    assert!(files
        .iter()
        .all(|f| !f.to_string_lossy().contains("event_")));
    assert!(files.iter().any(|f| f.ends_with("plots/forces.png")));
}

#[test]
fn missing_and_malformed_inputs_are_typed_errors_naming_file_and_column() {
    let s = structure();
    let opts = CatalogOptions::default();

    // A joint's force column is missing: the catalogue builds, the force plot cannot.
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), Some("force_element_N"));
    let cat = Catalog::build(dir.path(), &s, &opts).unwrap();
    match plots::write_plots(dir.path(), &s, &cat) {
        Err(CatalogError::RunDir(RunDirError::MissingColumn { path, column })) => {
            assert!(path.ends_with("histories.csv"));
            assert_eq!(column, "force_element_N");
        }
        other => panic!("expected a missing column, got {other:?}"),
    }

    // No time column.
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), Some("t_s"));
    let e = Catalog::build(dir.path(), &s, &opts).unwrap_err();
    assert!(
        matches!(&e, CatalogError::RunDir(RunDirError::MissingColumn { column, .. }) if column == "t_s"),
        "{e}"
    );
    assert!(e.to_string().contains("histories.csv"), "{e}");

    // A bad number on line 4.
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), None);
    let p = dir.path().join("histories.csv");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    lines[3] = lines[3].replacen(",290", ",29o", 1);
    std::fs::write(&p, lines.join("\n")).unwrap();
    let e = Catalog::build(dir.path(), &s, &opts).unwrap_err();
    match &e {
        CatalogError::RunDir(RunDirError::Malformed { line, column, .. }) => {
            assert_eq!((*line, column.as_str()), (4, "T_pin_path_K"));
        }
        other => panic!("expected malformed, got {other:?}"),
    }

    // An event at a joint the structure does not have.
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), None);
    let nope = EventRecord {
        joint: "nope".into(),
        ..event(T1, 1.0, 1e-4)
    };
    write_events(&dir.path().join("events.json"), &[nope]).unwrap();
    let e = Catalog::build(dir.path(), &s, &opts)
        .unwrap_err()
        .to_string();
    assert!(e.contains("events.json") && e.contains("`nope`"), "{e}");

    // Invalid JSON names the position; no events file names the file.
    std::fs::write(
        dir.path().join("events.json"),
        "[{\"joint\": \"element\",\n \"t\": }]",
    )
    .unwrap();
    let e = Catalog::build(dir.path(), &s, &opts).unwrap_err();
    // The JSON reader's line and column.
    assert!(
        matches!(&e, CatalogError::RunDir(RunDirError::Json { line: 2, column, .. }) if *column > 0),
        "{e}"
    );
    std::fs::remove_file(dir.path().join("events.json")).unwrap();
    let e = Catalog::build(dir.path(), &s, &opts)
        .unwrap_err()
        .to_string();
    assert!(e.contains("events.json"), "{e}");

    // Options out of range.
    let bad = CatalogOptions {
        arrival_fraction: 1.5,
        ..CatalogOptions::default()
    };
    let e = Catalog::build(dir.path(), &s, &bad).unwrap_err();
    assert!(matches!(
        e,
        CatalogError::OutOfRange {
            option: "arrival_fraction",
            ..
        }
    ));
}
