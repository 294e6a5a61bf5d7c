//! The immutable lumped network: nodes, capacities, conductances.

use nalgebra::Vector3;

use super::geometry::NodeGeometry;
use super::ThermalError;

/// One lumped thermal node (a member, a cable, a fitting).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ThermalNode {
    /// Name (the URDF link's name when built from a structure).
    pub name: String,
    /// Group label (`longeron`, `batten`, `diagonal`, `fitting`, ...).
    pub group: String,
    /// Heat capacity `C = rho V cp` (J/K).
    pub capacity: f64,
    /// Shape towards the environment.
    pub geometry: NodeGeometry,
    /// Centroid in the structure frame (m); used for spatially varying sinks.
    pub position: Vector3<f64>,
    /// Solar absorptivity `a_s` (-).
    pub absorptivity: f64,
    /// Infrared emissivity `eps` (-).
    pub emissivity: f64,
    /// Fraction of the node's projected area that is sunlit (1 = no shadowing).
    pub sunlit_fraction: f64,
}

impl ThermalNode {
    /// A node with the given name, group, capacity and geometry; optical properties
    /// default to a black body (`a_s = eps = 1`), the position to the origin.
    pub fn new(
        name: impl Into<String>,
        group: impl Into<String>,
        capacity: f64,
        geometry: NodeGeometry,
    ) -> Self {
        Self {
            name: name.into(),
            group: group.into(),
            capacity,
            geometry,
            position: Vector3::zeros(),
            absorptivity: 1.0,
            emissivity: 1.0,
            sunlit_fraction: 1.0,
        }
    }

    /// Set the optical properties.
    #[must_use]
    pub fn with_optics(mut self, absorptivity: f64, emissivity: f64) -> Self {
        self.absorptivity = absorptivity;
        self.emissivity = emissivity;
        self
    }

    /// Set the centroid.
    #[must_use]
    pub fn with_position(mut self, position: Vector3<f64>) -> Self {
        self.position = position;
        self
    }
}

/// A conductance `G = k A / L` (W/K) between two nodes.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Conductance {
    /// First node index.
    pub a: usize,
    /// Second node index.
    pub b: usize,
    /// Conductance (W/K).
    pub g: f64,
}

/// The immutable lumped network.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ThermalNetwork {
    nodes: Vec<ThermalNode>,
    conductances: Vec<Conductance>,
}

impl ThermalNetwork {
    /// Start building a network.
    pub fn builder() -> ThermalNetworkBuilder {
        ThermalNetworkBuilder::default()
    }

    /// The nodes, in index order.
    pub fn nodes(&self) -> &[ThermalNode] {
        &self.nodes
    }

    /// The conductances.
    pub fn conductances(&self) -> &[Conductance] {
        &self.conductances
    }

    /// Index of the node called `name`.
    pub fn node_index(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }

    /// Indices of the nodes of `group`.
    pub fn group_indices(&self, group: &str) -> Vec<usize> {
        (0..self.nodes.len())
            .filter(|&i| self.nodes[i].group == group)
            .collect()
    }

    /// Total heat content `sum C_i T_i` (J, relative to 0 K).
    pub fn heat_content(&self, temperatures: &[f64]) -> f64 {
        self.nodes
            .iter()
            .zip(temperatures)
            .map(|(n, t)| n.capacity * t)
            .sum()
    }
}

/// Builder of a [`ThermalNetwork`].
#[derive(Clone, Debug, Default)]
pub struct ThermalNetworkBuilder {
    nodes: Vec<ThermalNode>,
    conductances: Vec<Conductance>,
}

impl ThermalNetworkBuilder {
    /// Add a node; its index is the number of nodes added before it.
    #[must_use]
    pub fn node(mut self, node: ThermalNode) -> Self {
        self.nodes.push(node);
        self
    }

    /// Add a node in place and return its index.
    pub fn push_node(&mut self, node: ThermalNode) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    /// Connect nodes `a` and `b` by conductance `g` (W/K).
    #[must_use]
    pub fn conductance(mut self, a: usize, b: usize, g: f64) -> Self {
        self.conductances.push(Conductance { a, b, g });
        self
    }

    /// Connect in place.
    pub fn push_conductance(&mut self, a: usize, b: usize, g: f64) {
        self.conductances.push(Conductance { a, b, g });
    }

    /// Validate and build.
    pub fn build(self) -> Result<ThermalNetwork, ThermalError> {
        let range = |key: String, value: f64, range: &'static str| ThermalError::OutOfRange {
            path: None,
            key,
            value,
            range,
        };
        for (i, n) in self.nodes.iter().enumerate() {
            let key = |k: &str| format!("node[{i}] `{}`: {k}", n.name);
            if !(n.capacity.is_finite() && n.capacity > 0.0) {
                return Err(range(key("capacity"), n.capacity, "(0, inf) J/K"));
            }
            for (k, v) in [
                ("absorptivity", n.absorptivity),
                ("emissivity", n.emissivity),
                ("sunlit_fraction", n.sunlit_fraction),
            ] {
                if !(0.0..=1.0).contains(&v) {
                    return Err(range(key(k), v, "[0, 1]"));
                }
            }
            if let Some((k, v)) = n.geometry.invalid() {
                return Err(range(key(k), v, "(0, inf) m (axis: unit)"));
            }
        }
        for (index, c) in self.conductances.iter().enumerate() {
            if c.a >= self.nodes.len() || c.b >= self.nodes.len() || c.a == c.b {
                return Err(ThermalError::BadConductance {
                    index,
                    a: c.a,
                    b: c.b,
                    nodes: self.nodes.len(),
                });
            }
            if !(c.g.is_finite() && c.g >= 0.0) {
                return Err(range(format!("conductance[{index}]"), c.g, "[0, inf) W/K"));
            }
        }
        Ok(ThermalNetwork {
            nodes: self.nodes,
            conductances: self.conductances,
        })
    }
}
