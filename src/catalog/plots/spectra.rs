//! Frequency content: `event_<n>_spectrum.png` (amplitude spectra of an event's window
//! with the structure's natural frequencies) and `spectrogram_<node>.png`.

use crate::catalog::build::{rss_spectrum, sensor_window, window_rows};
use crate::catalog::uniform_resample;
use crate::plot::{format_sig, Heatmap, XyPlot};
use crate::rundir::SensorColumns;
use crate::signal::{AmplitudeSpectrum, Spectrogram};

use super::{component_label, dominant_component, sanitize, CatalogError, Figures};

/// Frequencies with 4 significant digits, repeats (within 0.5 %) counted: `2.000 (x6),
/// 235.6, 420.5`.
pub(crate) fn frequency_list(f: &[f64]) -> String {
    let mut out: Vec<(f64, usize)> = Vec::new();
    for &x in f {
        match out.last_mut() {
            Some((y, n)) if (x - *y).abs() <= 5e-3 * y.abs() => *n += 1,
            _ => out.push((x, 1)),
        }
    }
    out.iter()
        .map(|(x, n)| match n {
            1 => format_sig(*x, 4),
            n => format!("{} (x{n})", format_sig(*x, 4)),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

impl Figures<'_> {
    /// `event_<k+1>_spectrum.png`: the acceleration sensors' amplitude spectra over the
    /// event's rows, up to the larger of 1.5 times the highest natural frequency kept and
    /// 4 times the strongest peak (at most the Nyquist frequency), the natural
    /// frequencies as vertical lines.
    pub(super) fn spectrum(
        &mut self,
        k: usize,
        rows: std::ops::Range<usize>,
        accel: &[&SensorColumns],
    ) -> Result<(), CatalogError> {
        let e = &self.catalog.events[k];
        let t_event = e.event.t;
        let naturals = &self.catalog.natural_frequencies.frequencies_hz;
        let spectra: Vec<(String, AmplitudeSpectrum)> = accel
            .iter()
            .filter_map(|s| {
                let comps = sensor_window(self.h, s, rows.clone(), t_event);
                let (_, _, sp) = rss_spectrum(&self.h.time()[rows.clone()], &comps)?;
                Some((s.node.clone(), sp))
            })
            .collect();
        let Some(strongest) = spectra
            .iter()
            .filter_map(|(_, sp)| {
                sp.frequency
                    .iter()
                    .zip(&sp.amplitude)
                    .skip(1)
                    .max_by(|a, b| a.1.total_cmp(b.1))
                    .map(|(f, _)| *f)
            })
            .reduce(f64::max)
        else {
            return Ok(());
        };
        let nyquist = spectra
            .iter()
            .filter_map(|(_, sp)| sp.frequency.last().copied())
            .fold(0.0f64, f64::max);
        let highest = naturals.iter().copied().fold(0.0f64, f64::max);
        let top = (1.5 * highest).max(4.0 * strongest).min(nyquist);
        let mut plot = XyPlot::new(format!(
            "event {} at {}: amplitude spectra; grey lines: natural frequencies {} Hz",
            k + 1,
            e.event.joint,
            frequency_list(naturals)
        ))
        .labels("frequency (Hz)", "amplitude (m/s²)")
        .markers(naturals.iter().copied().filter(|f| *f <= top).collect());
        for (name, sp) in &spectra {
            let n = sp.frequency.partition_point(|f| *f <= top);
            plot = plot.series(name.as_str(), &sp.frequency[..n], &sp.amplitude[..n]);
        }
        let p = self.out.join(format!("event_{}_spectrum.png", k + 1));
        plot.save_png(&p)?;
        self.wrote(p);
        Ok(())
    }

    /// `spectrogram_<node>.png` of the first four acceleration sensors: of the whole
    /// history when its rows are evenly spaced; of the largest event's window, resampled
    /// at its row spacing, when they are not (multi-rate runs).
    pub(super) fn spectrograms(&mut self, accel: &[&SensorColumns]) -> Result<(), CatalogError> {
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
        // Time from the run's first row, or from the event's breakaway (ms).
        let (origin, scale, x_label) = match event {
            Some(k) => (
                self.catalog.events[k].event.t,
                1e3,
                format!("time from the breakaway of event {} (ms)", k + 1),
            ),
            None => (
                time.first().copied().unwrap_or(0.0),
                1.0,
                "time from the run's start (s)".to_string(),
            ),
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
            let t: Vec<f64> = sg
                .times
                .iter()
                .map(|x| (x + t_rows[0] - origin) * scale)
                .collect();
            let p = self
                .out
                .join(format!("spectrogram_{}.png", sanitize(&s.node)));
            let what = component_label(s, a);
            let scope = match event {
                Some(k) => format!(", event {} window resampled", k + 1),
                None => String::new(),
            };
            Heatmap::new(format!(
                "{}: spectrogram of {what} ({window}-point Hann frames, {fs:.0} Hz sampling{scope})",
                self.name()
            ))
            .labels(x_label.as_str(), "frequency (Hz)", "amplitude (dB re max)")
            .data(&t, &sg.frequency, db)
            .z_range(-80.0, 0.0)
            .save_png(&p)?;
            self.wrote(p);
        }
        Ok(())
    }
}
