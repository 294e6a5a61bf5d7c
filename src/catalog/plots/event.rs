//! One event's figures: `event_<n>_response.png` (every sensor around the event) and
//! `event_<n>_bandpass.png` (the acceleration sensors raw and band-passed).

use crate::catalog::build::window_rows;
use crate::catalog::uniform_resample;
use crate::plot::{Panel, TimeSeriesFigure};
use crate::rundir::SensorColumns;
use crate::signal::FilterKind;

use super::{
    band_filter, component_label, dominant_component, CatalogError, Figures, AXES, BAND, BAND_ORDER,
};

/// Whether the band-passed samples `y` agree with the raw ones `x` (pre-event mean
/// removed from both) within 1 % of the raw peak: then one curve is drawn, not two that
/// cover each other.
fn agree(x: &[f64], y: &[f64]) -> bool {
    let n = x.len().min(y.len());
    if n == 0 {
        return true;
    }
    let mean = x[..n].iter().sum::<f64>() / n as f64;
    let peak = x[..n].iter().fold(0.0f64, |m, v| m.max((v - mean).abs()));
    let diff = x[..n]
        .iter()
        .zip(&y[..n])
        .fold(0.0f64, |m, (a, b)| m.max((a - mean - b).abs()));
    diff <= 0.01 * peak
}

impl Figures<'_> {
    /// `event_<k+1>_response.png` and `event_<k+1>_bandpass.png` of event `k`.
    pub(super) fn event(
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
        let start = (e.event.t - span / 5.0).min(e.window[0]);
        let mut rows = window_rows(time, start.max(previous), e.window[1]);
        if rows.len() < 2 {
            // A burst of slips a step or two apart (a chattering seat): the previous event
            // leaves no rows of this one's own, so its panel shows the shared response.
            rows = window_rows(time, start, e.window[1]);
        }
        if rows.len() < 2 {
            return Ok(());
        }
        let t_ms: Vec<f64> = time[rows.clone()]
            .iter()
            .map(|t| (t - e.event.t) * 1e3)
            .collect();
        let title = format!(
            "{}: event {} at {} (t = {:.6} s, {:.4} J released)",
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
        self.wrote(p);
        self.bandpass(k, rows.clone(), &t_ms, accel)?;
        self.spectrum(k, rows, accel)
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
            let raw = &h.columns[c][rows.clone()];
            let label = format!("{} (m/s²)", component_label(s, a));
            fig = fig.panel(if agree(&x, &y) {
                Panel::new(label).series("raw = band-passed (within 1 % of the peak)", &tg, &y)
            } else {
                Panel::new(label)
                    .series("raw", t_ms, raw)
                    .series("band-passed", &tg, &y)
            });
            panels += 1;
        }
        if panels > 0 {
            let p = self.out.join(format!("event_{}_bandpass.png", k + 1));
            fig.save_png(&p)?;
            self.wrote(p);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn raw_and_band_passed_agree_only_within_one_percent() {
        let x: Vec<f64> = (0..100).map(|k| (k as f64 * 0.3).sin() + 2.0).collect();
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let same: Vec<f64> = x.iter().map(|v| v - mean).collect();
        assert!(super::agree(&x, &same));
        let off: Vec<f64> = same.iter().map(|v| v * 0.95).collect();
        assert!(!super::agree(&x, &off));
    }
}
