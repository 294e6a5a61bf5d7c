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

fn rom_json(args: &[&str]) -> serde_json::Value {
    let out = creak(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn law_flags_run_each_law_and_coulomb_is_the_default() {
    let base = [
        "rom",
        "--element",
        "static",
        "--kappa",
        "1",
        "--alpha-r",
        "0.3",
        "--load",
        "ramp:rate=1e-2",
        "--t-end",
        "4000",
        "--json",
    ];
    let with = |extra: &[&str]| {
        let mut a = base.to_vec();
        a.extend_from_slice(extra);
        rom_json(&a)
    };
    // `--law coulomb` (fs = 1, fk = 0.8 by default) is the run without --law.
    let mut plain = with(&[]);
    let mut coulomb = with(&["--law", "coulomb"]);
    assert_eq!(coulomb["law"]["name"], "coulomb");
    assert_eq!(coulomb["law"]["parameters"]["fk"], 0.8);
    coulomb.as_object_mut().unwrap().remove("law");
    assert!(plain.as_object_mut().unwrap().remove("law").is_none());
    assert_eq!(plain, coulomb);
    // Iwan (F_S = 1, K_T = 4, chi = -0.5, beta = 0.2, fk = 0.9): the first slip when the
    // last element breaks, xi1t = (F_S / k_s + phi_max) / (1 - alpha_r), k_s = 1/2,
    // phi_max = F_S (1 + beta) / (K_T (beta + (chi + 1) / (chi + 2))).
    let v = with(&[
        "--law", "iwan", "--kt", "4", "--chi", "-0.5", "--beta", "0.2", "--fk", "0.9",
    ]);
    assert_eq!(v["law"]["name"], "iwan");
    assert_eq!(v["parameters"]["fk"], 0.9);
    let phi_max = 1.2 / (4.0 * (0.2 + 0.5 / 1.5));
    let cr = (2.0 + phi_max) / 0.7;
    let first = v["slips"][0]["xi1t"].as_f64().unwrap();
    assert!((first - cr).abs() < 1e-8 * cr, "{first} vs {cr}");
    // A Jenkins joint: first slip (Fs / k_s + Fs / k) / (1 - alpha_r).
    let v = with(&["--law", "jenkins", "--k", "5"]);
    let first = v["slips"][0]["xi1t"].as_f64().unwrap();
    let cr = (2.0 + 0.2) / 0.7;
    assert!((first - cr).abs() < 1e-8 * cr, "{first} vs {cr}");
    // `--law coulomb --k` is the same Jenkins element.
    let w = with(&["--law", "coulomb", "--k", "5"]);
    assert_eq!(v["slips"], w["slips"]);
    // A Dahl joint never breaks away.
    let v = with(&["--law", "dahl", "--fc", "1", "--sigma0", "3"]);
    assert_eq!(v["slip_count"], 0);
    // LuGre on the dynamic element: stick-slip between Fc and Fs.
    let v = rom_json(&[
        "rom",
        "--element",
        "dynamic",
        "--law",
        "lugre",
        "--fc",
        "0.8",
        "--sigma0",
        "100",
        "--sigma1",
        "5",
        "--vs",
        "0.05",
        "--load",
        "ramp:rate=1e-2",
        "--t-end",
        "1000",
        "--json",
    ]);
    assert_eq!(v["law"]["parameters"]["sigma1"], 5.0);
    let slips = v["slips"].as_array().unwrap();
    assert!(slips.len() >= 3, "{}", slips.len());
    for s in slips.iter().filter(|s| s["end"] == "stick") {
        let f = s["force_before"].as_f64().unwrap();
        assert!(f > 0.8 && f < 1.0, "{s}");
    }
}

#[test]
fn bad_law_parameters_exit_2_naming_the_parameter_and_its_range() {
    let base = ["rom", "--load", "ramp:rate=1e-3", "--t-end", "10"];
    let cases: &[(&[&str], &[&str])] = &[
        (
            &[
                "--law", "iwan", "--kt", "4", "--chi", "0.5", "--beta", "0.2",
            ],
            &["--chi", "(-1, 0]"],
        ),
        (&["--law", "jenkins", "--k", "-5"], &["--k", "(0, inf)"]),
        (
            &[
                "--element",
                "dynamic",
                "--law",
                "lugre",
                "--fc",
                "2",
                "--sigma0",
                "1",
                "--vs",
                "1",
            ],
            &["--fc", "(0, fs]"],
        ),
        (
            &[
                "--law", "lugre", "--fc", "0.5", "--sigma0", "1", "--vs", "1",
            ],
            &["--element dynamic"],
        ),
        (&["--law", "jenkins"], &["needs --k"]),
        (
            &["--law", "dahl", "--fc", "1", "--sigma0", "1", "--kt", "3"],
            &["--kt does not apply to --law dahl"],
        ),
        (&["--sigma0", "3"], &["--sigma0", "--law"]),
        (&["--law", "coulomb", "--fk", "1.5"], &["--fk", "(0, 1]"]),
    ];
    for (extra, needles) in cases {
        let mut args = base.to_vec();
        if !extra.contains(&"--element") {
            args.extend_from_slice(&["--element", "static"]);
        }
        args.extend_from_slice(extra);
        let out = creak(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        for n in *needles {
            assert!(err.contains(n), "{extra:?}: {err} lacks {n}");
        }
        assert!(!err.contains("panicked"), "{err}");
    }
}
