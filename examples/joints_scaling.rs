//! Wall time against live friction joints (issue 13): generated box trusses with 10, 30
//! and 100 live joints (the first N longeron ends of a `--friction-joints longerons`
//! truss of ceil(N / 8) bays, Fs 30 N median, log-normal scatter 0.1, fk 0.8, seed 7;
//! IPEX's materials, 0.3 m bays, x diagonals) under a uniform 50 K/s ramp, each run with
//! the fixed and the multi-rate integrator in one process, side by side: events, dynamic
//! steps, wall time and wall time per event. Then the IPEX-sized scene
//! (`urdf/ipex_all_joints.urdf`, 72 live joints, no sensors: no recorder asks for
//! windows) through its sunrise with the multi-rate driver, with the default windows and
//! with `carry_after_steps` 200. A second table spreads the same 5 K over 0.5 and 1 s
//! (10 and 5 K/s) on the 30-joint truss: wall time against events.
//!
//! `cargo run --release --example joints_scaling -- [T_END (s), default 0.1] [OUT]`

use std::path::{Path, PathBuf};
use std::time::Instant;

use thermal_creak::driver::{
    run_fixed, run_multirate, scene_for_load, FixedRunOptions, MultirateOptions,
};
use thermal_creak::generate::{
    box_truss, parse_member_props, BoxTrussParams, ClassJoints, Diagonals, FrictionLimits,
    JointClass,
};
use thermal_creak::rundir::RunSummary;
use thermal_creak::scenario::{LoadFile, TemperatureField};
use thermal_creak::structure::Structure;

/// The generated truss with its first `joints` longeron-end friction joints.
fn truss(joints: usize) -> Structure {
    let mut p = BoxTrussParams::new(format!("joints_{joints}"));
    p.bays = joints.div_ceil(8);
    p.width = 0.3;
    p.bay_length = 0.3;
    p.longeron = parse_member_props("E=2.34e11,d=0.0116,cte=-4.3e-7,rho=1605").unwrap();
    p.batten = parse_member_props("E=2.34e11,d=0.0116,cte=-8.55e-7,rho=1605").unwrap();
    p.diagonal = parse_member_props("E=5.62e10,d=3.175e-3,cte=1.53e-5,rho=7900").unwrap();
    p.diagonals = Diagonals::Crossing;
    p.fitting_mass = 0.05;
    ClassJoints {
        class: JointClass::Longerons,
        limits: FrictionLimits::Forces { fs: 30.0, fk: 0.8 },
        tangential_stiffness: None,
        scatter: 0.1,
        seed: 7,
    }
    .add_to(&mut p)
    .unwrap();
    p.friction_joints.truncate(joints);
    box_truss(&p).unwrap().to_structure().unwrap()
}

/// Events of a run directory as (joint, direction).
fn events(dir: &Path) -> Vec<(String, f64)> {
    let text = std::fs::read_to_string(dir.join("events.json")).expect("events.json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    v.as_array()
        .expect("array")
        .iter()
        .map(|e| {
            (
                e["joint"].as_str().unwrap_or("?").to_string(),
                e["direction"].as_f64().unwrap_or(0.0),
            )
        })
        .collect()
}

fn per_event_ms(wall: f64, events: usize) -> String {
    if events == 0 {
        "-".into()
    } else {
        format!("{:.2}", 1e3 * wall / events as f64)
    }
}

/// Run `s` under `l` with `integrator` ("fixed" or a multi-rate option set) into `out`.
fn run(
    s: &Structure,
    l: &LoadFile,
    t_end: f64,
    mr: Option<&MultirateOptions>,
    out: &Path,
) -> (RunSummary, f64) {
    let scene = scene_for_load(s, l).expect("scene");
    let field = TemperatureField::new(s, l, Some(t_end)).expect("field");
    let opts = FixedRunOptions {
        t_end,
        ..FixedRunOptions::default()
    };
    let t0 = Instant::now();
    let summary = match mr {
        Some(mr) => run_multirate(s, &scene, &field, &opts, mr, out, &mut |_, _, _| {}),
        None => run_fixed(s, &scene, &field, &opts, out, &mut |_, _, _| {}),
    }
    .expect("run");
    (summary, t0.elapsed().as_secs_f64())
}

/// A uniform ramp of `rate` K/s for `t_end` s at the test cases' dt and damping.
fn ramp(rate: f64, t_end: f64) -> LoadFile {
    let text = format!(
        "t_end = {t_end}\n[temperature]\nuniform = \"ramp:rate={rate}\"\n[run]\ndt = 1e-5\nsubsteps = 4\ndamping_ratio = 0.015\ndamping_frequency_hz = 1000.0\n"
    );
    LoadFile::from_toml_str(&text, Path::new("ramp.toml")).expect("load")
}

/// One table row: fixed, multi-rate and multi-rate with windows cut 200 steps after the
/// last joint sticks (`carry_after_steps`) on `s` under `l` into `dir`, the first columns
/// given.
fn compare_row(lead: &str, s: &Structure, l: &LoadFile, t_end: f64, dir: &Path) {
    let (f, wf) = run(s, l, t_end, None, &dir.join("fixed"));
    let ef = events(&dir.join("fixed"));
    let slipped: std::collections::BTreeSet<&str> = ef.iter().map(|(j, _)| j.as_str()).collect();
    let mut cells = format!(
        "| {lead} | {} | {} | {} | {wf:.2} | {} |",
        slipped.len(),
        f.events,
        f.steps,
        per_event_ms(wf, f.events)
    );
    for (name, carry) in [("multirate", None), ("carry", Some(200))] {
        let mr = MultirateOptions {
            carry_after_steps: carry,
            ..MultirateOptions::default()
        };
        let (m, wm) = run(s, l, t_end, Some(&mr), &dir.join(name));
        let em = events(&dir.join(name));
        let same = ef.iter().zip(&em).take_while(|(a, b)| a == b).count();
        cells += &format!(
            " {} (first {same} same) | {} | {wm:.2} | {} | {:.1}x |",
            m.events,
            m.steps,
            per_event_ms(wm, m.events),
            wf / wm
        );
    }
    println!("{cells}");
}

const HEADER: &str = "| joints slipped (fixed) | events | steps | wall (s) | ms/event | events multi-rate | steps | wall (s) | ms/event | speed-up | events, carry after 200 | steps | wall (s) | ms/event | speed-up |";

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let t_end: f64 = args.first().map_or(0.1, |s| s.parse().expect("T_END in s"));
    let out = PathBuf::from(args.get(1).map_or("out/joints_scaling", |s| s.as_str()));
    let l = ramp(50.0, t_end);
    println!("Generated box trusses, uniform 50 K/s ramp, {t_end} s simulated, dt 1e-5 s:");
    println!("| live joints | bays {HEADER}");
    println!("{}|", "|---".repeat(17));
    for joints in [10usize, 30, 100] {
        let s = truss(joints);
        let lead = format!("{joints} | {}", joints.div_ceil(8));
        compare_row(&lead, &s, &l, t_end, &out.join(format!("joints_{joints}")));
    }
    // Against events: the same 5 K of the ramp (50 K/s x 0.1 s) spread over more time on
    // the 30-joint truss: the fixed run's cost follows the simulated time, the multi-rate
    // run's the events.
    println!();
    println!(
        "30 live joints (4 bays), the same temperature change {} K at slower rates:",
        50.0 * t_end
    );
    println!("| rate (K/s) | simulated (s) {HEADER}");
    println!("{}|", "|---".repeat(17));
    let s = truss(30);
    for rate in [50.0, 10.0, 5.0] {
        let te = 50.0 * t_end / rate;
        let lead = format!("{rate} | {te}");
        compare_row(
            &lead,
            &s,
            &ramp(rate, te),
            te,
            &out.join(format!("rate_{rate}")),
        );
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let s = thermal_creak::urdf::load_file(root.join("urdf/ipex_all_joints.urdf")).expect("ipex");
    let l =
        LoadFile::from_file(&root.join("scenarios/ipex_all_joints_sunrise.toml")).expect("sunrise");
    let t_end = l.t_end.expect("t_end");
    println!();
    println!("urdf/ipex_all_joints.urdf (72 live joints, no sensors) + scenarios/ipex_all_joints_sunrise.toml, {t_end} s, multi-rate:");
    println!("| windows | events | dynamic steps | wall (s) | ms per event |");
    println!("|---|---|---|---|---|");
    for (name, carry) in [
        ("default (settle test, 0.05 s max)", None),
        ("carry after 200 steps", Some(200)),
    ] {
        let mr = MultirateOptions {
            carry_after_steps: carry,
            ..MultirateOptions::default()
        };
        let dir = out.join(format!("ipex_{}", carry.unwrap_or(0)));
        let (m, wm) = run(&s, &l, t_end, Some(&mr), &dir);
        println!(
            "| {name} | {} | {} | {wm:.2} | {} |",
            m.events,
            m.steps,
            per_event_ms(wm, m.events)
        );
    }
}
