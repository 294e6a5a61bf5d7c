//! The event-driven integrator: exact pieces between located stick/slip events.

use nalgebra::DVector;

use crate::friction::{FrictionInput, FrictionLaw, StickSlip};

use super::energy::{integral_of_product, Terms};
use super::error::{positive, RomError};
use super::modal::{InputSeg, ModalPiece, NI};
use super::model::{CreakModel, SliderLoad};
use super::run::{EnergyBalance, RomRun, Sample, SlipEnd, SlipEvent};
use super::segment::segment;
use super::signal::{first_root, ExpSignal, Root};
use super::system::PhaseSystem;

/// Initial condition of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Initial {
    /// Stuck, with `dx = 0` (stress-free at `T_ref`), on the forced response of the load
    /// at `t = 0` (no free vibration: "thermal dynamics negligible").
    #[default]
    Steady,
    /// Stuck, with `dx = 0`, in static equilibrium with the load at `t = 0`, at rest
    /// (a ramp then excites a small free vibration).
    Rest,
}

/// Options of a run.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct RunOptions {
    /// Sample the histories every `sample_dt` (plus before/after every event).
    pub sample_dt: Option<f64>,
    /// Keep the energy bookkeeping (exact integrals of the powers over every piece).
    pub energy: bool,
    /// Initial condition.
    pub initial: Initial,
    /// Stop after this many slips.
    pub max_slips: Option<usize>,
    /// Root-finder iteration budget per analytic piece.
    pub max_iterations: usize,
    /// Time step of the stepped integrator that runs compliant friction laws (default:
    /// `t_end / 20000`, with masses at most a 64th of the shortest period with the joint
    /// at its presliding stiffness). Unused by the exact integrator.
    pub step: Option<f64>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            sample_dt: None,
            energy: true,
            initial: Initial::Steady,
            max_slips: None,
            max_iterations: 10_000_000,
            step: None,
        }
    }
}

impl RunOptions {
    /// Sample every `dt`.
    #[must_use]
    pub fn sample_dt(mut self, dt: f64) -> Self {
        self.sample_dt = Some(dt);
        self
    }

    /// Energy bookkeeping on or off.
    #[must_use]
    pub fn energy(mut self, on: bool) -> Self {
        self.energy = on;
        self
    }

    /// Initial condition.
    #[must_use]
    pub fn initial(mut self, initial: Initial) -> Self {
        self.initial = initial;
        self
    }

    /// Stop after `n` slips.
    #[must_use]
    pub fn max_slips(mut self, n: usize) -> Self {
        self.max_slips = Some(n);
        self
    }

    /// Time step of the stepped integrator (compliant laws).
    #[must_use]
    pub fn step(mut self, h: f64) -> Self {
        self.step = Some(h);
        self
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Phase {
    Stick { dx: f64 },
    Slip { force: f64, dir: f64 },
}

#[derive(Clone, Debug)]
struct OpenSlip {
    event: SlipEvent,
    dx_start: f64,
    rel_acc_last: f64,
}

/// Mutable state of a run over an immutable [`CreakModel`]: call
/// [`RomSimulator::step`] until it returns `false`, then [`RomSimulator::finish`].
#[derive(Debug)]
pub struct RomSimulator<'m> {
    model: &'m CreakModel,
    law: Box<dyn FrictionLaw>,
    opts: RunOptions,
    t: f64,
    t_end: f64,
    breaks: Vec<f64>,
    phase: Phase,
    z: DVector<f64>,
    open: Option<OpenSlip>,
    slips: Vec<SlipEvent>,
    samples: Vec<Sample>,
    next_sample: u64,
    energy: EnergyBalance,
    same_instant: usize,
    pieces: usize,
    iterations: usize,
    fs: f64,
    /// Load values (and derivatives) at the current time.
    last_w: [[f64; NI]; 3],
}

fn negate_plus(sig: &ExpSignal, sign: f64, c: f64) -> ExpSignal {
    // c + sign * sig
    ExpSignal {
        modes: sig.modes.iter().map(|&(b, l)| (b * sign, l)).collect(),
        c0: c + sign * sig.c0,
        c1: sign * sig.c1,
        exps: sig.exps.iter().map(|&(b, r)| (sign * b, r)).collect(),
    }
}

impl<'m> RomSimulator<'m> {
    /// Start a run of `model` over `[0, t_end]`.
    pub fn new(model: &'m CreakModel, t_end: f64, opts: RunOptions) -> Result<Self, RomError> {
        positive("t_end", t_end)?;
        if let Some(dt) = opts.sample_dt {
            positive("sample_dt", dt)?;
        }
        let mut law = model.law_clone();
        if law.presliding().is_compliant() {
            return Err(RomError::Invalid {
                message: format!(
                    "the exact integrator drives rigid friction laws; the `{}` law has \
                     presliding: run it with CreakModel::run (stepped integration)",
                    law.name()
                ),
            });
        }
        law.set_committed_state(StickSlip::Stick);
        let fs = law.static_limit();
        let mut breaks: Vec<f64> = model.x1t().breakpoints(t_end);
        if let SliderLoad::Profile(p) = model.x2t() {
            breaks.extend(p.breakpoints(t_end));
        }
        breaks.retain(|t| t.is_finite() && *t > 0.0 && *t < t_end);
        breaks.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        breaks.dedup();
        breaks.push(t_end);
        let mut sim = Self {
            model,
            law,
            opts,
            t: 0.0,
            t_end,
            breaks,
            phase: Phase::Stick { dx: 0.0 },
            z: DVector::zeros(0),
            open: None,
            slips: Vec::new(),
            samples: Vec::new(),
            next_sample: 0,
            energy: EnergyBalance::default(),
            same_instant: 0,
            pieces: 0,
            iterations: 0,
            fs,
            last_w: [[0.0; NI]; 3],
        };
        let sys = &model.compiled.stick;
        let w = sim.inputs(0.0)?;
        sim.z = match sim.opts.initial {
            Initial::Steady => sys
                .modal
                .piece(&DVector::zeros(sys.modal.n), &w)?
                .steady_state(&sys.modal, 0.0),
            Initial::Rest => {
                let w0: [f64; NI] = std::array::from_fn(|i| w[i].eval(0, 0.0));
                sys.equilibrium(&w0)
            }
        };
        let wv = values(&w, 0.0);
        sim.last_w = wv;
        let (ke, pe) = sim.energies(sys, &sim.z, &wv);
        sim.energy.kinetic_start = ke;
        sim.energy.elastic_start = pe;
        Ok(sim)
    }

    /// Current time.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Slips completed so far.
    pub fn slips(&self) -> &[SlipEvent] {
        &self.slips
    }

    /// Current stick/slip state.
    pub fn state(&self) -> StickSlip {
        self.law.committed_state()
    }

    fn sys(&self) -> &'m PhaseSystem {
        match self.phase {
            Phase::Stick { .. } => &self.model.compiled.stick,
            Phase::Slip { .. } => &self.model.compiled.slip,
        }
    }

    fn segment_end(&self) -> f64 {
        let eps = 1e-14 * (1.0 + self.t.abs());
        self.breaks
            .iter()
            .copied()
            .find(|&b| b > self.t + eps)
            .unwrap_or(self.t_end)
    }

    /// Inputs on the segment starting at the current time (`s` measured from `self.t`).
    fn inputs(&self, _s: f64) -> Result<[InputSeg; NI], RomError> {
        let t0 = self.t;
        let t1 = self.segment_end();
        let x1 = segment(self.model.x1t(), 1.0, t0, t1)?;
        let x2 = match self.model.x2t() {
            SliderLoad::Ratio(a) => InputSeg {
                c0: a * x1.c0,
                c1: a * x1.c1,
                c2: a * x1.c2,
                rate: x1.rate,
            },
            SliderLoad::Profile(p) => segment(p, 1.0, t0, t1)?,
        };
        let mut x1 = x1;
        let x1_ref = self.model.x1_reference();
        if x1_ref != 0.0 {
            x1.c0 += x1_ref; // the pre-stressed reference state (after x2 = alpha_r x1t)
        }
        let (dx, f) = match self.phase {
            Phase::Stick { dx } => (dx, 0.0),
            Phase::Slip { force, .. } => (0.0, force),
        };
        Ok([x1, x2, InputSeg::constant(dx), InputSeg::constant(f)])
    }

    fn energies(&self, sys: &PhaseSystem, z: &DVector<f64>, w: &[[f64; NI]; 3]) -> (f64, f64) {
        let full = &self.model.compiled.full;
        let r = sys.r.eval(z, w);
        let rd = sys.rd.eval(z, w);
        let ke = 0.5 * rd.dot(&(&full.m * &rd));
        let (x1t, x2t) = (w[0][0], w[0][1]);
        let pe = 0.5 * r.dot(&(&full.k * &r)) - full.k1 * r[0] * x1t - full.k2 * r[1] * x2t
            + 0.5 * full.k1 * x1t * x1t
            + 0.5 * full.k2 * x2t * x2t;
        (ke, pe)
    }

    fn sample(&self, sys: &PhaseSystem, z: &DVector<f64>, w: &[[f64; NI]; 3], t: f64) -> Sample {
        let full = &self.model.compiled.full;
        let r = sys.r.eval(z, w);
        let rdd = sys.rdd.eval(z, w);
        let force = sys.force.eval(z, w)[0];
        let (x3, a3) = match &full.attach {
            Some(a) => (a.dot(&r), a.dot(&rdd)),
            None => (f64::NAN, f64::NAN),
        };
        Sample {
            t,
            x1t: w[0][0] - self.model.x1_reference(),
            x2t: w[0][1],
            x1: r[0],
            x2: r[1],
            x3,
            dx: r[0] - r[1],
            rel_acc: rdd[0] - rdd[1],
            a3,
            force,
            state: self.law.committed_state(),
        }
    }

    fn rel_acc(sys: &PhaseSystem, z: &DVector<f64>, w: &[[f64; NI]; 3]) -> f64 {
        let rdd = sys.rdd.eval(z, w);
        rdd[0] - rdd[1]
    }

    /// Advance to the next event or load breakpoint. Returns `false` once the run is over.
    pub fn step(&mut self) -> Result<bool, RomError> {
        if self.t >= self.t_end {
            return Ok(false);
        }
        if let Some(n) = self.opts.max_slips {
            if self.slips.len() >= n {
                return Ok(false);
            }
        }
        let sys = self.sys();
        let seg_end = self.segment_end();
        let w = self.inputs(0.0)?;
        let piece = sys.modal.piece(&self.z, &w)?;
        let len = seg_end - self.t;
        let (root, iters) = match self.phase {
            Phase::Stick { .. } => {
                let h = piece.signal(&sys.modal, &sys.obs.hold);
                let gp = negate_plus(&h, -1.0, self.fs);
                let gm = negate_plus(&h, 1.0, self.fs);
                first_root(&[&gp, &gm], 0.0, len, self.opts.max_iterations, false)
            }
            Phase::Slip { dir, .. } => {
                let v = piece.signal(&sys.modal, &sys.obs.dx_dot);
                let g = negate_plus(&v, dir, 0.0);
                // A slip starts with zero relative velocity, unless it was already
                // under way when the previous piece ended at a load breakpoint.
                let fresh = self.open.as_ref().is_some_and(|o| o.event.t == self.t);
                first_root(&[&g], 0.0, len, self.opts.max_iterations, fresh)
            }
        }
        .map_err(|s| RomError::Propagator {
            phase: "event location",
            message: format!(
                "iteration budget exhausted at t = {} (raise RunOptions::max_iterations)",
                self.t + s
            ),
        })?;
        self.iterations += iters;
        self.pieces += 1;
        let s_stop = match root {
            Root::At { s, .. } => s,
            Root::None => len,
        };
        self.accumulate(sys, &piece, s_stop)?;
        let z_new = piece.state(&sys.modal, s_stop);
        let t_new = if matches!(root, Root::None) {
            seg_end
        } else {
            self.t + s_stop
        };
        let wv = values(&piece.w, s_stop);
        self.last_w = wv;
        if s_stop > 0.0 {
            self.same_instant = 0;
        }
        self.z = z_new;
        self.t = t_new;
        if let Root::At { index, .. } = root {
            self.same_instant += 1;
            if self.same_instant > 64 {
                return Err(RomError::Chatter {
                    t: self.t,
                    switches: self.same_instant,
                });
            }
            if self.opts.sample_dt.is_some() {
                let s = self.sample(sys, &self.z, &wv, self.t);
                self.samples.push(s);
            }
            self.transition(sys, &wv, index, s_stop)?;
            if self.opts.sample_dt.is_some() {
                let sys2 = self.sys();
                let s = self.sample(sys2, &self.z, &wv_for(self, &wv), self.t);
                self.samples.push(s);
            }
        }
        Ok(self.t < self.t_end && self.opts.max_slips.is_none_or(|n| self.slips.len() < n))
    }

    fn transition(
        &mut self,
        sys: &'m PhaseSystem,
        wv: &[[f64; NI]; 3],
        index: usize,
        dt: f64,
    ) -> Result<(), RomError> {
        match self.phase {
            Phase::Stick { dx } => self.transition_from_stick(sys, wv, index, dt, dx),
            Phase::Slip { dir, force } => self.transition_from_slip(sys, wv, dt, dir, force),
        }
    }

    /// A stuck joint's crossing: the law decides on a breakaway (a massless slider jumps
    /// to its new equilibrium at once; a slider with mass starts slipping).
    fn transition_from_stick(
        &mut self,
        sys: &'m PhaseSystem,
        wv: &[[f64; NI]; 3],
        index: usize,
        dt: f64,
        dx: f64,
    ) -> Result<(), RomError> {
        let model = self.model;
        let stick = &model.compiled.stick;
        let slip = &model.compiled.slip;
        let full = &model.compiled.full;
        let hold = ModalPiece::eval(&sys.obs.hold, &self.z, wv);
        let sign = if index == 0 { 1.0 } else { -1.0 };
        let snapped = sign * hold.abs().max(self.fs);
        let out = self.law.trial(&FrictionInput {
            slip: dx,
            velocity: 0.0,
            hold_force: snapped,
            dt,
        });
        if !out.state.is_slipping() {
            self.law.revert_to_last_commit();
            return Ok(());
        }
        self.law.commit();
        let dir = out.state.direction();
        let x1t = wv[0][0] - model.x1_reference();
        if full.massless {
            let coef = model.stick_dforce_ddx();
            let dx_new = dx + (out.force - hold) / coef;
            let (_, e_before) = self.energies(stick, &self.z, &with_dx(wv, dx));
            let (_, e_after) = self.energies(stick, &self.z, &with_dx(wv, dx_new));
            let fric = out.force * (dx_new - dx);
            if self.opts.energy {
                self.energy.friction += fric;
                self.energy.jump_release += (e_before - e_after) - fric;
            }
            let hold_after = stick.force.eval(&self.z, &with_dx(wv, dx_new))[0];
            let out2 = self.law.trial(&FrictionInput {
                slip: dx_new,
                velocity: 0.0,
                hold_force: hold_after,
                dt: 0.0,
            });
            self.law.commit();
            let event = SlipEvent {
                t: self.t,
                x1t,
                step: dx_new - dx,
                duration: 0.0,
                direction: dir,
                force_before: snapped,
                force_after: hold_after,
                accel_jump_start: 0.0,
                accel_jump_end: 0.0,
                end: SlipEnd::Stick,
            };
            if out2.state.is_slipping() {
                self.phase = Phase::Slip {
                    force: out2.force,
                    dir: out2.state.direction(),
                };
                self.open = Some(OpenSlip {
                    event,
                    dx_start: dx,
                    rel_acc_last: 0.0,
                });
            } else {
                self.phase = Phase::Stick { dx: dx_new };
                self.slips.push(event);
            }
        } else {
            let r = stick.r.eval(&self.z, wv);
            let rd = stick.rd.eval(&self.z, wv);
            let acc_before = Self::rel_acc(stick, &self.z, wv);
            self.z = slip.state_from_full(&r, &rd);
            self.phase = Phase::Slip {
                force: out.force,
                dir,
            };
            let wslip = with_force(wv, out.force);
            let acc_after = Self::rel_acc(slip, &self.z, &wslip);
            self.open = Some(OpenSlip {
                event: SlipEvent {
                    t: self.t,
                    x1t,
                    step: 0.0,
                    duration: 0.0,
                    direction: dir,
                    force_before: snapped,
                    force_after: f64::NAN,
                    accel_jump_start: acc_after - acc_before,
                    accel_jump_end: 0.0,
                    end: SlipEnd::RunEnd,
                },
                dx_start: r[0] - r[1],
                rel_acc_last: acc_after,
            });
        }
        Ok(())
    }

    /// A slipping joint's crossing: it sticks again, reverses, or keeps slipping.
    fn transition_from_slip(
        &mut self,
        sys: &'m PhaseSystem,
        wv: &[[f64; NI]; 3],
        dt: f64,
        dir: f64,
        force: f64,
    ) -> Result<(), RomError> {
        let model = self.model;
        let stick = &model.compiled.stick;
        let wslip = with_force(wv, force);
        let r = sys.r.eval(&self.z, &wslip);
        let rd = sys.rd.eval(&self.z, &wslip);
        let dx = r[0] - r[1];
        let mut hold = ModalPiece::eval(&sys.obs.hold, &self.z, &wslip);
        let acc_before = Self::rel_acc(sys, &self.z, &wslip);
        if (hold.abs() - self.fs).abs() <= 1e-9 * self.fs {
            // A tie with the static limit (fk = 1): decide on the force the stuck
            // joint would need an instant later.
            hold = self.hold_lookahead(&r, &rd, dx)?.unwrap_or(hold);
        }
        let out = self.law.trial(&FrictionInput {
            slip: dx,
            velocity: 0.0,
            hold_force: hold,
            dt,
        });
        self.law.commit();
        let close = |sim: &mut Self, end: SlipEnd, force_after: f64, acc_after: f64| {
            if let Some(mut open) = sim.open.take() {
                open.event.step = dx - open.dx_start;
                open.event.duration = sim.t - open.event.t;
                open.event.end = end;
                open.event.force_after = force_after;
                open.event.accel_jump_end = acc_after - acc_before;
                open.rel_acc_last = acc_after;
                sim.slips.push(open.event);
            }
        };
        match out.state {
            StickSlip::Stick => {
                let zs = stick.state_from_full(&r, &rd);
                self.z = zs;
                self.phase = Phase::Stick { dx };
                let wst = with_dx(wv, dx);
                let f_after = stick.force.eval(&self.z, &wst)[0];
                let acc_after = Self::rel_acc(stick, &self.z, &wst);
                close(self, SlipEnd::Stick, f_after, acc_after);
            }
            st if st.direction() == dir => {}
            st => {
                close(self, SlipEnd::Reversal, out.force, acc_before);
                let ndir = st.direction();
                self.phase = Phase::Slip {
                    force: out.force,
                    dir: ndir,
                };
                let acc_after = Self::rel_acc(sys, &self.z, &with_force(wv, out.force));
                self.open = Some(OpenSlip {
                    event: SlipEvent {
                        t: self.t,
                        x1t: wv[0][0] - model.x1_reference(),
                        step: 0.0,
                        duration: 0.0,
                        direction: ndir,
                        force_before: hold,
                        force_after: f64::NAN,
                        accel_jump_start: acc_after - acc_before,
                        accel_jump_end: 0.0,
                        end: SlipEnd::RunEnd,
                    },
                    dx_start: dx,
                    rel_acc_last: acc_after,
                });
            }
        }
        Ok(())
    }

    /// Holding force of the stuck joint a short time after the current instant, starting
    /// stuck from full positions `r`, velocities `rd` and offset `dx`.
    fn hold_lookahead(
        &self,
        r: &DVector<f64>,
        rd: &DVector<f64>,
        dx: f64,
    ) -> Result<Option<f64>, RomError> {
        let stick = &self.model.compiled.stick;
        let z = stick.state_from_full(r, rd);
        let mut w = self.inputs(0.0)?;
        w[2] = InputSeg::constant(dx);
        w[3] = InputSeg::constant(0.0);
        let piece = stick.modal.piece(&z, &w)?;
        let scale = if self.model.omega_max() > 0.0 {
            1.0 / self.model.omega_max()
        } else {
            self.segment_end() - self.t
        };
        let h = (1e-6 * scale).min(0.5 * (self.segment_end() - self.t));
        if h.is_nan() || h <= 0.0 {
            return Ok(None);
        }
        let zh = piece.state(&stick.modal, h);
        Ok(Some(ModalPiece::eval(
            &stick.obs.hold,
            &zh,
            &values(&piece.w, h),
        )))
    }

    /// Exact work and dissipation integrals, friction work and samples over `[0, s_stop]` of a piece.
    fn accumulate(
        &mut self,
        sys: &PhaseSystem,
        piece: &ModalPiece,
        s_stop: f64,
    ) -> Result<(), RomError> {
        if let Some(dt) = self.opts.sample_dt {
            loop {
                let tk = self.next_sample as f64 * dt;
                if tk > self.t_end + 1e-12 * dt {
                    break;
                }
                let s = tk - self.t;
                let at_end = (self.t + s_stop - self.t_end).abs() <= 1e-12 * (1.0 + self.t_end);
                if s < s_stop || (at_end && s <= s_stop + 1e-9 * dt) {
                    let s = s.clamp(0.0, s_stop);
                    let z = piece.state(&sys.modal, s);
                    let w = values(&piece.w, s);
                    let smp = self.sample(sys, &z, &w, self.t + s);
                    self.samples.push(smp);
                    self.next_sample += 1;
                } else {
                    break;
                }
            }
        }
        if !self.opts.energy || s_stop <= 0.0 {
            return Ok(());
        }
        let (mut wth, mut wd) = (0.0, 0.0);
        let terms = |o| Terms::from_signal(&piece.signal(&sys.modal, o));
        for (a, b, k) in &sys.power.thermal {
            wth += k * integral_of_product(&terms(a), &terms(b), s_stop);
        }
        for (a, b) in &sys.power.damping {
            wd += integral_of_product(&terms(a), &terms(b), s_stop);
        }
        self.energy.work_thermal += wth;
        self.energy.work_gross += wth.abs();
        self.energy.damping += wd;
        if let Phase::Slip { force, .. } = self.phase {
            let z0 = piece.state(&sys.modal, 0.0);
            let z1 = piece.state(&sys.modal, s_stop);
            let d0 = ModalPiece::eval(&sys.obs.dx, &z0, &values(&piece.w, 0.0));
            let d1 = ModalPiece::eval(&sys.obs.dx, &z1, &values(&piece.w, s_stop));
            self.energy.friction += force * (d1 - d0);
        }
        Ok(())
    }

    fn finish_energy(&mut self, wv: &[[f64; NI]; 3]) -> Result<(), RomError> {
        let sys = self.sys();
        let w = match self.phase {
            Phase::Stick { dx } => with_dx(wv, dx),
            Phase::Slip { force, .. } => with_force(wv, force),
        };
        let (ke, pe) = self.energies(sys, &self.z, &w);
        let e = &mut self.energy;
        e.kinetic_end = ke;
        e.elastic_end = pe;
        Ok(())
    }

    /// Run to the end and collect the results.
    pub fn run(mut self) -> Result<RomRun, RomError> {
        while self.step()? {}
        self.finish()
    }

    /// Close the run (an open slip is reported with [`SlipEnd::RunEnd`]).
    pub fn finish(mut self) -> Result<RomRun, RomError> {
        let wv = self.last_w;
        self.finish_energy(&wv)?;
        if let Some(mut open) = self.open.take() {
            let sys = self.sys();
            let dx = ModalPiece::eval(&sys.obs.dx, &self.z, &wv_for(&self, &wv));
            open.event.step = dx - open.dx_start;
            open.event.duration = self.t - open.event.t;
            open.event.end = SlipEnd::RunEnd;
            self.slips.push(open.event);
        }
        let e = &mut self.energy;
        if self.opts.energy {
            let out = (e.kinetic_end - e.kinetic_start)
                + (e.elastic_end - e.elastic_start)
                + e.friction
                + e.damping
                + e.jump_release;
            e.residual = e.work_thermal - out;
            let scale = e
                .work_thermal
                .abs()
                .max(e.work_gross)
                .max(e.friction.abs() + e.damping.abs() + e.jump_release.abs())
                .max(f64::MIN_POSITIVE);
            e.relative_residual = e.residual.abs() / scale;
        }
        Ok(RomRun {
            t_start: 0.0,
            t_end: self.t,
            slips: self.slips,
            samples: self.samples,
            energy: self.energy,
            pieces: self.pieces,
            iterations: self.iterations,
        })
    }
}

fn values(w: &[InputSeg; NI], s: f64) -> [[f64; NI]; 3] {
    std::array::from_fn(|d| std::array::from_fn(|i| w[i].eval(d, s)))
}

fn with_dx(w: &[[f64; NI]; 3], dx: f64) -> [[f64; NI]; 3] {
    let mut o = *w;
    o[0][2] = dx;
    o[0][3] = 0.0;
    for row in o.iter_mut().skip(1) {
        row[2] = 0.0;
        row[3] = 0.0;
    }
    o
}

fn with_force(w: &[[f64; NI]; 3], f: f64) -> [[f64; NI]; 3] {
    let mut o = *w;
    o[0][2] = 0.0;
    o[0][3] = f;
    for row in o.iter_mut().skip(1) {
        row[2] = 0.0;
        row[3] = 0.0;
    }
    o
}

fn wv_for(sim: &RomSimulator<'_>, wv: &[[f64; NI]; 3]) -> [[f64; NI]; 3] {
    match sim.phase {
        Phase::Stick { dx } => with_dx(wv, dx),
        Phase::Slip { force, .. } => with_force(wv, force),
    }
}

impl CreakModel {
    /// Run over `[0, t_end]`: exactly between located events for a rigid friction law
    /// ([`RomSimulator`]), by the stepped integrator for a compliant one (the element's
    /// equations with the law's force, events located where the law's event functions
    /// change sign; see `docs/rom.md`).
    pub fn run(&self, t_end: f64, opts: RunOptions) -> Result<RomRun, RomError> {
        if self.friction().presliding().is_compliant() {
            super::stepped::run(self, t_end, opts)
        } else {
            RomSimulator::new(self, t_end, opts)?.run()
        }
    }
}
