//! A run directory's lifecycle: `running` from the start, events written as they happen,
//! `interrupted` on SIGINT / SIGTERM (exit 130 / 143), recognisable after SIGKILL, an
//! existing `--out` refused without `--force`.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use thermal_creak::rundir::{read_events, RunStatus, RunSummary};

fn creak() -> Command {
    Command::new(env!("CARGO_BIN_EXE_creak"))
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Start the MODE convection day (a run of a few minutes) into `out`.
fn spawn_mode_convection(out: &Path) -> Child {
    creak()
        .current_dir(root())
        .args([
            "run",
            "urdf/mode.urdf",
            "--load",
            "scenarios/mode_convection.toml",
            "--quiet",
            "--out",
        ])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Wait until `events.json` in `out` is a valid array of at least one event (read at
/// every poll: it must parse whenever it exists); the events seen.
fn wait_for_first_event(child: &mut Child, out: &Path) -> usize {
    let started = Instant::now();
    let path = out.join("events.json");
    loop {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before its first event was seen"
        );
        if path.exists() {
            let text = std::fs::read_to_string(&path).unwrap();
            let events: Vec<serde_json::Value> = serde_json::from_str(&text)
                .unwrap_or_else(|e| panic!("events.json is not valid JSON while running: {e}"));
            if !events.is_empty() {
                return events.len();
            }
            // From the start the summary says the run is under way.
            let s = RunSummary::read(&out.join("summary.json")).unwrap();
            assert_eq!(s.status, RunStatus::Running);
        }
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "no event in 300 s"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn kill(child: &Child, signal: &str) {
    let ok = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap()
        .success();
    assert!(ok, "kill {signal} failed");
}

#[test]
fn sigint_and_sigterm_leave_every_event_and_an_interrupted_summary() {
    let dir = tempfile::tempdir().unwrap();
    for (signal, code) in [("-INT", 130), ("-TERM", 143)] {
        let out = dir.path().join(&signal[1..]);
        let mut child = spawn_mode_convection(&out);
        let seen = wait_for_first_event(&mut child, &out);
        kill(&child, signal);
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{signal}: {err}");
        assert!(err.contains("interrupted"), "{err}");
        let events = read_events(&out.join("events.json")).unwrap();
        assert!(events.len() >= seen, "{} events, {seen} seen", events.len());
        let s = RunSummary::read(&out.join("summary.json")).unwrap();
        assert_eq!(s.status, RunStatus::Interrupted, "{signal}");
        assert_eq!(s.events, events.len());
        assert!(s.simulated_seconds > 0.0 && s.simulated_seconds < 15054.0);
        assert!(s.message.as_deref().unwrap_or("").starts_with("SIG"));
        // The events are those of the full run's start, in breakaway order.
        assert!(events.windows(2).all(|w| w[0].t <= w[1].t));
        // The histories are flushed: a header and rows up to the end reached.
        let h = thermal_creak::rundir::Histories::read_dir(&out).unwrap();
        assert!(h.len() > 1);
    }
}

#[test]
fn sigkill_leaves_a_running_summary_and_valid_events() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("killed");
    let mut child = spawn_mode_convection(&out);
    let seen = wait_for_first_event(&mut child, &out);
    kill(&child, "-KILL");
    child.wait().unwrap();
    let events = read_events(&out.join("events.json")).unwrap();
    assert!(events.len() >= seen);
    let s = RunSummary::read(&out.join("summary.json")).unwrap();
    assert_eq!(s.status, RunStatus::Running);
}

fn run_element(out: &Path, extra: &[&str]) -> std::process::Output {
    creak()
        .current_dir(root())
        .args([
            "run",
            "urdf/creak_element.urdf",
            "--load",
            "scenarios/creak_element_ramp.toml",
            "--t-end",
            "0.05",
            "--quiet",
            "--out",
        ])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn a_non_empty_out_is_refused_unless_forced_which_clears_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    std::fs::create_dir_all(out.join("records")).unwrap();
    std::fs::write(out.join("records/record_0001.csv"), "stale").unwrap();
    let o = run_element(&out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("not empty") && err.contains("--force"),
        "{err}"
    );
    assert!(
        out.join("records/record_0001.csv").exists(),
        "refused, yet touched"
    );
    let o = run_element(&out, &["--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        !out.join("records/record_0001.csv").exists(),
        "stale record kept"
    );
    let s = RunSummary::read(&out.join("summary.json")).unwrap();
    assert_eq!(s.status, RunStatus::Completed);
    // An empty existing directory is fine.
    let empty = dir.path().join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    assert!(run_element(&empty, &[]).status.success());
}
