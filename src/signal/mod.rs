//! Signal processing for sensor records: Butterworth filters (low-, high- and band-pass,
//! as second-order sections), amplitude spectra with dominant-frequency picking, and
//! spectrograms (short-time FFT), as structural dynamicists apply them to creak records.

mod butterworth;
mod spectrogram;
mod spectrum;

pub use butterworth::{Butterworth, FilterKind, Sos};
pub use spectrogram::Spectrogram;
pub use spectrum::{dominant_frequencies, AmplitudeSpectrum, Peak};

/// Errors of the signal-processing functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SignalError {
    /// A parameter outside its range.
    #[error("signal parameter `{parameter}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The parameter.
        parameter: &'static str,
        /// The rejected value.
        value: f64,
        /// Allowed range in words.
        range: String,
    },
}
