//! Every shipped scenario file parses, and load-file errors name the file and key.

use std::path::Path;

use thermal_creak::scenario::{LoadFile, ScenarioError, TemperatureSpec};

#[test]
fn every_shipped_scenario_parses() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut count = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let load = LoadFile::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(load.t_end.is_some_and(|t| t > 0.0), "{}", path.display());
            count += 1;
        }
    }
    assert!(count >= 3, "only {count} scenario files");
}

#[test]
fn environment_files_are_accepted_as_load_files() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/mode_convection.toml");
    let load = LoadFile::from_file(&path).unwrap();
    assert!(matches!(load.temperature, TemperatureSpec::Environment(_)));
    assert_eq!(load.t_end, Some(15054.0));
}

#[test]
fn load_file_errors_name_file_line_and_key() {
    let p = Path::new("scenarios/bad_load.toml");
    let e = LoadFile::from_toml_str(
        "t_end = 1\n[temperature]\nuniform = \"ramp:rate=1\"\nspeed = 3\n",
        p,
    )
    .unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with("scenarios/bad_load.toml:4:1") && msg.contains("speed"),
        "{msg}"
    );
    let e = LoadFile::from_toml_str("[temperature]\nuniform = \"ramp:rat=1\"\n", p).unwrap_err();
    assert!(e.to_string().contains("temperature.uniform"), "{e}");
    let e = LoadFile::from_toml_str(
        "[temperature]\nuniform = \"ramp:rate=1\"\n[run]\ndt = 0\n",
        p,
    )
    .unwrap_err();
    assert!(
        matches!(e, ScenarioError::OutOfRange { .. }) && e.to_string().contains("run.dt"),
        "{e}"
    );
    let e = LoadFile::from_toml_str("[temperature]\n", p).unwrap_err();
    assert!(e.to_string().contains("uniform"), "{e}");
}
