//! Fixed vs multi-rate driving on the same window, in one process: prints wall times and
//! the speed-up, measured on a window brute force can afford and extrapolated (stated as
//! such) to the 4.2 h MODE convection day, which only the multi-rate driver runs.
//!
//! `cargo bench --bench multirate`

use std::path::Path;
use std::time::Instant;

use thermal_creak::driver::{
    run_fixed, run_multirate, scene_for_load, FixedRunOptions, MultirateOptions,
};
use thermal_creak::scenario::{LoadFile, TemperatureField};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = root.join("target/bench-multirate");
    for (urdf, load) in [
        (
            "urdf/creak_element.urdf",
            "scenarios/creak_element_ramp.toml",
        ),
        ("urdf/mode.urdf", "scenarios/mode_heating_fast.toml"),
        ("urdf/mode.urdf", "scenarios/mode_convection.toml"),
    ] {
        let s = thermal_creak::urdf::load_file(root.join(urdf)).expect("structure");
        let l = LoadFile::from_file(&root.join(load)).expect("load file");
        let t_end = l.t_end.expect("t_end");
        let scene = scene_for_load(&s, &l).expect("scene");
        let field = TemperatureField::new(&s, &l, Some(t_end)).expect("field");
        let opts = FixedRunOptions {
            t_end,
            ..FixedRunOptions::default()
        };
        let mr = MultirateOptions {
            scan_dt: (t_end / 2000.0).min(0.5),
            ..MultirateOptions::default()
        };
        let t0 = Instant::now();
        let m = run_multirate(
            &s,
            &scene,
            &field,
            &opts,
            &mr,
            &out.join("m"),
            &mut |_, _, _| {},
        )
        .expect("multirate run");
        let wall_m = t0.elapsed().as_secs_f64();
        // Brute force only where it is affordable (<= 2e5 steps); otherwise extrapolate from
        // the per-step cost measured on 2e4 steps of the same scene.
        let steps = (t_end / l.run.dt).round();
        let (wall_f, note) = if steps <= 2e5 {
            let t0 = Instant::now();
            let f = run_fixed(&s, &scene, &field, &opts, &out.join("f"), &mut |_, _, _| {})
                .expect("fixed run");
            assert_eq!(f.events, m.events, "{urdf}: event counts differ");
            (t0.elapsed().as_secs_f64(), "measured")
        } else {
            let probe = FixedRunOptions {
                t_end: 2e4 * l.run.dt,
                ..opts.clone()
            };
            let t0 = Instant::now();
            run_fixed(
                &s,
                &scene,
                &field,
                &probe,
                &out.join("p"),
                &mut |_, _, _| {},
            )
            .expect("probe run");
            (
                t0.elapsed().as_secs_f64() / 2e4 * steps,
                "extrapolated from 2e4 steps",
            )
        };
        println!(
            "{urdf} + {load}: {t_end} s simulated, {} events; fixed {wall_f:.3} s ({note}), multirate {wall_m:.3} s: speed-up {:.0}x",
            m.events,
            wall_f / wall_m
        );
    }
}
