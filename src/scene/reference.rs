//! Reference scenes built with [`SceneModelBuilder`](super::SceneModelBuilder): the
//! 9-bay box truss used by the benchmark and the dt study.

use super::{SceneError, SceneMember, SceneModel, SolverSettings};
use crate::structure::NodeId;

/// Parameters of a box truss: square frames of four nodes joined by longerons, battens
/// and crossing diagonals in the four side faces; the first frame fixed.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxTrussSpec {
    /// Number of bays (frames = bays + 1).
    pub bays: usize,
    /// Frame side (m).
    pub width: f64,
    /// Bay length (m).
    pub bay_length: f64,
    /// Young's modulus of longerons and battens (Pa).
    pub e_main: f64,
    /// Diameter of longerons and battens (m), solid rods.
    pub d_main: f64,
    /// Density of longerons and battens (kg/m^3).
    pub rho_main: f64,
    /// CTE of longerons and battens (1/K).
    pub alpha_main: f64,
    /// Young's modulus of the diagonals (Pa).
    pub e_diag: f64,
    /// Diameter of the diagonals (m).
    pub d_diag: f64,
    /// Density of the diagonals (kg/m^3).
    pub rho_diag: f64,
    /// CTE of the diagonals (1/K).
    pub alpha_diag: f64,
    /// Lumped mass added at every node (fittings) (kg).
    pub fitting_mass: f64,
    /// Member damping ratio (of `sqrt(k m_node)`), applied as axial dampers.
    pub damping_ratio: f64,
}

impl Default for BoxTrussSpec {
    /// The 9-bay graphite box truss: 0.3 m x 0.3 m frames, 0.26 m bays, graphite
    /// longerons and battens (E 2.34e11 Pa, d 11.6 mm, 1600 kg/m^3, alpha 0.5e-6 /K), steel
    /// diagonals (E 2e11 Pa, d 3.175 mm, 7850 kg/m^3, alpha 12e-6 /K), 20 g fittings.
    fn default() -> Self {
        Self {
            bays: 9,
            width: 0.3,
            bay_length: 0.26,
            e_main: 2.34e11,
            d_main: 0.0116,
            rho_main: 1600.0,
            alpha_main: 0.5e-6,
            e_diag: 2.0e11,
            d_diag: 3.175e-3,
            rho_diag: 7850.0,
            alpha_diag: 12e-6,
            fitting_mass: 0.02,
            damping_ratio: 0.0,
        }
    }
}

/// Temperature channels of [`box_truss`]: 0 drives longerons and battens, 1 the diagonals.
pub const BOX_TRUSS_CHANNELS: usize = 2;

/// Build the box truss of `spec` with `solver` settings. Node `4 i + c` is corner `c` of
/// frame `i`; frame 0 is fixed.
pub fn box_truss(spec: &BoxTrussSpec, solver: SolverSettings) -> Result<SceneModel, SceneError> {
    let corners = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let pos = |i: usize, c: usize| {
        [
            spec.bay_length * i as f64,
            spec.width * corners[c][0],
            spec.width * corners[c][1],
        ]
    };
    // Members as (a, b, main?) in a fixed order: battens of each frame, then per bay the
    // longerons and the side-face diagonals.
    let id = |i: usize, c: usize| NodeId(4 * i + c);
    let mut list: Vec<(NodeId, NodeId, bool)> = Vec::new();
    // Frame 0 is fixed: its battens would join two fixed nodes and are left out.
    for i in 1..=spec.bays {
        for c in 0..4 {
            list.push((id(i, c), id(i, (c + 1) % 4), true));
        }
    }
    for i in 0..spec.bays {
        for c in 0..4 {
            list.push((id(i, c), id(i + 1, c), true));
        }
        for c in 0..4 {
            let c2 = (c + 1) % 4;
            list.push((id(i, c), id(i + 1, c2), false));
            list.push((id(i, c2), id(i + 1, c), false));
        }
    }
    let area = |d: f64| std::f64::consts::PI * d * d / 4.0;
    let dist = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let p = |n: NodeId| pos(n.0 / 4, n.0 % 4);
    let n_nodes = 4 * (spec.bays + 1);
    let mut mass = vec![spec.fitting_mass; n_nodes];
    for &(a, b, main) in &list {
        let l = dist(p(a), p(b));
        let m = if main {
            spec.rho_main * area(spec.d_main) * l
        } else {
            spec.rho_diag * area(spec.d_diag) * l
        };
        mass[a.0] += 0.5 * m;
        mass[b.0] += 0.5 * m;
    }
    let mut b = SceneModel::builder();
    for (n, &m) in mass.iter().enumerate() {
        let x = p(NodeId(n));
        if n < 4 {
            b.add_fixed_node(x);
        } else {
            b.add_node(x, m);
        }
    }
    for &(na, nb, main) in &list {
        let l = dist(p(na), p(nb));
        let (e, d, alpha, ch) = if main {
            (spec.e_main, spec.d_main, spec.alpha_main, 0)
        } else {
            (spec.e_diag, spec.d_diag, spec.alpha_diag, 1)
        };
        let k = e * area(d) / l;
        let m_node = 0.5 * (mass[na.0] + mass[nb.0]);
        let c = 2.0 * spec.damping_ratio * (k * m_node).sqrt();
        b.add_member(
            SceneMember::strut(na, nb, k)
                .thermal(alpha * l, ch)
                .damping(c),
        );
    }
    b.channels(BOX_TRUSS_CHANNELS).solver(solver).build()
}
