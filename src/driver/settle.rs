//! [`CreakWorld::settle`]: start a scene in static equilibrium instead of at its
//! reference state.

use crate::scene::{CreakWorld, JointRow};

use super::quasi_static::QuasiStatic;
use super::DriverError;

impl CreakWorld {
    /// Place the scene at rest in static equilibrium under the temperature changes
    /// `delta_t` (K per channel, from the stress-free reference; zeros: the reference
    /// temperature) at the current time, every friction joint stuck at its current anchor
    /// (its initial offset before the first step) holding the interface force the
    /// quasi-static model gives it, and the cables' taut set consistent with the
    /// temperatures.
    ///
    /// A world fresh from [`CreakWorld::new`] is at the reference geometry with every
    /// member and cable at its rest length *at the reference*: the cable pretensions and
    /// the joints' initial offsets then load it at once on the first step, which rings
    /// the structure and can slip a joint within the first millisecond. Call `settle`
    /// once before stepping (what `creak run` does):
    ///
    /// ```no_run
    /// use thermal_creak::scene::{scene_from_structure, CreakWorld, SolverSettings};
    ///
    /// let structure = thermal_creak::urdf::load_file("urdf/mode.urdf")?;
    /// let scene = scene_from_structure(&structure, SolverSettings::default())?;
    /// let mut world = CreakWorld::new(&scene.model)?;
    /// let delta_t = vec![0.0; scene.model.channels()];
    /// world.settle(&delta_t)?;
    /// for _ in 0..100 {
    ///     world.step(&delta_t)?;
    /// }
    /// assert!(world.events().is_empty());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// Only for the impulse-only assembly (a multibody tree positions its links through
    /// the tree: [`crate::scene::SceneError::BadTopology`]); not while a joint slips.
    pub fn settle(&mut self, delta_t: &[f64]) -> Result<(), DriverError> {
        let model = self.model();
        if delta_t.len() != model.channels() {
            return Err(crate::scene::SceneError::TemperatureChannels {
                expected: model.channels(),
                got: delta_t.len(),
            }
            .into());
        }
        let mut qs = QuasiStatic::new(model)?;
        let slips: Vec<f64> = self
            .joints()
            .iter()
            .map(|(_, j)| match j.row() {
                JointRow::Anchor { slip } => slip,
                _ => j.slip(),
            })
            .collect();
        qs.settle_cables(delta_t, &slips)?;
        let (u, forces) = qs.placement_and_forces(delta_t, &slips);
        let at_rest = vec![[0.0; 3]; model.nodes().len()];
        self.place_quasi_static(
            self.time(),
            delta_t,
            &qs.node_displacements(&u),
            &at_rest,
            &forces,
        )?;
        Ok(())
    }
}
