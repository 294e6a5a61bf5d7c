//! Time step, solver iterations and assembly mode of a scene.

use super::error::{positive, range};
use super::SceneError;

/// How the scene is assembled from rapier joints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AssemblyMode {
    /// A spanning tree of multibody joints rooted at the ground (one multibody), with the
    /// loop-closing members and every friction joint as impulse joints. Tree springs are
    /// solved exactly (stiff/light scenes and `omega h >> 1` stay accurate), but every
    /// loop-closing joint is a dense generic constraint: measured 11 ms per step on the
    /// 9-bay box truss. For small scenes and quasi-static runs at large `dt`.
    MultibodyTree,
    /// Every member, suspension and friction joint is an impulse joint (the default):
    /// measured 0.13 ms per step on the 9-bay box truss; needs `omega h <~ 1` for the PGS
    /// to converge.
    #[default]
    ImpulseOnly,
}

/// Time step and solver settings of a scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    /// Step length (s).
    pub dt: f64,
    /// rapier substeps per step (`num_solver_iterations`).
    pub substeps: usize,
    /// PGS iterations per substep (`num_internal_pgs_iterations`); four or more keep a
    /// friction row holding.
    pub pgs_iterations: usize,
    /// Stabilisation (unbiased) iterations per substep.
    pub stabilization_iterations: usize,
    /// How the scene is assembled.
    pub assembly: AssemblyMode,
}

impl Default for SolverSettings {
    /// `dt = 1e-4 s`, 4 substeps, 4 PGS iterations, 1 stabilisation iteration, impulse joints only.
    fn default() -> Self {
        Self {
            dt: 1e-4,
            substeps: 4,
            pgs_iterations: 4,
            stabilization_iterations: 1,
            assembly: AssemblyMode::ImpulseOnly,
        }
    }
}

impl SolverSettings {
    /// The substep length `dt / substeps` (s): the `h` of `omega h`.
    pub fn substep_dt(&self) -> f64 {
        self.dt / self.substeps as f64
    }

    /// Check the ranges: `dt` in `(0, 1]` s, 1 to 64 substeps, 1 to 1000 PGS iterations.
    pub fn validate(&self) -> Result<(), SceneError> {
        positive("solver.dt", self.dt)?;
        if self.dt > 1.0 {
            return Err(range("solver.dt", self.dt, "(0, 1] s"));
        }
        if !(1..=64).contains(&self.substeps) {
            return Err(range("solver.substeps", self.substeps as f64, "1 to 64"));
        }
        if !(1..=1000).contains(&self.pgs_iterations) {
            let n = self.pgs_iterations as f64;
            return Err(range("solver.pgs_iterations", n, "1 to 1000"));
        }
        Ok(())
    }
}
