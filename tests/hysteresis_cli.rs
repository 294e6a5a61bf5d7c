//! The `creak hysteresis` command line: JSON loops for every law, the plot, and exit
//! status 2 with the parameter named on bad input.

use std::process::Command;

fn creak(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_creak"))
        .args(args)
        .output()
        .expect("run creak")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = creak(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn every_law_prints_amplitudes_dissipation_and_closed_loops() {
    let cases: [&[&str]; 4] = [
        &["--law", "coulomb", "--fs", "10", "--k", "1e4"],
        &[
            "--law", "dahl", "--fc", "10", "--sigma0", "1e4", "--alpha", "1",
        ],
        &[
            "--law",
            "lugre",
            "--fs",
            "12",
            "--fc",
            "10",
            "--sigma0",
            "1e5",
            "--sigma1",
            "300",
            "--sigma2",
            "0.4",
            "--vs",
            "1e-3",
            "--frequency",
            "2",
        ],
        &[
            "--law", "iwan", "--fs", "100", "--kt", "1e6", "--chi", "-0.5", "--beta", "0.1",
        ],
    ];
    for law in cases {
        let mut args = vec!["hysteresis"];
        args.extend_from_slice(law);
        args.extend_from_slice(&[
            "--amplitudes",
            "2e-5,2e-3",
            "--cycles",
            "2",
            "--steps-per-cycle",
            "400",
            "--json",
        ]);
        let v = json(&args);
        assert_eq!(numbers(&v["amplitudes"]), vec![2e-5, 2e-3]);
        let d = numbers(&v["dissipation_per_cycle"]);
        assert_eq!(d.len(), 2);
        assert!(d[1] > d[0] && d[0] > -1e-15, "{law:?}: {d:?}");
        let loops = v["loops"].as_array().unwrap();
        assert_eq!(loops.len(), 2);
        for (l, a) in loops.iter().zip([2e-5, 2e-3]) {
            let pts = l.as_array().unwrap();
            assert_eq!(pts.len(), 401);
            let xs: Vec<f64> = pts.iter().map(|p| p[0].as_f64().unwrap()).collect();
            let max = xs.iter().cloned().fold(f64::MIN, f64::max);
            assert!((max - a).abs() < 1e-12 * a, "{max}");
            assert_eq!(pts[0][0], pts[400][0]);
            // Masing laws (Coulomb's Jenkins element, Iwan) close their loop exactly
            // from the second cycle; Dahl and LuGre approach it (memory decays).
            if law[1] == "coulomb" || law[1] == "iwan" {
                assert_eq!(pts[0], pts[400], "{law:?}: loop closes");
            }
        }
    }
}

#[test]
fn coulomb_matches_its_closed_form_and_the_plot_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("loops.png");
    let v = json(&[
        "hysteresis",
        "--law",
        "coulomb",
        "--fs",
        "10",
        "--k",
        "1e4",
        "--amplitudes",
        "5e-4,5e-3",
        "--json",
        "--plot",
        png.to_str().unwrap(),
    ]);
    let d = numbers(&v["dissipation_per_cycle"]);
    let c = numbers(&v["closed_form_dissipation"]);
    assert_eq!(c, vec![0.0, 4.0 * 10.0 * (5e-3 - 1e-3)]);
    assert!(d[0].abs() < 1e-12);
    assert!((d[1] / c[1] - 1.0).abs() < 1e-5);
    assert_eq!(v["law"]["parameters"]["fk"], 1.0);
    assert!(std::fs::metadata(&png).unwrap().len() > 1000);
}

#[test]
fn bad_input_exits_2_naming_the_parameter() {
    let cases: [(&[&str], &str); 10] = [
        (
            &[
                "--law", "iwan", "--fs", "1", "--kt", "1e3", "--chi", "0.5", "--beta", "0",
            ],
            "chi",
        ),
        (
            &[
                "--law", "lugre", "--fs", "1", "--fc", "2", "--sigma0", "1", "--vs", "1",
            ],
            "fc",
        ),
        (&["--law", "coulomb", "--fs", "1", "--k", "-5"], "--k"),
        (
            &["--law", "jenkins", "--fs", "1", "--k", "-5"],
            "--law jenkins --k",
        ),
        // A rigid Coulomb law has no loop to drive.
        (&["--law", "coulomb", "--fs", "1"], "no hysteresis loop"),
        (&["--law", "coulomb", "--fs", "-1", "--k", "5"], "--fs"),
        (&["--law", "dahl", "--fc", "1", "--sigma0", "0"], "sigma0"),
        (&["--law", "dahl", "--fc", "1"], "--sigma0"),
        (
            &["--law", "dahl", "--fc", "1", "--sigma0", "1", "--kt", "3"],
            "--kt",
        ),
        (
            &[
                "--law",
                "dahl",
                "--fc",
                "1",
                "--sigma0",
                "1",
                "--steps-per-cycle",
                "10",
            ],
            "steps_per_cycle",
        ),
    ];
    for (law, name) in cases {
        let mut args = vec!["hysteresis"];
        args.extend_from_slice(law);
        args.extend_from_slice(&["--amplitudes", "1e-3"]);
        let out = creak(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(name), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let out = creak(&[
        "hysteresis",
        "--law",
        "dahl",
        "--fc",
        "1",
        "--sigma0",
        "1",
        "--amplitudes",
        "-1e-3",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("amplitude"));
}

#[test]
fn a_files_rigid_coulomb_joint_has_no_loop_and_says_so() {
    // `creak hysteresis FILE --joint` drives a joint's own law (tests/friction_integrators.rs);
    // the shipped element's joint is rigid Coulomb, which has no loop.
    let out = creak(&[
        "hysteresis",
        "urdf/creak_element.urdf",
        "--joint",
        "element",
        "--amplitudes",
        "1e-3",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("rigid Coulomb"), "{err}");
    // A law flag with FILE is refused.
    let out = creak(&[
        "hysteresis",
        "urdf/creak_element.urdf",
        "--joint",
        "element",
        "--law",
        "iwan",
        "--amplitudes",
        "1e-3",
    ]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn jenkins_is_coulomb_behind_its_spring() {
    let run = |law: &str| {
        let out = creak(&[
            "hysteresis",
            "--law",
            law,
            "--fs",
            "10",
            "--k",
            "1e4",
            "--fk",
            "0.8",
            "--amplitudes",
            "2e-3,5e-3",
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        serde_json::from_slice::<serde_json::Value>(&out.stdout).unwrap()
    };
    let (j, c) = (run("jenkins"), run("coulomb"));
    assert_eq!(j["law"]["name"], "jenkins");
    assert_eq!(j["loops"], c["loops"]);
    assert_eq!(j["dissipation_per_cycle"], c["dissipation_per_cycle"]);
    // The closed form next to the measured dissipation is the same for both names.
    assert_eq!(j["closed_form_dissipation"], c["closed_form_dissipation"]);
    assert!(j["closed_form_dissipation"][1].is_number());
}
