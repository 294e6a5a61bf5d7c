//! `[[sensors]]` and `[analyser]` in load files: parsing, merging with the structure
//! file's sensors by name, and an error naming file, line, column and key for each
//! kind of mistake.

use std::path::{Path, PathBuf};

use thermal_creak::instruments::TriggerSource;
use thermal_creak::scenario::{LoadFile, ScenarioError};
use thermal_creak::structure::SensorKind;
use thermal_creak::structure::{SensorTarget, Structure};

const HEAD: &str = "t_end = 1\n[temperature]\nuniform = \"ramp:rate=1\"\n";

fn path() -> &'static Path {
    Path::new("scenarios/sensors.toml")
}

fn element() -> Structure {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    thermal_creak::urdf::load_file(root.join("urdf/creak_element.urdf")).unwrap()
}

/// The creak element with one accelerometer declared in the URDF.
fn element_with_urdf_sensor() -> Structure {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("urdf/creak_element.urdf")).unwrap();
    let from =
        "<creak:fitting mass=\"1\" group=\"fitting\"/>\n  </link>\n\n  <link name=\"slider\">";
    assert!(text.contains(from));
    let text = text.replacen(
        from,
        "<creak:fitting mass=\"1\" group=\"fitting\"/>\n    <creak:accelerometer name=\"a_pin\" direction=\"1 0 0\" band=\"5 8000\"/>\n  </link>\n\n  <link name=\"slider\">",
        1,
    );
    thermal_creak::urdf::load_str(&text, "element.urdf").unwrap()
}

fn parse(body: &str) -> Result<LoadFile, ScenarioError> {
    LoadFile::from_toml_str(&format!("{HEAD}{body}"), path())
}

/// 1-based (line, column) of the first `needle` in the full text.
fn pos(body: &str, needle: &str) -> (usize, usize) {
    let text = format!("{HEAD}{body}");
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the text"));
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// The error must be a positioned parse error at `needle`, naming `key`.
fn expect_error(e: ScenarioError, body: &str, needle: &str, key: &str) {
    let msg = e.to_string();
    match e {
        ScenarioError::Parse {
            path: p,
            line,
            column,
            message,
        } => {
            assert_eq!(p, path());
            assert_eq!((line, column), pos(body, needle), "{msg}");
            assert!(message.contains(key), "{msg} should name `{key}`");
            assert!(
                msg.starts_with(&format!("scenarios/sensors.toml:{line}:{column}:")),
                "{msg}"
            );
        }
        other => panic!("expected a positioned error, got {other:?}"),
    }
}

const ACCEL: &str = "[[sensors]]\nname = \"a1\"\nkind = \"accelerometer\"\nlink = \"slider\"\ndirection = [1.0, 0.0, 0.0]\nband = [5.0, 8000.0]\n";

#[test]
fn sensors_and_analyser_parse() {
    let body = format!(
        "{ACCEL}[[sensors]]\nname = \"sg\"\nkind = \"strain_gauge\"\nlink = \"k1_bar\"\nfilter_order = 4\nnoise_rms = 1e-7\n[analyser]\nsample_rate = 256000.0\nrecord_points = 2048\npre_trigger = 0.2\nthreshold = 1.5\nsource = \"sg\"\nmax_records = 7\n"
    );
    let f = parse(&body).unwrap();
    assert_eq!(f.sensors.len(), 2);
    assert!(matches!(
        &f.sensors[0].spec.kind,
        SensorKind::Accelerometer { link, at: None, direction } if link == "slider" && *direction == [1.0, 0.0, 0.0]
    ));
    assert_eq!(f.sensors[0].spec.band, Some([5.0, 8000.0]));
    assert_eq!(f.sensors[1].spec.filter_order, Some(4));
    assert_eq!(f.sensors[1].spec.noise_rms, 1e-7);
    let a = f.analyser.as_ref().unwrap();
    assert_eq!(a.config.sample_rate, 256_000.0);
    assert_eq!(a.config.record_points, 2048);
    assert_eq!(a.config.pre_trigger, 0.2);
    assert_eq!(a.config.threshold, 1.5);
    assert_eq!(a.config.max_records, 7);
    assert_eq!(a.source.as_deref(), Some("sg"));
    let s = element();
    let inst = f.instrumentation(&s).unwrap();
    assert_eq!(inst.sensors.len(), 2);
    assert_eq!(inst.analyser.source, TriggerSource::Channel(1));
    assert_eq!(
        inst.sensors[1].target,
        SensorTarget::Member(s.member_by_name("k1_bar").unwrap())
    );
    // Without [analyser]: the defaults (51.2 kHz, 4096 points, 10 %, any accelerometer).
    let inst = parse(ACCEL).unwrap().instrumentation(&s).unwrap();
    assert_eq!(inst.analyser.sample_rate, 51_200.0);
    assert_eq!(inst.analyser.record_points, 4096);
    assert_eq!(inst.analyser.source, TriggerSource::Any);
}

#[test]
fn run_file_sensors_add_to_and_replace_the_structure_files() {
    let s = element_with_urdf_sensor();
    assert_eq!(s.sensors().len(), 1);
    // No [[sensors]]: the URDF's.
    let inst = parse("").unwrap().instrumentation(&s).unwrap();
    assert_eq!(inst.sensors.len(), 1);
    assert_eq!(inst.sensors[0].spec.band, Some([5.0, 8000.0]));
    // Same name: replaced in place (the URDF's order); new name: appended.
    let body = "[[sensors]]\nname = \"a_pin\"\nkind = \"accelerometer\"\nlink = \"pin\"\ndirection = [0.0, 1.0, 0.0]\n[[sensors]]\nname = \"tc\"\nkind = \"thermocouple\"\nlink = \"pin\"\n";
    let inst = parse(body).unwrap().instrumentation(&s).unwrap();
    let names: Vec<&str> = inst.sensors.iter().map(|x| x.name()).collect();
    assert_eq!(names, ["a_pin", "tc"]);
    assert_eq!(inst.sensors[0].spec.band, None);
    assert_eq!(inst.sensors[0].direction, Some([0.0, 1.0, 0.0]));
}

#[test]
fn parse_errors_name_line_column_and_key() {
    // Unknown kind.
    let body = ACCEL.replace("\"accelerometer\"", "\"seismometer\"");
    expect_error(
        parse(&body).unwrap_err(),
        &body,
        "\"seismometer\"",
        "sensors[0].kind",
    );
    // A direction on a strain gauge.
    let body = ACCEL.replace("\"accelerometer\"", "\"strain_gauge\"");
    expect_error(
        parse(&body).unwrap_err(),
        &body,
        "[1.0, 0.0, 0.0]",
        "sensors[0].direction",
    );
    // A missing direction.
    let body = ACCEL.replace("direction = [1.0, 0.0, 0.0]\n", "");
    expect_error(
        parse(&body).unwrap_err(),
        &body,
        "\"accelerometer\"",
        "sensors[0].direction",
    );
    // A zero direction.
    let body = ACCEL.replace("[1.0, 0.0, 0.0]", "[0.0, 0.0, 0.0]");
    expect_error(
        parse(&body).unwrap_err(),
        &body,
        "[0.0, 0.0, 0.0]",
        "sensors[0].direction",
    );
    // A band upside down.
    let body = ACCEL.replace("[5.0, 8000.0]", "[8000.0, 5.0]");
    expect_error(
        parse(&body).unwrap_err(),
        &body,
        "[8000.0, 5.0]",
        "sensors[0].band",
    );
    // `at` out of [0, 1].
    let body = format!("{ACCEL}at = 1.5\n");
    expect_error(parse(&body).unwrap_err(), &body, "1.5", "sensors[0].at");
    // Filter order out of range.
    let body = format!("{ACCEL}filter_order = 0\n");
    expect_error(
        parse(&body).unwrap_err(),
        &body,
        "0\n",
        "sensors[0].filter_order",
    );
    // Negative noise.
    let body = format!("{ACCEL}noise_rms = -0.5\n");
    expect_error(
        parse(&body).unwrap_err(),
        &body,
        "-0.5",
        "sensors[0].noise_rms",
    );
    // A bad name.
    let body = ACCEL.replace("\"a1\"", "\"a 1\"");
    expect_error(
        parse(&body).unwrap_err(),
        &body,
        "\"a 1\"",
        "sensors[0].name",
    );
    // Twice the same name.
    let body = format!("{ACCEL}{ACCEL}");
    let second = ACCEL.len() + ACCEL.find("\"a1\"").unwrap();
    let e = parse(&body).unwrap_err();
    let text = format!("{HEAD}{body}");
    let at = HEAD.len() + second;
    let line = text[..at].matches('\n').count() + 1;
    assert!(
        matches!(&e, ScenarioError::Parse { line: l, message, .. } if *l == line && message.contains("sensors[1].name") && message.contains("twice")),
        "{e}"
    );
    // An unknown key (serde's own message, positioned).
    let body = format!("{ACCEL}colour = \"red\"\n");
    let e = parse(&body).unwrap_err();
    assert!(
        matches!(&e, ScenarioError::Parse { line, .. } if *line == pos(&body, "colour").0)
            && e.to_string().contains("colour"),
        "{e}"
    );
}

#[test]
fn analyser_errors_name_line_column_and_key() {
    for (table, key) in [
        ("sample_rate = -5.0", "analyser.sample_rate"),
        ("record_points = 1", "analyser.record_points"),
        ("pre_trigger = 1.0", "analyser.pre_trigger"),
        ("threshold = 0.0", "analyser.threshold"),
        ("max_records = -1", "analyser.max_records"),
    ] {
        let body = format!("{ACCEL}[analyser]\n{table}\n");
        // The value, on the line after `[analyser]`.
        let line = pos(&body, "[analyser]").0 + 1;
        let column = table.find('=').unwrap() + 3;
        match &parse(&body).unwrap_err() {
            e @ ScenarioError::Parse {
                line: l,
                column: c,
                message,
                ..
            } => {
                assert_eq!((*l, *c), (line, column), "{e}");
                assert!(message.contains(key), "{e}");
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn structure_errors_name_line_column_and_key() {
    let s = element();
    // A link the structure does not have.
    let body = ACCEL.replace("\"slider\"", "\"slidr\"");
    let e = parse(&body).unwrap().instrumentation(&s).unwrap_err();
    expect_error(e, &body, "\"slidr\"", "sensors[0].link");
    // A strain gauge on a node.
    let body = "[[sensors]]\nname = \"sg\"\nkind = \"strain_gauge\"\nlink = \"pin\"\n";
    let e = parse(body).unwrap().instrumentation(&s).unwrap_err();
    expect_error(e, body, "\"pin\"", "sensors[0].link");
    // `at` on a node.
    let body = format!("{ACCEL}at = 0.5\n");
    let e = parse(&body).unwrap().instrumentation(&s).unwrap_err();
    expect_error(e, &body, "0.5", "sensors[0].at");
    // A trigger source that is no sensor.
    let body = format!("{ACCEL}[analyser]\nsource = \"a2\"\n");
    let e = parse(&body).unwrap().instrumentation(&s).unwrap_err();
    expect_error(e, &body, "\"a2\"", "analyser.source");
}

#[test]
fn environment_files_refuse_sensors() {
    // Environment files are read by the thermal solver, which knows no sensors: put them
    // in a load file that names the environment (`temperature.environment`).
    let text = "duration = 10.0\n[initial]\ntemperature_c = 20.0\n[[sensors]]\nname = \"a\"\n";
    let e = LoadFile::from_toml_str(text, path()).unwrap_err();
    assert!(e.to_string().contains("sensors"), "{e}");
}
