//! `creak report SWEEP`: the distributions of a sweep as figures (PNG, in `SWEEP/plots/`)
//! and a self-contained `SWEEP/report.html`.
//!
//! What a designer asks of a sweep: how many events per thermal cycle, at what |dT| from
//! `T_ref`, heating or cooling, how large (step, released energy), felt where (peak per
//! sensor), and which joints slip how often. The figures are drawn from the case records
//! (`cases/case_NNNNNN/sweep_case.json`), the same data `creak sweep merge` writes to
//! Parquet, so the report and the tables agree.
//!
//! A *thermal cycle* is one period of the load's `cycle:` profile (the number of periods
//! a case's simulated time spans, at least one); a load without a cycle profile (a ramp,
//! an exponential approach, a table, an environment run such as a sunrise or a chamber
//! day) is one thermal transient, so its events per cycle are its events per case.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use crate::load::LoadProfile;
use crate::plot::Histogram;
use crate::report::{escape, format_number, html_head, inline_png};
use crate::scenario::{LoadFile, TemperatureSpec};

use super::merge::{channels, read_records};
use super::plan::SweepPlan;
use super::record::{CaseRecord, CaseStatus};
use super::stats::{Summary, SweepStats};
use super::SweepError;

/// How a sweep's cases count thermal cycles.
#[derive(Clone, Debug, PartialEq)]
pub enum CycleBasis {
    /// The load's `cycle:` profile: cycles of this period (s), at most this many.
    Profile {
        /// Period of one heat/cool cycle (s).
        period: f64,
        /// Cycles the profile prescribes.
        cycles: u32,
    },
    /// One thermal transient per run.
    PerRun,
}

impl CycleBasis {
    /// The basis of a load file: the longest-period cycle profile it uses, if any.
    pub fn of_load(load: &LoadFile) -> Self {
        let TemperatureSpec::Prescribed { uniform, groups } = &load.temperature else {
            return CycleBasis::PerRun;
        };
        uniform
            .iter()
            .chain(groups.values())
            .filter_map(|p| match p {
                LoadProfile::Cycle(c) if c.cycles > 0 => Some((c.t_on + c.t_off, c.cycles)),
                _ => None,
            })
            .filter(|(period, _)| period.is_finite() && *period > 0.0)
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .map_or(CycleBasis::PerRun, |(period, cycles)| CycleBasis::Profile {
                period,
                cycles,
            })
    }

    /// The cycles a run of `simulated` seconds spans (at least one).
    pub fn cycles(&self, simulated: f64) -> f64 {
        match *self {
            CycleBasis::PerRun => 1.0,
            CycleBasis::Profile { period, cycles } => {
                let started = (simulated / period).ceil().max(1.0);
                started.min(f64::from(cycles.max(1)))
            }
        }
    }

    fn describe(&self) -> String {
        match self {
            CycleBasis::PerRun => {
                "one thermal transient per run (the load has no cycle profile)".into()
            }
            CycleBasis::Profile { period, cycles } => format!(
                "the load's cycle profile: period {} s, {cycles} cycle(s)",
                format_number(*period)
            ),
        }
    }
}

/// What `creak report SWEEP` wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepReport {
    /// `SWEEP/report.html`.
    pub html: PathBuf,
    /// The figures (`SWEEP/plots/*.png`).
    pub plots: Vec<PathBuf>,
    /// The figures over the completed cases.
    pub stats: SweepStats,
    /// Events per thermal cycle of each completed case, in case order.
    pub events_per_cycle: Vec<f64>,
    /// How cycles were counted.
    pub basis: CycleBasis,
}

/// The sample figures a report draws, from the completed cases.
struct Samples {
    per_cycle: Vec<f64>,
    critical: Vec<f64>,
    heating: Vec<f64>,
    cooling: Vec<f64>,
    steps_um: Vec<f64>,
    energy: Vec<f64>,
}

fn samples(done: &[&CaseRecord], basis: &CycleBasis) -> Samples {
    let abs_dt = |r: &CaseRecord, m: f64| (m - r.reference_temperature_k).abs();
    let mut s = Samples {
        per_cycle: Vec::new(),
        critical: Vec::new(),
        heating: Vec::new(),
        cooling: Vec::new(),
        steps_um: Vec::new(),
        energy: Vec::new(),
    };
    for r in done {
        s.per_cycle
            .push(r.events.len() as f64 / basis.cycles(r.simulated_seconds));
        let dts = r
            .events
            .iter()
            .map(|e| abs_dt(r, e.event.mean_temperature_k));
        if let Some(c) = dts.min_by(f64::total_cmp) {
            s.critical.push(c);
        }
        for e in &r.events {
            let dt = abs_dt(r, e.event.mean_temperature_k);
            match e.mean_temperature_rate_k_per_s {
                x if x > 0.0 => s.heating.push(dt),
                x if x < 0.0 => s.cooling.push(dt),
                _ => {}
            }
            s.steps_um.push(e.event.step.abs() * 1e6);
            s.energy.push(e.event.energy_released);
        }
    }
    s
}

/// Draw one histogram into `plots/`, or say why not (no finite value).
fn draw(
    plots: &Path,
    file: &str,
    h: Histogram,
    out: &mut Vec<PathBuf>,
    skipped: &mut Vec<String>,
) -> Result<(), SweepError> {
    let path = plots.join(file);
    if h.binned().is_none() {
        skipped.push(format!("{file}: no value to draw"));
        return Ok(());
    }
    h.save_png(&path).map_err(|e| SweepError::Output {
        path: path.clone(),
        message: e.to_string(),
    })?;
    out.push(path);
    Ok(())
}

fn figures(
    dir: &Path,
    stats: &SweepStats,
    s: &Samples,
    done: &[&CaseRecord],
) -> Result<(Vec<PathBuf>, Vec<String>), SweepError> {
    let plots = dir.join("plots");
    std::fs::create_dir_all(&plots).map_err(|e| SweepError::io(&plots, e))?;
    let (mut out, mut skipped) = (Vec::new(), Vec::new());
    let integer_counts = s.per_cycle.iter().all(|x| x.fract() == 0.0);
    let figs = [
        (
            "events_per_cycle.png",
            Histogram::new("Events per thermal cycle")
                .labels("events per cycle", "cases")
                .sample("cases", &s.per_cycle)
                .integer(integer_counts),
        ),
        (
            "abs_dt_at_events.png",
            Histogram::new("|T_mean - T_ref| at each event: heating and cooling")
                .labels("|dT| (K)", "events")
                .sample("heating", &s.heating)
                .sample("cooling", &s.cooling),
        ),
        (
            "critical_abs_dt.png",
            Histogram::new("Critical |dT|: the first event's |dT| per case")
                .labels("critical |dT| (K)", "cases")
                .sample("cases", &s.critical),
        ),
        (
            "steps.png",
            Histogram::new("Slip step per event")
                .labels("|step| (um)", "events")
                .sample("events", &s.steps_um),
        ),
        (
            "energy_released.png",
            Histogram::new("Energy released per event")
                .labels("energy (J)", "events")
                .sample("events", &s.energy),
        ),
    ];
    for (file, h) in figs {
        draw(&plots, file, h, &mut out, &mut skipped)?;
    }
    for (k, (name, fig)) in stats.sensor_peaks.iter().enumerate() {
        let peaks: Vec<f64> = done
            .iter()
            .flat_map(|r| {
                let i = r.sensors.iter().position(|x| &x.name == name);
                r.events
                    .iter()
                    .filter_map(move |e| i.and_then(|i| e.sensor_peaks.get(i).copied().flatten()))
            })
            .collect();
        let h = Histogram::new(format!("Peak response per event: {name}"))
            .labels(format!("peak ({})", fig.unit), "events")
            .sample("events", &peaks);
        draw(
            &plots,
            &format!("peak_{k:02}.png"),
            h,
            &mut out,
            &mut skipped,
        )?;
    }
    Ok((out, skipped))
}

fn summary_row(html: &mut String, label: &str, unit: &str, s: &Summary) {
    let f = |x: Option<f64>| x.map_or("–".to_string(), format_number);
    let _ = writeln!(
        html,
        "<tr><td class=\"k\">{}</td><td class=\"k\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
        escape(label),
        escape(unit),
        s.n,
        f(s.mean),
        f(s.sd),
        f(s.min),
        f(s.p05),
        f(s.p50),
        f(s.p95),
        f(s.max)
    );
}

fn distributions_table(html: &mut String, stats: &SweepStats, per_cycle: &Summary) {
    html.push_str("<h2>Distributions</h2>\n<table id=\"distributions\">\n<tr><th>figure</th><th>unit</th><th>n</th><th>mean</th><th>sd</th><th>min</th><th>5 %</th><th>median</th><th>95 %</th><th>max</th></tr>\n");
    summary_row(html, "events per thermal cycle", "1/cycle", per_cycle);
    summary_row(html, "events per case", "–", &stats.events_per_case);
    summary_row(
        html,
        "events per simulated hour",
        "1/h",
        &stats.events_per_hour,
    );
    summary_row(html, "|dT| at events", "K", &stats.abs_dt_k);
    summary_row(html, "|step| per event", "m", &stats.step_m);
    summary_row(
        html,
        "energy released per event",
        "J",
        &stats.energy_released_j,
    );
    summary_row(
        html,
        "energy released per case",
        "J",
        &stats.energy_per_case_j,
    );
    for (name, s) in &stats.sensor_peaks {
        summary_row(html, &format!("peak at {name}"), &s.unit, &s.peak);
    }
    html.push_str("</table>\n");
}

fn split_table(html: &mut String, stats: &SweepStats) {
    let pct = |x: Option<f64>| x.map_or("–".to_string(), |x| format!("{:.1} %", 100.0 * x));
    let k = |x: Option<f64>| x.map_or("–".to_string(), |x| format!("{} K", format_number(x)));
    html.push_str("<table id=\"split\">\n");
    for (key, value) in [
        (
            "cases (completed / failed / not run)",
            format!("{} / {} / {}", stats.completed, stats.failed, stats.missing),
        ),
        (
            "cases without any event",
            pct(stats.fraction_without_events),
        ),
        ("events while heating", pct(stats.heating_fraction)),
        ("events while cooling", pct(stats.cooling_fraction)),
        (
            "critical |dT| (smallest over all cases)",
            k(stats.critical_abs_dt_k),
        ),
    ] {
        let _ = writeln!(
            html,
            "<tr><td class=\"k\">{}</td><td>{}</td></tr>",
            escape(key),
            escape(&value)
        );
    }
    html.push_str("</table>\n");
}

fn joints_table(html: &mut String, stats: &SweepStats) {
    html.push_str("<h2>Which joints slip</h2>\n");
    if stats.joints.is_empty() {
        html.push_str("<p>No joint slipped in any completed case.</p>\n");
        return;
    }
    let mut joints = stats.joints.clone();
    joints.sort_by(|a, b| b.events.cmp(&a.events).then(a.joint.cmp(&b.joint)));
    html.push_str("<table id=\"joints\">\n<tr><th>joint</th><th>events</th><th>cases with events</th><th>share of cases</th><th>first to slip in</th></tr>\n");
    for j in &joints {
        let share = if stats.completed > 0 {
            format!(
                "{:.1} %",
                100.0 * j.cases_with_events as f64 / stats.completed as f64
            )
        } else {
            "–".into()
        };
        let _ = writeln!(
            html,
            "<tr><td class=\"k\">{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            escape(&j.joint),
            j.events,
            j.cases_with_events,
            share,
            j.first_in_cases
        );
    }
    html.push_str("</table>\n");
}

fn sensitivity_table(html: &mut String, stats: &SweepStats) {
    if stats.sensitivity.is_empty() {
        return;
    }
    let f = |x: Option<f64>| x.map_or("–".to_string(), |x| format!("{x:.3}"));
    html.push_str("<h2>Sensitivity</h2>\n<p>Spearman rank correlation of each varied parameter with the case's outcome (– where either side is constant).</p>\n<table id=\"sensitivity\">\n<tr><th>parameter</th><th>with event count</th><th>with released energy</th></tr>\n");
    for s in &stats.sensitivity {
        let _ = writeln!(
            html,
            "<tr><td class=\"k\">{}</td><td>{}</td><td>{}</td></tr>",
            escape(&s.parameter),
            f(s.events),
            f(s.energy_released)
        );
    }
    html.push_str("</table>\n");
}

fn plan_section(html: &mut String, plan: &SweepPlan, basis: &CycleBasis) {
    html.push_str("<h2>Sweep</h2>\n<table id=\"plan\">\n");
    for (key, value) in [
        ("structure", plan.structure.display().to_string()),
        ("load", plan.load.display().to_string()),
        ("cases", plan.samples.to_string()),
        ("seed", plan.seed.to_string()),
        ("cycles counted from", basis.describe()),
    ] {
        let _ = writeln!(
            html,
            "<tr><td class=\"k\">{}</td><td class=\"k\">{}</td></tr>",
            escape(key),
            escape(&value)
        );
    }
    for p in &plan.parameters {
        let _ = writeln!(
            html,
            "<tr><td class=\"k\">varied: {}</td><td class=\"k\">{} ({})</td></tr>",
            escape(&p.name),
            escape(&p.spec),
            escape(&p.unit)
        );
    }
    html.push_str("</table>\n");
}

/// Write `dir/report.html` and `dir/plots/*.png` for the sweep in `dir` (cases run or
/// not: the figures cover the completed ones). `title` defaults to the structure's file
/// name and the sweep folder.
pub fn write_sweep_report(dir: &Path, title: Option<&str>) -> Result<SweepReport, SweepError> {
    let plan = SweepPlan::read(dir)?;
    let load = LoadFile::from_file(&plan.load).map_err(|e| SweepError::Output {
        path: plan.load.clone(),
        message: format!("the sweep's base load cannot be read: {e}"),
    })?;
    let basis = CycleBasis::of_load(&load);
    let records = read_records(dir, &plan)?;
    let (_, sensors) = channels(&records);
    let stats = SweepStats::compute(&plan, &records, &sensors);
    let done: Vec<&CaseRecord> = records
        .iter()
        .flatten()
        .filter(|r| r.status == CaseStatus::Completed)
        .collect();
    let s = samples(&done, &basis);
    let (plots, skipped) = figures(dir, &stats, &s, &done)?;
    let title = title.map_or_else(
        || {
            format!(
                "Sweep of {} ({})",
                plan.structure.file_name().map_or_else(
                    || plan.structure.display().to_string(),
                    |n| n.to_string_lossy().into_owned()
                ),
                dir.display()
            )
        },
        str::to_string,
    );
    let mut html = html_head(&title);
    plan_section(&mut html, &plan, &basis);
    let per_cycle = Summary::of(s.per_cycle.iter().copied());
    split_table(&mut html, &stats);
    distributions_table(&mut html, &stats, &per_cycle);
    joints_table(&mut html, &stats);
    sensitivity_table(&mut html, &stats);
    html.push_str("<h2>Figures</h2>\n");
    for p in &plots {
        let bytes = std::fs::read(p).map_err(|e| SweepError::io(p, e))?;
        let name = p.strip_prefix(dir).unwrap_or(p).display().to_string();
        html.push_str(&inline_png(&name, &bytes));
    }
    for why in &skipped {
        let _ = writeln!(html, "<p>Not drawn: {}</p>", escape(why));
    }
    html.push_str("</body></html>\n");
    let path = dir.join("report.html");
    std::fs::write(&path, html).map_err(|e| SweepError::io(&path, e))?;
    Ok(SweepReport {
        html: path,
        plots,
        stats,
        events_per_cycle: s.per_cycle,
        basis,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cycles_count_started_periods_within_the_profile() {
        let b = CycleBasis::Profile {
            period: 100.0,
            cycles: 3,
        };
        assert_eq!(b.cycles(50.0), 1.0);
        assert_eq!(b.cycles(100.0), 1.0);
        assert_eq!(b.cycles(150.0), 2.0);
        assert_eq!(b.cycles(1e6), 3.0);
        assert_eq!(b.cycles(0.0), 1.0);
        assert_eq!(CycleBasis::PerRun.cycles(1e6), 1.0);
    }
}
