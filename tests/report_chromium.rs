//! `creak run` + `creak report` on the shipped creak element, then the report rendered in
//! headless Chromium: the DOM must hold the event table (one row per slip), the
//! catalogue's tables and inlined PNGs, every figure with drawn pixels, and a screenshot
//! of the rendered page that is not blank. Also the CLI's exit codes for
//! `plot`/`report`.
//!
//! Chromium: when `CI` is set a missing `chromium` fails the test; otherwise it prints a
//! notice and the browser part is left out.

mod report_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn creak() -> Command {
    Command::new(env!("CARGO_BIN_EXE_creak"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn run_element(out: &Path) {
    let status = creak()
        .current_dir(root())
        .args([
            "run",
            "urdf/creak_element.urdf",
            "--load",
            "scenarios/creak_element_ramp.toml",
            "--quiet",
            // Uniformly sampled histories (the catalogue's spectra assume them) with a
            // largest event distinct from the first, so both get response plots.
            "--integrator",
            "fixed",
            "--out",
        ])
        .arg(out)
        .status()
        .unwrap();
    assert!(status.success());
}

/// Output of a chromium run: status, stdout, stderr.
struct Run {
    ok: bool,
    stdout: String,
    stderr: String,
}

/// Run chromium headless with `args` + the URL, killing it after two minutes. Output goes
/// to files (a dumped DOM with inlined images is megabytes: a pipe would fill and block).
fn chromium(profile: &Path, args: &[String], url: &str) -> Run {
    let out_path = profile.join("stdout.txt");
    let err_path = profile.join("stderr.txt");
    let mut child = Command::new("chromium")
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
        ])
        .arg(format!(
            "--user-data-dir={}",
            profile.join("profile").display()
        ))
        .args(args)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .expect("chromium starts");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within 120 s");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    Run {
        ok: status.success(),
        stdout: std::fs::read_to_string(&out_path).unwrap(),
        stderr: std::fs::read_to_string(&err_path).unwrap_or_default(),
    }
}

fn chromium_available() -> bool {
    Command::new("chromium")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// The `<tr>` rows of the table with `id` in `html`.
fn table_rows(html: &str, id: &str) -> usize {
    let Some(start) = html.find(&format!("<table id=\"{id}\"")) else {
        return 0;
    };
    let rest = &html[start..];
    let end = rest.find("</table>").unwrap_or(rest.len());
    rest[..end].matches("<tr").count()
}

#[test]
fn report_renders_in_headless_chromium_with_events_and_images() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    run_element(&out);
    let status = creak()
        .current_dir(root())
        .args([
            "report",
            "--structure",
            "urdf/creak_element.urdf",
            "--title",
            "Creak element <ramp>",
            "--quiet",
        ])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    for f in [
        "catalog.json",
        "events.csv",
        "report.html",
        "plots/forces.png",
        "plots/temperatures.png",
        "plots/structure.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    // The event that released the most energy has its figures (the top 5 do).
    let cat: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("catalog.json")).unwrap()).unwrap();
    let largest = cat["run"]["largest_event"].as_u64().unwrap() + 1;
    for f in ["response", "bandpass", "spectrum"] {
        let p = out.join(format!("plots/event_{largest}_{f}.png"));
        assert!(p.is_file(), "{} missing", p.display());
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    // The written file: 10 events (+ header), the inputs and the catalogue.
    assert_eq!(table_rows(&html, "events"), 11);
    assert!(html.contains("scenarios/creak_element_ramp.toml"));
    assert!(html.contains("<title>Creak element &lt;ramp&gt;</title>"));
    assert_eq!(table_rows(&html, "joint-counts"), 2);
    assert_eq!(table_rows(&html, "sensor-responses"), 11);
    // A fixed-step history is uniform: its rate is given, never "non-uniform".
    let run = &html[html.find("<table id=\"catalog-run\"").unwrap()..];
    let run = &run[..run.find("</table>").unwrap()];
    assert!(
        run.contains("uniform, ") && !run.contains("non-uniform"),
        "{run}"
    );
    // Every figure of the file has drawn pixels (axes, curves, text).
    for (name, drawn, total) in report_support::figures(&html) {
        assert!(
            drawn * 100 > total,
            "{name}: {drawn} of {total} pixels drawn"
        );
    }

    if !chromium_available() {
        if std::env::var_os("CI").is_some() {
            panic!("CI is set but `chromium` is not installed (apt-get install -y chromium)");
        }
        eprintln!("notice: chromium not found; the headless rendering check is skipped (set CI to make this fail)");
        return;
    }
    let url = format!("file://{}", out.join("report.html").display());
    let profile = tempfile::tempdir().unwrap();
    let dom = chromium(profile.path(), &["--dump-dom".to_string()], &url);
    assert!(dom.ok, "chromium failed: {}", dom.stderr);
    let dom = dom.stdout;
    // Rendered DOM: the event table has the header and one row per slip.
    assert_eq!(
        table_rows(&dom, "events"),
        11,
        "event rows in the rendered DOM"
    );
    let events_table = &dom[dom.find("<table id=\"events\"").unwrap()..];
    assert!(events_table.contains("<td>element</td>"));
    assert_eq!(table_rows(&dom, "joint-counts"), 2);
    assert_eq!(table_rows(&dom, "sensor-responses"), 11);
    assert!(table_rows(&dom, "inputs") >= 5);
    let images = dom.matches("<img").count();
    let inlined = dom
        .matches("src=\"data:image/png;base64,iVBORw0KGgo")
        .count();
    assert!(images >= 8, "{images} images");
    assert_eq!(images, inlined, "every image is an inlined PNG");
    assert!(!dom.contains("src=\"file:") && !dom.contains("src=\"plots/"));

    // A screenshot of the rendered page (looked at by hand once; here: a real PNG).
    let shot = dir.path().join("report.png");
    let s = chromium(
        profile.path(),
        &[
            format!("--screenshot={}", shot.display()),
            "--window-size=1300,2400".to_string(),
        ],
        &url,
    );
    assert!(s.ok, "{}", s.stderr);
    let png = std::fs::read(&shot).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 20_000,
        "{} bytes",
        png.len()
    );
    // The rendered page is not blank: the figures and tables cover well over 5 % of it.
    let (drawn, total) = report_support::drawn_pixels(&png);
    assert!(
        drawn * 20 > total,
        "screenshot: {drawn} of {total} pixels drawn"
    );
    // The figures in the rendered DOM decode and are not blank either.
    let figs = report_support::figures(&dom);
    assert_eq!(figs.len(), images);
    for (name, drawn, total) in figs {
        assert!(
            drawn * 100 > total,
            "{name} (rendered DOM): {drawn} of {total} pixels drawn"
        );
    }
}

#[test]
fn plot_and_report_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    let code = |args: &[&str]| creak().current_dir(root()).args(args).output().unwrap();
    // Not a run directory: bad input.
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let e = empty.to_str().unwrap();
    let o = code(&["plot", e, "--structure", "urdf/creak_element.urdf"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("events.json"));
    let o = code(&["report", e]);
    assert_eq!(o.status.code(), Some(2));

    let out = dir.path().join("run");
    run_element(&out);
    let r = out.to_str().unwrap();
    // Without a recorded structure file (a summary of an older version) a report needs
    // --structure to build the catalogue.
    let sp = out.join("summary.json");
    let mut summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sp).unwrap()).unwrap();
    assert!(summary.get("structure_file").is_some());
    summary.as_object_mut().unwrap().remove("structure_file");
    std::fs::write(&sp, serde_json::to_string_pretty(&summary).unwrap()).unwrap();
    let o = code(&["report", r, "--quiet"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--structure"));
    // A missing structure file is bad input.
    let o = code(&["plot", r, "--structure", "urdf/none.urdf"]);
    assert_eq!(o.status.code(), Some(2));
    // A history without the joint's force column is bad input naming the column.
    let h = out.join("histories.csv");
    let text = std::fs::read_to_string(&h).unwrap();
    std::fs::write(&h, text.replacen("force_element_N", "force_other_N", 1)).unwrap();
    let o = code(&[
        "plot",
        r,
        "--structure",
        "urdf/creak_element.urdf",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(
        msg.contains("force_element_N") && msg.contains("histories.csv"),
        "{msg}"
    );
    std::fs::write(&h, text).unwrap();
    // Plot works and is quiet; the report still needs --structure for the catalogue.
    let o = code(&[
        "plot",
        r,
        "--structure",
        "urdf/creak_element.urdf",
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0));
    assert!(o.stdout.is_empty());
    let o = code(&["report", r, "--structure", "urdf/creak_element.urdf"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("report.html"));
    // With the catalogue and plots in place the structure is no longer needed.
    let o = code(&["report", r, "--quiet"]);
    assert_eq!(o.status.code(), Some(0));
    // --help carries an example.
    for sub in ["plot", "report"] {
        let o = code(&[sub, "--help"]);
        assert!(String::from_utf8_lossy(&o.stdout).contains(&format!("creak {sub} out/element")));
    }
}
