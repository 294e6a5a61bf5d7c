//! Dynamic relaxation of a scene to static equilibrium (a scene whose bodies rotate has no
//! three-DOF quasi-static model to place it with).

use rapier3d_f64::prelude::Vector;

use super::world::CreakWorld;
use super::SceneError;

impl CreakWorld {
    /// Bring the scene to static equilibrium under the temperature changes `delta_t`
    /// (pretension and thermal loads) by kinetic damping (dynamic relaxation): undamped
    /// steps, every body's velocity zeroed whenever the total kinetic energy passes a
    /// peak, until a peak falls below `tolerance` times the stored energy (or after
    /// `max_steps`). Every seat is held stuck on its anchors meanwhile (it carries
    /// whatever moment the load gives it, as `fe` holds a seat stuck from the reference
    /// state). Then the velocities are zeroed and the clock and the energy ledger start
    /// again: the run starts at `t = 0` from the relaxed state. Axial friction joints are
    /// not held (they follow their laws during the relaxation; the events of those steps
    /// are kept). Returns the steps taken and the last kinetic-energy peak over the stored
    /// energy.
    pub fn relax(
        &mut self,
        delta_t: &[f64],
        max_steps: u64,
        tolerance: f64,
    ) -> Result<(u64, f64), SceneError> {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(SceneError::OutOfRange {
                parameter: "relax.tolerance".into(),
                value: tolerance,
                range: "(0, inf)",
            });
        }
        for s in self.creak.seats_mut().as_mut_slice() {
            s.set_held(true);
        }
        let result = self.kinetic_damping(delta_t, max_steps, tolerance);
        for s in self.creak.seats_mut().as_mut_slice() {
            s.set_held(false);
        }
        let done = result?;
        self.zero_velocities();
        self.creak.restart(&self.bodies, &self.impulse_joints);
        Ok(done)
    }

    fn kinetic_damping(
        &mut self,
        delta_t: &[f64],
        max_steps: u64,
        tolerance: f64,
    ) -> Result<(u64, f64), SceneError> {
        let mut last = 0.0;
        let mut peak = f64::INFINITY;
        let mut rising = false;
        for k in 0..max_steps {
            self.step(delta_t)?;
            let e = self.energy().kinetic;
            if e < last && rising {
                // Just past a peak: remove the kinetic energy.
                peak = last / self.energy().stored.abs().max(1e-300);
                self.zero_velocities();
                if peak < tolerance {
                    return Ok((k + 1, peak));
                }
                last = 0.0;
                rising = false;
                continue;
            }
            rising = e > last;
            last = e;
        }
        Ok((max_steps, peak))
    }

    fn zero_velocities(&mut self) {
        for (_, b) in self.bodies.iter_mut() {
            if b.is_dynamic() {
                b.set_linvel(Vector::ZERO, false);
                b.set_angvel(Vector::ZERO, false);
            }
        }
    }
}
