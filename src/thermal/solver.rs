//! Implicit integration of the lumped network (backward Euler or variable-step BDF2, with
//! Newton iterations on the radiation terms).

use nalgebra::DVector;

use super::conduction::Conduction;

use super::environment::{Environment, InitialState, Target};
use super::history::History;
use super::network::ThermalNetwork;
use super::solution::ThermalSolution;
use super::{ThermalError, CELSIUS_OFFSET, STEFAN_BOLTZMANN};

/// The implicit scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scheme {
    /// First order, L-stable.
    BackwardEuler,
    /// Second order variable-step BDF (restarted with a backward-Euler step after every
    /// breakpoint of the loads), L-stable.
    Bdf2,
}

impl std::str::FromStr for Scheme {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "backward_euler" | "be" => Ok(Scheme::BackwardEuler),
            "bdf2" => Ok(Scheme::Bdf2),
            other => Err(format!(
                "unknown scheme `{other}` (expected `bdf2` or `backward_euler`)"
            )),
        }
    }
}

/// The integrator of a network in an environment: the environment's terms resolved per
/// node once, then stepped.
#[derive(Debug)]
pub struct ThermalSolver<'a> {
    network: &'a ThermalNetwork,
    env: &'a Environment,
    capacity: DVector<f64>,
    /// Exchanging surface per node (m^2).
    surface: Vec<f64>,
    /// Absorbed solar power in full sun per node (W).
    solar_full: Vec<f64>,
    /// Position of each node between the bottom (0) and the top (1) of the radiation
    /// gradient's axis.
    sink_height: Vec<f64>,
    /// Heaters resolved to node lists.
    heaters: Vec<(Vec<usize>, &'a History)>,
    /// Conduction Laplacian (W/K), symmetric positive semi-definite, in skyline storage.
    laplacian: Conduction,
    dt: f64,
    scheme: Scheme,
}

/// Newton tolerance on the temperature update (K).
const NEWTON_TOL: f64 = 1e-10;
const NEWTON_MAX: usize = 30;

impl<'a> ThermalSolver<'a> {
    /// Resolve `env` on `network`; the step and scheme come from the environment's
    /// `[solver]` settings (see [`ThermalSolver::with_step`]).
    pub fn new(network: &'a ThermalNetwork, env: &'a Environment) -> Result<Self, ThermalError> {
        let nodes = network.nodes();
        let n = nodes.len();
        let capacity = DVector::from_iterator(n, nodes.iter().map(|x| x.capacity));
        let surface: Vec<f64> = nodes.iter().map(|x| x.geometry.surface_area()).collect();
        let solar_full = match &env.solar {
            Some(s) => nodes
                .iter()
                .map(|x| {
                    x.absorptivity
                        * s.flux
                        * x.sunlit_fraction
                        * x.geometry.projected_area(&s.direction)
                })
                .collect(),
            None => vec![0.0; n],
        };
        let sink_height = match env.radiation.as_ref().and_then(|r| r.gradient.as_ref()) {
            Some((axis, _)) if n > 0 => {
                let s: Vec<f64> = nodes.iter().map(|x| x.position.dot(axis)).collect();
                let lo = s.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let span = hi - lo;
                s.iter()
                    .map(|v| if span > 0.0 { (v - lo) / span } else { 0.0 })
                    .collect()
            }
            _ => vec![0.0; n],
        };
        let mut heaters = Vec::new();
        for (i, h) in env.heaters.iter().enumerate() {
            let (idx, name) = match &h.target {
                Target::Group(g) => (network.group_indices(g), g),
                Target::Node(name) => (network.node_index(name).into_iter().collect(), name),
            };
            if idx.is_empty() {
                return Err(ThermalError::UnknownTarget {
                    path: env.path.clone(),
                    key: format!("heaters[{i}].target"),
                    target: name.clone(),
                });
            }
            heaters.push((idx, &h.power_w));
        }
        let laplacian = Conduction::new(n, network.conductances().iter().map(|c| (c.a, c.b, c.g)));
        Ok(Self {
            network,
            env,
            capacity,
            surface,
            solar_full,
            sink_height,
            heaters,
            laplacian,
            dt: env.solver.dt,
            scheme: env.solver.scheme,
        })
    }

    /// Override the largest step (s) and the scheme.
    #[must_use]
    pub fn with_step(mut self, dt: f64, scheme: Scheme) -> Self {
        self.dt = dt;
        self.scheme = scheme;
        self
    }

    /// The network being solved.
    pub fn network(&self) -> &ThermalNetwork {
        self.network
    }

    /// Net heat flow into each node `Q(T, t)` (W) and the diagonal of `-dQ/dT` from the
    /// environment terms (W/K); conduction is added separately through the Laplacian.
    fn environment_flow(
        &self,
        t: f64,
        temps: &DVector<f64>,
        q: &mut DVector<f64>,
        diag: &mut DVector<f64>,
    ) {
        let env = self.env;
        let nodes = self.network.nodes();
        let sun = env.solar.as_ref().map_or(0.0, |s| s.fraction(t));
        let air = env
            .convection
            .as_ref()
            .map(|c| (c.h, c.air_c.value(t) + CELSIUS_OFFSET));
        let sink = env.radiation.as_ref().map(|r| {
            let bottom = r.sink_c.value(t) + CELSIUS_OFFSET;
            let top = r
                .gradient
                .as_ref()
                .map_or(bottom, |(_, h)| h.value(t) + CELSIUS_OFFSET);
            (bottom, top)
        });
        for i in 0..nodes.len() {
            let node = &nodes[i];
            let a = self.surface[i];
            let ti = temps[i];
            let mut qi = sun * self.solar_full[i];
            let mut di = 0.0;
            if let (Some(e), Some(s)) = (&env.earth, &env.solar) {
                qi += node.absorptivity * s.flux * e.albedo * e.view_factor * a * sun;
            }
            if let Some(e) = &env.earth {
                qi += node.emissivity * e.ir_flux * e.view_factor * a;
            }
            if let Some((h, t_air)) = air {
                qi += h * a * (t_air - ti);
                di += h * a;
            }
            if let Some((bottom, top)) = sink {
                let ts = (bottom + (top - bottom) * self.sink_height[i]).max(0.0);
                let k = node.emissivity * STEFAN_BOLTZMANN * a;
                qi += k * (ts.powi(4) - ti.powi(4));
                di += 4.0 * k * ti.powi(3);
            }
            q[i] = qi;
            diag[i] = di;
        }
        for (idx, power) in &self.heaters {
            let p = power.value(t);
            for &i in idx {
                q[i] += p;
            }
        }
    }

    /// Total heat flow `Q(T, t)` including conduction (W).
    pub fn heat_flow(&self, t: f64, temps: &[f64]) -> Vec<f64> {
        let n = temps.len();
        let temps = DVector::from_column_slice(temps);
        let mut q = DVector::zeros(n);
        let mut d = DVector::zeros(n);
        self.environment_flow(t, &temps, &mut q, &mut d);
        (q - self.laplacian.apply(&temps)).iter().copied().collect()
    }

    /// Solve `a C T - h Q(T, t) = rhs` for `T` by Newton from `guess`.
    fn implicit_solve(
        &self,
        t: f64,
        a: f64,
        h: f64,
        rhs: &DVector<f64>,
        guess: DVector<f64>,
    ) -> Result<DVector<f64>, ThermalError> {
        let n = rhs.len();
        let mut temps = guess;
        let mut q = DVector::zeros(n);
        let mut d = DVector::zeros(n);
        for _ in 0..NEWTON_MAX {
            self.environment_flow(t, &temps, &mut q, &mut d);
            let cond = self.laplacian.apply(&temps);
            // residual r = a C T - h (Q_env - L T) - rhs
            let r = self.capacity.component_mul(&temps) * a - (&q - cond) * h - rhs;
            let diag = DVector::from_fn(n, |i, _| a * self.capacity[i] + h * d[i]);
            let chol = self
                .laplacian
                .factor(h, &diag)
                .ok_or_else(|| ThermalError::Solve {
                    t,
                    message: "the implicit system is not positive definite".into(),
                })?;
            let delta = self.laplacian.solve(&chol, &r);
            // Guard the radiation terms against a Newton step through 0 K.
            let mut scale: f64 = 1.0;
            for i in 0..n {
                if delta[i] > 0.0 && temps[i] - delta[i] < 0.5 * temps[i] {
                    scale = scale.min(0.5 * temps[i] / delta[i]);
                }
            }
            temps -= delta.clone() * scale;
            let step = delta.amax() * scale;
            if !step.is_finite() || temps.iter().any(|x| !x.is_finite()) {
                return Err(ThermalError::Solve {
                    t,
                    message: "non-finite temperature in the Newton iteration".into(),
                });
            }
            if step < NEWTON_TOL * (1.0 + temps.amax()) {
                return Ok(temps);
            }
        }
        Err(ThermalError::Solve {
            t,
            message: format!("Newton did not converge in {NEWTON_MAX} iterations"),
        })
    }

    /// The initial temperatures (K): uniform, or the steady state of the `t = 0` environment.
    pub fn initial_temperatures(&self) -> Result<Vec<f64>, ThermalError> {
        let n = self.network.nodes().len();
        match self.env.initial {
            InitialState::Uniform(t) => Ok(vec![t; n]),
            InitialState::Steady => {
                if self.env.convection.is_none() && self.env.radiation.is_none() {
                    return Err(ThermalError::Solve {
                        t: 0.0,
                        message: "a steady initial state needs convection or radiation to fix the temperature level".into(),
                    });
                }
                // Steady state = backward Euler with an infinite step: solve -Q(T) = 0 by
                // pseudo-transient continuation (growing steps) for robustness.
                let mut temps = DVector::from_element(n, 250.0);
                let mut h = 1.0;
                for _ in 0..200 {
                    let rhs = self.capacity.component_mul(&temps);
                    let next = self.implicit_solve(0.0, 1.0, h, &rhs, temps.clone())?;
                    let change = (&next - &temps).amax();
                    temps = next;
                    if change < 1e-9 {
                        return Ok(temps.iter().copied().collect());
                    }
                    h *= 2.0;
                }
                Err(ThermalError::Solve {
                    t: 0.0,
                    message: "the steady initial state did not converge".into(),
                })
            }
        }
    }

    /// The step times from 0 to `t_end`: at most `dt` apart, landing on every breakpoint.
    /// Returns the times and, for each, whether the step into it must restart the
    /// multistep scheme (first step, or the first step after a breakpoint).
    fn step_times(&self, t_end: f64) -> Vec<(f64, bool)> {
        let mut marks: Vec<f64> = self.env.breakpoints();
        marks.retain(|&t| t < t_end);
        marks.push(t_end);
        let mut out = Vec::new();
        let mut t0 = 0.0;
        for &mark in &marks {
            let span = mark - t0;
            if span <= 0.0 {
                continue;
            }
            let k = (span / self.dt).ceil().max(1.0) as usize;
            for j in 1..=k {
                let t = if j == k {
                    mark
                } else {
                    t0 + span * j as f64 / k as f64
                };
                out.push((t, j == 1));
            }
            t0 = mark;
        }
        out
    }

    /// The steps and stored values `t_end` implies within [`crate::limits`]'s bounds
    /// (checked before anything is allocated).
    fn check_size(&self, t_end: f64) -> Result<(), ThermalError> {
        use crate::limits::{within, MAX_BREAKPOINTS, MAX_THERMAL_STEPS, MAX_THERMAL_VALUES};
        let range = |key: &str, value: f64, range: &'static str| ThermalError::OutOfRange {
            path: self.env.path.clone(),
            key: key.into(),
            value,
            range,
        };
        if !(t_end.is_finite() && t_end > 0.0) {
            return Err(range("t_end", t_end, "(0, inf) s"));
        }
        let breaks = self
            .env
            .breakpoints()
            .iter()
            .filter(|&&t| t < t_end)
            .count();
        if breaks > MAX_BREAKPOINTS {
            return Err(range(
                "breakpoints of the histories",
                breaks as f64,
                "at most 1e6 inside the run",
            ));
        }
        let steps = (t_end / self.dt).ceil() + breaks as f64;
        if !within(steps, MAX_THERMAL_STEPS) {
            return Err(range(
                "solver.dt",
                self.dt,
                "at least t_end / 1e7 (the thermal solver takes at most 1e7 steps)",
            ));
        }
        if !within(
            steps * self.network.nodes().len() as f64,
            MAX_THERMAL_VALUES,
        ) {
            return Err(range(
                "solver.dt",
                self.dt,
                "large enough that steps x nodes stays within 1e8 stored temperatures",
            ));
        }
        Ok(())
    }

    /// Integrate from the initial state over the environment's duration.
    pub fn solve(&self) -> Result<ThermalSolution, ThermalError> {
        self.solve_until(self.env.duration)
    }

    /// Integrate from the initial state to `t_end` (s).
    pub fn solve_until(&self, t_end: f64) -> Result<ThermalSolution, ThermalError> {
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(ThermalError::OutOfRange {
                path: self.env.path.clone(),
                key: "solver.dt".into(),
                value: self.dt,
                range: "(0, inf) s",
            });
        }
        self.check_size(t_end)?;
        let init = DVector::from_vec(self.initial_temperatures()?);
        let mut solution = ThermalSolution::new(self.network.nodes().len());
        let rate = |t: f64, temps: &DVector<f64>| -> Vec<f64> {
            let q = self.heat_flow(t, temps.as_slice());
            q.iter()
                .zip(self.capacity.iter())
                .map(|(q, c)| q / c)
                .collect()
        };
        solution.push(0.0, init.as_slice(), &rate(0.0, &init));
        let mut prev: Option<(f64, DVector<f64>)> = None; // (t_{n-1}, T_{n-1})
        let mut current = (0.0, init);
        for (t, restart) in self.step_times(t_end) {
            let h = t - current.0;
            let use_bdf2 = self.scheme == Scheme::Bdf2 && !restart && prev.is_some();
            let next = match (&prev, use_bdf2) {
                (Some((tp, tp_temps)), true) => {
                    // Variable-step BDF2 with w = h_n / h_{n-1}:
                    // (1+2w)/(1+w) T+ - (1+w) T + w^2/(1+w) T- = h Q(T+)
                    let w = h / (current.0 - tp);
                    let a = (1.0 + 2.0 * w) / (1.0 + w);
                    let rhs = self
                        .capacity
                        .component_mul(&(&current.1 * (1.0 + w) - tp_temps * (w * w / (1.0 + w))));
                    self.implicit_solve(t, a, h, &rhs, current.1.clone())?
                }
                _ => {
                    let rhs = self.capacity.component_mul(&current.1);
                    self.implicit_solve(t, 1.0, h, &rhs, current.1.clone())?
                }
            };
            solution.push(t, next.as_slice(), &rate(t, &next));
            prev = Some(std::mem::replace(&mut current, (t, next)));
        }
        Ok(solution)
    }
}
