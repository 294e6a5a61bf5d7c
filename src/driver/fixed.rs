//! Brute-force stepping at one `dt`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::scenario::TemperatureField;
use crate::scene::{CreakWorld, LoweredScene, NodeId};
use crate::structure::Structure;

use super::output::{write_json, EventRecord, RunSummary};
use super::DriverError;

/// Options of [`run_fixed`].
#[derive(Clone, Debug, PartialEq)]
pub struct FixedRunOptions {
    /// End time (s).
    pub t_end: f64,
    /// Write a history row every this many steps.
    pub sample_every: u64,
    /// Nodes whose accelerations go into the histories (default: each joint's pin).
    pub accel_nodes: Vec<String>,
    /// Name of the load file (for the summary).
    pub load_name: String,
    /// Stop when stored + kinetic energy exceeds this multiple of
    /// `max(|thermal work|, initial energy, 1e-12 J)` (energy blow-up).
    pub energy_bound: f64,
}

impl Default for FixedRunOptions {
    fn default() -> Self {
        Self {
            t_end: 1.0,
            sample_every: 10,
            accel_nodes: Vec::new(),
            load_name: String::new(),
            energy_bound: 1e3,
        }
    }
}

/// Progress callback: `(simulated time, end time, events so far)`.
pub type Progress<'a> = &'a mut dyn FnMut(f64, f64, usize);

fn io(path: &Path) -> impl Fn(std::io::Error) -> DriverError + '_ {
    move |e| DriverError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Run the scene of `structure` (lowered as `scene`) through `field` from 0 to
/// `opts.t_end` at the scene's `dt`, writing `events.json`, `histories.csv` and
/// `summary.json` into `out`. Histories are streamed, so a run that diverges leaves what it
/// recorded on disk (and the summary says `diverged`).
pub fn run_fixed(
    structure: &Structure,
    scene: &LoweredScene,
    field: &TemperatureField,
    opts: &FixedRunOptions,
    out: &Path,
    progress: Progress<'_>,
) -> Result<RunSummary, DriverError> {
    if !(opts.t_end.is_finite() && opts.t_end > 0.0) {
        return Err(DriverError::OutOfRange {
            option: "t_end",
            value: opts.t_end,
            range: "(0, inf) s".into(),
        });
    }
    if opts.sample_every == 0 {
        return Err(DriverError::OutOfRange {
            option: "sample_every",
            value: 0.0,
            range: "at least 1 step".into(),
        });
    }
    std::fs::create_dir_all(out).map_err(io(out))?;
    let started = Instant::now();
    let solver = *scene.model.solver();
    let mut world = CreakWorld::new(&scene.model)?;

    // Sensor nodes.
    let names: Vec<String> = if opts.accel_nodes.is_empty() {
        let mut v: Vec<String> = structure
            .friction_joints()
            .iter()
            .map(|j| structure.node(j.pin).name.clone())
            .collect();
        v.dedup();
        v
    } else {
        opts.accel_nodes.clone()
    };
    let mut accel_ids = Vec::new();
    for n in &names {
        let id = structure
            .node_by_name(n)
            .ok_or_else(|| DriverError::UnknownNode { name: n.clone() })?;
        accel_ids.push(NodeId(id.index()));
    }

    // Group columns for temperatures.
    let groups = structure.groups();
    let member_group: Vec<usize> = structure
        .members()
        .iter()
        .map(|m| groups.iter().position(|g| *g == m.group).unwrap_or(0))
        .collect();
    let cable_group: Vec<usize> = structure
        .cables()
        .iter()
        .map(|c| groups.iter().position(|g| *g == c.group).unwrap_or(0))
        .collect();

    let hist_path: PathBuf = out.join("histories.csv");
    let mut hist = std::io::BufWriter::new(std::fs::File::create(&hist_path).map_err(io(&hist_path))?);
    let mut header = String::from("t_s");
    for g in &groups {
        header.push_str(&format!(",T_{g}_K"));
    }
    for j in structure.friction_joints() {
        header.push_str(&format!(",slip_{}_m,force_{}_N", j.name, j.name));
    }
    for n in &names {
        for c in ["x", "y", "z"] {
            header.push_str(&format!(",acc_{n}_{c}_m_s2"));
        }
    }
    header.push_str(",kinetic_J,stored_J");
    writeln!(hist, "{header}").map_err(io(&hist_path))?;

    let reference = field.reference();
    let dt = solver.dt;
    let steps = (opts.t_end / dt).round().max(1.0) as u64;
    let (mut tm, mut tc, mut channels) = (Vec::new(), Vec::new(), Vec::new());
    let mut last_v: Vec<[f64; 3]> = accel_ids
        .iter()
        .map(|&id| world.node_velocity(id).unwrap_or([0.0; 3]))
        .collect();
    let mut divergence: Option<(f64, String)> = None;
    let mut group_sum = vec![0.0; groups.len()];
    let mut group_n = vec![0usize; groups.len()];
    let report_every = (steps / 200).max(1);
    for k in 0..steps {
        let t = (k + 1) as f64 * dt;
        field.member_temperatures(t, &mut tm);
        field.cable_temperatures(t, &mut tc);
        scene.channel_values(reference, &tm, &tc, &mut channels);
        if let Err(e) = world.step(&channels) {
            divergence = Some((t, e.to_string()));
            break;
        }
        let energy = *world.energy();
        let scale = energy.thermal_work.abs().max(energy.initial).max(1e-12);
        let total = energy.stored + energy.kinetic;
        if !total.is_finite() || total > opts.energy_bound * scale {
            divergence = Some((
                t,
                format!(
                    "energy blow-up: stored + kinetic = {total:.3e} J against thermal work {:.3e} J",
                    energy.thermal_work
                ),
            ));
            break;
        }
        let v_now: Vec<[f64; 3]> = accel_ids
            .iter()
            .map(|&id| world.node_velocity(id).unwrap_or([0.0; 3]))
            .collect();
        if (k + 1) % opts.sample_every == 0 || k + 1 == steps {
            group_sum.iter_mut().for_each(|x| *x = 0.0);
            group_n.iter_mut().for_each(|x| *x = 0);
            for (t, &g) in tm.iter().zip(&member_group).chain(tc.iter().zip(&cable_group)) {
                group_sum[g] += t;
                group_n[g] += 1;
            }
            let mut row = format!("{t}");
            for (s, n) in group_sum.iter().zip(&group_n) {
                row.push_str(&format!(",{}", if *n > 0 { s / *n as f64 } else { f64::NAN }));
            }
            for (_, j) in world.joints().iter() {
                row.push_str(&format!(",{},{}", j.slip(), j.force()));
            }
            for (v, lv) in v_now.iter().zip(&last_v) {
                for c in 0..3 {
                    row.push_str(&format!(",{}", (v[c] - lv[c]) / dt));
                }
            }
            row.push_str(&format!(",{},{}", energy.kinetic, energy.stored));
            writeln!(hist, "{row}").map_err(io(&hist_path))?;
        }
        last_v = v_now;
        if k % report_every == 0 {
            progress(t, opts.t_end, world.events().len());
        }
    }
    hist.flush().map_err(io(&hist_path))?;

    let temp_at = |t: f64| {
        let mut m = Vec::new();
        field.member_temperatures(t, &mut m);
        if m.is_empty() {
            reference
        } else {
            m.iter().sum::<f64>() / m.len() as f64
        }
    };
    let events: Vec<EventRecord> = world
        .events()
        .iter()
        .map(|e| EventRecord::from_scene(e, structure, temp_at(e.breakaway_time)))
        .collect();
    write_json(&out.join("events.json"), &events)?;
    let energy = *world.energy();
    let scale = energy.thermal_work.abs().max(energy.stored + energy.kinetic).max(1e-300);
    let summary = RunSummary {
        structure: structure.name().to_string(),
        load: opts.load_name.clone(),
        integrator: "fixed".into(),
        status: if divergence.is_some() { "diverged" } else { "completed" }.into(),
        simulated_seconds: world.time(),
        wall_seconds: started.elapsed().as_secs_f64(),
        steps: world.steps(),
        events: events.len(),
        dt,
        substeps: solver.substeps,
        energy,
        energy_residual_relative: energy.residual() / scale,
    };
    write_json(&out.join("summary.json"), &summary)?;
    progress(world.time(), opts.t_end, events.len());
    match divergence {
        Some((t, message)) => Err(DriverError::Diverged {
            t,
            message,
            dir: out.to_path_buf(),
        }),
        None => Ok(summary),
    }
}
