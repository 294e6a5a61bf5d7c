//! `reduce_seat`: a seat reduced to a rotational creak element, against the closed forms of
//! a clamped strut in a seat (the slider's stiffness 4 E I / L, a clamped socket rigid, a
//! socket on a torsion post G J / L_p) and against `fe`'s stuck moment; `creak reduce` on a
//! shipped seat.

mod seat_support;

use std::process::Command;

use nalgebra::Vector3;
use thermal_creak::fe::ThermalLoad;
use thermal_creak::reduce::reduce_seat;
use thermal_creak::structure::{FrictionJointId, Structure};
use thermal_creak::urdf::load_str;

const E: f64 = 6.9e10;
const NU: f64 = 0.33;
const D: f64 = 0.02;
const CTE: f64 = 2.36e-5;
const L: f64 = 1.0;
const POST: f64 = 0.5;

/// The seat fixture (`tests/seat_support`) with `seat`; `post`: the socket sits on a
/// 0.5 m post along -y clamped at its foot (translations of the socket held, its rotation
/// free: only the post's torsion resists the seat's moment about y); otherwise the socket
/// is clamped.
fn strut_in_seat(seat: &str, post: bool) -> String {
    if post {
        seat_support::strut_in_seat_with(seat, &seat_support::torsion_post(2))
    } else {
        seat_support::strut_in_seat_with(seat, seat_support::CLAMPED_SOCKET)
    }
}

const BALL: &str =
    r#"<creak:friction seat="ball" mu_static="0.2" mu_kinetic="0.16" radius="0.005"/>"#;
const PIN: &str =
    r#"<creak:friction seat="pin" mu_static="0.2" mu_kinetic="0.16" radius="0.005"/>"#;

fn second_moment() -> f64 {
    std::f64::consts::PI * D.powi(4) / 64.0
}

/// A mean rise `dt` and a through-section difference `grad` across global z on the strut
/// (the post, when there is one, gets nothing).
fn load(s: &Structure, dt: f64, grad: f64) -> ThermalLoad {
    let n = s.members().len();
    let strut = s.members().iter().position(|m| m.group == "strut").unwrap();
    let mut temps = vec![293.15; n];
    temps[strut] += dt;
    let mut l = ThermalLoad::from_temperatures(s, &temps, &[]).unwrap();
    l.gradients = vec![Vector3::zeros(); n];
    l.gradients[strut] = Vector3::new(0.0, 0.0, grad);
    l
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn a_ball_seat_at_a_clamped_socket_reduces_to_the_strut_end_stiffness() {
    let s = load_str(&strut_in_seat(BALL, false), "seat.urdf").unwrap();
    let r = reduce_seat(&s, FrictionJointId(0), Some(&load(&s, 10.0, 5.0))).unwrap();
    // The slider: a strut clamped at its far end, turned at the seat: 4 E I / L.
    let k2 = 4.0 * E * second_moment() / L;
    assert!(rel(r.k2, k2) < 1e-6, "k2 {} vs {k2}", r.k2);
    assert!(
        r.k1.is_infinite() && r.kappa == 0.0 && r.x1t == 0.0,
        "{r:?}"
    );
    assert!(r.m1.is_nan());
    // The gradient bends the strut about y: the stuck seat carries E I alpha dT / d, the
    // free end (propped cantilever under a free curvature) turns by kappa L / 4.
    let kappa = CTE * 5.0 / D;
    let m = E * second_moment() * kappa;
    assert!(rel(r.fe_moment.abs(), m) < 1e-5, "{} vs {m}", r.fe_moment);
    // Equal up to the tie's compliance (1 / SEAT_PENALTY of the strut's end stiffness).
    assert!(rel(r.element_moment, r.fe_moment) < 1e-6);
    assert!(rel(r.x2t.abs(), kappa * L / 4.0) < 1e-5, "{}", r.x2t);
    // The slip direction is the moment's (about y); the normal load the strut's
    // compression under the rise (E A alpha dT per load), none at T_ref.
    assert!(r.direction[1].abs() > 1.0 - 1e-9, "{:?}", r.direction);
    let area = std::f64::consts::PI * D * D / 4.0;
    assert!(rel(r.normal_load_per_load, E * area * CTE * 10.0) < 1e-6);
    assert_eq!(r.normal_load, 0.0);
    // Rayleigh-Ritz of the unit-slip shape, the cubic w = x (1 - x/L)^2 that the
    // consistent mass integrates exactly: rho A L^3 / 105.
    let m2 = 2700.0 * area * L.powi(3) / 105.0;
    assert!(rel(r.m2, m2) < 1e-6, "m2 {} vs {m2}", r.m2);
}

#[test]
fn a_pin_seat_on_a_torsion_post_splits_into_post_torsion_and_strut_bending() {
    let s = load_str(&strut_in_seat(PIN, true), "post.urdf").unwrap();
    let r = reduce_seat(&s, FrictionJointId(0), Some(&load(&s, 10.0, 5.0))).unwrap();
    let g = E / (2.0 * (1.0 + NU));
    let k1 = g * 2.0 * second_moment() / POST;
    let k2 = 4.0 * E * second_moment() / L;
    assert!(rel(r.k1, k1) < 1e-6, "k1 {} vs {k1}", r.k1);
    assert!(rel(r.k2, k2) < 1e-6, "k2 {} vs {k2}", r.k2);
    assert!(rel(r.k_series, k1 * k2 / (k1 + k2)) < 1e-6);
    assert!(rel(r.kappa, k2 / k1) < 1e-6);
    // The pin's axis is the slip direction.
    assert_eq!(r.direction, [0.0, 1.0, 0.0]);
    // Stuck, the seat carries the series share of the freed end's rotation.
    // Equal up to the tie's compliance (1 / SEAT_PENALTY of the strut's end stiffness).
    assert!(rel(r.element_moment, r.fe_moment) < 1e-6);
    let kappa = CTE * 5.0 / D;
    let m = k1 * k2 / (k1 + k2) * kappa * L / 4.0;
    assert!(rel(r.fe_moment.abs(), m) < 1e-5, "{} vs {m}", r.fe_moment);
    // The post twists linearly from its foot: rho J L_p / 3 (linear torsion shapes are
    // exact); the strut as at a clamped socket.
    let m1 = 2700.0 * 2.0 * second_moment() * POST / 3.0;
    assert!(rel(r.m1, m1) < 1e-6, "m1 {} vs {m1}", r.m1);
    let m2 = 2700.0 * std::f64::consts::PI * D * D / 4.0 * L.powi(3) / 105.0;
    assert!(rel(r.m2, m2) < 1e-6, "m2 {} vs {m2}", r.m2);
}

#[test]
fn an_axial_joint_or_a_seat_without_frames_is_refused_with_its_name() {
    let s = load_str(&strut_in_seat(BALL, false), "seat.urdf").unwrap();
    let err = reduce_seat(&s, FrictionJointId(3), None).unwrap_err();
    assert!(err.to_string().contains("does not exist"), "{err}");
    let text = std::fs::read_to_string("urdf/slip_joint.urdf").unwrap();
    let axial = load_str(&text, "slip_joint.urdf").unwrap();
    let err = reduce_seat(&axial, FrictionJointId(0), None).unwrap_err();
    assert!(err.to_string().contains("axial joint"), "{err}");
}

#[test]
fn creak_reduce_prints_a_seat_in_rotational_units() {
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .args([
            "reduce",
            "urdf/ipex_seats.urdf",
            "--joint",
            "bay1_c0_base_ball",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["kind"], "ball");
    assert_eq!(v["units"]["stiffness"], "N m/rad");
    // The base socket is clamped to the host: a rigid pin side.
    assert_eq!(v["k1_rigid"], true);
    let (m_el, m_fe) = (
        v["element_moment"].as_f64().unwrap(),
        v["fe_moment"].as_f64().unwrap(),
    );
    assert!((m_el - m_fe).abs() <= 1e-6 * m_fe.abs(), "{m_el} vs {m_fe}");
    // 1780 N through the seat at T_ref, mu_s 0.2 and r 5 mm: Ms 1.78 N m.
    let ms = v["ms"].as_f64().unwrap();
    assert!((ms - 1.78).abs() < 1e-9, "{ms}");
}
