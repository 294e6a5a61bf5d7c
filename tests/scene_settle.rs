//! The README's `CreakWorld` sequence on `urdf/mode.urdf`: built, settled
//! ([`CreakWorld::settle`]) and stepped at the reference temperature, no joint slips in
//! the first 10 ms; without `settle` the cable pretension applied at once on the first
//! step slips a joint spuriously (what the sequence used to give).

use thermal_creak::scene::{scene_from_structure, CreakWorld, SolverSettings};

/// 10 ms of the default solver settings (dt = 1e-4 s) at the reference temperature;
/// returns the breakaway times.
fn first_10_ms(settle: bool) -> Vec<f64> {
    let structure =
        thermal_creak::urdf::load_file(concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/mode.urdf"))
            .unwrap();
    let scene = scene_from_structure(&structure, SolverSettings::default()).unwrap();
    let mut world = CreakWorld::new(&scene.model).unwrap();
    let delta_t = vec![0.0; scene.model.channels()];
    if settle {
        world.settle(&delta_t).unwrap();
    }
    let steps = (0.010 / scene.model.solver().dt).round() as u64;
    for _ in 0..steps {
        world.step(&delta_t).unwrap();
    }
    assert!((world.time() - 0.010).abs() < 1e-9);
    world.events().iter().map(|e| e.breakaway_time).collect()
}

#[test]
fn a_settled_world_does_not_slip_in_its_first_10_ms() {
    let slips = first_10_ms(true);
    assert!(slips.is_empty(), "slips at {slips:?} s");
}

#[test]
fn an_unsettled_world_slips_spuriously_at_the_start() {
    let slips = first_10_ms(false);
    eprintln!("without settle: slips at {slips:?} s");
    assert!(
        !slips.is_empty() && slips[0] < 0.002,
        "slips at {slips:?} s"
    );
}

#[test]
fn settle_checks_the_channel_count() {
    let structure = thermal_creak::urdf::load_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/urdf/creak_element.urdf"
    ))
    .unwrap();
    let scene = scene_from_structure(&structure, SolverSettings::default()).unwrap();
    let mut world = CreakWorld::new(&scene.model).unwrap();
    let e = world
        .settle(&vec![0.0; scene.model.channels() + 1])
        .unwrap_err();
    assert!(e.to_string().contains("channel"), "{e}");
}
