//! The same sweep as a Slurm job array on a real single-node Slurm (Debian's slurmctld,
//! slurmd and munge, started by `.ci/slurm-up.sh`) and locally: bit-identical event
//! tables. When Slurm cannot start, the test fails with the script's reason.

mod sweep_support;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::Instant;

use sweep_support::{bytes, copy_plan, creak_ok, plan, read_table, root, same_cases_but_wall_time};

/// A private Slurm in a scratch folder, stopped (by PID) when dropped.
struct Slurm {
    dir: PathBuf,
}

impl Slurm {
    fn up(dir: &Path) -> Self {
        let t = Instant::now();
        let out = Command::new("bash")
            .arg(root().join(".ci/slurm-up.sh"))
            .arg(dir)
            .output()
            .expect("bash runs .ci/slurm-up.sh");
        let slurm = Slurm {
            dir: dir.to_path_buf(),
        };
        assert!(
            out.status.success(),
            "Slurm did not start ({:?}):\n{}\n{}",
            out.status.code(),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        eprintln!("slurm up in {:.1} s", t.elapsed().as_secs_f64());
        slurm
    }

    /// `sbatch ARGS` against this Slurm, in `cwd`, with `env` exported to the job.
    fn sbatch(&self, cwd: &Path, env: &[(&str, &Path)], args: &[&str]) -> Output {
        let mut c = Command::new("sbatch");
        c.current_dir(cwd)
            .env("SLURM_CONF", self.dir.join("slurm.conf"));
        for (k, v) in env {
            c.env(k, v);
        }
        let t = Instant::now();
        let out = c.args(args).output().expect("sbatch runs");
        eprintln!("sbatch {args:?}: {:.1} s", t.elapsed().as_secs_f64());
        out
    }
}

impl Drop for Slurm {
    fn drop(&mut self) {
        let _ = Command::new("bash")
            .arg(root().join(".ci/slurm-down.sh"))
            .arg(&self.dir)
            .status();
    }
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).to_string()
}

#[test]
fn a_slurm_job_array_gives_the_local_sweep_bit_for_bit() {
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path();
    let slurm = Slurm::up(&work.join("slurm"));
    let (cluster, local) = (work.join("cluster"), work.join("local"));
    plan(
        "urdf/creak_element.urdf",
        "scenarios/creak_element_ramp.toml",
        6,
        8,
        &[
            "joints.*.static_force=lognormal(sigma=0.2)",
            "joints.element.kinetic_ratio=uniform(0.85,0.98)",
        ],
        &cluster,
    );
    copy_plan(&cluster, &local);
    let creak = PathBuf::from(env!("CARGO_BIN_EXE_creak"));
    let env = [("SWEEP", cluster.as_path()), ("CREAK", creak.as_path())];
    let examples = root().join("examples/slurm");
    let script = |name: &str| examples.join(name).display().to_string();

    let array = slurm.sbatch(
        work,
        &env,
        &[
            "--array=0-2",
            "--wait",
            "--export=ALL",
            "--output=task_%a.out",
            &script("sweep.sbatch"),
        ],
    );
    let stdout = text(&array.stdout);
    assert!(
        array.status.success(),
        "array job: {stdout}\n{}",
        text(&array.stderr)
    );
    let job = stdout
        .split_whitespace()
        .last()
        .and_then(|w| w.parse::<u64>().ok())
        .unwrap_or_else(|| panic!("no job id in `{stdout}`"));
    for task in 0..3 {
        let out = std::fs::read_to_string(work.join(format!("task_{task}.out"))).unwrap();
        assert!(
            out.contains(&format!("task {task} of 3"))
                && out
                    .contains("2 cases selected: 0 complete before, 2 run and completed, 0 failed"),
            "task {task}: {out}"
        );
    }
    let dependency = format!("--dependency=afterok:{job}");
    let merged = slurm.sbatch(
        work,
        &env,
        &[
            "--wait",
            &dependency,
            "--export=ALL",
            "--output=merge.out",
            &script("merge.sbatch"),
        ],
    );
    let out = std::fs::read_to_string(work.join("merge.out")).unwrap_or_default();
    assert!(
        merged.status.success(),
        "merge job: {out}\n{}",
        text(&merged.stderr)
    );
    assert!(
        out.contains("6 cases: 6 completed, 0 failed, 0 missing"),
        "{out}"
    );

    let s = |p: &Path| p.display().to_string();
    creak_ok(&["sweep", "run", &s(&local), "--quiet"]);
    creak_ok(&["sweep", "merge", &s(&local)]);
    for f in ["events.parquet", "stats.json"] {
        assert!(
            bytes(&cluster.join(f)) == bytes(&local.join(f)),
            "{f} differs"
        );
    }
    same_cases_but_wall_time(
        &read_table(&cluster.join("cases.parquet")),
        &read_table(&local.join("cases.parquet")),
    );
    assert!(read_table(&cluster.join("events.parquet")).num_rows() > 6);
}
