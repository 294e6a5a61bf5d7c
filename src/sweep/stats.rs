//! `SWEEP/stats.json`: the distribution figures of a sweep over its completed cases.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use super::plan::SweepPlan;
use super::record::{CaseRecord, CaseStatus, SensorChannel};
use super::SweepError;

/// Summary of a sample: count, mean, standard deviation and quantiles (linear
/// interpolation between order statistics). `None` figures when the sample is empty.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Sample size.
    pub n: usize,
    /// Mean.
    pub mean: Option<f64>,
    /// Standard deviation (n - 1).
    pub sd: Option<f64>,
    /// Minimum.
    pub min: Option<f64>,
    /// 5 % quantile.
    pub p05: Option<f64>,
    /// Median.
    pub p50: Option<f64>,
    /// 95 % quantile.
    pub p95: Option<f64>,
    /// Maximum.
    pub max: Option<f64>,
}

impl Summary {
    /// The summary of `values` (non-finite values dropped).
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let q = |p: f64| {
            (n > 0).then(|| {
                let x = p * (n - 1) as f64;
                let (i, f) = (x.floor() as usize, x - x.floor());
                if i + 1 < n {
                    v[i] + f * (v[i + 1] - v[i])
                } else {
                    v[i]
                }
            })
        };
        let mean = (n > 0).then(|| v.iter().sum::<f64>() / n as f64);
        let sd = mean
            .filter(|_| n > 1)
            .map(|m| (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1) as f64).sqrt());
        Self {
            n,
            mean,
            sd,
            min: v.first().copied(),
            p05: q(0.05),
            p50: q(0.5),
            p95: q(0.95),
            max: v.last().copied(),
        }
    }
}

/// Peak responses of one sensor over the events.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SensorFigures {
    /// The sensor's unit.
    pub unit: String,
    /// Its peak per event.
    pub peak: Summary,
}

/// Slips of one joint over the sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointFigures {
    /// The joint.
    pub joint: String,
    /// Its events over all completed cases.
    pub events: usize,
    /// Completed cases in which it slips at least once.
    pub cases_with_events: usize,
    /// Completed cases in which it slips first.
    pub first_in_cases: usize,
}

/// Rank correlation of one varied parameter with the outcomes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sensitivity {
    /// The parameter.
    pub parameter: String,
    /// Spearman's rho with the case's event count (`None` when either is constant).
    pub events: Option<f64>,
    /// Spearman's rho with the case's released energy.
    pub energy_released: Option<f64>,
}

/// `stats.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepStats {
    /// Cases in the plan.
    pub cases: usize,
    /// Completed cases (the sample of every figure below).
    pub completed: usize,
    /// Failed or diverged cases.
    pub failed: usize,
    /// Cases without a record (not run, or interrupted).
    pub missing: usize,
    /// Events per case.
    pub events_per_case: Summary,
    /// Events per simulated hour.
    pub events_per_hour: Summary,
    /// Fraction of completed cases without any event.
    pub fraction_without_events: Option<f64>,
    /// |T_mean - T_ref| at each event (K).
    pub abs_dt_k: Summary,
    /// The smallest |T_mean - T_ref| at which any case creaks (K).
    pub critical_abs_dt_k: Option<f64>,
    /// Fraction of events while the mean temperature rises.
    pub heating_fraction: Option<f64>,
    /// Fraction of events while it falls.
    pub cooling_fraction: Option<f64>,
    /// |step| of each event (m).
    pub step_m: Summary,
    /// Energy released by each event (J).
    pub energy_released_j: Summary,
    /// Energy released per case (J).
    pub energy_per_case_j: Summary,
    /// Peak response per sensor (its unit), over the events.
    pub sensor_peaks: BTreeMap<String, SensorFigures>,
    /// Which joints slip, how often, and which first.
    pub joints: Vec<JointFigures>,
    /// Rank correlations of the varied parameters.
    pub sensitivity: Vec<Sensitivity>,
}

/// Average ranks (ties share their mean rank).
fn ranks(x: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..x.len()).collect();
    idx.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && x[idx[j + 1]] == x[idx[i]] {
            j += 1;
        }
        let mean = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = mean;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation (`None` for fewer than 3 pairs or a constant side).
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 3 {
        return None;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let n = x.len() as f64;
    let (mx, my) = (rx.iter().sum::<f64>() / n, ry.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

fn fraction(part: usize, whole: usize) -> Option<f64> {
    (whole > 0).then(|| part as f64 / whole as f64)
}

impl SweepStats {
    /// The figures of `records` (the cases of `plan`, `None` when missing).
    pub fn compute(
        plan: &SweepPlan,
        records: &[Option<CaseRecord>],
        sensors: &[SensorChannel],
    ) -> Self {
        let done: Vec<&CaseRecord> = records
            .iter()
            .flatten()
            .filter(|r| r.status == CaseStatus::Completed)
            .collect();
        let present = records.iter().flatten().count();
        let events = || {
            done.iter()
                .flat_map(|r| r.events.iter().map(move |e| (*r, e)))
        };
        let abs_dt = || {
            events().map(|(r, e)| (e.event.mean_temperature_k - r.reference_temperature_k).abs())
        };
        let total = events().count();
        let heating = events()
            .filter(|(_, e)| e.mean_temperature_rate_k_per_s > 0.0)
            .count();
        let cooling = events()
            .filter(|(_, e)| e.mean_temperature_rate_k_per_s < 0.0)
            .count();
        let energy = |r: &CaseRecord| {
            r.events
                .iter()
                .map(|e| e.event.energy_released)
                .sum::<f64>()
        };
        let mut joints: Vec<JointFigures> = Vec::new();
        for r in &done {
            for (k, e) in r.events.iter().enumerate() {
                let j = match joints.iter_mut().position(|j| j.joint == e.event.joint) {
                    Some(i) => &mut joints[i],
                    None => {
                        joints.push(JointFigures {
                            joint: e.event.joint.clone(),
                            events: 0,
                            cases_with_events: 0,
                            first_in_cases: 0,
                        });
                        joints.last_mut().expect("just pushed")
                    }
                };
                j.events += 1;
                if k == 0 {
                    j.first_in_cases += 1;
                }
                if !r.events[..k].iter().any(|p| p.event.joint == e.event.joint) {
                    j.cases_with_events += 1;
                }
            }
        }
        let counts: Vec<f64> = done.iter().map(|r| r.events.len() as f64).collect();
        let energies: Vec<f64> = done.iter().map(|r| energy(r)).collect();
        let sensitivity = plan
            .parameters
            .iter()
            .map(|p| {
                let x: Vec<f64> = done
                    .iter()
                    .map(|r| {
                        plan.cases[r.index]
                            .values
                            .get(&p.name)
                            .copied()
                            .unwrap_or(f64::NAN)
                    })
                    .collect();
                Sensitivity {
                    parameter: p.name.clone(),
                    events: spearman(&x, &counts),
                    energy_released: spearman(&x, &energies),
                }
            })
            .collect();
        let sensor_peaks = sensors
            .iter()
            .map(|s| {
                let peaks = events().filter_map(|(r, e)| {
                    let i = r.sensors.iter().position(|x| x.name == s.name)?;
                    e.sensor_peaks.get(i).copied().flatten()
                });
                (
                    s.name.clone(),
                    SensorFigures {
                        unit: s.unit.clone(),
                        peak: Summary::of(peaks),
                    },
                )
            })
            .collect();
        Self {
            cases: records.len(),
            completed: done.len(),
            failed: present - done.len(),
            missing: records.len() - present,
            events_per_case: Summary::of(counts.iter().copied()),
            events_per_hour: Summary::of(
                done.iter()
                    .filter(|r| r.simulated_seconds > 0.0)
                    .map(|r| r.events.len() as f64 * 3600.0 / r.simulated_seconds),
            ),
            fraction_without_events: fraction(
                done.iter().filter(|r| r.events.is_empty()).count(),
                done.len(),
            ),
            abs_dt_k: Summary::of(abs_dt()),
            critical_abs_dt_k: abs_dt().min_by(f64::total_cmp),
            heating_fraction: fraction(heating, total),
            cooling_fraction: fraction(cooling, total),
            step_m: Summary::of(events().map(|(_, e)| e.event.step.abs())),
            energy_released_j: Summary::of(events().map(|(_, e)| e.event.energy_released)),
            energy_per_case_j: Summary::of(energies.iter().copied()),
            sensor_peaks,
            joints,
            sensitivity,
        }
    }

    /// Write it as JSON.
    pub fn write(&self, path: &Path) -> Result<(), SweepError> {
        let text = serde_json::to_string_pretty(self).map_err(|e| SweepError::io(path, e))?;
        std::fs::write(path, text + "\n").map_err(|e| SweepError::io(path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_and_ranks() {
        let s = Summary::of([3.0, 1.0, 2.0, 4.0, f64::NAN]);
        assert_eq!(
            (s.n, s.min, s.p50, s.max),
            (4, Some(1.0), Some(2.5), Some(4.0))
        );
        assert_eq!(ranks(&[10.0, 20.0, 10.0]), vec![1.5, 3.0, 1.5]);
        assert_eq!(
            spearman(&[1.0, 2.0, 3.0, 4.0], &[1.0, 4.0, 9.0, 16.0]),
            Some(1.0)
        );
        assert_eq!(spearman(&[1.0, 2.0, 3.0], &[5.0, 5.0, 5.0]), None);
        let r = spearman(&[1.0, 2.0, 3.0, 4.0], &[4.0, 3.0, 2.0, 1.0]).unwrap();
        assert!((r + 1.0).abs() < 1e-15);
    }
}
