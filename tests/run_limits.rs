//! Hostile inputs to the run commands: each gets exit status 2 with a message naming the
//! parameter (or the file, line and column), before any work starts — never a panic, an
//! abort, a hang or an allocation failure (the limits are in `thermal_creak::limits` and
//! `docs/run-files.md`).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Run `creak ARGS` in the crate root; a run still going after 60 s is killed and fails
/// the test (a hang). Returns the exit code and stderr.
fn creak(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if started.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("creak {args:?} still running after 60 s");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    let o = child.wait_with_output().unwrap();
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `creak ARGS` exits 2 with every needle in its message (and no panic).
fn refused(args: &[&str], needles: &[&str]) {
    let (code, err) = creak(args);
    assert_eq!(code, Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
    assert!(err.len() < 2000, "{args:?}: a {} byte message", err.len());
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

const ELEMENT: &str = "urdf/creak_element.urdf";
const RAMP: &str = "scenarios/creak_element_ramp.toml";

#[test]
fn step_counts_and_output_sizes_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    let run = |extra: &[&str], needles: &[&str]| {
        let mut args = vec!["run", ELEMENT, "--load", RAMP, "--quiet", "--out", &out];
        args.extend_from_slice(extra);
        refused(&args, needles);
    };
    let huge = write(
        dir.path(),
        "huge.toml",
        "t_end = 1e300\n[temperature]\nuniform = \"ramp:rate=1\"\n",
    );
    let huge_fixed = ["run", ELEMENT, "--load", &huge, "--quiet", "--out", &out];
    refused(&huge_fixed, &["scan_dt", "1e8 scan steps"]);
    let mut fixed = huge_fixed.to_vec();
    fixed.extend(["--integrator", "fixed"]);
    refused(&fixed, &["`dt`", "1e9 steps"]);
    run(
        &["--integrator", "fixed", "--dt", "1e-300"],
        &["`dt`", "1e-300"],
    );
    run(&["--scan-dt", "1e-300"], &["scan_dt", "1e-300"]);
    run(
        &["--substeps", "1000000000"],
        &["solver.substeps", "1 to 64"],
    );
    run(&["--pgs-iterations", "1000000000"], &["pgs_iterations"]);
    run(&["--dt", "1e300"], &["solver.dt", "1e300"]);
    run(&["--dt", "0.9", "--t-end", "0.5"], &["`dt`", "t_end = 0.5"]);
    run(&["--t-end", "-1"], &["`t_end`", "-1"]);
    run(&["--t-end", "nan"], &["not a finite number"]);
    run(&["--t-end", "inf"], &["inf is not a finite number"]);
    run(
        &[
            "--integrator",
            "fixed",
            "--sample-every",
            "1",
            "--t-end",
            "2000",
        ],
        &["sample_every"],
    );
    // Nothing was written into --out by a refused run... beyond what check-before-work
    // allows: the directory is never created for an input error caught before the run.
    assert!(!Path::new(&out).join("events.json").exists());
}

#[test]
fn thermal_solver_and_breakpoints_are_bounded() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    let env = std::fs::read_to_string(root().join("scenarios/mode_convection.toml")).unwrap();
    let fine = write(
        dir.path(),
        "fine.toml",
        &env.replace("dt = 2.0 ", "dt = 1e-9 "),
    );
    let mode = "urdf/mode.urdf";
    refused(
        &["run", mode, "--load", &fine, "--quiet", "--out", &out],
        &["solver.dt", "1e7 steps"],
    );
    refused(&["thermal", mode, "--env", &fine], &["solver.dt"]);
    refused(
        &[
            "run",
            mode,
            "--load",
            "scenarios/mode_convection.toml",
            "--t-end",
            "1e9",
            "--quiet",
            "--out",
            &out,
        ],
        &["solver.dt", "1e7 steps"],
    );
    let cycles = write(
        dir.path(),
        "cycles.toml",
        "t_end = 0.05\n[temperature]\nuniform = \"cycle:amp=1,t_on=1e-300,tc=1e-300,cycles=1000000\"\n",
    );
    refused(
        &["run", ELEMENT, "--load", &cycles, "--quiet", "--out", &out],
        &["breakpoints", "1e6"],
    );
}

#[test]
fn dev_zero_and_binary_inputs_are_refused_with_a_place() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    refused(
        &[
            "run",
            ELEMENT,
            "--load",
            "/dev/zero",
            "--quiet",
            "--out",
            &out,
        ],
        &["/dev/zero", "limit"],
    );
    refused(
        &["run", "/dev/zero", "--load", RAMP, "--quiet", "--out", &out],
        &["/dev/zero"],
    );
    refused(
        &["thermal", "urdf/mode.urdf", "--env", "/dev/zero"],
        &["/dev/zero"],
    );
    // Invalid UTF-8 on line 3, column 11.
    let p = dir.path().join("latin1.toml");
    std::fs::write(&p, b"t_end = 1\n[temperature]\nuniform = \"\xe9\"\n").unwrap();
    let p = p.display().to_string();
    refused(
        &["run", ELEMENT, "--load", &p, "--quiet", "--out", &out],
        &[&format!("{p}:3:12"), "UTF-8"],
    );
    let table = dir.path().join("t.csv");
    std::fs::write(&table, b"0,0\n1,\xff\n").unwrap();
    let load = write(
        dir.path(),
        "table.toml",
        &format!(
            "t_end = 1\n[temperature]\nuniform = \"table:{}\"\n",
            table.display()
        ),
    );
    refused(
        &["run", ELEMENT, "--load", &load, "--quiet", "--out", &out],
        &["t.csv:2", "UTF-8"],
    );
    // A huge spec is echoed cut.
    let long = format!("ramp:rate=1,{}=1", "x".repeat(100_000));
    let load = write(
        dir.path(),
        "long.toml",
        &format!("t_end = 1\n[temperature]\nuniform = \"{long}\"\n"),
    );
    refused(
        &["run", ELEMENT, "--load", &load, "--quiet", "--out", &out],
        &["bytes)"],
    );
}

#[test]
fn non_finite_and_overflowing_parameters_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out").display().to_string();
    refused(&["statics", ELEMENT, "--delta-t", "nan"], &["not a finite"]);
    refused(&["reduce", ELEMENT, "--delta-t", "inf"], &["not a finite"]);
    let text = std::fs::read_to_string(root().join(ELEMENT)).unwrap();
    for (name, from, to, needle) in [
        (
            "kt",
            "kinetic_ratio=\"0.8\"",
            "kinetic_ratio=\"0.8\" tangential_stiffness=\"1e300\"",
            "tangential_stiffness",
        ),
        (
            "offset",
            "kinetic_ratio=\"0.8\"",
            "kinetic_ratio=\"0.8\" initial_offset=\"1e300\"",
            "initial_offset",
        ),
        ("cte", "cte=\"1e-5\"", "cte=\"1e300\"", "`cte` = 1e300"),
        (
            "ea",
            "youngs_modulus=\"1e10\" area=\"1e-4\"",
            "youngs_modulus=\"1e300\" area=\"1e300\"",
            "E A` = inf",
        ),
        (
            "far",
            "<origin xyz=\"1 0 0\"/>",
            "<origin xyz=\"1e200 0 0\"/>",
            "position",
        ),
    ] {
        assert!(text.contains(from), "{name}");
        let urdf = write(
            dir.path(),
            &format!("{name}.urdf"),
            &text.replacen(from, to, 1),
        );
        refused(
            &["run", &urdf, "--load", RAMP, "--quiet", "--out", &out],
            &[needle, &format!("{name}.urdf:")],
        );
        refused(&["statics", &urdf, "--delta-t", "1"], &[needle]);
    }
    let big = write(
        dir.path(),
        "big.toml",
        "t_end = 1\n[temperature]\nuniform = \"ramp:rate=1e300\"\n",
    );
    refused(
        &["run", ELEMENT, "--load", &big, "--quiet", "--out", &out],
        &["ramp.rate", "1e6"],
    );
}
