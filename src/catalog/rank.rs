//! Which events a run's figures and report show: the top N by released energy, and the
//! heating/cooling trend of the mean temperature at an event.

use crate::rundir::EventRecord;

/// The default number of events plotted (`creak plot --top`, `creak report --top`).
pub const DEFAULT_TOP: usize = 5;

/// The `n` events that released the most energy, as indices into `events`, largest
/// first (ties: the earlier event first).
pub fn top_events(events: &[EventRecord], n: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..events.len()).collect();
    order.sort_by(|&a, &b| {
        events[b]
            .energy_released
            .total_cmp(&events[a].energy_released)
            .then(a.cmp(&b))
    });
    order.truncate(n);
    order
}

/// Whether the mean temperature `mean_t` (rows at `time`) was rising (`Some(1.0)`) or
/// falling (`Some(-1.0)`) at `t`: the slope over the history interval holding `t` (the
/// first interval before the first row); `None` where it is flat or not finite, and at or
/// after the last row.
pub(crate) fn trend_at(time: &[f64], mean_t: &[f64], t: f64) -> Option<f64> {
    let b = time
        .partition_point(|&x| x <= t)
        .clamp(1, time.len().max(1));
    match (mean_t.get(b - 1), mean_t.get(b)) {
        (Some(x), Some(y)) if x.is_finite() && y.is_finite() && y != x => Some((y - x).signum()),
        _ => None,
    }
}

/// The word for a trend: `heating`, `cooling` (`None` for none).
pub(crate) fn trend_word(sign: Option<f64>) -> Option<String> {
    sign.map(|s| if s > 0.0 { "heating" } else { "cooling" }.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(energy: f64) -> EventRecord {
        EventRecord {
            joint: "j".into(),
            t: 0.0,
            stick_time: None,
            duration: None,
            step: 0.0,
            direction: 1.0,
            force_before: 0.0,
            force_after: 0.0,
            energy_released: energy,
            friction_work: 0.0,
            mean_temperature_k: 0.0,
            kind: None,
        }
    }

    #[test]
    fn top_events_rank_by_energy_then_time() {
        let e = [ev(1.0), ev(3.0), ev(2.0), ev(3.0)];
        assert_eq!(top_events(&e, 3), vec![1, 3, 2]);
        assert_eq!(top_events(&e, 10).len(), 4);
        assert!(top_events(&e, 0).is_empty());
    }

    #[test]
    fn trend_follows_the_slope() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let m = [1.0, 2.0, 2.0, 1.0];
        assert_eq!(trend_at(&t, &m, 0.5), Some(1.0));
        assert_eq!(trend_at(&t, &m, 1.5), None);
        assert_eq!(trend_at(&t, &m, 2.5), Some(-1.0));
        // After the last row: no interval holds the event.
        assert_eq!(trend_at(&t, &m, 9.0), None);
        assert_eq!(trend_word(Some(-1.0)).as_deref(), Some("cooling"));
    }
}
