//! Virtual instruments in a run: each sensor's raw value at every dynamic step, its
//! band-limiting filter, the analyser clock and the triggered analyser; the records are
//! written to `DIR/records/` at the end.
//!
//! Signal chain of one channel, per dynamic step `t_k` (uniform `dt`):
//!
//! 1. raw value: accelerometer `a . n` with `a = (v_k - v_{k-1}) / dt` the node (or the
//!    member point's) velocity change over the step; displacement gauge `u . n`; strain
//!    gauge `(l - l_rest(T)) / l_rest(T)` with `l_rest(T) = l_rest (1 + alpha (T - T_ref))`
//!    (a member's `l_rest` is its length, a cable's its unstretched length); thermocouple
//!    the member, cable or fitting temperature;
//! 2. the sensor's Butterworth band-limit, run sample by sample at the step rate `1/dt`
//!    (the analog front end before the analyser's converter: content above the band is
//!    removed before sampling, so a low analyser rate does not alias it);
//! 3. the analyser clock: linear interpolation of the band-limited signal at `k / rate`
//!    ([`Resampler`]). When the rate is above `1/dt` (256 kHz against a 100 kHz step)
//!    the extra samples are interpolated between steps: they carry nothing above the
//!    simulation's own Nyquist frequency `1/(2 dt)` (`index.json` says `interpolated`);
//! 4. the noise floor, one Gaussian sample per analyser sample;
//! 5. the [`TriggeredAnalyser`] (all channels captured together).
//!
//! Between the multi-rate driver's dynamic windows nothing is stepped. When a window
//! starts after a gap, the analyser is fed the quasi-static signal over the gap
//! (accelerations zero, the other channels linear between the last dynamic value and the
//! new window's quasi-static placement) at virtual steps of `dt` until a capture in
//! progress completes, so records are finished with the quasi-static value; then the
//! clock skips ([`Resampler::skip_to`]),
//! the filters are put in their steady state for the quasi-static ramp
//! ([`ChannelProcessor::settle_ramp`], lag included), the analyser's pre-trigger history is
//! cleared (no record holds samples from both sides of a skip), and the last
//! pre-trigger length before the new window is fed again. `index.json` lists the
//! quasi-static (padded) and skipped intervals, and each record lists the padded
//! intervals it contains. The quasi-static continuation never triggers the analyser.

use std::path::Path;

use serde::Serialize;

use crate::instruments::{
    ChannelProcessor, Instrumentation, Record, Resampler, SensorKind, TriggerSource,
    TriggeredAnalyser,
};
use crate::scenario::TemperatureField;
use crate::scene::{CreakWorld, NodeId as SceneNode};
use crate::structure::{Sensor, SensorTarget, Structure};

use super::output::{write_json, EventRecord};
use super::quasi_static::QuasiStatic;
use super::DriverError;

/// Where a raw value comes from.
#[derive(Clone, Debug)]
enum Probe {
    /// Acceleration along `dir` at `(1 - w) a + w b`.
    Accel {
        a: usize,
        b: usize,
        w: f64,
        dir: [f64; 3],
    },
    /// Displacement along `dir` at `(1 - w) a + w b`.
    Disp {
        a: usize,
        b: usize,
        w: f64,
        dir: [f64; 3],
    },
    /// Mechanical strain between `a` and `b` (reference positions `pa`, `pb`).
    Strain {
        a: usize,
        b: usize,
        pa: [f64; 3],
        pb: [f64; 3],
        rest: f64,
        cte: f64,
        temp: Temp,
    },
    /// A temperature.
    Temp(Temp),
}

#[derive(Clone, Debug)]
enum Temp {
    Member(usize),
    Cable(usize),
    /// A node: its thermal fitting if the field has one, else the mean of `around`.
    Node {
        node: usize,
        around: Vec<Temp>,
    },
}

struct Channel {
    probe: Probe,
    chain: ChannelProcessor,
    /// Projected velocity at the last step (accelerometers).
    last_velocity: f64,
}

/// The run's instruments (see the module documentation).
pub(crate) struct SensorSampler {
    instruments: Instrumentation,
    channels: Vec<Channel>,
    dt: f64,
    reference: f64,
    resampler: Resampler,
    analyser: TriggeredAnalyser,
    /// Last sample fed: time and raw values.
    last: Option<(f64, Vec<f64>)>,
    /// Band-limited values at the last sample (the histories' sensor columns).
    band: Vec<f64>,
    raw: Vec<f64>,
    out: Vec<f64>,
    /// For the quasi-static history rows of displacement and strain channels.
    qs: Option<QuasiStatic>,
    quasi_static: Vec<[f64; 2]>,
    skipped: Vec<[f64; 2]>,
}

/// FNV-1a of the channel name: a seed that does not depend on the channel's position.
fn seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn lerp3(a: [f64; 3], b: [f64; 3], w: f64) -> [f64; 3] {
    [
        a[0] + (b[0] - a[0]) * w,
        a[1] + (b[1] - a[1]) * w,
        a[2] + (b[2] - a[2]) * w,
    ]
}

impl SensorSampler {
    /// The sampler of `instruments` on `structure` for a scene stepped at `dt`; `None`
    /// without sensors.
    pub(crate) fn new(
        structure: &Structure,
        scene: &crate::scene::LoweredScene,
        instruments: &Instrumentation,
        dt: f64,
    ) -> Result<Option<Self>, DriverError> {
        if instruments.is_empty() {
            return Ok(None);
        }
        let input = |message: String| DriverError::Input { message };
        let cfg = &instruments.analyser;
        let step_rate = 1.0 / dt;
        let mut names = std::collections::BTreeSet::new();
        let mut channels = Vec::with_capacity(instruments.sensors.len());
        let mut needs_statics = false;
        for s in &instruments.sensors {
            if !names.insert(s.spec.name.clone()) {
                return Err(input(format!(
                    "two sensors are named `{}`: channel names must be unique",
                    s.spec.name
                )));
            }
            // Re-resolve: the sensor must belong to this structure.
            let resolved = structure
                .resolve_sensor(&s.spec)
                .map_err(|e| input(e.to_string()))?;
            if resolved.target != s.target {
                return Err(input(format!(
                    "sensor `{}` does not belong to structure `{}`",
                    s.spec.name,
                    structure.name()
                )));
            }
            if let Some([_, hi]) = s.spec.band {
                if hi >= 0.5 * step_rate {
                    return Err(input(format!(
                        "sensor `{}`: band edge {hi} Hz is at or above the simulation's Nyquist frequency 1/(2 dt) = {} Hz (dt = {dt} s): reduce dt or the band",
                        s.spec.name,
                        0.5 * step_rate
                    )));
                }
                if hi >= 0.5 * cfg.sample_rate {
                    return Err(input(format!(
                        "sensor `{}`: band edge {hi} Hz is at or above the analyser's Nyquist frequency {} Hz (sample_rate {} Hz): the records would alias",
                        s.spec.name,
                        0.5 * cfg.sample_rate,
                        cfg.sample_rate
                    )));
                }
            }
            // The filter runs at the step rate, the noise is drawn at the analyser's
            // samples (see the module documentation).
            let chain = ChannelProcessor::new(&s.spec, step_rate, seed(&s.spec.name))
                .map_err(|e| input(e.to_string()))?;
            let probe = probe(structure, s)?;
            needs_statics |= matches!(probe, Probe::Disp { .. } | Probe::Strain { .. });
            channels.push(Channel {
                probe,
                chain,
                last_velocity: 0.0,
            });
        }
        if let TriggerSource::Channel(c) = cfg.source {
            if c >= channels.len() {
                return Err(DriverError::OutOfRange {
                    option: "analyser trigger channel",
                    value: c as f64,
                    range: format!("0 to {}", channels.len() - 1),
                });
            }
        }
        let labels = instruments
            .sensors
            .iter()
            .map(|s| s.spec.name.clone())
            .collect();
        let units = instruments
            .sensors
            .iter()
            .map(|s| s.spec.kind.unit().to_string())
            .collect();
        let analyser = TriggeredAnalyser::new(cfg.clone(), labels)
            .map_err(|e| input(format!("analyser: {e}")))?
            .with_units(units)
            .arm_only(instruments.trigger_mask());
        let qs = if needs_statics {
            Some(QuasiStatic::new(&scene.model)?)
        } else {
            None
        };
        let n = channels.len();
        Ok(Some(Self {
            instruments: instruments.clone(),
            channels,
            dt,
            reference: structure.reference_temperature(),
            resampler: Resampler::new(cfg.sample_rate, 0.0),
            analyser,
            last: None,
            band: vec![0.0; n],
            raw: vec![0.0; n],
            out: vec![0.0; n],
            qs,
            quasi_static: Vec::new(),
            skipped: Vec::new(),
        }))
    }

    /// History column names with units: `sensor_<name>_<unit>`.
    pub(crate) fn column_names(&self) -> Vec<String> {
        self.instruments
            .sensors
            .iter()
            .map(|s| format!("sensor_{}_{}", s.spec.name, s.spec.kind.unit()))
            .collect()
    }

    /// `true` until the first sample.
    pub(crate) fn needs_start(&self) -> bool {
        self.last.is_none()
    }

    /// Band-limited values at the last dynamic sample (no noise): the histories' columns.
    pub(crate) fn values(&self) -> &[f64] {
        &self.band
    }

    /// Raw values from a displacement field and temperatures; accelerations are zero
    /// (a quasi-static state), projected velocities are returned in `velocity`.
    fn raw_values(
        &mut self,
        t: f64,
        displacement: &dyn Fn(usize) -> [f64; 3],
        velocity: Option<&dyn Fn(usize) -> [f64; 3]>,
        tm: &[f64],
        tc: &[f64],
        field: &TemperatureField,
    ) {
        let reference = self.reference;
        for (c, ch) in self.channels.iter_mut().enumerate() {
            self.raw[c] = match &ch.probe {
                Probe::Accel { a, b, w, dir } => match velocity {
                    Some(v) => {
                        let vp = dot(lerp3(v(*a), v(*b), *w), *dir);
                        let acc = (vp - ch.last_velocity) / self.dt;
                        ch.last_velocity = vp;
                        acc
                    }
                    None => 0.0,
                },
                Probe::Disp { a, b, w, dir } => {
                    dot(lerp3(displacement(*a), displacement(*b), *w), *dir)
                }
                Probe::Strain {
                    a,
                    b,
                    pa,
                    pb,
                    rest,
                    cte,
                    temp,
                } => {
                    let (ua, ub) = (displacement(*a), displacement(*b));
                    let d = [
                        pb[0] + ub[0] - pa[0] - ua[0],
                        pb[1] + ub[1] - pa[1] - ua[1],
                        pb[2] + ub[2] - pa[2] - ua[2],
                    ];
                    let l = dot(d, d).sqrt();
                    let temperature = temperature(temp, t, tm, tc, field, reference);
                    let l_rest = rest * (1.0 + cte * (temperature - reference));
                    (l - l_rest) / l_rest
                }
                Probe::Temp(temp) => temperature(temp, t, tm, tc, field, reference),
            };
        }
    }

    /// Feed one (real or virtual) step sample of raw values at `t`.
    fn feed(&mut self, t: f64) {
        for ((b, ch), r) in self.band.iter_mut().zip(&mut self.channels).zip(&self.raw) {
            *b = ch.chain.band_limit(*r);
        }
        let Self {
            resampler,
            analyser,
            channels,
            out,
            band,
            ..
        } = self;
        resampler.push(t, band, |ts, v| {
            for ((o, ch), x) in out.iter_mut().zip(channels.iter_mut()).zip(v) {
                *o = ch.chain.add_noise(*x);
            }
            analyser.push(ts, out);
        });
        match &mut self.last {
            Some((lt, lr)) => {
                *lt = t;
                lr.copy_from_slice(&self.raw);
            }
            None => self.last = Some((t, self.raw.clone())),
        }
    }

    /// Start the instruments at `t` in the world's current state (filters settled).
    fn start(&mut self, t: f64) {
        for (b, (ch, r)) in self
            .band
            .iter_mut()
            .zip(self.channels.iter_mut().zip(&self.raw))
        {
            *b = ch.chain.settle(*r);
        }
        self.resampler = Resampler::new(self.instruments.analyser.sample_rate, t);
        self.last = None;
        self.feed(t);
    }

    /// Raw values of the world's current state (displacements and velocities) at `t`.
    fn raw_from_world(
        &mut self,
        t: f64,
        world: &CreakWorld,
        tm: &[f64],
        tc: &[f64],
        field: &TemperatureField,
    ) {
        let disp = |i: usize| world.node_displacement(SceneNode(i)).unwrap_or([0.0; 3]);
        let vel = |i: usize| world.node_velocity(SceneNode(i)).unwrap_or([0.0; 3]);
        self.raw_values(t, &disp, Some(&vel), tm, tc, field);
    }

    /// First sample from the world's state before the first step (time `t`).
    pub(crate) fn start_from_world(
        &mut self,
        t: f64,
        world: &CreakWorld,
        tm: &[f64],
        tc: &[f64],
        field: &TemperatureField,
    ) {
        self.raw_from_world(t, world, tm, tc, field);
        // No previous velocity: the state at rest (or as placed) has no acceleration.
        for (r, ch) in self.raw.iter_mut().zip(&self.channels) {
            if matches!(ch.probe, Probe::Accel { .. }) {
                *r = 0.0;
            }
        }
        self.start(t);
    }

    /// Whether the triggered analyser is filling a record.
    pub(crate) fn is_capturing(&self) -> bool {
        self.analyser.is_capturing()
    }

    /// Length of a record after its trigger point (s).
    pub(crate) fn post_trigger_seconds(&self) -> f64 {
        let cfg = &self.instruments.analyser;
        (cfg.record_points - self.analyser.pre_trigger_points()) as f64 / cfg.sample_rate
    }

    /// After a dynamic step to `t`.
    pub(crate) fn on_step(
        &mut self,
        t: f64,
        world: &CreakWorld,
        tm: &[f64],
        tc: &[f64],
        field: &TemperatureField,
    ) {
        self.raw_from_world(t, world, tm, tc, field);
        self.feed(t);
    }

    /// After the world was placed in a quasi-static state at `t` moving at `velocities`
    /// (one per node): start, continue, or bridge the gap since the last sample.
    pub(crate) fn on_place(
        &mut self,
        t: f64,
        world: &CreakWorld,
        velocities: &[[f64; 3]],
        tm: &[f64],
        tc: &[f64],
        field: &TemperatureField,
    ) {
        let disp = |i: usize| world.node_displacement(SceneNode(i)).unwrap_or([0.0; 3]);
        let vel = |i: usize| velocities.get(i).copied().unwrap_or([0.0; 3]);
        self.raw_values(t, &disp, Some(&vel), tm, tc, field);
        // The placed state is quasi-static: no acceleration (the projected velocities are
        // now the placed ones, for the next step's difference).
        for (r, ch) in self.raw.iter_mut().zip(&self.channels) {
            if matches!(ch.probe, Probe::Accel { .. }) {
                *r = 0.0;
            }
        }
        let Some((ta, raw_a)) = self.last.clone() else {
            self.start(t);
            return;
        };
        let gap = t - ta;
        if gap <= 0.5 * self.dt {
            // A re-placement at the last sample's time: the next step continues from it.
            if let Some((lt, lr)) = &mut self.last {
                *lt = ta.max(t);
                lr.copy_from_slice(&self.raw);
            }
            return;
        }
        self.bridge(ta, &raw_a, t);
    }

    /// Feed the quasi-static signal over `(ta, tb)` (see the module documentation) and
    /// the placed state (`self.raw`) at `tb`.
    fn bridge(&mut self, ta: f64, raw_a: &[f64], tb: f64) {
        let raw_b = self.raw.clone();
        let accel: Vec<bool> = self
            .channels
            .iter()
            .map(|c| matches!(c.probe, Probe::Accel { .. }))
            .collect();
        let q = |s: f64, out: &mut Vec<f64>| {
            let w = ((s - ta) / (tb - ta)).clamp(0.0, 1.0);
            out.clear();
            out.extend(raw_a.iter().zip(&raw_b).zip(&accel).map(|((a, b), acc)| {
                if *acc {
                    0.0
                } else {
                    a + (b - a) * w
                }
            }));
        };
        let cfg = &self.instruments.analyser;
        let tail =
            (self.analyser.pre_trigger_points() as f64 + 2.0) / cfg.sample_rate + 2.0 * self.dt;
        let mut raw = Vec::with_capacity(raw_b.len());
        let mut k: u64 = 1;
        let mut s = ta + self.dt;
        // The quasi-static continuation is not measured dynamics: it never triggers.
        self.analyser.set_trigger_enabled(false);
        // Pad until a capture in progress completes.
        while s < tb - 0.5 * self.dt && self.analyser.is_capturing() {
            q(s, &mut raw);
            self.raw.copy_from_slice(&raw);
            self.feed(s);
            k += 1;
            s = ta + k as f64 * self.dt;
        }
        if tb - s > tail {
            // Skip to the tail before the new window.
            let t_skip = tb - tail;
            self.skipped.push([s - self.dt, t_skip]);
            q(t_skip, &mut raw);
            // Steady state for the quasi-static ramp (its filter lag included).
            let per_step = self.dt / (tb - ta);
            for (c, ((b, ch), r)) in self
                .band
                .iter_mut()
                .zip(&mut self.channels)
                .zip(&raw)
                .enumerate()
            {
                let slope = if accel[c] {
                    0.0
                } else {
                    (raw_b[c] - raw_a[c]) * per_step
                };
                *b = ch.chain.settle_ramp(*r, slope);
            }
            self.analyser.clear_history();
            self.resampler.skip_to(t_skip);
            self.raw.copy_from_slice(&raw);
            self.last = None;
            self.feed(t_skip);
            let mut j: u64 = 1;
            s = t_skip + self.dt;
            while s < tb - 0.5 * self.dt {
                q(s, &mut raw);
                self.raw.copy_from_slice(&raw);
                self.feed(s);
                j += 1;
                s = t_skip + j as f64 * self.dt;
            }
        } else {
            while s < tb - 0.5 * self.dt {
                q(s, &mut raw);
                self.raw.copy_from_slice(&raw);
                self.feed(s);
                k += 1;
                s = ta + k as f64 * self.dt;
            }
        }
        self.quasi_static.push([ta, tb]);
        self.raw.copy_from_slice(&raw_b);
        self.feed(tb);
        self.analyser.set_trigger_enabled(true);
    }

    /// Sensor values of a quasi-static history row at `t` (multi-rate driver between
    /// windows): the steady response of each channel's filter to its quasi-static raw
    /// value (accelerations zero; displacements and strains from the quasi-static
    /// solution with the current slips).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn static_values(
        &mut self,
        t: f64,
        delta_t: &[f64],
        slips: &[f64],
        tm: &[f64],
        tc: &[f64],
        field: &TemperatureField,
        out: &mut Vec<f64>,
    ) -> Result<(), DriverError> {
        let u: Vec<[f64; 3]> = match &mut self.qs {
            Some(qs) => {
                qs.settle_cables(delta_t, slips)?;
                let x = qs.placement(delta_t, slips);
                qs.node_displacements(&x)
            }
            None => Vec::new(),
        };
        let disp = |i: usize| u.get(i).copied().unwrap_or([0.0; 3]);
        // Keep the accelerometers' velocity memory: the next window re-seeds it.
        let saved: Vec<f64> = self.channels.iter().map(|c| c.last_velocity).collect();
        let raw_saved = self.raw.clone();
        self.raw_values(t, &disp, None, tm, tc, field);
        out.clear();
        out.extend(
            self.raw
                .iter()
                .zip(&self.channels)
                .map(|(r, ch)| r * ch.chain.dc_gain()),
        );
        for (c, v) in self.channels.iter_mut().zip(saved) {
            c.last_velocity = v;
        }
        self.raw = raw_saved;
        Ok(())
    }

    /// Write `out/records/record_NNNN.csv` (1-based) and `out/records/index.json`;
    /// returns the number of records.
    pub(crate) fn finish(
        self,
        out: &Path,
        events: &[EventRecord],
        end_time: f64,
    ) -> Result<usize, DriverError> {
        let dir = out.join("records");
        std::fs::create_dir_all(&dir).map_err(|e| DriverError::Io {
            path: dir.clone(),
            message: e.to_string(),
        })?;
        let cfg = self.instruments.analyser.clone();
        let pre = self.analyser.pre_trigger_points();
        let records = self.analyser.finish();
        let mut entries = Vec::with_capacity(records.len());
        for (i, r) in records.iter().enumerate() {
            let file = format!("record_{:04}.csv", i + 1);
            r.write_csv(&dir.join(&file)).map_err(|e| DriverError::Io {
                path: dir.join(&file),
                message: e.to_string(),
            })?;
            entries.push(RecordEntry::new(file, r, &cfg, events, &self.quasi_static));
        }
        let step_rate = 1.0 / self.dt;
        let index = RecordIndex {
            sample_rate_hz: cfg.sample_rate,
            record_points: cfg.record_points,
            pre_trigger: cfg.pre_trigger,
            pre_trigger_points: pre,
            threshold: cfg.threshold,
            trigger_source: match cfg.source {
                TriggerSource::Any => "any accelerometer".to_string(),
                TriggerSource::Channel(c) => self.instruments.sensors[c].spec.name.clone(),
            },
            max_records: cfg.max_records,
            step_rate_hz: step_rate,
            interpolated: cfg.sample_rate > step_rate * (1.0 + 1e-12),
            end_time_s: end_time,
            channels: self
                .instruments
                .sensors
                .iter()
                .map(ChannelEntry::new)
                .collect(),
            quasi_static_s: self.quasi_static.clone(),
            skipped_s: self.skipped.clone(),
            records: entries,
        };
        write_json(&dir.join("index.json"), &index)?;
        Ok(records.len())
    }
}

fn temperature(
    temp: &Temp,
    t: f64,
    tm: &[f64],
    tc: &[f64],
    field: &TemperatureField,
    reference: f64,
) -> f64 {
    match temp {
        Temp::Member(i) => tm.get(*i).copied().unwrap_or(reference),
        Temp::Cable(i) => tc.get(*i).copied().unwrap_or(reference),
        Temp::Node { node, around } => field.fitting_temperature(*node, t).unwrap_or_else(|| {
            if around.is_empty() {
                reference
            } else {
                around
                    .iter()
                    .map(|x| temperature(x, t, tm, tc, field, reference))
                    .sum::<f64>()
                    / around.len() as f64
            }
        }),
    }
}

fn probe(structure: &Structure, s: &Sensor) -> Result<Probe, DriverError> {
    let mismatch = || DriverError::Input {
        message: format!(
            "sensor `{}`: a {} cannot read {:?}",
            s.spec.name,
            s.spec.kind.keyword(),
            s.target
        ),
    };
    let point = || match s.target {
        SensorTarget::Node(n) => Ok((n.index(), n.index(), 0.0)),
        SensorTarget::Point { a, b, fraction } => Ok((a.index(), b.index(), fraction)),
        SensorTarget::Member(_) | SensorTarget::Cable(_) => Err(mismatch()),
    };
    let dir = s.direction.unwrap_or([1.0, 0.0, 0.0]);
    let pos = |i: usize| {
        let p = structure.nodes()[i].position;
        [p.x, p.y, p.z]
    };
    Ok(match &s.spec.kind {
        SensorKind::Accelerometer { .. } => {
            let (a, b, w) = point()?;
            Probe::Accel { a, b, w, dir }
        }
        SensorKind::Displacement { .. } => {
            let (a, b, w) = point()?;
            Probe::Disp { a, b, w, dir }
        }
        SensorKind::StrainGauge { .. } => match s.target {
            SensorTarget::Cable(c) => {
                let cable = structure.cable(c);
                let rest = cable.length - cable.preload_elongation();
                Probe::Strain {
                    a: cable.a.index(),
                    b: cable.b.index(),
                    pa: pos(cable.a.index()),
                    pb: pos(cable.b.index()),
                    rest,
                    cte: cable.section.cte,
                    temp: Temp::Cable(c.index()),
                }
            }
            SensorTarget::Member(m) => {
                let member = structure.member(m);
                Probe::Strain {
                    a: member.a.index(),
                    b: member.b.index(),
                    pa: pos(member.a.index()),
                    pb: pos(member.b.index()),
                    rest: member.length,
                    cte: member.section.cte,
                    temp: Temp::Member(m.index()),
                }
            }
            SensorTarget::Node(_) | SensorTarget::Point { .. } => return Err(mismatch()),
        },
        SensorKind::Thermocouple { .. } => Probe::Temp(match s.target {
            SensorTarget::Member(m) => Temp::Member(m.index()),
            SensorTarget::Cable(c) => Temp::Cable(c.index()),
            SensorTarget::Node(n) | SensorTarget::Point { a: n, .. } => Temp::Node {
                node: n.index(),
                around: structure
                    .members_at(n)
                    .into_iter()
                    .map(|m| Temp::Member(m.index()))
                    .chain(
                        structure
                            .cables_at(n)
                            .into_iter()
                            .map(|c| Temp::Cable(c.index())),
                    )
                    .collect(),
            },
        }),
    })
}

/// `records/index.json`.
#[derive(Serialize)]
struct RecordIndex {
    sample_rate_hz: f64,
    record_points: usize,
    pre_trigger: f64,
    pre_trigger_points: usize,
    threshold: f64,
    trigger_source: String,
    max_records: usize,
    /// The dynamic step rate 1/dt (Hz).
    step_rate_hz: f64,
    /// `true` when the analyser samples faster than the steps (samples between steps are
    /// linear interpolations).
    interpolated: bool,
    end_time_s: f64,
    channels: Vec<ChannelEntry>,
    /// Intervals fed with the quasi-static signal (no dynamic steps), s.
    quasi_static_s: Vec<[f64; 2]>,
    /// Intervals the analyser clock skipped (no samples at all), s.
    skipped_s: Vec<[f64; 2]>,
    records: Vec<RecordEntry>,
}

#[derive(Serialize)]
struct ChannelEntry {
    name: String,
    kind: &'static str,
    link: String,
    unit: &'static str,
    column: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    direction: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    at: Option<f64>,
    band_hz: Option<[f64; 2]>,
    filter_order: Option<usize>,
    noise_rms: f64,
}

impl ChannelEntry {
    fn new(s: &Sensor) -> Self {
        let at = match s.target {
            SensorTarget::Point { fraction, .. } => Some(fraction),
            _ => None,
        };
        Self {
            name: s.spec.name.clone(),
            kind: s.spec.kind.keyword(),
            link: s.spec.kind.link().to_string(),
            unit: s.spec.kind.unit_symbol(),
            column: format!("{}_{}", s.spec.name, s.spec.kind.unit()),
            direction: s.direction,
            at,
            band_hz: s.spec.band,
            filter_order: s.spec.band.map(|_| s.spec.filter_order.unwrap_or(2)),
            noise_rms: s.spec.noise_rms,
        }
    }
}

#[derive(Serialize)]
struct NearestEvent {
    index: usize,
    joint: String,
    t: f64,
    /// Trigger time minus breakaway time (s).
    lag_s: f64,
}

#[derive(Serialize)]
struct RecordEntry {
    file: String,
    trigger_time_s: f64,
    trigger_channel: String,
    start_time_s: f64,
    end_time_s: f64,
    samples: usize,
    /// `false` when the run ended before the record filled (or a clock skip cut it).
    complete: bool,
    /// Parts of the record fed with the quasi-static signal between dynamic windows.
    quasi_static_s: Vec<[f64; 2]>,
    nearest_event: Option<NearestEvent>,
}

impl RecordEntry {
    fn new(
        file: String,
        r: &Record,
        cfg: &crate::instruments::AnalyserConfig,
        events: &[EventRecord],
        quiet: &[[f64; 2]],
    ) -> Self {
        let end = r.start_time + (r.len().max(1) - 1) as f64 / r.sample_rate;
        let nearest = events
            .iter()
            .enumerate()
            .min_by(|(_, a), (_, b)| {
                (a.t - r.trigger_time)
                    .abs()
                    .total_cmp(&(b.t - r.trigger_time).abs())
            })
            .map(|(index, e)| NearestEvent {
                index,
                joint: e.joint.clone(),
                t: e.t,
                lag_s: r.trigger_time - e.t,
            });
        Self {
            file,
            trigger_time_s: r.trigger_time,
            trigger_channel: r
                .channels
                .get(r.trigger_channel)
                .cloned()
                .unwrap_or_default(),
            start_time_s: r.start_time,
            end_time_s: end,
            samples: r.len(),
            complete: r.len() == cfg.record_points,
            quasi_static_s: quiet
                .iter()
                .filter(|q| q[0] < end && q[1] > r.start_time)
                .map(|q| [q[0].max(r.start_time), q[1].min(end)])
                .collect(),
            nearest_event: nearest,
        }
    }
}
