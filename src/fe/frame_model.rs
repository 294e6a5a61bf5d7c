//! A frame model: nodes with six DOFs (three translations, three rotations), segmented
//! frame members between them, supports, point masses; DOF numbering and assembly.
//!
//! A member between two nodes with `segments = n` is split into `n` equal elements with
//! `n - 1` interior nodes (numbered after the user's nodes, member by member). Its end
//! releases apply at its two ends (the first element's end a, the last's end b); interior
//! joints are continuous.
//!
//! DOF numbering: node by node, the free translations in global axes, then the node's
//! rotations in a per-node basis: the unsupported global rotation axes, reduced to the
//! directions some element holds (a rotation nothing holds, e.g. at a node reached only by
//! released ends, is dropped; it carries no load). Translations are never dropped: an
//! unheld translation is a mechanism and is reported as one.

use std::ops::Range;

use nalgebra::{DMatrix, Matrix3, SymmetricEigen, Vector3};

use super::frame::{EndReleases, FrameElement, Matrix12};
use super::frame_error::{FrameError, DOF_NAMES};
use super::frame_section::FrameSection;
use super::skyline::SkylineMatrix;
use super::MassModel;

/// Largest number of segments of one member.
pub const MAX_SEGMENTS: usize = 10_000;

/// Rotation stiffness below this fraction of a node's largest is "not held".
const UNHELD: f64 = 1e-12;

/// Index of a node of a [`FrameModel`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FrameNodeId(pub usize);

/// Index of a member of a [`FrameModel`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct FrameMemberId(pub usize);

/// A node's DOFs `[ux, uy, uz, rx, ry, rz]` (global axes) as a mask.
pub type DofMask = [bool; 6];

/// All six DOFs (a clamp).
pub const CLAMPED: DofMask = [true; 6];
/// The three translations (a pin or ball support).
pub const TRANSLATIONS: DofMask = [true, true, true, false, false, false];

/// A member to be added to a [`FrameModelBuilder`].
#[derive(Clone, Debug, PartialEq)]
pub struct FrameMemberDesc {
    a: FrameNodeId,
    b: FrameNodeId,
    section: FrameSection,
    segments: usize,
    reference: Option<[f64; 3]>,
    releases: EndReleases,
}

impl FrameMemberDesc {
    /// A member from node `a` to node `b` (one segment, default section axes, no releases).
    pub fn new(a: FrameNodeId, b: FrameNodeId, section: FrameSection) -> Self {
        Self {
            a,
            b,
            section,
            segments: 1,
            reference: None,
            releases: EndReleases::NONE,
        }
    }

    /// Split into `n` equal elements (`1..=MAX_SEGMENTS`).
    #[must_use]
    pub fn segments(mut self, n: usize) -> Self {
        self.segments = n;
        self
    }

    /// The reference vector of the section axes (see [`super::FrameElement`]).
    #[must_use]
    pub fn reference(mut self, v: [f64; 3]) -> Self {
        self.reference = Some(v);
        self
    }

    /// Releases at the member's ends.
    #[must_use]
    pub fn releases(mut self, r: EndReleases) -> Self {
        self.releases = r;
        self
    }
}

/// Builds a [`FrameModel`].
#[derive(Clone, Debug, Default)]
pub struct FrameModelBuilder {
    positions: Vec<[f64; 3]>,
    masses: Vec<f64>,
    fixed: Vec<DofMask>,
    members: Vec<FrameMemberDesc>,
    /// The first reference to a node that does not exist (reported by `build`).
    unknown: Option<FrameError>,
}

impl FrameModelBuilder {
    /// An empty model.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a node at `position` (m).
    pub fn add_node(&mut self, position: [f64; 3]) -> FrameNodeId {
        self.positions.push(position);
        self.masses.push(0.0);
        self.fixed.push([false; 6]);
        FrameNodeId(self.positions.len() - 1)
    }

    fn note_unknown(&mut self, element: &str, node: FrameNodeId) {
        if self.unknown.is_none() {
            self.unknown = Some(FrameError::UnknownIndex {
                element: element.into(),
                what: "node",
                index: node.0,
                count: self.positions.len(),
            });
        }
    }

    /// A point mass (kg) at a node, on its translations.
    pub fn node_mass(&mut self, node: FrameNodeId, mass: f64) -> &mut Self {
        match self.masses.get_mut(node.0) {
            Some(m) => *m = mass,
            None => self.note_unknown("node_mass", node),
        }
        self
    }

    /// Fix the DOFs `dofs` of `node` (global axes).
    pub fn fix(&mut self, node: FrameNodeId, dofs: DofMask) -> &mut Self {
        match self.fixed.get_mut(node.0) {
            Some(f) => {
                for (fi, d) in f.iter_mut().zip(dofs) {
                    *fi |= d;
                }
            }
            None => self.note_unknown("fix", node),
        }
        self
    }

    /// Add a member.
    pub fn add_member(&mut self, member: FrameMemberDesc) -> FrameMemberId {
        self.members.push(member);
        FrameMemberId(self.members.len() - 1)
    }

    /// Validate, segment the members and number the DOFs.
    pub fn build(self) -> Result<FrameModel, FrameError> {
        let n_user = self.positions.len();
        if let Some(e) = self.unknown {
            return Err(e);
        }
        for (i, p) in self.positions.iter().enumerate() {
            if !p.iter().all(|x| x.is_finite()) {
                return Err(FrameError::Geometry {
                    element: format!("node[{i}]"),
                    message: format!("position {p:?} is not finite"),
                });
            }
            let m = self.masses[i];
            if !(m.is_finite() && m >= 0.0) {
                return Err(FrameError::OutOfRange {
                    parameter: format!("node[{i}].mass"),
                    value: m,
                    range: "[0, inf) kg",
                });
            }
        }
        let mut positions = self.positions;
        let mut masses = self.masses;
        let mut fixed = self.fixed;
        let mut elements = Vec::new();
        let mut element_nodes = Vec::new();
        let mut members = Vec::with_capacity(self.members.len());
        for (mi, d) in self.members.iter().enumerate() {
            let name = format!("member[{mi}]");
            for (end, node) in [("a", d.a), ("b", d.b)] {
                if node.0 >= n_user {
                    return Err(FrameError::UnknownIndex {
                        element: format!("{name}.{end}"),
                        what: "node",
                        index: node.0,
                        count: n_user,
                    });
                }
            }
            if !(1..=MAX_SEGMENTS).contains(&d.segments) {
                return Err(FrameError::OutOfRange {
                    parameter: format!("{name}.segments"),
                    value: d.segments as f64,
                    range: "1..=10000",
                });
            }
            let xa = Vector3::from(positions[d.a.0]);
            let xb = Vector3::from(positions[d.b.0]);
            let n = d.segments;
            let mut stations = vec![d.a.0];
            for k in 1..n {
                let p = xa + (xb - xa) * (k as f64 / n as f64);
                positions.push([p.x, p.y, p.z]);
                masses.push(0.0);
                fixed.push([false; 6]);
                stations.push(positions.len() - 1);
            }
            stations.push(d.b.0);
            let first = elements.len();
            for k in 0..n {
                let (p, q) = (stations[k], stations[k + 1]);
                let mut e = FrameElement::new(
                    format!("{name}.segment[{k}]"),
                    positions[p],
                    positions[q],
                    d.section,
                    d.reference,
                )?;
                let releases = EndReleases {
                    a: if k == 0 { d.releases.a } else { [false; 3] },
                    b: if k + 1 == n { d.releases.b } else { [false; 3] },
                };
                if releases.any() {
                    e = e.with_releases(releases)?;
                }
                elements.push(e);
                element_nodes.push([p, q]);
            }
            members.push(FrameMember {
                a: d.a,
                b: d.b,
                stations,
                elements: first..elements.len(),
            });
        }
        let stiffness: Vec<Matrix12> = elements.iter().map(|e| e.stiffness()).collect();
        let bases = node_bases(positions.len(), &fixed, &element_nodes, &stiffness);
        let mut eq = Vec::with_capacity(bases.len());
        let mut n_eq = 0;
        for b in &bases {
            eq.push(n_eq);
            n_eq += b.ncols();
        }
        let first = envelope(&eq, &bases, &element_nodes);
        Ok(FrameModel {
            positions,
            masses,
            elements,
            element_nodes,
            members,
            bases,
            eq,
            n_eq,
            first,
        })
    }
}

/// A member of a [`FrameModel`] after segmentation.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameMember {
    /// First end node.
    pub a: FrameNodeId,
    /// Second end node.
    pub b: FrameNodeId,
    /// The nodes along the member from a to b (ends included).
    pub stations: Vec<usize>,
    /// Its elements in the model's element list, from a to b.
    pub elements: Range<usize>,
}

/// An immutable frame model (the analyses' input; results live in their own types).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameModel {
    positions: Vec<[f64; 3]>,
    masses: Vec<f64>,
    elements: Vec<FrameElement>,
    element_nodes: Vec<[usize; 2]>,
    members: Vec<FrameMember>,
    /// Per node: global DOF (6) = basis * node coordinates; columns are the node's
    /// equations in order.
    bases: Vec<DMatrix<f64>>,
    /// First equation of every node.
    eq: Vec<usize>,
    n_eq: usize,
    first: Vec<usize>,
}

impl FrameModel {
    /// Start a model.
    pub fn builder() -> FrameModelBuilder {
        FrameModelBuilder::new()
    }

    /// Node positions (user nodes first, then the interior nodes of each member).
    pub fn positions(&self) -> &[[f64; 3]] {
        &self.positions
    }

    /// The members.
    pub fn members(&self) -> &[FrameMember] {
        &self.members
    }

    /// The elements.
    pub fn elements(&self) -> &[FrameElement] {
        &self.elements
    }

    /// The two nodes of every element.
    pub fn element_nodes(&self) -> &[[usize; 2]] {
        &self.element_nodes
    }

    /// Number of equations.
    pub fn equations(&self) -> usize {
        self.n_eq
    }

    /// The `6 x k` basis of a node's `k` equations: global DOFs = basis * coordinates.
    pub fn node_basis(&self, node: usize) -> &DMatrix<f64> {
        &self.bases[node]
    }

    /// The equations of an element's two nodes and the `12 x (ka + kb)` map from them to
    /// the element's global DOFs.
    fn element_map(&self, e: usize) -> (Vec<usize>, DMatrix<f64>) {
        let [p, q] = self.element_nodes[e];
        let (bp, bq) = (&self.bases[p], &self.bases[q]);
        let (kp, kq) = (bp.ncols(), bq.ncols());
        let mut map = DMatrix::zeros(12, kp + kq);
        map.view_mut((0, 0), (6, kp)).copy_from(bp);
        map.view_mut((6, kp), (6, kq)).copy_from(bq);
        let eqs = (self.eq[p]..self.eq[p] + kp)
            .chain(self.eq[q]..self.eq[q] + kq)
            .collect();
        (eqs, map)
    }

    fn assemble(&self, element: impl Fn(&FrameElement) -> Matrix12) -> SkylineMatrix {
        let mut k = SkylineMatrix::new(self.first.clone());
        for (ei, e) in self.elements.iter().enumerate() {
            let (eqs, map) = self.element_map(ei);
            let ke = element(e);
            let ke = DMatrix::from_fn(12, 12, |i, j| ke[(i, j)]);
            let kr = map.transpose() * ke * &map;
            for (i, &gi) in eqs.iter().enumerate() {
                for (j, &gj) in eqs.iter().enumerate() {
                    if gi >= gj {
                        k.add(gi, gj, kr[(i, j)]);
                    }
                }
            }
        }
        k
    }

    /// The assembled stiffness.
    pub fn stiffness(&self) -> SkylineMatrix {
        self.assemble(|e| e.stiffness())
    }

    /// The assembled mass (element masses plus nodal point masses).
    pub fn mass(&self, model: MassModel, rotary_inertia: bool) -> SkylineMatrix {
        let mut m = self.assemble(|e| e.mass(model, rotary_inertia));
        for (node, &mass) in self.masses.iter().enumerate() {
            if mass == 0.0 {
                continue;
            }
            let b = &self.bases[node];
            let mt = b.rows(0, 3).transpose() * b.rows(0, 3) * mass;
            for i in 0..b.ncols() {
                for j in 0..=i {
                    m.add(self.eq[node] + i, self.eq[node] + j, mt[(i, j)]);
                }
            }
        }
        m
    }

    /// Add the global 12-vector `f` of element `e` to an equation-space vector.
    pub(crate) fn scatter_element(&self, e: usize, f: &super::frame::Vector12, out: &mut [f64]) {
        let (eqs, map) = self.element_map(e);
        let fe = nalgebra::DVector::from_fn(12, |i, _| f[i]);
        let fr = map.transpose() * fe;
        for (i, &g) in eqs.iter().enumerate() {
            out[g] += fr[i];
        }
    }

    /// Add a global nodal load `[Fx, Fy, Fz, Mx, My, Mz]` to an equation-space vector.
    pub(crate) fn scatter_node(&self, node: usize, f: &[f64; 6], out: &mut [f64]) {
        let b = &self.bases[node];
        for j in 0..b.ncols() {
            out[self.eq[node] + j] += (0..6).map(|i| b[(i, j)] * f[i]).sum::<f64>();
        }
    }

    /// The global 6-DOF displacement of every node from an equation-space vector.
    pub fn node_dofs(&self, x: &[f64]) -> Vec<[f64; 6]> {
        self.bases
            .iter()
            .zip(&self.eq)
            .map(|(b, &e0)| {
                let mut u = [0.0; 6];
                for (i, ui) in u.iter_mut().enumerate() {
                    *ui = (0..b.ncols()).map(|j| b[(i, j)] * x[e0 + j]).sum();
                }
                u
            })
            .collect()
    }

    /// The node and DOF name of an equation (for errors).
    pub(crate) fn describe(&self, equation: usize) -> (usize, &'static str) {
        let node = self
            .eq
            .partition_point(|&e| e <= equation)
            .saturating_sub(1);
        let b = &self.bases[node];
        let col = equation - self.eq[node];
        let dof = (0..6)
            .max_by(|&i, &j| b[(i, col)].abs().total_cmp(&b[(j, col)].abs()))
            .unwrap_or(0);
        (node, DOF_NAMES[dof])
    }
}

/// Each node's equation basis: its free translations (global axes), then the rotations
/// some element holds among its free global rotation axes.
fn node_bases(
    nodes: usize,
    fixed: &[DofMask],
    element_nodes: &[[usize; 2]],
    stiffness: &[Matrix12],
) -> Vec<DMatrix<f64>> {
    let mut rot = vec![Matrix3::<f64>::zeros(); nodes];
    for (k, en) in stiffness.iter().zip(element_nodes) {
        for (end, &node) in en.iter().enumerate() {
            let o = 6 * end + 3;
            rot[node] += k.fixed_view::<3, 3>(o, o);
        }
    }
    (0..nodes)
        .map(|node| {
            let mut cols: Vec<[f64; 6]> = Vec::new();
            for axis in 0..3 {
                if !fixed[node][axis] {
                    let mut c = [0.0; 6];
                    c[axis] = 1.0;
                    cols.push(c);
                }
            }
            let fixed_rot = [fixed[node][3], fixed[node][4], fixed[node][5]];
            for r in held_rotations(fixed_rot, &rot[node]) {
                cols.push([0.0, 0.0, 0.0, r[0], r[1], r[2]]);
            }
            DMatrix::from_fn(6, cols.len(), |i, j| cols[j][i])
        })
        .collect()
}

/// The rotation directions (global, unit) a node keeps as equations: the unsupported
/// global axes when the summed rotational stiffness `rot` holds all of them, else the
/// eigenvectors of `rot` on the free axes that it holds (above [`UNHELD`] of its largest
/// entry). A rotation nothing holds is dropped.
pub(crate) fn held_rotations(fixed: [bool; 3], rot: &Matrix3<f64>) -> Vec<[f64; 3]> {
    let free: Vec<usize> = (0..3).filter(|&a| !fixed[a]).collect();
    let s = DMatrix::from_fn(free.len(), free.len(), |i, j| rot[(free[i], free[j])]);
    let scale = s.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let full = (0..free.len()).all(|i| s[(i, i)] > UNHELD * scale)
        && (free.len() < 2 || s.clone().cholesky().is_some());
    let mut out = Vec::new();
    if scale > 0.0 && full {
        for &a in &free {
            let mut c = [0.0; 3];
            c[a] = 1.0;
            out.push(c);
        }
    } else if scale > 0.0 {
        let eig = SymmetricEigen::new(s);
        for k in 0..free.len() {
            if eig.eigenvalues[k] > UNHELD * scale {
                let mut c = [0.0; 3];
                for (i, &a) in free.iter().enumerate() {
                    c[a] = eig.eigenvectors[(i, k)];
                }
                out.push(c);
            }
        }
    }
    out
}

/// Skyline envelope: every equation's first coupled equation.
fn envelope(eq: &[usize], bases: &[DMatrix<f64>], element_nodes: &[[usize; 2]]) -> Vec<usize> {
    let n_eq: usize = bases.iter().map(|b| b.ncols()).sum();
    let mut first: Vec<usize> = (0..n_eq).collect();
    let range = |node: usize| eq[node]..eq[node] + bases[node].ncols();
    for node in 0..bases.len() {
        let r = range(node);
        for e in r.clone() {
            first[e] = first[e].min(r.start);
        }
    }
    for &[p, q] in element_nodes {
        let (rp, rq) = (range(p), range(q));
        let lo = rp.start.min(rq.start);
        for e in rp.chain(rq) {
            first[e] = first[e].min(lo);
        }
    }
    first
}
