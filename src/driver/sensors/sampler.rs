//! The sensor sampler: every channel's raw value at each dynamic step, its band-limit,
//! the analyser clock and the triggered analyser (see the `sensors` module
//! documentation for the chain and the gaps between multi-rate windows).

use std::path::{Path, PathBuf};

use crate::instruments::{ChannelProcessor, Resampler, TriggerSource, TriggeredAnalyser};
use crate::scenario::Instrumentation;
use crate::scene::{CreakWorld, LoweredScene, NodeId};
use crate::structure::Structure;

use super::super::quasi_static::QuasiStatic;
use super::super::recorder::{Recorder, RunEnd, StepData};
use super::super::DriverError;
use super::probe::{Probe, ProbeInput};

struct Channel {
    probe: Probe,
    chain: ChannelProcessor,
    /// Projected velocity at the last step (accelerometers).
    last_velocity: f64,
}

/// The run's instruments (see the `sensors` module documentation).
pub(crate) struct SensorSampler {
    pub(super) instruments: Instrumentation,
    channels: Vec<Channel>,
    pub(super) dt: f64,
    reference: f64,
    resampler: Resampler,
    pub(super) analyser: TriggeredAnalyser,
    /// Last sample fed: time and raw values.
    last: Option<(f64, Vec<f64>)>,
    /// Band-limited values at the last sample (the histories' sensor columns).
    band: Vec<f64>,
    raw: Vec<f64>,
    out: Vec<f64>,
    /// For the quasi-static history rows of displacement and strain channels.
    qs: Option<QuasiStatic>,
    pub(super) quasi_static: Vec<[f64; 2]>,
    pub(super) skipped: Vec<[f64; 2]>,
    /// The run directory (records are written to its `records/`).
    pub(super) dir: PathBuf,
}

/// FNV-1a of the channel name: a seed that does not depend on the channel's position.
fn seed(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// A run-level noise seed spread over all bits (SplitMix64's finaliser); `0` stays `0`,
/// so the default leaves every channel's seed as its name gives it.
fn mix(seed: u64) -> u64 {
    if seed == 0 {
        return 0;
    }
    let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

fn input(message: String) -> DriverError {
    DriverError::Input { message }
}

impl SensorSampler {
    /// The sampler of `instruments` on `structure` for a scene stepped at `dt`, writing
    /// its records into `dir/records/`; `None` without sensors.
    pub(crate) fn new(
        structure: &Structure,
        scene: &LoweredScene,
        instruments: &Instrumentation,
        dt: f64,
        dir: &Path,
    ) -> Result<Option<Self>, DriverError> {
        if instruments.is_empty() {
            return Ok(None);
        }
        let channels = channels(structure, instruments, dt)?;
        let cfg = &instruments.analyser;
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
        let qs = if channels.iter().any(|c| c.probe.reads_displacement()) {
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
            dir: dir.to_path_buf(),
        }))
    }

    /// History column names with units: `sensor_<name>_<unit>`.
    pub(crate) fn column_names(&self) -> Vec<String> {
        self.instruments
            .sensors
            .iter()
            .map(|s| crate::rundir::sensor_column(&s.spec.name, s.spec.kind.unit()))
            .collect()
    }

    /// Raw values of the state `s` into `self.raw`.
    fn raw_values(&mut self, s: &ProbeInput<'_>) {
        for (r, ch) in self.raw.iter_mut().zip(&mut self.channels) {
            *r = ch.probe.read(s, &mut ch.last_velocity);
        }
    }

    /// The probes' view of the world at `data.t`, with node velocities from `velocity`.
    fn raw_from(
        &mut self,
        world: &CreakWorld,
        data: &StepData<'_>,
        velocity: &dyn Fn(usize) -> [f64; 3],
    ) {
        let disp = |i: usize| world.node_displacement(NodeId(i)).unwrap_or([0.0; 3]);
        let s = ProbeInput {
            t: data.t,
            displacement: &disp,
            velocity: Some(velocity),
            member_temps: &data.member_temps,
            cable_temps: &data.cable_temps,
            field: data.field,
            reference: self.reference,
            dt: self.dt,
        };
        self.raw_values(&s);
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

    /// Feed `raw_of(s)` at the virtual steps `s = from + k dt` from `k` on, while
    /// `s < tb - dt / 2` and `more()` holds; returns the first `k` not fed.
    fn feed_steps(
        &mut self,
        from: f64,
        mut k: u64,
        tb: f64,
        raw_of: &dyn Fn(f64, &mut Vec<f64>),
        more: &dyn Fn(&Self) -> bool,
    ) -> u64 {
        let mut raw = Vec::with_capacity(self.raw.len());
        loop {
            let s = from + k as f64 * self.dt;
            if !(s < tb - 0.5 * self.dt && more(self)) {
                return k;
            }
            raw_of(s, &mut raw);
            self.raw.copy_from_slice(&raw);
            self.feed(s);
            k += 1;
        }
    }

    /// Feed the quasi-static signal over `(ta, tb)` (see the `sensors` module
    /// documentation) and the placed state (`self.raw`) at `tb`.
    fn bridge(&mut self, ta: f64, raw_a: &[f64], tb: f64) {
        let raw_b = self.raw.clone();
        let accel: Vec<bool> = self
            .channels
            .iter()
            .map(|c| c.probe.is_acceleration())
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
        // The quasi-static continuation is not measured dynamics: it never triggers.
        self.analyser.set_trigger_enabled(false);
        // Pad until a capture in progress completes.
        let k = self.feed_steps(ta, 1, tb, &q, &|me| me.analyser.is_capturing());
        let s = ta + k as f64 * self.dt;
        if tb - s > tail {
            // Skip to the tail before the new window.
            let t_skip = tb - tail;
            self.skipped.push([s - self.dt, t_skip]);
            let mut raw = Vec::with_capacity(raw_b.len());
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
            self.feed_steps(t_skip, 1, tb, &q, &|_| true);
        } else {
            self.feed_steps(ta, k, tb, &q, &|_| true);
        }
        self.quasi_static.push([ta, tb]);
        self.raw.copy_from_slice(&raw_b);
        self.feed(tb);
        self.analyser.set_trigger_enabled(true);
    }
}

/// The channels of `instruments` on `structure` at the step `dt`: names unique, sensors
/// of this structure, band edges below both Nyquist frequencies.
fn channels(
    structure: &Structure,
    instruments: &Instrumentation,
    dt: f64,
) -> Result<Vec<Channel>, DriverError> {
    let cfg = &instruments.analyser;
    let step_rate = 1.0 / dt;
    let mut names = std::collections::BTreeSet::new();
    let mut channels = Vec::with_capacity(instruments.sensors.len());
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
        // samples (see the `sensors` module documentation).
        let chain = ChannelProcessor::new(
            &s.spec.name,
            &s.spec.chain(),
            step_rate,
            seed(&s.spec.name) ^ mix(instruments.noise_seed),
        )
        .map_err(|e| input(e.to_string()))?;
        channels.push(Channel {
            probe: Probe::new(structure, s)?,
            chain,
            last_velocity: 0.0,
        });
    }
    Ok(channels)
}

impl Recorder for SensorSampler {
    /// Start, continue, or bridge the gap since the last sample.
    fn on_place(&mut self, world: &CreakWorld, data: &mut StepData<'_>) -> Result<(), DriverError> {
        let t = data.t;
        let vel = |i: usize| data.velocities.get(i).copied().unwrap_or([0.0; 3]);
        self.raw_from(world, data, &vel);
        // The placed state is quasi-static: no acceleration (the projected velocities are
        // now the placed ones, for the next step's difference).
        for (r, ch) in self.raw.iter_mut().zip(&self.channels) {
            if ch.probe.is_acceleration() {
                *r = 0.0;
            }
        }
        let Some((ta, raw_a)) = self.last.clone() else {
            self.start(t);
            return Ok(());
        };
        let gap = t - ta;
        if gap <= 0.5 * self.dt {
            // A re-placement at the last sample's time: the next step continues from it.
            if let Some((lt, lr)) = &mut self.last {
                *lt = ta.max(t);
                lr.copy_from_slice(&self.raw);
            }
            return Ok(());
        }
        self.bridge(ta, &raw_a, t);
        Ok(())
    }

    fn on_step(&mut self, world: &CreakWorld, data: &mut StepData<'_>) -> Result<(), DriverError> {
        let vel = |i: usize| world.node_velocity(NodeId(i)).unwrap_or([0.0; 3]);
        self.raw_from(world, data, &vel);
        self.feed(data.t);
        data.sensors.clear();
        data.sensors.extend_from_slice(&self.band);
        Ok(())
    }

    /// The sensor values of a quasi-static row: the steady response of each channel's
    /// filter to its quasi-static raw value (accelerations zero; displacements and
    /// strains from the quasi-static solution with the row's slips).
    fn on_static(&mut self, _: &CreakWorld, data: &mut StepData<'_>) -> Result<(), DriverError> {
        let u: Vec<[f64; 3]> = match &mut self.qs {
            Some(qs) => {
                let slips: Vec<f64> = data.joints.iter().map(|j| j.0).collect();
                qs.settle_cables(&data.channels, &slips)?;
                let x = qs.placement(&data.channels, &slips);
                qs.node_displacements(&x)
            }
            None => Vec::new(),
        };
        let disp = |i: usize| u.get(i).copied().unwrap_or([0.0; 3]);
        // Keep the accelerometers' velocity memory: the next window re-seeds it.
        let saved: Vec<f64> = self.channels.iter().map(|c| c.last_velocity).collect();
        let raw_saved = self.raw.clone();
        self.raw_values(&ProbeInput {
            t: data.t,
            displacement: &disp,
            velocity: None,
            member_temps: &data.member_temps,
            cable_temps: &data.cable_temps,
            field: data.field,
            reference: self.reference,
            dt: self.dt,
        });
        data.sensors.clear();
        data.sensors.extend(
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

    fn finish(self: Box<Self>, end: &RunEnd<'_>) -> Result<(), DriverError> {
        super::records::write(*self, end).map(|_| ())
    }

    fn capturing(&self) -> Option<f64> {
        self.analyser.is_capturing().then(|| {
            let cfg = &self.instruments.analyser;
            (cfg.record_points - self.analyser.pre_trigger_points()) as f64 / cfg.sample_rate
        })
    }
}
