//! Uniform resampling of a run's history columns (the multi-rate driver's rows are
//! dense in its dynamic windows and sparse between them).

use crate::rundir::{interpolate, is_uniform, median_spacing};

/// Most samples [`uniform_resample`] produces.
pub const MAX_RESAMPLED: usize = 1 << 20;

/// The samples `(t, x)` on a uniform grid: as they are when already evenly spaced, else
/// linearly interpolated from `t[0]` at the median spacing of the rows (the dense rate
/// of a multi-rate history), at most [`MAX_RESAMPLED`] points. Returns the sample rate
/// (Hz) and the samples; `None` with fewer than two rows. Non-finite values count as 0.
pub fn uniform_resample(t: &[f64], x: &[f64]) -> Option<(f64, Vec<f64>)> {
    let n = t.len().min(x.len());
    let h = median_spacing(&t[..n])?;
    let clean: Vec<f64> = x[..n]
        .iter()
        .map(|v| if v.is_finite() { *v } else { 0.0 })
        .collect();
    if is_uniform(&t[..n]) {
        return Some((1.0 / h, clean));
    }
    let span = t[n - 1] - t[0];
    let m = ((span / h).floor() as usize + 1).min(MAX_RESAMPLED);
    let h = if m > 1 && (span / h).floor() as usize + 1 > MAX_RESAMPLED {
        span / (m - 1) as f64
    } else {
        h
    };
    let out = (0..m)
        .map(|k| interpolate(&t[..n], &clean, t[0] + k as f64 * h))
        .collect();
    Some((1.0 / h, out))
}
