//! Sun-driven through-section differences of frame members (`thermal::SectionGradients`)
//! against the first-harmonic closed forms of a solid rod and a thin tube, their lag, the
//! eclipse, and `creak margins` with and without them.

use std::process::Command;

use thermal_creak::thermal::{
    network_from_structure, Environment, SectionGradients, ThermalSolver, STEFAN_BOLTZMANN,
};
use thermal_creak::urdf::load_str;

const ABS: f64 = 0.8;
const EPS: f64 = 0.5;
const FLUX: f64 = 1350.0;
const K: f64 = 2.0;

/// One 1 m frame strut along x between two clamped nodes; `section` its bending section
/// attributes, `thermal_d` the thermal slot's diameter.
fn strut(section: &str, thermal_d: f64) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="lit_strut" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15" boundary="supported"/>
  <link name="a"/>
  <link name="strut">
    <creak:member group="strut" frame="true" youngs_modulus="6.9e10" {section} cte="2.36e-5" density="2700" length="1" segments="2"/>
    <creak:thermal specific_heat="900" transverse_conductivity="{K}" absorptivity="{ABS}" emissivity="{EPS}" diameter="{thermal_d}"/>
  </link>
  <link name="b"/>
  <joint name="a_to_strut" type="fixed"><parent link="a"/><child link="strut"/></joint>
  <joint name="strut_to_b" type="fixed"><origin xyz="1 0 0"/><parent link="strut"/><child link="b"/></joint>
  <creak:support ref="a" fix="xyz" fix_rotation="xyz"/>
  <creak:support ref="b" fix="xyz" fix_rotation="xyz"/>
</robot>
"#
    )
}

/// Deep space, the sun 30 deg off the strut's axis in the x-z plane from `sunrise`
/// (from a steady state at t = 0 when `sunrise` is 0, else from -50 degC).
fn env(sunrise: f64, duration: f64) -> Environment {
    let initial = if sunrise == 0.0 {
        "steady = true"
    } else {
        "temperature_c = -50.0"
    };
    let (s, c) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    Environment::from_toml_str(
        &format!(
            "title = \"lit\"\nduration = {duration}\n[initial]\n{initial}\n[solver]\ndt = 0.5\n[radiation]\nsink_c = -273.15\n[solar]\nflux = {FLUX}\ndirection = [{c}, 0.0, {s}]\nsunrise = {sunrise}\npenumbra = 0.0\n"
        ),
        std::path::Path::new("lit.toml"),
    )
    .unwrap()
}

/// The gradient history of `urdf` in `env` and the strut's temperature at the end.
fn gradients(urdf: &str, env: &Environment) -> (thermal_creak::thermal::GradientHistory, f64) {
    let s = load_str(urdf, "lit.urdf").unwrap();
    let (network, map) = network_from_structure(&s, Some(env)).unwrap();
    let solution = ThermalSolver::new(&network, env).unwrap().solve().unwrap();
    let model = SectionGradients::new(&s, &network, &map, env);
    assert!(model.skipped().is_empty(), "{:?}", model.skipped());
    let last = solution.times().len() - 1;
    let t_end = solution.temperatures_at_step(last)[map.members[0].unwrap()];
    (model.history(env, &solution), t_end)
}

fn h_rad(t: f64) -> f64 {
    4.0 * EPS * STEFAN_BOLTZMANN * t.powi(3)
}

#[test]
fn a_solid_rod_in_the_sun_settles_to_q0_r_over_k_plus_h_r() {
    let d = 0.02;
    let env = env(0.0, 10.0);
    let (g, t) = gradients(&strut(&format!(r#"diameter="{d}""#), d), &env);
    let r = d / 2.0;
    let q0 = ABS * FLUX * 30f64.to_radians().sin();
    let closed = q0 * r / (K + h_rad(t) * r);
    let last = g.values.last().unwrap()[0];
    // Steady from the start (the strut's temperature too).
    assert!(
        (last.norm() - closed).abs() < 1e-9 * closed,
        "{} vs {closed}",
        last.norm()
    );
    // Towards the sun's component normal to the axis (+z).
    assert!(
        last.x.abs() < 1e-12 && last.y.abs() < 1e-12 && last.z > 0.0,
        "{last:?}"
    );
}

#[test]
fn a_thin_tube_settles_to_q0_r2_over_kt_plus_h_r2() {
    let (od, wall) = (0.03, 0.001);
    let env = env(0.0, 10.0);
    let (g, t) = gradients(
        &strut(&format!(r#"outer_diameter="{od}" wall="{wall}""#), od),
        &env,
    );
    let r = (od - wall) / 2.0;
    let q0 = ABS * FLUX * 30f64.to_radians().sin();
    let closed = q0 * r * r / (K * wall + h_rad(t) * r * r);
    let last = g.values.last().unwrap()[0].norm();
    assert!((last - closed).abs() < 1e-9 * closed, "{last} vs {closed}");
}

#[test]
fn the_difference_lags_the_sunrise_with_its_section_time_constant_and_is_zero_in_eclipse() {
    let d = 0.02;
    let env = env(100.0, 160.0);
    let (g, _) = gradients(&strut(&format!(r#"diameter="{d}""#), d), &env);
    // Shadow until 100 s: nothing.
    assert!(g.at(99.0)[0].norm() == 0.0);
    // 30 s after sunrise, about 1 - 1/e of the way (the steady value moves with the
    // strut's warming: compare with the steady value at that time).
    let r = d / 2.0;
    let tau = 2700.0 * 900.0 * r * r / (4.0 * (K + h_rad(223.0) * r));
    let at = |t: f64| g.at(t)[0].norm();
    let frac = at(100.0 + tau) / at(160.0);
    assert!(
        frac > 0.55 && frac < 0.75,
        "{frac} after one time constant ({tau} s)"
    );
    assert!(at(130.0) < at(160.0));
}

#[test]
fn creak_margins_includes_the_gradients_unless_told_not_to() {
    let bin = env!("CARGO_BIN_EXE_creak");
    let run = |extra: &[&str]| {
        let out = Command::new(bin)
            .args([
                "margins",
                "urdf/ipex_seats.urdf",
                "--env",
                "scenarios/ipex_sunrise.toml",
                "--every",
                "50",
                "--json",
            ])
            .args(extra)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let with = run(&[]);
    let without = run(&["--no-gradients"]);
    let g = with["max_gradient_k"].as_f64().unwrap();
    // Graphite longerons (k 1 W/m K across, d 11.6 mm) 45 deg off the sun: about 5 K.
    assert!(g > 3.0 && g < 8.0, "{g}");
    assert!(without["max_gradient_k"].is_null());
    let ratio = |v: &serde_json::Value, j: &str| {
        v["joints"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["joint"] == j)
            .unwrap()["max_ratio"]
            .as_f64()
            .unwrap()
    };
    // The gradients change the seats' moments (not by a round-off).
    let (a, b) = (
        ratio(&with, "bay1_c1_f1_ball"),
        ratio(&without, "bay1_c1_f1_ball"),
    );
    assert!((a - b).abs() > 0.05 * b, "{a} vs {b}");
}

/// A load file for the shipped pinned strut with a prescribed difference on its group.
fn strut_load(gradient: &str) -> String {
    format!("t_end = 10.0\n[temperature]\nuniform = \"ramp:rate=1\"\n{gradient}")
}

fn load_file(text: &str) -> Result<thermal_creak::scenario::LoadFile, String> {
    thermal_creak::scenario::LoadFile::from_toml_str(text, std::path::Path::new("grad.toml"))
        .map_err(|e| e.to_string())
}

fn structure(path: &str) -> thermal_creak::structure::Structure {
    thermal_creak::urdf::load_file(std::path::Path::new(path)).unwrap()
}

#[test]
fn a_load_file_prescribes_a_difference_per_group_of_frame_members() {
    use thermal_creak::scenario::TemperatureField;
    let text = strut_load(
        "[temperature.gradients.strut]\ndirection = [0.0, 0.0, 2.0]\ndifference = \"ramp:rate=0.5\"\n",
    );
    let load = load_file(&text).unwrap();
    let s = structure("urdf/strut_pinned.urdf");
    let field = TemperatureField::new(&s, &load, None).unwrap();
    assert!(field.has_gradients());
    let mut g = Vec::new();
    field.member_gradients(4.0, s.members().len(), &mut g);
    // 0.5 K/s for 4 s towards +z (the direction normalised).
    assert_eq!(g.len(), 1);
    assert!(
        (g[0].z - 2.0).abs() < 1e-12 && g[0].x == 0.0 && g[0].y == 0.0,
        "{:?}",
        g[0]
    );
    // Without the table: none.
    let plain = TemperatureField::new(&s, &load_file(&strut_load("")).unwrap(), None).unwrap();
    assert!(!plain.has_gradients());
}

#[test]
fn a_gradient_on_no_frame_member_or_a_zero_direction_is_refused_with_its_place() {
    use thermal_creak::scenario::TemperatureField;
    let zero = strut_load(
        "[temperature.gradients.strut]\ndirection = [0.0, 0.0, 0.0]\ndifference = \"ramp:rate=0.5\"\n",
    );
    let err = load_file(&zero).unwrap_err();
    assert!(err.starts_with("grad.toml:4:"), "{err}");
    assert!(err.contains("non-zero"), "{err}");
    let bad_spec = strut_load(
        "[temperature.gradients.strut]\ndirection = [0.0, 0.0, 1.0]\ndifference = \"ramp:rat=0.5\"\n",
    );
    let err = load_file(&bad_spec).unwrap_err();
    assert!(err.starts_with("grad.toml:6:"), "{err}");
    // The slip joint's members are axial: a difference would bend nothing.
    let axial = strut_load(
        "[temperature.gradients.aluminum]\ndirection = [0.0, 0.0, 1.0]\ndifference = \"ramp:rate=0.5\"\n",
    );
    let s = structure("urdf/slip_joint.urdf");
    let err = TemperatureField::new(&s, &load_file(&axial).unwrap(), None)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("temperature.gradients.aluminum") && err.contains("no frame members"),
        "{err}"
    );
    let unknown = strut_load(
        "[temperature.gradients.nope]\ndirection = [0.0, 0.0, 1.0]\ndifference = \"ramp:rate=0.5\"\n",
    );
    let err = TemperatureField::new(
        &structure("urdf/strut_pinned.urdf"),
        &load_file(&unknown).unwrap(),
        None,
    )
    .unwrap_err()
    .to_string();
    assert!(
        err.contains("no such group") && err.contains("strut"),
        "{err}"
    );
}

#[test]
fn a_load_file_gradient_breaks_a_ball_seat_away_in_the_scene_when_the_closed_form_says() {
    // tests/fixtures/ball_seat_strut.urdf warmed 10 K (N = E A alpha dT = 5115.8 N) and bent
    // by a difference growing at 40 K/s: M = E I alpha g / d reaches mu_s N r at g = 8 K.
    let dir = tempfile::tempdir().unwrap();
    let load = dir.path().join("grad.toml");
    std::fs::write(
        &load,
        "t_end = 0.25\n[temperature]\nuniform = \"ramp:rate=0,offset=10\"\n[temperature.gradients.strut]\ndirection = [0.0, 0.0, 1.0]\ndifference = \"ramp:rate=40\"\n[run]\ndt = 2e-5\nsubsteps = 4\n",
    )
    .unwrap();
    let out = dir.path().join("run");
    let status = Command::new(env!("CARGO_BIN_EXE_creak"))
        .args(["run", "tests/fixtures/ball_seat_strut.urdf", "--load"])
        .arg(&load)
        .args(["--integrator", "fixed", "--quiet", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let events: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("events.json")).unwrap()).unwrap();
    let first = &events.as_array().unwrap()[0];
    assert_eq!(first["kind"], "ball");
    let t = first["t_s"].as_f64().unwrap();
    assert!((t - 0.2).abs() < 0.005 * 0.2, "breakaway at {t} s");
    let limit = 0.2 * 6.9e10 * std::f64::consts::PI * 1e-4 * 2.36e-5 * 10.0 * 0.005;
    let m = first["force_before_n"].as_f64().unwrap();
    assert!((m - limit).abs() < 0.005 * limit, "{m} vs {limit}");
}
