//! Through-section temperature differences of frame members in the sun: the sunlit face
//! of a strut runs warmer than its shaded face, and a frame member bends with the
//! difference (`fe::ThermalLoad::gradients`, curvature `alpha dT / h`).
//!
//! The lumped network gives each member one (mean) temperature. The difference across it
//! comes from the first circumferential harmonic of the heat balance of its section, lit
//! by the sun at angle `theta` to its axis with absorbed flux `q0 = a_s S f(t) sin(theta)`
//! at the subsolar line (`f` the sunlit fraction of the orbit and the node's shadowing;
//! the absorbed power `q0 d l` is the network's `Q_solar`). The flux on the surface is
//! `q0 max(cos phi, 0)`, whose `cos phi` harmonic is `q0 / 2`; conduction around (tube) or
//! across (solid rod) the section and the linearised surface losses `h = 4 eps sigma T^3`
//! (plus a convection film coefficient) carry it, so the face-to-face difference
//! `dT = T(sunlit) - T(shaded)` (the extreme fibres, which the curvature of a
//! `cos phi` distribution sees exactly as for a linear one) is
//!
//! * solid rod, radius `R`, conductivity `k`: `dT = q0 R / (k + h R)`, time constant
//!   `rho c R^2 / (4 (k + h R))`;
//! * thin tube, wall `t`: `dT = q0 R^2 / (k t + h R^2)`, time constant
//!   `rho c t R^2 / (k t + h R^2)`.
//!
//! `k` is the slot `transverse_conductivity` (else `conductivity`: an isotropic
//! material). The difference follows its steady value with that first-order lag (exact
//! exponential update over each thermal step, the steady value held at the step's end).
//! The gradient vector points from the shaded to the sunlit face: the sun direction's
//! component normal to the member axis. Albedo and Earth IR, diffuse and spread over the
//! section, are left out. Members that are not frame members, have no thermal slot, no
//! conductivity, or a section given by second moments get none
//! ([`SectionGradients::skipped`]).

use nalgebra::Vector3;

use super::environment::Environment;
use super::from_structure::StructureThermalMap;
use super::network::ThermalNetwork;
use super::solution::ThermalSolution;
use super::STEFAN_BOLTZMANN;
use crate::structure::{BendingSection, Structure};

/// How a member's section carries the circumferential harmonic.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    /// Solid round rod of radius `r`.
    Solid { r: f64 },
    /// Thin-walled tube of mean radius `r`, wall `t`.
    Tube { r: f64, t: f64 },
}

/// The gradient data of one frame member.
#[derive(Clone, Copy, Debug, PartialEq)]
struct MemberSection {
    /// Thermal node of the member.
    node: usize,
    shape: Shape,
    /// Conductivity across the section, W/(m K).
    k: f64,
    /// Volumetric heat capacity rho c, J/(m^3 K).
    rho_c: f64,
    /// Unit vector towards the sun's component normal to the axis, times sin(theta).
    lit: Vector3<f64>,
    /// Absorbed flux at the subsolar line in full sun, W/m^2 (a_s S sin(theta) x shadowing).
    q_full: f64,
    emissivity: f64,
}

impl MemberSection {
    /// Steady face-to-face difference (K) and time constant (s) at absorbed flux `q0`
    /// and surface loss coefficient `h` (W/m^2 K).
    fn steady(&self, q0: f64, h: f64) -> (f64, f64) {
        match self.shape {
            Shape::Solid { r } => {
                let g = self.k + h * r;
                (q0 * r / g, self.rho_c * r * r / (4.0 * g))
            }
            Shape::Tube { r, t } => {
                let g = self.k * t + h * r * r;
                (q0 * r * r / g, self.rho_c * t * r * r / g)
            }
        }
    }
}

/// The section-gradient model of a structure's frame members in an environment.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionGradients {
    members: Vec<Option<MemberSection>>,
    skipped: Vec<(String, &'static str)>,
}

/// Gradients (K, structure frame, pointing to the warm face) of every member at every
/// time of a thermal solution.
#[derive(Clone, Debug, PartialEq)]
pub struct GradientHistory {
    /// The solution's times (s).
    pub times: Vec<f64>,
    /// `values[k][m]`: member `m` at time `times[k]` (zero for members without one).
    pub values: Vec<Vec<Vector3<f64>>>,
}

impl GradientHistory {
    /// The gradients at time `t`, linear between the stored times (held outside them).
    pub fn at(&self, t: f64) -> Vec<Vector3<f64>> {
        let mut out = Vec::new();
        self.at_into(t, &mut out);
        out
    }

    /// [`GradientHistory::at`] into `out` (no allocation once `out` has grown).
    pub fn at_into(&self, t: f64, out: &mut Vec<Vector3<f64>>) {
        out.clear();
        let n = self.times.len();
        if n == 0 {
            return;
        }
        let k = self.times.partition_point(|&x| x <= t);
        if k == 0 || k == n {
            out.extend_from_slice(&self.values[if k == 0 { 0 } else { n - 1 }]);
            return;
        }
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        let w = (t - t0) / (t1 - t0);
        out.extend(
            self.values[k - 1]
                .iter()
                .zip(&self.values[k])
                .map(|(a, b)| a + (b - a) * w),
        );
    }

    /// The largest gradient magnitude (K) over all members and times.
    pub fn max_magnitude(&self) -> f64 {
        self.values
            .iter()
            .flatten()
            .map(|g| g.norm())
            .fold(0.0, f64::max)
    }
}

/// The section of member `m`, or why it has none.
fn member_section(
    s: &Structure,
    m: usize,
    node: Option<usize>,
    sun: &Vector3<f64>,
    flux: f64,
    network: &ThermalNetwork,
) -> Result<MemberSection, &'static str> {
    let member = &s.members()[m];
    let frame = member.frame.as_ref().ok_or("not a frame member")?;
    let node = node.ok_or("no thermal slot")?;
    let t = &member.thermal;
    let k = t
        .transverse_conductivity
        .or(t.conductivity)
        .ok_or("no conductivity")?;
    let cp = t.specific_heat.ok_or("no specific heat")?;
    let shape = match frame.bending {
        BendingSection::Solid { diameter } => Shape::Solid { r: diameter / 2.0 },
        BendingSection::Tube {
            outer_diameter,
            wall,
        } => Shape::Tube {
            r: (outer_diameter - wall) / 2.0,
            t: wall,
        },
        BendingSection::SecondMoments { .. } => return Err("section given by second moments"),
    };
    let axis = (s.node(member.b).position - s.node(member.a).position).normalize();
    let lit = sun - axis * sun.dot(&axis);
    let tn = &network.nodes()[node];
    Ok(MemberSection {
        node,
        shape,
        k,
        rho_c: member.section.density * cp,
        lit,
        q_full: tn.absorptivity * flux * tn.sunlit_fraction,
        emissivity: tn.emissivity,
    })
}

impl SectionGradients {
    /// The model of `s`'s frame members in `env` (no gradients without a sun).
    pub fn new(
        s: &Structure,
        network: &ThermalNetwork,
        map: &StructureThermalMap,
        env: &Environment,
    ) -> Self {
        let mut members = vec![None; s.members().len()];
        let mut skipped = Vec::new();
        if let Some(solar) = &env.solar {
            for (m, slot) in members.iter_mut().enumerate() {
                match member_section(s, m, map.members[m], &solar.direction, solar.flux, network) {
                    Ok(sec) => *slot = Some(sec),
                    Err(why) if s.members()[m].is_frame() => {
                        skipped.push((s.members()[m].name.clone(), why));
                    }
                    Err(_) => {}
                }
            }
        }
        Self { members, skipped }
    }

    /// Frame members that get no gradient, with the reason.
    pub fn skipped(&self) -> &[(String, &'static str)] {
        &self.skipped
    }

    /// Whether any member gets a gradient.
    pub fn is_empty(&self) -> bool {
        self.members.iter().all(Option::is_none)
    }

    /// Steady gradients (K) and time constants (s) at time `t` with node temperatures
    /// `temps` (K).
    fn steady(&self, env: &Environment, t: f64, temps: &[f64]) -> Vec<(Vector3<f64>, f64)> {
        let sun = env.solar.as_ref().map_or(0.0, |s| s.fraction(t));
        let film = env.convection.as_ref().map_or(0.0, |c| c.h);
        self.members
            .iter()
            .map(|sec| {
                let Some(sec) = sec else {
                    return (Vector3::zeros(), 0.0);
                };
                let tm = temps[sec.node];
                let h = 4.0 * sec.emissivity * STEFAN_BOLTZMANN * tm.powi(3) + film;
                // |lit| = sin(theta): the flux at the subsolar line.
                let (dt, tau) = sec.steady(sec.q_full * sun * sec.lit.norm(), h);
                let dir = sec.lit.try_normalize(0.0).unwrap_or_else(Vector3::zeros);
                (dir * dt, tau)
            })
            .collect()
    }

    /// The gradients along a thermal solution: steady at its first time, then lagged.
    pub fn history(&self, env: &Environment, solution: &ThermalSolution) -> GradientHistory {
        let times = solution.times().to_vec();
        let mut values: Vec<Vec<Vector3<f64>>> = Vec::with_capacity(times.len());
        for (k, &t) in times.iter().enumerate() {
            let steady = self.steady(env, t, solution.temperatures_at_step(k));
            let row = match values.last() {
                None => steady.iter().map(|(g, _)| *g).collect(),
                Some(prev) => {
                    let h = t - times[k - 1];
                    steady
                        .iter()
                        .zip(prev)
                        .map(|((g, tau), p)| {
                            if *tau > 0.0 {
                                g + (p - g) * (-h / tau).exp()
                            } else {
                                *g
                            }
                        })
                        .collect()
                }
            };
            values.push(row);
        }
        GradientHistory { times, values }
    }
}
