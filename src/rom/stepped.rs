//! Time-stepped integration of a creak model whose friction law is compliant (has
//! presliding): the element's equations with the law's force instead of a rigid stick,
//! integrated by the trapezoidal rule, with every event located where the law's event
//! or reversal function changes sign (or its trial changes regime).

use nalgebra::{DMatrix, DVector};

use crate::friction::{increasing_root, FrictionInput, FrictionLaw, FrictionOutput, Presliding};

use super::error::{positive, RomError};
use super::model::{CreakModel, SliderLoad};
use super::run::{EnergyBalance, RomRun, Sample, SlipEnd, SlipEvent};
use super::simulator::{Initial, RunOptions};
use super::system::FullSystem;

/// Event times are located to this fraction of the nominal step.
const EVENT_TOLERANCE: f64 = 1e-9;

/// The mechanical state at one instant, with the law's event signals there.
#[derive(Clone, Debug)]
struct Point {
    t: f64,
    r: DVector<f64>,
    v: DVector<f64>,
    /// `M r''` from the equation of motion (zero on massless rows).
    ma: DVector<f64>,
    force: f64,
    /// Slip velocity: `dx'` with masses; for a massless element (whose velocity is not
    /// a state) the mean over the step that ended here.
    vel: f64,
    /// Event and reversal functions of the committed law at this point.
    event: f64,
    reversal: f64,
}

/// One attempted step: the end point and the law's trial answer.
struct Attempt {
    end: Point,
    out: FrictionOutput,
    evals: usize,
    /// The law changes regime, or one of its functions crosses zero, within the step.
    event: bool,
}

/// A slip being tracked: the event so far and the slip at breakaway.
struct Open {
    event: SlipEvent,
    dx_start: f64,
}

/// The stepped run over an immutable model.
struct Stepped<'m> {
    model: &'m CreakModel,
    full: &'m FullSystem,
    law: Box<dyn FrictionLaw>,
    opts: RunOptions,
    h: f64,
    t_end: f64,
    breaks: Vec<f64>,
    now: Point,
    /// Joint force column (`-1` on the pin, `+1` on the slider).
    b: DVector<f64>,
    /// Rows with mass.
    massive: Vec<bool>,
    /// Inverse mass on the massive rows (zero elsewhere), for accelerations.
    minv: DMatrix<f64>,
    rest_stiffness: f64,
    open: Option<Open>,
    slips: Vec<SlipEvent>,
    samples: Vec<Sample>,
    next_sample: u64,
    energy: EnergyBalance,
    steps: usize,
    evals: usize,
    same_instant: usize,
}

impl<'m> Stepped<'m> {
    fn new(model: &'m CreakModel, t_end: f64, opts: RunOptions) -> Result<Self, RomError> {
        positive("t_end", t_end)?;
        let full = &model.compiled.full;
        let mut law = model.law_clone();
        law.reset();
        let Presliding::Compliant {
            stiffness: rest_stiffness,
        } = law.presliding()
        else {
            return Err(RomError::Invalid {
                message: "the stepped integrator drives compliant friction laws".into(),
            });
        };
        if full.massless && law.name() == "lugre" {
            return Err(RomError::Invalid {
                message: "the LuGre law needs a dynamic element: its breakaway depends on \
                          the slip velocity, which a massless element does not define"
                    .into(),
            });
        }
        let n = full.m.nrows();
        let massive: Vec<bool> = (0..n)
            .map(|i| (0..n).any(|j| full.m[(i, j)] != 0.0))
            .collect();
        let idx: Vec<usize> = (0..n).filter(|&i| massive[i]).collect();
        let mut minv = DMatrix::zeros(n, n);
        if !idx.is_empty() {
            let mm = DMatrix::from_fn(idx.len(), idx.len(), |i, j| full.m[(idx[i], idx[j])]);
            let inv = mm.try_inverse().ok_or_else(|| RomError::Invalid {
                message: "singular mass matrix".into(),
            })?;
            for (a, &i) in idx.iter().enumerate() {
                for (b, &j) in idx.iter().enumerate() {
                    minv[(i, j)] = inv[(a, b)];
                }
            }
        }
        let h = match opts.step {
            Some(h) => positive("step", h)?,
            None => default_step(model, full, rest_stiffness, t_end),
        };
        if let Some(dt) = opts.sample_dt {
            positive("sample_dt", dt)?;
        }
        let mut breaks: Vec<f64> = model.x1t().breakpoints(t_end);
        if let SliderLoad::Profile(p) = model.x2t() {
            breaks.extend(p.breakpoints(t_end));
        }
        breaks.retain(|t| t.is_finite() && *t > 0.0 && *t < t_end);
        breaks.sort_by(f64::total_cmp);
        breaks.dedup();
        breaks.push(t_end);
        let b = full.e.column(3).into_owned();
        let zero = DVector::zeros(n);
        let mut run = Self {
            model,
            full,
            law,
            opts,
            h,
            t_end,
            breaks,
            now: Point {
                t: 0.0,
                r: zero.clone(),
                v: zero.clone(),
                ma: zero,
                force: 0.0,
                vel: 0.0,
                event: f64::INFINITY,
                reversal: f64::INFINITY,
            },
            b,
            massive,
            minv,
            rest_stiffness,
            open: None,
            slips: Vec::new(),
            samples: Vec::new(),
            next_sample: 0,
            energy: EnergyBalance::default(),
            steps: 0,
            evals: 0,
            same_instant: 0,
        };
        run.start()?;
        Ok(run)
    }

    /// The thermal displacements `(x1t, x2t)` at `t` (what samples and events report).
    fn x_t(&self, t: f64) -> (f64, f64) {
        let x1 = self.model.x1t().value(t);
        let x2 = match self.model.x2t() {
            SliderLoad::Ratio(a) => a * x1,
            SliderLoad::Profile(p) => p.value(t),
        };
        (x1, x2)
    }

    /// The pin's and slider's free positions at `t`: the thermal displacements with the
    /// pin's reference offset (the pre-stressed reference state).
    fn free_positions(&self, t: f64) -> (f64, f64) {
        let (x1, x2) = self.x_t(t);
        let x1_ref = self.model.x1_reference();
        if x1_ref != 0.0 {
            (x1 + x1_ref, x2)
        } else {
            (x1, x2)
        }
    }

    fn x_t_rate(&self, t: f64) -> (f64, f64) {
        let x1 = self.model.x1t().rate(t);
        let x2 = match self.model.x2t() {
            SliderLoad::Ratio(a) => a * x1,
            SliderLoad::Profile(p) => p.rate(t),
        };
        (x1, x2)
    }

    /// Thermal force vector `E [x1t, x2t, 0, 0]` at `t`.
    fn thermal_force(&self, t: f64) -> DVector<f64> {
        let (x1, x2) = self.free_positions(t);
        self.full.e.column(0) * x1 + self.full.e.column(1) * x2
    }

    fn dx(r: &DVector<f64>) -> f64 {
        r[0] - r[1]
    }

    /// Equilibrium with the load at `t = 0` (the law loaded along its virgin curve) and
    /// the initial velocity of `opts.initial`.
    fn start(&mut self) -> Result<(), RomError> {
        let k = self.full.k.clone();
        let f = self.thermal_force(0.0);
        let lu = k.clone().lu();
        let (r_lin, g) = solve_pair(&lu, &f, &self.b)?;
        let (dx, out, evals) = self.equilibrium(&r_lin, &g, 0.0)?;
        self.evals += evals;
        self.law.commit();
        let r = r_lin + &g * out.force;
        let v = match self.opts.initial {
            Initial::Rest => DVector::zeros(r.len()),
            Initial::Steady => {
                // Quasi-static rate with the joint's tangent: (K + k_t c c^T) r' = f'.
                let (d1, d2) = self.x_t_rate(0.0);
                let fd = self.full.e.column(0) * d1 + self.full.e.column(1) * d2;
                let c = -&self.b;
                let kt = if out.stiffness.is_finite() {
                    out.stiffness
                } else {
                    0.0
                };
                let keff = &k + &c * c.transpose() * kt;
                keff.lu()
                    .solve(&fd)
                    .ok_or_else(|| singular("quasi-static rate"))?
            }
        };
        debug_assert!((Self::dx(&r) - dx).abs() <= 1e-9 * (1.0 + dx.abs()));
        self.now = self.point(0.0, r, v, out.force, 0.0);
        let (ke, pe) = self.energies(&self.now);
        self.energy.kinetic_start = ke;
        self.energy.elastic_start = pe;
        if self.opts.sample_dt.is_some() {
            self.push_sample();
        }
        Ok(())
    }

    /// A point with its `M r''` and the committed law's event signals; `mean_vel` is the
    /// slip's mean velocity over the step that ends here.
    fn point(&self, t: f64, r: DVector<f64>, v: DVector<f64>, force: f64, mean_vel: f64) -> Point {
        let mut ma =
            self.thermal_force(t) - &self.full.c * &v - &self.full.k * &r + &self.b * force;
        for (i, m) in self.massive.iter().enumerate() {
            if !m {
                ma[i] = 0.0;
            }
        }
        let vel = if self.full.massless {
            mean_vel
        } else {
            v[0] - v[1]
        };
        let q = FrictionInput::displacement(Self::dx(&r), vel, 0.0);
        let event = self.law.event_function(&q);
        let reversal = self.law.reversal_function(&q).unwrap_or(f64::INFINITY);
        Point {
            t,
            r,
            v,
            ma,
            force,
            vel,
            event,
            reversal,
        }
    }

    /// Solve `dx = dx_lin - gamma F(dx)` (the joint's equilibrium inside the linear
    /// system `r = r_lin + g F`) with the law's trial over `dt`.
    fn equilibrium(
        &mut self,
        r_lin: &DVector<f64>,
        g: &DVector<f64>,
        dt: f64,
    ) -> Result<(f64, FrictionOutput, usize), RomError> {
        let dx_lin = Self::dx(r_lin);
        let gamma = -(g[0] - g[1]);
        let x0 = self.law.committed_slip().unwrap_or(0.0);
        let k0 = self.rest_stiffness;
        let scale = self.law.static_limit() / k0;
        let t = self.now.t + dt;
        let law = &mut self.law;
        let mut eval = |x: f64| {
            let o = law.trial(&FrictionInput::displacement(x, 0.0, dt));
            (
                x - dx_lin + gamma * o.force,
                1.0 + gamma * o.stiffness,
                o.state.direction(),
            )
        };
        let r0 = eval(x0).0;
        let tol = 1e-13 * (dx_lin.abs() + scale);
        let first = r0.abs() / (1.0 + gamma * k0);
        let (x, evals) =
            increasing_root(&mut eval, x0, first, tol).ok_or(RomError::Propagator {
                phase: "stepped joint equilibrium",
                message: format!("no slip balances the joint force at t = {t} (dx_lin = {dx_lin})"),
            })?;
        let out = self.law.trial(&FrictionInput::displacement(x, 0.0, dt));
        Ok((x, out, evals + 2))
    }

    /// A trapezoidal step of length `s` from the current point (the law's trial is left
    /// at the step's end).
    fn attempt(&mut self, s: f64) -> Result<Attempt, RomError> {
        let (m, c, k) = (&self.full.m, &self.full.c, &self.full.k);
        let now = &self.now;
        // In increments d = r1 - r0, so that the solve's round-off scales with the
        // step and not with the displacement: (4M/s^2 + 2C/s + K) d = f1 - K r0 + M a0
        // + (4/s) M v0 + C v0 + b F1.
        let sys = m * (4.0 / (s * s)) + c * (2.0 / s) + k;
        let rhs = self.thermal_force(now.t + s) - k * &now.r
            + &now.ma
            + m * (&now.v * (4.0 / s))
            + c * &now.v;
        let (d_lin, g) = solve_pair(&sys.lu(), &rhs, &self.b)?;
        let r_lin = &now.r + &d_lin;
        let (_, out, evals) = self.equilibrium(&r_lin, &g, s)?;
        // Velocities from the increment itself: `r1 - r0` would carry the round-off of
        // the positions, divided by a step that can be as short as the event tolerance.
        let d = d_lin + &g * out.force;
        let r = &self.now.r + &d;
        let v = &d * (2.0 / s) - &self.now.v;
        let mean_vel = Self::dx(&d) / s;
        let end = self.point(self.now.t + s, r, v, out.force, mean_vel);
        let event = out.state != self.law.committed_state()
            || (self.now.event > 0.0 && end.event <= 0.0)
            || (self.now.reversal > 0.0 && end.reversal <= 0.0);
        Ok(Attempt {
            end,
            out,
            evals,
            event,
        })
    }

    /// Advance one step (to the next event, load breakpoint or nominal step end).
    /// Returns `false` once the run is over.
    fn step(&mut self) -> Result<bool, RomError> {
        if self.now.t >= self.t_end || self.opts.max_slips.is_some_and(|n| self.slips.len() >= n) {
            return Ok(false);
        }
        let eps = 1e-14 * (1.0 + self.now.t.abs());
        let next_break = self
            .breaks
            .iter()
            .copied()
            .find(|&b| b > self.now.t + eps)
            .unwrap_or(self.t_end);
        let s = (next_break - self.now.t).min(self.h);
        let mut att = self.attempt(s)?;
        self.evals += att.evals;
        let mut pre = None;
        if att.event {
            let (mut lo, mut hi) = (0.0, s);
            while hi - lo > EVENT_TOLERANCE * self.h {
                let mid = 0.5 * (lo + hi);
                let a = self.attempt(mid)?;
                self.evals += a.evals;
                if a.event {
                    hi = mid;
                } else {
                    lo = mid;
                    pre = Some(a.end);
                }
            }
            // One step to the event (a step shorter than the tolerance would amplify
            // round-off in the velocity); the state just before it, for the record.
            att = self.attempt(hi)?;
            self.evals += att.evals;
            self.same_instant += 1;
            if self.same_instant > 64 {
                return Err(RomError::Chatter {
                    t: self.now.t,
                    switches: self.same_instant,
                });
            }
        } else {
            self.same_instant = 0;
        }
        self.accept(att, pre);
        Ok(self.now.t < self.t_end && self.opts.max_slips.is_none_or(|n| self.slips.len() < n))
    }

    /// Commit an attempted step: energy, slip events, samples. `pre` is the state just
    /// before an event inside the step (the step's start otherwise).
    fn accept(&mut self, att: Attempt, pre: Option<Point>) {
        let before = self.law.committed_state();
        let start = self.now.clone();
        let pre = pre.unwrap_or_else(|| start.clone());
        self.law.commit();
        let mut end = att.end;
        let mut after = self.law.committed_state();
        // A massless element's slip with a force drop is a jump, which ends at rest: the
        // law then decides at zero velocity whether it sticks (as the exact ROM does).
        let dir = after.direction();
        let dropped = (pre.force - att.out.force) * dir > 1e-9 * self.law.static_limit();
        let jump = self.full.massless && !before.is_slipping() && after.is_slipping() && dropped;
        if jump {
            let slip = self.law.committed_slip().unwrap_or(Self::dx(&end.r));
            let rest = FrictionInput::displacement(slip, 0.0, 0.0);
            let out = self.law.trial(&rest);
            self.law.commit();
            after = self.law.committed_state();
            end = self.point(end.t, end.r, end.v, out.force, 0.0);
        } else {
            end = self.point(end.t, end.r, end.v, end.force, end.vel);
        }
        self.book_energy(&start, &end, jump);
        self.steps += 1;
        let switched = before != after || jump;
        if switched {
            if self.opts.sample_dt.is_some() {
                self.push_sample_of(&pre, before);
            }
            self.track_slips(&pre, &end, before, after, jump);
        }
        self.now = end;
        if let Some(dt) = self.opts.sample_dt {
            if switched || self.now.t + 1e-12 * dt >= self.next_sample as f64 * dt {
                self.push_sample();
            }
        }
    }

    fn rel_acc(&self, p: &Point) -> f64 {
        let a = &self.minv * &p.ma;
        a[0] - a[1]
    }

    /// Open, close or reverse the tracked slip across a committed step.
    fn track_slips(
        &mut self,
        start: &Point,
        end: &Point,
        before: crate::friction::StickSlip,
        after: crate::friction::StickSlip,
        jump: bool,
    ) {
        let (dx0, dx1) = (Self::dx(&start.r), Self::dx(&end.r));
        let (acc0, acc1) = (self.rel_acc(start), self.rel_acc(end));
        if before.is_slipping() {
            let end_kind = if after.is_slipping() {
                SlipEnd::Reversal
            } else {
                SlipEnd::Stick
            };
            if let Some(mut o) = self.open.take() {
                o.event.step = dx1 - o.dx_start;
                o.event.duration = end.t - o.event.t;
                o.event.end = end_kind;
                o.event.force_after = end.force;
                o.event.accel_jump_end = acc1 - acc0;
                self.slips.push(o.event);
            }
        }
        let opens = after.is_slipping() || jump;
        if opens && (jump || after != before) {
            let event = SlipEvent {
                t: end.t,
                x1t: self.x_t(end.t).0,
                step: 0.0,
                duration: 0.0,
                direction: if jump {
                    (dx1 - dx0).signum()
                } else {
                    after.direction()
                },
                force_before: start.force,
                force_after: f64::NAN,
                accel_jump_start: acc1 - acc0,
                accel_jump_end: 0.0,
                end: SlipEnd::RunEnd,
            };
            if jump && !after.is_slipping() {
                self.slips.push(SlipEvent {
                    step: dx1 - dx0,
                    force_after: end.force,
                    accel_jump_start: 0.0,
                    end: SlipEnd::Stick,
                    ..event
                });
            } else {
                self.open = Some(Open {
                    event,
                    dx_start: dx0,
                });
            }
        }
    }

    fn energies(&self, p: &Point) -> (f64, f64) {
        let ke = 0.5 * p.v.dot(&(&self.full.m * &p.v));
        let (x1t, x2t) = self.free_positions(p.t);
        let (k1, k2) = (self.full.k1, self.full.k2);
        let pe = 0.5 * p.r.dot(&(&self.full.k * &p.r)) - k1 * p.r[0] * x1t - k2 * p.r[1] * x2t
            + 0.5 * k1 * x1t * x1t
            + 0.5 * k2 * x2t * x2t;
        (ke, pe)
    }

    /// The step's energy terms, with the quadratures under which the trapezoidal rule
    /// balances energy exactly: joint work `(F0 + F1)/2 d(dx)`, damping
    /// `d(r) . C (v0 + v1)/2`, thermal work `k (mean x_t - mean x) d(x_t)` per path.
    fn book_energy(&mut self, a: &Point, b: &Point, jump: bool) {
        if !self.opts.energy {
            return;
        }
        let ddx = Self::dx(&b.r) - Self::dx(&a.r);
        let joint = 0.5 * (a.force + b.force) * ddx;
        if jump {
            self.energy.friction += b.force * ddx;
            self.energy.jump_release += joint - b.force * ddx;
        } else {
            self.energy.friction += joint;
        }
        let dr = &b.r - &a.r;
        let vm = (&a.v + &b.v) * 0.5;
        self.energy.damping += dr.dot(&(&self.full.c * vm));
        let ((p0, s0), (p1, s1)) = (self.free_positions(a.t), self.free_positions(b.t));
        let (k1, k2) = (self.full.k1, self.full.k2);
        let w = k1 * (0.5 * (p0 + p1) - 0.5 * (a.r[0] + b.r[0])) * (p1 - p0)
            + k2 * (0.5 * (s0 + s1) - 0.5 * (a.r[1] + b.r[1])) * (s1 - s0);
        self.energy.work_thermal += w;
        self.energy.work_gross += w.abs();
    }

    fn push_sample(&mut self) {
        let p = self.now.clone();
        self.push_sample_of(&p, self.law.committed_state());
        if let Some(dt) = self.opts.sample_dt {
            self.next_sample = (self.now.t / dt).floor() as u64 + 1;
        }
    }

    fn push_sample_of(&mut self, p: &Point, state: crate::friction::StickSlip) {
        let (x1t, x2t) = self.x_t(p.t);
        let a = &self.minv * &p.ma;
        let (x3, a3) = match &self.full.attach {
            Some(at) => (at.dot(&p.r), at.dot(&a)),
            None => (f64::NAN, f64::NAN),
        };
        self.samples.push(Sample {
            t: p.t,
            x1t,
            x2t,
            x1: p.r[0],
            x2: p.r[1],
            x3,
            dx: Self::dx(&p.r),
            rel_acc: a[0] - a[1],
            a3,
            force: p.force,
            state,
        });
    }

    fn finish(mut self) -> RomRun {
        let (ke, pe) = self.energies(&self.now);
        if let Some(mut o) = self.open.take() {
            o.event.step = Self::dx(&self.now.r) - o.dx_start;
            o.event.duration = self.now.t - o.event.t;
            o.event.end = SlipEnd::RunEnd;
            self.slips.push(o.event);
        }
        let e = &mut self.energy;
        e.kinetic_end = ke;
        e.elastic_end = pe;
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
        RomRun {
            t_start: 0.0,
            t_end: self.now.t,
            slips: self.slips,
            samples: self.samples,
            energy: self.energy,
            pieces: self.steps,
            iterations: self.evals,
        }
    }
}

fn singular(what: &str) -> RomError {
    RomError::Propagator {
        phase: "stepped",
        message: format!("singular system solving the {what}"),
    }
}

/// `(S^-1 rhs, S^-1 b)`.
fn solve_pair(
    lu: &nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>,
    rhs: &DVector<f64>,
    b: &DVector<f64>,
) -> Result<(DVector<f64>, DVector<f64>), RomError> {
    let x = lu.solve(rhs).ok_or_else(|| singular("step"))?;
    let g = lu.solve(b).ok_or_else(|| singular("step"))?;
    Ok((x, g))
}

/// Default step: `t_end / 20000`, and with masses at most a 64th of the shortest period
/// of the system with the joint at its presliding stiffness.
fn default_step(model: &CreakModel, full: &FullSystem, k0: f64, t_end: f64) -> f64 {
    let mut h = t_end / 20_000.0;
    if !full.massless {
        let (m1, m2) = (full.m1, full.m2);
        let joint = (k0 * (1.0 / m1 + 1.0 / m2)).sqrt();
        let omega = model.omega_max().max(joint);
        if omega > 0.0 {
            h = h.min(2.0 * std::f64::consts::PI / omega / 64.0);
        }
    }
    h
}

/// Run `model` (compliant law) over `[0, t_end]`.
pub(crate) fn run(model: &CreakModel, t_end: f64, opts: RunOptions) -> Result<RomRun, RomError> {
    let mut s = Stepped::new(model, t_end, opts)?;
    while s.step()? {}
    Ok(s.finish())
}
