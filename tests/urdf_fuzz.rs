//! In-process mutation fuzzing of the URDF loader (stable Rust, no cargo-fuzz): the
//! shipped files are mutated with a seeded RNG (bit flips, truncation, attribute value
//! swaps, element duplication and deletion, deep nesting, junk, name swaps, several at
//! a time) and loaded. Every input must give a structure or a located error, never a
//! panic; structures with friction joints are also reduced (`thermal_creak::reduce`).
//!
//! CI runs `CREAK_FUZZ_ITERS` inputs (default 3000, a few seconds in release); a long
//! run: `CREAK_FUZZ_ITERS=1000000 cargo test --release --test urdf_fuzz -- --nocapture`
//! (`CREAK_FUZZ_SEED` picks another sequence, `CREAK_FUZZ_THREADS` the threads). Input
//! `i` depends only on the seed and `i`, so a failure is reproduced by its index.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::time::Instant;

use thermal_creak::reduce::{reduce, ReduceOptions};
use thermal_creak::structure::FrictionJointId;
use thermal_creak::urdf::{LoadError, Loader};

mod fuzz_support;

use fuzz_support::Rng;

/// A seed file and the byte ranges of its elements and attribute values.
struct Seed {
    text: String,
    elements: Vec<(usize, usize)>,
    values: Vec<(usize, usize)>,
}

fn seeds() -> Vec<Seed> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("urdf");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "urdf"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            let doc = roxmltree::Document::parse(&text).unwrap();
            let mut elements = Vec::new();
            let mut values = Vec::new();
            for n in doc.descendants().filter(|n| n.is_element()) {
                elements.push((n.range().start, n.range().end));
                for a in n.attributes() {
                    values.push((a.range_value().start, a.range_value().end));
                }
            }
            drop(doc);
            Seed {
                text,
                elements,
                values,
            }
        })
        .collect()
}

const VALUES: &[&str] = &[
    "",
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "inf",
    "-inf",
    "nan",
    "NaN",
    "abc",
    "1 2",
    "1 2 3",
    "1 2 3 4",
    "0 0 0",
    "xyz",
    "x",
    "free",
    "supported",
    "prismatic",
    "fixed",
    "floating",
    "1e200 0 0",
    "2",
    "0.5",
    "1e9",
    "-0",
    "pin",
    "ground",
    "slider",
    "&amp;",
    "&lt;",
    "\u{e9}",
    "4294967296",
    "00000000000000000000001",
];

fn char_floor(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

/// One mutation of `t` (ranges from the seed are clamped to `t`).
fn mutate(t: &mut String, seed: &Seed, rng: &mut Rng) {
    let len = t.len();
    fn pick(t: &str, rng: &mut Rng, v: &[(usize, usize)]) -> Option<(usize, usize)> {
        let (a, b) = *v.get(rng.below(v.len()))?;
        let (a, b) = (char_floor(t, a), char_floor(t, b));
        (a <= b).then_some((a, b))
    }
    match rng.below(9) {
        0 => {
            // Flip a low bit of an ASCII byte (the text stays UTF-8).
            let i = rng.below(len);
            if t.as_bytes().get(i).is_some_and(|b| b.is_ascii()) {
                let b = t.as_bytes()[i] ^ (1 << rng.below(7));
                t.replace_range(i..i + 1, &(b as char).to_string());
            }
        }
        1 => t.truncate(char_floor(t, rng.below(len))),
        2 | 3 => {
            if let Some((a, b)) = pick(t, rng, &seed.values) {
                let v = if rng.below(3) == 0 {
                    pick(t, rng, &seed.values)
                        .map(|(c, d)| t[c..d].to_string())
                        .unwrap_or_default()
                } else {
                    VALUES[rng.below(VALUES.len())].to_string()
                };
                t.replace_range(a..b, &v);
            }
        }
        4 => {
            if let Some((a, b)) = pick(t, rng, &seed.elements) {
                let copy = t[a..b].to_string();
                t.insert_str(b, &copy);
            }
        }
        5 => {
            if let Some((a, b)) = pick(t, rng, &seed.elements) {
                t.replace_range(a..b, "");
            }
        }
        6 => {
            // Deep nesting inside an element.
            if let Some((a, b)) = pick(t, rng, &seed.elements) {
                let deep = rng.below(10) == 0;
                let depth = 1 + rng.below(if deep { 20_000 } else { 80 });
                let at = char_floor(t, a + (b - a) / 2);
                if let Some(gt) = t[a..at].rfind('>') {
                    let nest = format!("{}{}", "<n>".repeat(depth), "</n>".repeat(depth));
                    t.insert_str(a + gt + 1, &nest);
                }
            }
        }
        7 => {
            const JUNK: &[&str] = &[
                "<",
                ">",
                "&",
                "\"",
                "'",
                "=",
                "/",
                "<!--",
                "]]>",
                "\0",
                "\u{1F600}",
            ];
            let at = char_floor(t, rng.below(len));
            t.insert_str(at, JUNK[rng.below(JUNK.len())]);
        }
        _ => {
            // Swap two attribute values (names, references, numbers).
            if let (Some((a, b)), Some((c, d))) =
                (pick(t, rng, &seed.values), pick(t, rng, &seed.values))
            {
                if b <= c {
                    let (x, y) = (t[a..b].to_string(), t[c..d].to_string());
                    t.replace_range(c..d, &x);
                    t.replace_range(a..b, &y);
                }
            }
        }
    }
}

/// Input `i` of the sequence `seed`.
fn input(seeds: &[Seed], seed: u64, i: u64) -> String {
    let mut rng = Rng(seed ^ i.wrapping_mul(0xD1B5_4A32_D192_ED03));
    // Small seeds more often: they are cheap and exercise the same code.
    let weights: Vec<usize> = seeds
        .iter()
        .map(|s| 1 + 200_000 / (s.text.len() + 1))
        .collect();
    let mut k = rng.below(weights.iter().sum());
    let s = seeds
        .iter()
        .zip(&weights)
        .find(|(_, w)| {
            if k < **w {
                true
            } else {
                k -= **w;
                false
            }
        })
        .map(|(s, _)| s)
        .unwrap_or(&seeds[0]);
    let mut t = s.text.clone();
    for _ in 0..1 + rng.below(3) {
        mutate(&mut t, s, &mut rng);
    }
    t
}

/// What loading one input did.
#[derive(Default)]
struct Tally {
    loaded: u64,
    errors: u64,
    reduced: u64,
}

fn check_error(text: &str, e: &LoadError) -> Result<(), String> {
    let lines = text.matches('\n').count() as u32 + 1;
    if e.line < 1 || e.line > lines || e.column < 1 {
        return Err(format!("error outside the text ({lines} lines): {e}"));
    }
    let msg = e.to_string();
    if msg.len() > 4096 {
        return Err(format!("message of {} bytes", msg.len()));
    }
    Ok(())
}

fn run_one(text: &str, tally: &mut Tally) -> Result<(), String> {
    let loader = Loader::new();
    match loader.load_str(text, "fuzz.urdf") {
        Err(e) => {
            tally.errors += 1;
            check_error(text, &e)
        }
        Ok(s) => {
            tally.loaded += 1;
            for m in s.members() {
                if !(m.length.is_finite() && m.length > 0.0 && m.axial_stiffness().is_finite()) {
                    return Err(format!("member `{}`: length {}", m.name, m.length));
                }
            }
            for j in 0..s.friction_joints().len() {
                // A located error or a reduction, never a panic.
                let _ = reduce(&s, FrictionJointId(j), &ReduceOptions::default());
                tally.reduced += 1;
            }
            Ok(())
        }
    }
}

fn env(name: &str, default: u64) -> u64 {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn mutated_shipped_files_never_panic() {
    let iters = env("CREAK_FUZZ_ITERS", 3000);
    let seed = env("CREAK_FUZZ_SEED", 0x5EED);
    let threads = env("CREAK_FUZZ_THREADS", 2).max(1);
    let seeds = seeds();
    let t0 = Instant::now();
    let results: Vec<(Tally, Vec<String>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|k| {
                let seeds = &seeds;
                scope.spawn(move || {
                    let mut tally = Tally::default();
                    let mut failures = Vec::new();
                    let mut i = k;
                    while i < iters {
                        let text = input(seeds, seed, i);
                        let outcome = catch_unwind(AssertUnwindSafe(|| {
                            let mut t = Tally::default();
                            run_one(&text, &mut t).map(|_| t)
                        }));
                        match outcome {
                            Ok(Ok(t)) => {
                                tally.loaded += t.loaded;
                                tally.errors += t.errors;
                                tally.reduced += t.reduced;
                            }
                            Ok(Err(msg)) => failures.push(format!("input {i}: {msg}")),
                            Err(_) => failures.push(format!("input {i}: panic")),
                        }
                        i += threads;
                    }
                    (tally, failures)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let (mut loaded, mut errors, mut reduced) = (0, 0, 0);
    let mut failures = Vec::new();
    for (t, f) in results {
        loaded += t.loaded;
        errors += t.errors;
        reduced += t.reduced;
        failures.extend(f);
    }
    eprintln!(
        "urdf fuzz: {iters} inputs (seed {seed:#x}, {threads} threads) in {:.1} s: {loaded} loaded, {errors} located errors, {reduced} reductions, {} failures",
        t0.elapsed().as_secs_f64(),
        failures.len()
    );
    assert_eq!(loaded + errors, iters, "{failures:?}");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // The mutations are not all fatal: some inputs still load.
    assert!(loaded > 0 && errors > 0, "{loaded} loaded, {errors} errors");
}
