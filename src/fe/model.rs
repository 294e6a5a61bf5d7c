//! The finite-element view of a [`Structure`]: DOF numbering, element masks, assembly.

use nalgebra::Vector3;

use super::frame_parts::{EndAt, FrameParts};
use super::skyline::SkylineMatrix;
use super::FeError;
use crate::structure::{Boundary, NodeId, Structure, StructureError};

/// Relative pivot below which the stiffness is declared singular.
pub const SINGULAR_PIVOT: f64 = 1e-12;

/// Which members and cables take part in an assembly (true = active).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ElementMask {
    /// One flag per member.
    pub members: Vec<bool>,
    /// One flag per cable (false = slack or removed).
    pub cables: Vec<bool>,
    /// One flag per node: whether its fitting mass is assembled.
    pub node_masses: Vec<bool>,
    /// One flag per friction joint: whether a seat's rotation is held (stuck; `false`:
    /// slipping, the seat's tie left out). Axial joints ignore it.
    pub seats: Vec<bool>,
}

impl ElementMask {
    /// Whether joint `joint`'s seat tie is assembled (stuck; true for a joint it does not
    /// list).
    pub fn seat_held(&self, joint: usize) -> bool {
        self.seats.get(joint).copied().unwrap_or(true)
    }

    /// Every member and cable active.
    pub fn all(s: &Structure) -> Self {
        Self {
            members: vec![true; s.members().len()],
            cables: vec![true; s.cables().len()],
            node_masses: vec![true; s.nodes().len()],
            seats: vec![true; s.friction_joints().len()],
        }
    }
}

/// An axial element (member or cable) in assembly form.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Element {
    pub a: usize,
    pub b: usize,
    pub n: Vector3<f64>,
    pub k: f64,
    pub mass: f64,
}

/// How mass is distributed along members.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MassModel {
    /// Consistent bar mass (m/6 [2 1; 1 2] per direction): converges from above.
    #[default]
    Consistent,
    /// Half the member mass at each end node.
    Lumped,
}

/// DOF numbering of a structure: friction-joint sliders follow their pin (stuck joints,
/// slip offsets enter as imposed relative displacements), supported DOFs are removed.
#[derive(Clone, Debug)]
pub struct Model<'s> {
    pub(crate) s: &'s Structure,
    /// Master node of every node (a slider maps to the root of its pin chain).
    pub(crate) master: Vec<usize>,
    /// Equation numbers of every node's x, y, z (through its master); None = fixed.
    pub(crate) eq: Vec<[Option<usize>; 3]>,
    pub(crate) n_eq: usize,
    pub(crate) elements: Vec<Element>,
    pub(crate) first: Vec<usize>,
    /// Joints whose slip offsets move each node (slider chain up to its master).
    pub(crate) chain: Vec<Vec<usize>>,
    /// DOFs fixed by the automatic 3-2-1 restraint of a free structure, as (node, axis).
    pub(crate) auto_fixed: Vec<(usize, usize)>,
    /// The frame members' elements and equations (`None`: a truss-only model).
    pub(crate) frames: Option<FrameParts>,
}

impl<'s> Model<'s> {
    /// Number the DOFs of a structure. A free-free structure gets a statically
    /// determinate 3-2-1 restraint when `restrain_free` is set (statics); modes use none.
    pub fn new(s: &'s Structure, restrain_free: bool) -> Result<Self, FeError> {
        let n = s.nodes().len();
        let mut pin_of = vec![None; n];
        for (ji, j) in s.friction_joints().iter().enumerate() {
            pin_of[j.slider.0] = Some((j.pin.0, ji));
        }
        let mut master = vec![0; n];
        let mut chain = vec![Vec::new(); n];
        for i in 0..n {
            let mut cur = i;
            let mut steps = 0;
            while let Some((p, ji)) = pin_of[cur] {
                chain[i].push(ji);
                cur = p;
                steps += 1;
                if steps > n {
                    return Err(FeError::Structure(StructureError::JointTopology {
                        joint: s.friction_joints()[ji].name.clone(),
                        node: s.nodes()[i].name.clone(),
                    }));
                }
            }
            master[i] = cur;
        }
        let mut elements = Vec::with_capacity(s.members().len() + s.cables().len());
        for m in s.members() {
            let d = s.node(m.b).position - s.node(m.a).position;
            elements.push(Element {
                a: m.a.0,
                b: m.b.0,
                n: d / d.norm(),
                k: m.axial_stiffness(),
                mass: m.mass(),
            });
        }
        for c in s.cables() {
            let d = s.node(c.b).position - s.node(c.a).position;
            elements.push(Element {
                a: c.a.0,
                b: c.b.0,
                n: d / d.norm(),
                k: c.axial_stiffness(),
                mass: c.mass(),
            });
        }
        // Fixed DOFs per master node.
        let mut fixed = vec![[false; 3]; n];
        for sp in s.supports() {
            let f = sp.fixed.as_array();
            for k in 0..3 {
                fixed[sp.node.0][k] |= f[k];
            }
        }
        let mut auto_fixed = Vec::new();
        if restrain_free && s.boundary() == Boundary::Free {
            auto_fixed = auto_restraint(s, &master);
            for &(node, axis) in &auto_fixed {
                fixed[node][axis] = true;
            }
        }
        let mut frames = if s.has_frames() {
            Some(FrameParts::new(s)?)
        } else {
            None
        };
        let (eq, n_eq, first) = match frames.as_mut() {
            None => number_truss(n, &master, &fixed, &elements),
            Some(fp) => number_mixed(s, &master, &fixed, &elements, fp),
        };
        Ok(Self {
            s,
            master,
            eq,
            n_eq,
            elements,
            first,
            chain,
            auto_fixed,
            frames,
        })
    }

    /// The structure.
    pub fn structure(&self) -> &'s Structure {
        self.s
    }

    /// Number of equations (free DOFs).
    pub fn equations(&self) -> usize {
        self.n_eq
    }

    /// Equation number of a node's DOF along axis 0/1/2, None when fixed.
    pub fn equation(&self, node: NodeId, axis: usize) -> Option<usize> {
        self.eq[node.0][axis]
    }

    /// The DOFs fixed automatically for a free structure, as (node, axis).
    pub fn auto_restraint(&self) -> Vec<(NodeId, usize)> {
        self.auto_fixed
            .iter()
            .map(|&(n, a)| (NodeId(n), a))
            .collect()
    }

    pub(crate) fn is_active(&self, mask: &ElementMask, e: usize) -> bool {
        let nm = self.s.members().len();
        if e < nm {
            mask.members[e]
        } else {
            mask.cables[e - nm]
        }
    }

    /// Assemble the stiffness matrix of the active elements plus support springs.
    pub fn stiffness(&self, mask: &ElementMask) -> SkylineMatrix {
        let mut k = SkylineMatrix::new(self.first.clone());
        for (ei, e) in self.elements.iter().enumerate() {
            if !self.is_active(mask, ei) || self.is_frame(ei) {
                continue;
            }
            let nn = e.n * e.n.transpose() * e.k;
            self.add_pair_block(&mut k, e.a, e.b, &nn);
        }
        for sp in self.s.supports() {
            for i in 0..3 {
                if let Some(e) = self.eq[sp.node.0][i] {
                    k.add(e, e, sp.springs[i]);
                }
            }
        }
        if let Some(fp) = &self.frames {
            for (e, el) in fp.elements.iter().enumerate() {
                if mask.members[fp.element_member[e]] {
                    fp.assemble(e, &self.eq, &el.stiffness(), &mut k);
                }
            }
            for tie in &fp.seats {
                if mask.seat_held(tie.joint) {
                    tie.assemble(&fp.node_rotations, &fp.node_rot_eq, &mut k);
                }
            }
            self.ground_unheld(&mut k, 1.0);
        }
        k
    }

    /// Add `[g -g; -g g]` between the translations of nodes `a` and `b` (lower triangle):
    /// a two-node element's 3x3 block (stiffness, or geometric stiffness).
    pub(crate) fn add_pair_block(
        &self,
        k: &mut SkylineMatrix,
        a: usize,
        b: usize,
        g: &nalgebra::Matrix3<f64>,
    ) {
        for (p, sp) in [(a, 1.0), (b, -1.0)] {
            for (q, sq) in [(a, 1.0), (b, -1.0)] {
                for i in 0..3 {
                    for j in 0..3 {
                        if let (Some(ei), Some(ej)) = (self.eq[p][i], self.eq[q][j]) {
                            if ei >= ej {
                                k.add(ei, ej, sp * sq * g[(i, j)]);
                            }
                        }
                    }
                }
            }
        }
    }

    /// Give the frame equations that nothing holds (those of removed frame members: their
    /// interior stations, own end rotations, node rotations only they held) the diagonal
    /// `value`, decoupled: they stay at zero and carry nothing.
    fn ground_unheld(&self, k: &mut SkylineMatrix, value: f64) {
        let Some(fp) = &self.frames else { return };
        let eqs = fp
            .interior_eq
            .iter()
            .flat_map(|&q| q..q + 6)
            .chain(fp.own_eq.iter().flatten().copied())
            .chain(fp.node_rot_eq.iter().flatten().copied());
        for q in eqs {
            if k.get(q, q) == 0.0 {
                k.add(q, q, value);
            }
        }
    }

    /// Whether element `ei` (member or cable) is a frame member (assembled as beams).
    pub(crate) fn is_frame(&self, ei: usize) -> bool {
        self.s.members().get(ei).is_some_and(|m| m.frame.is_some())
    }

    /// Rotation of every structure node (zero without rotation equations).
    pub fn node_rotations(&self, x: &[f64]) -> Vec<Vector3<f64>> {
        match &self.frames {
            Some(fp) => fp.node_rotations(x),
            None => vec![Vector3::zeros(); self.s.nodes().len()],
        }
    }

    /// Translation of every interior station of the frame members (member by member, from
    /// end a to end b) from an equation vector.
    pub fn interior_displacements(&self, x: &[f64]) -> Vec<Vector3<f64>> {
        match &self.frames {
            Some(fp) => fp
                .interior_eq
                .iter()
                .map(|&q| Vector3::new(x[q], x[q + 1], x[q + 2]))
                .collect(),
            None => Vec::new(),
        }
    }

    /// Positions of the interior stations of the frame members.
    pub fn interior_positions(&self) -> Vec<Vector3<f64>> {
        self.frames
            .as_ref()
            .map(|fp| fp.interior.clone())
            .unwrap_or_default()
    }

    /// Assemble the mass matrix: fitting masses plus member and cable masses.
    pub fn mass(&self, mask: &ElementMask, model: MassModel) -> SkylineMatrix {
        let mut m = SkylineMatrix::new(self.first.clone());
        for (i, node) in self.s.nodes().iter().enumerate() {
            if !mask.node_masses[i] {
                continue;
            }
            for k in 0..3 {
                if let Some(e) = self.eq[i][k] {
                    m.add(e, e, node.mass);
                }
            }
        }
        for (ei, e) in self.elements.iter().enumerate() {
            // Removed members keep no mass either; slack cables keep theirs.
            let nm = self.s.members().len();
            if ei < nm && (!mask.members[ei] || self.is_frame(ei)) {
                continue;
            }
            let (diag, off) = match model {
                MassModel::Consistent => (e.mass / 3.0, e.mass / 6.0),
                MassModel::Lumped => (e.mass / 2.0, 0.0),
            };
            for k in 0..3 {
                let ea = self.eq[e.a][k];
                let eb = self.eq[e.b][k];
                if let Some(x) = ea {
                    m.add(x, x, diag);
                }
                if let Some(x) = eb {
                    m.add(x, x, diag);
                }
                if let (Some(x), Some(y)) = (ea, eb) {
                    if x == y {
                        m.add(x, x, 2.0 * off);
                    } else {
                        m.add(x, y, off);
                    }
                }
            }
        }
        self.frame_mass(mask, model, &mut m);
        m
    }

    /// The frame members' element masses (consistent or lumped, no rotary inertia).
    fn frame_mass(&self, mask: &ElementMask, model: MassModel, m: &mut SkylineMatrix) {
        if let Some(fp) = &self.frames {
            for (e, el) in fp.elements.iter().enumerate() {
                if mask.members[fp.element_member[e]] {
                    fp.assemble(e, &self.eq, &el.mass(model, false), m);
                }
            }
            // Far above any mode with the unit stiffness of `ground_unheld`.
            self.ground_unheld(m, 1e-30);
        }
    }

    /// The slip-offset displacement of every node relative to its master, for the given
    /// slip of every friction joint (a seat's slip is a rotation: it moves no node).
    pub fn offsets(&self, slips: &[f64]) -> Vec<Vector3<f64>> {
        let js = self.s.friction_joints();
        self.chain
            .iter()
            .map(|ch| {
                ch.iter()
                    .filter(|&&j| !js[j].kind.is_rotation())
                    .fold(Vector3::zeros(), |acc, &j| {
                        acc + js[j].axis.into_inner() * slips[j]
                    })
            })
            .collect()
    }

    /// Nodal displacement of every node from an equation-space vector plus offsets.
    pub fn node_displacements(&self, x: &[f64], offsets: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
        (0..self.s.nodes().len())
            .map(|i| {
                let mut u = offsets[i];
                for k in 0..3 {
                    if let Some(e) = self.eq[i][k] {
                        u[k] += x[e];
                    }
                }
                u
            })
            .collect()
    }

    /// Add a nodal force vector to an equation-space right-hand side.
    pub(crate) fn scatter(&self, rhs: &mut [f64], node: usize, f: &Vector3<f64>) {
        for k in 0..3 {
            if let Some(e) = self.eq[node][k] {
                rhs[e] += f[k];
            }
        }
    }
}

/// Equation numbers of a truss-only model: translations of the master nodes in reverse
/// Cuthill-McKee order; the skyline envelope.
fn number_truss(
    n: usize,
    master: &[usize],
    fixed: &[[bool; 3]],
    elements: &[Element],
) -> (Vec<[Option<usize>; 3]>, usize, Vec<usize>) {
    let order = rcm(n, master, elements);
    let mut eq_master = vec![[None; 3]; n];
    let mut n_eq = 0;
    for &p in &order {
        for k in 0..3 {
            if !fixed[p][k] {
                eq_master[p][k] = Some(n_eq);
                n_eq += 1;
            }
        }
    }
    let eq: Vec<[Option<usize>; 3]> = (0..n).map(|i| eq_master[master[i]]).collect();
    let mut first: Vec<usize> = (0..n_eq).collect();
    for i in 0..n {
        couple(&mut first, &translations(&eq, i, i));
    }
    for e in elements {
        couple(&mut first, &translations(&eq, e.a, e.b));
    }
    (eq, n_eq, first)
}

/// The translation equations of nodes `p` and `q`.
fn translations(eq: &[[Option<usize>; 3]], p: usize, q: usize) -> Vec<usize> {
    let mut v: Vec<usize> = eq[p].iter().flatten().copied().collect();
    if q != p {
        v.extend(eq[q].iter().flatten());
    }
    v
}

/// Widen the envelope so that the equations `eqs` are coupled to each other.
fn couple(first: &mut [usize], eqs: &[usize]) {
    if let Some(lo) = eqs.iter().copied().min() {
        for &e in eqs {
            first[e] = first[e].min(lo);
        }
    }
}

/// Equation numbers of a mixed truss/frame model: structure nodes and interior stations in
/// reverse Cuthill-McKee order over the axial and frame elements; per structure node its
/// translations (masters), rotations and the own equations of the pinned and ball ends at
/// it; six per interior station.
fn number_mixed(
    s: &Structure,
    master: &[usize],
    fixed: &[[bool; 3]],
    elements: &[Element],
    fp: &mut FrameParts,
) -> (Vec<[Option<usize>; 3]>, usize, Vec<usize>) {
    let n = s.nodes().len();
    let groups = n + fp.interior.len();
    let group = |e: EndAt| match e {
        EndAt::Node(i) => i,
        EndAt::Interior(i) => n + i,
    };
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); groups];
    let mut link = |p: usize, q: usize| {
        if p != q {
            adj[p].push(q);
            adj[q].push(p);
        }
    };
    for (ei, e) in elements.iter().enumerate() {
        if s.members().get(ei).is_none_or(|m| m.frame.is_none()) {
            link(master[e.a], master[e.b]);
        }
    }
    for ends in &fp.ends {
        let [a, b] = ends.map(group);
        link(a, b);
        for g in [a, b] {
            if g < n {
                link(g, master[g]);
            }
        }
    }
    let candidates: Vec<usize> = (0..groups)
        .filter(|&g| g >= n || master[g] == g || !fp.node_rotations[g].is_empty())
        .collect();
    let order = rcm_order(adj, &candidates);
    let mut eq_master = vec![[None; 3]; n];
    fp.node_rot_eq = vec![Vec::new(); n];
    fp.interior_eq = vec![0; fp.interior.len()];
    fp.own_eq = vec![Vec::new(); fp.own.len()];
    let mut n_eq = 0;
    let mut next = |count: usize| {
        let r = (n_eq..n_eq + count).collect::<Vec<_>>();
        n_eq += count;
        r
    };
    for &g in &order {
        if g >= n {
            fp.interior_eq[g - n] = next(6)[0];
            continue;
        }
        if master[g] == g {
            for k in 0..3 {
                if !fixed[g][k] {
                    eq_master[g][k] = Some(next(1)[0]);
                }
            }
        }
        fp.node_rot_eq[g] = next(fp.node_rotations[g].len());
        for (o, own) in fp.own.iter().enumerate() {
            if own.node == g {
                fp.own_eq[o] = next(own.dirs.len());
            }
        }
    }
    let eq: Vec<[Option<usize>; 3]> = (0..n).map(|i| eq_master[master[i]]).collect();
    let mut first: Vec<usize> = (0..n_eq).collect();
    for i in 0..n {
        let mut v = translations(&eq, i, i);
        v.extend(&fp.node_rot_eq[i]);
        couple(&mut first, &v);
    }
    for (ei, e) in elements.iter().enumerate() {
        if s.members().get(ei).is_none_or(|m| m.frame.is_none()) {
            couple(&mut first, &translations(&eq, e.a, e.b));
        }
    }
    for e in 0..fp.elements.len() {
        couple(&mut first, &fp.element_map(e, &eq).0);
    }
    for tie in &fp.seats {
        let eqs: Vec<usize> = tie
            .columns(&fp.node_rotations, &fp.node_rot_eq)
            .iter()
            .map(|c| c.0)
            .collect();
        couple(&mut first, &eqs);
    }
    (eq, n_eq, first)
}

/// A 3-2-1 restraint on master nodes: node p fully, two DOFs of the farthest node q, one
/// DOF of the node r farthest from line pq.
fn auto_restraint(s: &Structure, master: &[usize]) -> Vec<(usize, usize)> {
    let masters: Vec<usize> = (0..s.nodes().len()).filter(|&i| master[i] == i).collect();
    let Some(&p) = masters.first() else {
        return Vec::new();
    };
    let x = |i: usize| s.nodes()[i].position;
    let mut out = vec![(p, 0), (p, 1), (p, 2)];
    let q = masters
        .iter()
        .copied()
        .max_by(|&a, &b| (x(a) - x(p)).norm().total_cmp(&(x(b) - x(p)).norm()));
    let Some(q) = q.filter(|&q| (x(q) - x(p)).norm() > 0.0) else {
        return out;
    };
    let d = (x(q) - x(p)).normalize();
    let mut axes = [0usize, 1, 2];
    axes.sort_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()));
    out.push((q, axes[0]));
    out.push((q, axes[1]));
    let dist = |i: usize| {
        let v = x(i) - x(p);
        (v - d * v.dot(&d)).norm()
    };
    if let Some(r) = masters
        .iter()
        .copied()
        .max_by(|&a, &b| dist(a).total_cmp(&dist(b)))
        .filter(|&r| dist(r) > 1e-9 * (x(q) - x(p)).norm())
    {
        let normal = d.cross(&(x(r) - x(p))).normalize();
        let ax = (0..3)
            .max_by(|&a, &b| normal[a].abs().total_cmp(&normal[b].abs()))
            .unwrap_or(2);
        out.push((r, ax));
    }
    out
}

/// Reverse Cuthill-McKee ordering of the master nodes (slaves are skipped).
fn rcm(n: usize, master: &[usize], elements: &[Element]) -> Vec<usize> {
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    for e in elements {
        let (p, q) = (master[e.a], master[e.b]);
        if p != q {
            adj[p].push(q);
            adj[q].push(p);
        }
    }
    let masters: Vec<usize> = (0..n).filter(|&i| master[i] == i).collect();
    rcm_order(adj, &masters)
}

/// Reverse Cuthill-McKee ordering of the `candidates` of a graph (adjacency lists).
fn rcm_order(mut adj: Vec<Vec<usize>>, masters: &[usize]) -> Vec<usize> {
    let n = adj.len();
    for a in adj.iter_mut() {
        a.sort_unstable();
        a.dedup();
    }
    let deg: Vec<usize> = adj.iter().map(|a| a.len()).collect();
    let mut seen = vec![false; n];
    let mut order = Vec::with_capacity(n);
    // Start each component at a pseudo-peripheral node: lowest degree, then BFS twice.
    while let Some(start) = masters
        .iter()
        .copied()
        .filter(|&i| !seen[i])
        .min_by_key(|&i| (deg[i], i))
    {
        let far = bfs_last(start, &adj);
        let comp_start = bfs_last(far, &adj);
        let root = if seen[comp_start] { start } else { comp_start };
        let begin = order.len();
        seen[root] = true;
        order.push(root);
        let mut head = begin;
        while head < order.len() {
            let v = order[head];
            head += 1;
            let mut nb: Vec<usize> = adj[v].iter().copied().filter(|&w| !seen[w]).collect();
            nb.sort_by_key(|&w| (deg[w], w));
            for w in nb {
                seen[w] = true;
                order.push(w);
            }
        }
    }
    order.reverse();
    order
}

fn bfs_last(start: usize, adj: &[Vec<usize>]) -> usize {
    let mut seen = std::collections::BTreeSet::new();
    let mut q = std::collections::VecDeque::new();
    q.push_back(start);
    seen.insert(start);
    let mut last = start;
    while let Some(v) = q.pop_front() {
        last = v;
        for &w in &adj[v] {
            if seen.insert(w) {
                q.push_back(w);
            }
        }
    }
    last
}
