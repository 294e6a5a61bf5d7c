//! In-process mutation fuzzing of the run-file parsers (stable Rust, no cargo-fuzz), as
//! `tests/urdf_fuzz.rs` does for the URDF loader (which also fuzzes `reduce`): the
//! shipped load and environment files, the load SPECs they hold and a CSV table are
//! mutated with a seeded RNG (bit flips, byte insertions and deletions, truncation,
//! number swaps with extreme values, line duplication, deletion and swaps, junk) and
//! parsed. Every input must give a value or an error, never a panic; an error placed at
//! a line and column must lie inside the text.
//!
//! Targets: `load` (`LoadFile::from_toml_str`: load files, and environment files through
//! it), `environment` (`Environment::from_toml_str`), `spec` (`parse_spec`), `table`
//! (`Table::parse_csv`). CI runs `CREAK_FUZZ_ITERS` inputs per target (default 2000); a
//! long run: `CREAK_FUZZ_ITERS=1000000 cargo test --release --test run_files_fuzz --
//! --nocapture` (`CREAK_FUZZ_SEED` picks another sequence). Input `i` of a target depends
//! only on the seed and `i`, so a failure is reproduced by its index.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::time::Instant;

use thermal_creak::load::{parse_spec, Table};
use thermal_creak::scenario::{LoadFile, ScenarioError};
use thermal_creak::thermal::{Environment, ThermalError};

mod fuzz_support;

use fuzz_support::Rng;

const VALUES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "1e-300",
    "1e300",
    "nan",
    "inf",
    "-inf",
    "1e999",
    "18446744073709551616",
    "-0",
    "0.5",
    "1000000000",
    "\"x\"",
    "[]",
    "{}",
    "\"ramp:rate=1\"",
    "\"cycle:amp=1,t_on=1e-300,tc=1e-300,cycles=1000000\"",
    "true",
];

const JUNK: &[&str] = &[
    "[",
    "]",
    "{",
    "}",
    "=",
    "\"",
    "'",
    ",",
    ":",
    "\n",
    "#",
    "[[sensors]]",
    "[run]",
    "\u{feff}",
    "\u{0}",
    "é",
    "[temperature]",
    "environment = \"mode_convection.toml\"",
    "=,=",
    "points",
];

fn char_floor(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// Byte ranges of the numbers in `t` (runs of digits, signs, dots and exponents).
fn numbers(t: &str) -> Vec<(usize, usize)> {
    let b = t.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let start = i;
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b"+-.".contains(&b[i])) {
                i += 1;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

/// One mutation of `t`.
fn mutate_once(t: &mut String, rng: &mut Rng) {
    let len = t.len();
    match rng.below(9) {
        0 if len > 0 => {
            // Flip a bit (kept only if still UTF-8).
            let mut bytes = t.clone().into_bytes();
            let i = rng.below(len);
            bytes[i] ^= 1 << rng.below(8);
            if let Ok(s) = String::from_utf8(bytes) {
                *t = s;
            }
        }
        1 => {
            let i = char_floor(t, rng.below(len + 1));
            t.insert_str(i, JUNK[rng.below(JUNK.len())]);
        }
        2 if len > 0 => {
            let a = char_floor(t, rng.below(len));
            let b = char_floor(t, (a + 1 + rng.below(16)).min(len));
            t.replace_range(a..b, "");
        }
        3 => {
            let i = char_floor(t, rng.below(len + 1));
            t.truncate(i);
        }
        4 | 5 => {
            let n = numbers(t);
            if !n.is_empty() {
                let (a, b) = n[rng.below(n.len())];
                t.replace_range(a..b, VALUES[rng.below(VALUES.len())]);
            }
        }
        6 | 7 => {
            let mut lines: Vec<String> = t.lines().map(str::to_string).collect();
            if !lines.is_empty() {
                let i = rng.below(lines.len());
                let j = rng.below(lines.len());
                match rng.below(3) {
                    0 => {
                        let l = lines[i].clone();
                        lines.insert(j, l);
                    }
                    1 => {
                        lines.remove(i);
                    }
                    _ => lines.swap(i, j),
                }
                *t = lines.join("\n");
            }
        }
        _ => {
            let i = char_floor(t, rng.below(len + 1));
            let v = VALUES[rng.below(VALUES.len())];
            t.insert_str(i, v);
        }
    }
}

/// Input `i` of a target: a seed, mutated one to four times.
fn input(seeds: &[String], seed: u64, i: u64) -> (usize, String) {
    let mut rng = Rng(seed ^ i.wrapping_mul(0xD6E8_FEB8_6659_FD93));
    let k = rng.below(seeds.len());
    let mut t = seeds[k].clone();
    for _ in 0..1 + rng.below(4) {
        mutate_once(&mut t, &mut rng);
    }
    (k, t)
}

/// An error's line and column must lie inside the text (0:0 for a whole-file error).
fn placed_inside(text: &str, line: usize, column: usize) -> Result<(), String> {
    if line == 0 {
        return Ok(());
    }
    let lines = text.split('\n').count();
    if line > lines {
        return Err(format!("error at line {line} of {lines}"));
    }
    let width = text
        .split('\n')
        .nth(line - 1)
        .map_or(0, |l| l.chars().count());
    if column == 0 || column > width + 1 {
        return Err(format!(
            "error at {line}:{column}, the line has {width} characters"
        ));
    }
    Ok(())
}

fn check_load(text: &str, path: &Path) -> Result<(), String> {
    match LoadFile::from_toml_str(text, path) {
        Err(ScenarioError::Parse { line, column, .. }) => placed_inside(text, line, column),
        _ => Ok(()),
    }
}

fn check_environment(text: &str, path: &Path) -> Result<(), String> {
    match Environment::from_toml_str(text, path) {
        Err(ThermalError::Parse { line, column, .. }) => placed_inside(text, line, column),
        _ => Ok(()),
    }
}

fn env(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Fuzz one target: `check(text, path)` on `iters` mutations of `seeds` (paths beside
/// them), catching panics. Returns the failures.
fn fuzz(
    name: &str,
    seeds: &[(PathBuf, String)],
    check: fn(&str, &Path) -> Result<(), String>,
) -> Vec<String> {
    let iters = env("CREAK_FUZZ_ITERS", 2000);
    let seed = env("CREAK_FUZZ_SEED", 0x5EED);
    let texts: Vec<String> = seeds.iter().map(|(_, t)| t.clone()).collect();
    let started = Instant::now();
    let mut failures = Vec::new();
    for i in 0..iters {
        let (k, text) = input(&texts, seed, i);
        let path = &seeds[k].0;
        let outcome = catch_unwind(AssertUnwindSafe(|| check(&text, path)));
        let failure = match outcome {
            Ok(Ok(())) => continue,
            Ok(Err(m)) => m,
            Err(_) => "panic".to_string(),
        };
        if failures.len() < 10 {
            failures.push(format!("{name} input {i} (seed {seed:#x}): {failure}"));
        }
    }
    eprintln!(
        "run-file fuzz `{name}`: {iters} inputs (seed {seed:#x}) in {:.1} s, {} failures",
        started.elapsed().as_secs_f64(),
        failures.len()
    );
    failures
}

fn scenario_files(environment: bool) -> Vec<(PathBuf, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .into_iter()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .filter(|(_, t)| !environment || t.contains("[initial]"))
        .collect()
}

#[test]
fn mutated_load_files_never_panic() {
    let seeds = scenario_files(false);
    assert!(seeds.len() >= 10);
    let failures = fuzz("load", &seeds, check_load);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn mutated_environment_files_never_panic() {
    let seeds = scenario_files(true);
    assert!(seeds.len() >= 3);
    let failures = fuzz("environment", &seeds, check_environment);
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn mutated_load_specs_never_panic() {
    let specs = [
        "ramp:rate=1e-3",
        "ramp:rate=10,offset=-2",
        "exp:amp=2,offset=1.78,tau0=100",
        "cycle:amp=3,t_on=900,tc=350,cycles=4",
        "cycle:amp=1,amp_cool=-2,t_on=1,t_off=2,tc=0.5,cycles=3,offset=1",
    ];
    let seeds: Vec<(PathBuf, String)> = specs
        .iter()
        .map(|s| (PathBuf::new(), s.to_string()))
        .collect();
    let failures = fuzz("spec", &seeds, |text, _| {
        // A table spec would read a file named by the mutation: not fuzzed here.
        if !text.trim_start().starts_with("table") {
            if let Ok(p) = parse_spec(text) {
                // Every parsed profile evaluates to a finite value at a few times.
                for t in [0.0, 1.0, 1e3, 1e9] {
                    let v = p.value(t);
                    if !v.is_finite() {
                        return Err(format!("`{text}` gives {v} at t = {t}"));
                    }
                }
            }
        }
        Ok(())
    });
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn mutated_tables_never_panic() {
    let seeds = vec![(
        PathBuf::from("table.csv"),
        "# a comment\nt_s,dT_K\n0,0\n10,2.5\n20,-1\n30.5,4\n".to_string(),
    )];
    let failures = fuzz("table", &seeds, |text, path| {
        if let Ok(t) = Table::parse_csv(text, path) {
            if t.times().windows(2).any(|w| !(w[1] > w[0])) {
                return Err("times not increasing".into());
            }
        }
        Ok(())
    });
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn every_table_error_names_a_line_of_the_file() {
    use thermal_creak::load::LoadError;
    for (text, line) in [
        ("", 1),
        ("t_s,dT_K\n# nothing yet\n", 2),
        ("0,0\n1\n", 2),
        ("0,0\n0,1\n", 2),
        ("0,0\n1,x\n", 2),
    ] {
        match Table::parse_csv(text, Path::new("t.csv")) {
            Err(LoadError::Table { line: l, .. }) => assert_eq!(l, line, "{text:?}"),
            other => panic!("{text:?}: expected a table error, got {other:?}"),
        }
    }
}

#[test]
fn errors_after_multibyte_characters_are_placed_in_characters() {
    // Found by the 1e6-input run: a stray `é` line was placed at column 3 (bytes).
    let text = "title = \"t\"\nduration = 1.0\n\n[initial]\ntemperature_c = 23.0\né\n";
    let path = Path::new("env.toml");
    match Environment::from_toml_str(text, path) {
        Err(ThermalError::Parse { line, column, .. }) => assert_eq!((line, column), (6, 2)),
        other => panic!("expected a parse error, got {other:?}"),
    }
    match LoadFile::from_toml_str(&format!("é\n{text}"), path) {
        Err(ScenarioError::Parse { line, column, .. }) => assert_eq!((line, column), (1, 2)),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn errors_found_after_parsing_are_placed_at_their_key() {
    let base =
        "title = \"t\"\nduration = 10.0\n\n[initial]\ntemperature_c = 23.0\n\n[solver]\ndt = 1.0\n";
    let place = |text: &str| match Environment::from_toml_str(text, Path::new("env.toml")) {
        Err(ThermalError::Parse { line, column, .. }) => (line, column),
        other => panic!("expected a parse error, got {other:?}"),
    };
    // [initial] with neither a temperature nor `steady`: the table header.
    assert_eq!(place(&base.replace("temperature_c = 23.0\n", "")), (4, 1));
    // An unknown scheme: the key.
    assert_eq!(place(&format!("{base}scheme = \"rk9\"\n")), (9, 1));
    // [solar] with both `sunrise` and `sunlit`: its header.
    let solar = "\n[solar]\nflux = 1350.0\ndirection = [0.0, 0.0, 1.0]\nsunrise = 5.0\nsunlit = [[0.0, 1.0]]\n";
    assert_eq!(place(&format!("{base}{solar}")), (10, 1));
    // The second heater's target.
    let heaters = "\n[[heaters]]\ntarget = \"group:a\"\npower_w = 1.0\n\n[[heaters]]\n  target = \"a\"\npower_w = 1.0\n";
    assert_eq!(place(&format!("{base}{heaters}")), (15, 3));
}
