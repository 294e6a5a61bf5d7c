//! What `docs/urdf-extension.md` calls optional is optional: `<creak:cable>` without
//! `group` is in group `cable`; a member or cable without thermal slots stays at the
//! initial temperature in `creak thermal` (and environment runs), while partial thermal
//! data without `specific_heat` is an error naming the member and the slot.

use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::thermal::{network_from_structure, Environment, ThermalError};

fn creak() -> Command {
    Command::new(env!("CARGO_BIN_EXE_creak"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn mode_text() -> String {
    std::fs::read_to_string(root().join("urdf/mode.urdf")).unwrap()
}

/// The text of the first `<creak:thermal .../>` line after the link `batten_f0_s0`.
fn batten_thermal_line(text: &str) -> String {
    let at = text.find("<link name=\"batten_f0_s0\">").unwrap();
    let rest = &text[at..];
    let start = rest.find("<creak:thermal").unwrap();
    let end = start + rest[start..].find("/>").unwrap() + 2;
    rest[start..end].to_string()
}

#[test]
fn a_cable_without_group_is_in_group_cable() {
    let text = mode_text();
    let first = text.find("<creak:cable group=\"").unwrap();
    let attr_end = first + text[first..].find("\" ").unwrap() + 2;
    let edited = format!("{}<creak:cable {}", &text[..first], &text[attr_end..]);
    let s = thermal_creak::urdf::load_str(&edited, "mode_no_group.urdf")
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.cables()[0].group, "cable");
    let original = thermal_creak::urdf::load_str(&text, "mode.urdf").unwrap();
    assert_ne!(original.cables()[0].group, "cable");
    assert_eq!(s.cables()[1].group, original.cables()[1].group);
    // A member still needs its group, named at its line.
    let m = text.find("<creak:member group=\"").unwrap();
    let attr_end = m + text[m..].find("\" ").unwrap() + 2;
    let edited = format!("{}<creak:member {}", &text[..m], &text[attr_end..]);
    let e = thermal_creak::urdf::load_str(&edited, "mode_no_group.urdf").unwrap_err();
    assert!(e.to_string().contains("group"), "{e}");
}

fn thermal_json(urdf: &Path) -> (serde_json::Value, String) {
    let o = creak()
        .current_dir(root())
        .arg("thermal")
        .arg(urdf)
        .args([
            "--env",
            "scenarios/mode_convection.toml",
            "--at",
            "1200",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (
        serde_json::from_slice(&o.stdout).unwrap(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn a_member_without_thermal_slots_stays_at_the_initial_temperature() {
    let dir = tempfile::tempdir().unwrap();
    let text = mode_text();
    let line = batten_thermal_line(&text);
    let urdf = dir.path().join("mode_bare_batten.urdf");
    std::fs::write(&urdf, text.replacen(&line, "", 1)).unwrap();
    let (v, stderr) = thermal_json(&urdf);
    assert!(
        stderr.contains("batten_f0_s0") && stderr.contains("initial temperature"),
        "{stderr}"
    );
    let members = v["members"].as_array().unwrap();
    let t = |name: &str| {
        members
            .iter()
            .find(|m| m["name"] == name)
            .unwrap_or_else(|| panic!("no {name}"))["temperature_k"]
            .as_f64()
            .unwrap()
    };
    // Initial 23 degC; by 1200 s the chamber air is near -11 degC and the other battens
    // have cooled well below it.
    assert_eq!(t("batten_f0_s0"), 23.0 + 273.15);
    assert!(t("batten_f0_s1") < 273.15 + 10.0, "{}", t("batten_f0_s1"));
}

#[test]
fn partial_thermal_data_without_specific_heat_names_the_member_and_the_slot() {
    let dir = tempfile::tempdir().unwrap();
    let text = mode_text();
    let line = batten_thermal_line(&text);
    let without_cp = line.replace("specific_heat=\"1300\" ", "");
    assert_ne!(line, without_cp);
    let urdf = dir.path().join("mode_partial.urdf");
    std::fs::write(&urdf, text.replacen(&line, &without_cp, 1)).unwrap();
    let o = creak()
        .current_dir(root())
        .arg("thermal")
        .arg(&urdf)
        .args(["--env", "scenarios/mode_convection.toml", "--at", "10"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(
        msg.contains("batten_f0_s0") && msg.contains("specific_heat"),
        "{msg}"
    );
}

#[test]
fn a_steady_start_cannot_hold_a_member_outside_the_network() {
    let text = mode_text();
    let line = batten_thermal_line(&text);
    let s = thermal_creak::urdf::load_str(&text.replacen(&line, "", 1), "m.urdf").unwrap();
    let env = Environment::from_toml_str(
        "duration = 10\n[initial]\nsteady = true\n[convection]\nh = 10.0\nair_c = 20.0\n",
        Path::new("steady.toml"),
    )
    .unwrap();
    let e = network_from_structure(&s, Some(&env)).unwrap_err();
    assert!(
        matches!(&e, ThermalError::MissingProperty { item, slot: "specific_heat", .. } if item == "batten_f0_s0"),
        "{e}"
    );
    // With a uniform start it builds, and the batten keeps that temperature.
    let env = Environment::from_toml_str(
        "duration = 10\n[initial]\ntemperature_c = 5\n[convection]\nh = 10.0\nair_c = 20.0\n",
        Path::new("uniform.toml"),
    )
    .unwrap();
    let (net, map) = network_from_structure(&s, Some(&env)).unwrap();
    let k = s
        .members()
        .iter()
        .position(|m| m.name == "batten_f0_s0")
        .unwrap();
    assert_eq!(map.members[k], None);
    assert_eq!(map.members.iter().filter(|i| i.is_none()).count(), 1);
    assert_eq!(map.held_temperature, Some(5.0 + 273.15));
    let temps = vec![300.0; net.nodes().len()];
    assert_eq!(map.member_temperatures(&temps)[k], 5.0 + 273.15);
    assert_eq!(map.held_items(&s), ["batten_f0_s0"]);
}
