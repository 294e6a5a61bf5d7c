//! The `creak rom` command line: JSON output, files, and exit status 2 on bad input.

use std::process::Command;

fn creak(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_creak"))
        .args(args)
        .output()
        .expect("run creak")
}

#[test]
fn json_has_slips_closed_forms_parameters_and_energy() {
    let out = creak(&[
        "rom",
        "--element",
        "static",
        "--kappa",
        "1",
        "--alpha-r",
        "0.3",
        "--fk",
        "0.96",
        "--load",
        "ramp:rate=1e-3",
        "--t-end",
        "4000",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let slips = v["slips"].as_array().unwrap();
    assert!(!slips.is_empty());
    for key in ["tau", "xi1t", "step", "duration", "direction"] {
        assert!(slips[0][key].is_number(), "{key}");
    }
    let cr = v["closed_form"]["xi1t_cr"].as_f64().unwrap();
    assert!((slips[0]["xi1t"].as_f64().unwrap() - cr).abs() < 1e-9);
    assert!((v["closed_form"]["step"].as_f64().unwrap() - 0.08).abs() < 1e-12);
    assert!(v["closed_form"]["load_between_slips"].is_number());
    // Every parameter echoed, defaults included.
    for key in ["kappa", "alpha_r", "fk", "zeta", "gamma", "gamma0"] {
        assert!(v["parameters"][key].is_number(), "{key}");
    }
    assert!(v["parameters"]["kappa0"].is_null());
    assert_eq!(v["parameters"]["zeta"].as_f64(), Some(0.0));
    assert!(v["energy"]["relative_residual"].as_f64().unwrap() < 1e-6);
    assert_eq!(v["load"]["spec"], "ramp:rate=1e-3");
}

#[test]
fn dynamic_run_writes_csv_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("h.csv");
    let png = dir.path().join("h.png");
    let out = creak(&[
        "rom",
        "--element",
        "dynamic",
        "--kappa",
        "1",
        "--mu",
        "1",
        "--fk",
        "0.8",
        "--kappa0",
        "1",
        "--mu0",
        "2",
        "--zeta",
        "0.01",
        "--load",
        "exp:amp=2,offset=1.78,tau0=100",
        "--t-end",
        "200",
        "--csv",
        csv.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["parameters"]["mu0"].as_f64(), Some(2.0));
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("tau,xi1t,xi2t,xi1,xi2,xi3,dxi,dxi_ddot,xi3_ddot,f,state"));
    assert!(text.lines().count() > 4000);
    let png_bytes = std::fs::read(&png).unwrap();
    assert_eq!(&png_bytes[1..4], b"PNG");
}

#[test]
fn transmissibility_subcommand() {
    let out = creak(&[
        "rom",
        "transmissibility",
        "--kappa",
        "1",
        "--fk",
        "0.95",
        "--ratio-min",
        "0.9",
        "--ratio-max",
        "1.1",
        "--points",
        "3",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 3);
    let h: Vec<f64> = pts.iter().map(|p| p["h"].as_f64().unwrap()).collect();
    assert!(h[1] > h[0] && h[1] > h[2], "{h:?}");
}

#[test]
fn bad_input_exits_with_status_2_and_names_the_parameter() {
    let base = [
        "rom",
        "--element",
        "static",
        "--load",
        "ramp:rate=1e-3",
        "--t-end",
        "10",
    ];
    let cases: &[(&[&str], &str)] = &[
        (&["--fk", "0"], "fk"),
        (&["--fk", "1.5"], "(0, 1]"),
        (&["--kappa", "0"], "kappa"),
        (&["--kappa", "-2"], "kappa"),
        (&["--zeta", "-1"], "zeta"),
        (&["--kappa0", "0"], "kappa0"),
        (&["--mu0", "1"], "mu0"),
        (&["--zeta", "0.1"], "zeta"),
    ];
    for (extra, needle) in cases {
        let mut args = base.to_vec();
        args.extend_from_slice(extra);
        let out = creak(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    let dynamic: &[(&[&str], &str)] = &[
        (&["--mu", "0"], "mu"),
        (&["--mu", "-1"], "mu"),
        (&["--kappa0", "1"], "mu0"),
    ];
    for (extra, needle) in dynamic {
        let mut args = vec![
            "rom",
            "--element",
            "dynamic",
            "--load",
            "ramp:rate=1e-3",
            "--t-end",
            "10",
        ];
        args.extend_from_slice(extra);
        let out = creak(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
    }
    for (load, needle) in [
        ("ramp:speed=1", "speed"),
        ("exp:amp=1", "tau0"),
        ("table:/nonexistent/x.csv", "/nonexistent/x.csv"),
        ("sine:amp=1", "unknown load kind"),
    ] {
        let out = creak(&[
            "rom",
            "--element",
            "static",
            "--load",
            load,
            "--t-end",
            "10",
        ]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{load}: {err}");
        assert!(err.contains(needle), "{load}: {err}");
    }
    for args in [
        &[
            "rom",
            "--element",
            "static",
            "--load",
            "ramp:rate=1",
            "--t-end",
            "-1",
        ][..],
        &["rom", "--load", "ramp:rate=1", "--t-end", "1"][..],
        &[
            "rom",
            "--element",
            "wobbly",
            "--load",
            "ramp:rate=1",
            "--t-end",
            "1",
        ][..],
        &["rom", "transmissibility", "--kappa", "0"][..],
        &["rom", "transmissibility", "--fk", "1"][..],
        &["rom", "transmissibility", "--points", "1"][..],
    ] {
        let out = creak(args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}
