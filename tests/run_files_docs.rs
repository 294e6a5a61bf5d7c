//! Every TOML example of `docs/run-files.md` parses, and each runs: load files through
//! `creak run` on the creak element (or MODE for an environment), environment files
//! through `creak thermal` on MODE.

use std::path::PathBuf;
use std::process::Command;

use thermal_creak::scenario::{LoadFile, TemperatureSpec};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The ```toml blocks of a markdown text.
fn toml_blocks(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current: Option<String> = None;
    for line in md.lines() {
        match (&mut current, line.trim_start()) {
            (None, l) if l.starts_with("```toml") => current = Some(String::new()),
            (Some(block), "```") => {
                out.push(std::mem::take(block));
                current = None;
            }
            (Some(block), _) => {
                block.push_str(line);
                block.push('\n');
            }
            _ => {}
        }
    }
    out
}

fn creak(args: &[&str]) {
    let o = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(args)
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "creak {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn every_run_files_example_parses_and_runs() {
    let md = std::fs::read_to_string(root().join("docs/run-files.md")).unwrap();
    let blocks = toml_blocks(&md);
    assert!(blocks.len() >= 3, "{} examples", blocks.len());
    let dir = tempfile::tempdir().unwrap();
    for (k, text) in blocks.iter().enumerate() {
        // Beside the shipped scenarios, so that a relative `environment` resolves.
        let path = root()
            .join("scenarios")
            .join(format!(".doc_example_{k}.toml"));
        let load = LoadFile::from_toml_str(text, &path)
            .unwrap_or_else(|e| panic!("example {k} does not parse: {e}\n{text}"));
        let file = dir.path().join(format!("example_{k}.toml"));
        std::fs::write(
            &file,
            text.replace(
                "\"mode_convection.toml\"",
                &format!("{:?}", root().join("scenarios/mode_convection.toml")),
            ),
        )
        .unwrap();
        let file = file.display().to_string();
        let out = dir.path().join(format!("run_{k}")).display().to_string();
        let environment_file = text.contains("[initial]");
        if !load.gradients.is_empty() {
            // No driver reads through-section differences yet: build the field on the
            // shipped frame strut (its group checks included) instead of a run.
            let s = thermal_creak::urdf::load_file(root().join("urdf/strut_pinned.urdf")).unwrap();
            let field = thermal_creak::scenario::TemperatureField::new(&s, &load, None)
                .unwrap_or_else(|e| panic!("example {k}: {e}"));
            assert!(field.has_gradients(), "example {k}");
            continue;
        }
        match (&load.temperature, environment_file) {
            (_, true) => creak(&[
                "thermal",
                "urdf/mode.urdf",
                "--env",
                &file,
                "--t-end",
                "600",
            ]),
            (TemperatureSpec::Environment(_), false) => creak(&[
                "run",
                "urdf/mode.urdf",
                "--load",
                &file,
                "--t-end",
                "1",
                "--quiet",
                "--out",
                &out,
            ]),
            (TemperatureSpec::Prescribed { .. }, false) => creak(&[
                "run",
                "urdf/creak_element.urdf",
                "--load",
                &file,
                "--t-end",
                "0.3",
                "--quiet",
                "--out",
                &out,
            ]),
            _ => unreachable!("a new kind of temperature spec: extend this test"),
        }
    }
}

/// Every file a `--help` example of `creak run` and `creak compare` names exists.
#[test]
fn help_examples_name_existing_files() {
    for cmd in ["run", "compare"] {
        let o = Command::new(env!("CARGO_BIN_EXE_creak"))
            .args([cmd, "--help"])
            .output()
            .unwrap();
        let help = String::from_utf8_lossy(&o.stdout);
        let files: Vec<&str> = help
            .split_whitespace()
            .filter(|w| w.ends_with(".urdf") || w.ends_with(".toml"))
            .collect();
        assert!(!files.is_empty(), "{cmd}: no example files in --help");
        for f in files {
            assert!(
                root().join(f).exists(),
                "creak {cmd} --help names {f}, which does not exist"
            );
        }
    }
}
