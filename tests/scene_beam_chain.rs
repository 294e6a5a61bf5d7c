//! A segmented frame member as a rapier chain of rigid bodies (scene::beam_chain) against
//! Euler-Bernoulli: a 1 m aluminium rod of 20 mm diameter in 16 segments.

use std::f64::consts::PI;

use thermal_creak::fe::{FrameSection, FrameThermal, SectionShape};
use thermal_creak::scene::beam_chain::{
    pick_modes, ringdown, AxisSpring, BeamChain, BeamChainSpec, BeamChainWorld, ChainEnd,
    ChainLayout, ChainMode, ChainModeKind, CLAMP_TRIBUTARY,
};
use thermal_creak::scene::{AssemblyMode, SceneError, SolverSettings};

fn section() -> FrameSection {
    FrameSection::builder(
        69e9,
        2700.0,
        23.6e-6,
        SectionShape::SolidRound { diameter: 0.02 },
    )
    .poisson_ratio(0.33)
    .build()
    .unwrap()
}

const PINNED: [ChainEnd; 2] = [ChainEnd::Pinned, ChainEnd::Pinned];
const CANTILEVER: [ChainEnd; 2] = [ChainEnd::Clamped, ChainEnd::Free];

/// `[bending 1, 2, 3, axial 1, torsion 1]` closed forms (Hz); a pinned end holds the axial
/// translation and the torsion (fixed-fixed), a cantilever is fixed-free.
fn closed_forms(ends: [ChainEnd; 2]) -> [f64; 5] {
    let s = section();
    let c = (s.youngs_modulus * s.iz / (s.density * s.area)).sqrt();
    let (betas, q) = if ends == PINNED {
        ([PI, 2.0 * PI, 3.0 * PI], 2.0)
    } else {
        ([1.87510, 4.69409, 7.85476], 4.0)
    };
    let b = betas.map(|bl: f64| bl * bl * c / (2.0 * PI));
    [
        b[0],
        b[1],
        b[2],
        (s.youngs_modulus / s.density).sqrt() / q,
        (s.shear_modulus / s.density).sqrt() / q,
    ]
}

fn chain(ends: [ChainEnd; 2], layout: ChainLayout, rotary: bool) -> BeamChain {
    BeamChainSpec::new([0.0; 3], [1.0, 0.0, 0.0], section())
        .segments(16)
        .ends(ends[0], ends[1])
        .layout(layout)
        .rotary_inertia(rotary)
        .build()
        .unwrap()
}

/// The first three bending, first axial and first torsion linear modes.
fn five_modes(c: &BeamChain) -> Vec<ChainMode> {
    let modes = c.linear_modes(6 * c.bodies().len()).unwrap();
    let picked = pick_modes(
        &modes,
        &[
            (ChainModeKind::Bending, 3),
            (ChainModeKind::Axial, 1),
            (ChainModeKind::Torsion, 1),
        ],
    );
    assert_eq!(picked.len(), 5);
    picked
}

fn solver(dt: f64, assembly: AssemblyMode) -> SolverSettings {
    // The scene's 4 substeps x 4 PGS iterations, 1 stabilisation iteration.
    SolverSettings {
        dt,
        assembly,
        ..SolverSettings::default()
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_layout_lumps_the_section() {
    let s = section();
    let c = chain(CANTILEVER, ChainLayout::HalfEnds, true);
    assert_eq!(c.bodies().len(), 17);
    assert_eq!(c.joints().len(), 17); // the clamp and 16 midpoints
    let mass: f64 = c.bodies().iter().map(|b| b.mass).sum();
    assert!(rel(mass, s.mass_per_length()) < 1e-14);
    let l = 1.0 / 16.0;
    let bend = |axis: usize| -> Vec<(f64, f64)> {
        c.joints()
            .iter()
            .filter_map(|j| match j.axes[axis] {
                AxisSpring::Spring {
                    stiffness,
                    tributary,
                } => Some((stiffness, tributary)),
                _ => None,
            })
            .collect()
    };
    let springs = bend(5);
    let total: f64 = springs.iter().map(|(_, t)| t).sum();
    assert!(rel(total, 1.0) < 1e-14, "tributaries add up to L: {total}");
    let ei = s.youngs_modulus * s.iz;
    for (k, t) in &springs {
        assert!(rel(k * t, ei) < 1e-14, "k t = E I");
    }
    assert!(rel(springs[0].1, CLAMP_TRIBUTARY * l) < 1e-14);
    assert!(rel(springs[1].1, (1.0 - CLAMP_TRIBUTARY) * l) < 1e-14);
    // A free curvature's rest angles add up to kappa L.
    let t = FrameThermal {
        gradient_y: 10.0,
        ..FrameThermal::default()
    };
    let (_, [_, kz]) = s.free_strains(&t);
    let rest: f64 = c.rest_values(&t).iter().map(|r| r[5]).sum();
    assert!(rel(rest, kz) < 1e-13);
    assert_eq!(
        chain(PINNED, ChainLayout::EqualSegments, true)
            .bodies()
            .len(),
        16
    );
}

#[test]
fn bad_chains_are_named_errors() {
    for n in [0, 10_001] {
        let e = BeamChainSpec::new([0.0; 3], [1.0, 0.0, 0.0], section())
            .segments(n)
            .build()
            .unwrap_err();
        assert!(
            matches!(&e, SceneError::OutOfRange { parameter, .. } if parameter == "beam_chain.segments"),
            "{e}"
        );
    }
    let e = BeamChainSpec::new([0.0; 3], [0.0; 3], section())
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("length"), "{e}");
    let e = BeamChainSpec::new([0.0; 3], [1.0, 0.0, 0.0], section())
        .stiffness_damping(-1.0)
        .build()
        .unwrap_err();
    assert!(e.to_string().contains("stiffness_damping"), "{e}");
    let damped = BeamChainSpec::new([0.0; 3], [1.0, 0.0, 0.0], section())
        .mass_damping(10.0)
        .build()
        .unwrap();
    let e = BeamChainWorld::new(&damped, solver(1e-5, AssemblyMode::MultibodyTree)).unwrap_err();
    assert!(e.to_string().contains("mass_damping"), "{e}");
    let e = BeamChainWorld::new(&damped, solver(0.0, AssemblyMode::ImpulseOnly)).unwrap_err();
    assert!(e.to_string().contains("dt"), "{e}");
}

/// The linear chain (the discretisation alone): within 0.5 % of the closed forms with
/// half-segment ends; equal segments with a 2 E I / l clamp miss the cantilever's third
/// bending mode (-1.0 %), which is why half-segment ends are the layout.
#[test]
fn the_linear_chain_converges_to_euler_bernoulli() {
    for ends in [PINNED, CANTILEVER] {
        let exact = closed_forms(ends);
        let m = five_modes(&chain(ends, ChainLayout::HalfEnds, false));
        for (k, (md, e)) in m.iter().zip(&exact).enumerate() {
            assert!(
                rel(md.frequency_hz, *e) < 5e-3,
                "{ends:?} mode {k}: {} vs {e}",
                md.frequency_hz
            );
        }
        for k in 0..3 {
            assert!(rel(m[k].frequency_hz, exact[k]) < 1e-3, "bending {k}");
        }
    }
    let exact = closed_forms(CANTILEVER);
    let m = five_modes(&chain(CANTILEVER, ChainLayout::EqualSegments, false));
    assert!(
        m[2].frequency_hz / exact[2] - 1.0 < -5e-3,
        "{}",
        m[2].frequency_hz
    );
}

/// Free vibration of both boundary cases in rapier (impulse joints, the default form):
/// the first three bending modes, the first axial and torsion mode within 0.5 % of the
/// closed forms and within 0.1 % of the linear chain (the rest is backward Euler's).
#[test]
fn the_impulse_chain_rings_at_the_closed_form_frequencies() {
    for ends in [PINNED, CANTILEVER] {
        let c = chain(ends, ChainLayout::HalfEnds, true);
        let modes = five_modes(&c);
        let mut w = BeamChainWorld::new(&c, solver(1e-5, AssemblyMode::ImpulseOnly)).unwrap();
        let refs: Vec<&ChainMode> = modes.iter().collect();
        let r = ringdown(&mut w, &refs, 6.0, 1e-6).unwrap();
        let exact = closed_forms(ends);
        for (k, (m, e)) in r.iter().zip(&exact).enumerate() {
            assert!(
                m.crossings >= 11,
                "{ends:?} mode {k}: {} crossings",
                m.crossings
            );
            assert!(
                rel(m.measured_hz, *e) < 5e-3,
                "{ends:?} mode {k}: {} vs {e}",
                m.measured_hz
            );
            assert!(
                rel(m.measured_hz, m.linear_hz) < 1e-3,
                "{ends:?} mode {k}: {} vs linear {}",
                m.measured_hz,
                m.linear_hz
            );
        }
    }
}

/// The multibody form rings like the linear chain too: pinned-pinned at dt = 1e-5 (all five
/// modes), the cantilever at dt = 1e-4 (bending; the axial mode needs the smaller step).
#[test]
fn the_multibody_chain_rings_at_the_closed_form_frequencies() {
    for (ends, dt, count) in [(PINNED, 1e-5, 5), (CANTILEVER, 1e-4, 3)] {
        let c = chain(ends, ChainLayout::HalfEnds, true);
        let modes = five_modes(&c);
        let mut w = BeamChainWorld::new(&c, solver(dt, AssemblyMode::MultibodyTree)).unwrap();
        let (_, impulse, links) = w.counts();
        assert_eq!(links, 18); // the ground is the root link
        assert_eq!(impulse, usize::from(ends == PINNED)); // the loop-closing far pin
        let refs: Vec<&ChainMode> = modes.iter().take(count).collect();
        let r = ringdown(&mut w, &refs, 3.0, 1e-6).unwrap();
        let exact = closed_forms(ends);
        for (k, (m, e)) in r.iter().zip(&exact).enumerate() {
            assert!(
                rel(m.measured_hz, *e) < 5e-3,
                "{ends:?} mode {k}: {} vs {e}",
                m.measured_hz
            );
            assert!(rel(m.measured_hz, m.linear_hz) < 1e-3, "{ends:?} mode {k}");
        }
    }
}

/// A cantilever under a through-section gradient settles at the free tip rotation
/// `alpha dT L / h` (0.5 %) and deflection `kappa L^2 / 2` in both forms (critically damped
/// first mode: body damping in the impulse form, joint damping in the multibody form).
#[test]
fn a_gradient_bends_the_cantilever_to_its_free_curvature() {
    let s = section();
    let t = FrameThermal {
        gradient_y: 10.0,
        ..FrameThermal::default()
    };
    let kz = -s.cte * 10.0 / 0.02;
    let omega1 = 2.0 * PI * closed_forms(CANTILEVER)[0];
    for (assembly, dt) in [
        (AssemblyMode::ImpulseOnly, 1e-5),
        (AssemblyMode::MultibodyTree, 1e-3),
    ] {
        let spec = BeamChainSpec::new([0.0; 3], [1.0, 0.0, 0.0], s)
            .ends(ChainEnd::Clamped, ChainEnd::Free);
        let c = match assembly {
            AssemblyMode::ImpulseOnly => spec.mass_damping(2.0 * omega1),
            AssemblyMode::MultibodyTree => spec.stiffness_damping(2.0 / omega1),
        }
        .build()
        .unwrap();
        let mut w = BeamChainWorld::new(&c, solver(dt, assembly)).unwrap();
        w.set_thermal(&t).unwrap();
        for _ in 0..(0.3 / dt).round() as u64 {
            w.step().unwrap();
        }
        let d = *w.displacements().last().unwrap();
        let r = c.rotation();
        let rot = r * nalgebra::Vector3::new(d[3], d[4], d[5]);
        let u = r * nalgebra::Vector3::new(d[0], d[1], d[2]);
        let tip_center = c.bodies().last().unwrap().center;
        let v_tip = u.y + rot.z * (1.0 - tip_center);
        assert!(
            rel(rot.z, kz) < 5e-3,
            "{assembly:?}: tip rotation {} vs {kz}",
            rot.z
        );
        assert!(
            rel(v_tip, 0.5 * kz) < 5e-3,
            "{assembly:?}: tip deflection {v_tip}"
        );
        assert!(rot.y.abs() < 1e-6 * kz.abs() && rot.x.abs() < 1e-6 * kz.abs());
    }
}

#[test]
fn reruns_are_bit_identical() {
    let t = FrameThermal {
        mean: 5.0,
        gradient_y: 3.0,
        gradient_z: -2.0,
    };
    for (assembly, steps) in [
        (AssemblyMode::ImpulseOnly, 400),
        (AssemblyMode::MultibodyTree, 40),
    ] {
        let run = || -> Vec<[f64; 6]> {
            let c = chain(PINNED, ChainLayout::HalfEnds, true);
            let mut w = BeamChainWorld::new(&c, solver(1e-5, assembly)).unwrap();
            w.set_thermal(&t).unwrap();
            for _ in 0..steps {
                w.step().unwrap();
            }
            w.displacements()
        };
        let (a, b) = (run(), run());
        assert!(a.iter().flatten().any(|v| *v != 0.0));
        assert_eq!(
            a.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>(),
            b.iter().flatten().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
}
