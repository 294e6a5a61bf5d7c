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
use nalgebra::DVector;

use crate::scene::{LoweredScene, NodeId};
use crate::structure::Structure;

use crate::friction::{FrictionInput, FrictionLaw};

use super::compliant::CompliantJoints;
use super::fixed::{FixedRunOptions, Progress, Runner};
use super::quasi_static::{seat_breaks_away, QuasiStatic};
use super::ringing::{ModalBasis, Ringing};
use super::DriverError;
use crate::rundir::{Integrator, RunSummary};
use crate::scene::SeatKind;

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
    /// Longest window (s), unless the analyser is filling a record then: the window lasts
    /// until the record is complete (at most one record longer).
    pub max_window: f64,
    /// A window in which nothing has slipped this many dynamic steps after the predicted
    /// breakaway ends there.
    pub miss_steps: u64,
    /// Write a quasi-static history row every this many scan steps.
    pub static_sample_every: u64,
    /// With `Some(n)`, a window in which something slipped ends `n` dynamic steps after
    /// every joint has stuck again, unless the analyser is filling a record: the residual
    /// ringing is carried from there (`None`: the settle test and `max_window`).
    pub carry_after_steps: Option<u64>,
}

impl Default for MultirateOptions {
    fn default() -> Self {
        Self {
            scan_dt: 0.5,
            lead_steps: 20,
            settle_fraction: 1e-6,
            max_window: 0.05,
            miss_steps: 200,
            static_sample_every: 1,
            carry_after_steps: None,
        }
    }
}

struct Search {
    qs: QuasiStatic,
    limits: Vec<f64>,
    /// Each joint's law as the scene was built (rigid laws decide on the holding force).
    laws: Vec<Box<dyn FrictionLaw>>,
    /// The compliant laws carried through the quasi-static phase.
    compliant: CompliantJoints,
    /// The slips of the last evaluation (compliant joints at their equilibrium).
    held: Vec<f64>,
    /// Quasi-static holding forces plus bias at the last evaluation (N).
    quasi: Vec<f64>,
    /// `quasi` plus the carried ringing (N).
    forces: Vec<f64>,
    /// Per joint: rapier's holding force minus the quasi-static one, measured in the last
    /// window in which nothing slipped (the two models agree to ~1e-6 of Fs; where a
    /// joint's force approaches Fs tangentially that still decides whether it slips).
    bias: Vec<f64>,
    /// Residual vibration carried from the last window.
    ring: Option<Ringing>,
    bound: Vec<f64>,
    /// The ringing modes of each taut set met so far (the decomposition depends only on
    /// the structure and the taut set, not on the residual).
    bases: Vec<(Vec<bool>, ModalBasis)>,
    /// Each seat's law as the scene was built, its kind and whether its limits follow its
    /// normal load.
    seats: Vec<(Box<dyn FrictionLaw>, SeatKind, bool)>,
    /// Per seat moment component (the slip order after the axial joints'): the scene's
    /// mean moment less the quasi-static one, measured in the last window in which nothing
    /// slipped (N m).
    seat_bias: Vec<f64>,
}

impl Search {
    /// The ringing modes of the current taut set (computed at its first use; a large
    /// model's lowest modes, grown until they cover the residual `r`, `rv`).
    fn basis(
        &mut self,
        substep: f64,
        structure: &Structure,
        r: &DVector<f64>,
        rv: &DVector<f64>,
    ) -> &ModalBasis {
        let taut = self.qs.taut_set();
        let i = match self.bases.iter().position(|(t, _)| t.as_slice() == taut) {
            Some(i) => i,
            None => {
                let basis = if self.qs.is_sparse() {
                    ModalBasis::lowest(&self.qs, substep, structure, FIRST_LOWEST_MODES)
                } else {
                    ModalBasis::new(&self.qs, substep)
                };
                self.bases.push((taut.to_vec(), basis));
                self.bases.len() - 1
            }
        };
        while let Some(count) = self.bases[i].1.growable() {
            if self.bases[i].1.uncovered(r, rv, &self.limits) <= RING_TOLERANCE {
                break;
            }
            self.bases[i].1 = ModalBasis::lowest(&self.qs, substep, structure, 2 * count);
        }
        &self.bases[i].1
    }

    /// Whether a joint's law breaks away at time `t` (with the cables' slack/taut set
    /// settled for that time), the carried ringing included: a rigid law decides on its
    /// holding force (Coulomb's event function `Fs - |F|`), a compliant one at its
    /// equilibrium slip ([`CompliantJoints`]).
    fn crossed(&mut self, r: &mut Runner<'_>, t: f64, slips: &[f64]) -> Result<bool, DriverError> {
        r.temperatures_at(t);
        self.qs.settle_cables(&r.inputs, slips)?;
        let mut held = std::borrow::Cow::Borrowed(slips);
        if !self.compliant.is_empty() {
            let s = held.to_mut();
            self.compliant.equilibrium(&self.qs, &r.inputs, s, t)?;
        }
        if !self.compliant.is_empty() {
            self.held.clear();
            self.held.extend_from_slice(&held);
        }
        self.qs.holding_forces(&r.inputs, &held, &mut self.quasi);
        self.quasi
            .iter_mut()
            .zip(&self.bias)
            .for_each(|(f, b)| *f += b);
        self.forces.clone_from(&self.quasi);
        if let Some(ring) = &self.ring {
            ring.add_forces(t, &mut self.forces);
        }
        let rigid = self.forces.iter().zip(&self.laws).any(|(f, law)| {
            let hold = FrictionInput {
                hold_force: *f,
                ..FrictionInput::default()
            };
            !law.presliding().is_compliant() && law.event_function(&hold) <= 0.0
        });
        Ok(rigid || self.compliant.breaks_away() || self.seat_crossed(&r.inputs, &held))
    }

    /// Each seat's moment (bias included; a pin's about its axis, a ball's magnitude) at
    /// inputs `x` with slips `slips`.
    fn seat_moments(&self, x: &[f64], slips: &[f64]) -> Vec<f64> {
        if self.seats.is_empty() {
            return Vec::new();
        }
        let mut bias = self.seat_bias.iter();
        self.qs
            .seat_loads(x, slips)
            .into_iter()
            .zip(&self.seats)
            .map(|((mut m, _), (_, kind, _))| {
                m.iter_mut().zip(&mut bias).for_each(|(x, b)| *x += b);
                match kind {
                    SeatKind::Pin { .. } => m[0],
                    SeatKind::Ball => m.iter().map(|x| x * x).sum::<f64>().sqrt(),
                }
            })
            .collect()
    }

    /// Whether a seat breaks away at inputs `x` with slips `slips` (its law's event
    /// function at its moment and, where its limits follow the load, its normal load).
    fn seat_crossed(&self, x: &[f64], slips: &[f64]) -> bool {
        if self.seats.is_empty() {
            return false;
        }
        let mut loads = self.qs.seat_loads(x, slips);
        let mut bias = self.seat_bias.iter();
        for (m, _) in &mut loads {
            m.iter_mut().zip(&mut bias).for_each(|(x, b)| *x += b);
        }
        self.seats
            .iter()
            .zip(&loads)
            .any(|((law, kind, normal), (m, n))| {
                seat_breaks_away(law.as_ref(), *kind, m, normal.then_some(*n))
            })
    }

    /// The compliant joints' equilibrium slips at `t` (trials from the committed state,
    /// not committed): with those one step after a placement, the placed velocities carry
    /// their slip rate. `None` without compliant joints.
    fn slips_ahead(
        &mut self,
        r: &mut Runner<'_>,
        t: f64,
        slips: &[f64],
    ) -> Result<Option<Vec<f64>>, DriverError> {
        if self.compliant.is_empty() {
            return Ok(None);
        }
        // Past a breakaway the equilibrium is the slipped one: no rate to take from it.
        self.crossed(r, t, slips)?;
        Ok((!self.compliant.breaks_away()).then(|| self.held.clone()))
    }

    /// Commit the compliant laws at `t` (an accepted quasi-static step), unless they break
    /// away there; `push`: give the scene's joints their state (a window or the final
    /// placement follows).
    fn commit(
        &mut self,
        r: &mut Runner<'_>,
        t: f64,
        slips: &[f64],
        push: bool,
    ) -> Result<(), DriverError> {
        if self.compliant.is_empty() {
            return Ok(());
        }
        self.crossed(r, t, slips)?;
        if !self.compliant.breaks_away() {
            self.compliant.commit(t);
        }
        if push {
            self.compliant.push(&mut r.world);
        }
        Ok(())
    }

    /// Whether the ringing cannot lift any joint to `Fs` on `[t, t1]`, given the
    /// quasi-static forces `qa` at `t` and `qb` at `t1` (the quasi-static force is taken
    /// as monotonic over the interval, as the scan assumes anyway).
    fn ringing_clear(&mut self, t: f64, qa: &[f64], qb: &[f64]) -> bool {
        let Some(ring) = &self.ring else {
            return true;
        };
        ring.force_bound(t, &mut self.bound);
        qa.iter()
            .zip(qb)
            .zip(&self.bound)
            .zip(&self.limits)
            .all(|(((a, b), r), fs)| a.abs().max(b.abs()) + r < *fs)
    }

    /// The largest step from `t` over which no joint's force (last evaluated at `t`) can
    /// reach Fs: each joint's margin over a bound of its rate, the quasi-static rate
    /// taken from `qa`, `qb` a span `span` apart plus the ringing's rate bound.
    fn safe_step(&mut self, t: f64, qa: &[f64], qb: &[f64], span: f64) -> f64 {
        let Some(ring) = &self.ring else {
            return f64::INFINITY;
        };
        ring.rate_bound(t, &mut self.bound);
        self.forces
            .iter()
            .zip(qa.iter().zip(qb))
            .zip(self.bound.iter().zip(&self.limits))
            .map(|((f, (a, b)), (r, fs))| {
                let margin = (fs - f.abs()).max(0.0);
                margin / ((b - a).abs() / span + r).max(1e-300)
            })
            .fold(f64::INFINITY, f64::min)
    }
}

/// The scene's state minus the quasi-static state at `t` (displacement and velocity per
/// DOF), with the world's slips.
fn residual(r: &mut Runner<'_>, qs: &QuasiStatic, t: f64) -> (DVector<f64>, DVector<f64>) {
    let (now, vq, _) = r.quasi_static_state(qs, t);
    let n = r.world.model().nodes().len();
    let (mut u, mut v) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 0..n {
        u.push(r.world.node_displacement(NodeId(i)).unwrap_or([0.0; 3]));
        v.push(r.world.node_velocity(NodeId(i)).unwrap_or([0.0; 3]));
    }
    (qs.dof_vector(&u) - now, qs.dof_vector(&v) - vq)
}

/// Holding-force tolerance of the carried ringing, relative to `Fs`: modes below it are
/// dropped (a force error `e Fs` moves a breakaway by `e Fs / (dF/dt)`, or decides whether
/// a ringing peak that grazes Fs slips at all: on `mode_heating_fast` the fifth peak stays
/// 1e-5 Fs below Fs in the fixed run, and with 1e-5 the dropped modes let it slip 3.6 ms
/// early).
const RING_TOLERANCE: f64 = 1e-6;

/// Lowest modes a large model's ringing basis starts with (it doubles while the modes
/// left out could carry more than `RING_TOLERANCE Fs`).
const FIRST_LOWEST_MODES: usize = 24;

/// Samples per period of the shortest carried mode where the scan for a breakaway the
/// ringing may cause is closer to Fs than its safe step resolves: a sampled peak misses
/// the true one by at most `1 - cos(pi / N)` (7.5e-5) of the ringing amplitude, so a
/// grazing crossing is not stepped over.
const RING_SAMPLES_PER_PERIOD: f64 = 256.0;

/// How a dynamic window ended.
enum Window {
    /// Every joint stuck again at `t`; `events_before` events had completed when the
    /// window started, `samples` are the joints' holding forces (with their times) while
    /// nothing slipped.
    Ended {
        t: f64,
        events_before: usize,
        samples: Vec<(f64, Vec<f64>)>,
    },
    /// The run's end was reached inside the window.
    PastEnd,
    /// The scene diverged at `t`.
    Diverged(f64, String),
}

/// The multi-rate driver's state between phases: the breakaway search and the settings.
struct Multirate<'o> {
    search: Search,
    structure: &'o Structure,
    mr: &'o MultirateOptions,
    sample_every: u64,
    dt: f64,
    substep: f64,
    t_end: f64,
    /// Breakpoints of the temperature histories inside the run.
    breaks: Vec<f64>,
    /// Quasi-static scan steps taken.
    scan_count: u64,
}

impl Multirate<'_> {
    /// Quasi-static phase from `t` with the joints at `slips`: scan to the next crossing
    /// of `|F| = Fs` (`None`: none before the end), writing the quasi-static rows.
    fn scan(
        &mut self,
        r: &mut Runner<'_>,
        t: f64,
        slips: &[f64],
        progress: &mut Progress<'_>,
    ) -> Result<Option<f64>, DriverError> {
        let mut t0 = t;
        if self.search.crossed(r, t0, slips)? {
            return Ok(Some(t0));
        }
        let mut q0 = self.search.quasi.clone();
        while t0 < self.t_end {
            if r.halt() {
                return Ok(None);
            }
            let next_break = self.breaks.iter().copied().find(|b| *b > t0 + 1e-12);
            let t1 = (t0 + self.mr.scan_dt)
                .min(self.t_end)
                .min(next_break.unwrap_or(f64::INFINITY));
            let u1 = self.search.crossed(r, t1, slips)?;
            self.scan_count += 1;
            let q1 = self.search.quasi.clone();
            // Without ringing the quasi-static force is taken as monotonic between scan
            // points; with it the interval is searched from its start (the ringing may
            // reach Fs before t1 even when the force at t1 is beyond it).
            let bracket = match (u1 && self.search.ring.is_none()).then_some((t0, t1)) {
                Some(b) => Some(b),
                None => self.ringing_bracket(r, (t0, &q0), (t1, &q1), slips)?,
            };
            if let Some((lo, hi)) = bracket {
                return Ok(Some(self.bisect(r, lo, hi, slips)?));
            }
            self.search.commit(r, t1, slips, true)?;
            if self.scan_count % self.mr.static_sample_every == 0 {
                self.search.crossed(r, t1, slips)?;
                let mut forces = self.search.forces.clone();
                forces.extend(self.search.seat_moments(&r.inputs, slips));
                r.write_static_row(t1, &forces)?;
            }
            if let Some(ring) = &mut self.search.ring {
                ring.prune(t1);
                if ring.is_empty() {
                    self.search.ring = None;
                }
            }
            progress(t1, self.t_end, r.world.event_count());
            t0 = t1;
            q0 = q1;
        }
        Ok(None)
    }

    /// The carried ringing may reach Fs inside the scan interval `(t0, t1)` (quasi-static
    /// forces `q0`, `q1`): where its bound does not rule that out, step by the largest step
    /// on which the forces cannot reach Fs (margin over a bound of their rate), but never
    /// finer than a fraction of the shortest carried period. Returns the first interval
    /// in which a joint reaches Fs.
    fn ringing_bracket(
        &mut self,
        r: &mut Runner<'_>,
        (t0, q0): (f64, &[f64]),
        (t1, q1): (f64, &[f64]),
        slips: &[f64],
    ) -> Result<Option<(f64, f64)>, DriverError> {
        let search = &mut self.search;
        let (mut a, mut qa) = (t0, q0.to_vec());
        let span = (t1 - t0).max(1e-300);
        let mut fresh = false;
        while !search.ringing_clear(a, &qa, q1) {
            if !fresh {
                search.crossed(r, a, slips)?;
            }
            let period = search
                .ring
                .as_ref()
                .map_or(f64::INFINITY, |g| g.shortest_period());
            let floor = (period / RING_SAMPLES_PER_PERIOD).max(0.25 * self.dt);
            let step = search.safe_step(a, &qa, q1, span).max(floor);
            let b = (a + step).min(t1);
            if search.crossed(r, b, slips)? {
                return Ok(Some((a, b)));
            }
            if b >= t1 {
                break;
            }
            (a, qa, fresh) = (b, search.quasi.clone(), true);
        }
        Ok(None)
    }

    /// Bisect the crossing in `(lo, hi]`.
    fn bisect(
        &mut self,
        r: &mut Runner<'_>,
        mut lo: f64,
        mut hi: f64,
        slips: &[f64],
    ) -> Result<f64, DriverError> {
        let dt = self.dt;
        while hi - lo > 1e-9 * self.t_end.max(1.0) && hi - lo > 0.25 * dt.min(hi - lo) {
            let mid = 0.5 * (lo + hi);
            if self.search.crossed(r, mid, slips)? {
                hi = mid;
            } else {
                lo = mid;
            }
            if hi - lo < 1e-3 * dt {
                break;
            }
        }
        Ok(hi)
    }

    /// The dynamic window around the breakaway predicted at `tb` (the phase started at
    /// `t` with the joints at `slips`).
    fn window(
        &mut self,
        r: &mut Runner<'_>,
        t: f64,
        tb: f64,
        slips: &[f64],
    ) -> Result<Window, DriverError> {
        let (dt, mr) = (self.dt, self.mr);
        // Not before the compliant laws' committed state (a scan point may lie past
        // `tb - lead`): their state cannot be taken back.
        let start = (tb - mr.lead_steps as f64 * dt)
            .max(t)
            .max(self.search.compliant.committed_at());
        self.search.commit(r, start, slips, true)?;
        r.slips_ahead = self.search.slips_ahead(r, start + dt, slips)?;
        self.search.crossed(r, start, slips)?;
        r.place_with(&self.search.qs, start, self.search.ring.as_ref())?;
        r.slips_ahead = None;
        let events_before = r.world.event_count();
        let mut peak_ke: f64 = 0.0;
        // Holding forces of the joints (with their times) while nothing has slipped: the
        // calibration averages them if the window ends without a slip.
        let mut samples: Vec<(f64, Vec<f64>)> = Vec::new();
        let mut k: u64 = 0;
        // Dynamic steps since every joint last stuck again after a slip.
        let mut stuck_steps: u64 = 0;
        loop {
            let tk = start + (k + 1) as f64 * dt;
            if tk > self.t_end + 0.5 * dt {
                return Ok(Window::PastEnd);
            }
            let write = (k + 1) % self.sample_every == 0;
            if let Some(msg) = r.step(tk, write)? {
                return Ok(Window::Diverged(tk, msg));
            }
            k += 1;
            let ke = r.world.energy().kinetic;
            peak_ke = peak_ke.max(ke);
            let joints = r.world.joints();
            let seats = r.world.creak().seats();
            let all_stuck = joints.iter().all(|(_, j)| !j.state().is_slipping())
                && seats.iter().all(|(_, s)| !s.state().is_slipping());
            let slipped = r.world.event_count() > events_before;
            stuck_steps = if slipped && all_stuck {
                stuck_steps + 1
            } else {
                0
            };
            let settled = ke <= mr.settle_fraction * peak_ke
                || peak_ke == 0.0
                || mr.carry_after_steps.is_some_and(|n| stuck_steps >= n);
            let pending = joints.iter().any(|(_, j)| j.pending_event().is_some())
                || seats.iter().any(|(_, s)| s.pending_event().is_some());
            if !slipped && all_stuck && !pending {
                let mut f: Vec<f64> = joints.iter().map(|(_, j)| j.force()).collect();
                for (_, seat) in seats.iter() {
                    let n = match seat.kind() {
                        SeatKind::Pin { .. } => 1,
                        SeatKind::Ball => 3,
                    };
                    f.extend_from_slice(&seat.moment()[..n]);
                }
                samples.push((tk, f));
            }
            // A window only ends with every joint stuck: the quasi-static phase and the
            // carried ringing assume it. One in which nothing slipped by `miss_steps` past
            // the predicted breakaway ends there (the prediction was a hair early; the
            // calibration corrects it and the scan resumes).
            let missed = !slipped && tk >= tb + mr.miss_steps as f64 * dt;
            // A record in progress is finished in rapier (its ring-down is measured, not
            // padded with the quasi-static continuation), up to one record past
            // `max_window`.
            let (capturing, record) = r.capturing();
            let long =
                tk - start >= mr.max_window && !(capturing && tk - start < mr.max_window + record);
            if all_stuck && ((slipped && settled && !capturing) || missed || long) {
                return Ok(Window::Ended {
                    t: tk,
                    events_before,
                    samples,
                });
            }
        }
    }

    /// After a window that ended at `t`: carry the residual vibration into the
    /// quasi-static phase, and calibrate the quasi-static forces when nothing slipped.
    fn carry(
        &mut self,
        r: &mut Runner<'_>,
        t: f64,
        events_before: usize,
        samples: &[(f64, Vec<f64>)],
    ) -> Result<(), DriverError> {
        let slips = r.slips();
        let search = &mut self.search;
        search.compliant = CompliantJoints::from_world(&r.world, t);
        search.crossed(r, t, &slips)?;
        search.ring = None;
        // No carried ringing for a scene whose bodies rotate (yet): its windows run to the
        // settle test or their maximum length, and the next phase starts from the
        // quasi-static state.
        if !search.qs.rotates() {
            let (resid, resid_v) = residual(r, &search.qs, t);
            let limits = search.limits.clone();
            let basis = search.basis(self.substep, self.structure, &resid, &resid_v);
            let ring = Ringing::from_basis(basis, &resid, &resid_v, t, &limits, RING_TOLERANCE);
            search.ring = (!ring.is_empty()).then_some(ring);
        }
        // A window in which nothing slipped although the quasi-static model predicted a
        // breakaway (a joint approaching Fs tangentially, where a mismatch of 1e-6 Fs
        // decides): calibrate the quasi-static forces against the scene's mean holding
        // forces less the carried ringing, so that the scan does not reopen a window at
        // once. The bias is kept for the joint until the next such window. Windows with a
        // slip do not calibrate: right after a slip the fast modes ring at tens of newtons
        // and the mean over their partial decay is biased (-0.014 N on MODE, where the
        // breakaways showed a mismatch of about -0.005 N), which put every breakaway of
        // the 60 s MODE heating 3.5 ms early.
        let slipped = r.world.event_count() > events_before;
        if slipped || samples.is_empty() {
            return Ok(());
        }
        let n = samples.len() as f64;
        let tm = samples.iter().map(|(t, _)| t).sum::<f64>() / n;
        let nj = search.bias.len();
        let mut mean = vec![0.0; nj];
        let mut ring_f = vec![0.0; nj];
        for (tk, f) in samples {
            ring_f.iter_mut().for_each(|x| *x = 0.0);
            if let Some(ring) = &search.ring {
                ring.add_forces_before(*tk, 10.0, &mut ring_f);
            }
            for ((m, f), g) in mean.iter_mut().zip(f).zip(&ring_f) {
                *m += (f - g) / n;
            }
        }
        let ring = search.ring.take();
        search.bias.iter_mut().for_each(|b| *b = 0.0);
        let _ = search.crossed(r, tm, &slips)?;
        search.ring = ring;
        for (b, (m, f)) in search.bias.iter_mut().zip(mean.iter().zip(&search.quasi)) {
            *b = m - f;
        }
        search.calibrate_seats(r, tm, samples, &slips);
        Ok(())
    }
}

impl Search {
    /// After a window in which nothing slipped: each seat's moment bias, the scene's mean
    /// moment components (the samples' entries after the axial joints') less the
    /// quasi-static ones at the samples' mean time `tm`. (The scene's chains are
    /// geometrically nonlinear: on `ipex_seats` its seat moments sit about 4 % below the
    /// linear model's, so without it every window past the model's breakaway ended
    /// without a slip and reopened at once.)
    fn calibrate_seats(
        &mut self,
        r: &mut Runner<'_>,
        tm: f64,
        samples: &[(f64, Vec<f64>)],
        slips: &[f64],
    ) {
        if self.seats.is_empty() || samples.is_empty() {
            return;
        }
        let nj = self.bias.len();
        let n = samples.len() as f64;
        let mut mean = vec![0.0; self.seat_bias.len()];
        for (_, f) in samples {
            for (m, x) in mean.iter_mut().zip(&f[nj..]) {
                *m += x / n;
            }
        }
        r.temperatures_at(tm);
        let loads = self.qs.seat_loads(&r.inputs, slips);
        let quasi = loads.iter().flat_map(|(m, _)| m.iter().copied());
        for (b, (m, q)) in self.seat_bias.iter_mut().zip(mean.iter().zip(quasi)) {
            *b = m - q;
        }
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
    mut progress: Progress<'_>,
) -> Result<RunSummary, DriverError> {
    super::fixed::check_run(opts, scene, field)?;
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
    let scans = opts.t_end / mr.scan_dt;
    if !crate::limits::within(scans, crate::limits::MAX_SCAN_STEPS) {
        return Err(DriverError::OutOfRange {
            option: "scan_dt",
            value: mr.scan_dt,
            range: format!(
                "at least t_end / 1e8 = {:e} s (a multi-rate run takes at most 1e8 scan steps)",
                opts.t_end / crate::limits::MAX_SCAN_STEPS
            ),
        });
    }
    if !crate::limits::within(mr.max_window / scene.model.solver().dt, 1e9) {
        return Err(DriverError::OutOfRange {
            option: "max_window",
            value: mr.max_window,
            range: "at most 1e9 dynamic steps".into(),
        });
    }
    let compliant_seats = scene
        .model
        .seats()
        .iter()
        .filter(|s| s.law.presliding().is_compliant())
        .count();
    if compliant_seats > 0 {
        return Err(DriverError::NeedsFixedIntegrator {
            structure: structure.name().to_string(),
            frames: scene.model.frames().len(),
            seats: compliant_seats,
        });
    }
    let mut r = Runner::new(structure, scene, field, opts, out, Integrator::Multirate)?;
    let dt = scene.model.solver().dt;
    let t_end = opts.t_end;
    let mut breaks: Vec<f64> = field.breakpoints().to_vec();
    breaks.retain(|t| *t > 0.0 && *t < t_end);
    let mut d = Multirate {
        search: Search {
            qs: QuasiStatic::new(&scene.model)?,
            limits: scene.model.static_limits(),
            laws: scene.model.joints().iter().map(|j| j.law.clone()).collect(),
            compliant: CompliantJoints::default(),
            held: Vec::new(),
            quasi: Vec::new(),
            forces: Vec::new(),
            bias: vec![0.0; scene.model.joints().len()],
            ring: None,
            bound: Vec::new(),
            bases: Vec::new(),
            seats: scene
                .model
                .seats()
                .iter()
                .map(|s| (s.law.clone(), s.kind, !s.normal.is_empty()))
                .collect(),
            seat_bias: Vec::new(),
        },
        structure,
        mr,
        sample_every: opts.sample_every,
        dt,
        substep: dt / scene.model.solver().substeps.max(1) as f64,
        t_end,
        breaks,
        scan_count: 0,
    };
    let initial = r.slips();
    d.search.seat_bias = vec![0.0; initial.len() - scene.model.joints().len()];
    d.search.compliant = CompliantJoints::from_world(&r.world, 0.0);
    d.search.commit(&mut r, 0.0, &initial, true)?;
    d.search.crossed(&mut r, 0.0, &initial)?;
    r.place(&d.search.qs, 0.0)?;
    let mut t = 0.0;
    let mut divergence = None;
    while t < t_end {
        let slips = r.slips();
        let Some(tb) = d.scan(&mut r, t, &slips, &mut progress)? else {
            if r.halt() {
                break;
            }
            // No more slips: end in the quasi-static state at t_end.
            d.search.commit(&mut r, t_end, &slips, true)?;
            d.search.crossed(&mut r, t_end, &slips)?;
            r.place_with(&d.search.qs, t_end, d.search.ring.as_ref())?;
            break;
        };
        match d.window(&mut r, t, tb, &slips)? {
            Window::Ended {
                t: te,
                events_before,
                samples,
            } => {
                t = te;
                d.carry(&mut r, t, events_before, &samples)?;
            }
            Window::PastEnd => break,
            Window::Diverged(tk, msg) => {
                divergence = Some((tk, msg));
                break;
            }
        }
        progress(t, t_end, r.world.event_count());
        // A window that ended without the predicted slip (the scene holds where the
        // quasi-static model says |F| >= Fs) simply starts the next window at `t`.
    }
    let summary = r.finish(divergence);
    if let Ok(s) = &summary {
        progress(s.simulated_seconds, t_end, s.events);
    }
    summary
}
