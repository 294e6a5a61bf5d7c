//! Located slips per second of the reduced-order creak models under a ramp.
//!
//! `cargo bench --bench rom`; the throughput line reports slips/s (elements/s). Energy
//! bookkeeping and sampling are off (they are per-piece extras, not event location).

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

use thermal_creak::load::LoadProfile;
use thermal_creak::rom::{CreakModel, Dimensionless, RunOptions};

const SLIPS: usize = 2000;

fn case(c: &mut Criterion, name: &str, model: CreakModel, energy: bool) {
    let opts = RunOptions::default().energy(energy).max_slips(SLIPS);
    let probe = model.run(1e12, opts.clone()).expect("run");
    assert_eq!(probe.slips.len(), SLIPS);
    let mut g = c.benchmark_group("rom");
    g.throughput(Throughput::Elements(SLIPS as u64));
    g.bench_function(name, |b| {
        b.iter(|| {
            let run = black_box(&model).run(1e12, opts.clone()).expect("run");
            black_box(run.slips.len())
        })
    });
    g.finish();
}

fn benches(c: &mut Criterion) {
    let ramp = |rate| LoadProfile::ramp(rate, 0.0);
    case(
        c,
        "dynamic_ramp_1e-2",
        Dimensionless::dynamic(1.0, 0.0, 0.8, 1.0)
            .model(ramp(1e-2))
            .unwrap(),
        false,
    );
    case(
        c,
        "dynamic_kappa2_mu0.5_ramp_1e-3",
        Dimensionless::dynamic(2.0, 0.3, 0.9, 0.5)
            .model(ramp(1e-3))
            .unwrap(),
        false,
    );
    case(
        c,
        "dynamic_ramp_1e-2_with_energy",
        Dimensionless::dynamic(1.0, 0.0, 0.8, 1.0)
            .model(ramp(1e-2))
            .unwrap(),
        true,
    );
    case(
        c,
        "dyn1_sdof_ramp_1e-3",
        Dimensionless::dynamic(1.0, 0.0, 0.95, 1.0)
            .structure(1.0, Some(1.0))
            .model(ramp(1e-3))
            .unwrap(),
        false,
    );
    case(
        c,
        "static_ramp_1e-3",
        Dimensionless::static_element(1.0, 0.3, 0.96)
            .model(ramp(1e-3))
            .unwrap(),
        false,
    );
}

criterion_group! {
    name = rom;
    config = Criterion::default().sample_size(20).measurement_time(std::time::Duration::from_secs(4));
    targets = benches
}
criterion_main!(rom);
