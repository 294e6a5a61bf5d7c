//! `creak compare` on a seat: the rapier scene against the seat's rotational creak element
//! (`reduce_seat`), on the seat strut of `tests/seat_support` (a 1 m aluminium strut,
//! d 20 mm, clamped at its tip, moment-connected to the ball node of a seat whose socket
//! is clamped or sits on a torsion post) under a through-section difference growing at
//! 10 K/s, fixed limits Ms 1 N m, Mk 0.8 N m, undamped, dt 2e-5 s with 4 substeps.
//!
//! What holds: the first breakaway, on the seat's moment demand, within 0.5 % (the scene's
//! strut subdivided into 16 segments: with 4 the chain's end stiffness is 2.9 % low), the
//! element's units and kind in `compare.json`, both runs slipping in the same direction.
//! What does not (not asserted; `docs/seats.md`): the steps. The single-mode element
//! overshoots to about twice the static step, the scene's distributed strut re-sticks after
//! a burst of short partial slips (35 slips against the element's 7 in 0.6 s).

mod seat_support;

use std::path::Path;
use std::process::Command;

/// The closed-form stuck moment per kelvin of through-section difference at a clamped
/// socket: `E I alpha / d` (the strut's free curvature, fully restrained), N m/K.
fn moment_per_kelvin() -> f64 {
    let i = std::f64::consts::PI * 0.02_f64.powi(4) / 64.0;
    6.9e10 * i * 2.36e-5 / 0.02
}

/// The seat strut with `seat` and `mount`, its strut in 16 segments.
fn urdf(seat: &str, mount: &str) -> String {
    seat_support::strut_in_seat_with(seat, mount)
        .replace(r#"length="1" segments="4""#, r#"length="1" segments="16""#)
}

const LOAD: &str = r#"title = "seat strut, through-section difference 10 K/s"
t_end = 0.2
[temperature]
uniform = "ramp:rate=0"
[temperature.gradients.strut]
direction = [0.0, 0.0, 1.0]
difference = "ramp:rate=10"
[run]
dt = 2e-5
substeps = 4
"#;

fn compare(dir: &Path, urdf_text: &str) -> serde_json::Value {
    let (file, load) = (dir.join("seat.urdf"), dir.join("load.toml"));
    std::fs::write(&file, urdf_text).unwrap();
    std::fs::write(&load, LOAD).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .arg("compare")
        .arg(&file)
        .arg("--load")
        .arg(&load)
        .args(["--joint", "seat", "--json", "--quiet", "--out"])
        .arg(dir.join("cmp"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("cmp").join("compare.png").exists());
    serde_json::from_slice(&out.stdout).unwrap()
}

/// The first breakaways of both runs, the first-slip error and the directions.
fn first_slips(label: &str, v: &serde_json::Value) -> (f64, f64) {
    let e = &v["errors"];
    println!(
        "{label}: setup {}, element {}, errors {e}",
        v["setup"], v["element"]
    );
    let first = e["first_slip_rel"].as_f64().unwrap();
    assert!(first < 0.005, "{label}: first slip {first}");
    let t = |side: &str| v[side]["slips"][0]["t_s"].as_f64().unwrap();
    let dir = |side: &str| v[side]["slips"][0]["direction"].as_f64().unwrap();
    assert_eq!(dir("rapier"), dir("rom"), "{label}");
    (t("rapier"), t("rom"))
}

#[test]
fn a_pin_seat_at_a_clamped_socket_breaks_away_with_its_single_dof_element() {
    let dir = tempfile::tempdir().unwrap();
    let seat = r#"<creak:friction seat="pin" static_moment="1.0" kinetic_ratio="0.8"/>"#;
    let v = compare(dir.path(), &urdf(seat, seat_support::CLAMPED_SOCKET));
    let s = &v["element"]["seat"];
    assert_eq!(s["kind"], "pin");
    assert_eq!(s["rigid_socket"], true);
    assert_eq!(s["direction"], serde_json::json!([0.0, 1.0, 0.0]));
    assert_eq!(v["element"]["fs"], 1.0);
    assert_eq!(v["setup"]["rom_element"], "dynamic");
    let (t_rapier, t_rom) = first_slips("clamped pin", &v);
    // The element breaks away where the closed form does: Ms / (E I alpha / d) / rate.
    let t_closed = 1.0 / moment_per_kelvin() / 10.0;
    assert!(
        ((t_rom - t_closed) / t_closed).abs() < 1e-3,
        "{t_rom} vs {t_closed}"
    );
    assert!(((t_rapier - t_closed) / t_closed).abs() < 5e-3);
    // The notes name the units and the rigid socket's stand-in.
    let notes = v["notes"].to_string();
    assert!(
        notes.contains("N m/rad") && notes.contains("held rigidly"),
        "{notes}"
    );
}

#[test]
fn a_ball_seat_is_compared_along_its_moment_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let seat = r#"<creak:friction seat="ball" static_moment="1.0" kinetic_ratio="0.8"/>"#;
    let v = compare(dir.path(), &urdf(seat, seat_support::CLAMPED_SOCKET));
    assert_eq!(v["element"]["seat"]["kind"], "ball");
    // The gradient across z bends the strut about y.
    assert_eq!(
        v["element"]["seat"]["direction"],
        serde_json::json!([0.0, 1.0, 0.0])
    );
    first_slips("clamped ball", &v);
    let warnings = v["warnings"].to_string();
    assert!(warnings.contains("slides along d"), "{warnings}");
}

#[test]
fn a_pin_seat_on_a_torsion_post_is_a_two_dof_element() {
    let dir = tempfile::tempdir().unwrap();
    let seat = r#"<creak:friction seat="pin" static_moment="0.3" kinetic_ratio="0.8"/>"#;
    let v = compare(dir.path(), &urdf(seat, &seat_support::torsion_post(8)));
    let e = &v["element"];
    assert_eq!(e["seat"]["rigid_socket"], false);
    // k1 the post's torsion G J / L_p (reduce_seat's test checks it to 1e-6).
    let j = std::f64::consts::PI * 0.02_f64.powi(4) / 32.0;
    let k1 = 6.9e10 / (2.0 * 1.33) * j / 0.5;
    let rel = (e["k1"].as_f64().unwrap() - k1).abs() / k1;
    assert!(rel < 1e-6, "k1 {} vs {k1}", e["k1"]);
    first_slips("post pin", &v);
}
