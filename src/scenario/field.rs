//! Member and cable temperatures over time, from prescribed histories or a solved
//! thermal environment.

use crate::load::LoadProfile;
use crate::structure::Structure;
use crate::thermal::{network_from_structure, StructureThermalMap, ThermalSolution, ThermalSolver};

use super::load_file::{LoadFile, TemperatureSpec};
use super::ScenarioError;

#[derive(Clone, Debug)]
enum Source {
    /// One history (dT from T_ref, K) per member and per cable (`None`: zero).
    Prescribed {
        members: Vec<Option<LoadProfile>>,
        cables: Vec<Option<LoadProfile>>,
    },
    /// A thermal solution and where each item's temperature lives in it.
    Solved {
        solution: Box<ThermalSolution>,
        map: StructureThermalMap,
    },
}

/// Member and cable temperatures (K) of one structure at any time.
#[derive(Clone, Debug)]
pub struct TemperatureField {
    reference: f64,
    source: Source,
    breakpoints: Vec<f64>,
}

impl TemperatureField {
    /// The field of `load` on `structure`; a thermal environment is solved here over
    /// `t_end` (s, default the environment's duration).
    pub fn new(
        structure: &Structure,
        load: &LoadFile,
        t_end: Option<f64>,
    ) -> Result<Self, ScenarioError> {
        let reference = structure.reference_temperature();
        match &load.temperature {
            TemperatureSpec::Prescribed { uniform, groups } => {
                let known = structure.groups();
                if let Some(g) = groups.keys().find(|g| !known.contains(g)) {
                    return Err(ScenarioError::UnknownGroup {
                        path: load.path.clone(),
                        group: g.clone(),
                        structure: structure.name().to_string(),
                        known: known.join(", "),
                    });
                }
                let pick = |group: &str| groups.get(group).or(uniform.as_ref()).cloned();
                let members: Vec<_> = structure.members().iter().map(|m| pick(&m.group)).collect();
                let cables: Vec<_> = structure.cables().iter().map(|c| pick(&c.group)).collect();
                let end = t_end.or(load.t_end).unwrap_or(f64::INFINITY);
                let mut breakpoints: Vec<f64> = members
                    .iter()
                    .chain(&cables)
                    .flatten()
                    .flat_map(|p| p.breakpoints(end))
                    .collect();
                breakpoints.sort_by(f64::total_cmp);
                breakpoints.dedup();
                Ok(Self {
                    reference,
                    source: Source::Prescribed { members, cables },
                    breakpoints,
                })
            }
            TemperatureSpec::Environment(env) => {
                let (network, map) = network_from_structure(structure, Some(env))?;
                let solver = ThermalSolver::new(&network, env)?;
                let end = t_end.or(load.t_end).unwrap_or(env.duration);
                let solution = solver.solve_until(end)?;
                Ok(Self {
                    reference,
                    breakpoints: env.breakpoints(),
                    source: Source::Solved {
                        solution: Box::new(solution),
                        map,
                    },
                })
            }
        }
    }

    /// A field from explicit per-member and per-cable histories of `dT` (K).
    pub fn prescribed(
        reference: f64,
        members: Vec<Option<LoadProfile>>,
        cables: Vec<Option<LoadProfile>>,
    ) -> Self {
        Self {
            reference,
            source: Source::Prescribed { members, cables },
            breakpoints: Vec::new(),
        }
    }

    /// The stress-free reference temperature (K).
    pub fn reference(&self) -> f64 {
        self.reference
    }

    /// Times where a history has a kink (integrators stop on them).
    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }

    /// Member temperatures (K) at `t` into `out` (one per member).
    pub fn member_temperatures(&self, t: f64, out: &mut Vec<f64>) {
        out.clear();
        match &self.source {
            Source::Prescribed { members, .. } => out.extend(
                members
                    .iter()
                    .map(|p| self.reference + p.as_ref().map_or(0.0, |p| p.value(t))),
            ),
            Source::Solved { solution, map } => {
                let temps = solution.temperatures_at(t);
                out.extend(map.member_temperatures(&temps));
            }
        }
    }

    /// Cable temperatures (K) at `t` into `out` (one per cable).
    pub fn cable_temperatures(&self, t: f64, out: &mut Vec<f64>) {
        out.clear();
        match &self.source {
            Source::Prescribed { cables, .. } => out.extend(
                cables
                    .iter()
                    .map(|p| self.reference + p.as_ref().map_or(0.0, |p| p.value(t))),
            ),
            Source::Solved { solution, map } => {
                let temps = solution.temperatures_at(t);
                out.extend(map.cable_temperatures(&temps));
            }
        }
    }

    /// Temperature (K) at `t` of structural node `node`'s thermal fitting, when the field
    /// is a solved environment whose network has that fitting (`None` otherwise).
    pub fn fitting_temperature(&self, node: usize, t: f64) -> Option<f64> {
        match &self.source {
            Source::Solved { solution, map } => {
                let i = (*map.fittings.get(node)?)?;
                solution.temperatures_at(t).get(i).copied()
            }
            Source::Prescribed { .. } => None,
        }
    }

    /// `true` when the field comes from a solved environment.
    pub fn is_solved(&self) -> bool {
        matches!(self.source, Source::Solved { .. })
    }

    /// The thermal solution, when the field comes from an environment.
    pub fn thermal_solution(&self) -> Option<&ThermalSolution> {
        match &self.source {
            Source::Solved { solution, .. } => Some(solution),
            Source::Prescribed { .. } => None,
        }
    }
}
