//! Microseconds per step of the 9-bay box truss scene (148 members, 36 free nodes) and of
//! the shipped IPEX and MODE structures (lowered from their URDF files) under a slow
//! thermal ramp, in both assembly modes, at dt = 1e-5 s, 4 substeps x 4 PGS iterations.

use criterion::{criterion_group, criterion_main, Criterion};
use thermal_creak::scene::reference::{box_truss, BoxTrussSpec};
use thermal_creak::scene::{AssemblyMode, CreakWorld, SolverSettings};

fn world(assembly: AssemblyMode) -> CreakWorld {
    let solver = SolverSettings {
        dt: 1e-5,
        substeps: 4,
        pgs_iterations: 4,
        stabilization_iterations: 1,
        assembly,
    };
    let model = box_truss(&BoxTrussSpec::default(), solver).expect("box truss");
    CreakWorld::new(&model).expect("world")
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("box_truss_9_bay_step");
    group.sample_size(10);
    for (name, assembly) in [
        ("impulse_only", AssemblyMode::ImpulseOnly),
        ("multibody_tree", AssemblyMode::MultibodyTree),
    ] {
        let mut w = world(assembly);
        let mut k = 0u64;
        group.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                let t = k as f64 * 1e-5;
                w.step(&[10.0 * t, 20.0 * t]).expect("step");
            })
        });
    }
    group.finish();
    let mut group = c.benchmark_group("urdf_scene_step");
    group.sample_size(10);
    for file in ["ipex", "mode"] {
        let path = format!("{}/urdf/{file}.urdf", env!("CARGO_MANIFEST_DIR"));
        let s = thermal_creak::urdf::load_file(&path).expect("structure");
        for (name, assembly) in [
            ("impulse_only", AssemblyMode::ImpulseOnly),
            ("multibody_tree", AssemblyMode::MultibodyTree),
        ] {
            let solver = SolverSettings {
                dt: 1e-5,
                substeps: 4,
                pgs_iterations: 4,
                stabilization_iterations: 1,
                assembly,
            };
            bench_steps(&mut group, &format!("{file}_{name}"), &s, solver);
        }
    }
    group.finish();
    solver_settings(c);
}

/// IPEX impulse-only per step at dt = 1e-5 s with fewer substeps or PGS iterations than
/// the shipped 4 x 4 (the 60 us goal); whether their accuracy is enough is the dt
/// study's question, not this benchmark's.
fn solver_settings(c: &mut Criterion) {
    let mut group = c.benchmark_group("ipex_impulse_settings");
    group.sample_size(10);
    let path = format!("{}/urdf/ipex.urdf", env!("CARGO_MANIFEST_DIR"));
    let s = thermal_creak::urdf::load_file(&path).expect("structure");
    for (substeps, pgs_iterations) in [(4, 4), (2, 4), (4, 2), (2, 2), (1, 4)] {
        let solver = SolverSettings {
            dt: 1e-5,
            substeps,
            pgs_iterations,
            stabilization_iterations: 1,
            assembly: AssemblyMode::ImpulseOnly,
        };
        let name = format!("substeps_{substeps}_pgs_{pgs_iterations}");
        bench_steps(&mut group, &name, &s, solver);
    }
    group.finish();
}

/// Steps of `s`'s scene with `solver` under a slow uniform ramp, as benchmark `name`.
fn bench_steps(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    s: &thermal_creak::structure::Structure,
    solver: SolverSettings,
) {
    let scene = thermal_creak::scene::scene_from_structure(s, solver).expect("scene");
    let mut w = CreakWorld::new(&scene.model).expect("world");
    let n = scene.model.channels();
    let mut k = 0u64;
    group.bench_function(name, |b| {
        b.iter(|| {
            k += 1;
            let dt = vec![1e-4 * k as f64; n];
            w.step(&dt).expect("step");
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
