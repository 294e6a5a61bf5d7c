//! Friction laws through the quasi-static phases of the multi-rate driver.
//!
//! The quasi-static model holds every joint at an anchor slip; a rigid law's holding force
//! at that slip is what the law decides on. A compliant law (presliding) is a nonlinear
//! spring instead: its slip is where the structure's holding force, affine in the slip
//! (`H(s) = H(s0) - g (s - s0)`, `g` the structure's stiffness seen by the joint), equals
//! the law's force `F(s)`. Each evaluation solves that equilibrium with the law's trial
//! from its committed state (the first root along the loading direction, so a force drop
//! at breakaway is never stepped over), and the driver commits the trial at every accepted
//! quasi-static step: the law's state (microslip memory, bristles) evolves through the
//! phase. Breakaway is the law's decision: its trial regime or its event function.

use crate::friction::{increasing_root, FrictionInput, FrictionLaw, Presliding};
use crate::scene::CreakWorld;

use super::quasi_static::QuasiStatic;
use super::DriverError;

/// A compliant joint carried by the quasi-static phase.
#[derive(Clone, Debug)]
struct Carried {
    /// Index of the joint in the scene.
    joint: usize,
    law: Box<dyn FrictionLaw>,
    /// The scene's slip at the law's zero (`initial_slip`, m).
    initial: f64,
    /// Presliding stiffness (N/m).
    rest: f64,
    /// Trial at the last evaluation: slipping, and the event function there.
    slipping: bool,
    event: f64,
}

/// The compliant joints of a scene through a quasi-static phase (empty when every law is
/// rigid: then nothing here runs and the driver's numbers are those of the rigid path).
#[derive(Clone, Debug, Default)]
pub(crate) struct CompliantJoints {
    carried: Vec<Carried>,
    /// Time of the laws' committed state (s).
    t_commit: f64,
}

impl CompliantJoints {
    /// The compliant laws of `world`'s joints in their committed state at `t`.
    pub(crate) fn from_world(world: &CreakWorld, t: f64) -> Self {
        let carried = world
            .joints()
            .iter()
            .enumerate()
            .filter_map(|(k, (_, j))| match j.law().presliding() {
                Presliding::Compliant { stiffness } => Some(Carried {
                    joint: k,
                    law: j.law().boxed_clone(),
                    initial: world.model().joints()[k].initial_slip,
                    rest: stiffness,
                    slipping: false,
                    event: f64::INFINITY,
                }),
                Presliding::Rigid => None,
            })
            .collect();
        Self {
            carried,
            t_commit: t,
        }
    }

    /// Time of the laws' committed state (s): a window must not start before it.
    pub(crate) fn committed_at(&self) -> f64 {
        self.t_commit
    }

    /// `true` when every law is rigid.
    pub(crate) fn is_empty(&self) -> bool {
        self.carried.is_empty()
    }

    /// Solve the compliant joints' slips at time `t` for the channel temperatures
    /// `delta_t` (Gauss-Seidel over the joints, each a scalar equilibrium), writing them
    /// into `slips` (the rigid joints' anchors stay). Leaves each law's trial there.
    pub(crate) fn equilibrium(
        &mut self,
        qs: &QuasiStatic,
        delta_t: &[f64],
        slips: &mut [f64],
        t: f64,
    ) -> Result<(), DriverError> {
        let dt = (t - self.t_commit).max(0.0);
        let mut forces = Vec::new();
        for sweep in 0..50 {
            let mut moved: f64 = 0.0;
            for c in &mut self.carried {
                let j = c.joint;
                let s0 = slips[j];
                qs.joint_forces(&qs.solve(delta_t, slips), slips, &mut forces);
                let h0 = forces[j];
                slips[j] = s0 + 1.0;
                qs.joint_forces(&qs.solve(delta_t, slips), slips, &mut forces);
                let g = h0 - forces[j];
                slips[j] = s0;
                if !(g.is_finite() && g > 0.0) {
                    return Err(DriverError::Input {
                        message: format!(
                            "friction joint {j}: the structure does not hold the joint's slip \
                             (stiffness {g:e} N/m); use --integrator fixed"
                        ),
                    });
                }
                // The scene's slip at which the structure's holding force vanishes, in the
                // law's coordinate, and the compliance: x + gamma F(x) = x_lin.
                let x_lin = s0 + h0 / g - c.initial;
                let gamma = 1.0 / g;
                let x0 = c.law.committed_slip().unwrap_or(0.0);
                let scale = c.law.static_limit() / c.rest;
                let law = &mut c.law;
                let mut eval = |x: f64| {
                    let o = law.trial(&FrictionInput::displacement(x, 0.0, dt));
                    (
                        x - x_lin + gamma * o.force,
                        1.0 + gamma * o.stiffness,
                        o.state.direction(),
                    )
                };
                let tol = 1e-13 * (x_lin.abs() + scale);
                let r0 = eval(x0).0;
                let first = r0.abs() / (1.0 + gamma * c.rest);
                let (x, _) = increasing_root(&mut eval, x0, first, tol).ok_or_else(|| {
                    DriverError::Input {
                        message: format!(
                            "friction joint {j}: no slip balances the `{}` law's force at t = {t} s",
                            c.law.name()
                        ),
                    }
                })?;
                let input = FrictionInput::displacement(x, 0.0, dt);
                let out = c.law.trial(&input);
                c.slipping = out.state.is_slipping();
                c.event = c.law.event_function(&input);
                let s = x + c.initial;
                moved = moved.max((s - s0).abs() / (s.abs() + scale));
                slips[j] = s;
            }
            if self.carried.len() == 1 || (sweep > 0 && moved <= 1e-13) {
                break;
            }
        }
        Ok(())
    }

    /// Whether a law, at its last trial, breaks away: its regime turns to gross slip or its
    /// event function has crossed zero. A law without a kinetic drop (`Fk = Fs`: a yield
    /// at constant force, no stored energy released) yields inside the quasi-static phase
    /// instead: no window opens for it.
    pub(crate) fn breaks_away(&self) -> bool {
        self.carried.iter().any(|c| {
            let drop = c.law.kinetic_limit() < c.law.static_limit();
            let was = c.law.committed_state().is_slipping();
            drop && !was && (c.slipping || c.event <= 0.0)
        })
    }

    /// Commit the laws' trials (the state at the last evaluation, at time `t`).
    pub(crate) fn commit(&mut self, t: f64) {
        for c in &mut self.carried {
            c.law.commit();
        }
        self.t_commit = t;
    }

    /// Give the scene's joints the laws' committed state (ending a yield carried
    /// quasi-statically: the window starts stuck).
    pub(crate) fn push(&self, world: &mut CreakWorld) {
        for c in &self.carried {
            let mut law = c.law.boxed_clone();
            if law.committed_state().is_slipping() {
                law.set_committed_state(crate::friction::StickSlip::Stick);
            }
            world.set_joint_law(c.joint, law);
        }
    }
}
