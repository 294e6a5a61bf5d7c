//! The 3D frame element (fe::FrameElement, fe::FrameModel) against Euler-Bernoulli closed
//! forms: a 1 m aluminium rod of 20 mm diameter in 16 segments.

use std::f64::consts::PI;

use thermal_creak::fe::{
    frame_modes, frame_statics, EndReleases, FrameElement, FrameError, FrameLoad, FrameMemberDesc,
    FrameModeOptions, FrameModel, FrameModes, FrameSection, FrameThermal, MassModel, SectionShape,
    CLAMPED, TRANSLATIONS,
};

const E: f64 = 69e9;
const RHO: f64 = 2700.0;
const ALPHA: f64 = 23.6e-6;
const D: f64 = 0.02;
const L: f64 = 1.0;
const SEGMENTS: usize = 16;

fn section() -> FrameSection {
    FrameSection::builder(E, RHO, ALPHA, SectionShape::SolidRound { diameter: D })
        .poisson_ratio(0.33)
        .build()
        .unwrap()
}

/// sqrt(E I / (rho A)) of the rod.
fn bending_speed(s: &FrameSection) -> f64 {
    (s.youngs_modulus * s.iz / (s.density * s.area)).sqrt()
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Kind {
    Bending,
    Axial,
    Torsion,
}

/// Classify a mode of a member along x by where its shape lives.
fn kind(shape: &[[f64; 6]]) -> Kind {
    let sum = |f: &dyn Fn(&[f64; 6]) -> f64| shape.iter().map(f).sum::<f64>();
    let axial = sum(&|u| u[0] * u[0]);
    let lateral = sum(&|u| u[1] * u[1] + u[2] * u[2]);
    let twist = sum(&|u| u[3] * u[3]) * 1e-4; // rotations are ~ 1/d larger
    if lateral >= axial && lateral >= twist {
        Kind::Bending
    } else if axial >= twist {
        Kind::Axial
    } else {
        Kind::Torsion
    }
}

/// The distinct frequencies of one kind (degenerate y/z bending pairs merged).
fn of_kind(m: &FrameModes, k: Kind) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::new();
    for mode in &m.modes {
        if kind(&mode.shape) == k {
            let f = mode.frequency_hz;
            if out.last().is_none_or(|&p| (f - p).abs() > 1e-6 * f) {
                out.push(f);
            }
        }
    }
    out
}

/// A rod along x from the origin with local axes = global axes (reference vector y);
/// `ends` = DOFs fixed at the two ends.
fn rod(s: FrameSection, ends: [[bool; 6]; 2], releases: EndReleases) -> FrameModel {
    rod_n(s, ends, releases, SEGMENTS)
}

fn rod_n(s: FrameSection, ends: [[bool; 6]; 2], releases: EndReleases, n: usize) -> FrameModel {
    let mut b = FrameModel::builder();
    let a = b.add_node([0.0; 3]);
    let c = b.add_node([L, 0.0, 0.0]);
    b.fix(a, ends[0]).fix(c, ends[1]);
    b.add_member(
        FrameMemberDesc::new(a, c, s)
            .segments(n)
            .reference([0.0, 1.0, 0.0])
            .releases(releases),
    );
    b.build().unwrap()
}

/// Pinned: translations and torsion held; pinned-pinned is also fixed-fixed axially.
const PINNED: [bool; 6] = [true, true, true, true, false, false];
const ROLLER_PIN: [bool; 6] = [true, true, true, false, false, false];
const FREE: [bool; 6] = [false; 6];

fn modes(model: &FrameModel, mass_model: MassModel, rotary_inertia: bool) -> FrameModes {
    frame_modes(
        model,
        &FrameModeOptions {
            count: 40,
            mass_model,
            rotary_inertia,
        },
    )
    .unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn round_and_tube_sections_follow_the_closed_forms() {
    let s = section();
    assert!(rel(s.area, PI * D * D / 4.0) < 1e-15);
    assert!(rel(s.iy, PI * D.powi(4) / 64.0) < 1e-15);
    assert_eq!(s.iy, s.iz);
    assert!(rel(s.torsion_constant, 2.0 * s.iy) < 1e-15);
    assert!(rel(s.shear_modulus, E / (2.0 * 1.33)) < 1e-15);
    assert_eq!((s.depth_y, s.depth_z), (D, D));
    let t = FrameSection::builder(
        E,
        RHO,
        ALPHA,
        SectionShape::Tube {
            outer_diameter: 0.02,
            wall: 0.002,
        },
    )
    .build()
    .unwrap();
    let di: f64 = 0.016;
    assert!(rel(t.area, PI * (0.02f64.powi(2) - di * di) / 4.0) < 1e-14);
    assert!(rel(t.iz, PI * (0.02f64.powi(4) - di.powi(4)) / 64.0) < 1e-14);
    assert!(rel(t.torsion_constant, 2.0 * t.iz) < 1e-15);
    assert!(rel(t.shear_modulus, E / 2.6) < 1e-15, "default nu = 0.3");
    // A tube whose wall is half its diameter is the solid rod.
    let full = FrameSection::builder(
        E,
        RHO,
        ALPHA,
        SectionShape::Tube {
            outer_diameter: D,
            wall: D / 2.0,
        },
    )
    .poisson_ratio(0.33)
    .build()
    .unwrap();
    assert!(rel(full.area, s.area) < 1e-15 && rel(full.iz, s.iz) < 1e-15);
    assert_eq!(full.torsion_constant, 2.0 * full.iz);
    // Second moments: round-equivalent depths, J = iy + iz unless given.
    let g = FrameSection::builder(
        E,
        RHO,
        ALPHA,
        SectionShape::SecondMoments {
            area: s.area,
            iy: s.iy,
            iz: 4.0 * s.iz,
            depth_y: None,
            depth_z: Some(0.05),
        },
    )
    .torsion_constant(1e-9)
    .shear_modulus(2e10)
    .build()
    .unwrap();
    assert!(rel(g.depth_y, D * 4f64.powf(0.25)) < 1e-14);
    assert_eq!(g.depth_z, 0.05);
    assert_eq!(g.torsion_constant, 1e-9);
    assert_eq!(g.shear_modulus, 2e10);
}

#[test]
fn bad_sections_and_members_are_named_errors() {
    let bad = |shape| {
        FrameSection::builder(E, RHO, ALPHA, shape)
            .build()
            .unwrap_err()
    };
    let e = bad(SectionShape::SolidRound { diameter: -0.01 });
    assert!(
        matches!(&e, FrameError::OutOfRange { parameter, .. } if parameter == "section.diameter"),
        "{e}"
    );
    let e = bad(SectionShape::Tube {
        outer_diameter: 0.02,
        wall: 0.011,
    });
    assert!(e.to_string().contains("section.wall"), "{e}");
    let e = FrameSection::builder(E, RHO, ALPHA, SectionShape::SolidRound { diameter: D })
        .poisson_ratio(0.7)
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("poisson_ratio"), "{e}");
    for n in [0, thermal_creak::fe::MAX_SEGMENTS + 1] {
        let mut b = FrameModel::builder();
        let a = b.add_node([0.0; 3]);
        let c = b.add_node([L, 0.0, 0.0]);
        b.add_member(FrameMemberDesc::new(a, c, section()).segments(n));
        let e = b.build().unwrap_err();
        assert!(
            matches!(&e, FrameError::OutOfRange { parameter, .. } if parameter == "member[0].segments"),
            "{e}"
        );
    }
    let e = FrameElement::new(
        "m",
        [0.0; 3],
        [1.0, 1.0, 0.0],
        section(),
        Some([2.0, 2.0, 0.0]),
    )
    .unwrap_err();
    assert!(e.to_string().contains("parallel"), "{e}");
    let e = FrameElement::new("m", [1.0; 3], [1.0; 3], section(), None).unwrap_err();
    assert!(e.to_string().contains("zero"), "{e}");
    let e = FrameElement::new("m", [0.0; 3], [1.0, 0.0, 0.0], section(), None)
        .unwrap()
        .with_releases(EndReleases {
            a: [true, false, false],
            b: [true, false, false],
        })
        .unwrap_err();
    assert!(
        matches!(e, FrameError::ReleasedMechanism { axis: "x", .. }),
        "{e}"
    );
    // References to nodes that do not exist, a negative point mass.
    let mut b = FrameModel::builder();
    b.add_node([0.0; 3]);
    b.fix(thermal_creak::fe::FrameNodeId(3), CLAMPED);
    let e = b.clone().build().unwrap_err();
    assert!(
        matches!(&e, FrameError::UnknownIndex { element, index: 3, count: 1, .. } if element == "fix"),
        "{e}"
    );
    let mut b = FrameModel::builder();
    let a2 = b.add_node([0.0; 3]);
    b.node_mass(a2, -1.0);
    let e = b.build().unwrap_err();
    assert!(e.to_string().contains("node[0].mass"), "{e}");
    // A free rod is a mechanism in statics.
    let free = rod(section(), [FREE, FREE], EndReleases::NONE);
    let e = frame_statics(&free, &FrameLoad::none(&free)).unwrap_err();
    assert!(matches!(e, FrameError::Mechanism { .. }), "{e}");
}

/// First three bending frequencies, first axial and first torsion mode against the
/// Euler-Bernoulli / bar / shaft closed forms (within 0.5 %), consistent mass.
fn check_frequencies(model: &FrameModel, bending: [f64; 3], axial: f64, torsion: f64) {
    let m = modes(model, MassModel::Consistent, false);
    let b = of_kind(&m, Kind::Bending);
    for (n, (&got, &want)) in b.iter().zip(&bending).enumerate() {
        assert!(
            rel(got, want) < 5e-3,
            "bending {}: {got} Hz vs {want} Hz",
            n + 1
        );
    }
    // The consistent cubic element converges fast: far inside 0.5 %.
    assert!(rel(b[2], bending[2]) < 1e-4, "{} vs {}", b[2], bending[2]);
    let a = of_kind(&m, Kind::Axial)[0];
    assert!(rel(a, axial) < 5e-3, "axial {a} vs {axial}");
    let t = of_kind(&m, Kind::Torsion)[0];
    assert!(rel(t, torsion) < 5e-3, "torsion {t} vs {torsion}");
}

/// Lumped (HRZ) mass converges from below at second order: bending errors at 16 and 32
/// segments, their ratio about 4.
fn check_lumped(ends: [[bool; 6]; 2], bending: [f64; 3]) {
    let err = |n: usize| -> Vec<f64> {
        let model = rod_n(section(), ends, EndReleases::NONE, n);
        let b = of_kind(&modes(&model, MassModel::Lumped, false), Kind::Bending);
        (0..3).map(|i| b[i] / bending[i] - 1.0).collect()
    };
    let (e16, e32) = (err(16), err(32));
    eprintln!("lumped bending errors: 16 segments {e16:?}, 32 segments {e32:?}");
    for i in 0..3 {
        assert!(e16[i] < 0.0 && e32[i] < 0.0, "from below: {e16:?} {e32:?}");
        let ratio = e16[i] / e32[i];
        assert!((3.6..4.4).contains(&ratio), "order: ratio {ratio}");
    }
    assert!(e16[0].abs() < 5e-3, "{e16:?}");
    assert!(e32.iter().all(|e| e.abs() < 5e-3), "{e32:?}");
}

#[test]
fn pinned_pinned_frequencies_match_euler_bernoulli() {
    let s = section();
    let c = bending_speed(&s);
    let bending = [1.0, 2.0, 3.0].map(|n: f64| (n * PI / L).powi(2) * c / (2.0 * PI));
    let axial = (E / RHO).sqrt() / (2.0 * L); // fixed-fixed
    let torsion = (s.shear_modulus / RHO).sqrt() / (4.0 * L); // held at one end only
    let model = rod(s, [PINNED, ROLLER_PIN], EndReleases::NONE);
    check_frequencies(&model, bending, axial, torsion);
    check_lumped([PINNED, ROLLER_PIN], bending);
}

#[test]
fn cantilever_frequencies_match_euler_bernoulli() {
    let s = section();
    let c = bending_speed(&s);
    let bending = [1.87510, 4.69409, 7.85476].map(|b: f64| b * b * c / (2.0 * PI * L * L));
    let axial = (E / RHO).sqrt() / (4.0 * L);
    let torsion = (s.shear_modulus / RHO).sqrt() / (4.0 * L);
    let model = rod(s, [CLAMPED, FREE], EndReleases::NONE);
    check_frequencies(&model, bending, axial, torsion);
    check_lumped([CLAMPED, FREE], bending);
}

/// Rotary inertia lowers the pinned-pinned bending frequencies by the Rayleigh beam's
/// factor 1 / sqrt(1 + (n pi r / L)^2), r^2 = I / A.
#[test]
fn rotary_inertia_gives_the_rayleigh_beam() {
    let s = section();
    let model = rod(s, [PINNED, ROLLER_PIN], EndReleases::NONE);
    let eb = of_kind(&modes(&model, MassModel::Consistent, false), Kind::Bending);
    let ray = of_kind(&modes(&model, MassModel::Consistent, true), Kind::Bending);
    let r2 = s.iz / s.area;
    for n in 0..3 {
        let k = (n as f64 + 1.0) * PI / L;
        let want = 1.0 / (1.0 + r2 * k * k).sqrt();
        let got = ray[n] / eb[n];
        assert!((got - want).abs() < 2e-5, "mode {}: {got} vs {want}", n + 1);
        assert!(got < 1.0);
    }
}

/// The test's thermal state: 12 K mean, 7.5 K across y, -4 K across z.
const GY: f64 = 7.5;
const GZ: f64 = -4.0;
const MEAN: f64 = 12.0;

/// Statics of `model` under the test's thermal state on every member.
fn thermal_statics(model: &FrameModel) -> thermal_creak::fe::FrameStatics {
    let t = FrameThermal {
        mean: MEAN,
        gradient_y: GY,
        gradient_z: GZ,
    };
    frame_statics(model, &FrameLoad::thermal(model, t)).unwrap()
}

#[test]
fn free_cantilever_under_a_gradient_bends_without_stress() {
    let s = section();
    let model = rod(s, [CLAMPED, FREE], EndReleases::NONE);
    let tip = 1; // node b
    let r = thermal_statics(&model);
    let u = r.displacements[tip];
    let kz = -ALPHA * GY / D; // d rz / dx
    let ky = ALPHA * GZ / D; // d ry / dx
    assert!(rel(u[5], kz * L) < 1e-6, "rz {} vs {}", u[5], kz * L);
    assert!(rel(u[4], ky * L) < 1e-6, "ry {} vs {}", u[4], ky * L);
    assert!(rel(u[1], kz * L * L / 2.0) < 1e-6, "uy {}", u[1]);
    assert!(rel(u[2], -ky * L * L / 2.0) < 1e-6, "uz {}", u[2]);
    assert!(rel(u[0], ALPHA * MEAN * L) < 1e-9);
    // No stress: every end force is round-off next to E I kappa and E A alpha dT.
    let m_scale = s.youngs_modulus * s.iz * kz.abs();
    let n_scale = s.axial_rigidity() * ALPHA * MEAN;
    for f in &r.end_forces {
        for i in [3, 4, 5, 9, 10, 11] {
            assert!(f[i].abs() < 1e-9 * m_scale, "moment {}", f[i]);
        }
        for i in [0, 1, 2, 6, 7, 8] {
            assert!(f[i].abs() < 1e-9 * n_scale, "force {}", f[i]);
        }
    }
}

#[test]
fn clamped_clamped_under_a_gradient_carries_e_i_kappa_without_deflection() {
    let s = section();
    let model = rod(s, [CLAMPED, CLAMPED], EndReleases::NONE);
    let r = thermal_statics(&model);
    let kz = -ALPHA * GY / D;
    let ky = ALPHA * GZ / D;
    let ei = s.youngs_modulus * s.iz;
    for u in &r.displacements {
        for (i, v) in u.iter().enumerate() {
            let scale = if i < 3 {
                kz.abs() * L * L
            } else {
                kz.abs() * L
            };
            assert!(v.abs() < 1e-12 * scale, "displacement {i}: {v}");
        }
    }
    for f in &r.end_forces {
        // Internal moments M = E I (curvature - free curvature) = -E I kappa throughout.
        assert!(
            rel(f[11], -ei * kz) < 1e-9 && rel(-f[5], -ei * kz) < 1e-9,
            "{f}"
        );
        assert!(
            rel(f[10], -ei * ky) < 1e-9 && rel(-f[4], -ei * ky) < 1e-9,
            "{f}"
        );
        assert!(rel(f[6], -s.axial_rigidity() * ALPHA * MEAN) < 1e-9);
        assert!(f[1].abs() < 1e-6 && f[2].abs() < 1e-6, "no shear: {f}");
    }
}

/// Clamped at a, pinned at b (by an end release on a clamped node, or by a pin support):
/// the propped cantilever under free curvature has the prop reaction 3 E I kappa / (2 L)
/// and the clamp moment 3 E I kappa / 2; the released end carries no moment.
#[test]
fn released_end_is_a_pin() {
    let s = section();
    let t = FrameThermal {
        gradient_y: 10.0,
        ..FrameThermal::default()
    };
    let kz = -ALPHA * 10.0 / D;
    let ei = s.youngs_modulus * s.iz;
    let released = rod(s, [CLAMPED, TRANSLATIONS], EndReleases::BENDING_B);
    let pinned = rod(s, [CLAMPED, TRANSLATIONS], EndReleases::NONE);
    // The released node's bending rotations are held by nothing and are dropped; its
    // torsion stays.
    assert_eq!(released.node_basis(1).ncols(), 1);
    assert_eq!(pinned.node_basis(1).ncols(), 3);
    for model in [&released, &pinned] {
        let r = frame_statics(model, &FrameLoad::thermal(model, t)).unwrap();
        let first = r.end_forces[0];
        let last = r.end_forces[SEGMENTS - 1];
        assert!(
            last[11].abs() < 1e-9 * ei * kz.abs(),
            "prop moment {}",
            last[11]
        );
        assert!(
            rel(-first[5], -1.5 * ei * kz) < 1e-9,
            "clamp moment {}",
            -first[5]
        );
        assert!(
            rel(last[7].abs(), 1.5 * ei * kz.abs() / L) < 1e-9,
            "prop force {}",
            last[7]
        );
    }
    let fr = of_kind(
        &modes(&released, MassModel::Consistent, false),
        Kind::Bending,
    );
    let fp = of_kind(&modes(&pinned, MassModel::Consistent, false), Kind::Bending);
    // Guyan-condensed mass in the released end segment: a small difference only.
    for n in 0..3 {
        assert!(rel(fr[n], fp[n]) < 1e-4, "{} vs {}", fr[n], fp[n]);
    }
    // Clamped-pinned closed form: beta_1 L = 3.9266.
    let f1 = 3.926_602f64.powi(2) * bending_speed(&s) / (2.0 * PI * L * L);
    assert!(rel(fp[0], f1) < 1e-4, "{} vs {f1}", fp[0]);
}

/// The same cantilever along a skew axis with an explicit reference vector gives the same
/// local answer: frequencies and the tip rotation about the bent axis.
#[test]
fn a_skew_cantilever_is_the_same_cantilever() {
    let s = section();
    let dir = nalgebra::Vector3::new(1.0, 2.0, -0.5).normalize();
    let refv = nalgebra::Vector3::new(0.3, -0.1, 1.0);
    let mut b = FrameModel::builder();
    let a = b.add_node([0.1, 0.2, 0.3]);
    let p = nalgebra::Vector3::new(0.1, 0.2, 0.3) + dir * L;
    let c = b.add_node([p.x, p.y, p.z]);
    b.fix(a, CLAMPED);
    b.add_member(
        FrameMemberDesc::new(a, c, s)
            .segments(SEGMENTS)
            .reference([refv.x, refv.y, refv.z]),
    );
    let skew = b.build().unwrap();
    let straight = rod(s, [CLAMPED, FREE], EndReleases::NONE);
    let fs = modes(&skew, MassModel::Consistent, true).frequencies_hz();
    let fa = modes(&straight, MassModel::Consistent, true).frequencies_hz();
    for (x, y) in fs.iter().zip(&fa).take(10) {
        assert!(rel(*x, *y) < 1e-9, "{x} vs {y}");
    }
    let r = frame_statics(
        &skew,
        &FrameLoad::thermal(
            &skew,
            FrameThermal {
                gradient_y: 5.0,
                ..FrameThermal::default()
            },
        ),
    )
    .unwrap();
    let rot = skew.elements()[0].rotation();
    let ez = rot.row(2).transpose();
    let ey = rot.row(1).transpose();
    let u = r.displacements[1];
    let theta = nalgebra::Vector3::new(u[3], u[4], u[5]);
    let disp = nalgebra::Vector3::new(u[0], u[1], u[2]);
    let kz = -ALPHA * 5.0 / D;
    assert!(rel(theta.dot(&ez), kz * L) < 1e-6);
    assert!(theta.dot(&ey).abs() < 1e-9 * kz.abs());
    assert!(rel(disp.dot(&ey), kz * L * L / 2.0) < 1e-6);
    // Local y lies in the plane of the axis and the reference vector.
    assert!(ez.dot(&refv).abs() < 1e-12);
}

/// A skew member whose end b is a ball (bending released) on a node held in translation
/// only: the node keeps one rotation, along the member axis (its torsion), found from the
/// eigenvectors of the node's rotational stiffness; statics and modes run.
#[test]
fn a_skew_ball_end_keeps_only_its_torsion_rotation() {
    let s = section();
    let dir = nalgebra::Vector3::new(1.0, 2.0, -0.5).normalize();
    let mut b = FrameModel::builder();
    let a = b.add_node([0.0; 3]);
    let c = b.add_node([dir.x, dir.y, dir.z]);
    b.fix(a, CLAMPED).fix(c, TRANSLATIONS);
    b.add_member(
        FrameMemberDesc::new(a, c, s)
            .segments(4)
            .releases(EndReleases::BENDING_B),
    );
    let model = b.build().unwrap();
    let basis = model.node_basis(1);
    assert_eq!(basis.ncols(), 1);
    let r = nalgebra::Vector3::new(basis[(3, 0)], basis[(4, 0)], basis[(5, 0)]);
    assert!((r.dot(&dir).abs() - 1.0).abs() < 1e-9, "{r}");
    let t = FrameThermal {
        gradient_y: 10.0,
        ..FrameThermal::default()
    };
    let st = frame_statics(&model, &FrameLoad::thermal(&model, t)).unwrap();
    let last = st.end_forces[3];
    let ei = s.youngs_modulus * s.iz;
    let kz = ALPHA * 10.0 / D;
    assert!(last[10].abs() < 1e-9 * ei * kz && last[11].abs() < 1e-9 * ei * kz);
    let first = st.end_forces[0];
    assert!(
        rel(first[5].abs(), 1.5 * ei * kz) < 1e-9,
        "clamp moment {}",
        first[5]
    );
    assert!(modes(&model, MassModel::Consistent, true).modes[0].frequency_hz > 0.0);
}
