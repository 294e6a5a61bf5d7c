//! The multi-rate acceptance on a window brute force can afford: runs a structure through
//! a load file with the `fixed` and the `multirate` integrators in one process and prints
//! the events side by side against the acceptance criteria (same count and joints,
//! breakaway times within 0.1 % of the window, steps within 2 %, per-event peak sensor
//! accelerations within 5 %: per event and accelerometer, the peak of the triggered
//! analyser's record, so the load file must declare sensors and an `[analyser]`) and the
//! wall-time ratio.
//!
//! `cargo run --release --example multirate_vs_fixed -- urdf/mode.urdf scenarios/mode_heating_60s.toml [OUT]`

use std::path::{Path, PathBuf};
use std::time::Instant;

use thermal_creak::driver::{
    run_fixed, run_multirate, scene_for_load, FixedRunOptions, MultirateOptions,
};
use thermal_creak::scenario::{LoadFile, TemperatureField};

/// Per-event peak |value| of each accelerometer channel in the triggered analyser's
/// records over `[t, t + span]` after each breakaway `t` (whichever records cover it), by
/// channel name; `None` if the run has no records.
fn record_peaks(dir: &Path, times: &[f64], span: f64) -> Option<Vec<Vec<(String, f64)>>> {
    let index: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("records/index.json")).ok()?)
            .ok()?;
    let accelerometers: Vec<String> = index["channels"]
        .as_array()?
        .iter()
        .filter(|c| c["kind"] == "accelerometer")
        .filter_map(|c| c["column"].as_str().map(String::from))
        .collect();
    let mut peaks: Vec<Vec<(String, f64)>> = vec![
        accelerometers
            .iter()
            .map(|a| (a.clone(), f64::NAN))
            .collect();
        times.len()
    ];
    for r in index["records"].as_array()? {
        let mut rdr = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .from_path(dir.join("records").join(r["file"].as_str()?))
            .ok()?;
        let header = rdr.headers().ok()?.clone();
        let cols: Vec<(usize, usize)> = header
            .iter()
            .enumerate()
            .filter_map(|(i, h)| accelerometers.iter().position(|a| a == h).map(|k| (i, k)))
            .collect();
        for row in rdr.records() {
            let row = row.ok()?;
            let t: f64 = row[0].parse().ok()?;
            for (e, &tb) in times.iter().enumerate() {
                if t < tb || t > tb + span {
                    continue;
                }
                for &(c, k) in &cols {
                    let v = row[c].parse::<f64>().ok()?.abs();
                    let p = &mut peaks[e][k].1;
                    *p = if p.is_nan() { v } else { p.max(v) };
                }
            }
        }
    }
    Some(peaks)
}

fn events(dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("events.json")).expect("events.json");
    serde_json::from_str::<serde_json::Value>(&text)
        .expect("json")
        .as_array()
        .expect("array")
        .clone()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        eprintln!("usage: multirate_vs_fixed URDF LOAD.toml [OUT]");
        std::process::exit(2);
    }
    let out = PathBuf::from(args.get(2).map_or("out/multirate_vs_fixed", |s| s.as_str()));
    let s = thermal_creak::urdf::load_file(&args[0]).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    let l = LoadFile::from_file(Path::new(&args[1])).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2)
    });
    let t_end = l.t_end.expect("the load file must give t_end");
    let scene = scene_for_load(&s, &l).expect("scene");
    let field = TemperatureField::new(&s, &l, Some(t_end)).expect("field");
    let opts = FixedRunOptions {
        t_end,
        load_name: args[1].clone(),
        instruments: Some(l.instrumentation(&s).unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(2)
        })),
        ..FixedRunOptions::default()
    };
    let t0 = Instant::now();
    let m = run_multirate(
        &s,
        &scene,
        &field,
        &opts,
        &MultirateOptions::default(),
        &out.join("multirate"),
        &mut |_, _, _| {},
    )
    .expect("multirate run");
    let wall_m = t0.elapsed().as_secs_f64();
    eprintln!(
        "multirate: {} events in {wall_m:.2} s; now the fixed run ({} steps)",
        m.events,
        (t_end / l.run.dt).round()
    );
    let t0 = Instant::now();
    let f = run_fixed(
        &s,
        &scene,
        &field,
        &opts,
        &out.join("fixed"),
        &mut |_, _, _| {},
    )
    .expect("fixed run");
    let wall_f = t0.elapsed().as_secs_f64();
    let (ef, em) = (events(&out.join("fixed")), events(&out.join("multirate")));
    let tf: Vec<f64> = ef
        .iter()
        .map(|e| e["t_s"].as_f64().unwrap_or(f64::NAN))
        .collect();
    let tm: Vec<f64> = em
        .iter()
        .map(|e| e["t_s"].as_f64().unwrap_or(f64::NAN))
        .collect();
    let (pf, pm) = (
        record_peaks(&out.join("fixed"), &tf, 0.02)
            .expect("fixed records (declare accelerometers and an [analyser] in the load file)"),
        record_peaks(&out.join("multirate"), &tm, 0.02).expect("multirate records"),
    );
    // Per event: the fixed run's largest peak over the accelerometers, and the worst
    // relative error over the channels.
    let peak_cmp = |i: usize| -> (f64, f64) {
        let mut fmax = 0.0f64;
        let mut worst = 0.0f64;
        for (name, f) in &pf[i] {
            fmax = fmax.max(*f);
            match pm[i].iter().find(|(n, _)| n == name) {
                Some((_, m)) if f.is_finite() && m.is_finite() => {
                    if (m - f).abs() > worst.abs() * f.abs() {
                        worst = (m - f) / f;
                    }
                }
                _ => return (fmax, f64::NAN), // a channel without a record there
            }
        }
        (fmax, worst)
    };
    println!(
        "{} + {}: {t_end} s; fixed {} events in {wall_f:.1} s ({} steps), multirate {} events in {wall_m:.2} s ({} steps): speed-up {:.0}x",
        args[0],
        args[1],
        f.events,
        f.steps,
        m.events,
        m.steps,
        wall_f / wall_m
    );
    println!("| # | joint | t fixed (s) | t multirate (s) | dt / window | step fixed (m) | step error | peak acc fixed (m/s^2) | worst channel peak error |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let (mut worst_t, mut worst_s, mut worst_p, mut same_joints) = (0.0f64, 0.0f64, 0.0f64, true);
    for (i, (x, y)) in ef.iter().zip(&em).enumerate() {
        let dtw = (tm[i] - tf[i]) / t_end;
        let (sx, sy) = (
            x["step_m"].as_f64().unwrap_or(0.0),
            y["step_m"].as_f64().unwrap_or(0.0),
        );
        let se = (sy - sx) / sx;
        let (peak, pe) = peak_cmp(i);
        same_joints &= x["joint"] == y["joint"] && x["direction"] == y["direction"];
        worst_t = worst_t.max(dtw.abs());
        worst_s = worst_s.max(se.abs());
        worst_p = if pe.is_nan() {
            f64::NAN
        } else {
            worst_p.max(pe.abs())
        };
        println!(
            "| {} | {} | {:.5} | {:.5} | {:+.4} % | {:.4e} | {:+.3} % | {:.4e} | {:+.2} % |",
            i + 1,
            x["joint"].as_str().unwrap_or("?"),
            tf[i],
            tm[i],
            100.0 * dtw,
            sx,
            100.0 * se,
            peak,
            100.0 * pe
        );
    }
    let pass =
        ef.len() == em.len() && same_joints && worst_t < 1e-3 && worst_s < 0.02 && worst_p < 0.05;
    println!(
        "events {} vs {}, same joints and directions: {same_joints}; worst breakaway {:.4} % of the window (< 0.1 %), step {:.3} % (< 2 %), peak acceleration {:.2} % (< 5 %): {}",
        ef.len(),
        em.len(),
        100.0 * worst_t,
        100.0 * worst_s,
        100.0 * worst_p,
        if pass { "PASS" } else { "FAIL" }
    );
    if !pass {
        std::process::exit(1);
    }
}
