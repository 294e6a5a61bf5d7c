//! Statics plus the first 20 modes of a generated 1000-bay box truss, and of IPEX-II.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use thermal_creak::fe::{self, ModeOptions, StaticsOptions, ThermalLoad};
use thermal_creak::generate::{box_truss, BoxTrussParams, Diagonals};
use thermal_creak::structure::Structure;

fn big_truss() -> Structure {
    let mut p = BoxTrussParams::new("bench");
    p.bays = 1000;
    p.width = 1.0;
    p.bay_length = 1.0;
    p.diagonals = Diagonals::Crossing;
    p.diagonal.cte = 5e-6;
    p.fitting_mass = 0.5;
    box_truss(&p)
        .expect("layout")
        .to_structure()
        .expect("structure")
}

fn statics_and_modes(s: &Structure) -> (f64, f64) {
    let r = fe::statics(
        s,
        &ThermalLoad::uniform(s, -40.0),
        &StaticsOptions::default(),
    )
    .expect("statics");
    let m = fe::modes(
        s,
        &ModeOptions {
            count: 20,
            ..Default::default()
        },
    )
    .expect("modes");
    (r.members[0].force, m.modes[19].frequency_hz)
}

fn bench(c: &mut Criterion) {
    let big = big_truss();
    let ipex_path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("urdf/ipex.urdf");
    let ipex = thermal_creak::urdf::load_file(&ipex_path).expect("ipex.urdf");
    let (_, f20) = statics_and_modes(&big);
    eprintln!(
        "1000-bay box truss: {} nodes, {} members, 20th mode {f20:.6} Hz",
        big.nodes().len(),
        big.members().len()
    );
    let mut g = c.benchmark_group("fe");
    g.sample_size(10);
    g.bench_function("box_truss_1000_bays_statics_and_20_modes", |b| {
        b.iter(|| black_box(statics_and_modes(black_box(&big))))
    });
    g.bench_function("ipex_statics_and_20_modes", |b| {
        b.iter(|| black_box(statics_and_modes(black_box(&ipex))))
    });
    g.bench_function("ipex_load_urdf", |b| {
        b.iter(|| black_box(thermal_creak::urdf::load_file(black_box(&ipex_path)).expect("load")))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
