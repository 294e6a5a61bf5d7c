//! Building the catalogue from a run directory.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

use crate::rundir::{
    interpolate, median_spacing, read_events, EventRecord, Histories, RunSummary, SensorColumns,
    EVENTS_FILE,
};
use crate::signal::{dominant_frequencies, AmplitudeSpectrum, Peak};
use crate::structure::Structure;

use super::modes::NaturalFrequencies;
use super::rank::{top_events, trend_at, trend_word};
use super::resample::uniform_resample;
use super::CatalogError;

/// Options of [`Catalog::build`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CatalogOptions {
    /// Window start before breakaway (s, at least 0).
    pub pre: f64,
    /// Window end after breakaway (s, positive); cut at the next event.
    pub post: f64,
    /// Arrival threshold as a fraction of each sensor's peak, in (0, 1).
    pub arrival_fraction: f64,
    /// Dominant frequencies kept per sensor (0 to 16).
    pub peaks: usize,
    /// Ignore spectral peaks below this frequency (Hz, at least 0).
    pub min_frequency: f64,
    /// Minimum separation of dominant frequencies, in spectral bins (at least 1).
    pub separation_bins: usize,
}

impl Default for CatalogOptions {
    fn default() -> Self {
        Self {
            pre: 2e-3,
            post: 50e-3,
            arrival_fraction: 0.1,
            peaks: 3,
            min_frequency: 1.0,
            separation_bins: 2,
        }
    }
}

impl CatalogOptions {
    /// Check every option against its range.
    pub fn validate(&self) -> Result<(), CatalogError> {
        let bad = |option, value: f64, range: &str| CatalogError::OutOfRange {
            option,
            value,
            range: range.into(),
        };
        if !(self.pre.is_finite() && self.pre >= 0.0) {
            return Err(bad("pre", self.pre, "[0, inf) s"));
        }
        if !(self.post.is_finite() && self.post > 0.0) {
            return Err(bad("post", self.post, "(0, inf) s"));
        }
        if !(self.arrival_fraction > 0.0 && self.arrival_fraction < 1.0) {
            return Err(bad("arrival_fraction", self.arrival_fraction, "(0, 1)"));
        }
        if self.peaks > 16 {
            return Err(bad("peaks", self.peaks as f64, "0 to 16"));
        }
        if !(self.min_frequency.is_finite() && self.min_frequency >= 0.0) {
            return Err(bad("min_frequency", self.min_frequency, "[0, inf) Hz"));
        }
        if self.separation_bins == 0 {
            return Err(bad("separation_bins", 0.0, "at least 1"));
        }
        Ok(())
    }
}

/// One sensor's response to one event.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SensorResponse {
    /// Sensor node (`acc_` columns) or declared sensor name (`sensor_` columns).
    pub node: String,
    /// Unit suffix of the values (`m_s2`, `strain`, `K`, `m`).
    pub unit: String,
    /// Samples in the window.
    pub samples: usize,
    /// Peak of `|a - a0|` in the window (in `unit`, m/s² for accelerations).
    pub peak: f64,
    /// Time of the peak (s).
    pub peak_time: Option<f64>,
    /// Peak `|a_i - a0_i|` per component x, y, z (`None` where the column is absent; a
    /// declared sensor has its one channel as component 0).
    pub component_peaks: [Option<f64>; 3],
    /// First time `|a - a0|` exceeds the arrival fraction of the peak (s).
    pub arrival_time: Option<f64>,
    /// Arrival rank across the event's acceleration sensors (1 = first; ties share the
    /// rank order of the file).
    pub arrival_rank: Option<usize>,
    /// Dominant frequencies, largest first (none for thermocouples).
    pub dominant_frequencies: Vec<Peak>,
    /// Sample rate of the uniform grid the spectrum was taken on (Hz).
    pub spectrum_rate_hz: Option<f64>,
}

/// One catalogued event.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CatalogEvent {
    /// 0-based index in `events.json`.
    pub index: usize,
    /// The run's record of the event.
    #[serde(flatten)]
    pub event: EventRecord,
    /// Each temperature group's temperature at breakaway (K).
    pub temperatures_k: BTreeMap<String, f64>,
    /// Analysis window `[start, end]` (s).
    pub window: [f64; 2],
    /// Sensor responses, in the order of the histories' columns.
    pub sensors: Vec<SensorResponse>,
    /// Acceleration sensors by arrival (first first); sensors that never exceed the
    /// threshold are left out.
    pub arrival_order: Vec<String>,
    /// `heating` or `cooling`: the mean group temperature's trend at breakaway (`null`
    /// where it was flat or unknown).
    pub trend: Option<String>,
}

/// Event counts of one joint.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointCount {
    /// Joint name.
    pub joint: String,
    /// Static friction limit Fs (N).
    pub static_force: f64,
    /// Slips in the positive direction.
    pub positive: usize,
    /// Slips in the negative direction.
    pub negative: usize,
    /// All slips.
    pub total: usize,
    /// Released energy summed over the joint's slips (J).
    pub energy_released: f64,
    /// Slips while the mean group temperature was rising.
    pub heating: usize,
    /// Slips while it was falling.
    pub cooling: usize,
    /// The critical |dT|: the smallest `|T_mean(event) - T_mean(start)|` over the joint's
    /// slips (K; `None` without slips or temperatures). Spec C: no events below it.
    pub critical_delta_t_k: Option<f64>,
}

/// Per-run figures of the catalogue.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunFigures {
    /// Number of events.
    pub events: usize,
    /// Recorded time span of the histories (s).
    pub duration_s: f64,
    /// Counts per joint (every friction joint of the structure, in its order).
    pub per_joint: Vec<JointCount>,
    /// Mean group temperature at the first history row (K).
    pub mean_temperature_start_k: Option<f64>,
    /// Mean group temperature at the last history row (K).
    pub mean_temperature_end_k: Option<f64>,
    /// Net change of the mean group temperature (K).
    pub mean_temperature_change_k: Option<f64>,
    /// Total variation `sum |ΔT|` of the mean group temperature (K).
    pub mean_temperature_variation_k: Option<f64>,
    /// Mean absolute rate of the mean group temperature (K/h).
    pub temperature_rate_k_per_h: Option<f64>,
    /// Events per kelvin of total variation (`None` if the temperature never changed).
    pub events_per_kelvin: Option<f64>,
    /// Events per hour of recorded time.
    pub events_per_hour: Option<f64>,
    /// Lowest and highest mean group temperature at an event (K).
    pub event_temperature_range_k: Option<[f64; 2]>,
    /// Released energy summed over all events (J).
    pub energy_released: f64,
    /// Index of the event that released the most energy.
    pub largest_event: Option<usize>,
}

/// The event catalogue of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Catalog {
    /// Structure name.
    pub structure: String,
    /// Load file named in `summary.json` (if any).
    pub load: Option<String>,
    /// Time step from `summary.json` (s).
    pub dt: Option<f64>,
    /// Substeps from `summary.json`.
    pub substeps: Option<u64>,
    /// Sample rate of the histories around the events (Hz): one over the median row
    /// spacing inside the events' windows (the whole history without events), i.e. the
    /// dense rate of a multi-rate history, whose mean rate is far lower.
    pub sample_rate_hz: Option<f64>,
    /// `true` when the history rows are evenly spaced (a fixed-step run).
    pub uniform_rows: bool,
    /// The shortest and the longest interval between history rows (s; `None` with fewer
    /// than two rows).
    pub row_interval_range_s: Option<[f64; 2]>,
    /// Temperature groups of the histories, in column order.
    pub groups: Vec<String>,
    /// Sensors of the histories (node or declared sensor names), in column order.
    pub sensors: Vec<String>,
    /// Unit suffix of each sensor (`m_s2`, `strain`, `K`, `m`).
    pub sensor_units: Vec<String>,
    /// `true` when the sensors are the run's declared sensors (`sensor_` columns).
    pub declared_sensors: bool,
    /// The options used.
    pub options: CatalogOptions,
    /// The structure's lowest natural frequencies (overlaid on the events' spectra).
    pub natural_frequencies: NaturalFrequencies,
    /// Per-run figures.
    pub run: RunFigures,
    /// The events.
    pub events: Vec<CatalogEvent>,
}

impl Catalog {
    /// Build the catalogue of the run in `dir` (`events.json`, `histories.csv`, optional
    /// `summary.json`) for `structure`.
    pub fn build(
        dir: &Path,
        structure: &Structure,
        opts: &CatalogOptions,
    ) -> Result<Self, CatalogError> {
        opts.validate()?;
        let events_path = dir.join(EVENTS_FILE);
        let events = read_events(&events_path)?;
        let histories = Histories::read_dir(dir)?;
        let summary = RunSummary::read_dir(dir)?;
        let mut cat = Self::from_parts(events, &histories, structure, opts, &events_path)?;
        if let Some(s) = summary {
            cat.load = Some(s.load);
            cat.dt = Some(s.dt);
            cat.substeps = Some(s.substeps as u64);
        }
        Ok(cat)
    }

    /// Build from events and histories already read (`events_path` names the events'
    /// source in errors).
    pub fn from_parts(
        events: Vec<EventRecord>,
        histories: &Histories,
        structure: &Structure,
        opts: &CatalogOptions,
        events_path: &Path,
    ) -> Result<Self, CatalogError> {
        opts.validate()?;
        let joints = structure.friction_joints();
        for (index, e) in events.iter().enumerate() {
            if !joints.iter().any(|j| j.name == e.joint) {
                return Err(CatalogError::UnknownJoint {
                    path: events_path.to_path_buf(),
                    index,
                    joint: e.joint.clone(),
                    structure: structure.name().to_string(),
                });
            }
        }
        let groups = histories.temperature_columns();
        let sensors = histories.sensors();
        let time = histories.time();
        let mean_t = mean_temperature(histories);

        let mut starts: Vec<f64> = events.iter().map(|e| e.t).collect();
        starts.sort_by(f64::total_cmp);
        let mut out = Vec::with_capacity(events.len());
        for (index, e) in events.iter().enumerate() {
            let next = starts.iter().copied().find(|&s| s > e.t);
            let start = e.t - opts.pre;
            let end = next.map_or(e.t + opts.post, |n| n.min(e.t + opts.post));
            let temperatures_k = groups
                .iter()
                .map(|(g, c)| (g.clone(), histories.at(*c, e.t)))
                .collect();
            let mut responses: Vec<SensorResponse> = sensors
                .iter()
                .map(|s| sensor_response(histories, s, e.t, start, end, opts))
                .collect();
            let mut order: Vec<usize> = (0..responses.len())
                .filter(|&i| responses[i].arrival_time.is_some() && sensors[i].is_acceleration())
                .collect();
            order.sort_by(|&a, &b| {
                let ta = responses[a].arrival_time.unwrap_or(f64::INFINITY);
                let tb = responses[b].arrival_time.unwrap_or(f64::INFINITY);
                ta.total_cmp(&tb).then(a.cmp(&b))
            });
            for (rank, &i) in order.iter().enumerate() {
                responses[i].arrival_rank = Some(rank + 1);
            }
            let arrival_order = order.iter().map(|&i| responses[i].node.clone()).collect();
            out.push(CatalogEvent {
                index,
                event: e.clone(),
                temperatures_k,
                window: [start, end],
                sensors: responses,
                arrival_order,
                trend: trend_word(trend_at(time, &mean_t, e.t)),
            });
        }

        // Per-run figures.
        let duration_s = match (time.first(), time.last()) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        };
        let per_joint = joints
            .iter()
            .map(|j| {
                let mine: Vec<&EventRecord> = events.iter().filter(|e| e.joint == j.name).collect();
                JointCount {
                    joint: j.name.clone(),
                    static_force: j.static_force,
                    positive: mine.iter().filter(|e| e.direction > 0.0).count(),
                    negative: mine.iter().filter(|e| e.direction < 0.0).count(),
                    total: mine.len(),
                    energy_released: mine.iter().map(|e| e.energy_released).sum(),
                    heating: count_trend(time, &mean_t, &mine, 1.0),
                    cooling: count_trend(time, &mean_t, &mine, -1.0),
                    critical_delta_t_k: critical_delta_t(time, &mean_t, &mine),
                }
            })
            .collect();
        let finite: Vec<f64> = mean_t.iter().copied().filter(|v| v.is_finite()).collect();
        let variation = (finite.len() >= 2)
            .then(|| finite.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>());
        let n = events.len();
        let event_temps: Vec<f64> = events
            .iter()
            .map(|e| interpolate(time, &mean_t, e.t))
            .filter(|v| v.is_finite())
            .collect();
        let run = RunFigures {
            events: n,
            duration_s,
            per_joint,
            mean_temperature_start_k: finite.first().copied(),
            mean_temperature_end_k: finite.last().copied(),
            mean_temperature_change_k: (finite.len() >= 2)
                .then(|| finite[finite.len() - 1] - finite[0]),
            mean_temperature_variation_k: variation,
            temperature_rate_k_per_h: variation
                .filter(|_| duration_s > 0.0)
                .map(|v| v / duration_s * 3600.0),
            events_per_kelvin: variation.filter(|v| *v > 0.0).map(|v| n as f64 / v),
            events_per_hour: (duration_s > 0.0).then(|| n as f64 / duration_s * 3600.0),
            event_temperature_range_k: (!event_temps.is_empty()).then(|| {
                [
                    event_temps.iter().copied().fold(f64::INFINITY, f64::min),
                    event_temps
                        .iter()
                        .copied()
                        .fold(f64::NEG_INFINITY, f64::max),
                ]
            }),
            energy_released: events.iter().map(|e| e.energy_released).sum(),
            largest_event: (0..n).max_by(|&a, &b| {
                events[a]
                    .energy_released
                    .total_cmp(&events[b].energy_released)
                    .then(b.cmp(&a))
            }),
        };
        Ok(Self {
            structure: structure.name().to_string(),
            load: None,
            dt: None,
            substeps: None,
            sample_rate_hz: event_row_rate(histories, &out),
            uniform_rows: histories.is_uniform(),
            row_interval_range_s: interval_range(time),
            groups: groups.into_iter().map(|(g, _)| g).collect(),
            sensor_units: sensors.iter().map(|s| s.unit.clone()).collect(),
            declared_sensors: sensors.iter().any(|s| s.declared),
            sensors: sensors.into_iter().map(|s| s.node).collect(),
            options: opts.clone(),
            natural_frequencies: NaturalFrequencies::of(structure),
            run,
            events: out,
        })
    }

    /// The first event and the one that released the most energy (one entry if they
    /// coincide), as indices into [`Catalog::events`]: what earlier versions plotted;
    /// the figures now show [`Catalog::top_events`].
    pub fn chosen_events(&self) -> Vec<usize> {
        let mut v = Vec::new();
        if !self.events.is_empty() {
            v.push(0);
        }
        if let Some(k) = self.run.largest_event {
            if !v.contains(&k) {
                v.push(k);
            }
        }
        v
    }

    /// The `n` events that released the most energy (largest first), as indices into
    /// [`Catalog::events`]: the events the figures and the report show.
    pub fn top_events(&self, n: usize) -> Vec<usize> {
        let records: Vec<EventRecord> = self.events.iter().map(|e| e.event.clone()).collect();
        top_events(&records, n)
    }
}

/// One over the median row spacing inside the events' windows (all events pooled; the
/// whole history without events): the rate of the rows the responses are read from.
fn event_row_rate(h: &Histories, events: &[CatalogEvent]) -> Option<f64> {
    let time = h.time();
    if events.is_empty() {
        return median_spacing(time).map(|d| 1.0 / d);
    }
    let mut pooled = Vec::new();
    for e in events {
        let rows = window_rows(time, e.window[0], e.window[1]);
        pooled.extend_from_slice(&time[rows]);
        // Keep windows apart: a NaN spacing is dropped by `median_spacing`.
        pooled.push(f64::NAN);
    }
    median_spacing(&pooled).map(|d| 1.0 / d)
}

/// The shortest and longest positive spacing of `time` (rows at one time are skipped).
fn interval_range(time: &[f64]) -> Option<[f64; 2]> {
    time.windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| d.is_finite() && *d > 0.0)
        .fold(None, |acc: Option<[f64; 2]>, d| match acc {
            None => Some([d, d]),
            Some([lo, hi]) => Some([lo.min(d), hi.max(d)]),
        })
}

/// The plain mean of the temperature-group columns per row (NaN where none is finite).
pub(crate) fn mean_temperature(h: &Histories) -> Vec<f64> {
    let cols = h.temperature_columns();
    (0..h.len())
        .map(|r| {
            let vals: Vec<f64> = cols
                .iter()
                .map(|(_, c)| h.columns[*c][r])
                .filter(|v| v.is_finite())
                .collect();
            if vals.is_empty() {
                f64::NAN
            } else {
                vals.iter().sum::<f64>() / vals.len() as f64
            }
        })
        .collect()
}

/// Rows of the histories with `start <= t <= end`.
pub(crate) fn window_rows(time: &[f64], start: f64, end: f64) -> std::ops::Range<usize> {
    let a = time.partition_point(|&t| t < start);
    let b = time.partition_point(|&t| t <= end);
    a..b.max(a)
}

/// The baseline-removed components of one sensor over `rows`: `(components, present)`.
pub(crate) fn sensor_window(
    h: &Histories,
    s: &SensorColumns,
    rows: std::ops::Range<usize>,
    t_event: f64,
) -> [Option<Vec<f64>>; 3] {
    let time = h.time();
    let mut out: [Option<Vec<f64>>; 3] = [None, None, None];
    for (k, c) in s.components.iter().enumerate() {
        let Some(c) = c else { continue };
        let col = &h.columns[*c][rows.clone()];
        let t = &time[rows.clone()];
        let pre: Vec<f64> = t
            .iter()
            .zip(col)
            .filter(|(t, v)| **t < t_event && v.is_finite())
            .map(|(_, v)| *v)
            .collect();
        // Without pre-event rows in the window (a multi-rate window that broke away on
        // its first steps), the last finite row before the window: zero for the
        // accelerations of a quasi-static row, the quasi-static value of the others.
        let base = if pre.is_empty() {
            h.columns[*c][..rows.start]
                .iter()
                .rev()
                .find(|v| v.is_finite())
                .copied()
                .unwrap_or(0.0)
        } else {
            pre.iter().sum::<f64>() / pre.len() as f64
        };
        out[k] = Some(
            col.iter()
                .map(|v| if v.is_finite() { v - base } else { 0.0 })
                .collect(),
        );
    }
    out
}

/// The root-sum-square over components of the Hann-windowed amplitude spectra of
/// `comps` (samples at `t`), each resampled onto a uniform grid at the median row
/// spacing: the grid's sample rate (Hz), its length and the spectrum.
pub(crate) fn rss_spectrum(
    t: &[f64],
    comps: &[Option<Vec<f64>>; 3],
) -> Option<(f64, usize, AmplitudeSpectrum)> {
    let grids: Vec<(f64, Vec<f64>)> = comps
        .iter()
        .flatten()
        .filter_map(|c| uniform_resample(t, c))
        .collect();
    let spectra: Vec<AmplitudeSpectrum> = grids
        .iter()
        .filter(|(_, x)| x.len() >= 4)
        .filter_map(|(fs, x)| AmplitudeSpectrum::new(x, *fs).ok())
        .collect();
    let (first, (fs, x)) = (spectra.first()?, grids.first()?);
    let amplitude = (0..first.amplitude.len())
        .map(|k| {
            spectra
                .iter()
                .map(|s| s.amplitude[k] * s.amplitude[k])
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    Some((
        *fs,
        x.len(),
        AmplitudeSpectrum {
            frequency: first.frequency.clone(),
            amplitude,
        },
    ))
}

fn sensor_response(
    h: &Histories,
    s: &SensorColumns,
    t_event: f64,
    start: f64,
    end: f64,
    opts: &CatalogOptions,
) -> SensorResponse {
    let time = h.time();
    let rows = window_rows(time, start, end);
    let t = &time[rows.clone()];
    let comps = sensor_window(h, s, rows, t_event);
    let n = t.len();
    let magnitude: Vec<f64> = (0..n)
        .map(|i| {
            comps
                .iter()
                .flatten()
                .map(|c| c[i] * c[i])
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    let (mut peak, mut peak_i) = (0.0, None);
    for (i, &m) in magnitude.iter().enumerate() {
        if m > peak {
            peak = m;
            peak_i = Some(i);
        }
    }
    let component_peaks = [0, 1, 2].map(|k| {
        comps[k]
            .as_ref()
            .map(|c| c.iter().fold(0.0f64, |m, v| m.max(v.abs())))
    });
    let arrival_time = peak_i.and_then(|_| {
        let thr = opts.arrival_fraction * peak;
        let i = magnitude.iter().position(|&m| m > thr)?;
        if i == 0 {
            return Some(t[0]);
        }
        let (m0, m1) = (magnitude[i - 1], magnitude[i]);
        Some(t[i - 1] + (thr - m0) / (m1 - m0) * (t[i] - t[i - 1]))
    });
    let mut dominant = Vec::new();
    let mut spectrum_rate = None;
    // No spectra of temperatures (a thermocouple's window is a slow drift).
    if n >= 4 && opts.peaks > 0 && s.unit != "K" {
        // A uniform grid at the window's median row spacing (multi-rate histories are not
        // evenly spaced).
        if let Some((fs, len, rss)) = rss_spectrum(t, &comps) {
            let df = fs / len as f64;
            dominant = dominant_frequencies(
                &rss,
                opts.peaks,
                opts.min_frequency,
                opts.separation_bins as f64 * df,
            );
            spectrum_rate = Some(fs);
        }
    }
    SensorResponse {
        node: s.node.clone(),
        unit: s.unit.clone(),
        samples: n,
        peak,
        peak_time: peak_i.map(|i| t[i]),
        component_peaks,
        arrival_time,
        arrival_rank: None,
        dominant_frequencies: dominant,
        spectrum_rate_hz: spectrum_rate,
    }
}

/// Slips of `events` while the mean temperature `mean_t` (at `time`) moved in the
/// direction of `sign` (the slope over the history interval that holds the event).
fn count_trend(time: &[f64], mean_t: &[f64], events: &[&EventRecord], sign: f64) -> usize {
    events
        .iter()
        .filter(|e| trend_at(time, mean_t, e.t) == Some(sign))
        .count()
}

/// The smallest `|T_mean(event) - T_mean(start)|` over `events` (K).
fn critical_delta_t(time: &[f64], mean_t: &[f64], events: &[&EventRecord]) -> Option<f64> {
    let start = mean_t.iter().copied().find(|v| v.is_finite())?;
    events
        .iter()
        .map(|e| (interpolate(time, mean_t, e.t) - start).abs())
        .filter(|v| v.is_finite())
        .reduce(f64::min)
}
