//! Displacement- and force-controlled tests of one friction law.

use super::law::{FrictionInput, FrictionLaw, Presliding};
use super::solve::increasing_root;

/// Options of [`hysteresis`].
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HysteresisOptions {
    /// Cycles per amplitude (the last one is reported as the loop).
    pub cycles: usize,
    /// Steps per cycle, a multiple of 4 (so the turning points are steps).
    pub steps_per_cycle: usize,
    /// Frequency of the sinusoidal slip (Hz); matters only for rate-dependent laws.
    pub frequency: f64,
}

impl Default for HysteresisOptions {
    fn default() -> Self {
        Self {
            cycles: 3,
            steps_per_cycle: 4000,
            frequency: 1.0,
        }
    }
}

impl HysteresisOptions {
    /// Cycles per amplitude.
    #[must_use]
    pub fn cycles(mut self, n: usize) -> Self {
        self.cycles = n;
        self
    }

    /// Steps per cycle.
    #[must_use]
    pub fn steps_per_cycle(mut self, n: usize) -> Self {
        self.steps_per_cycle = n;
        self
    }

    /// Frequency (Hz).
    #[must_use]
    pub fn frequency(mut self, hz: f64) -> Self {
        self.frequency = hz;
        self
    }
}

/// The response of a law to cycles of one amplitude.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HysteresisLoop {
    /// Slip amplitude (m).
    pub amplitude: f64,
    /// Dissipation `oint F dx` of every cycle, first to last (J).
    pub dissipation: Vec<f64>,
    /// The last cycle, `[slip (m), force (N)]`, from its start to its end (closed).
    pub last_cycle: Vec<[f64; 2]>,
    /// Largest `|F|` over the last cycle (N).
    pub peak_force: f64,
    /// Breakaways (stick to gross slip) over all cycles.
    pub breakaways: usize,
}

impl HysteresisLoop {
    /// Dissipation of the last cycle (J).
    pub fn dissipation_per_cycle(&self) -> f64 {
        self.dissipation.last().copied().unwrap_or(0.0)
    }
}

/// Errors of the law tests.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum HysteresisError {
    /// A rigid law has no force-slip relation to drive.
    #[error(
        "the `{law}` law is rigid: a slip-driven test needs a compliant law \
         (for Coulomb, a Jenkins element: a spring in series)"
    )]
    RigidLaw {
        /// The law's name.
        law: &'static str,
    },
    /// An option outside its range.
    #[error("parameter `{parameter}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The option's name.
        parameter: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// No slip gives the demanded force (it is beyond what the law can carry).
    #[error("the `{law}` law cannot carry {force} N at t = {time} s")]
    Unreachable {
        /// The law's name.
        law: &'static str,
        /// The demanded force (N).
        force: f64,
        /// When (s).
        time: f64,
    },
}

fn option(
    parameter: &'static str,
    value: f64,
    range: &'static str,
    ok: bool,
) -> Result<(), HysteresisError> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(HysteresisError::OutOfRange {
            parameter,
            value,
            range,
        })
    }
}

fn compliant(law: &dyn FrictionLaw) -> Result<Box<dyn FrictionLaw>, HysteresisError> {
    match law.presliding() {
        Presliding::Compliant { .. } => {
            let mut l = law.boxed_clone();
            l.reset();
            Ok(l)
        }
        Presliding::Rigid => Err(HysteresisError::RigidLaw { law: law.name() }),
    }
}

/// Drive `law` (a copy, from its virgin state for every amplitude) through
/// `opts.cycles` cycles of the slip `x(t) = A sin(2 pi f t)` for each amplitude `A` of
/// `amplitudes`, committing every step, and return the loops. The dissipation per cycle
/// is `oint F x' dt` by Simpson's rule over the cycle's steps (`x'` exact).
pub fn hysteresis(
    law: &dyn FrictionLaw,
    amplitudes: &[f64],
    opts: &HysteresisOptions,
) -> Result<Vec<HysteresisLoop>, HysteresisError> {
    let n = opts.steps_per_cycle;
    option(
        "steps_per_cycle",
        n as f64,
        "multiples of 4 in [8, 10^7]",
        n % 4 == 0 && (8..=10_000_000).contains(&n),
    )?;
    let c = opts.cycles;
    option(
        "cycles",
        c as f64,
        "[1, 10^6]",
        (1..=1_000_000).contains(&c),
    )?;
    option(
        "frequency",
        opts.frequency,
        "(0, inf) Hz",
        opts.frequency > 0.0,
    )?;
    if amplitudes.is_empty() {
        return Err(HysteresisError::OutOfRange {
            parameter: "amplitudes",
            value: f64::NAN,
            range: "at least one amplitude",
        });
    }
    for &a in amplitudes {
        option("amplitude", a, "(0, inf) m", a > 0.0)?;
    }
    compliant(law)?;
    let omega = 2.0 * std::f64::consts::PI * opts.frequency;
    let h = 1.0 / (opts.frequency * n as f64);
    let mut loops = Vec::with_capacity(amplitudes.len());
    for &amp in amplitudes {
        let mut l = compliant(law)?;
        let mut dissipation = Vec::with_capacity(c);
        let mut last_cycle = Vec::new();
        let mut breakaways = 0;
        let mut force = 0.0;
        for cycle in 0..c {
            let last = cycle + 1 == c;
            let mut sum = 0.0;
            for k in 0..=n {
                let phase = 2.0 * std::f64::consts::PI * (k % n) as f64 / n as f64;
                let x = amp * phase.sin();
                let v = amp * omega * phase.cos();
                if k > 0 {
                    let was = l.committed_state();
                    force = l.trial(&FrictionInput::displacement(x, v, h)).force;
                    l.commit();
                    if !was.is_slipping() && l.committed_state().is_slipping() {
                        breakaways += 1;
                    }
                }
                let weight = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                sum += weight * force * v;
                if last {
                    last_cycle.push([x, force]);
                }
            }
            dissipation.push(sum * h / 3.0);
        }
        let peak_force = last_cycle.iter().map(|p| p[1].abs()).fold(0.0, f64::max);
        loops.push(HysteresisLoop {
            amplitude: amp,
            dissipation,
            last_cycle,
            peak_force,
            breakaways,
        });
    }
    Ok(loops)
}

/// Drive `law` (a copy, from its virgin state) with the force history `force(t)` over
/// `[0, t_end]` in `steps` equal steps, solving each step for the slip that carries the
/// force (safeguarded Newton on the law's consistent tangent). Returns
/// `[t, slip, force]` at every step, `t = 0` included.
pub fn force_controlled(
    law: &dyn FrictionLaw,
    force: &dyn Fn(f64) -> f64,
    t_end: f64,
    steps: usize,
) -> Result<Vec<[f64; 3]>, HysteresisError> {
    option("t_end", t_end, "(0, inf) s", t_end > 0.0)?;
    option(
        "steps",
        steps as f64,
        "[1, 10^8]",
        (1..=100_000_000).contains(&steps),
    )?;
    let mut l = compliant(law)?;
    let k0 = match l.presliding() {
        Presliding::Compliant { stiffness } => stiffness,
        Presliding::Rigid => f64::INFINITY,
    };
    let h = t_end / steps as f64;
    let mut out = Vec::with_capacity(steps + 1);
    out.push([0.0, 0.0, l.committed_force().unwrap_or(0.0)]);
    for j in 1..=steps {
        let t = j as f64 * h;
        let target = force(t);
        let x0 = l.committed_slip().unwrap_or(0.0);
        let tol = 1e-12 * target.abs().max(l.static_limit());
        let x =
            solve_slip(l.as_mut(), target, x0, h, k0, tol).ok_or(HysteresisError::Unreachable {
                law: l.name(),
                force: target,
                time: t,
            })?;
        let f = l.trial(&FrictionInput::displacement(x, 0.0, h)).force;
        l.commit();
        out.push([t, x, f]);
    }
    Ok(out)
}

/// The slip at which the law's trial force over a step `h` from `x0` is `target`.
fn solve_slip(
    law: &mut dyn FrictionLaw,
    target: f64,
    x0: f64,
    h: f64,
    k0: f64,
    tol: f64,
) -> Option<f64> {
    let r0 = law.trial(&FrictionInput::displacement(x0, 0.0, h)).force - target;
    let eval = |x: f64| {
        let o = law.trial(&FrictionInput::displacement(x, 0.0, h));
        (o.force - target, o.stiffness, o.state.direction())
    };
    increasing_root(eval, x0, r0.abs() / k0, tol).map(|(x, _)| x)
}
