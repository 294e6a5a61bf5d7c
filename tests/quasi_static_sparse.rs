//! The quasi-static model of a large structure (above 1500 DOFs: skyline matrices, the
//! thermal load summed from the member rows, the ringing's lowest modes by Lanczos) on a
//! generated 130-bay box truss (IPEX's materials, crossing cable diagonals at 500 N, 1560
//! DOFs, a thermal channel per member).

use std::path::Path;
use std::process::Command;

use nalgebra::DVector;
use thermal_creak::driver::{ModalBasis, QuasiStatic, Ringing};
use thermal_creak::scene::{scene_from_structure_damped, SolverSettings};
use thermal_creak::structure::Structure;

fn box_truss(dir: &Path, bays: usize) -> Structure {
    let file = dir.join("truss.urdf");
    let o = Command::new(env!("CARGO_BIN_EXE_creak"))
        .args(["generate", "box-truss", "--bays", &bays.to_string()])
        .args(["--width", "0.3", "--bay-length", "0.26"])
        .args(["--longeron", "E=2.34e11,d=0.0116,cte=-4.3e-7,rho=1605"])
        .args(["--batten", "E=2.34e11,d=0.0116,cte=-8.55e-7,rho=1605"])
        .args(["--diagonal", "E=5.62e10,d=3.175e-3,cte=1.53e-5,rho=7900"])
        .args([
            "--diagonals",
            "x",
            "--cable-diagonals",
            "--pretension",
            "500",
        ])
        .args([
            "--friction-joint",
            "member=longeron_b0_c0,end=b,fs=2500,fk=0.9",
        ])
        .arg("-o")
        .arg(&file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    thermal_creak::urdf::load_file(&file).unwrap()
}

/// Skyline storage in the truss's own (bay) order, the scan's holding forces against the
/// solved state, and the slack check with its bounds while a heating ramp slackens the
/// cables (they expand 36 times more than the frame): after every step of the ramp every
/// cable is consistent with its state (a check skipped by a wrong bound would leave a
/// taut cable in compression or a slack one stretched).
#[test]
fn a_large_truss_is_banded_and_its_bounded_slack_check_keeps_the_cables_consistent() {
    let dir = tempfile::tempdir().unwrap();
    let s = box_truss(dir.path(), 130);
    let scene = scene_from_structure_damped(&s, SolverSettings::default(), 0.0).unwrap();
    let mut qs = QuasiStatic::new(&scene.model).unwrap();
    let n = qs.ndof();
    assert!(qs.is_sparse(), "{n} DOFs");
    let stored = qs.stored_entries();
    eprintln!(
        "{n} DOFs, {stored} stored entries ({:.1} per DOF)",
        stored as f64 / n as f64
    );
    assert!(stored < 40 * n, "{stored} entries for {n} DOFs");
    let nc = scene.model.channels();
    let fs = scene.model.static_limits();
    let slips = vec![0.0; fs.len()];
    let (mut slack_seen, mut changes) = (0, 0);
    // 0.5 K steps to 90 K: the cables lose ~7 N/K of their 500 N and go slack near 70 K.
    for k in 0..=180 {
        let channels = vec![0.5 * k as f64; nc];
        changes += usize::from(qs.settle_cables(&channels, &slips).unwrap());
        let worst = qs
            .cable_violations(&channels, &slips)
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max);
        // The flip tolerance: 1e-3 of the 500 N pretension.
        assert!(
            worst <= 0.5 + 1e-9,
            "at {} K: a cable {worst} N off its state",
            0.5 * k as f64
        );
        slack_seen = slack_seen.max(qs.taut_set().iter().filter(|t| !**t).count());
        if k % 20 == 0 {
            let (mut solved, mut scanned) = (Vec::new(), Vec::new());
            qs.joint_forces(&qs.solve(&channels, &slips), &slips, &mut solved);
            qs.holding_forces(&channels, &slips, &mut scanned);
            for ((a, b), f) in solved.iter().zip(&scanned).zip(&fs) {
                assert!((a - b).abs() < 1e-6 * f, "{a} N vs {b} N");
            }
        }
    }
    eprintln!("most slack cables: {slack_seen}; taut set changed at {changes} of 181 steps");
    assert!(slack_seen > 100, "{slack_seen} slack cables");
}

/// The large truss's ringing basis (its lowest modes, shift-invert Lanczos on the skyline)
/// against `fe::modes` (an independent assembly), and the bound of what the modes left out
/// carry: zero for a residual in the basis, positive for one outside it, smaller with
/// more modes.
#[test]
fn a_large_truss_carries_its_lowest_modes() {
    let dir = tempfile::tempdir().unwrap();
    let s = box_truss(dir.path(), 130);
    let scene = scene_from_structure_damped(&s, SolverSettings::default(), 0.0).unwrap();
    let qs = QuasiStatic::new(&scene.model).unwrap();
    let n = qs.ndof();
    let limits = scene.model.static_limits();
    // A tiny substep: the backward-Euler mapping leaves the frequencies as they are.
    let basis = ModalBasis::lowest(&qs, 1e-9, &s, 24);
    assert!(basis.len() >= 20, "{} modes", basis.len());
    let kick = DVector::from_fn(n, |i, _| 1e-2 * ((i as f64) * 0.7).sin());
    let zero = DVector::zeros(n);
    let ring = Ringing::from_basis(&basis, &zero, &kick, 0.0, &limits, 0.0);
    let mut carried = ring.frequencies_hz();
    carried.sort_by(f64::total_cmp);
    let opts = thermal_creak::fe::ModeOptions {
        count: 6,
        mass_model: thermal_creak::fe::MassModel::Lumped,
        ..Default::default()
    };
    let fe: Vec<f64> = thermal_creak::fe::modes(&s, &opts)
        .unwrap()
        .frequencies_hz();
    assert_eq!(fe.len(), 6);
    let worst = carried
        .iter()
        .zip(&fe)
        .map(|(a, b)| (a / b - 1.0).abs())
        .fold(0.0, f64::max);
    eprintln!("lowest carried {:?} Hz, fe {fe:?} Hz", &carried[..6]);
    assert!(worst < 2e-4, "carried vs fe frequencies: {worst:e}");
    let outside = basis.uncovered(&zero, &kick, &limits);
    let more = ModalBasis::lowest(&qs, 1e-9, &s, 96).uncovered(&zero, &kick, &limits);
    let (_, in_basis) = ring.state(0.0, n);
    let inside = basis.uncovered(&zero, &in_basis, &limits);
    eprintln!("uncovered: kick {outside:.3e} (96 modes {more:.3e}), in the basis {inside:.3e}");
    assert!(outside > 0.0 && more < outside, "{outside} vs {more}");
    assert!(inside < 1e-6 * outside, "{inside} vs {outside}");
}
