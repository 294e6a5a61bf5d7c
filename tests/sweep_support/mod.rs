//! Helpers shared by the sweep tests.
#![allow(dead_code)]

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use arrow_array::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;

/// The `creak` binary, run in the crate root.
pub fn creak() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_creak"));
    c.current_dir(root());
    c
}

/// The crate root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run `creak ARGS`, require exit 0, return the output.
pub fn creak_ok(args: &[&str]) -> Output {
    let out = creak().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "creak {args:?} exited {:?}\nstdout: {}\nstderr: {}",
        out.status.code(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// `creak sweep plan STRUCTURE --load LOAD --samples N --seed S --vary ... --out DIR`.
pub fn plan_args(
    structure: &str,
    load: &str,
    samples: usize,
    seed: u64,
    vary: &[&str],
    out: &Path,
) -> Vec<String> {
    let mut a: Vec<String> = [
        "sweep",
        "plan",
        structure,
        "--load",
        load,
        "--samples",
        &samples.to_string(),
        "--seed",
        &seed.to_string(),
        "--out",
        &out.display().to_string(),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for v in vary {
        a.push("--vary".into());
        a.push(v.to_string());
    }
    a
}

/// Plan a sweep; require success.
pub fn plan(structure: &str, load: &str, samples: usize, seed: u64, vary: &[&str], out: &Path) {
    let a = plan_args(structure, load, samples, seed, vary, out);
    creak_ok(&a.iter().map(String::as_str).collect::<Vec<_>>());
}

/// The names of the complete case folders (`case_NNNNNN`) of a sweep.
pub fn complete_cases(sweep: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(sweep.join("cases"))
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().to_string())
                .filter(|n| n.starts_with("case_") && !n.contains('.'))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Every entry of `sweep/cases`.
pub fn case_entries(sweep: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(sweep.join("cases"))
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().to_string())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Copy a sweep's plan into a fresh sweep folder `to` (the same cases, nothing run).
pub fn copy_plan(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    std::fs::copy(from.join("plan.toml"), to.join("plan.toml")).unwrap();
}

/// The bytes of a file.
pub fn bytes(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A small Parquet table as one batch.
pub fn read_table(path: &Path) -> RecordBatch {
    let mut reader = ParquetRecordBatchReaderBuilder::try_new(File::open(path).unwrap())
        .unwrap()
        .with_batch_size(1 << 20)
        .build()
        .unwrap();
    let batch = reader.next().unwrap().unwrap();
    assert!(reader.next().is_none());
    batch
}

/// Every column of two case tables except the wall times (which differ between runs).
pub fn same_cases_but_wall_time(a: &RecordBatch, b: &RecordBatch) {
    assert_eq!(a.schema(), b.schema());
    for (i, f) in a.schema().fields().iter().enumerate() {
        if f.name() != "wall_seconds" {
            assert_eq!(
                a.column(i).to_data(),
                b.column(i).to_data(),
                "column {}",
                f.name()
            );
        }
    }
}
