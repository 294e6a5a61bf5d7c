//! Build the lumped network of a [`Structure`]: one node per member, cable and fitting.
//!
//! * Members and cables: `C = rho A L cp`, a cylinder of the slot's diameter (or the
//!   diameter of a solid round section of area `A`) along the member's axis. A member or
//!   cable with no thermal slot at all is not in the network: it stays at the
//!   environment's uniform initial temperature (thermally inert: as if massive and
//!   insulated; no thermal strain from the environment). One with some slots but no
//!   `specific_heat` is an error naming it.
//! * Fittings: structural nodes whose thermal slots give a specific heat and a mass (the
//!   slot's mass, else the node's lumped mass); surface and projected areas from the
//!   slots (required when the environment has radiation, convection or sun).
//! * Conduction: each member or cable conducts to each of its end nodes through half its
//!   length, `G = k A / (L / 2)`. At a fitting node the halves connect to the fitting; at
//!   a node without a thermal fitting the massless junction is eliminated exactly
//!   (star-delta: `G_pq = G_p G_q / sum G`). A friction joint's pin and slider nodes form
//!   one junction (contact conductance assumed high compared with the members'). Items
//!   without a conductivity do not conduct.

use crate::structure::{NodeId, Structure, ThermalProps};

use super::environment::{Environment, InitialState};
use super::geometry::NodeGeometry;
use super::network::{ThermalNetwork, ThermalNetworkBuilder, ThermalNode};
use super::ThermalError;

/// Conductance assumed across the contact of a friction joint whose two halves are both
/// thermal fittings (W/K): high compared with a strut's `k A / L` (~0.01-1 W/K).
pub const CONTACT_CONDUCTANCE: f64 = 10.0;

/// Where each structural item's temperature lives in the network.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct StructureThermalMap {
    /// Thermal node of each member (structure order); `None` for a member without any
    /// thermal slot, which is not in the network and stays at
    /// [`StructureThermalMap::held_temperature`].
    pub members: Vec<Option<usize>>,
    /// Thermal node of each cable (structure order), as [`StructureThermalMap::members`].
    pub cables: Vec<Option<usize>>,
    /// Thermal node of each structural node that is a thermal fitting.
    pub fittings: Vec<Option<usize>>,
    /// The temperature of the members and cables outside the network (K): the
    /// environment's uniform initial temperature; `None` when every one is in it.
    pub held_temperature: Option<f64>,
}

impl StructureThermalMap {
    /// The temperature of an item mapped to `node` from the network's node temperatures.
    fn at(&self, node: Option<usize>, temps: &[f64]) -> f64 {
        node.map_or_else(|| self.held_temperature.unwrap_or(f64::NAN), |i| temps[i])
    }

    /// Member temperatures (K) from the network's node temperatures.
    pub fn member_temperatures(&self, temps: &[f64]) -> Vec<f64> {
        self.members.iter().map(|&i| self.at(i, temps)).collect()
    }

    /// Cable temperatures (K) from the network's node temperatures.
    pub fn cable_temperatures(&self, temps: &[f64]) -> Vec<f64> {
        self.cables.iter().map(|&i| self.at(i, temps)).collect()
    }

    /// Names of the members and cables outside the network (no thermal slot).
    pub fn held_items<'s>(&self, structure: &'s Structure) -> Vec<&'s str> {
        let members = structure.members().iter().zip(&self.members);
        let cables = structure.cables().iter().zip(&self.cables);
        members
            .filter(|(_, i)| i.is_none())
            .map(|(m, _)| m.name.as_str())
            .chain(
                cables
                    .filter(|(_, i)| i.is_none())
                    .map(|(c, _)| c.name.as_str()),
            )
            .collect()
    }
}

struct Needs {
    surfaces: bool,
    solar: bool,
    infrared: bool,
}

fn needs(env: Option<&Environment>) -> Needs {
    match env {
        None => Needs {
            surfaces: false,
            solar: false,
            infrared: false,
        },
        Some(e) => Needs {
            surfaces: e.convection.is_some()
                || e.radiation.is_some()
                || e.earth.is_some()
                || e.solar.is_some(),
            solar: e.solar.is_some(),
            infrared: e.radiation.is_some() || e.earth.as_ref().is_some_and(|x| x.ir_flux > 0.0),
        },
    }
}

fn missing(item: &str, slot: &'static str, why: &'static str) -> ThermalError {
    ThermalError::MissingProperty {
        item: item.to_string(),
        slot,
        why,
    }
}

fn optics(item: &str, t: &ThermalProps, needs: &Needs) -> Result<(f64, f64), ThermalError> {
    let a = match (t.absorptivity, needs.solar) {
        (Some(a), _) => a,
        (None, true) => return Err(missing(item, "absorptivity", "the environment has sun")),
        (None, false) => 0.0,
    };
    let e = match (t.emissivity, needs.infrared) {
        (Some(e), _) => e,
        (None, true) => {
            return Err(missing(
                item,
                "emissivity",
                "the environment radiates (sink or Earth IR)",
            ))
        }
        (None, false) => 0.0,
    };
    Ok((a, e))
}

/// A member or cable as the network sees it.
struct Slender<'a> {
    name: &'a str,
    group: &'a str,
    ends: [NodeId; 2],
    area: f64,
    length: f64,
    density: f64,
    thermal: &'a ThermalProps,
}

/// The thermal node of a member or cable (conducting to its end junctions through
/// `ports`), or `None` for one without any thermal slot (held at the initial temperature).
fn slender_node(
    structure: &Structure,
    item: &Slender<'_>,
    needs: &Needs,
    b: &mut ThermalNetworkBuilder,
    ports: &mut [Vec<(usize, f64)>],
) -> Result<Option<usize>, ThermalError> {
    let (name, t) = (item.name, item.thermal);
    let Some(cp) = t.specific_heat else {
        if t.is_empty() {
            return Ok(None);
        }
        return Err(missing(
            name,
            "specific_heat",
            "its other thermal slots make it a node of the thermal network (a member or cable with no thermal slot at all stays at the initial temperature)",
        ));
    };
    let [a, bn] = item.ends;
    let pos = |id: NodeId| structure.node(id).position;
    let (area, length) = (item.area, item.length);
    let axis_vec = pos(bn) - pos(a);
    let axis = if axis_vec.norm() > 0.0 {
        axis_vec.normalize()
    } else {
        nalgebra::Vector3::x()
    };
    let diameter = t
        .diameter
        .unwrap_or_else(|| (4.0 * area / std::f64::consts::PI).sqrt());
    let geometry = match t.surface_area {
        Some(surface) => NodeGeometry::Areas {
            surface,
            projected: t.projected_area.unwrap_or(diameter * length),
        },
        None => NodeGeometry::Cylinder {
            diameter,
            length,
            axis,
        },
    };
    let (abs, eps) = optics(name, t, needs)?;
    let node = ThermalNode::new(
        name,
        item.group,
        item.density * area * length * cp,
        geometry,
    )
    .with_optics(abs, eps)
    .with_position((pos(a) + pos(bn)) / 2.0);
    let idx = b.push_node(node);
    if let Some(k) = t.conductivity {
        let g = k * area / (length / 2.0);
        ports[a.index()].push((idx, g));
        ports[bn.index()].push((idx, g));
    }
    Ok(Some(idx))
}

/// The temperature members and cables outside the network keep (K): the environment's
/// uniform initial temperature. `None` when every one is in the network; an error naming
/// the first one outside it when there is no such temperature (a steady initial state, or
/// no environment).
fn held_temperature(
    structure: &Structure,
    members: &[Option<usize>],
    cables: &[Option<usize>],
    env: Option<&Environment>,
) -> Result<Option<f64>, ThermalError> {
    let outside = structure
        .members()
        .iter()
        .zip(members)
        .map(|(m, i)| (&m.name, i))
        .chain(
            structure
                .cables()
                .iter()
                .zip(cables)
                .map(|(c, i)| (&c.name, i)),
        )
        .find(|(_, i)| i.is_none());
    let Some((name, _)) = outside else {
        return Ok(None);
    };
    match env.map(|e| &e.initial) {
        Some(InitialState::Uniform(t)) => Ok(Some(*t)),
        Some(InitialState::Steady) => Err(missing(
            name,
            "specific_heat",
            "the environment starts from its steady state, which gives a member or cable outside the network no temperature (give it thermal slots, or [initial] temperature_c)",
        )),
        None => Err(missing(
            name,
            "specific_heat",
            "without an environment there is no initial temperature to hold it at",
        )),
    }
}

/// The network of `structure` for `env` (which decides the slots that must be present),
/// and where each member, cable and fitting is in it.
pub fn network_from_structure(
    structure: &Structure,
    env: Option<&Environment>,
) -> Result<(ThermalNetwork, StructureThermalMap), ThermalError> {
    let needs = needs(env);
    let mut b = ThermalNetwork::builder();
    // Ports per junction: (thermal node, conductance to the junction).
    let n_nodes = structure.nodes().len();
    let mut ports: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n_nodes];

    let mut members = Vec::new();
    for m in structure.members() {
        let item = Slender {
            name: &m.name,
            group: &m.group,
            ends: [m.a, m.b],
            area: m.section.area,
            length: m.length,
            density: m.section.density,
            thermal: &m.thermal,
        };
        members.push(slender_node(structure, &item, &needs, &mut b, &mut ports)?);
    }
    let mut cables = Vec::new();
    for c in structure.cables() {
        let item = Slender {
            name: &c.name,
            group: &c.group,
            ends: [c.a, c.b],
            area: c.section.area,
            length: c.length,
            density: c.section.density,
            thermal: &c.thermal,
        };
        cables.push(slender_node(structure, &item, &needs, &mut b, &mut ports)?);
    }
    let held_temperature = held_temperature(structure, &members, &cables, env)?;

    // Fittings.
    let mut fittings = vec![None; n_nodes];
    for (i, n) in structure.nodes().iter().enumerate() {
        let t = &n.thermal;
        let Some(cp) = t.specific_heat else { continue };
        let mass = t.mass.unwrap_or(n.mass);
        if mass <= 0.0 {
            return Err(missing(
                &n.name,
                "mass",
                "a thermal fitting needs a positive mass",
            ));
        }
        let geometry = match (t.surface_area, t.projected_area) {
            (Some(surface), projected) => NodeGeometry::Areas {
                surface,
                projected: projected.unwrap_or(surface / 4.0),
            },
            (None, _) if needs.surfaces => {
                return Err(missing(
                    &n.name,
                    "surface_area",
                    "the environment exchanges heat with surfaces",
                ))
            }
            (None, _) => NodeGeometry::Areas {
                surface: 1e-12,
                projected: 0.0,
            },
        };
        let (abs, eps) = optics(&n.name, t, &needs)?;
        let group = n.group.clone().unwrap_or_else(|| "fitting".into());
        fittings[i] = Some(
            b.push_node(
                ThermalNode::new(&n.name, group, mass * cp, geometry)
                    .with_optics(abs, eps)
                    .with_position(n.position),
            ),
        );
    }

    // Junctions: merge friction-joint halves (union-find over structural nodes).
    let mut parent: Vec<usize> = (0..n_nodes).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for j in structure.friction_joints() {
        let (a, c) = (
            root(&mut parent, j.pin.index()),
            root(&mut parent, j.slider.index()),
        );
        if a != c {
            parent[a.max(c)] = a.min(c);
        }
    }
    let mut junction_ports: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n_nodes];
    let mut junction_fitting: Vec<Option<usize>> = vec![None; n_nodes];
    for i in 0..n_nodes {
        let r = root(&mut parent, i);
        junction_ports[r].extend(ports[i].iter().copied());
        if let Some(f) = fittings[i] {
            if junction_fitting[r].is_none() {
                junction_fitting[r] = Some(f);
            } else {
                // Both halves of a friction joint are fittings: the second conducts to
                // the first through the contact.
                junction_ports[r].push((f, CONTACT_CONDUCTANCE));
            }
        }
    }
    for r in 0..n_nodes {
        let list = &junction_ports[r];
        match junction_fitting[r] {
            Some(f) => {
                for &(p, g) in list {
                    b.push_conductance(p, f, g);
                }
            }
            None => {
                let total: f64 = list.iter().map(|(_, g)| g).sum();
                for x in 0..list.len() {
                    for y in x + 1..list.len() {
                        let (p, gp) = list[x];
                        let (q, gq) = list[y];
                        if p != q && total > 0.0 {
                            b.push_conductance(p, q, gp * gq / total);
                        }
                    }
                }
            }
        }
    }
    let network = b.build()?;
    Ok((
        network,
        StructureThermalMap {
            members,
            cables,
            fittings,
            held_temperature,
        },
    ))
}
