//! Frame members in the Structure, URDF and the mixed truss/frame `fe::Model`: the shipped
//! struts against Euler-Bernoulli, a through-section gradient on the cantilever, located
//! errors for bad frame input.

use std::f64::consts::PI;

use nalgebra::Vector3;
use thermal_creak::fe::{modes, statics, ModeOptions, Modes, StaticsOptions, ThermalLoad};
use thermal_creak::structure::{EndConnection, StructureError};
use thermal_creak::urdf::{load_file, load_str, LoadErrorKind};

const E: f64 = 6.9e10;
const RHO: f64 = 2700.0;
const D: f64 = 0.02;
const L: f64 = 1.0;
const ALPHA: f64 = 2.36e-5;

fn bending_scale() -> f64 {
    let a = PI * D * D / 4.0;
    let i = PI * D.powi(4) / 64.0;
    (E * i / (RHO * a)).sqrt() / (2.0 * PI)
}

fn root() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn strut_modes(file: &str, dense_limit: usize, count: usize) -> Modes {
    let s = load_file(root().join("urdf").join(file)).unwrap();
    modes(
        &s,
        &ModeOptions {
            count,
            dense_limit,
            ..Default::default()
        },
    )
    .unwrap()
}

/// Frequencies of the modes whose translation is mostly along `axis`.
fn along(m: &Modes, axis: usize) -> Vec<f64> {
    m.modes
        .iter()
        .filter(|x| x.direction_shares()[axis] > 0.9)
        .map(|x| x.frequency_hz)
        .collect()
}

fn within(got: f64, want: f64, tol: f64, what: &str) {
    let err = (got - want) / want;
    assert!(
        err.abs() < tol,
        "{what}: {got} Hz vs {want} Hz ({:+.4} %)",
        100.0 * err
    );
}

#[test]
fn pinned_strut_bending_and_axial_modes_match_euler_bernoulli() {
    let s = load_file(root().join("urdf/strut_pinned.urdf")).unwrap();
    let f = s.members()[0].frame.as_ref().unwrap();
    assert_eq!(f.segments, 16);
    assert!(matches!(f.ends[0], EndConnection::Pinned { axis } if (axis.y - 1.0).abs() < 1e-12));
    for dense_limit in [10_000, 0] {
        let m = strut_modes("strut_pinned.urdf", dense_limit, 12);
        assert_eq!(m.lanczos, dense_limit == 0);
        // Bending about the pins (the x-z plane) is pinned-pinned.
        let z = along(&m, 2);
        assert!(z.len() >= 3, "{z:?}");
        for n in 1..=3 {
            let want = (n as f64 * PI / L).powi(2) * bending_scale();
            within(z[n - 1], want, 5e-3, &format!("pinned-pinned bending {n}"));
        }
        // The x-y plane is clamped by the pins: clamped-clamped beta_1 L = 4.73004.
        let y = along(&m, 1);
        within(
            y[0],
            4.73004f64.powi(2) * bending_scale(),
            5e-3,
            "clamped-clamped 1",
        );
    }
    let m = strut_modes("strut_pinned.urdf", 10_000, 40);
    let x = along(&m, 0);
    within(
        x[0],
        (E / RHO).sqrt() / (2.0 * L),
        5e-3,
        "axial fixed-fixed 1",
    );
}

#[test]
fn cantilever_strut_modes_match_euler_bernoulli() {
    let m = strut_modes("strut_cantilever.urdf", 10_000, 40);
    let lanczos = strut_modes("strut_cantilever.urdf", 0, 12);
    assert!(lanczos.lanczos);
    for (a, b) in m.modes.iter().zip(&lanczos.modes) {
        assert!((a.frequency_hz - b.frequency_hz).abs() < 1e-6 * a.frequency_hz);
    }
    // The two bending planes of the round section are degenerate: the solver may return
    // any pair of shapes in each plane pair, so take the lateral (y + z) modes in pairs.
    let lateral: Vec<f64> = m
        .modes
        .iter()
        .filter(|x| {
            let d = x.direction_shares();
            d[1] + d[2] > 0.9
        })
        .map(|x| x.frequency_hz)
        .collect();
    for (n, bl) in [1.87510f64, 4.69409, 7.85476].iter().enumerate() {
        let want = bl * bl * bending_scale() / (L * L);
        for k in [2 * n, 2 * n + 1] {
            within(
                lateral[k],
                want,
                5e-3,
                &format!("cantilever bending {}", n + 1),
            );
        }
    }
    let x = along(&m, 0);
    within(
        x[0],
        (E / RHO).sqrt() / (4.0 * L),
        5e-3,
        "axial fixed-free 1",
    );
    // Torsion fixed-free, G from nu = 0.33: a mode without translation (shares zero,
    // mass-normalised), not read as bending.
    let torsion: Vec<_> = m
        .modes
        .iter()
        .filter(|x| x.direction_shares() == [0.0; 3])
        .collect();
    assert!(!torsion.is_empty());
    let g = E / (2.0 * 1.33);
    within(
        torsion[0].frequency_hz,
        (g / RHO).sqrt() / (4.0 * L),
        5e-3,
        "torsion fixed-free 1",
    );
    assert!((torsion[0].modal_mass - 1.0).abs() < 1e-9);
}

#[test]
fn cantilever_under_gradient_rotates_freely_without_stress() {
    let s = load_file(root().join("urdf/strut_cantilever.urdf")).unwrap();
    let tip = s.node_by_name("tip").unwrap();
    for (dt_mean, g) in [(0.0, [0.0, 0.0, 10.0]), (12.0, [0.0, -7.5, 4.0])] {
        let mut load = ThermalLoad::uniform(&s, dt_mean);
        load.uniform = None;
        load.gradients = vec![Vector3::from(g)];
        let r = statics(&s, &load, &StaticsOptions::default()).unwrap();
        // Curvature alpha (grad T x e_x) / d.
        let kappa = Vector3::from(g).cross(&Vector3::x()) * (ALPHA / D);
        let rot = r.rotations[tip.0];
        let want = kappa * L;
        eprintln!(
            "gradient {g:?} K, mean {dt_mean} K: tip rotation {rot:?} rad vs alpha dT L / d {want:?}, relative error {:.3e}",
            (rot - want).norm() / want.norm()
        );
        assert!(
            (rot - want).norm() <= 1e-6 * want.norm(),
            "tip rotation {rot:?} vs {want:?}"
        );
        let u = r.displacements[tip.0];
        assert!((u.x - ALPHA * dt_mean * L).abs() <= 1e-9 * L);
        // Deflection kappa L^2 / 2 away from the hot face.
        let w = kappa.cross(&Vector3::x()) * (L * L / 2.0);
        let lateral = Vector3::new(0.0, u.y, u.z);
        assert!(
            (lateral - w).norm() <= 1e-6 * w.norm(),
            "{lateral:?} vs {w:?}"
        );
        let ei = E * PI * D.powi(4) / 64.0;
        let fmax = r.members[0]
            .end_forces
            .iter()
            .flat_map(|f| f.iter().copied())
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert_eq!(r.members[0].end_forces.len(), 16);
        assert!(
            fmax <= 1e-9 * ei * kappa.norm(),
            "free thermal bending left end forces {fmax}"
        );
    }
}

#[test]
fn clamped_clamped_strut_carries_the_thermal_moment() {
    let text = std::fs::read_to_string(root().join("urdf/strut_cantilever.urdf")).unwrap();
    let text = text.replace(
        "<creak:support ref=\"ground\" fix=\"xyz\" fix_rotation=\"xyz\"/>",
        "<creak:support ref=\"ground\" fix=\"xyz\" fix_rotation=\"xyz\"/>\n  <creak:support ref=\"tip\" fix=\"xyz\" fix_rotation=\"xyz\"/>",
    );
    let s = load_str(&text, "clamped.urdf").unwrap();
    let mut load = ThermalLoad::zero(&s);
    load.gradients = vec![Vector3::new(0.0, 0.0, 10.0)];
    let r = statics(&s, &load, &StaticsOptions::default()).unwrap();
    let ei = E * PI * D.powi(4) / 64.0;
    let m = ei * ALPHA * 10.0 / D;
    for f in &r.members[0].end_forces {
        // Gradient across local y (global Z): free rotation rate about local z
        // -alpha dT / d, so the internal moment E I (0 - free) = +E I alpha dT / d.
        assert!((f[11] - m).abs() <= 1e-9 * m, "{} vs {}", f[11], m);
        assert!(f[10].abs() <= 1e-9 * m && f[1].abs() <= 1e-9 * m);
    }
    for u in &r.interior_displacements {
        assert!(u.norm() <= 1e-9 * ALPHA * 10.0 / D * L * L);
    }
}

const STRUT: &str = r#"<?xml version="1.0"?>
<robot name="t" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15"/>
  <link name="ground"/>
  <link name="strut">
    <creak:member group="g" frame="true" youngs_modulus="6.9e10" diameter="0.02" cte="2.36e-5" density="2700" length="1" segments="16"/>
  </link>
  <link name="tip"/>
  <joint name="j1" type="fixed"><parent link="ground"/><child link="strut"/></joint>
  <joint name="j2" type="fixed"><origin xyz="1 0 0"/><parent link="strut"/><child link="tip"/></joint>
  <creak:support ref="ground" fix="xyz" fix_rotation="xyz"/>
</robot>
"#;

/// 1-based line and column of `needle` in `text`; for an attribute (`name="value"`) the
/// column of its value, where the loader places attribute errors.
fn pos(text: &str, needle: &str) -> (u32, u32) {
    let at = text.find(needle).unwrap() + needle.find("=\"").map_or(0, |q| q + 2);
    let line = text[..at].matches('\n').count() as u32 + 1;
    let col = (at - text[..at].rfind('\n').map_or(0, |p| p + 1)) as u32 + 1;
    (line, col)
}

#[test]
fn bad_frame_input_is_located() {
    for (from, to, attr) in [
        ("segments=\"16\"", "segments=\"0\"", "segments=\"0\""),
        (
            "segments=\"16\"",
            "segments=\"1000000\"",
            "segments=\"1000000\"",
        ),
        ("segments=\"16\"", "segments=\"-3\"", "segments=\"-3\""),
        ("segments=\"16\"", "segments=\"2.5\"", "segments=\"2.5\""),
        (
            "diameter=\"0.02\"",
            "outer_diameter=\"0.02\" wall=\"0.011\"",
            "wall=\"0.011\"",
        ),
        (
            "diameter=\"0.02\"",
            "outer_diameter=\"-0.02\" wall=\"0.001\"",
            "outer_diameter=\"-0.02\"",
        ),
        (
            "diameter=\"0.02\"",
            "area=\"3e-4\" second_moment=\"-1e-8\"",
            "second_moment=\"-1e-8\"",
        ),
        (
            "segments=\"16\"",
            "segments=\"16\" poisson_ratio=\"0.7\"",
            "poisson_ratio=\"0.7\"",
        ),
    ] {
        let text = STRUT.replace(from, to);
        let e = load_str(&text, "bad.urdf").unwrap_err();
        assert_eq!((e.line, e.column), pos(&text, attr), "{to}: {e}");
        if to.contains("00000") || to.contains("\"0\"") {
            assert!(matches!(
                e.kind,
                LoadErrorKind::Structure(StructureError::Segments { .. })
            ));
        }
    }
    // Frame-only attributes without frame="true", and a tube with a diameter.
    let text = STRUT.replace("frame=\"true\" ", "");
    let e = load_str(&text, "bad.urdf").unwrap_err();
    assert!(matches!(e.kind, LoadErrorKind::Conflict { .. }), "{e}");
    assert_eq!(e.line, pos(&text, "<creak:member").0);
    let text = STRUT.replace(
        "diameter=\"0.02\"",
        "diameter=\"0.02\" outer_diameter=\"0.02\" wall=\"0.002\"",
    );
    assert!(load_str(&text, "bad.urdf").is_err());
    // The strut itself loads; a tube gives its own area and second moment.
    load_str(STRUT, "ok.urdf").unwrap();
    let text = STRUT.replace(
        "diameter=\"0.02\"",
        "outer_diameter=\"0.02\" wall=\"0.002\"",
    );
    let s = load_str(&text, "tube.urdf").unwrap();
    let f = s.members()[0].frame.as_ref().unwrap();
    let di: f64 = 0.016;
    assert!((f.section.iy - PI * (0.02f64.powi(4) - di.powi(4)) / 64.0).abs() < 1e-20);
    assert!((s.members()[0].section.area - PI * (0.02f64.powi(2) - di * di) / 4.0).abs() < 1e-15);
}

#[test]
fn pinned_about_the_member_axis_at_both_ends_is_refused() {
    let text = STRUT
        .replace(
            "<joint name=\"j1\" type=\"fixed\"><parent link=\"ground\"/>",
            "<joint name=\"j1\" type=\"continuous\"><axis xyz=\"1 0 0\"/><parent link=\"ground\"/>",
        )
        .replace(
            "<joint name=\"j2\" type=\"fixed\">",
            "<joint name=\"j2\" type=\"continuous\"><axis xyz=\"1 0 0\"/>",
        );
    let e = load_str(&text, "torsion.urdf").unwrap_err();
    assert!(
        matches!(
            e.kind,
            LoadErrorKind::Structure(StructureError::FrameEnds { .. })
        ),
        "{e}"
    );
}

#[test]
fn the_generator_writes_the_shipped_struts() {
    use thermal_creak::generate::{strut_urdf, StrutEnds, StrutParams};
    for (ends, file) in [
        (StrutEnds::Pinned, "strut_pinned.urdf"),
        (StrutEnds::Cantilever, "strut_cantilever.urdf"),
    ] {
        let text = strut_urdf(&StrutParams::aluminium(ends)).unwrap();
        let generated = load_str(&text, file).unwrap();
        let shipped = load_file(root().join("urdf").join(file)).unwrap();
        assert_eq!(generated, shipped, "{file}");
    }
    let mut p = StrutParams::aluminium(StrutEnds::Pinned);
    p.segments = 0;
    assert!(strut_urdf(&p).is_err());
}

#[test]
fn a_rotation_only_support_of_a_free_structure_is_located_on_fix_rotation() {
    let text = STRUT
        .replace("t_ref=\"293.15\"", "t_ref=\"293.15\" boundary=\"free\"")
        .replace("fix=\"xyz\" fix_rotation=\"xyz\"", "fix_rotation=\"xyz\"");
    let e = load_str(&text, "free.urdf").unwrap_err();
    assert!(
        matches!(
            e.kind,
            LoadErrorKind::Structure(StructureError::Boundary { .. })
        ),
        "{e}"
    );
    assert_eq!(
        (e.line, e.column),
        pos(&text, "fix_rotation=\"xyz\""),
        "{e}"
    );
}
