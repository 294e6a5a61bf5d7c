//! Brute-force stepping at one `dt`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use nalgebra::DVector;

use crate::rundir::{
    relative_residual, EventRecord, InputFile, Integrator, RunStatus, RunSummary,
    ENERGY_RESIDUAL_BOUND, SUMMARY_FILE,
};
use crate::scenario::{Instrumentation, TemperatureField};
use crate::scene::{CreakWorld, JointRow, LoweredScene, NodeId, SeatKind, SeatRow};
use crate::structure::Structure;

use super::interrupt::{signal_name, Interrupt};
use super::output::{mean_member_temperature, EventRecorder, HistoryRecorder};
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
    /// The structure file the run was made from, recorded in the summary so `creak plot
    /// DIR` and `creak report DIR` find it again (`None`: a structure built in code).
    pub structure_file: Option<InputFile>,
    /// The load (or environment) file, recorded in the summary.
    pub load_file: Option<InputFile>,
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
    /// A stop request checked between steps (a signal handler's): the run then ends as
    /// `interrupted`, with everything recorded so far written.
    pub interrupt: Option<Interrupt>,
}

impl Default for FixedRunOptions {
    fn default() -> Self {
        Self {
            t_end: 1.0,
            sample_every: 10,
            accel_nodes: Vec::new(),
            load_name: String::new(),
            structure_file: None,
            load_file: None,
            energy_bound: 1e3,
            closure_bound: 1e-4,
            start_in_equilibrium: true,
            instruments: None,
            interrupt: None,
        }
    }
}

/// Most steps of the dynamic relaxation (kinetic damping) that starts a fixed-step run of
/// a scene whose bodies rotate (frame members, seats).
pub const RELAX_STEPS: u64 = 20_000;
/// It ends when a kinetic-energy peak is below this fraction of the stored energy.
pub const RELAX_TOLERANCE: f64 = 1e-10;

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
    /// The driver (for the summary).
    integrator: Integrator,
    /// The interrupt request that stopped the run, if one did.
    stopped: Option<usize>,
    /// The joints' slips one step ahead of a placement (compliant joints slip during
    /// quasi-static loading): the placement's velocities include their slip rate. `None`:
    /// the slips stay (every rigid joint is stuck).
    pub slips_ahead: Option<Vec<f64>>,
    /// Scratch: every member's through-section difference at the current step.
    gradients: Vec<nalgebra::Vector3<f64>>,
    /// Each frame's through-section differences `[y, z]` in its section axes (K) at the
    /// last [`Runner::temperatures_at`].
    sections: Vec<[f64; 2]>,
    /// The quasi-static model's inputs at the last [`Runner::temperatures_at`]: the
    /// scene's channels, then each frame's `sections`.
    pub inputs: Vec<f64>,
}

impl<'a> Runner<'a> {
    pub(crate) fn new(
        structure: &'a Structure,
        scene: &'a LoweredScene,
        field: &'a TemperatureField,
        opts: &'a FixedRunOptions,
        out: &Path,
        integrator: Integrator,
    ) -> Result<Self, DriverError> {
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
        let mut runner = Self {
            structure,
            scene,
            field,
            opts,
            world,
            data: StepData::new(field),
            recorders: Vec::new(),
            out: out.to_path_buf(),
            started: Instant::now(),
            integrator,
            stopped: None,
            slips_ahead: None,
            gradients: Vec::new(),
            sections: vec![[0.0; 2]; scene.model.frames().len()],
            inputs: Vec::new(),
        };
        // The `running` summary comes first: a directory killed at any later point says
        // what it is.
        runner
            .summary(RunStatus::Running, None, 0)
            .write(&runner.out.join(SUMMARY_FILE))?;
        if let Err(e) = runner.attach_recorders(&names) {
            // Bad input found while setting up the recorders: no run took place.
            let _ = std::fs::remove_file(runner.out.join(SUMMARY_FILE));
            return Err(e);
        }
        Ok(runner)
    }

    /// The sensor sampler, the history and the event recorders, created in the run
    /// directory.
    fn attach_recorders(&mut self, names: &[String]) -> Result<(), DriverError> {
        let own;
        let instruments = match &self.opts.instruments {
            Some(i) => i,
            None => {
                own = Instrumentation::of_structure(self.structure);
                &own
            }
        };
        let dt = self.scene.model.solver().dt;
        let sampler = SensorSampler::new(self.structure, self.scene, instruments, dt, &self.out)?;
        let sensor_columns = sampler
            .as_ref()
            .map_or_else(Vec::new, SensorSampler::column_names);
        let history = HistoryRecorder::create(&self.out, self.structure, names, &sensor_columns)?;
        if let Some(s) = sampler {
            self.recorders.push(Box::new(s));
        }
        self.recorders.push(Box::new(history));
        self.recorders
            .push(Box::new(EventRecorder::create(&self.out, self.structure)?));
        self.data.sensors = vec![0.0; sensor_columns.len()];
        Ok(())
    }

    /// The summary of the run as it stands, with `status`, `message` and `events`.
    fn summary(&self, status: RunStatus, message: Option<String>, events: usize) -> RunSummary {
        let energy = *self.world.energy();
        let solver = *self.scene.model.solver();
        RunSummary {
            structure: self.structure.name().to_string(),
            load: self.opts.load_name.clone(),
            structure_file: self.opts.structure_file.clone(),
            load_file: self.opts.load_file.clone(),
            integrator: self.integrator,
            status,
            simulated_seconds: self.world.time(),
            wall_seconds: self.started.elapsed().as_secs_f64(),
            steps: self.world.steps(),
            events,
            dt: solver.dt,
            substeps: solver.substeps,
            energy,
            energy_residual_relative: relative_residual(&energy),
            message,
        }
    }

    /// Whether the run was asked to stop (the request is remembered: the run ends as
    /// `interrupted`).
    pub(crate) fn halt(&mut self) -> bool {
        if self.stopped.is_none() {
            self.stopped = self.opts.interrupt.as_ref().and_then(Interrupt::requested);
        }
        self.stopped.is_some()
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
        self.inputs.clear();
        self.inputs.extend_from_slice(&self.data.channels);
        if !self.sections.is_empty() {
            self.section_gradients(t);
            self.inputs.extend(self.sections.iter().flatten());
        }
    }

    /// Each frame's through-section differences at `t` into `self.sections` (zero unless
    /// the load file or the environment gives gradients).
    fn section_gradients(&mut self, t: f64) {
        if !self.field.has_gradients() {
            return;
        }
        let g = &mut self.gradients;
        self.field
            .member_gradients(t, self.scene.member_frame_index.len(), g);
        for (m, fi) in self.scene.member_frame_index.iter().enumerate() {
            let Some(fi) = *fi else { continue };
            let r = self.scene.model.frames()[fi].chain.rotation();
            self.sections[fi] = [
                r.row(1).transpose().dot(&g[m]),
                r.row(2).transpose().dot(&g[m]),
            ];
        }
    }

    /// The through-section differences at `t` (prescribed in the load file, or the sun's
    /// of a solved environment) to the scene's frame chains, in each chain's section axes.
    pub(crate) fn frame_gradients_at(&mut self, t: f64) -> Result<(), DriverError> {
        if !self.field.has_gradients() {
            return Ok(());
        }
        self.section_gradients(t);
        for fi in 0..self.sections.len() {
            self.world.set_frame_gradient(fi, self.sections[fi])?;
        }
        Ok(())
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

    /// Relax a scene whose bodies rotate (frame members, seats) to static equilibrium under
    /// the temperatures at `t` ([`CreakWorld::relax`]: kinetic damping, at most
    /// [`RELAX_STEPS`] steps, to [`RELAX_TOLERANCE`]; seats held), then start from it at
    /// rest.
    pub(crate) fn relax_start(&mut self, t: f64) -> Result<(), DriverError> {
        self.temperatures_at(t);
        self.frame_gradients_at(t)?;
        self.world
            .relax(&self.data.channels, RELAX_STEPS, RELAX_TOLERANCE)?;
        self.start_at_rest(t)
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
        let ahead = self.inputs.clone();
        self.temperatures_at(t);
        let d_delta_t: Vec<f64> = ahead.iter().zip(&self.inputs).map(|(a, b)| a - b).collect();
        let d_slips: Vec<f64> = match self.slips_ahead.as_deref() {
            Some(s) => s.iter().zip(&slips).map(|(a, b)| a - b).collect(),
            None => vec![0.0; slips.len()],
        };
        let v = qs.placement_rate(&d_delta_t, &d_slips, h);
        let (u, forces) = qs.placement_and_forces(&self.inputs, &slips);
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
        if qs.rotates() {
            self.frame_gradients_at(t)?;
            let bodies = qs.placed_bodies(&u, &v);
            let points = (&now[..], &self.data.velocities[..]);
            self.world
                .place_rotating(t, &self.data.channels, points, &bodies, &forces)?;
        } else {
            self.world.place_quasi_static(
                t,
                &self.data.channels,
                &now,
                &self.data.velocities,
                &forces,
            )?;
        }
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
        let mut s: Vec<f64> = self
            .world
            .joints()
            .iter()
            .map(|(_, j)| match j.row() {
                JointRow::Anchor { slip } => slip,
                _ => j.slip(),
            })
            .collect();
        // Then the seats' anchor angles (a pin's one, a ball's three).
        for (_, seat) in self.world.creak().seats().iter() {
            let angles = match seat.row() {
                SeatRow::Anchor { angles } => angles,
                SeatRow::Slip { .. } => seat.angles(),
            };
            let n = match seat.kind() {
                SeatKind::Pin { .. } => 1,
                SeatKind::Ball => 3,
            };
            s.extend_from_slice(&angles[..n]);
        }
        s
    }

    /// One dynamic step to `t`; returns a divergence message instead of failing.
    /// `sample`: write a history row.
    /// An interrupt request ends the run the same way (see [`Runner::halt`]).
    pub(crate) fn step(&mut self, t: f64, sample: bool) -> Result<Option<String>, DriverError> {
        if self.halt() {
            return Ok(Some("interrupted".into()));
        }
        self.temperatures_at(t);
        self.frame_gradients_at(t)?;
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
            let moments: Vec<f64> = self
                .world
                .creak()
                .seats()
                .iter()
                .map(|(_, s)| s.held())
                .collect();
            self.seat_columns(&moments);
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
    /// `forces`: the axial joints' holding forces, then the seats' moments (N m: a pin's
    /// about its axis, a ball's magnitude).
    pub(crate) fn write_static_row(&mut self, t: f64, forces: &[f64]) -> Result<(), DriverError> {
        self.temperatures_at(t);
        let slips = self.slips();
        let nj = self.world.joints().len();
        let d = &mut self.data;
        d.t = t;
        d.joints.clear();
        d.joints.extend(
            slips[..nj.min(slips.len())]
                .iter()
                .copied()
                .zip(forces.iter().copied()),
        );
        let moments = forces.get(nj..).unwrap_or(&[]).to_vec();
        self.seat_columns(&moments);
        let d = &mut self.data;
        d.kinetic = 0.0;
        d.stored = self.world.energy().stored;
        self.record(|r, w, d| r.on_static(w, d))
    }

    /// A scene with seats: `data.joints` (the axial joints' `(slip, force)`, model order)
    /// rearranged into the structure's joint order with each seat's `(slip, moment)` at its
    /// joint's place, the columns `histories.csv` has (a truss: left as it is).
    fn seat_columns(&mut self, moments: &[f64]) {
        let model = &self.scene.model;
        if model.seats().is_empty() {
            return;
        }
        let n = model.joints().len() + model.seats().len();
        let mut cols = vec![(0.0, 0.0); n];
        for (i, c) in self.data.joints.iter().enumerate() {
            if let Some(slot) = cols.get_mut(model.joint_id(i)) {
                *slot = *c;
            }
        }
        let seats = self.world.creak().seats().iter();
        for ((k, (_, seat)), m) in seats.enumerate().zip(moments) {
            if let Some(slot) = cols.get_mut(model.seats()[k].id) {
                *slot = (seat.slip(), *m);
            }
        }
        self.data.joints = cols;
    }

    /// Finish the recorders and write summary.json; return the summary (`completed` or
    /// `suspect`), or the interruption or divergence.
    pub(crate) fn finish(
        self,
        divergence: Option<(f64, String)>,
    ) -> Result<RunSummary, DriverError> {
        let field = self.field;
        let events: Vec<EventRecord> = self
            .world
            .events()
            .iter()
            .map(|e| {
                let t = mean_member_temperature(field, e.breakaway_time);
                EventRecord::from_scene(e, self.structure, t)
            })
            .collect();
        let end = RunEnd {
            events: &events,
            end_time: self.world.time(),
        };
        let (status, message) = self.end_status(divergence.as_ref());
        let summary = self.summary(status, message, events.len());
        let Self { recorders, out, .. } = self;
        for r in recorders {
            r.finish(&end)?;
        }
        summary.write(&out.join(SUMMARY_FILE))?;
        match (status, divergence) {
            (RunStatus::Interrupted, _) => Err(DriverError::Interrupted {
                t: summary.simulated_seconds,
                signal: summary.message.clone().unwrap_or_default(),
                dir: out,
            }),
            (RunStatus::Diverged, Some((t, message))) => Err(DriverError::Diverged {
                t,
                message,
                dir: out,
            }),
            _ => Ok(summary),
        }
    }

    /// How the run ended: interrupted, diverged, suspect (energy residual over its bound)
    /// or completed, with the message for the summary.
    fn end_status(&self, divergence: Option<&(f64, String)>) -> (RunStatus, Option<String>) {
        if let Some(code) = self.stopped {
            return (RunStatus::Interrupted, Some(signal_name(code)));
        }
        if let Some((t, message)) = divergence {
            return (
                RunStatus::Diverged,
                Some(format!("at t = {t} s: {message}")),
            );
        }
        let rel = relative_residual(self.world.energy());
        if rel.abs() > ENERGY_RESIDUAL_BOUND {
            let e = self.world.energy();
            return (
                RunStatus::Suspect,
                Some(format!(
                    "energy residual {rel:.3e} of the work (thermal {:.3e} J, friction {:.3e} J) is above the bound {ENERGY_RESIDUAL_BOUND:.0e}: the integration is not resolved (reduce dt or raise substeps)",
                    e.thermal_work, e.friction
                )),
            );
        }
        (RunStatus::Completed, None)
    }
}

/// The checks every run makes before it starts: `t_end` finite and positive, at least
/// one step and `dt <= t_end`, the histories' breakpoints within
/// [`crate::limits::MAX_BREAKPOINTS`].
pub(crate) fn check_run(
    opts: &FixedRunOptions,
    scene: &LoweredScene,
    field: &TemperatureField,
) -> Result<(), DriverError> {
    let out_of = |option: &'static str, value: f64, range: String| DriverError::OutOfRange {
        option,
        value,
        range,
    };
    if !(opts.t_end.is_finite() && opts.t_end > 0.0) {
        return Err(out_of("t_end", opts.t_end, "(0, inf) s".into()));
    }
    if opts.sample_every == 0 {
        return Err(out_of("sample_every", 0.0, "at least 1 step".into()));
    }
    let dt = scene.model.solver().dt;
    if !(dt <= opts.t_end) {
        return Err(out_of("dt", dt, format!("(0, t_end = {} s]", opts.t_end)));
    }
    let breaks = field
        .breakpoints()
        .iter()
        .filter(|&&t| t < opts.t_end)
        .count();
    if breaks > crate::limits::MAX_BREAKPOINTS {
        let range = "at most 1e6 inside the run (kinks and jumps of the temperature histories)";
        return Err(out_of("breakpoints", breaks as f64, range.into()));
    }
    Ok(())
}

/// The fixed-step run's size within [`crate::limits`]: `t_end / dt` dynamic steps and
/// `t_end / (dt sample_every)` history rows.
fn check_fixed_size(opts: &FixedRunOptions, dt: f64) -> Result<(), DriverError> {
    use crate::limits::{within, MAX_DYNAMIC_STEPS, MAX_HISTORY_ROWS};
    let steps = opts.t_end / dt;
    if !within(steps, MAX_DYNAMIC_STEPS) {
        return Err(DriverError::OutOfRange {
            option: "dt",
            value: dt,
            range: format!(
                "at least t_end / 1e9 = {:e} s (a fixed-step run takes at most 1e9 steps)",
                opts.t_end / MAX_DYNAMIC_STEPS
            ),
        });
    }
    if !within(steps / opts.sample_every as f64, MAX_HISTORY_ROWS) {
        return Err(DriverError::OutOfRange {
            option: "sample_every",
            value: opts.sample_every as f64,
            range: format!(
                "at least {} (histories.csv gets at most {MAX_HISTORY_ROWS:e} rows)",
                (steps / MAX_HISTORY_ROWS).ceil()
            ),
        });
    }
    Ok(())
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
    check_run(opts, scene, field)?;
    check_fixed_size(opts, scene.model.solver().dt)?;
    let mut r = Runner::new(structure, scene, field, opts, out, Integrator::Fixed)?;
    if scene.model.has_rotations() {
        // No three-DOF quasi-static model: relax dynamically (in equilibrium either way).
        r.relax_start(0.0)?;
    } else if opts.start_in_equilibrium {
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
    let summary = r.finish(divergence);
    if let Ok(s) = &summary {
        progress(s.simulated_seconds, opts.t_end, s.events);
    }
    summary
}
