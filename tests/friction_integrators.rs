//! Friction laws in structures and in the scene integrators: `<creak:friction law=...>`
//! with located errors, run-file `[[friction]]` overrides, `creak hysteresis FILE
//! --joint`, and a compliant (Iwan) joint through `creak compare` (rapier vs ROM) and the
//! multi-rate driver against the fixed-step one.

use std::path::{Path, PathBuf};
use std::process::Command;

use thermal_creak::friction::LawSpec;
use thermal_creak::scenario::LoadFile;
use thermal_creak::urdf::{load_str, LoadError, LoadErrorKind};

/// The creak element (`urdf/creak_element.urdf`): Fs = 10 N, fk = 0.8, k1 = k2 = 1e6 N/m.
fn element() -> String {
    std::fs::read_to_string(root().join("urdf/creak_element.urdf")).unwrap()
}

const COULOMB: &str = r#"<creak:friction static_force="10" kinetic_ratio="0.8"/>"#;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn with_friction(element: &str) -> String {
    let t = self::element();
    assert!(t.contains(COULOMB));
    t.replacen(COULOMB, element, 1)
}

fn err(text: &str) -> LoadError {
    match load_str(text, "t.urdf") {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

/// 1-based (line, column) of the value of the attribute `attr="` in `text` (where the
/// loader places a bad value).
fn value_pos(text: &str, attr: &str) -> (u32, u32) {
    let at = text.find(attr).unwrap() + attr.len();
    line_col(text, at)
}

fn line_col(text: &str, at: usize) -> (u32, u32) {
    let line = text[..at].matches('\n').count() as u32 + 1;
    let col = (at - text[..at].rfind('\n').map_or(0, |i| i + 1)) as u32 + 1;
    (line, col)
}

#[test]
fn law_attribute_builds_each_law_and_coulomb_is_the_default() {
    let s = load_str(&element(), "t.urdf").unwrap();
    assert_eq!(s.friction_joints()[0].law, LawSpec::Coulomb);
    let cases = [
        (r#"law="jenkins" k="1e7""#, "jenkins"),
        (r#"law="iwan" kt="1e7" chi="-0.5" beta="0.1""#, "iwan"),
        (
            r#"law="lugre" sigma0="1e7" sigma1="1e3" vs="1e-3""#,
            "lugre",
        ),
    ];
    for (attrs, name) in cases {
        let t = with_friction(&format!(
            r#"<creak:friction static_force="10" kinetic_ratio="0.8" {attrs}/>"#
        ));
        let s = load_str(&t, "t.urdf").unwrap_or_else(|e| panic!("{attrs}: {e}"));
        let j = &s.friction_joints()[0];
        let law = j.friction_law().unwrap();
        assert_eq!(law.name(), name);
        assert_eq!(law.static_limit(), 10.0);
        assert!(law.presliding().is_compliant());
    }
    // Dahl has one level, the static force; a kinetic attribute is refused.
    let t = with_friction(r#"<creak:friction static_force="10" law="dahl" sigma0="1e7"/>"#);
    let s = load_str(&t, "t.urdf").unwrap();
    assert_eq!(
        s.friction_joints()[0].law,
        LawSpec::Dahl {
            sigma0: 1e7,
            alpha: 1.0
        }
    );
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="dahl" sigma0="1e7"/>"#,
    );
    assert!(
        err(&t).to_string().contains("no kinetic level"),
        "{}",
        err(&t)
    );
}

#[test]
fn bad_law_parameters_are_located_on_their_attribute() {
    // chi outside (-1, 0].
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="iwan" kt="1e7" chi="0.5" beta="0.1"/>"#,
    );
    let e = err(&t);
    assert_eq!((e.line, e.column), value_pos(&t, "chi=\""), "{e}");
    match &e.kind {
        LoadErrorKind::NonPhysical {
            attribute, value, ..
        } => assert_eq!((attribute.as_str(), *value), ("chi", 0.5)),
        k => panic!("{k:?}"),
    }
    assert!(e.to_string().contains("(-1, 0]"), "{e}");
    // A negative stiffness.
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="jenkins" k="-5"/>"#,
    );
    let e = err(&t);
    assert_eq!((e.line, e.column), value_pos(&t, " k=\""), "{e}");
    // LuGre with Fc > Fs: the kinetic level is the Coulomb level.
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_force="12" law="lugre" sigma0="1e7" vs="1e-3"/>"#,
    );
    let e = err(&t);
    assert_eq!((e.line, e.column), value_pos(&t, "kinetic_force=\""), "{e}");
    // Unknown law, a parameter of another law, a missing one, a compliant law with a
    // tangential stiffness.
    let t =
        with_friction(r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="stribeck"/>"#);
    let e = err(&t);
    assert_eq!((e.line, e.column), value_pos(&t, "law=\""), "{e}");
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="jenkins" k="1e7" chi="-0.5"/>"#,
    );
    assert!(err(&t)
        .to_string()
        .contains("`chi` is not a parameter of law=\"jenkins\""));
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="iwan" kt="1e7" beta="0.1"/>"#,
    );
    assert!(matches!(
        err(&t).kind,
        LoadErrorKind::MissingAttribute { .. }
    ));
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="jenkins" k="1e7" tangential_stiffness="1e7"/>"#,
    );
    let e = err(&t);
    assert_eq!(
        (e.line, e.column),
        value_pos(&t, "tangential_stiffness=\""),
        "{e}"
    );
}

#[test]
fn bad_law_in_a_file_exits_2_with_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="iwan" kt="1e7" chi="-1.5" beta="0.1"/>"#,
    );
    let file = dir.path().join("bad.urdf");
    std::fs::write(&file, &t).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .arg("check")
        .arg(&file)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&out.stderr);
    let (l, c) = value_pos(&t, "chi=\"");
    assert!(msg.contains(&format!("bad.urdf:{l}:{c}")), "{msg}");
    assert!(msg.contains("chi"), "{msg}");
}

const RAMP: &str = "t_end = 1.0\n[temperature]\nuniform = \"ramp:rate=10\"\n";

fn load(extra: &str) -> Result<LoadFile, thermal_creak::scenario::ScenarioError> {
    LoadFile::from_toml_str(&format!("{RAMP}{extra}"), Path::new("study.toml"))
}

#[test]
fn run_file_overrides_a_joints_law_with_located_errors() {
    let s = load_str(&element(), "t.urdf").unwrap();
    let l = load("\n[[friction]]\njoint = \"element\"\nlaw = \"iwan\"\nkt = 1e7\nchi = -0.5\nbeta = 0.1\nstatic_force = 12\n")
        .unwrap();
    let s2 = l.apply_friction(&s).unwrap();
    let j = &s2.friction_joints()[0];
    assert_eq!(
        j.law,
        LawSpec::Iwan {
            kt: 1e7,
            chi: -0.5,
            beta: 0.1
        }
    );
    assert_eq!((j.static_force, j.kinetic_force), (12.0, 8.0));
    // The original is untouched.
    assert_eq!(s.friction_joints()[0].law, LawSpec::Coulomb);
    // An unknown joint, a bad value, a foreign parameter, an unknown law: file:line:col.
    let extra = "\n[[friction]]\njoint = \"nope\"\nlaw = \"jenkins\"\nk = 1e7\n";
    let e = load(extra)
        .unwrap()
        .apply_friction(&s)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("study.toml:5:"), "{e}");
    assert!(e.contains("no friction joint `nope`"), "{e}");
    let extra =
        "\n[[friction]]\njoint = \"element\"\nlaw = \"iwan\"\nkt = 1e7\nchi = 0.2\nbeta = 0.1\n";
    let e = load(extra)
        .unwrap()
        .apply_friction(&s)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("study.toml:5:") && e.contains("chi"), "{e}");
    let extra = "\n[[friction]]\njoint = \"element\"\nlaw = \"jenkins\"\nk = 1e7\nvs = 1\n";
    let e = load(extra).unwrap_err().to_string();
    assert!(
        e.contains("`vs` is not a parameter of law `jenkins`"),
        "{e}"
    );
    let extra = "\n[[friction]]\njoint = \"element\"\nlaw = \"stribeck\"\n";
    assert!(load(extra).unwrap_err().to_string().contains("stribeck"));
}

fn creak(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn hysteresis_drives_a_files_joint_with_its_law() {
    let dir = tempfile::tempdir().unwrap();
    let t = with_friction(
        r#"<creak:friction static_force="10" kinetic_ratio="1" law="iwan" kt="1e6" chi="-0.5" beta="0.1"/>"#,
    );
    let file = dir.path().join("iwan.urdf");
    std::fs::write(&file, &t).unwrap();
    let f = file.to_str().unwrap();
    let out = creak(&[
        "hysteresis",
        f,
        "--joint",
        "element",
        "--amplitudes",
        "2e-6,4e-6",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["law"]["name"], "iwan");
    // The same law given on the command line gives the same loops.
    let alone = creak(&[
        "hysteresis",
        "--law",
        "iwan",
        "--fs",
        "10",
        "--kt",
        "1e6",
        "--chi",
        "-0.5",
        "--beta",
        "0.1",
        "--amplitudes",
        "2e-6,4e-6",
        "--json",
    ]);
    let w: serde_json::Value = serde_json::from_slice(&alone.stdout).unwrap();
    assert_eq!(v["dissipation_per_cycle"], w["dissipation_per_cycle"]);
    let d = v["dissipation_per_cycle"][0].as_f64().unwrap();
    let c = v["closed_form_dissipation"][0].as_f64().unwrap();
    assert!(((d - c) / c).abs() < 1e-9, "{d} {c}");
    // A rigid Coulomb joint has no loop; an unknown joint is named.
    let out = creak(&[
        "hysteresis",
        "urdf/creak_element.urdf",
        "--joint",
        "element",
        "--amplitudes",
        "1e-6",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("rigid Coulomb"));
    let out = creak(&[
        "hysteresis",
        "urdf/creak_element.urdf",
        "--joint",
        "nope",
        "--amplitudes",
        "1e-6",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no friction joint `nope`"));
}

/// The creak element's ramp with the joint as an Iwan joint (run-file override).
fn iwan_ramp(dir: &Path) -> PathBuf {
    ramp_with(
        dir,
        "iwan_ramp.toml",
        "law = \"iwan\"\nkt = 1e7\nchi = -0.5\nbeta = 0.1\n",
    )
}

#[test]
fn iwan_creak_element_rapier_matches_the_rom() {
    let dir = tempfile::tempdir().unwrap();
    let load = iwan_ramp(dir.path());
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(["compare", "urdf/creak_element.urdf", "--load"])
        .arg(&load)
        .arg("--json")
        .arg("--out")
        .arg(dir.path().join("cmp"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let e = &v["errors"];
    println!("{e}");
    assert_eq!(e["count_rapier"], e["count_rom"], "{e}");
    assert!(e["count_rom"].as_u64().unwrap() >= 8, "{e}");
    assert!(e["first_slip_rel"].as_f64().unwrap() < 0.005, "{e}");
    assert!(e["step_rel_max"].as_f64().unwrap() < 0.02, "{e}");
    // The Iwan joint's microslip delays the first slip past Coulomb's (dT = 2 K at 0.2 s)
    // by phi_max of slip at the load rate.
    let first = v["rapier"]["slips"][0]["t_s"].as_f64().unwrap();
    assert!(first > 0.205, "{first}");
}

fn events(dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("events.json")).unwrap();
    serde_json::from_str::<Vec<serde_json::Value>>(&text).unwrap()
}

/// Run `creak ARGS` from the repository root and return its stdout; a failure panics
/// with its stderr.
fn creak_ok(args: &[&std::ffi::OsStr]) -> Vec<u8> {
    let out = Command::new(env!("CARGO_BIN_EXE_creak"))
        .current_dir(root())
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// `creak compare urdf/creak_element.urdf --load LOAD EXTRA --quiet --force --out OUT`:
/// its stdout.
fn compare_ok(load: &Path, extra: &[&str], out: &Path) -> Vec<u8> {
    let mut a: Vec<&std::ffi::OsStr> = vec![
        "compare".as_ref(),
        "urdf/creak_element.urdf".as_ref(),
        "--load".as_ref(),
        load.as_os_str(),
    ];
    a.extend(extra.iter().map(std::ffi::OsStr::new));
    a.extend(["--quiet", "--force", "--out"].map(std::ffi::OsStr::new));
    a.push(out.as_os_str());
    creak_ok(&a)
}

/// The creak element's ramp with a run-file `[[friction]]` entry for its joint
/// (`law = ...` and the law's parameters as TOML lines), written to `dir/name`.
fn ramp_with(dir: &Path, name: &str, entry: &str) -> PathBuf {
    let text = std::fs::read_to_string(root().join("scenarios/creak_element_ramp.toml")).unwrap()
        + "\n[[friction]]\njoint = \"element\"\n"
        + entry;
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `creak run URDF --load LOAD` with the fixed and the multi-rate integrator: their
/// events.
fn fixed_and_multirate(urdf: &Path, load: &Path, dir: &Path) -> [Vec<serde_json::Value>; 2] {
    ["fixed", "multirate"].map(|integrator| {
        let out_dir = dir.join(integrator);
        let a: [&std::ffi::OsStr; 9] = [
            "run".as_ref(),
            urdf.as_os_str(),
            "--quiet".as_ref(),
            "--integrator".as_ref(),
            integrator.as_ref(),
            "--load".as_ref(),
            load.as_os_str(),
            "--out".as_ref(),
            out_dir.as_os_str(),
        ];
        creak_ok(&a);
        events(&out_dir)
    })
}

#[test]
fn iwan_creak_element_multirate_matches_fixed() {
    let dir = tempfile::tempdir().unwrap();
    let load = iwan_ramp(dir.path());
    let runs = fixed_and_multirate(Path::new("urdf/creak_element.urdf"), &load, dir.path());
    let (fixed, multi) = (&runs[0], &runs[1]);
    assert_eq!(fixed.len(), multi.len());
    assert!(fixed.len() >= 8);
    for (a, b) in fixed.iter().zip(multi) {
        let (ta, tb) = (a["t_s"].as_f64().unwrap(), b["t_s"].as_f64().unwrap());
        let (sa, sb) = (a["step_m"].as_f64().unwrap(), b["step_m"].as_f64().unwrap());
        assert!((ta - tb).abs() < 2e-3 * ta, "{ta} {tb}");
        assert!(((sa - sb) / sa).abs() < 0.02, "{sa} {sb}");
    }
}

/// Half the peak-to-peak force per window of `w` seconds over `[t0, t0 + 0.03)`, and
/// the damping ratio at `omega` of the exponential fitted to it (least squares on the
/// log).
fn ring_damping(samples: &[(f64, f64)], t0: f64, w: f64, omega: f64) -> (Vec<f64>, f64) {
    let mut env = Vec::new();
    let mut a = t0;
    while a + w <= t0 + 0.03 {
        let f: Vec<f64> = samples
            .iter()
            .filter(|(t, _)| *t >= a && *t < a + w)
            .map(|s| s.1)
            .collect();
        let hi = f.iter().copied().fold(f64::MIN, f64::max);
        let lo = f.iter().copied().fold(f64::MAX, f64::min);
        env.push((a + w / 2.0, (hi - lo) / 2.0));
        a += w;
    }
    let n = env.len() as f64;
    let mx = env.iter().map(|e| e.0).sum::<f64>() / n;
    let my = env.iter().map(|e| e.1.ln()).sum::<f64>() / n;
    let sxy: f64 = env.iter().map(|e| (e.0 - mx) * (e.1.ln() - my)).sum();
    let sxx: f64 = env.iter().map(|e| (e.0 - mx).powi(2)).sum();
    (env.iter().map(|e| e.1).collect(), -sxy / sxx / omega)
}

/// `(t, force)` of the rapier run's joint from its histories.
fn rapier_force(dir: &Path) -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(dir.join("rapier/histories.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = head.iter().position(|h| *h == "force_element_N").unwrap();
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (v[0], v[col])
        })
        .collect()
}

#[test]
fn jenkins_joint_mode_rings_in_the_scene_as_in_the_rom() {
    // The creak element with a Jenkins joint (k = 1e7 N/m): after the first slip the
    // joint spring carries Fk = 8 N against about 6 N in the load paths and rings in its
    // own mode (pin against slider, 711 Hz). The undamped ROM keeps that ringing. rapier's
    // force-based motor would damp it at omega h / 2 (implicit Euler: 1.1 % at h = 5e-6 s,
    // measured before); the scene's compliant spring row is explicit while omega h < 1
    // (docs/friction-laws.md), so the scene keeps it too. Measured on the ringing itself.
    let dir = tempfile::tempdir().unwrap();
    let load = ramp_with(
        dir.path(),
        "jenkins_ramp.toml",
        "law = \"jenkins\"\nk = 1e7\n",
    );
    let m = 1.0033333333333334;
    let omega = (1e7_f64 * 2.0 / m).sqrt();
    let mut zetas = Vec::new();
    for (dt, substeps) in [("2e-5", "4"), ("1e-5", "4")] {
        let out_dir = dir.path().join(format!("cmp_{dt}"));
        let stdout = compare_ok(
            &load,
            &["--dt", dt, "--substeps", substeps, "--t-end", "0.25"],
            &out_dir,
        );
        let text = String::from_utf8_lossy(&stdout);
        assert!(!text.contains("note: the scene damps the compliant joint's own mode"));
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out_dir.join("compare.json")).unwrap())
                .unwrap();
        let mode = &v["setup"]["joint_mode"];
        let h = dt.parse::<f64>().unwrap() / substeps.parse::<f64>().unwrap();
        let implicit = omega * h / 2.0;
        assert!(mode["zeta_scene"].as_f64().unwrap() < 1e-5 * implicit);
        assert!(mode.get("note").is_none());
        assert_eq!(mode["zeta_rom"], 0.0);
        // The first slip ends at 0.2104 s; its ringing from 0.2135 s.
        let (env, zeta) = ring_damping(&rapier_force(&out_dir), 0.2135, 0.003, omega);
        eprintln!(
            "scene h = {h:e}: ringing {env:.3?} N, zeta {:.3} % (implicit Euler: omega h / 2 = {:.3} %)",
            100.0 * zeta,
            100.0 * implicit
        );
        assert!(env[0] > 1.0, "{env:?}");
        assert!(zeta.abs() < 0.15 * implicit, "{zeta} vs {implicit}");
        zetas.push(zeta);
    }
    // The ROM of the same joint (undamped element, trapezoidal rule) keeps the ringing.
    let urdf = std::fs::read_to_string(root().join("urdf/creak_element.urdf")).unwrap();
    let s = thermal_creak::urdf::load_str(
        &urdf.replacen(
            COULOMB,
            r#"<creak:friction static_force="10" kinetic_ratio="0.8" law="jenkins" k="1e7"/>"#,
            1,
        ),
        "t.urdf",
    )
    .unwrap();
    let (model, _) = thermal_creak::driver::rom_for_joint(
        &s,
        "element",
        &thermal_creak::load::LoadProfile::ramp(10.0, 0.0),
    )
    .unwrap();
    let run = model
        .run(
            0.25,
            thermal_creak::rom::RunOptions::default().sample_dt(2e-5),
        )
        .unwrap();
    let samples: Vec<(f64, f64)> = run.samples.iter().map(|s| (s.t, s.force)).collect();
    let (env, zeta) = ring_damping(&samples, 0.2135, 0.003, omega);
    eprintln!("ROM: ringing {env:.3?} N, zeta {:.4} %", 100.0 * zeta);
    assert!(env[0] > 1.0, "{env:?}");
    assert!(
        zeta.abs() < 0.1 * (omega * 2.5e-6 / 2.0),
        "{zeta} (scene {zetas:?})"
    );
}

/// `creak compare` of the creak element with a LuGre joint (`sigma1 = 1e3`,
/// `vs = 1e-3`, Fs = 10 N, Fc = 8 N) of bristle stiffness `sigma0`, with extra
/// arguments; returns `compare.json`'s errors.
fn lugre_compare(dir: &Path, sigma0: &str, extra: &[&str]) -> serde_json::Value {
    let load = ramp_with(
        dir,
        &format!("lugre_{sigma0}.toml"),
        &format!("law = \"lugre\"\nsigma0 = {sigma0}\nsigma1 = 1e3\nvs = 1e-3\n"),
    );
    let mut extra = extra.to_vec();
    extra.push("--json");
    let out = compare_ok(&load, &extra, &dir.join(format!("cmp_{sigma0}")));
    let v: serde_json::Value = serde_json::from_slice(&out).unwrap();
    v["errors"].clone()
}

#[test]
fn lugre_creak_element_rapier_matches_the_rom() {
    let dir = tempfile::tempdir().unwrap();
    // Soft bristles: both integrators creep at the Stribeck force, no event.
    let e = lugre_compare(dir.path(), "1e7", &[]);
    eprintln!("lugre sigma0 1e7: {e}");
    assert_eq!(
        (e["count_rapier"].as_u64(), e["count_rom"].as_u64()),
        (Some(0), Some(0))
    );
    // Stiff bristles: stick-slip, the same events.
    for (extra, interval) in [(&[][..], 0.1), (&["--dt", "1e-5"][..], 0.01)] {
        let e = lugre_compare(dir.path(), "1e9", extra);
        eprintln!("lugre sigma0 1e9 {extra:?}: {e}");
        assert_eq!(e["count_rapier"], e["count_rom"], "{e}");
        assert!(e["count_rom"].as_u64().unwrap() >= 8, "{e}");
        assert!(e["first_slip_rel"].as_f64().unwrap() < 0.005, "{e}");
        assert!(e["step_rel_max"].as_f64().unwrap() < 0.02, "{e}");
        assert!(e["interval_rel_max"].as_f64().unwrap() < interval, "{e}");
    }
}

/// Two friction joints in series (`a`: Fs = 10 N, `b`: Fs = 12 N, both fk = 0.8, 1 kg
/// fittings): ground -k1- pin =a= slider -mid- pin2 =b= slider2 -k2- ground, the pin path
/// heated (CTE 1e-5 /K, k1 = 1e6 N/m), mid path 1e6 N/m, slider path 1e6 N/m (2 m).
const TWO_JOINTS: &str = r#"<?xml version="1.0"?>
<robot name="two_joints" xmlns:creak="https://thermal-creak.dev/urdf/1">
  <creak:structure t_ref="293.15" boundary="supported"/>
  <link name="ground"/>
  <link name="k1_bar">
    <creak:member group="pin_path" youngs_modulus="1e10" area="1e-4" cte="1e-5" density="100" length="1"/>
  </link>
  <link name="pin"><creak:fitting mass="1" group="fitting"/></link>
  <link name="slider"><creak:fitting mass="1" group="fitting"/></link>
  <link name="mid_bar">
    <creak:member group="mid_path" youngs_modulus="1e10" area="1e-4" cte="0" density="100" length="1"/>
  </link>
  <link name="pin2"><creak:fitting mass="1" group="fitting"/></link>
  <link name="slider2"><creak:fitting mass="1" group="fitting"/></link>
  <link name="k2_bar">
    <creak:member group="slider_path" youngs_modulus="2e10" area="1e-4" cte="0" density="100" length="2"/>
  </link>
  <joint name="ground_to_k1" type="fixed"><parent link="ground"/><child link="k1_bar"/></joint>
  <joint name="k1_to_pin" type="fixed"><origin xyz="1 0 0"/><parent link="k1_bar"/><child link="pin"/></joint>
  <joint name="a" type="prismatic">
    <parent link="pin"/><child link="slider"/><axis xyz="1 0 0"/>
    <limit lower="-0.01" upper="0.01" effort="10" velocity="1"/>
    <creak:friction static_force="10" kinetic_ratio="0.8"/>
  </joint>
  <joint name="slider_to_mid" type="fixed"><parent link="slider"/><child link="mid_bar"/></joint>
  <joint name="mid_to_pin2" type="fixed"><origin xyz="1 0 0"/><parent link="mid_bar"/><child link="pin2"/></joint>
  <joint name="b" type="prismatic">
    <parent link="pin2"/><child link="slider2"/><axis xyz="1 0 0"/>
    <limit lower="-0.01" upper="0.01" effort="12" velocity="1"/>
    <creak:friction static_force="12" kinetic_ratio="0.8"/>
  </joint>
  <joint name="slider2_to_k2" type="fixed"><origin xyz="-2 0 0"/><parent link="slider2"/><child link="k2_bar"/></joint>
  <creak:closure id="k2_to_ground" a="k2_bar" b="ground" at_a="0 0 0" at_b="0 0 0"/>
  <creak:support ref="ground" fix="xyz"/>
  <creak:support ref="pin" fix="yz"/>
  <creak:support ref="pin2" fix="yz"/>
</robot>
"#;

#[test]
fn two_compliant_joints_in_series_multirate_matches_fixed_at_the_first_slip() {
    // Both joints Iwan (kt = 1e7, chi = -0.5, beta = 0.1): the multi-rate driver's
    // quasi-static phases solve the two compliant joints one at a time (Gauss-Seidel).
    // The weaker joint `a` breaks away, `b` stays in microslip (its force is `a`'s).
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("two.urdf");
    std::fs::write(&urdf, TWO_JOINTS).unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/creak_element_ramp.toml"))
        .unwrap()
        .replace(
            "substeps = 4",
            "substeps = 4\ndamping_ratio = 0.05\ndamping_frequency_hz = 160.0",
        );
    let iwan = |j: &str| {
        format!(
            "\n[[friction]]\njoint = \"{j}\"\nlaw = \"iwan\"\nkt = 1e7\nchi = -0.5\nbeta = 0.1\n"
        )
    };
    let load = dir.path().join("two_iwan.toml");
    std::fs::write(&load, text + &iwan("a") + &iwan("b")).unwrap();
    let runs = fixed_and_multirate(&urdf, &load, dir.path());
    let (fixed, multi) = (&runs[0], &runs[1]);
    let t = |e: &serde_json::Value| e["t_s"].as_f64().unwrap();
    let step = |e: &serde_json::Value| e["step_m"].as_f64().unwrap();
    for (a, b) in fixed.iter().zip(multi) {
        eprintln!(
            "fixed {} t {:.5} step {:.4e} | multirate {} t {:.5} step {:.4e}",
            a["joint"],
            t(a),
            step(a),
            b["joint"],
            t(b),
            step(b)
        );
    }
    assert_eq!(fixed.len(), multi.len());
    assert!(fixed.len() >= 6, "{}", fixed.len());
    assert!(fixed.iter().chain(multi).all(|e| e["joint"] == "a"));
    // The first breakaway: Coulomb's (Fs_a / k_s at 1e-4 m/s, k_s = 1e6 / 3: 0.3 s), later
    // by the microslip of both joints at 10 N: phi_max of `a`, and `b`'s backbone slip
    // at 10 N of its 12 N (closed form, bisected); within the scene's step (4e-5 s, the
    // events sit on its grid) plus the members' damping time beta = 2 zeta / omega_ref
    // = 1e-4 s, by which the damped response departs from the quasi-static one.
    let a_law = thermal_creak::friction::Iwan::new(10.0, 1e7, -0.5, 0.1).unwrap();
    let b_law = thermal_creak::friction::Iwan::new(12.0, 1e7, -0.5, 0.1).unwrap();
    let (mut lo, mut hi) = (0.0, b_law.phi_max());
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if b_law.backbone(mid) < 10.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let t_first = 0.3 + (a_law.phi_max() + lo) / 1e-4;
    eprintln!("first breakaway closed form {t_first:.6} s (b's microslip {lo:.4e} m)");
    assert!(
        (t(&fixed[0]) - t_first).abs() < 8e-5,
        "{} vs {t_first}",
        t(&fixed[0])
    );
    // On the same step or on neighbouring steps of the 4e-5 s grid.
    assert!(
        ((t(&fixed[0]) - t(&multi[0])) / 4e-5).round().abs() <= 1.0,
        "{} {}",
        t(&fixed[0]),
        t(&multi[0])
    );
    assert!((step(&fixed[0]) / step(&multi[0]) - 1.0).abs() < 5e-3);
}
