//! Event catalogue of a run directory: what each slip did, where it was felt and when.
//!
//! [`Catalog::build`] reads a run directory written by [`crate::driver::run_fixed`]
//! (`events.json`, `histories.csv`, `summary.json` if present, through
//! [`crate::rundir`]) and, for every slip event,
//! collects the joint, time, each temperature group's temperature at breakaway (linear
//! interpolation of the histories), step, direction, duration and released energy, and
//! per sensor in a window around the event. The sensors are the run's declared sensors
//! (the `sensor_<name>_<unit>` columns: accelerometers, strain gauges, thermocouples,
//! displacement gauges, band-limited as declared) when it had any, else every
//! acceleration node (the `acc_<node>_<x|y|z>_m_s2` columns of one node). Per sensor:
//!
//! * the peak magnitude `|a - a0|`, where `a0` is the mean of each component over the
//!   window's pre-event rows (the quasi-static value; when the window has none, as when
//!   a multi-rate window broke away on its first steps, the last row before the window),
//!   and the time of that peak;
//! * the arrival time: the first time `|a - a0|` exceeds
//!   [`CatalogOptions::arrival_fraction`] of that peak (linearly interpolated between
//!   samples), and the arrival order across the acceleration sensors (rank 1 = first;
//!   strain, temperature and displacement channels get an arrival time but no rank);
//! * dominant frequencies: local maxima of the root-sum-square over components of the
//!   Hann-windowed amplitude spectra ([`crate::signal::AmplitudeSpectrum`],
//!   [`crate::signal::dominant_frequencies`]) of the window resampled onto a uniform grid
//!   at the median row spacing of the window ([`uniform_resample`]): the multi-rate
//!   driver's histories are dense inside its dynamic windows and sparse between them, so
//!   the file's mean row rate is not the sample rate of the rows around an event (no
//!   spectra for thermocouples).
//!
//! The window runs from [`CatalogOptions::pre`] before to [`CatalogOptions::post`] after
//! breakaway and is cut at the next event's breakaway (any joint), so that one event's
//! window never holds another's response.
//!
//! Per event it also notes whether the mean group temperature was rising or falling
//! (`trend`: heating or cooling). The structure's lowest natural frequencies
//! ([`NaturalFrequencies`], by `fe::modes` with the joints stuck) are kept to overlay on
//! the events' spectra.
//!
//! Per run it counts events per joint and direction and relates the event rate to the
//! temperature history: events per kelvin of total variation of the mean group temperature
//! (the plain mean of the `T_<group>_K` columns) and events per hour.
//!
//! [`Catalog::write`] stores `catalog.json` and `events.csv` (one row per event, units in
//! the header); [`plots::write_plots`] draws the figures into `DIR/plots/`.

mod build;
mod modes;
#[cfg(feature = "plot")]
pub mod plots;
mod rank;
mod resample;
mod write;

pub use build::{Catalog, CatalogEvent, CatalogOptions, JointCount, RunFigures, SensorResponse};
pub use modes::{NaturalFrequencies, NATURAL_FREQUENCIES};
pub use rank::{top_events, DEFAULT_TOP};
pub use resample::{uniform_resample, MAX_RESAMPLED};

use std::path::PathBuf;

use crate::rundir::RunDirError;

/// Errors building, writing or plotting a catalogue.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CatalogError {
    /// A run-directory file could not be read or written, or is malformed (its path,
    /// line and column, as the run-directory reader gives them).
    #[error(transparent)]
    RunDir(#[from] RunDirError),
    /// An event names a joint the structure does not have.
    #[error("{}: event {index} names joint `{joint}`, which is not a friction joint of structure `{structure}`", path.display())]
    UnknownJoint {
        /// The events file.
        path: PathBuf,
        /// 0-based event index.
        index: usize,
        /// The joint name.
        joint: String,
        /// The structure.
        structure: String,
    },
    /// An option outside its range.
    #[error("catalogue option `{option}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The option.
        option: &'static str,
        /// The value.
        value: f64,
        /// The allowed range.
        range: String,
    },
    /// A plot could not be drawn.
    #[cfg(feature = "plot")]
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
    /// A filter or spectrum could not be computed.
    #[error(transparent)]
    Signal(#[from] crate::signal::SignalError),
}
