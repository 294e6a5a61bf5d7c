//! Brute-force stepping at one `dt`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::DVector;

use crate::rundir::{EventRecord, RunStatus, RunSummary, SUMMARY_FILE};
use crate::scenario::{Instrumentation, TemperatureField};
use crate::scene::{CreakWorld, JointRow, LoweredScene, NodeId};
use crate::structure::Structure;

use super::output::{EventRecorder, HistoryRecorder};
use super::quasi_static::QuasiStatic;
use super::recorder::{Recorder, RunEnd, StepData};
use super::ringing::Ringing;
use super::sensors::SensorSampler;
use super::DriverError;

/// Options of [`run_fixed`] and [`super::run_multirate`].
#[derive(Clone, Debug, PartialEq)]
pub struct FixedRunOptions {
    /// End time (s).
    pub t_end: f64,
    /// Write a history row every this many dynamic steps.
    pub sample_every: u64,
    /// Nodes whose accelerations go into the histories (default: each joint's pin).
    pub accel_nodes: Vec<String>,
    /// Name of the load file (for the summary).
    pub load_name: String,
    /// Stop when stored + kinetic energy exceeds this multiple of
    /// `max(|thermal work|, initial energy, 1e-12 J)` (energy blow-up).
    pub energy_bound: f64,
    /// Stop when a laterally locked friction joint opens across its slip axis by more than
    /// this (m): the loop-closure error of the scene's only hard constraints.
    pub closure_bound: f64,
    /// Start in static equilibrium with the temperatures at `t = 0` (otherwise the scene
    /// starts in its reference state and the `t = 0` temperatures load it suddenly).
    pub start_in_equilibrium: bool,
    /// The virtual instruments (sensors and triggered analyser); `None`: the structure's
    /// own sensors with the default analyser (nothing is recorded without sensors).
    pub instruments: Option<Instrumentation>,
}

impl Default for FixedRunOptions {
    fn default() -> Self {
        Self {
            t_end: 1.0,
            sample_every: 10,
            accel_nodes: Vec::new(),
            load_name: String::new(),
            energy_bound: 1e3,
            closure_bound: 1e-4,
            start_in_equilibrium: true,
            instruments: None,
        }
    }
}

/// Progress callback: `(simulated time, end time, events so far)`.
pub type Progress<'a> = &'a mut dyn FnMut(f64, f64, usize);

/// Shared state of the drivers: the world, the per-step data and the recorders.
pub(crate) struct Runner<'a> {
    pub structure: &'a Structure,
    pub scene: &'a LoweredScene,
    pub field: &'a TemperatureField,
    pub opts: &'a FixedRunOptions,
    pub world: CreakWorld,
    /// The state the recorders read, filled before each stage.
    pub data: StepData<'a>,
    /// In call order: the sensor sampler (it fills `data.sensors`), the histories, the
    /// events.
    recorders: Vec<Box<dyn Recorder + 'a>>,
    out: PathBuf,
    pub started: Instant,
    /// The joints' slips one step ahead of a placement (compliant joints slip during
    /// quasi-static loading): the placement's velocities include their slip rate. `None`:
    /// the slips stay (every rigid joint is stuck).
    pub slips_ahead: Option<Vec<f64>>,
}

impl<'a> Runner<'a> {
    pub(crate) fn new(
        structure: &'a Structure,
        scene: &'a LoweredScene,
        field: &'a TemperatureField,
        opts: &'a FixedRunOptions,
        out: &Path,
    ) -> Result<Self, DriverError> {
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
        std::fs::create_dir_all(out).map_err(|e| DriverError::Io {
            path: out.to_path_buf(),
            message: e.to_string(),
        })?;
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
        let world = CreakWorld::new(&scene.model)?;
        let own;
        let instruments = match &opts.instruments {
            Some(i) => i,
            None => {
                own = Instrumentation::of_structure(structure);
                &own
            }
        };
        let dt = scene.model.solver().dt;
        let sampler = SensorSampler::new(structure, scene, instruments, dt, out)?;
        let sensor_columns = sampler
            .as_ref()
            .map_or_else(Vec::new, SensorSampler::column_names);
        let history = HistoryRecorder::create(out, structure, &names, &sensor_columns)?;
        let mut recorders: Vec<Box<dyn Recorder + 'a>> = Vec::new();
        if let Some(s) = sampler {
            recorders.push(Box::new(s));
        }
        recorders.push(Box::new(history));
        recorders.push(Box::new(EventRecorder::new(out)));
        let mut data = StepData::new(field);
        data.sensors = vec![0.0; sensor_columns.len()];
        Ok(Self {
            structure,
            scene,
            field,
            opts,
            world,
            data,
            recorders,
            out: out.to_path_buf(),
            started: Instant::now(),
            slips_ahead: None,
        })
    }

    /// Temperatures at `t` into `self.data` (members, cables, the scene's channels).
    pub(crate) fn temperatures_at(&mut self, t: f64) {
        let d = &mut self.data;
        self.field.member_temperatures(t, &mut d.member_temps);
        self.field.cable_temperatures(t, &mut d.cable_temps);
        self.scene.channel_values(
            self.field.reference(),
            &d.member_temps,
            &d.cable_temps,
            &mut d.channels,
        );
    }

    /// Run one stage of every recorder on `self.data`.
    fn record(
        &mut self,
        stage: fn(&mut dyn Recorder, &CreakWorld, &mut StepData<'a>) -> Result<(), DriverError>,
    ) -> Result<(), DriverError> {
        for r in &mut self.recorders {
            stage(r.as_mut(), &self.world, &mut self.data)?;
        }
        Ok(())
    }

    /// Start from the world's own state at `t` (the scene as built, at rest): the
    /// recorders see it as a placement.
    pub(crate) fn start_at_rest(&mut self, t: f64) -> Result<(), DriverError> {
        self.temperatures_at(t);
        self.data.t = t;
        let n = self.world.model().nodes().len();
        self.data.velocities.clear();
        self.data
            .velocities
            .extend((0..n).map(|i| self.world.node_velocity(NodeId(i)).unwrap_or([0.0; 3])));
        self.record(|r, w, d| r.on_place(w, d))
    }

    /// Place the world in the quasi-static state of `qs` at `t` with the world's slips,
    /// moving at the quasi-static velocity (the forced response of the thermal load:
    /// starting from rest would ring the structure by `rate / omega`).
    pub(crate) fn place(&mut self, qs: &QuasiStatic, t: f64) -> Result<(), DriverError> {
        self.place_with(qs, t, None)
    }

    /// The quasi-static state of `qs` at `t` with the world's slips: displacements and
    /// velocities per DOF (anchors projected; the velocity is the thermal load's forced
    /// response over one step) and the joints' holding forces. Leaves the temperatures at
    /// `t` in `self.data`.
    pub(crate) fn quasi_static_state(
        &mut self,
        qs: &QuasiStatic,
        t: f64,
    ) -> (DVector<f64>, DVector<f64>, Vec<f64>) {
        let slips = self.slips();
        let h = self.world.model().solver().dt;
        self.temperatures_at(t + h);
        let ahead = qs.placement(
            &self.data.channels,
            self.slips_ahead.as_deref().unwrap_or(&slips),
        );
        self.temperatures_at(t);
        let (u, forces) = qs.placement_and_forces(&self.data.channels, &slips);
        let v = (ahead - &u) / h;
        (u, v, forces)
    }

    /// [`Runner::place`] plus the residual vibration `ring` carried from the last window.
    pub(crate) fn place_with(
        &mut self,
        qs: &QuasiStatic,
        t: f64,
        ring: Option<&Ringing>,
    ) -> Result<(), DriverError> {
        let slips = self.slips();
        let (mut u, mut v, mut forces) = self.quasi_static_state(qs, t);
        if let Some(ring) = ring {
            let (ru, rv) = ring.state(t, qs.ndof());
            u += ru;
            qs.project(&mut u, &slips);
            v += rv;
            ring.add_forces(t, &mut forces);
        }
        let now = qs.node_displacements(&u);
        self.data.velocities = qs.node_displacements(&v);
        self.world.place_quasi_static(
            t,
            &self.data.channels,
            &now,
            &self.data.velocities,
            &forces,
        )?;
        self.data.t = t;
        self.record(|r, w, d| r.on_place(w, d))
    }

    /// Whether a recorder is capturing (a dynamic window should not end then: the rest
    /// of the record would be the quasi-static continuation, without the ring-down), and
    /// the longest such capture (s; zero when none is).
    pub(crate) fn capturing(&self) -> (bool, f64) {
        self.recorders
            .iter()
            .filter_map(|r| r.capturing())
            .fold((false, 0.0), |(_, m), c| (true, m.max(c)))
    }

    /// The joints' current slips: the anchor a stuck joint holds (what the quasi-static
    /// model must reproduce exactly), the measured slip otherwise.
    pub(crate) fn slips(&self) -> Vec<f64> {
        self.world
            .joints()
            .iter()
            .map(|(_, j)| match j.row() {
                JointRow::Anchor { slip } => slip,
                _ => j.slip(),
            })
            .collect()
    }

    /// One dynamic step to `t`; returns a divergence message instead of failing.
    /// `sample`: write a history row.
    pub(crate) fn step(&mut self, t: f64, sample: bool) -> Result<Option<String>, DriverError> {
        self.temperatures_at(t);
        if let Err(e) = self.world.step(&self.data.channels) {
            return Ok(Some(e.to_string()));
        }
        let energy = *self.world.energy();
        let scale = energy.thermal_work.abs().max(energy.initial).max(1e-12);
        let total = energy.stored + energy.kinetic;
        if !total.is_finite() || total > self.opts.energy_bound * scale {
            return Ok(Some(format!(
                "energy blow-up: stored + kinetic = {total:.3e} J against thermal work {:.3e} J",
                energy.thermal_work
            )));
        }
        if let Some((j, gap)) = self.closure_error() {
            if gap > self.opts.closure_bound {
                return Ok(Some(format!(
                    "loop-closure error: friction joint {j} opened {gap:.3e} m across its slip axis (bound {:.1e} m)",
                    self.opts.closure_bound
                )));
            }
        }
        let d = &mut self.data;
        d.t = t;
        d.sample = sample;
        d.kinetic = energy.kinetic;
        d.stored = energy.stored;
        if sample {
            d.joints.clear();
            d.joints.extend(
                self.world
                    .joints()
                    .iter()
                    .map(|(_, j)| (j.slip(), j.force())),
            );
        }
        self.record(|r, w, d| r.on_step(w, d))?;
        Ok(None)
    }

    /// The largest lateral opening (m) of a laterally locked friction joint, and its index.
    fn closure_error(&self) -> Option<(usize, f64)> {
        let model = self.world.model();
        let mut worst: Option<(usize, f64)> = None;
        for (i, j) in model.joints().iter().enumerate() {
            if j.lateral != crate::scene::Lateral::Locked {
                continue;
            }
            let (Some(p), Some(s)) = (
                self.world.node_displacement(j.pin),
                self.world.node_displacement(j.slider),
            ) else {
                continue;
            };
            let r = [p[0] - s[0], p[1] - s[1], p[2] - s[2]];
            let a = j.axis;
            let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
            let along = (r[0] * a[0] + r[1] * a[1] + r[2] * a[2]) / n;
            // The component across the axis directly (not sqrt(|r|^2 - along^2), which
            // loses the opening to round-off once the joint has slipped).
            let perp = [0, 1, 2].map(|c| r[c] - along * a[c] / n);
            let lat = (perp[0] * perp[0] + perp[1] * perp[1] + perp[2] * perp[2]).sqrt();
            if worst.is_none_or(|(_, w)| lat > w) {
                worst = Some((i, lat));
            }
        }
        worst
    }

    /// A quasi-static history row at `t` with the joints' holding forces `forces`
    /// (multi-rate driver between windows).
    pub(crate) fn write_static_row(&mut self, t: f64, forces: &[f64]) -> Result<(), DriverError> {
        self.temperatures_at(t);
        let slips = self.slips();
        let d = &mut self.data;
        d.t = t;
        d.joints.clear();
        d.joints
            .extend(slips.iter().copied().zip(forces.iter().copied()));
        d.kinetic = 0.0;
        d.stored = self.world.energy().stored;
        self.record(|r, w, d| r.on_static(w, d))
    }

    /// Finish the recorders and write summary.json; return the summary (or the
    /// divergence).
    pub(crate) fn finish(
        self,
        integrator: &str,
        divergence: Option<(f64, String)>,
    ) -> Result<RunSummary, DriverError> {
        let field = self.field;
        let reference = field.reference();
        let temp_at = |t: f64| {
            let mut m = Vec::new();
            field.member_temperatures(t, &mut m);
            if m.is_empty() {
                reference
            } else {
                m.iter().sum::<f64>() / m.len() as f64
            }
        };
        let events: Vec<EventRecord> = self
            .world
            .events()
            .iter()
            .map(|e| EventRecord::from_scene(e, self.structure, temp_at(e.breakaway_time)))
            .collect();
        let end = RunEnd {
            events: &events,
            end_time: self.world.time(),
        };
        for r in self.recorders {
            r.finish(&end)?;
        }
        let energy = *self.world.energy();
        let scale = energy
            .thermal_work
            .abs()
            .max(energy.stored + energy.kinetic)
            .max(1e-300);
        let solver = *self.scene.model.solver();
        let summary = RunSummary {
            structure: self.structure.name().to_string(),
            load: self.opts.load_name.clone(),
            integrator: integrator.into(),
            status: if divergence.is_some() {
                RunStatus::Diverged
            } else {
                RunStatus::Completed
            },
            simulated_seconds: self.world.time(),
            wall_seconds: self.started.elapsed().as_secs_f64(),
            steps: self.world.steps(),
            events: events.len(),
            dt: solver.dt,
            substeps: solver.substeps,
            energy,
            energy_residual_relative: energy.residual() / scale,
        };
        summary.write(&self.out.join(SUMMARY_FILE))?;
        match divergence {
            Some((t, message)) => Err(DriverError::Diverged {
                t,
                message,
                dir: self.out,
            }),
            None => Ok(summary),
        }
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
    let mut r = Runner::new(structure, scene, field, opts, out)?;
    if opts.start_in_equilibrium {
        let qs = QuasiStatic::new(&scene.model)?;
        r.place(&qs, 0.0)?;
    } else {
        r.start_at_rest(0.0)?;
    }
    let dt = scene.model.solver().dt;
    let steps = (opts.t_end / dt).round().max(1.0) as u64;
    let report_every = (steps / 200).max(1);
    let mut divergence = None;
    for k in 0..steps {
        let t = (k + 1) as f64 * dt;
        let write = (k + 1) % opts.sample_every == 0 || k + 1 == steps;
        if let Some(msg) = r.step(t, write)? {
            divergence = Some((t, msg));
            break;
        }
        if k % report_every == 0 {
            progress(t, opts.t_end, r.world.event_count());
        }
    }
    let summary = r.finish("fixed", divergence);
    if let Ok(s) = &summary {
        progress(s.simulated_seconds, opts.t_end, s.events);
    }
    summary
}
