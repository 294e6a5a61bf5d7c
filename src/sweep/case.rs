//! Running one case from its input files, as `creak run` would, and adding each event's
//! thermal context.

use std::path::Path;

use crate::driver::{
    run_fixed, run_multirate, scene_for_load, DriverError, FixedRunOptions, MultirateOptions,
};
use crate::rundir::InputFile;
use crate::scenario::{LoadFile, TemperatureField};
use crate::structure::Structure;

use super::plan::{CaseRunOptions, Integrator};
use super::record::{read_run_outputs, CaseEvent, CaseRecord, CaseStatus};

/// Run the case whose inputs are `structure_path` and `load_path` into the run directory
/// `out`: the same scene, field, instruments and driver options as `creak run FILE --load
/// LOAD --out DIR` (with `--integrator`, `--sample-every`, `--scan-dt`, `--max-window`
/// from `opts`), so the case reruns by hand bit for bit. Fills the run part of `record`.
pub(crate) fn run_case_files(
    structure_path: &Path,
    load_path: &Path,
    out: &Path,
    opts: &CaseRunOptions,
    record: &mut CaseRecord,
) -> Result<(), (CaseStatus, String)> {
    let fail = |e: &dyn std::fmt::Display| (CaseStatus::Failed, e.to_string());
    let structure = crate::urdf::load_file(structure_path).map_err(|e| fail(&e))?;
    let load = LoadFile::from_file(load_path).map_err(|e| fail(&e))?;
    let t_end = load
        .t_end
        .ok_or_else(|| fail(&"the load file gives no end time"))?;
    let scene = scene_for_load(&structure, &load).map_err(|e| fail(&e))?;
    let field = TemperatureField::new(&structure, &load, Some(t_end)).map_err(|e| fail(&e))?;
    // Each case draws its own sensor noise, from its seed (`0x` and 16 hex digits).
    let noise_seed = u64::from_str_radix(record.seed.trim_start_matches("0x"), 16)
        .map_err(|e| fail(&format!("case seed `{}`: {e}", record.seed)))?;
    let instruments = load
        .instrumentation(&structure)
        .map_err(|e| fail(&e))?
        .with_noise_seed(noise_seed);
    let with_sensors = !instruments.is_empty();
    let fixed = FixedRunOptions {
        t_end,
        sample_every: opts.sample_every,
        load_name: load_path.display().to_string(),
        structure_file: InputFile::record(structure_path).ok(),
        load_file: InputFile::record(load_path).ok(),
        start_in_equilibrium: true,
        instruments: Some(instruments),
        ..FixedRunOptions::default()
    };
    let mut quiet = |_: f64, _: f64, _: usize| {};
    let result = match opts.integrator {
        Integrator::Fixed => run_fixed(&structure, &scene, &field, &fixed, out, &mut quiet),
        Integrator::Multirate => {
            let mr = MultirateOptions {
                scan_dt: opts.scan_dt.unwrap_or((t_end / 2000.0).min(0.5)),
                max_window: opts.max_window,
                ..MultirateOptions::default()
            };
            run_multirate(&structure, &scene, &field, &fixed, &mr, out, &mut quiet)
        }
    };
    match result {
        Ok(_) => {}
        Err(e @ DriverError::Diverged { .. }) => return Err((CaseStatus::Diverged, e.to_string())),
        Err(e) => return Err(fail(&e)),
    }
    let outputs = read_run_outputs(out, &structure, with_sensors).map_err(|e| fail(&e))?;
    if outputs.status != "completed" {
        return Err(fail(&format!("summary.json says `{}`", outputs.status)));
    }
    let groups = structure.groups();
    record.events = outputs
        .events
        .into_iter()
        .zip(outputs.peaks)
        .map(|(event, sensor_peaks)| {
            let (group_temperatures_k, rate) =
                thermal_context(&structure, &field, &groups, event.t, t_end);
            CaseEvent {
                event,
                group_temperatures_k,
                mean_temperature_rate_k_per_s: rate,
                sensor_peaks,
            }
        })
        .collect();
    record.simulated_seconds = outputs.simulated_seconds;
    record.steps = outputs.steps;
    record.reference_temperature_k = structure.reference_temperature();
    record.groups = groups;
    record.sensors = outputs.sensors;
    Ok(())
}

/// The mean member temperature at `t` (K), as the drivers write it into `events.json`.
fn mean_member_temperature(field: &TemperatureField, t: f64, buf: &mut Vec<f64>) -> f64 {
    field.member_temperatures(t, buf);
    if buf.is_empty() {
        field.reference()
    } else {
        buf.iter().sum::<f64>() / buf.len() as f64
    }
}

/// Each group's mean temperature at `t` (K) and the rate of the mean member temperature
/// (K/s, a central difference over `1e-6 max(t_end, 1 s)`; one-sided at the start).
fn thermal_context(
    structure: &Structure,
    field: &TemperatureField,
    groups: &[String],
    t: f64,
    t_end: f64,
) -> (Vec<f64>, f64) {
    let (mut tm, mut tc) = (Vec::new(), Vec::new());
    field.member_temperatures(t, &mut tm);
    field.cable_temperatures(t, &mut tc);
    let temps = groups
        .iter()
        .map(|g| {
            let (sum, n) = structure
                .members()
                .iter()
                .zip(&tm)
                .filter(|(m, _)| &m.group == g)
                .map(|(_, t)| *t)
                .chain(
                    structure
                        .cables()
                        .iter()
                        .zip(&tc)
                        .filter(|(c, _)| &c.group == g)
                        .map(|(_, t)| *t),
                )
                .fold((0.0, 0usize), |(s, n), t| (s + t, n + 1));
            sum / n.max(1) as f64
        })
        .collect();
    let h = 1e-6 * t_end.max(1.0);
    let (a, b) = ((t - h).max(0.0), t + h);
    let rate = (mean_member_temperature(field, b, &mut tm)
        - mean_member_temperature(field, a, &mut tm))
        / (b - a);
    (temps, rate)
}
