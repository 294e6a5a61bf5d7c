//! Stuck seats in `fe`: the moment a seat carries, its load-dependent limit, the load
//! factor of breakaway, the quasi-static slip (closed forms of a clamped strut), and
//! `creak margins` on the shipped seat structures.

mod seat_support;

use std::process::Command;

use nalgebra::Vector3;
use thermal_creak::fe::{self, StaticsOptions, ThermalLoad};
use thermal_creak::structure::Structure;
use thermal_creak::urdf::load_str;

/// A solid aluminium strut (L 1 m, d 20 mm, 4 segments) clamped at its tip and sitting in
/// a seat at a clamped socket: moment-connected to the ball node, which the seat holds.
fn strut_in_seat(seat: &str) -> String {
    seat_support::strut_in_seat_with(seat, seat_support::CLAMPED_SOCKET)
}

const BALL: &str =
    r#"<creak:friction seat="ball" mu_static="0.2" mu_kinetic="0.16" radius="0.005"/>"#;

const E: f64 = 6.9e10;
const D: f64 = 0.02;
const CTE: f64 = 2.36e-5;

fn area() -> f64 {
    std::f64::consts::PI * D * D / 4.0
}

fn second_moment() -> f64 {
    std::f64::consts::PI * D.powi(4) / 64.0
}

/// Mean rise `dt` (both ends clamped: compression E A alpha dt) and a through-section
/// difference `grad` across global z (both ends clamped: moment E I alpha grad / d).
fn load(s: &Structure, dt: f64, grad: f64) -> ThermalLoad {
    let mut l = ThermalLoad::from_temperatures(s, &[293.15 + dt], &[]).unwrap();
    l.gradients = vec![Vector3::new(0.0, 0.0, grad)];
    l
}

#[test]
fn a_stuck_ball_seat_carries_the_clamped_moment_and_its_limit_follows_the_compression() {
    let s = load_str(&strut_in_seat(BALL), "seat.urdf").unwrap();
    let r = fe::statics(&s, &load(&s, 10.0, 5.0), &StaticsOptions::default()).unwrap();
    let j = &r.joints[0];
    let m_closed = E * second_moment() * CTE * 5.0 / D;
    let n_closed = E * area() * CTE * 10.0;
    let m = j.moment.expect("a seat reports its moment");
    assert!(
        (m.norm() - m_closed).abs() < 1e-5 * m_closed,
        "{} vs {m_closed}",
        m.norm()
    );
    assert!(m.x.abs() < 1e-9 * m_closed, "no torsion: {m:?}");
    let n = j.normal_load.unwrap();
    assert!((n - n_closed).abs() < 1e-6 * n_closed, "{n} vs {n_closed}");
    assert!((j.static_limit - 0.2 * n * 0.005).abs() < 1e-12 * j.static_limit);
    assert!((j.demand - m.norm()).abs() < 1e-15 * m.norm());
    // Cooling puts the strut in tension: the ball lifts and the seat holds nothing.
    let cold = fe::statics(&s, &load(&s, -10.0, 5.0), &StaticsOptions::default()).unwrap();
    assert_eq!(cold.joints[0].static_limit, 0.0);
}

#[test]
fn a_pin_seat_compares_only_the_moment_about_its_axis() {
    let mut parts = [0.0; 2];
    for (k, axis) in ["0 1 0", "0 0 1"].iter().enumerate() {
        let text = strut_in_seat(
            r#"<creak:friction seat="pin" mu_static="0.2" mu_kinetic="0.16" radius="0.005"/>"#,
        )
        .replace(
            r#"<axis xyz="0 1 0"/>"#,
            &format!(r#"<axis xyz="{axis}"/>"#),
        );
        let s = load_str(&text, "pin.urdf").unwrap();
        let r = fe::statics(&s, &load(&s, 10.0, 5.0), &StaticsOptions::default()).unwrap();
        let j = &r.joints[0];
        parts[k] = j.demand;
        assert!(j.demand <= j.moment.unwrap().norm() * (1.0 + 1e-12));
    }
    let m_closed = E * second_moment() * CTE * 5.0 / D;
    let total = (parts[0].powi(2) + parts[1].powi(2)).sqrt();
    assert!((total - m_closed).abs() < 1e-5 * m_closed, "{parts:?}");
    // The gradient across z bends the strut about one section axis only.
    assert!(parts.iter().any(|p| *p < 1e-6 * m_closed), "{parts:?}");
}

#[test]
fn the_slip_factor_is_where_the_demand_meets_the_load_dependent_limit() {
    // With a preload the limit does not scale with the load: the ratio changes with it.
    let text = strut_in_seat(BALL).replace(r#"radius="0.005""#, r#"radius="0.005" preload="5000""#);
    let s = load_str(&text, "seat.urdf").unwrap();
    // Per unit load factor: moment 2.56 N m against a limit growing by 0.51 N m from 5 N m.
    let base = load(&s, 1.0, 4.0);
    let r = fe::statics(&s, &base, &StaticsOptions::default()).unwrap();
    let lambda = r.joints[0]
        .slip_factor
        .expect("the gradient grows the moment");
    assert!(lambda > 1.0, "stuck at the base load: {lambda}");
    let scaled = load(&s, lambda, 4.0 * lambda);
    let at = fe::statics(&s, &scaled, &StaticsOptions::default()).unwrap();
    let j = &at.joints[0];
    assert!(
        (j.demand - j.static_limit).abs() < 1e-6 * j.static_limit,
        "demand {} limit {} at lambda {lambda}",
        j.demand,
        j.static_limit
    );
}

#[test]
fn an_overloaded_seat_slips_against_its_moment_down_to_the_kinetic_limit() {
    let s = load_str(&strut_in_seat(BALL), "seat.urdf").unwrap();
    // Demand E I alpha 10 / d = 6.39 N m over Ms = 0.2 N r = 5.12 N m.
    let l = load(&s, 10.0, 10.0);
    let before = fe::statics(&s, &l, &StaticsOptions::default()).unwrap();
    let m0 = before.joints[0].moment.unwrap();
    let mut opts = StaticsOptions::default();
    let (after, slips) = fe::relax_seats(&s, &l, &mut opts).unwrap();
    assert_eq!(slips.len(), 1);
    let slip = &slips[0];
    let n = before.joints[0].normal_load.unwrap();
    let mk = 0.16 * n * 0.005;
    let j = &after.joints[0];
    // Round-off of the stiff tie (1e7 times the strut's rotational stiffness): ~1e-9.
    assert!((j.demand - mk).abs() < 1e-8 * mk, "{} vs {mk}", j.demand);
    assert!((slip.demand_after - j.demand).abs() < 1e-8 * mk);
    // The far end is clamped: the seat sees 4 E I / L.
    let k = 4.0 * E * second_moment() / 1.0;
    let closed = (m0.norm() - mk) / k;
    assert!(
        (slip.rotation.norm() - closed).abs() < 1e-5 * closed,
        "{} vs {closed}",
        slip.rotation.norm()
    );
    assert!(slip.rotation.dot(&m0) < -0.9999 * slip.rotation.norm() * m0.norm());
    assert!((slip.energy - 0.5 * (m0.norm() - mk) * closed).abs() < 1e-4 * slip.energy);
    // The offsets are kept: the same load again gives no further slip.
    let (_, again) = fe::relax_seats(&s, &l, &mut opts).unwrap();
    assert!(again.is_empty());
}

fn creak(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn margins_of_the_ipex_seats_through_the_first_minute_of_the_sunrise() {
    let out = creak(&[
        "margins",
        "urdf/ipex_seats.urdf",
        "--env",
        "scenarios/ipex_sunrise.toml",
        "--t-end",
        "60",
        "--every",
        "30",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["samples"], 3);
    let joints = v["joints"].as_array().unwrap();
    assert_eq!(joints.len(), 8);
    for j in joints {
        assert_eq!(j["kind"], "ball");
        let r = j["max_ratio"].as_f64().unwrap();
        assert!(r > 0.0 && r < 1.0, "{j}");
        // The longeron preload (1780 N) plus the shadow's cooling.
        let n = j["normal_load_n_at_max"].as_f64().unwrap();
        assert!(n > 1780.0 && n < 3000.0, "{j}");
        assert!(j["first_breakaway_t_s"].is_null());
    }
}

#[test]
fn margins_with_slips_on_a_low_friction_variant() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("urdf/ipex_seats.urdf"),
    )
    .unwrap()
    .replace(
        r#"mu_static="0.2" mu_kinetic="0.18""#,
        r#"mu_static="0.05" mu_kinetic="0.045""#,
    );
    let file = dir.path().join("ipex_low_mu.urdf");
    std::fs::write(&file, text).unwrap();
    let out = creak(&[
        "margins",
        file.to_str().unwrap(),
        "--env",
        "scenarios/ipex_sunrise.toml",
        "--every",
        "10",
        "--slip",
        "--modes",
        "20",
        "--band",
        "0,400",
        "--response-nodes",
        "f1_c0",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let events = v["events"].as_array().unwrap();
    assert!(!events.is_empty());
    for e in events {
        let (b, a, l) = (
            e["demand_before_n_m"].as_f64().unwrap(),
            e["demand_after_n_m"].as_f64().unwrap(),
            e["static_limit_n_m"].as_f64().unwrap(),
        );
        assert!(b >= l && a < b, "{e}");
        // Down to the kinetic limit, mu_k / mu_s = 0.9 of the static one (the normal load
        // barely moves during the slip).
        assert!((a / l - 0.9).abs() < 1e-3, "{e}");
        let modes = e["dominant_modes"].as_array().unwrap();
        assert!(!modes.is_empty());
        assert!(modes
            .iter()
            .all(|m| m["frequency_hz"].as_f64().unwrap() <= 400.0));
    }
}

#[test]
fn margins_rejects_a_bad_sampling_interval() {
    let out = creak(&[
        "margins",
        "urdf/ipex_seats.urdf",
        "--env",
        "scenarios/ipex_sunrise.toml",
        "--every",
        "0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--every"));
}

#[test]
fn margins_keeps_what_it_computed_when_the_truss_goes_slack() {
    // The pin-jointed MODE truss in the chamber's cold: every cable slack at 1560 s and
    // the truss a mechanism. The samples before are reported, then exit 1.
    let out = creak(&[
        "margins",
        "urdf/mode.urdf",
        "--env",
        "scenarios/mode_convection.toml",
        "--t-end",
        "2000",
        "--every",
        "60",
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("stopped after t = 1500 s"), "{err}");
    assert!(err.contains("slack"), "{err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["samples"], 26);
    assert_eq!(v["stopped_at_t_s"], 1500.0);
    assert_eq!(v["joints"].as_array().unwrap().len(), 1);
}
