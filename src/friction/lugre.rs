//! The LuGre friction law (bristle model with Stribeck velocity weakening).

use super::compliant::{CompliantLaw, Memory, Track};
use super::law::{FrictionInput, FrictionOutput, StickSlip};
use super::{check, FrictionError};

/// LuGre's internal state.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct State {
    /// Slip, force, branch; gross slip while the bristles relax (`sigma0 d z > g(v)`).
    track: Track,
    /// Mean bristle deflection `z` (m).
    z: f64,
}

/// The bristle update of one trial and its derivatives.
struct Step {
    z: f64,
    force: f64,
    g: f64,
    dir: f64,
    /// The velocity the step used.
    v: f64,
    stiffness: f64,
    damping: f64,
}

/// LuGre: `dz/dt = v - sigma0 |v| z / g(v)`, `g(v) = Fc + (Fs - Fc) exp(-(v/vs)^2)`,
/// `F = sigma0 z + sigma1 dz/dt + sigma2 v`.
///
/// A trial moves the slip by `dx` at the velocity `v` ([`FrictionInput::step_velocity`]);
/// at constant `v` the bristle equation is linear in the slip,
/// `dz/dx = 1 - sigma0 sgn(v) z / g(v)`, and is integrated exactly:
/// `z1 = z_ss + (z0 - z_ss) exp(-sigma0 |dx| / g(v))`, `z_ss = sgn(dx) g(v) / sigma0`.
/// A driven history with varying velocity is therefore integrated at the mean velocity
/// of each step (second order in the step).
///
/// Regimes: `Stick` (presliding, and creep: sliding slower than `vs`) while the bristles
/// load, `sigma0 d z <= g(v)` for the motion direction `d`, or the slip is slower than
/// the Stribeck velocity. Gross slip ([`StickSlip::SlipPositive`]/`SlipNegative`) starts
/// where the bristles relax, `sigma0 d z > g(v)`, *and* `|v| > vs`: sliding at a
/// velocity where the Stribeck weakening has taken hold (`g(vs) = Fc + (Fs - Fc) / e`),
/// which is what releases the stored energy (a creak). It lasts, in the same direction,
/// until the bristles load again *and* the slip is slower than `vs`, so steady sliding
/// faster than `vs` stays a slip. A reversal or an arrest ends it. Steady sliding
/// slower than `vs` is creep, not a slip: it sits on the bristle boundary
/// (`dz/dt = 0`, `sigma0 z = g(v)`), where the bristle force is known to a few ulp of
/// `g`, and the slightest ringing of the velocity moves it across; the velocity
/// condition keeps both from being taken for breakaways. Event function (N), `z` and `v`
/// at the input: stuck, `max(g(v) - sigma0 d z, Fs (vs - |v|) / vs)`; slipping,
/// `max(sigma0 d z - g(v), Fs (|v| - vs) / vs)`.
/// Reversal function: `branch * velocity`.
#[derive(Clone, Debug, PartialEq)]
pub struct LuGre {
    fs: f64,
    fc: f64,
    sigma0: f64,
    sigma1: f64,
    sigma2: f64,
    vs: f64,
    mem: Memory<State>,
}

impl LuGre {
    /// LuGre with static and Coulomb levels `fs >= fc > 0` (N), bristle stiffness
    /// `sigma0 > 0` (N/m), bristle damping `sigma1 >= 0` (N s/m), viscous coefficient
    /// `sigma2 >= 0` (N s/m) and Stribeck velocity `vs > 0` (m/s).
    pub fn new(
        fs: f64,
        fc: f64,
        sigma0: f64,
        sigma1: f64,
        sigma2: f64,
        vs: f64,
    ) -> Result<Self, FrictionError> {
        check("fs", fs, "(0, inf) N", |v| v > 0.0)?;
        check("fc", fc, "(0, fs] N", |v| v > 0.0 && v <= fs)?;
        check("sigma0", sigma0, "(0, inf) N/m", |v| v > 0.0)?;
        check("sigma1", sigma1, "[0, inf) N s/m", |v| v >= 0.0)?;
        check("sigma2", sigma2, "[0, inf) N s/m", |v| v >= 0.0)?;
        check("vs", vs, "(0, inf) m/s", |v| v > 0.0)?;
        Ok(Self {
            fs,
            fc,
            sigma0,
            sigma1,
            sigma2,
            vs,
            mem: Memory::new(State::default()),
        })
    }

    /// The Stribeck curve's friction level `g(v)` (N).
    pub fn g(&self, v: f64) -> f64 {
        self.fc + (self.fs - self.fc) * (-(v / self.vs).powi(2)).exp()
    }

    /// `dg/dv` (N s/m).
    fn g_prime(&self, v: f64) -> f64 {
        -2.0 * v / (self.vs * self.vs) * (self.fs - self.fc) * (-(v / self.vs).powi(2)).exp()
    }

    /// Steady sliding force at velocity `v`: `g(v) sgn(v) + sigma2 v` (N).
    pub fn steady_force(&self, v: f64) -> f64 {
        let s = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.g(v) * s + self.sigma2 * v
    }

    /// Positive where a trial ends in gross slip (N): from stick, the smaller of the
    /// bristle force beyond `g(v)` and `Fs (|v| - vs) / vs` (breakaway: the bristles relax
    /// while sliding faster than `vs`); while slipping on in the same direction, the
    /// larger of the two, so the slip lasts until the bristles load again *and* the slip
    /// has slowed below the Stribeck velocity.
    fn slip_margin(&self, st: &Step) -> f64 {
        let c = self.mem.committed.track;
        let bristle = self.sigma0 * st.dir * st.z - st.g;
        if st.dir == 0.0 {
            return -st.g;
        }
        let fast = self.fs * (st.v.abs() - self.vs) / self.vs;
        if c.regime.is_slipping() && st.dir == c.branch {
            bristle.max(fast)
        } else {
            bristle.min(fast)
        }
    }

    fn step(&self, input: &FrictionInput) -> Step {
        let c = self.mem.committed;
        let (dx, v) = (input.slip - c.track.slip, input.step_velocity(c.track.slip));
        let motion = input.motion(c.track.slip);
        // Direction of the derivatives at rest: the branch, or forward when virgin.
        let dir = if motion != 0.0 {
            motion
        } else if c.track.branch != 0.0 {
            c.track.branch
        } else {
            1.0
        };
        let (s0, s1) = (self.sigma0, self.sigma1);
        let g = self.g(v);
        let dv = if input.dt > 0.0 { 1.0 / input.dt } else { 0.0 };
        let gd = self.g_prime(v) * dv;
        let a = dx.abs();
        let zss = dir * g / s0;
        let e = (-s0 * a / g).exp();
        let z = if dx == 0.0 {
            c.z
        } else {
            zss + (c.z - zss) * e
        };
        // d z / d dx at fixed dt (the velocity moves with dx when dt > 0).
        let de = e * (-s0 * dir / g + s0 * a * gd / (g * g));
        let dz = dir * gd / s0 * (1.0 - e) + (c.z - zss) * de;
        let sv = if v != 0.0 { v.signum() } else { dir };
        let zdot = v - s0 * v.abs() * z / g;
        let dzdot = dv - s0 * (sv * dv * z / g + v.abs() * dz / g - v.abs() * z * gd / (g * g));
        let force = s0 * z + s1 * zdot + self.sigma2 * v;
        let damping = s1 * (1.0 - s0 * sv * z / g + s0 * v.abs() * z * self.g_prime(v) / (g * g))
            + self.sigma2;
        Step {
            z,
            force,
            g,
            dir: motion,
            v,
            stiffness: s0 * dz + s1 * dzdot + self.sigma2 * dv,
            damping,
        }
    }
}

impl CompliantLaw for LuGre {
    type State = State;

    fn memory(&self) -> &Memory<State> {
        &self.mem
    }

    fn memory_mut(&mut self) -> &mut Memory<State> {
        &mut self.mem
    }

    fn respond(&self, input: &FrictionInput) -> (State, FrictionOutput) {
        let st = self.step(input);
        let slipping = self.slip_margin(&st) > 0.0;
        let branch = if st.dir != 0.0 {
            st.dir
        } else {
            self.mem.committed.track.branch
        };
        let track = Track {
            slip: input.slip,
            force: st.force,
            branch,
            regime: StickSlip::gross(slipping, st.dir),
        };
        let out = FrictionOutput {
            state: track.regime,
            force: st.force,
            stiffness: st.stiffness,
            damping: st.damping,
        };
        (State { track, z: st.z }, out)
    }

    fn track(state: &State) -> Track {
        state.track
    }

    fn with_regime(&self, state: &State, regime: StickSlip) -> State {
        let mut s = *state;
        s.track.regime = regime;
        if regime.is_slipping() {
            s.track.branch = regime.direction();
        }
        s
    }

    fn virgin(&self) -> State {
        State::default()
    }

    fn limits(&self) -> (f64, f64) {
        (self.fs, self.fc)
    }

    fn rest_stiffness(&self) -> f64 {
        self.sigma0
    }

    fn regime_event(&self, input: &FrictionInput) -> f64 {
        let st = self.step(input);
        if self.mem.committed.track.regime.is_slipping() {
            self.slip_margin(&st)
        } else {
            -self.slip_margin(&st)
        }
    }

    fn law_name(&self) -> &'static str {
        "lugre"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::FrictionLaw;

    fn law() -> LuGre {
        LuGre::new(1.5, 1.0, 1e5, 300.0, 0.4, 1e-3).unwrap()
    }

    #[test]
    fn stiffness_is_the_derivative_of_the_trial_force() {
        for (dt, v) in [(1e-3, 0.0), (0.0, 2e-3), (1e-2, 0.0)] {
            let mut l = law();
            for k in 1..=20 {
                l.trial(&FrictionInput::displacement(k as f64 * 1e-6, 1e-3, 1e-3));
                l.commit();
            }
            let x0 = l.committed_slip().unwrap();
            let at = |l: &mut LuGre, dx: f64| l.trial(&FrictionInput::displacement(x0 + dx, v, dt));
            let dx = 3e-7;
            let h = 1e-12;
            let out = at(&mut l, dx);
            let fd = (at(&mut l, dx + h).force - at(&mut l, dx - h).force) / (2.0 * h);
            assert!(
                (out.stiffness - fd).abs() < 1e-5 * fd.abs().max(1e3),
                "dt {dt}: {} vs {fd}",
                out.stiffness
            );
        }
    }

    #[test]
    fn breakaway_needs_velocity_weakening() {
        // Load slowly to near the static level, then jump to a fast velocity: g falls
        // below the bristle force and the law slips.
        let mut l = law();
        let mut x = 0.0;
        for _ in 0..2000 {
            x += 1e-7;
            l.trial(&FrictionInput::displacement(x, 0.0, 1.0));
            l.commit();
        }
        assert_eq!(l.committed_state(), StickSlip::Stick);
        let fast = FrictionInput::displacement(x + 1e-6, 0.0, 1e-4);
        assert!(l.event_function(&fast) < 0.0);
        assert_eq!(l.trial(&fast).state, StickSlip::SlipPositive);
        // Without weakening (Fc = Fs) the same history never slips.
        let mut flat = LuGre::new(1.5, 1.5, 1e5, 300.0, 0.4, 1e-3).unwrap();
        let mut x = 0.0;
        for _ in 0..2000 {
            x += 1e-7;
            flat.trial(&FrictionInput::displacement(x, 0.0, 1.0));
            flat.commit();
        }
        assert_eq!(flat.trial(&fast).state, StickSlip::Stick);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(LuGre::new(1.0, 1.5, 1.0, 0.0, 0.0, 1.0).is_err());
        assert!(LuGre::new(1.0, 0.5, 0.0, 0.0, 0.0, 1.0).is_err());
        assert!(LuGre::new(1.0, 0.5, 1.0, -1.0, 0.0, 1.0).is_err());
        assert!(LuGre::new(1.0, 0.5, 1.0, 0.0, -1.0, 1.0).is_err());
        assert!(LuGre::new(1.0, 0.5, 1.0, 0.0, 0.0, 0.0).is_err());
    }
}
