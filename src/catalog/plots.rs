//! The figures of a catalogued run, written as PNG into `DIR/plots/`.
//!
//! * `temperatures.png`: every temperature group's history, slip events marked;
//! * `forces.png`: each joint's interface force against its `±Fs`;
//! * `slip.png`: each joint's relative displacement (µm);
//! * `event_<n>_response.png`: the sensors (declared sensors, else acceleration nodes'
//!   components) around a chosen event (the first and the one that released the most
//!   energy), time from breakaway;
//! * `event_<n>_bandpass.png`: the acceleration sensors' dominant component, raw and
//!   band-passed (5th-order Butterworth, 5 Hz to 8 kHz with the upper edge clipped to 0.45
//!   of the sample rate, applied forward and backward for zero phase) on a uniform grid at
//!   the window's row spacing;
//! * `spectrogram_<node>.png`: short-time FFT of an acceleration sensor's dominant
//!   component (dB re the largest amplitude): the whole history when its rows are evenly
//!   spaced, else (multi-rate runs) the largest event's window resampled uniformly;
//! * `events_vs_temperature.png`: cumulative event count against the mean temperature.

use std::path::{Path, PathBuf};

use crate::plot::{Heatmap, Panel, TimeSeriesFigure, XyPlot};
use crate::signal::{Butterworth, FilterKind, Spectrogram};
use crate::structure::Structure;

use crate::rundir::{interpolate, joint_columns, Histories, SensorColumns};

use super::build::{mean_temperature, window_rows};
use super::{uniform_resample, Catalog, CatalogError};

/// Band-pass edges of the filtered-response plots (Hz).
pub const BAND: (f64, f64) = (5.0, 8000.0);
/// Order of the band-pass filter.
pub const BAND_ORDER: usize = 5;
/// At most this many sensors per figure (the first ones in the histories).
pub const MAX_SENSORS: usize = 6;

fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The component (0 = x, 1 = y, 2 = z) of `s` with the largest variance over `rows`.
fn dominant_component(
    h: &Histories,
    s: &SensorColumns,
    rows: std::ops::Range<usize>,
) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (k, c) in s.components.iter().enumerate() {
        let Some(c) = c else { continue };
        let v: Vec<f64> = h.columns[*c][rows.clone()]
            .iter()
            .copied()
            .filter(|x| x.is_finite())
            .collect();
        if v.is_empty() {
            continue;
        }
        let m = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>();
        if best.is_none_or(|(_, b)| var > b) {
            best = Some((k, var));
        }
    }
    best.map(|(k, _)| k)
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// Draw every figure of `catalog` (built from the run in `dir`) into `dir/plots/`;
/// returns the files written. Figures without data (no temperature columns, no sensors,
/// no events) are left out; a joint of `structure` without its `slip_`/`force_` columns
/// is an error naming the file and column.
pub fn write_plots(
    dir: &Path,
    structure: &Structure,
    catalog: &Catalog,
) -> Result<Vec<PathBuf>, CatalogError> {
    let h = Histories::read_dir(dir)?;
    write_plots_from(&h, dir, structure, catalog)
}

/// [`write_plots`] with the histories already read.
pub fn write_plots_from(
    h: &Histories,
    dir: &Path,
    structure: &Structure,
    catalog: &Catalog,
) -> Result<Vec<PathBuf>, CatalogError> {
    let out = dir.join("plots");
    std::fs::create_dir_all(&out).map_err(|e| CatalogError::Io {
        path: out.clone(),
        message: e.to_string(),
    })?;
    let event_times: Vec<f64> = catalog.events.iter().map(|e| e.event.t).collect();
    let mut f = Figures {
        h,
        catalog,
        label: format!("slip event ({})", event_times.len()),
        event_times,
        out,
        written: Vec::new(),
    };
    f.temperatures()?;
    f.joints(structure)?;
    let sensors: Vec<SensorColumns> = h.sensors().into_iter().take(MAX_SENSORS).collect();
    // Band-pass and spectrogram figures are for the acceleration sensors.
    let accel: Vec<&SensorColumns> = sensors.iter().filter(|s| s.is_acceleration()).collect();
    if !sensors.is_empty() {
        for &k in &catalog.chosen_events() {
            f.event(k, &sensors, &accel)?;
        }
    }
    f.spectrograms(&accel)?;
    f.events_vs_temperature()?;
    Ok(f.written)
}

/// The band-pass filter of the response plots at the sample rate `fs` (the upper edge
/// clipped to 0.45 fs); `None` when no band is left.
fn band_filter(fs: f64) -> Option<Butterworth> {
    let hi = BAND.1.min(0.45 * fs);
    (hi > BAND.0)
        .then(|| Butterworth::new(BAND_ORDER, FilterKind::BandPass(BAND.0, hi), fs))
        .and_then(Result::ok)
}

/// What every figure of a run draws from, and the files written so far.
struct Figures<'a> {
    h: &'a Histories,
    catalog: &'a Catalog,
    event_times: Vec<f64>,
    label: String,
    out: PathBuf,
    written: Vec<PathBuf>,
}

impl Figures<'_> {
    fn name(&self) -> &str {
        &self.catalog.structure
    }

    /// A time-history figure with the slip events marked.
    fn timeline(&self, title: String) -> TimeSeriesFigure {
        TimeSeriesFigure::new(title)
            .x_label("time (s)")
            .events(self.event_times.clone())
            .event_label(self.label.as_str())
    }

    /// `temperatures.png`.
    fn temperatures(&mut self) -> Result<(), CatalogError> {
        let h = self.h;
        let groups = h.temperature_columns();
        if groups.is_empty() || h.is_empty() {
            return Ok(());
        }
        let mut panel = Panel::new("temperature (K)");
        for (g, c) in &groups {
            panel = panel.series(g.as_str(), h.time(), &h.columns[*c]);
        }
        let p = self.out.join("temperatures.png");
        self.timeline(format!("{}: temperature groups", self.name()))
            .panel(panel)
            .size(1400, 420)
            .save_png(&p)?;
        self.written.push(p);
        Ok(())
    }

    /// `forces.png` and `slip.png`.
    fn joints(&mut self, structure: &Structure) -> Result<(), CatalogError> {
        let (h, time) = (self.h, self.h.time());
        let joints = structure.friction_joints();
        if joints.is_empty() || h.is_empty() {
            return Ok(());
        }
        let name = self.name();
        let mut forces = self.timeline(format!("{name}: interface forces against ±Fs"));
        let mut slips = self.timeline(format!("{name}: relative displacement at the joints"));
        for j in joints {
            let [slip_column, force_column] = joint_columns(&j.name);
            let f = h.require(&force_column)?;
            let s = h.require(&slip_column)?;
            let fs = j.static_force;
            let ends = [time[0], time[time.len() - 1]];
            forces = forces.panel(
                Panel::new(format!("{} force (N)", j.name))
                    .series("interface force", time, f)
                    .series(format!("+Fs = {fs} N"), &ends, &[fs, fs])
                    .series(format!("−Fs = {} N", -fs), &ends, &[-fs, -fs]),
            );
            let um: Vec<f64> = s.iter().map(|v| v * 1e6).collect();
            slips = slips.panel(Panel::new(format!("{} slip (µm)", j.name)).series(
                "x1 − x2",
                time,
                &um,
            ));
        }
        let p = self.out.join("forces.png");
        forces.save_png(&p)?;
        self.written.push(p);
        let p = self.out.join("slip.png");
        slips.save_png(&p)?;
        self.written.push(p);
        Ok(())
    }

    /// `event_<k+1>_response.png` and `event_<k+1>_bandpass.png` of event `k`.
    fn event(
        &mut self,
        k: usize,
        sensors: &[SensorColumns],
        accel: &[&SensorColumns],
    ) -> Result<(), CatalogError> {
        let (h, time) = (self.h, self.h.time());
        let e = &self.catalog.events[k];
        // Show a sixth of the window before breakaway (where the legend sits), but
        // never the previous event's response.
        let span = e.window[1] - e.event.t;
        let previous = self
            .event_times
            .iter()
            .copied()
            .filter(|&t| t < e.event.t)
            .fold(f64::NEG_INFINITY, f64::max);
        let start = (e.event.t - span / 5.0).min(e.window[0]).max(previous);
        let rows = window_rows(time, start, e.window[1]);
        if rows.len() < 2 {
            return Ok(());
        }
        let t_ms: Vec<f64> = time[rows.clone()]
            .iter()
            .map(|t| (t - e.event.t) * 1e3)
            .collect();
        let title = format!(
            "{}: event {} at {} (t = {:.6} s, {:.3e} J released)",
            self.name(),
            k + 1,
            e.event.joint,
            e.event.t,
            e.event.energy_released
        );
        let mut fig = TimeSeriesFigure::new(title)
            .x_label("time from breakaway (ms)")
            .events(vec![0.0])
            .event_label("breakaway");
        for s in sensors {
            let mut panel = if s.declared {
                Panel::new(format!("{} ({})", s.node, s.unit_symbol()))
            } else {
                Panel::new(format!("{} accel. (m/s²)", s.node))
            };
            for (a, c) in s.components.iter().enumerate() {
                if let Some(c) = c {
                    let label = if s.declared {
                        s.node.clone()
                    } else {
                        format!("a_{}", AXES[a])
                    };
                    panel = panel.series(label, &t_ms, &h.columns[*c][rows.clone()]);
                }
            }
            fig = fig.panel(panel);
        }
        let p = self.out.join(format!("event_{}_response.png", k + 1));
        fig.save_png(&p)?;
        self.written.push(p);
        self.bandpass(k, rows, &t_ms, accel)
    }

    /// `event_<k+1>_bandpass.png`: the acceleration sensors' dominant components over
    /// `rows`, raw and band-passed on a uniform grid at the window's row spacing (the
    /// multi-rate driver's rows are not evenly spaced).
    fn bandpass(
        &mut self,
        k: usize,
        rows: std::ops::Range<usize>,
        t_ms: &[f64],
        accel: &[&SensorColumns],
    ) -> Result<(), CatalogError> {
        let h = self.h;
        let t_event = self.catalog.events[k].event.t;
        let t_rows = &h.time()[rows.clone()];
        let Some((fs_w, _)) = uniform_resample(t_rows, t_rows) else {
            return Ok(());
        };
        let (Some(f), false) = (band_filter(fs_w), accel.is_empty()) else {
            return Ok(());
        };
        let hi = match f.kind {
            FilterKind::BandPass(_, hi) => hi,
            _ => BAND.1,
        };
        let mut fig = TimeSeriesFigure::new(format!(
            "event {}: raw and band-passed {}–{:.0} Hz (Butterworth order {BAND_ORDER}, zero phase)",
            k + 1,
            BAND.0,
            hi
        ))
        .x_label("time from breakaway (ms)")
        .events(vec![0.0])
        .event_label("breakaway");
        let mut panels = 0;
        for s in accel {
            let Some(a) = dominant_component(h, s, rows.clone()) else {
                continue;
            };
            let Some(c) = s.components[a] else { continue };
            let Some((fs, x)) = uniform_resample(t_rows, &h.columns[c][rows.clone()]) else {
                continue;
            };
            let y = f.filtfilt(&x);
            let tg: Vec<f64> = (0..x.len())
                .map(|i| (t_rows[0] + i as f64 / fs - t_event) * 1e3)
                .collect();
            let label = if s.declared {
                format!("{} (m/s²)", s.node)
            } else {
                format!("{} a_{} (m/s²)", s.node, AXES[a])
            };
            fig = fig.panel(
                Panel::new(label)
                    .series("raw", t_ms, &h.columns[c][rows.clone()])
                    .series("band-passed", &tg, &y),
            );
            panels += 1;
        }
        if panels > 0 {
            let p = self.out.join(format!("event_{}_bandpass.png", k + 1));
            fig.save_png(&p)?;
            self.written.push(p);
        }
        Ok(())
    }

    /// `spectrogram_<node>.png` of the first four acceleration sensors: of the whole
    /// history when its rows are evenly spaced; of the largest event's window, resampled
    /// at its row spacing, when they are not (multi-rate runs).
    fn spectrograms(&mut self, accel: &[&SensorColumns]) -> Result<(), CatalogError> {
        let (h, time) = (self.h, self.h.time());
        let span = if h.is_uniform() {
            Some((0..h.len(), None))
        } else {
            self.catalog.run.largest_event.map(|k| {
                let e = &self.catalog.events[k];
                (window_rows(time, e.window[0], e.window[1]), Some(k))
            })
        };
        let Some((rows, event)) = span else {
            return Ok(());
        };
        for s in accel.iter().take(4) {
            let Some(a) = dominant_component(h, s, rows.clone()) else {
                continue;
            };
            let Some(c) = s.components[a] else { continue };
            let t_rows = &time[rows.clone()];
            let Some((fs, x)) = uniform_resample(t_rows, &h.columns[c][rows.clone()]) else {
                continue;
            };
            let n = x.len();
            let mut window = 64usize;
            while window * 2 <= 1024 && window * 2 * 16 <= n {
                window *= 2;
            }
            if n < window {
                continue;
            }
            // At most ~600 frames: long histories get a larger hop, not a wider image.
            let hop = (window / 4).max((n - window) / 600 + 1);
            let sg = Spectrogram::new(&x, fs, window, hop)?;
            let max = sg.amplitude.iter().flatten().fold(0.0f64, |m, v| m.max(*v));
            if !(max > 0.0) {
                continue;
            }
            let db: Vec<Vec<f64>> = sg
                .amplitude
                .iter()
                .map(|fr| {
                    fr.iter()
                        .map(|v| (20.0 * (v / max).log10()).max(-80.0))
                        .collect()
                })
                .collect();
            let t: Vec<f64> = sg.times.iter().map(|x| x + t_rows[0]).collect();
            let p = self
                .out
                .join(format!("spectrogram_{}.png", sanitize(&s.node)));
            let what = if s.declared {
                s.node.clone()
            } else {
                format!("{} a_{}", s.node, AXES[a])
            };
            let scope = match event {
                Some(k) => format!(", event {} window resampled", k + 1),
                None => String::new(),
            };
            Heatmap::new(format!(
                "{}: spectrogram of {what} ({window}-point Hann frames, {fs:.0} Hz sampling{scope})",
                self.name()
            ))
            .labels("time (s)", "frequency (Hz)", "amplitude (dB re max)")
            .data(&t, &sg.frequency, db)
            .z_range(-80.0, 0.0)
            .save_png(&p)?;
            self.written.push(p);
        }
        Ok(())
    }

    /// `events_vs_temperature.png`: cumulative events against the mean temperature.
    fn events_vs_temperature(&mut self) -> Result<(), CatalogError> {
        if self.catalog.events.is_empty() {
            return Ok(());
        }
        let mean = mean_temperature(self.h);
        let time = self.h.time();
        let mut pts: Vec<(f64, f64)> = self
            .event_times
            .iter()
            .map(|&t| interpolate(time, &mean, t))
            .enumerate()
            .map(|(i, temp)| (temp, (i + 1) as f64))
            .filter(|(t, _)| t.is_finite())
            .collect();
        if pts.is_empty() {
            return Ok(());
        }
        pts.sort_by(|a, b| a.1.total_cmp(&b.1));
        let (x, y): (Vec<f64>, Vec<f64>) = pts.into_iter().unzip();
        let p = self.out.join("events_vs_temperature.png");
        XyPlot::new(format!(
            "{}: cumulative slip events against mean temperature",
            self.name()
        ))
        .labels(
            "mean group temperature at breakaway (K)",
            "cumulative events",
        )
        .series("events", &x, &y)
        .points(true)
        .save_png(&p)?;
        self.written.push(p);
        Ok(())
    }
}
