//! The instruments of a run: resolved sensors and the analyser settings.

use crate::instruments::{AnalyserConfig, TriggerSource};
use crate::structure::{Sensor, SensorKind, Structure};

/// The sensors of a run and the analyser that records them. Built from the structure's
/// own sensors ([`Instrumentation::of_structure`]) or from a run file, which adds to and
/// overrides them by name ([`crate::scenario::LoadFile::instrumentation`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Instrumentation {
    /// The channels, in order (the analyser's channel indices).
    pub sensors: Vec<Sensor>,
    /// The triggered analyser. [`TriggerSource::Any`] arms on the accelerometer channels
    /// only (the threshold is in m/s²), or on every channel when there is no
    /// accelerometer; [`TriggerSource::Channel`] on that channel.
    pub analyser: AnalyserConfig,
    /// Mixed into every channel's noise seed (each channel's own seed comes from its
    /// name). `0`, the default, keeps the names' seeds, so a file's runs are
    /// reproducible; a sweep gives each case its own (from the case seed), so the noise
    /// is independent from case to case.
    pub noise_seed: u64,
}

impl Instrumentation {
    /// The structure's declared sensors with the default analyser (51.2 kHz, 4096
    /// points, 10 % pre-trigger, 0.01 g threshold on any accelerometer).
    pub fn of_structure(structure: &Structure) -> Self {
        Self {
            sensors: structure.sensors().to_vec(),
            analyser: AnalyserConfig::default(),
            noise_seed: 0,
        }
    }

    /// The same channels with another noise seed.
    #[must_use]
    pub fn with_noise_seed(mut self, seed: u64) -> Self {
        self.noise_seed = seed;
        self
    }

    /// `true` without sensors (nothing is sampled or written).
    pub fn is_empty(&self) -> bool {
        self.sensors.is_empty()
    }

    /// The channels [`TriggerSource::Any`] arms on.
    pub fn trigger_mask(&self) -> Vec<bool> {
        match self.analyser.source {
            TriggerSource::Channel(c) => (0..self.sensors.len()).map(|k| k == c).collect(),
            TriggerSource::Any => {
                let acc: Vec<bool> = self
                    .sensors
                    .iter()
                    .map(|s| matches!(s.spec.kind, SensorKind::Accelerometer { .. }))
                    .collect();
                if acc.iter().any(|a| *a) {
                    acc
                } else {
                    vec![true; self.sensors.len()]
                }
            }
        }
    }
}
