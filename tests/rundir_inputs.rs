//! A run directory records its inputs (`summary.json`: `structure_file`, `load_file`
//! with path, canonical path and SHA-256), so `creak plot DIR` and `creak report DIR`
//! need only the directory; a recorded file that is gone is bad input naming it, one
//! that changed gives a warning naming it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use thermal_creak::rundir::{sha256_hex, RunSummary};

fn creak() -> Command {
    Command::new(env!("CARGO_BIN_EXE_creak"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn code(cwd: &Path, args: &[&str]) -> Output {
    creak().current_dir(cwd).args(args).output().unwrap()
}

/// Copy the creak element and its ramp into `dir` and run 0.3 s of it (one slip) into
/// `dir/run`, from `dir` with relative paths.
fn run_copy(dir: &Path) -> PathBuf {
    for f in [
        "urdf/creak_element.urdf",
        "scenarios/creak_element_ramp.toml",
    ] {
        let to = dir.join(Path::new(f).file_name().unwrap());
        std::fs::copy(root().join(f), to).unwrap();
    }
    let o = code(
        dir,
        &[
            "run",
            "creak_element.urdf",
            "--load",
            "creak_element_ramp.toml",
            "--t-end",
            "0.3",
            "--quiet",
            "--out",
            "run",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    dir.join("run")
}

#[test]
fn summary_records_both_inputs_with_their_hashes() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_copy(dir.path());
    let s = RunSummary::read(&out.join("summary.json")).unwrap();
    let st = s.structure_file.expect("structure_file recorded");
    let ld = s.load_file.expect("load_file recorded");
    assert_eq!(st.path, "creak_element.urdf");
    assert_eq!(ld.path, "creak_element_ramp.toml");
    let canon = std::fs::canonicalize(dir.path().join("creak_element.urdf")).unwrap();
    assert_eq!(PathBuf::from(&st.canonical), canon);
    assert!(Path::new(&ld.canonical).is_absolute());
    let bytes = std::fs::read(root().join("urdf/creak_element.urdf")).unwrap();
    assert_eq!(st.sha256, sha256_hex(&bytes));
    assert_eq!(st.sha256.len(), 64);
    let bytes = std::fs::read(root().join("scenarios/creak_element_ramp.toml")).unwrap();
    assert_eq!(ld.sha256, sha256_hex(&bytes));
}

#[test]
fn report_and_plot_need_only_the_directory() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_copy(dir.path());
    let r = out.to_str().unwrap();
    // From another working directory: the canonical path finds the structure.
    let o = code(&root(), &["report", r, "--quiet"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(out.join("report.html").is_file() && out.join("catalog.json").is_file());
    let o = code(&root(), &["plot", r, "--quiet"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(std::fs::read_dir(out.join("plots")).unwrap().count() > 0);
}

#[test]
fn a_changed_structure_warns_and_a_missing_one_is_bad_input_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_copy(dir.path());
    let r = out.to_str().unwrap();
    let urdf = dir.path().join("creak_element.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap();
    std::fs::write(&urdf, format!("{text}\n<!-- edited -->\n")).unwrap();
    let o = code(&root(), &["plot", r, "--quiet"]);
    assert_eq!(o.status.code(), Some(0));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(
        msg.contains("warning") && msg.contains("creak_element.urdf") && msg.contains("changed"),
        "{msg}"
    );
    // --structure overrides the record (no warning: the record is not consulted).
    let o = code(
        &root(),
        &[
            "plot",
            r,
            "--structure",
            "urdf/creak_element.urdf",
            "--quiet",
        ],
    );
    assert_eq!(o.status.code(), Some(0));
    assert!(
        o.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    std::fs::remove_file(&urdf).unwrap();
    let o = code(&root(), &["plot", r, "--quiet"]);
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(
        msg.contains("summary.json")
            && msg.contains("creak_element.urdf")
            && msg.contains("no longer exists")
            && msg.contains("--structure"),
        "{msg}"
    );
}

#[test]
fn an_old_summary_without_the_records_still_loads() {
    let dir = tempfile::tempdir().unwrap();
    let out = run_copy(dir.path());
    let path = out.join("summary.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let map = v.as_object_mut().unwrap();
    map.remove("structure_file");
    map.remove("load_file");
    std::fs::write(&path, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let s = RunSummary::read(&path).unwrap();
    assert!(s.structure_file.is_none() && s.load_file.is_none());
    let o = code(&root(), &["plot", out.to_str().unwrap(), "--quiet"]);
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(
        msg.contains("records no structure file") && msg.contains("--structure"),
        "{msg}"
    );
}
