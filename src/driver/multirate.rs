//! Multi-rate driving: quasi-static between slips, dynamic windows around them.
//!
//! While every joint is stuck the scene is not stepped: the structure follows the
//! quasi-static equilibrium of its own springs with the current slips (the anchors keep
//! their offsets exactly), and the next breakaway is located by scanning each joint's
//! interface force against `Fs` and bisecting the crossing. A dynamic window starts a few
//! steps before it: the rapier scene is placed in the quasi-static state and stepped at
//! its `dt` through the slip (and any slips it triggers) and the ring-down, until every
//! joint is stuck and the kinetic energy has decayed below a fraction of its peak (or the
//! window reaches its maximum length); then quasi-static stepping resumes with the new
//! slips.

use std::path::Path;

use crate::scenario::TemperatureField;
use crate::scene::LoweredScene;
use crate::structure::Structure;

use super::fixed::{FixedRunOptions, Progress, Runner};
use super::output::RunSummary;
use super::quasi_static::QuasiStatic;
use super::DriverError;

/// Options of the multi-rate driver (beyond [`FixedRunOptions`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MultirateOptions {
    /// Quasi-static scan step (s): the interface forces are evaluated at least this often
    /// (and at every breakpoint of the temperature histories).
    pub scan_dt: f64,
    /// Dynamic steps before the predicted breakaway at which a window starts.
    pub lead_steps: u64,
    /// A window ends when, after its last slip, the kinetic energy is below this fraction
    /// of the window's peak kinetic energy.
    pub settle_fraction: f64,
    /// Longest window (s).
    pub max_window: f64,
    /// Write a quasi-static history row every this many scan steps.
    pub static_sample_every: u64,
}

impl Default for MultirateOptions {
    fn default() -> Self {
        Self {
            scan_dt: 0.5,
            lead_steps: 20,
            settle_fraction: 1e-6,
            max_window: 0.05,
            static_sample_every: 1,
        }
    }
}

struct Search {
    qs: QuasiStatic,
    limits: Vec<f64>,
    forces: Vec<f64>,
    /// Per joint: rapier's settled holding force minus the quasi-static one, measured at
    /// the end of the last window (the two models agree to ~1e-4 of Fs; without this a
    /// crossing predicted a hair early would open windows in which nothing slips).
    bias: Vec<f64>,
}

impl Search {
    /// Largest `|F| / Fs` over the joints at time `t` (with the cables' slack/taut set
    /// settled for that time).
    fn utilisation(
        &mut self,
        r: &mut Runner<'_>,
        t: f64,
        slips: &[f64],
    ) -> Result<f64, DriverError> {
        r.temperatures_at(t);
        self.qs.settle_cables(&r.channels, slips)?;
        let u = self.qs.solve(&r.channels, slips);
        self.qs.joint_forces(&u, slips, &mut self.forces);
        Ok(self
            .forces
            .iter()
            .zip(&self.bias)
            .zip(&self.limits)
            .map(|((f, b), fs)| (f + b).abs() / fs)
            .fold(0.0, f64::max))
    }
}

/// Run `structure`'s scene through `field` with the multi-rate driver; the results are
/// written as by [`super::run_fixed`] (`summary.json` says `multirate`).
pub fn run_multirate(
    structure: &Structure,
    scene: &LoweredScene,
    field: &TemperatureField,
    opts: &FixedRunOptions,
    mr: &MultirateOptions,
    out: &Path,
    progress: Progress<'_>,
) -> Result<RunSummary, DriverError> {
    if !(mr.scan_dt.is_finite() && mr.scan_dt > 0.0) {
        return Err(DriverError::OutOfRange {
            option: "scan_dt",
            value: mr.scan_dt,
            range: "(0, inf) s".into(),
        });
    }
    if !(mr.max_window.is_finite() && mr.max_window > 0.0) {
        return Err(DriverError::OutOfRange {
            option: "max_window",
            value: mr.max_window,
            range: "(0, inf) s".into(),
        });
    }
    let mut r = Runner::new(structure, scene, field, opts, out)?;
    let qs = QuasiStatic::new(&scene.model)?;
    let dt = scene.model.solver().dt;
    let t_end = opts.t_end;
    let mut search = Search {
        qs,
        limits: scene
            .model
            .joints()
            .iter()
            .map(|j| j.law.static_limit())
            .collect(),
        forces: Vec::new(),
        bias: vec![0.0; scene.model.joints().len()],
    };
    let mut breaks: Vec<f64> = field.breakpoints().to_vec();
    breaks.retain(|t| *t > 0.0 && *t < t_end);
    let initial = r.slips();
    search.utilisation(&mut r, 0.0, &initial)?;
    r.place(&search.qs, 0.0)?;
    let mut t = 0.0;
    let mut divergence = None;
    let mut scan_count: u64 = 0;
    'outer: while t < t_end {
        // Quasi-static phase: scan to the next crossing of |F| = Fs.
        let slips = r.slips();
        let mut t0 = t;
        let mut crossing = None;
        if search.utilisation(&mut r, t0, &slips)? >= 1.0 {
            crossing = Some(t0);
        }
        while crossing.is_none() && t0 < t_end {
            let next_break = breaks.iter().copied().find(|b| *b > t0 + 1e-12);
            let t1 = (t0 + mr.scan_dt)
                .min(t_end)
                .min(next_break.unwrap_or(f64::INFINITY));
            let u1 = search.utilisation(&mut r, t1, &slips)?;
            scan_count += 1;
            if u1 >= 1.0 {
                // Bisect the crossing in (t0, t1].
                let (mut lo, mut hi) = (t0, t1);
                while hi - lo > 1e-9 * t_end.max(1.0) && hi - lo > 0.25 * dt.min(hi - lo) {
                    let mid = 0.5 * (lo + hi);
                    if search.utilisation(&mut r, mid, &slips)? >= 1.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                    if hi - lo < 1e-3 * dt {
                        break;
                    }
                }
                crossing = Some(hi);
            } else {
                if scan_count % mr.static_sample_every == 0 {
                    let forces = search.forces.clone();
                    r.write_static_row(t1, &forces)?;
                }
                progress(t1, t_end, r.world.events().len());
                t0 = t1;
            }
        }
        let Some(tb) = crossing else {
            // No more slips: end in the quasi-static state at t_end.
            search.utilisation(&mut r, t_end, &slips)?;
            r.place(&search.qs, t_end)?;
            break;
        };
        // Dynamic window.
        let start = (tb - mr.lead_steps as f64 * dt).max(t);
        search.utilisation(&mut r, start, &slips)?;
        r.place(&search.qs, start)?;
        let events_before = r.world.events().len();
        let mut peak_ke: f64 = 0.0;
        // Mean holding force of each joint (and mean time) over the stuck steps after the
        // window's last slip: the calibration below averages out the ringing.
        let nj = search.bias.len();
        let mut mean_force = vec![0.0; nj];
        let (mut mean_t, mut samples) = (0.0, 0usize);
        let mut k: u64 = 0;
        loop {
            let tk = start + (k + 1) as f64 * dt;
            if tk > t_end + 0.5 * dt {
                break 'outer;
            }
            let write = (k + 1) % opts.sample_every == 0;
            if let Some(msg) = r.step(tk, write)? {
                divergence = Some((tk, msg));
                break 'outer;
            }
            k += 1;
            let ke = r.world.energy().kinetic;
            peak_ke = peak_ke.max(ke);
            let all_stuck = r
                .world
                .joints()
                .iter()
                .all(|(_, j)| !j.state().is_slipping());
            let slipped = r.world.events().len() > events_before;
            let settled = ke <= mr.settle_fraction * peak_ke || peak_ke == 0.0;
            if slipped && all_stuck {
                if r.world
                    .joints()
                    .iter()
                    .any(|(_, j)| j.pending_event().is_some())
                {
                    mean_force.iter_mut().for_each(|f| *f = 0.0);
                    (mean_t, samples) = (0.0, 0);
                } else {
                    for (m, (_, j)) in mean_force.iter_mut().zip(r.world.joints().iter()) {
                        *m += j.force();
                    }
                    mean_t += tk;
                    samples += 1;
                }
            }
            if (slipped && all_stuck && settled) || tk - start >= mr.max_window {
                t = tk;
                break;
            }
        }
        // Calibrate the quasi-static forces against the scene's mean holding forces.
        if samples > 0
            && r.world
                .joints()
                .iter()
                .all(|(_, j)| !j.state().is_slipping())
        {
            let tm = mean_t / samples as f64;
            let slips = r.slips();
            let _ = search.utilisation(&mut r, tm, &slips)?;
            for (b, (m, f)) in search
                .bias
                .iter_mut()
                .zip(mean_force.iter().zip(&search.forces))
            {
                *b = m / samples as f64 - f;
            }
        }
        progress(t, t_end, r.world.events().len());
        // A window that ended without the predicted slip (the scene holds where the
        // quasi-static model says |F| >= Fs) simply starts the next window at `t`.
    }
    let summary = r.finish(out, "multirate", divergence);
    if let Ok(s) = &summary {
        progress(s.simulated_seconds, t_end, s.events);
    }
    summary
}
