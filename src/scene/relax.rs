//! Dynamic relaxation of a scene to static equilibrium (a scene whose bodies rotate has no
//! three-DOF quasi-static model to place it with).

use rapier3d_f64::prelude::Vector;

use super::world::CreakWorld;
use super::SceneError;

impl CreakWorld {
    /// Bring the scene to static equilibrium under the temperature changes `delta_t`
    /// (pretension and thermal loads) by `steps` damped steps, every seat held stuck on its
    /// anchors (it carries whatever moment the load gives it, as `fe` holds a seat stuck
    /// from the reference state), then remove the damping and the velocities and start
    /// the clock and the energy ledger again: the run starts at `t = 0` from the relaxed
    /// state. `damping` is a mass-proportional rate (1/s, rapier's body damping: a mode
    /// decays at `damping / 2` while `omega > damping / 2`, at `omega^2 / damping` below).
    /// Axial friction joints are not held (they follow their laws during the relaxation;
    /// the events of those steps are kept).
    pub fn relax(&mut self, delta_t: &[f64], steps: u64, damping: f64) -> Result<(), SceneError> {
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(SceneError::OutOfRange {
                parameter: "relax.damping".into(),
                value: damping,
                range: "[0, inf) 1/s",
            });
        }
        self.set_body_damping(damping);
        for s in self.creak.seats_mut().as_mut_slice() {
            s.set_held(true);
        }
        let mut result = Ok(());
        for _ in 0..steps {
            result = self.step(delta_t);
            if result.is_err() {
                break;
            }
        }
        self.set_body_damping(0.0);
        for s in self.creak.seats_mut().as_mut_slice() {
            s.set_held(false);
        }
        result?;
        for (_, b) in self.bodies.iter_mut() {
            if b.is_dynamic() {
                b.set_linvel(Vector::ZERO, false);
                b.set_angvel(Vector::ZERO, false);
            }
        }
        self.creak.restart(&self.bodies, &self.impulse_joints);
        Ok(())
    }

    fn set_body_damping(&mut self, damping: f64) {
        for (_, b) in self.bodies.iter_mut() {
            if b.is_dynamic() {
                b.set_linear_damping(damping);
                b.set_angular_damping(damping);
            }
        }
    }
}
