//! The fixed-step driver stops a run on a loop-closure error: a laterally locked friction
//! joint that opens across its slip axis by more than `FixedRunOptions::closure_bound`.
//! The error names the loop closure, and everything recorded up to then (events,
//! histories, the summary marked `diverged`) is on disk.
//!
//! The scene: the creak element (pin on k1, slider on k2, both along x, Fs = 10 N, first
//! slip at dT = 2 K) with a lateral strut on each side pressing pin and slider against
//! each other along y as the temperature rises (the pin's strut expands, the slider's
//! does not). The lateral lock of the friction joint carries that force; rapier's joint
//! solve leaves an opening proportional to it, which grows with the temperature. A
//! calibration run of the same scene measures that opening; the driver run then gets a
//! bound the opening crosses after the first slips.

use std::path::Path;

use thermal_creak::driver::{run_fixed, DriverError, FixedRunOptions};
use thermal_creak::scenario::{LoadFile, TemperatureField};
use thermal_creak::scene::{scene_from_structure, AssemblyMode, CreakWorld, SolverSettings};
use thermal_creak::structure::{
    FixedDofs, FrictionJointDesc, MemberDesc, NodeDesc, Section, Structure, StructureBuilder,
    SupportDesc,
};

fn structure() -> Structure {
    let hot = Section::new(1e10, 1e-4, 1e-5, 100.0);
    let cold = Section::new(1e10, 1e-4, 0.0, 100.0);
    let mut b = StructureBuilder::new("laterally_loaded_element");
    let g = b.add_node(NodeDesc::new("ground", [0.0, 0.0, 0.0]));
    let gy1 = b.add_node(NodeDesc::new("ground_pin_side", [1.0, -1.0, 0.0]));
    let gy2 = b.add_node(NodeDesc::new("ground_slider_side", [1.0, 1.0, 0.0]));
    let pin = b.add_node(NodeDesc::new("pin", [1.0, 0.0, 0.0]).mass(1.0));
    let slider = b.add_node(NodeDesc::new("slider", [1.0, 0.0, 0.0]).mass(1.0));
    b.add_member(MemberDesc::new("k1", g, pin, hot));
    b.add_member(MemberDesc::new("k2", g, slider, cold));
    // Lateral struts (1e6 N/m each): at dT the lock carries 5 dT N across the joint.
    b.add_member(MemberDesc::new("lateral_pin", gy1, pin, hot));
    b.add_member(MemberDesc::new("lateral_slider", gy2, slider, cold));
    b.add_friction_joint(FrictionJointDesc::new(
        "element",
        pin,
        slider,
        [1.0, 0.0, 0.0],
        10.0,
        8.0,
    ));
    for n in [g, gy1, gy2] {
        b.add_support(SupportDesc::fixed(n, FixedDofs::ALL));
    }
    b.add_support(SupportDesc::fixed(pin, FixedDofs::parse("z").unwrap()));
    b.build().unwrap()
}

const RATE: f64 = 10.0; // K/s
const DT: f64 = 1e-5;

fn solver() -> SolverSettings {
    SolverSettings {
        dt: DT,
        substeps: 4,
        assembly: AssemblyMode::ImpulseOnly,
        ..SolverSettings::default()
    }
}

/// Lateral opening of the friction joint (m).
fn opening(w: &CreakWorld) -> f64 {
    let j = &w.model().joints()[0];
    let p = w.node_displacement(j.pin).unwrap();
    let s = w.node_displacement(j.slider).unwrap();
    let r = [p[0] - s[0], p[1] - s[1], p[2] - s[2]];
    (r[1] * r[1] + r[2] * r[2]).sqrt()
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn a_loop_closure_error_stops_the_run_and_keeps_what_was_recorded() {
    let s = structure();
    let scene = scene_from_structure(&s, solver()).unwrap();
    assert_eq!(scene.model.joints().len(), 1);

    // Calibration: the driver's steps (reference state at rest, then the uniform ramp).
    let mut w = CreakWorld::new(&scene.model).unwrap();
    let channels = scene.model.channels();
    let trip = 48_000; // t = 0.48 s, dT = 4.8 K: after the 4th slip (4.4 K), before the 5th (5.2 K)
    let mut gap = Vec::with_capacity(trip);
    for k in 0..trip {
        let t = (k + 1) as f64 * DT;
        w.step(&vec![RATE * t; channels]).unwrap();
        gap.push(opening(&w));
    }
    let events_before = w.events();
    assert_eq!(events_before.len(), 4, "{events_before:?}");
    // The lock's opening grows with the lateral force it carries (~2.5e-13 m per K here).
    let bound = gap[trip - 1];
    assert!(bound > 0.0 && gap[trip / 2] < bound, "opening {bound:e}");
    println!(
        "lateral opening at dT = 2.4 K: {:.3e} m, at 4.8 K: {bound:.3e} m",
        gap[trip / 2]
    );

    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let load = LoadFile::from_toml_str(
        "t_end = 0.8\n[temperature]\nuniform = \"ramp:rate=10\"\n",
        Path::new("closure.toml"),
    )
    .unwrap();
    let field = TemperatureField::new(&s, &load, Some(0.8)).unwrap();
    let opts = FixedRunOptions {
        t_end: 0.8,
        sample_every: 100,
        start_in_equilibrium: false,
        // Just below the opening reached at 4.8 K: the run must stop there, not at the end.
        closure_bound: 0.999 * bound,
        ..FixedRunOptions::default()
    };
    let err = run_fixed(&s, &scene, &field, &opts, &out, &mut |_, _, _| {}).unwrap_err();
    let (t, message) = match err {
        DriverError::Diverged { t, message, dir } => {
            assert_eq!(dir, out);
            (t, message)
        }
        other => panic!("expected a divergence, got {other}"),
    };
    println!("stopped at t = {t} s: {message}");
    assert!(message.contains("loop-closure error"), "{message}");
    assert!(message.contains("friction joint 0"), "{message}");
    // It stopped where the opening crossed the bound (within a few steps), not at t_end.
    assert!((t - 0.48).abs() < 0.002, "stopped at t = {t}");

    // What was recorded so far is on disk: the summary says so, the four slips before
    // the divergence are in events.json, the histories run up to the divergence.
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["status"], "diverged");
    assert!((summary["simulated_seconds"].as_f64().unwrap() - t).abs() < 1e-9);
    let events = json(&out.join("events.json"));
    let events = events.as_array().unwrap();
    assert_eq!(events.len(), 4);
    for (e, c) in events.iter().zip(&events_before) {
        assert_eq!(e["joint"], "element");
        let te = e["t_s"].as_f64().unwrap();
        assert!(
            (te - c.breakaway_time).abs() < 2.0 * DT,
            "{te} vs {}",
            c.breakaway_time
        );
    }
    let text = std::fs::read_to_string(out.join("histories.csv")).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    let last_t: f64 = rows
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    // One row every 100 steps (1 ms) up to the divergence.
    assert!(rows.len() >= 470, "{} rows", rows.len());
    assert!(
        last_t <= t && last_t > t - 100.0 * DT - 1e-12,
        "last row {last_t}, stop {t}"
    );
}
