//! Energy bookkeeping of a scene: thermal work in, stored + kinetic + dissipated out.

/// Running energy balance of a scene (J).
///
/// * `thermal_work`: work done on the structure by moving the members' rest elongations
///   (`-integral N d(e_rest)`, exact for the step-wise moves the pipeline makes);
/// * `stored`: elastic energy of the members, suspensions and tangential interface springs;
/// * `kinetic`: `sum m v^2 / 2` of the node bodies;
/// * `friction`: work dissipated at the friction interfaces (`integral F d(dx)`);
/// * `damping`: work dissipated by member / suspension dampers.
///
/// [`EnergyLedger::residual`] is what is left: the integrator's own (numerical)
/// dissipation plus bookkeeping error. It is small when `omega h` is small.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EnergyLedger {
    /// Cumulative thermal work (J).
    pub thermal_work: f64,
    /// Stored elastic energy now (J).
    pub stored: f64,
    /// Kinetic energy now (J).
    pub kinetic: f64,
    /// Cumulative friction dissipation (J).
    pub friction: f64,
    /// Cumulative viscous dissipation (J).
    pub damping: f64,
    /// Stored + kinetic energy at the start (J).
    pub initial: f64,
}

impl EnergyLedger {
    /// Total dissipated energy (J).
    pub fn dissipated(&self) -> f64 {
        self.friction + self.damping
    }

    /// `thermal_work - (stored + kinetic - initial) - dissipated` (J).
    pub fn residual(&self) -> f64 {
        self.thermal_work - (self.stored + self.kinetic - self.initial) - self.dissipated()
    }
}
