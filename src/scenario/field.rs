//! Member and cable temperatures over time, from prescribed histories or a solved
//! thermal environment.

use nalgebra::Vector3;

use crate::load::LoadProfile;
use crate::structure::Structure;
use crate::thermal::{
    network_from_structure, GradientHistory, SectionGradients, StructureThermalMap,
    ThermalSolution, ThermalSolver,
};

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
    /// Prescribed through-section difference of each member.
    prescribed_gradients: Vec<Option<MemberGradient>>,
    /// The sun-driven differences of a solved environment's frame members.
    sun_gradients: Option<GradientHistory>,
}

/// A member's prescribed through-section difference: unit direction towards the warm
/// face, and its history (K).
type MemberGradient = (Vector3<f64>, LoadProfile);

/// The prescribed gradients of `load` per member of `structure`: each group must exist
/// and have frame members.
fn prescribed_gradients(
    structure: &Structure,
    load: &LoadFile,
) -> Result<Vec<Option<MemberGradient>>, ScenarioError> {
    let mut frame_groups: Vec<&str> = structure
        .members()
        .iter()
        .filter(|m| m.is_frame())
        .map(|m| m.group.as_str())
        .collect();
    frame_groups.sort_unstable();
    frame_groups.dedup();
    if let Some(g) = load
        .gradients
        .keys()
        .find(|g| !frame_groups.contains(&g.as_str()))
    {
        let known = structure.groups().contains(g);
        return Err(ScenarioError::BadGradientGroup {
            path: load.path.clone(),
            group: g.clone(),
            message: format!(
                "{} of `{}` (groups with frame members: {}); a through-section difference bends frame members only",
                if known { "the group has no frame members" } else { "no such group" },
                structure.name(),
                if frame_groups.is_empty() { "none".to_string() } else { frame_groups.join(", ") }
            ),
        });
    }
    Ok(structure
        .members()
        .iter()
        .map(|m| {
            let g = load.gradients.get(&m.group).filter(|_| m.is_frame())?;
            Some((Vector3::from(g.direction), g.difference.clone()))
        })
        .collect())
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
                    prescribed_gradients: prescribed_gradients(structure, load)?,
                    sun_gradients: None,
                })
            }
            TemperatureSpec::Environment(env) => {
                let (network, map) = network_from_structure(structure, Some(env))?;
                let solver = ThermalSolver::new(&network, env)?;
                let end = t_end.or(load.t_end).unwrap_or(env.duration);
                let solution = solver.solve_until(end)?;
                let sun = SectionGradients::new(structure, &network, &map, env);
                let sun_gradients = (!sun.is_empty()).then(|| sun.history(env, &solution));
                Ok(Self {
                    reference,
                    breakpoints: env.breakpoints(),
                    source: Source::Solved {
                        solution: Box::new(solution),
                        map,
                    },
                    prescribed_gradients: prescribed_gradients(structure, load)?,
                    sun_gradients,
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
            prescribed_gradients: Vec::new(),
            sun_gradients: None,
        }
    }

    /// Whether any member has a through-section difference (prescribed or from the sun).
    pub fn has_gradients(&self) -> bool {
        self.sun_gradients.is_some() || self.prescribed_gradients.iter().any(Option::is_some)
    }

    /// Through-section differences (K, structure frame, pointing to the warm face) of every
    /// member at `t` into `out`: the prescribed ones plus the sun's; zero without either.
    pub fn member_gradients(&self, t: f64, members: usize, out: &mut Vec<Vector3<f64>>) {
        out.clear();
        match &self.sun_gradients {
            Some(h) => h.at_into(t, out),
            None => out.resize(members, Vector3::zeros()),
        }
        for (g, p) in out.iter_mut().zip(&self.prescribed_gradients) {
            if let Some((d, profile)) = p {
                *g += d * profile.value(t);
            }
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
