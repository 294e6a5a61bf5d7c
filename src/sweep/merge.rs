//! `SWEEP/cases.parquet`, `SWEEP/events.parquet` and `SWEEP/stats.json` from the cases'
//! records.
//!
//! The merge reads only the plan and each case's `sweep_case.json`, in case order, so the
//! same case records give bit-identical event tables whichever shards, threads or hosts
//! ran them (`cases.parquet` also holds each case's wall time, which differs from one
//! execution to the next).

use std::path::{Path, PathBuf};

use super::plan::SweepPlan;
use super::record::{CaseRecord, SensorChannel};
use super::runner::{case_dir, failed_case_dir};
use super::stats::SweepStats;
use super::table::Table;
use super::SweepError;

/// What a merge found and wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct MergeReport {
    /// Cases in the plan.
    pub cases: usize,
    /// Completed cases.
    pub completed: usize,
    /// Failed or diverged cases.
    pub failed: usize,
    /// Cases not run yet (or interrupted).
    pub missing: usize,
    /// Event rows.
    pub events: usize,
    /// The files written (`cases.parquet`, `events.parquet`, `stats.json`).
    pub files: Vec<PathBuf>,
}

/// The record of each case of `plan` in `dir` (`None`: not run, or interrupted).
pub fn read_records(dir: &Path, plan: &SweepPlan) -> Result<Vec<Option<CaseRecord>>, SweepError> {
    let mut out = Vec::with_capacity(plan.cases.len());
    for c in &plan.cases {
        let done = case_dir(dir, c.index).join("sweep_case.json");
        let failed = failed_case_dir(dir, c.index).join("sweep_case.json");
        let path = if done.is_file() {
            done
        } else if failed.is_file() {
            failed
        } else {
            out.push(None);
            continue;
        };
        let r = CaseRecord::read(&path)?;
        if r.index != c.index || r.seed != c.seed {
            return Err(SweepError::Output {
                path,
                message: format!(
                    "the record is case {} seed {}, the plan's case {} has seed {}: it belongs to another plan",
                    r.index, r.seed, c.index, c.seed
                ),
            });
        }
        out.push(Some(r));
    }
    Ok(out)
}

/// Merge the cases of the sweep in `dir`.
pub fn merge(dir: &Path) -> Result<MergeReport, SweepError> {
    let plan = SweepPlan::read(dir)?;
    let records = read_records(dir, &plan)?;
    let mut groups: Vec<String> = Vec::new();
    let mut sensors: Vec<SensorChannel> = Vec::new();
    for r in records.iter().flatten() {
        for g in &r.groups {
            if !groups.contains(g) {
                groups.push(g.clone());
            }
        }
        for s in &r.sensors {
            if !sensors.iter().any(|x| x.name == s.name) {
                sensors.push(s.clone());
            }
        }
    }
    let meta = vec![(
        "thermal_creak.sweep",
        serde_json::json!({
            "seed": plan.seed,
            "samples": plan.samples,
            "structure": plan.structure.display().to_string(),
            "load": plan.load.display().to_string(),
            "vary": plan.vary,
        })
        .to_string(),
    )];
    let cases_path = dir.join("cases.parquet");
    cases_table(&plan, &records).write(&cases_path, &meta)?;
    let events_path = dir.join("events.parquet");
    let events = events_table(&records, &groups, &sensors);
    events.write(&events_path, &meta)?;
    let stats_path = dir.join("stats.json");
    let stats = SweepStats::compute(&plan, &records, &sensors);
    stats.write(&stats_path)?;
    let completed = records
        .iter()
        .flatten()
        .filter(|r| r.status == super::CaseStatus::Completed)
        .count();
    let present = records.iter().flatten().count();
    Ok(MergeReport {
        cases: plan.cases.len(),
        completed,
        failed: present - completed,
        missing: records.len() - present,
        events: records.iter().flatten().map(|r| r.events.len()).sum(),
        files: vec![cases_path, events_path, stats_path],
    })
}

fn cases_table(plan: &SweepPlan, records: &[Option<CaseRecord>]) -> Table {
    let mut t = Table::default();
    let n = plan.cases.len();
    t.i64("case", "", (0..n).map(|i| Some(i as i64)).collect());
    t.u64(
        "seed",
        plan.cases
            .iter()
            .map(|c| u64::from_str_radix(c.seed.trim_start_matches("0x"), 16).ok())
            .collect(),
    );
    for p in &plan.parameters {
        let base = p
            .base
            .map(super::toml_sites::float_text)
            .unwrap_or_default();
        t.f64(
            &p.name,
            &p.unit,
            plan.cases
                .iter()
                .map(|c| c.values.get(&p.name).copied())
                .collect(),
            &[("spec", p.spec.as_str()), ("base", base.as_str())],
        );
    }
    fn done(r: &Option<CaseRecord>) -> Option<&CaseRecord> {
        r.as_ref()
            .filter(|r| r.status == super::CaseStatus::Completed)
    }
    t.str(
        "status",
        records
            .iter()
            .map(|r| {
                Some(
                    r.as_ref()
                        .map_or("missing", |r| r.status.keyword())
                        .to_string(),
                )
            })
            .collect(),
    );
    t.str(
        "message",
        records
            .iter()
            .map(|r| r.as_ref().and_then(|r| r.message.clone()))
            .collect(),
    );
    t.i64(
        "events",
        "",
        records
            .iter()
            .map(|r| done(r).map(|r| r.events.len() as i64))
            .collect(),
    );
    let per_case = |f: &dyn Fn(&CaseRecord) -> Option<f64>| -> Vec<Option<f64>> {
        records.iter().map(|r| done(r).and_then(f)).collect()
    };
    t.f64(
        "energy_released",
        "J",
        per_case(&|r| Some(r.events.iter().map(|e| e.event.energy_released).sum())),
        &[],
    );
    t.i64(
        "heating_events",
        "",
        records
            .iter()
            .map(|r| {
                done(r).map(|r| {
                    r.events
                        .iter()
                        .filter(|e| e.mean_temperature_rate_k_per_s > 0.0)
                        .count() as i64
                })
            })
            .collect(),
    );
    t.f64(
        "first_event_time",
        "s",
        per_case(&|r| r.events.first().map(|e| e.event.t)),
        &[],
    );
    t.str(
        "first_joint",
        records
            .iter()
            .map(|r| done(r).and_then(|r| r.events.first().map(|e| e.event.joint.clone())))
            .collect(),
    );
    t.f64(
        "min_abs_dT",
        "K",
        per_case(&|r| {
            r.events
                .iter()
                .map(|e| (e.event.mean_temperature_k - r.reference_temperature_k).abs())
                .min_by(f64::total_cmp)
        }),
        &[],
    );
    t.f64(
        "simulated_seconds",
        "s",
        per_case(&|r| Some(r.simulated_seconds)),
        &[],
    );
    t.f64(
        "wall_seconds",
        "s",
        records
            .iter()
            .map(|r| r.as_ref().map(|r| r.wall_seconds))
            .collect(),
        &[],
    );
    t
}

fn events_table(
    records: &[Option<CaseRecord>],
    groups: &[String],
    sensors: &[SensorChannel],
) -> Table {
    let rows: Vec<(&CaseRecord, usize)> = records
        .iter()
        .flatten()
        .filter(|r| r.status == super::CaseStatus::Completed)
        .flat_map(|r| (0..r.events.len()).map(move |k| (r, k)))
        .collect();
    let mut t = Table::default();
    let col = |f: &dyn Fn(&CaseRecord, usize) -> Option<f64>| -> Vec<Option<f64>> {
        rows.iter().map(|&(r, k)| f(r, k)).collect()
    };
    t.i64(
        "case",
        "",
        rows.iter().map(|&(r, _)| Some(r.index as i64)).collect(),
    );
    t.i64(
        "event",
        "",
        rows.iter().map(|&(_, k)| Some(k as i64)).collect(),
    );
    t.str(
        "joint",
        rows.iter()
            .map(|&(r, k)| Some(r.events[k].event.joint.clone()))
            .collect(),
    );
    t.f64("t", "s", col(&|r, k| Some(r.events[k].event.t)), &[]);
    t.f64(
        "stick_time",
        "s",
        col(&|r, k| r.events[k].event.stick_time),
        &[],
    );
    t.f64(
        "duration",
        "s",
        col(&|r, k| r.events[k].event.duration),
        &[],
    );
    t.i8(
        "direction",
        "",
        rows.iter()
            .map(|&(r, k)| Some(r.events[k].event.direction.signum() as i8))
            .collect(),
    );
    t.f64("step", "m", col(&|r, k| Some(r.events[k].event.step)), &[]);
    t.f64(
        "force_before",
        "N",
        col(&|r, k| Some(r.events[k].event.force_before)),
        &[],
    );
    t.f64(
        "force_after",
        "N",
        col(&|r, k| Some(r.events[k].event.force_after)),
        &[],
    );
    t.f64(
        "energy_released",
        "J",
        col(&|r, k| Some(r.events[k].event.energy_released)),
        &[],
    );
    t.f64(
        "friction_work",
        "J",
        col(&|r, k| Some(r.events[k].event.friction_work)),
        &[],
    );
    t.f64(
        "mean_temperature",
        "K",
        col(&|r, k| Some(r.events[k].event.mean_temperature_k)),
        &[],
    );
    t.f64(
        "dT",
        "K",
        col(&|r, k| Some(r.events[k].event.mean_temperature_k - r.reference_temperature_k)),
        &[],
    );
    t.f64(
        "abs_dT",
        "K",
        col(&|r, k| Some((r.events[k].event.mean_temperature_k - r.reference_temperature_k).abs())),
        &[],
    );
    t.f64(
        "mean_temperature_rate",
        "K/s",
        col(&|r, k| Some(r.events[k].mean_temperature_rate_k_per_s)),
        &[],
    );
    t.bool(
        "heating",
        rows.iter()
            .map(|&(r, k)| Some(r.events[k].mean_temperature_rate_k_per_s > 0.0))
            .collect(),
    );
    for g in groups {
        t.f64(
            &format!("temperature_{g}"),
            "K",
            col(&|r, k| {
                let i = r.groups.iter().position(|x| x == g)?;
                r.events[k].group_temperatures_k.get(i).copied()
            }),
            &[],
        );
    }
    for s in sensors {
        t.f64(
            &format!("peak_{}", s.name),
            &s.unit,
            col(&|r, k| {
                let i = r.sensors.iter().position(|x| x.name == s.name)?;
                r.events[k].sensor_peaks.get(i).copied().flatten()
            }),
            &[],
        );
    }
    t
}
