//! Running a sweep's cases: a selection (all, a range, a shard), on a rayon pool, each
//! case into its own folder, atomically.
//!
//! Case `k` runs in `cases/case_k.partial-HOST-PID/` (its inputs in `inputs/`, the run
//! directory's files beside them) and is renamed to `cases/case_k/` once its
//! `sweep_case.json` is written: a case folder without the `.partial` suffix is complete.
//! A failed or diverged case is renamed to `cases/case_k.failed/` (with its record, the
//! message and whatever the run wrote). A rerun skips complete cases and reruns the others;
//! it first removes the partial folders this host left behind (their process is gone).

use std::path::{Path, PathBuf};
use std::time::Instant;

use rayon::prelude::*;

use super::case::run_case_files;
use super::prepared::PreparedSweep;
use super::record::{CaseRecord, CaseStatus, RECORD_FORMAT};
use super::SweepError;

/// Which cases a run takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CaseSelection {
    /// Every case.
    All,
    /// Cases `start..end` (end exclusive).
    Range {
        /// First case.
        start: usize,
        /// One past the last case.
        end: usize,
    },
    /// Shard `index` of `count`: the cases `k` with `k % count == index`.
    Shard {
        /// The shard (0-based).
        index: usize,
        /// The number of shards.
        count: usize,
    },
}

impl CaseSelection {
    /// Parse `A..B` (`--cases`).
    pub fn parse_range(s: &str) -> Result<Self, SweepError> {
        let bad = || SweepError::OutOfRange {
            option: "--cases",
            value: s.to_string(),
            range: "A..B with 0 <= A < B (B exclusive)".into(),
        };
        let (a, b) = s.split_once("..").ok_or_else(bad)?;
        let (start, end) = (
            a.trim().parse().map_err(|_| bad())?,
            b.trim().parse().map_err(|_| bad())?,
        );
        if start >= end {
            return Err(bad());
        }
        Ok(CaseSelection::Range { start, end })
    }

    /// Parse `I/N` (`--shard`).
    pub fn parse_shard(s: &str) -> Result<Self, SweepError> {
        let bad = || SweepError::OutOfRange {
            option: "--shard",
            value: s.to_string(),
            range: "I/N with 0 <= I < N".into(),
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if index >= count {
            return Err(bad());
        }
        Ok(CaseSelection::Shard { index, count })
    }

    /// The shard of a Slurm array task: `I = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN`,
    /// `N = SLURM_ARRAY_TASK_COUNT` (`None` outside an array job).
    pub fn from_slurm(env: &dyn Fn(&str) -> Option<String>) -> Option<Result<Self, SweepError>> {
        let id = env("SLURM_ARRAY_TASK_ID")?;
        let count = env("SLURM_ARRAY_TASK_COUNT").unwrap_or_default();
        let min = env("SLURM_ARRAY_TASK_MIN").unwrap_or_else(|| "0".into());
        let parsed = (
            id.trim().parse::<usize>(),
            min.trim().parse::<usize>(),
            count.trim().parse::<usize>(),
        );
        Some(match parsed {
            (Ok(id), Ok(min), Ok(count)) if id >= min => {
                Self::parse_shard(&format!("{}/{count}", id - min))
            }
            _ => Err(SweepError::OutOfRange {
                option: "SLURM_ARRAY_TASK_ID",
                value: format!("{id} (min {min}, count {count})"),
                range: "a task of a contiguous --array=0-(N-1) job".into(),
            }),
        })
    }

    /// The case indices of a plan with `n` cases.
    pub fn indices(&self, n: usize) -> Result<Vec<usize>, SweepError> {
        match *self {
            CaseSelection::All => Ok((0..n).collect()),
            CaseSelection::Range { start, end } if end <= n => Ok((start..end).collect()),
            CaseSelection::Range { start, end } => Err(SweepError::OutOfRange {
                option: "--cases",
                value: format!("{start}..{end}"),
                range: format!("within 0..{n} (the plan's cases)"),
            }),
            CaseSelection::Shard { index, count } => Ok((index..n).step_by(count).collect()),
        }
    }
}

/// How one case of a run went.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum CaseOutcome {
    /// Complete from an earlier run: not run again.
    Skipped,
    /// Ran and completed.
    Completed {
        /// Slip events.
        events: usize,
        /// Wall-clock time (s).
        wall_seconds: f64,
    },
    /// Ran and failed or diverged.
    Failed {
        /// Why.
        message: String,
    },
}

/// What a run did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunReport {
    /// Cases selected.
    pub selected: usize,
    /// Complete before the run (skipped).
    pub skipped: usize,
    /// Run and completed.
    pub completed: usize,
    /// Run and failed: `(case, message)`.
    pub failed: Vec<(usize, String)>,
    /// Partial folders of interrupted runs that were removed.
    pub removed_partials: usize,
}

/// Runs a selection of a [`PreparedSweep`]'s cases.
pub struct SweepRun<'a> {
    sweep: &'a PreparedSweep,
    selection: CaseSelection,
    threads: Option<usize>,
    lean: bool,
}

/// The folder of complete case `index`.
pub fn case_dir(sweep_dir: &Path, index: usize) -> PathBuf {
    sweep_dir.join("cases").join(format!("case_{index:06}"))
}

/// The folder of failed case `index`.
pub fn failed_case_dir(sweep_dir: &Path, index: usize) -> PathBuf {
    sweep_dir
        .join("cases")
        .join(format!("case_{index:06}.failed"))
}

fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .ok()
        .filter(|s| !s.is_empty() && !s.contains('/'))
        .unwrap_or_else(|| "host".into())
}

impl<'a> SweepRun<'a> {
    /// Every case of `sweep` on every core.
    pub fn new(sweep: &'a PreparedSweep) -> Self {
        Self {
            sweep,
            selection: CaseSelection::All,
            threads: None,
            lean: false,
        }
    }

    /// Which cases.
    #[must_use]
    pub fn cases(mut self, selection: CaseSelection) -> Self {
        self.selection = selection;
        self
    }

    /// Worker threads (default: every core).
    #[must_use]
    pub fn threads(mut self, threads: usize) -> Self {
        self.threads = Some(threads);
        self
    }

    /// Drop a completed case's `histories.csv` and `records/` once its record is written.
    #[must_use]
    pub fn lean(mut self, lean: bool) -> Self {
        self.lean = lean;
        self
    }

    /// Check the selected cases, then run those not complete; `progress` is called from
    /// the workers as each case ends.
    pub fn run(
        self,
        progress: &(dyn Fn(usize, &CaseOutcome) + Sync),
    ) -> Result<RunReport, SweepError> {
        let plan = self.sweep.plan();
        let indices = self.selection.indices(plan.samples)?;
        if self.threads == Some(0) {
            return Err(SweepError::OutOfRange {
                option: "--threads",
                value: "0".into(),
                range: "at least 1".into(),
            });
        }
        self.sweep.check_cases(&indices)?;
        let cases = self.sweep.dir().join("cases");
        std::fs::create_dir_all(&cases).map_err(|e| SweepError::io(&cases, e))?;
        let removed_partials = remove_dead_partials(&cases)?;
        let mut pool = rayon::ThreadPoolBuilder::new();
        if let Some(t) = self.threads {
            pool = pool.num_threads(t);
        }
        let pool = pool.build().map_err(|e| SweepError::io(&cases, e))?;
        let outcomes: Vec<(usize, CaseOutcome)> = pool.install(|| {
            indices
                .par_iter()
                .with_max_len(1)
                .map(|&k| {
                    let o = self.run_one(k);
                    progress(k, &o);
                    (k, o)
                })
                .collect()
        });
        let mut report = RunReport {
            selected: indices.len(),
            removed_partials,
            ..RunReport::default()
        };
        for (k, o) in outcomes {
            match o {
                CaseOutcome::Skipped => report.skipped += 1,
                CaseOutcome::Completed { .. } => report.completed += 1,
                CaseOutcome::Failed { message } => report.failed.push((k, message)),
            }
        }
        Ok(report)
    }

    fn run_one(&self, index: usize) -> CaseOutcome {
        let dir = self.sweep.dir();
        let done = case_dir(dir, index);
        if done.join("sweep_case.json").is_file() {
            return CaseOutcome::Skipped;
        }
        let started = Instant::now();
        let partial = dir.join("cases").join(format!(
            "case_{index:06}.partial-{}-{}",
            host_name(),
            std::process::id()
        ));
        match self.attempt(index, &partial, started) {
            Ok(o) => o,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&partial);
                CaseOutcome::Failed {
                    message: e.to_string(),
                }
            }
        }
    }

    fn attempt(
        &self,
        index: usize,
        partial: &Path,
        started: Instant,
    ) -> Result<CaseOutcome, SweepError> {
        let dir = self.sweep.dir();
        let plan = self.sweep.plan();
        if partial.exists() {
            std::fs::remove_dir_all(partial).map_err(|e| SweepError::io(partial, e))?;
        }
        let (structure, load) = self
            .sweep
            .case_texts(index)?
            .write(&partial.join("inputs"))?;
        let mut record = CaseRecord {
            format: RECORD_FORMAT,
            index,
            seed: plan.cases[index].seed.clone(),
            status: CaseStatus::Completed,
            message: None,
            wall_seconds: 0.0,
            simulated_seconds: 0.0,
            steps: 0,
            reference_temperature_k: self.sweep.base().structure().reference_temperature(),
            groups: Vec::new(),
            sensors: Vec::new(),
            events: Vec::new(),
        };
        if let Err((status, message)) =
            run_case_files(&structure, &load, partial, &plan.run, &mut record)
        {
            record.status = status;
            record.message = Some(message);
        }
        record.wall_seconds = started.elapsed().as_secs_f64();
        record.write(&partial.join("sweep_case.json"))?;
        let failed = failed_case_dir(dir, index);
        let remove = |p: &Path| {
            if p.exists() {
                std::fs::remove_dir_all(p).map_err(|e| SweepError::io(p, e))
            } else {
                Ok(())
            }
        };
        if record.status != CaseStatus::Completed {
            remove(&failed)?;
            std::fs::rename(partial, &failed).map_err(|e| SweepError::io(&failed, e))?;
            return Ok(CaseOutcome::Failed {
                message: record.message.unwrap_or_default(),
            });
        }
        if self.lean {
            let _ = std::fs::remove_file(partial.join("histories.csv"));
            let _ = std::fs::remove_dir_all(partial.join("records"));
        }
        let done = case_dir(dir, index);
        remove(&done)?;
        std::fs::rename(partial, &done).map_err(|e| SweepError::io(&done, e))?;
        remove(&failed)?;
        Ok(CaseOutcome::Completed {
            events: record.events.len(),
            wall_seconds: record.wall_seconds,
        })
    }
}

/// Remove `case_*.partial-HOST-PID` folders of this host whose process is gone; returns
/// how many. Partial folders of other hosts are left alone.
fn remove_dead_partials(cases: &Path) -> Result<usize, SweepError> {
    let host = host_name();
    let mut removed = 0;
    let entries = std::fs::read_dir(cases).map_err(|e| SweepError::io(cases, e))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        let Some((_, tail)) = name.split_once(".partial-") else {
            continue;
        };
        let Some((h, pid)) = tail.rsplit_once('-') else {
            continue;
        };
        let alive = pid
            .parse::<u32>()
            .is_ok_and(|p| Path::new(&format!("/proc/{p}")).exists());
        if h == host && !alive {
            let p = entry.path();
            std::fs::remove_dir_all(&p).map_err(|e| SweepError::io(&p, e))?;
            removed += 1;
        }
    }
    Ok(removed)
}
