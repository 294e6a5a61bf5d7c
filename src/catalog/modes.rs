//! The structure's natural frequencies, overlaid on the events' amplitude spectra.

use serde::Serialize;

use crate::fe::{modes, ModeOptions};
use crate::structure::Structure;

/// How many natural frequencies the catalogue keeps.
pub const NATURAL_FREQUENCIES: usize = 10;

/// The structure's lowest natural frequencies and where they come from.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct NaturalFrequencies {
    /// Frequencies (Hz), lowest first; empty when the modal analysis failed.
    pub frequencies_hz: Vec<f64>,
    /// Where they come from (the modal analysis and its assumptions), or why there are
    /// none.
    pub source: String,
}

impl NaturalFrequencies {
    /// The lowest [`NATURAL_FREQUENCIES`] modes of `structure` by `fe::modes` (every
    /// friction joint stuck, every cable taut, consistent mass); rigid-body modes (below
    /// 1e-3 Hz) left out.
    pub fn of(structure: &Structure) -> Self {
        let opts = ModeOptions {
            count: NATURAL_FREQUENCIES,
            ..ModeOptions::default()
        };
        match modes(structure, &opts) {
            Ok(m) => Self {
                frequencies_hz: m
                    .frequencies_hz()
                    .into_iter()
                    .filter(|f| f.is_finite() && *f > 1e-3)
                    .collect(),
                source: format!(
                    "fe::modes of structure `{}`: the lowest {NATURAL_FREQUENCIES} modes, friction joints stuck, cables taut, consistent mass ({} solver, {} equations)",
                    structure.name(),
                    if m.lanczos { "Lanczos" } else { "dense" },
                    m.equations
                ),
            },
            Err(e) => Self {
                frequencies_hz: Vec::new(),
                source: format!("no natural frequencies: the modal analysis failed ({e})"),
            },
        }
    }
}
