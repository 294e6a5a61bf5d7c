//! The figures of a catalogued run, written as PNG into `DIR/plots/`.
//!
//! * `forces.png`: the interface force of each joint that slipped (at most
//!   [`MAX_JOINT_PANELS`], the most energetic first; every joint up to that number when
//!   none slipped) against its `±Fs` (a seat: its moment against the nominal `±Ms`), the
//!   joint's own slips marked;
//! * `structure.png`: a sketch of the structure, an oblique projection of its nodes
//!   ([`sketch`]): members, cables, friction joints, sensors, the joints that slipped
//!   marked and named;
//! * `slip_map.png`: which joint slipped when (joint against time), coloured by the step;
//! * `events_vs_temperature.png`: each event at the mean group temperature at breakaway
//!   (cumulative count), heating and cooling marked;
//! * `temperatures.png`: every temperature group's history, slip events marked;
//! * `slip.png`: each plotted joint's relative displacement (µm);
//! * for each of the top N events by released energy ([`PlotOptions::top`]):
//!   `event_<n>_response.png`, the sensors (declared sensors, else acceleration nodes'
//!   components) around it, time from breakaway; `event_<n>_bandpass.png`, the
//!   acceleration sensors' dominant component, raw and band-passed (5th-order
//!   Butterworth, 5 Hz to 8 kHz with the upper edge clipped to 0.45 of the sample rate,
//!   zero phase) on a uniform grid at the window's row spacing (one curve when the two
//!   agree within 1 %); `event_<n>_spectrum.png`, the amplitude spectra of the
//!   acceleration sensors in the event's window with the structure's natural frequencies
//!   ([`crate::catalog::NaturalFrequencies`]) as vertical lines;
//! * `record_NNNN.png`: the triggered analyser's records (`records/record_NNNN.csv`)
//!   nearest to the plotted events, time from the trigger;
//! * `spectrogram_<node>.png`: short-time FFT of an acceleration sensor's dominant
//!   component (dB re the largest amplitude): the whole history (time from the run's
//!   first row) when its rows are evenly spaced, else (multi-rate runs) the largest
//!   event's window resampled uniformly (time from its breakaway).

mod event;
mod history;
mod joints;
mod records;
pub mod sketch;
mod spectra;

use std::path::{Path, PathBuf};

use crate::rundir::{Histories, RunDirError, SensorColumns};
use crate::signal::{Butterworth, FilterKind};
use crate::structure::Structure;

use super::{Catalog, CatalogError, DEFAULT_TOP};

/// Band-pass edges of the filtered-response plots (Hz).
pub const BAND: (f64, f64) = (5.0, 8000.0);
/// Order of the band-pass filter.
pub const BAND_ORDER: usize = 5;
/// At most this many sensors per figure (the first ones in the histories).
pub const MAX_SENSORS: usize = 6;
/// At most this many joints in `forces.png` and `slip.png`.
pub const MAX_JOINT_PANELS: usize = 8;

/// Options of [`write_plots_with`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlotOptions {
    /// How many events get their own figures: the top N by released energy.
    pub top: usize,
}

impl Default for PlotOptions {
    fn default() -> Self {
        Self { top: DEFAULT_TOP }
    }
}

impl PlotOptions {
    /// Plot the top `n` events.
    #[must_use]
    pub fn top(mut self, n: usize) -> Self {
        self.top = n;
        self
    }
}

/// The figure files of event `k` (0-based) that [`write_plots_with`] may write, without
/// the directory: `event_<k+1>_response.png`, `_bandpass.png`, `_spectrum.png`.
pub fn event_figures(k: usize) -> [String; 3] {
    ["response", "bandpass", "spectrum"].map(|w| format!("event_{}_{w}.png", k + 1))
}

pub(crate) fn sanitize(s: &str) -> String {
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

/// The label of a sensor's component `a`: the declared sensor's name, else
/// `<node> a_<axis>`.
fn component_label(s: &SensorColumns, a: usize) -> String {
    if s.declared {
        s.node.clone()
    } else {
        format!("{} a_{}", s.node, AXES[a])
    }
}

/// Draw every figure of `catalog` (built from the run in `dir`) into `dir/plots/` with
/// the default [`PlotOptions`]; returns the files written. Figures without data (no
/// temperature columns, no sensors, no events) are left out; a plotted joint of
/// `structure` without its `slip_`/`force_` columns is an error naming the file and
/// column.
pub fn write_plots(
    dir: &Path,
    structure: &Structure,
    catalog: &Catalog,
) -> Result<Vec<PathBuf>, CatalogError> {
    write_plots_with(dir, structure, catalog, &PlotOptions::default())
}

/// [`write_plots`] with options.
pub fn write_plots_with(
    dir: &Path,
    structure: &Structure,
    catalog: &Catalog,
    opts: &PlotOptions,
) -> Result<Vec<PathBuf>, CatalogError> {
    let h = Histories::read_dir(dir)?;
    draw_all(&h, dir, structure, catalog, opts)
}

/// [`write_plots`] with the histories already read.
pub fn write_plots_from(
    h: &Histories,
    dir: &Path,
    structure: &Structure,
    catalog: &Catalog,
) -> Result<Vec<PathBuf>, CatalogError> {
    draw_all(h, dir, structure, catalog, &PlotOptions::default())
}

fn draw_all(
    h: &Histories,
    dir: &Path,
    structure: &Structure,
    catalog: &Catalog,
    opts: &PlotOptions,
) -> Result<Vec<PathBuf>, CatalogError> {
    let out = dir.join("plots");
    std::fs::create_dir_all(&out).map_err(|e| RunDirError::io(&out, &e))?;
    let event_times: Vec<f64> = catalog.events.iter().map(|e| e.event.t).collect();
    let mut f = Figures {
        h,
        catalog,
        label: format!("slip event ({})", event_times.len()),
        event_times,
        out,
        written: Vec::new(),
    };
    f.joints(structure)?;
    f.sketch(structure)?;
    f.slip_map()?;
    f.events_vs_temperature()?;
    f.temperatures()?;
    let sensors: Vec<SensorColumns> = h.sensors().into_iter().take(MAX_SENSORS).collect();
    // Band-pass, spectrum and spectrogram figures are for the acceleration sensors.
    let accel: Vec<&SensorColumns> = sensors.iter().filter(|s| s.is_acceleration()).collect();
    let top = catalog.top_events(opts.top);
    if !sensors.is_empty() {
        for &k in &top {
            f.event(k, &sensors, &accel)?;
        }
    }
    f.records(dir, &top)?;
    f.spectrograms(&accel)?;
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

    /// Record a written figure.
    fn wrote(&mut self, p: PathBuf) {
        self.written.push(p);
    }
}
