//! The multi-rate driver on a scene whose bodies rotate: a ball seat breaking away under a
//! growing through-section difference, against the fixed-step integrator.

use std::process::Command;

fn run(integrator: &str, load: &std::path::Path, out: &std::path::Path) -> Vec<serde_json::Value> {
    let status = Command::new(env!("CARGO_BIN_EXE_creak"))
        .args(["run", "tests/fixtures/ball_seat_strut.urdf", "--load"])
        .arg(load)
        .args(["--integrator", integrator, "--quiet", "--out"])
        .arg(out)
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(out.join("events.json")).unwrap();
    serde_json::from_str::<serde_json::Value>(&text)
        .unwrap()
        .as_array()
        .unwrap()
        .clone()
}

#[test]
fn a_ball_seat_breaks_away_and_slips_as_in_the_fixed_run() {
    // tests/fixtures/ball_seat_strut.urdf warmed 10 K and bent by a difference growing at
    // 40 K/s: the seat breaks away at the closed form's 0.2 s and slips three times by
    // 0.25 s.
    let dir = tempfile::tempdir().unwrap();
    let load = dir.path().join("grad.toml");
    let window = 0.25;
    std::fs::write(
        &load,
        format!("t_end = {window}\n[temperature]\nuniform = \"ramp:rate=0,offset=10\"\n[temperature.gradients.strut]\ndirection = [0.0, 0.0, 1.0]\ndifference = \"ramp:rate=40\"\n[run]\ndt = 2e-5\nsubsteps = 4\n"),
    )
    .unwrap();
    let fixed = run("fixed", &load, &dir.path().join("fixed"));
    let multi = run("multirate", &load, &dir.path().join("multirate"));
    assert_eq!(fixed.len(), 3);
    assert_eq!(multi.len(), fixed.len());
    for (f, m) in fixed.iter().zip(&multi) {
        let (tf, tm) = (f["t_s"].as_f64().unwrap(), m["t_s"].as_f64().unwrap());
        let (sf, sm) = (f["step_m"].as_f64().unwrap(), m["step_m"].as_f64().unwrap());
        println!("breakaway {tf:.6} / {tm:.6} s, slip {sf:.6e} / {sm:.6e} rad");
        assert_eq!(f["joint"], m["joint"]);
        // Measured: breakaways within one step (2e-5 s, 8e-5 of the window), slips within
        // 0.15 %.
        assert!((tf - tm).abs() < 1e-3 * window, "{tf} vs {tm}");
        assert!((sf - sm).abs() < 0.02 * sf.abs(), "{sf} vs {sm}");
    }
}
