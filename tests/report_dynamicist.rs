//! The run report as a structural dynamicist reads it, on a small synthetic run
//! directory of the many-joint structure `urdf/mode_all_joints.urdf` (32 friction
//! joints): 8 slips at 3 joints with known energies, while heating then cooling, an
//! accelerometer, a strain gauge and a thermocouple, two triggered records, a gap in
//! the history rows (as the multi-rate driver leaves). Each check is one of the report's
//! stumbles a user met: units per sensor kind, the top-N events plotted, the triggered
//! records shown, one table row per event, figures that are not blank, the per-joint
//! table and the slip map of a many-joint run.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

mod report_support;

use report_support::figures;
use thermal_creak::catalog::plots::{self, PlotOptions};
use thermal_creak::catalog::{Catalog, CatalogOptions};
use thermal_creak::instruments::Record;
use thermal_creak::report::{write_report_with, ReportOptions};
use thermal_creak::rundir::{
    write_events, ChannelEntry, EventRecord, NearestEvent, RecordEntry, RecordIndex, RunStatus,
    RunSummary,
};
use thermal_creak::scene::EnergyLedger;
use thermal_creak::structure::Structure;

const FS: f64 = 10_240.0;
const ROWS: usize = 5120; // 0.5 s
/// Rows left out (no history between 0.40 s and 0.46 s).
const GAP: (f64, f64) = (0.40, 0.46);
const TIMES: [f64; 8] = [0.03, 0.07, 0.11, 0.16, 0.21, 0.29, 0.34, 0.38];
const ENERGY: [f64; 8] = [2e-4, 7e-4, 1e-4, 5e-4, 3e-4, 8e-4, 4e-4, 6e-4];

fn structure() -> Structure {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    thermal_creak::urdf::load_file(root.join("urdf/mode_all_joints.urdf")).unwrap()
}

/// The three joints that slip (of the structure's 32).
fn slipping(s: &Structure) -> [String; 3] {
    let j = s.friction_joints();
    [1, 5, 10].map(|k| j[k].name.clone())
}

/// The response to every slip so far: a decaying 400 Hz sine per event.
fn burst(t: f64, a: f64) -> f64 {
    TIMES
        .iter()
        .filter(|&&t0| t >= t0)
        .map(|&t0| a * (-(t - t0) / 4e-3).exp() * (2.0 * PI * 400.0 * (t - t0)).sin())
        .sum()
}

/// Heating to 0.25 s, then cooling (K).
fn temperature(t: f64) -> f64 {
    300.0 + 40.0 * (0.25 - (t - 0.25).abs())
}

fn write_histories(dir: &Path, joints: &[String; 3]) {
    let mut csv = String::from("t_s,T_longerons_K");
    for j in joints {
        let _ = write!(csv, ",slip_{j}_m,force_{j}_N");
    }
    csv.push_str(",sensor_acc1_m_s2,sensor_sg1_strain,sensor_tc1_K,kinetic_J,stored_J\n");
    for k in 0..ROWS {
        let t = k as f64 / FS;
        if t > GAP.0 && t < GAP.1 {
            continue;
        }
        let _ = write!(csv, "{t},{}", temperature(t));
        for i in 0..joints.len() {
            let n = TIMES
                .iter()
                .enumerate()
                .filter(|(e, &t0)| t >= t0 && e % 3 == i)
                .count() as f64;
            let _ = write!(csv, ",{},{}", n * 5e-6, 150.0 - 20.0 * n + 100.0 * t);
        }
        let _ = writeln!(
            csv,
            ",{},{},{},0,0",
            burst(t, 4.0),
            burst(t, 2e-6),
            temperature(t) + 0.5
        );
    }
    std::fs::write(dir.join("histories.csv"), csv).unwrap();
}

fn events(joints: &[String; 3]) -> Vec<EventRecord> {
    TIMES
        .iter()
        .zip(ENERGY)
        .enumerate()
        .map(|(k, (&t, energy))| EventRecord {
            joint: joints[k % 3].clone(),
            t,
            stick_time: Some(t + 1e-3),
            duration: Some(1e-3),
            step: if k % 2 == 0 { 5e-6 } else { -5e-6 },
            direction: if k % 2 == 0 { 1.0 } else { -1.0 },
            force_before: 150.0,
            force_after: 130.0,
            energy_released: energy,
            friction_work: energy,
            mean_temperature_k: temperature(t),
            kind: None,
        })
        .collect()
}

/// Two records, nearest to events 6 and 2 (0-based 5 and 1: the two most energetic).
fn write_records(dir: &Path, events: &[EventRecord]) {
    let rdir = dir.join("records");
    std::fs::create_dir_all(&rdir).unwrap();
    let rate = 51_200.0;
    let mut entries = Vec::new();
    for (n, k) in [5usize, 1].into_iter().enumerate() {
        let t0 = events[k].t;
        let data: Vec<Vec<f64>> = (0..2)
            .map(|c| {
                (0..1024)
                    .map(|i| {
                        let s = i as f64 / rate - 2e-3;
                        if s < 0.0 {
                            0.0
                        } else {
                            (c + 1) as f64 * (-s / 4e-3).exp() * (2.0 * PI * 400.0 * s).sin()
                        }
                    })
                    .collect()
            })
            .collect();
        let record = Record {
            trigger_time: t0,
            start_time: t0 - 2e-3,
            sample_rate: rate,
            channels: vec!["acc_a".into(), "acc_b".into()],
            units: vec!["m_s2".into(), "m_s2".into()],
            trigger_channel: 0,
            data,
        };
        let file = format!("record_{:04}.csv", n + 1);
        record.write_csv(&rdir.join(&file)).unwrap();
        entries.push(RecordEntry {
            file,
            trigger_time_s: t0,
            trigger_channel: "acc_a".into(),
            start_time_s: t0 - 2e-3,
            end_time_s: t0 - 2e-3 + 1023.0 / rate,
            samples: 1024,
            complete: true,
            quasi_static_s: Vec::new(),
            nearest_event: Some(NearestEvent {
                index: k,
                joint: events[k].joint.clone(),
                t: t0,
                lag_s: 0.0,
            }),
        });
    }
    let channel = |name: &str| ChannelEntry {
        name: name.into(),
        kind: "accelerometer".into(),
        link: "n1".into(),
        unit: "m/s²".into(),
        column: format!("{name}_m_s2"),
        direction: Some([1.0, 0.0, 0.0]),
        at: None,
        band_hz: None,
        filter_order: None,
        noise_rms: 0.0,
    };
    RecordIndex {
        sample_rate_hz: rate,
        record_points: 1024,
        pre_trigger: 0.1,
        pre_trigger_points: 102,
        threshold: 0.5,
        trigger_source: "any accelerometer".into(),
        max_records: 10,
        step_rate_hz: 1e5,
        interpolated: false,
        end_time_s: 0.5,
        channels: vec![channel("acc_a"), channel("acc_b")],
        quasi_static_s: Vec::new(),
        skipped_s: Vec::new(),
        records: entries,
    }
    .write(&rdir.join("index.json"))
    .unwrap();
}

fn write_run(dir: &Path, s: &Structure) {
    let joints = slipping(s);
    write_histories(dir, &joints);
    let ev = events(&joints);
    write_events(&dir.join("events.json"), &ev).unwrap();
    write_records(dir, &ev);
    RunSummary {
        structure: s.name().into(),
        load: "synthetic.toml".into(),
        structure_file: None,
        load_file: None,
        integrator: thermal_creak::rundir::Integrator::Multirate,
        status: RunStatus::Completed,
        simulated_seconds: 0.5,
        wall_seconds: 0.1,
        steps: 40_000,
        events: ev.len(),
        dt: 1e-5,
        substeps: 4,
        energy: EnergyLedger::default(),
        energy_residual_relative: 0.0,
        message: None,
    }
    .write(&dir.join("summary.json"))
    .unwrap();
}

/// Catalogue, plots (top `top`) and report of the synthetic run; the report's HTML.
fn report(dir: &Path, top: usize) -> String {
    let s = structure();
    write_run(dir, &s);
    let cat = Catalog::build(dir, &s, &CatalogOptions::default()).unwrap();
    cat.write(dir).unwrap();
    plots::write_plots_with(dir, &s, &cat, &PlotOptions::default().top(top)).unwrap();
    let out = write_report_with(dir, &ReportOptions::new("synthetic").top(top)).unwrap();
    std::fs::read_to_string(out).unwrap()
}

/// The `<table id="...">` of `html`.
fn table<'a>(html: &'a str, id: &str) -> &'a str {
    let start = html
        .find(&format!("<table id=\"{id}\""))
        .unwrap_or_else(|| panic!("no table {id}"));
    let rest = &html[start..];
    &rest[..rest.find("</table>").unwrap()]
}

/// The `<td>` texts of each `<tr>` of `table` (header rows have none).
fn cells(table: &str) -> Vec<Vec<String>> {
    table
        .split("<tr")
        .skip(1)
        .map(|r| {
            r.split("<td")
                .skip(1)
                .map(|c| {
                    let c = &c[c.find('>').unwrap() + 1..];
                    c[..c.find("</td>").unwrap()].to_string()
                })
                .collect::<Vec<String>>()
        })
        .filter(|r| !r.is_empty())
        .collect()
}

#[test]
fn sensor_rows_carry_their_own_kind_and_unit() {
    let dir = tempfile::tempdir().unwrap();
    let html = report(dir.path(), 3);
    let rows = cells(table(&html, "sensor-responses"));
    // One row per event and sensor kind: acceleration, strain, temperature.
    assert_eq!(rows.len(), 3 * TIMES.len());
    let mut kinds = [0; 3];
    for r in &rows {
        let (kind, peak) = (&r[3], &r[4]);
        if kind.starts_with("acceleration") {
            assert!(kind.contains("m/s²") && peak.ends_with(" m/s²"), "{r:?}");
            kinds[0] += 1;
        } else if kind.starts_with("strain") {
            assert!(
                peak.ends_with(" strain") && !r.join(" ").contains("m/s²"),
                "{r:?}"
            );
            kinds[1] += 1;
        } else if kind.starts_with("temperature") {
            assert!(
                peak.ends_with(" K") && !r.join(" ").contains("m/s²"),
                "{r:?}"
            );
            kinds[2] += 1;
        } else {
            panic!("unknown kind {r:?}");
        }
        // Four significant digits at most in the peak.
        let digits: String = peak
            .split(' ')
            .next()
            .unwrap()
            .split('e')
            .next()
            .unwrap()
            .chars()
            .filter(char::is_ascii_digit)
            .collect();
        assert!(digits.trim_start_matches('0').len() <= 4, "{peak}");
    }
    assert_eq!(kinds, [TIMES.len(); 3]);
    // No header promises one unit for every kind.
    assert!(!html.contains("peak (m/s²)"));
}

#[test]
fn the_top_n_events_are_plotted_and_the_table_has_one_row_per_event() {
    for top in [3usize, 5] {
        let dir = tempfile::tempdir().unwrap();
        let html = report(dir.path(), top);
        // One row per event (plus the header), each with its own anchor.
        assert_eq!(
            table(&html, "events").matches("<tr").count(),
            TIMES.len() + 1
        );
        assert_eq!(html.matches("<tr id=\"event-row-").count(), TIMES.len());
        // The top N by energy get sections, largest first, and links from the table.
        let mut by_energy: Vec<usize> = (0..ENERGY.len()).collect();
        by_energy.sort_by(|&a, &b| ENERGY[b].total_cmp(&ENERGY[a]));
        let sections: Vec<usize> = html
            .split("<section class=\"event\" id=\"event-")
            .skip(1)
            .map(|s| s[..s.find('"').unwrap()].parse::<usize>().unwrap() - 1)
            .collect();
        assert_eq!(sections, by_energy[..top], "top {top}");
        assert_eq!(html.matches(">panels</a>").count(), top);
        for k in 0..TIMES.len() {
            let f = dir
                .path()
                .join(format!("plots/event_{}_response.png", k + 1));
            assert_eq!(
                f.is_file(),
                by_energy[..top].contains(&k),
                "{}",
                f.display()
            );
            let spectrum = dir
                .path()
                .join(format!("plots/event_{}_spectrum.png", k + 1));
            assert_eq!(spectrum.is_file(), f.is_file());
        }
    }
}

#[test]
fn triggered_records_are_plotted_in_their_events_panels() {
    let dir = tempfile::tempdir().unwrap();
    let html = report(dir.path(), 3);
    for (file, event) in [("record_0001", 6), ("record_0002", 2)] {
        assert!(dir.path().join(format!("plots/{file}.png")).is_file());
        let start = html
            .find(&format!("<section class=\"event\" id=\"event-{event}\""))
            .unwrap();
        let section = &html[start..start + html[start..].find("</section>").unwrap()];
        assert!(
            section.contains(&format!("alt=\"plots/{file}.png\"")),
            "{file} not in event {event}'s panels"
        );
    }
}

#[test]
fn every_figure_is_inlined_and_not_blank() {
    let dir = tempfile::tempdir().unwrap();
    let html = report(dir.path(), 3);
    let figs = figures(&html);
    let names: Vec<&str> = figs.iter().map(|f| f.0.as_str()).collect();
    for want in [
        "plots/forces.png",
        "plots/structure.png",
        "plots/slip_map.png",
        "plots/events_vs_temperature.png",
        "plots/temperatures.png",
        "plots/event_6_spectrum.png",
        "plots/record_0001.png",
    ] {
        assert!(names.contains(&want), "{want} not in {names:?}");
    }
    for (name, drawn, total) in &figs {
        // Axes, curves and text cover well over 1 % of a figure; a blank one has none.
        assert!(
            *drawn as f64 > 0.01 * *total as f64,
            "{name}: {drawn} of {total} pixels drawn"
        );
    }
    // The forces come first, then the sketch.
    assert_eq!(&names[..2], ["plots/forces.png", "plots/structure.png"]);
}

#[test]
fn a_many_joint_run_has_its_per_joint_table_and_slip_map() {
    let dir = tempfile::tempdir().unwrap();
    let html = report(dir.path(), 3);
    let s = structure();
    let rows = cells(table(&html, "joint-counts"));
    assert_eq!(rows.len(), s.friction_joints().len());
    // The joints that slipped first, most energy first: joint k % 3 slipped at events
    // k = i, i + 3, ...
    let joints = slipping(&s);
    let energy = |i: usize| -> f64 { (i..8).step_by(3).map(|k| ENERGY[k]).sum() };
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| energy(b).total_cmp(&energy(a)));
    for (r, &i) in rows.iter().zip(&order) {
        assert_eq!(r[0], joints[i]);
        let total: usize = r[4].parse().unwrap();
        assert_eq!(total, (i..8).step_by(3).count());
        // Heating before 0.25 s, cooling after.
        let heating = (i..8).step_by(3).filter(|&k| TIMES[k] < 0.25).count();
        assert_eq!(r[6].parse::<usize>().unwrap(), heating, "{r:?}");
        assert_eq!(r[7].parse::<usize>().unwrap(), total - heating, "{r:?}");
    }
    assert!(rows[3..].iter().all(|r| r[4] == "0"));
    assert!(html.contains("alt=\"plots/slip_map.png\""));
    assert!(html.contains("3 of 32 friction joints slipped"));
    // The catalogue keeps the heating/cooling trend per event and the natural
    // frequencies the spectra are drawn against.
    let cat: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("catalog.json")).unwrap())
            .unwrap();
    let trends: Vec<&str> = cat["events"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["trend"].as_str().unwrap())
        .collect();
    let want: Vec<&str> = TIMES
        .iter()
        .map(|&t| if t < 0.25 { "heating" } else { "cooling" })
        .collect();
    assert_eq!(trends, want);
    assert!(!cat["natural_frequencies"]["frequencies_hz"]
        .as_array()
        .unwrap()
        .is_empty());
}

#[test]
fn inputs_have_units_and_a_non_uniform_history_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let html = report(dir.path(), 3);
    let inputs = table(&html, "inputs");
    assert!(inputs.contains("time step dt (s)") && inputs.contains("simulated time (s)"));
    // No raw summary keys.
    assert!(!html.contains("simulated_seconds") && !html.contains("energy.thermal_work"));
    let run = table(&html, "catalog-run");
    // The shortest interval is the row spacing, the longest spans the gap.
    let kept: Vec<f64> = (0..ROWS)
        .map(|k| k as f64 / FS)
        .filter(|t| !(*t > GAP.0 && *t < GAP.1))
        .collect();
    let longest = kept.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let sig = |x: f64| thermal_creak::plot::format_sig(x, 4);
    let want = format!(
        "non-uniform: row intervals {} s to {} s",
        sig(1.0 / FS),
        sig(longest)
    );
    assert!(run.contains(&want), "{run} lacks {want}");
    assert!(!run.contains("history sample rate"));
    assert!(run.contains("fe::modes"));
}
