//! Linear resampling of irregularly stepped simulation output onto an instrument clock.

/// Turns samples `(t, values)` at the simulation's steps into samples at `k / rate`.
#[derive(Clone, Debug)]
pub struct Resampler {
    rate: f64,
    next_index: u64,
    last: Option<(f64, Vec<f64>)>,
}

impl Resampler {
    /// A resampler at `rate` (Hz) whose clock starts at `t0` (s).
    pub fn new(rate: f64, t0: f64) -> Self {
        Self {
            rate,
            next_index: (t0 * rate).ceil().max(0.0) as u64,
            last: None,
        }
    }

    /// Feed one simulation sample; `emit` receives every instrument sample that falls in
    /// `(t_previous, t]`, linearly interpolated.
    pub fn push(&mut self, t: f64, values: &[f64], mut emit: impl FnMut(f64, &[f64])) {
        if let Some((t0, v0)) = &self.last {
            let mut buf = vec![0.0; values.len()];
            loop {
                let ts = self.next_index as f64 / self.rate;
                if ts > t {
                    break;
                }
                if ts >= *t0 {
                    let s = if t > *t0 { (ts - t0) / (t - t0) } else { 1.0 };
                    for ((b, a), c) in buf.iter_mut().zip(v0).zip(values) {
                        *b = a + (c - a) * s;
                    }
                    emit(ts, &buf);
                }
                self.next_index += 1;
            }
        } else {
            // First sample: emit it if it sits on the clock.
            let ts = self.next_index as f64 / self.rate;
            if (ts - t).abs() <= 1e-12 * t.abs().max(1.0) {
                emit(ts, values);
                self.next_index += 1;
            }
        }
        self.last = Some((t, values.to_vec()));
    }

    /// The instrument clock rate (Hz).
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Time of the next instrument sample to be emitted (s).
    pub fn next_time(&self) -> f64 {
        self.next_index as f64 / self.rate
    }

    /// Time of the last simulation sample fed (s), `None` after a skip.
    pub fn last_time(&self) -> Option<f64> {
        self.last.as_ref().map(|(t, _)| *t)
    }

    /// Move the clock to `t` without emitting (e.g. across a quasi-static interval).
    pub fn skip_to(&mut self, t: f64) {
        self.next_index = (t * self.rate).ceil().max(0.0) as u64;
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_a_line_exactly_on_the_clock() {
        let mut r = Resampler::new(10.0, 0.0);
        let mut got = Vec::new();
        let mut t = 0.0;
        while t < 1.0 {
            r.push(t, &[2.0 * t], |ts, v| got.push((ts, v[0])));
            t += 0.037;
        }
        assert!(got.len() >= 9);
        for (k, (ts, v)) in got.iter().enumerate() {
            assert!((ts - k as f64 / 10.0).abs() < 1e-12);
            assert!((v - 2.0 * ts).abs() < 1e-12);
        }
    }

    #[test]
    fn skip_restarts_the_clock_without_bridging_the_gap() {
        let mut r = Resampler::new(10.0, 0.0);
        let mut got = Vec::new();
        for t in [0.0, 0.15, 0.31] {
            r.push(t, &[t], |ts, v| got.push((ts, v[0])));
        }
        assert_eq!(got.len(), 4);
        r.skip_to(2.0);
        assert!(r.last_time().is_none());
        assert!((r.next_time() - 2.0).abs() < 1e-12);
        r.push(2.0, &[20.0], |ts, v| got.push((ts, v[0])));
        r.push(2.25, &[22.5], |ts, v| got.push((ts, v[0])));
        // Nothing between 0.3 and 2.0; 2.0, 2.1, 2.2 from the new segment only.
        let late: Vec<_> = got.iter().filter(|(t, _)| *t > 0.35).collect();
        assert_eq!(late.len(), 3);
        for (t, v) in late {
            assert!((v - 10.0 * t).abs() < 1e-9, "{t} {v}");
        }
    }
}
