//! The catalogue with declared sensors and non-uniform (multi-rate) histories: spectra
//! on a uniform grid at the rows' dense spacing, arrival order over the accelerometers
//! only, units per sensor; and the catalogue of a real multi-rate run with sensors.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::catalog::{plots, uniform_resample, Catalog, CatalogOptions};
use thermal_creak::rundir::{write_events, EventRecord, Histories};
use thermal_creak::signal::{Butterworth, FilterKind};
use thermal_creak::structure::Structure;

const FS: f64 = 51_200.0;
const F0: f64 = 3000.0;
const TAU: f64 = 5e-3;
const DELAY: f64 = 0.4e-3;
const T1: f64 = 0.1;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn structure() -> Structure {
    thermal_creak::urdf::load_file(root().join("urdf/creak_element.urdf")).unwrap()
}

fn burst(t: f64, t0: f64, a: f64) -> f64 {
    if t < t0 {
        0.0
    } else {
        let s = t - t0;
        a * (-s / TAU).exp() * (2.0 * PI * F0 * s).sin()
    }
}

/// Row times of a multi-rate history: every 5 ms, except a dense stretch at `FS` from
/// 0.5 ms before `T1` to 45 ms after it (the dynamic window).
fn multirate_times() -> Vec<f64> {
    let (a, b) = (T1 - 0.5e-3, T1 + 45e-3);
    let mut t: Vec<f64> = (0..)
        .map(|k| k as f64 * 5e-3)
        .take_while(|t| *t < a)
        .collect();
    let k0 = (a * FS).ceil() as usize;
    let k1 = (b * FS).floor() as usize;
    t.extend((k0..=k1).map(|k| k as f64 / FS));
    let mut s = (b / 5e-3).ceil() * 5e-3;
    while s <= 0.3 {
        t.push(s);
        s += 5e-3;
    }
    t
}

/// A run directory with declared sensors (and node accelerations that must be ignored).
fn write_run(dir: &Path, times: &[f64]) {
    let names = [
        "t_s",
        "T_pin_path_K",
        "T_slider_path_K",
        "slip_element_m",
        "force_element_N",
        "acc_pin_x_m_s2",
        "acc_pin_y_m_s2",
        "acc_pin_z_m_s2",
        "sensor_far_m_s2",
        "sensor_near_m_s2",
        "sensor_sg_k1_strain",
        "sensor_tc_pin_K",
        "kinetic_J",
        "stored_J",
    ];
    let mut csv = names.join(",");
    csv.push('\n');
    for &t in times {
        let step = if t >= T1 { 1.0 } else { 0.0 };
        let row = [
            t,
            290.0 + 10.0 * t,
            290.0,
            0.0,
            0.0,
            burst(t, T1, 50.0), // larger than both sensors: must not be used
            0.0,
            0.0,
            burst(t, T1 + DELAY, 1.0),
            burst(t, T1, 4.0),
            -1e-5 + 2e-6 * step, // the strain steps at the slip
            290.0 + 10.0 * t,
            0.0,
            0.0,
        ];
        let fields: Vec<String> = row.iter().map(|v| format!("{v}")).collect();
        let _ = writeln!(csv, "{}", fields.join(","));
    }
    std::fs::write(dir.join("histories.csv"), csv).unwrap();
    let event = EventRecord {
        joint: "element".into(),
        t: T1,
        stick_time: Some(T1 + 0.001),
        duration: Some(0.001),
        step: 8e-6,
        direction: 1.0,
        force_before: 10.0,
        force_after: 6.0,
        energy_released: 1e-4,
        friction_work: 1e-4,
        mean_temperature_k: 291.0,
        kind: None,
    };
    write_events(&dir.join("events.json"), &[event]).unwrap();
}

#[test]
fn uniform_resampling_of_a_multirate_history() {
    let t = multirate_times();
    let h = {
        let dir = tempfile::tempdir().unwrap();
        write_run(dir.path(), &t);
        Histories::read(&dir.path().join("histories.csv")).unwrap()
    };
    assert!(!h.is_uniform());
    // The file's mean rate is far from the dense rate around the event.
    let mean = h.sample_rate().unwrap();
    assert!(mean < 0.5 * FS, "mean rate {mean}");
    let x: Vec<f64> = t.iter().map(|t| 2.0 * t + 1.0).collect();
    let (fs, y) = uniform_resample(&t, &x).unwrap();
    assert!((fs - FS).abs() < 1e-6 * FS, "{fs}");
    for (k, v) in y.iter().enumerate() {
        let tk = t[0] + k as f64 / fs;
        assert!((v - (2.0 * tk + 1.0)).abs() < 1e-9, "{k}: {v}");
    }
    // Evenly spaced input is returned as it is.
    let tu: Vec<f64> = (0..100).map(|k| k as f64 / 1000.0).collect();
    let (fs, y) = uniform_resample(&tu, &tu).unwrap();
    assert!((fs - 1000.0).abs() < 1e-6 && y == tu);
}

#[test]
fn declared_sensors_on_a_multirate_history() {
    let dir = tempfile::tempdir().unwrap();
    write_run(dir.path(), &multirate_times());
    let cat = Catalog::build(dir.path(), &structure(), &CatalogOptions::default()).unwrap();
    assert!(cat.declared_sensors);
    assert!(!cat.uniform_rows);
    assert!((cat.sample_rate_hz.unwrap() - FS).abs() < 1e-6 * FS);
    assert_eq!(cat.sensors, ["far", "near", "sg_k1", "tc_pin"]);
    assert_eq!(cat.sensor_units, ["m_s2", "m_s2", "strain", "K"]);
    let e = &cat.events[0];
    // Arrival over the accelerometers only, near first.
    assert_eq!(e.arrival_order, ["near", "far"]);
    let (far, near, sg, tc) = (&e.sensors[0], &e.sensors[1], &e.sensors[2], &e.sensors[3]);
    assert_eq!((near.arrival_rank, far.arrival_rank), (Some(1), Some(2)));
    assert_eq!((sg.arrival_rank, tc.arrival_rank), (None, None));
    let delay = far.arrival_time.unwrap() - near.arrival_time.unwrap();
    assert!((delay - DELAY).abs() < 1.0 / FS, "delay {delay}");
    // Peaks in each sensor's unit: the strain step (pre-event mean removed) is 2e-6.
    let crest = (-1.0 / (4.0 * F0 * TAU)).exp();
    assert!(
        (near.peak - 4.0 * crest).abs() < 0.01 * 4.0,
        "{}",
        near.peak
    );
    assert!((sg.peak - 2e-6).abs() < 1e-12, "{}", sg.peak);
    assert_eq!(sg.unit, "strain");
    assert!(tc.dominant_frequencies.is_empty());
    // Dominant frequencies on the dense grid: 3 kHz (the file's mean row rate would put
    // the peak at a fraction of that).
    for s in [near, far] {
        assert!((s.spectrum_rate_hz.unwrap() - FS).abs() < 1e-6 * FS);
        let f = s.dominant_frequencies[0].frequency;
        assert!((f - F0).abs() < 25.0, "{}: dominant {f} Hz", s.node);
    }
    cat.write(dir.path()).unwrap();
    let csv = std::fs::read_to_string(dir.path().join("events.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "peak_near_m_s2",
        "peak_sg_k1_strain",
        "peak_tc_pin_K",
        "f1_far_Hz",
    ] {
        assert!(header.split(',').any(|h| h == col), "{col} not in {header}");
    }
    assert!(!header.contains("peak_pin_m_s2"), "{header}");
    // The figures draw from the same histories (band-pass and spectrogram resampled).
    let files = plots::write_plots(dir.path(), &structure(), &cat).unwrap();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in [
        "event_1_response.png",
        "event_1_bandpass.png",
        "spectrogram_near.png",
        "spectrogram_far.png",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
    assert!(!names.iter().any(|n| n == "spectrogram_tc_pin.png"));
}

fn run_element(dir: &Path, integrator: &str, dt: f64) -> Catalog {
    let load = dir.join(format!("{integrator}.toml"));
    std::fs::write(
        &load,
        format!(
            r#"t_end = 0.25
[temperature]
uniform = "ramp:rate=10"
[run]
dt = {dt}
[[sensors]]
name = "a_slider"
kind = "accelerometer"
link = "slider"
direction = [1.0, 0.0, 0.0]
band = [5.0, 8000.0]
[[sensors]]
name = "tc"
kind = "thermocouple"
link = "k1_bar"
"#
        ),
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
    let h = Histories::read(&out.join("histories.csv")).unwrap();
    assert_eq!(h.is_uniform(), integrator == "fixed", "{integrator}");
    // Spectral peaks from 50 Hz: below, the window holds only the 5 Hz high-pass's tail
    // after the pulse and the window's lowest bins, whose peaks rank by chance against the
    // pulse's own (multirate: 205 Hz at 0.0134 beside 25 Hz at 0.0130).
    let opts = CatalogOptions {
        min_frequency: 50.0,
        ..CatalogOptions::default()
    };
    Catalog::build(&out, &structure(), &opts).unwrap()
}

/// The creak element's slider accelerometer through its first slip, in closed form: the
/// step-mean acceleration of `-A cos(w t)` over the slip's half period (`A = (Fs - Fk) /
/// m`, `w = sqrt(k2 / m)`; zero before and after), through the declared 2nd-order
/// 5-8000 Hz Butterworth at `1 / dt`. Returns the band of history peaks a run can show:
/// the smallest and the largest peak over the 10 phases of its 10-step history rows.
fn band_limited_peak(dt: f64) -> (f64, f64) {
    let (m, k2): (f64, f64) = (1.005, 1e6);
    let (a, w) = (2.0 / m, (k2 / m).sqrt());
    let t_slip = PI / w;
    let v = |t: f64| -a / w * (w * t.clamp(0.0, t_slip)).sin();
    let pre = (0.02 / dt) as usize;
    let n = pre + (0.01 / dt) as usize;
    let raw: Vec<f64> = (0..n)
        .map(|k| {
            let t = (k as f64 - pre as f64) * dt;
            (v(t + dt) - v(t)) / dt
        })
        .collect();
    let y = Butterworth::new(2, FilterKind::BandPass(5.0, 8000.0), 1.0 / dt)
        .unwrap()
        .filter(&raw);
    let peaks: Vec<f64> = (0..10)
        .map(|phase| {
            y.iter()
                .skip(phase)
                .step_by(10)
                .fold(0.0f64, |p, x| p.max(x.abs()))
        })
        .collect();
    (
        peaks.iter().copied().fold(f64::INFINITY, f64::min),
        peaks.iter().copied().fold(0.0, f64::max),
    )
}

#[test]
fn catalogue_of_multirate_and_fixed_runs_with_sensors_agree() {
    // The creak element's first slip (dT = 2 K at 0.2 s): the slider accelerates at
    // (Fs - Fk) / m = 2 N / 1.005 kg, a cosine over half a period of sqrt(k2 / m), as the
    // declared band-limited accelerometer sees it (its 2nd-order low-pass overshoots the
    // acceleration step at breakaway by up to 4.3 %).
    // The multi-rate history is dense only in its window; the fixed one is uniform.
    let dir = tempfile::tempdir().unwrap();
    let multi = run_element(dir.path(), "multirate", 1e-5);
    let fixed = run_element(dir.path(), "fixed", 4e-5);
    for (cat, dt) in [(&multi, 1e-5), (&fixed, 4e-5)] {
        assert_eq!(cat.sensors, ["a_slider", "tc"]);
        assert_eq!(cat.sensor_units, ["m_s2", "K"]);
        assert_eq!(cat.events.len(), 1);
        assert_eq!(cat.events[0].arrival_order, ["a_slider"]);
        let a = &cat.events[0].sensors[0];
        let (lo, hi) = band_limited_peak(dt);
        assert!(
            a.peak > 0.99 * lo && a.peak < 1.01 * hi,
            "peak {} m/s² at dt {dt}, closed form {lo} to {hi} (raw {})",
            a.peak,
            2.0 / 1.005
        );
        let tc = &cat.events[0].sensors[1];
        assert_eq!(tc.arrival_rank, None);
    }
    let (a, b) = (&multi.events[0].sensors[0], &fixed.events[0].sensors[0]);
    // Each spectrum on its own dense grid: 10 kHz rows (multi-rate, 1e-5 s x 10) and
    // 2.5 kHz rows (fixed, 4e-5 s x 10).
    assert!((a.spectrum_rate_hz.unwrap() - 1e4).abs() < 1.0);
    assert!((b.spectrum_rate_hz.unwrap() - 2.5e3).abs() < 1.0);
    let (fa, fb) = (
        a.dominant_frequencies[0].frequency,
        b.dominant_frequencies[0].frequency,
    );
    let bin = a.spectrum_rate_hz.unwrap() / a.samples as f64;
    assert!(
        (fa - fb).abs() <= 1.5 * bin,
        "dominant {fa} Hz vs {fb} Hz (bin {bin} Hz)"
    );
    assert!(
        (a.arrival_time.unwrap() - b.arrival_time.unwrap()).abs() < 1e-4,
        "arrival {:?} vs {:?}",
        a.arrival_time,
        b.arrival_time
    );
}
