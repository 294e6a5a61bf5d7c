//! The frame members of a mixed truss/frame [`Model`](super::Model): their segmented
//! elements, the rotational equations they need and the map from each element end to
//! the model's equations.
//!
//! Only a structure with frame members gets any of this: a truss-only model numbers its
//! translations exactly as before. With frame members:
//!
//! * every segment is a [`FrameElement`] (default section axes, no releases); the
//!   `segments - 1` interior stations of a member are nodes with six equations of their own;
//! * a structure node gets rotation equations in the directions its frame ends hold: a
//!   moment-connected end holds all three, a pinned end the two normal to its pin axis, a
//!   ball end none; rotations fixed by a support are not equations;
//! * a pinned end adds one equation of its own (the end's rotation relative to the node
//!   about the pin axis), a ball end three (its rotation about the global axes);
//! * a friction joint ties translations; a seat (pin or ball) also ties the relative
//!   rotation of its slider and pin nodes while it sticks ([`super::seat_tie`]).

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::frame::{FrameElement, Matrix12, Vector12};
use super::frame_model::held_rotations;
use super::frame_section::FrameThermal;
use super::seat_tie::{seat_ties, SeatTie};
use super::FeError;
use crate::structure::{EndConnection, Structure};

/// One column of an element end's map: an equation and the global DOF direction
/// `[ux, uy, uz, rx, ry, rz]` it moves.
pub(crate) type Column = (usize, [f64; 6]);

/// Where an element end sits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum EndAt {
    /// A structure node.
    Node(usize),
    /// An interior station (index into `FrameParts::interior`).
    Interior(usize),
}

/// An end's own rotation DOFs (not shared with its node).
#[derive(Clone, Debug)]
pub(crate) struct OwnEnd {
    /// The structure node it sits at.
    pub node: usize,
    /// The member and end (0 = a, 1 = b).
    pub member: usize,
    pub end: usize,
    /// Global rotation directions of its own equations.
    pub dirs: Vec<[f64; 3]>,
}

/// The frame part of a model.
#[derive(Clone, Debug, Default)]
pub(crate) struct FrameParts {
    /// All segment elements, member by member.
    pub elements: Vec<FrameElement>,
    /// The structure member of every element.
    pub element_member: Vec<usize>,
    /// The two ends of every element.
    pub ends: Vec<[EndAt; 2]>,
    /// Per structure member: its elements (empty for axial members).
    pub member_elements: Vec<std::ops::Range<usize>>,
    /// Interior stations: position.
    pub interior: Vec<Vector3<f64>>,
    /// Rotation directions of every structure node (empty: none).
    pub node_rotations: Vec<Vec<[f64; 3]>>,
    /// Ends with DOFs of their own (pinned and ball ends).
    pub own: Vec<OwnEnd>,
    /// Equation columns, filled by the numbering: per structure node its rotation
    /// equations; per interior station its six; per own end its equations.
    pub node_rot_eq: Vec<Vec<usize>>,
    pub interior_eq: Vec<usize>,
    pub own_eq: Vec<Vec<usize>>,
    /// The rotational ties of the seats (stuck unless the mask releases them).
    pub seats: Vec<SeatTie>,
}

impl FrameParts {
    /// Segment the frame members of `s` and decide which rotations each node holds.
    pub fn new(s: &Structure) -> Result<Self, FeError> {
        let mut p = FrameParts {
            member_elements: vec![0..0; s.members().len()],
            node_rotations: vec![Vec::new(); s.nodes().len()],
            ..Default::default()
        };
        let mut held = vec![Matrix3::<f64>::zeros(); s.nodes().len()];
        for (mi, m) in s.members().iter().enumerate() {
            let Some(f) = &m.frame else { continue };
            let xa = s.node(m.a).position;
            let xb = s.node(m.b).position;
            let n = f.segments;
            let first = p.elements.len();
            let mut prev = EndAt::Node(m.a.0);
            for k in 0..n {
                let q = if k + 1 == n {
                    EndAt::Node(m.b.0)
                } else {
                    p.interior
                        .push(xa + (xb - xa) * ((k + 1) as f64 / n as f64));
                    EndAt::Interior(p.interior.len() - 1)
                };
                let at = |e: EndAt| match e {
                    EndAt::Node(i) => s.nodes()[i].position,
                    EndAt::Interior(i) => p.interior[i],
                };
                let (pa, pb) = (at(prev), at(q));
                let e = FrameElement::new(
                    format!("member `{}` segment {k}", m.name),
                    [pa.x, pa.y, pa.z],
                    [pb.x, pb.y, pb.z],
                    f.section,
                    None,
                )
                .map_err(|e| FeError::BadInput {
                    parameter: "frame member",
                    message: e.to_string(),
                })?;
                p.elements.push(e);
                p.element_member.push(mi);
                p.ends.push([prev, q]);
                prev = q;
            }
            p.member_elements[mi] = first..p.elements.len();
            for (end, node, el, off) in [(0, m.a.0, first, 3), (1, m.b.0, p.elements.len() - 1, 9)]
            {
                let k = p.elements[el].stiffness();
                let block: Matrix3<f64> = k.fixed_view::<3, 3>(off, off).into();
                match f.ends[end] {
                    EndConnection::Pinned { axis } => {
                        let a = axis.into_inner();
                        let proj = Matrix3::identity() - a * a.transpose();
                        held[node] += proj * block * proj;
                        p.own.push(OwnEnd {
                            node,
                            member: mi,
                            end,
                            dirs: vec![[a.x, a.y, a.z]],
                        });
                    }
                    EndConnection::Ball => p.own.push(OwnEnd {
                        node,
                        member: mi,
                        end,
                        dirs: vec![[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
                    }),
                    _ => held[node] += block,
                }
            }
        }
        p.seats = seat_ties(s, &mut held);
        let mut fixed = vec![[false; 3]; s.nodes().len()];
        for sp in s.supports() {
            for (f, r) in fixed[sp.node.0].iter_mut().zip(sp.rotations.as_array()) {
                *f |= r;
            }
        }
        for (node, h) in held.iter().enumerate() {
            p.node_rotations[node] = held_rotations(fixed[node], h);
        }
        Ok(p)
    }

    /// The own end of member `member` at end `end`, if it has one.
    fn own_of(&self, member: usize, end: usize) -> Option<usize> {
        self.own
            .iter()
            .position(|o| o.member == member && o.end == end)
    }

    /// The columns of element `e`'s end `end` (0 or 1), given the translation equations
    /// of the structure nodes.
    pub fn end_columns(&self, e: usize, end: usize, trans: &[[Option<usize>; 3]]) -> Vec<Column> {
        let mut cols = Vec::new();
        match self.ends[e][end] {
            EndAt::Interior(i) => {
                for k in 0..6 {
                    let mut d = [0.0; 6];
                    d[k] = 1.0;
                    cols.push((self.interior_eq[i] + k, d));
                }
            }
            EndAt::Node(node) => {
                for (k, eq) in trans[node].iter().enumerate() {
                    if let Some(eq) = eq {
                        let mut d = [0.0; 6];
                        d[k] = 1.0;
                        cols.push((*eq, d));
                    }
                }
                let member = self.element_member[e];
                let range = &self.member_elements[member];
                // Only the member's own end (its first or last element) has a connection.
                let member_end = if end == 0 && e == range.start {
                    Some(0)
                } else if end == 1 && e + 1 == range.end {
                    Some(1)
                } else {
                    None
                };
                let own = member_end.and_then(|me| self.own_of(member, me));
                let shares_node = own.is_none_or(|o| self.own[o].dirs.len() == 1);
                if shares_node {
                    for (r, eq) in self.node_rotations[node]
                        .iter()
                        .zip(&self.node_rot_eq[node])
                    {
                        cols.push((*eq, [0.0, 0.0, 0.0, r[0], r[1], r[2]]));
                    }
                }
                if let Some(o) = own {
                    for (r, eq) in self.own[o].dirs.iter().zip(&self.own_eq[o]) {
                        cols.push((*eq, [0.0, 0.0, 0.0, r[0], r[1], r[2]]));
                    }
                }
            }
        }
        cols
    }

    /// Element `e`'s equations and its `12 x k` map from them to its global DOFs.
    pub fn element_map(
        &self,
        e: usize,
        trans: &[[Option<usize>; 3]],
    ) -> (Vec<usize>, DMatrix<f64>) {
        let a = self.end_columns(e, 0, trans);
        let b = self.end_columns(e, 1, trans);
        let mut map = DMatrix::zeros(12, a.len() + b.len());
        let mut eqs = Vec::with_capacity(a.len() + b.len());
        for (j, (eq, d)) in a.iter().enumerate() {
            for i in 0..6 {
                map[(i, j)] = d[i];
            }
            eqs.push(*eq);
        }
        for (j, (eq, d)) in b.iter().enumerate() {
            for i in 0..6 {
                map[(6 + i, a.len() + j)] = d[i];
            }
            eqs.push(*eq);
        }
        (eqs, map)
    }

    /// The thermal state of element `e` from its member's mean temperature change `dt`
    /// (K) and through-section gradient vector `g` (K, pointing to the hot face; its
    /// components along the element's section axes are the face differences).
    pub fn thermal(&self, e: usize, dt: f64, g: &Vector3<f64>) -> FrameThermal {
        let r = self.elements[e].rotation();
        FrameThermal {
            mean: dt,
            gradient_y: r.row(1).transpose().dot(g),
            gradient_z: r.row(2).transpose().dot(g),
        }
    }

    /// Element `e`'s global 12-vector of end displacements from an equation vector `x`
    /// plus the slip offsets of its structure end nodes.
    pub fn element_displacements(
        &self,
        e: usize,
        trans: &[[Option<usize>; 3]],
        x: &[f64],
        offsets: &[Vector3<f64>],
    ) -> Vector12 {
        let (eqs, map) = self.element_map(e, trans);
        let xe = nalgebra::DVector::from_iterator(eqs.len(), eqs.iter().map(|&q| x[q]));
        let u = map * xe;
        let mut out = Vector12::from_fn(|i, _| u[i]);
        for (k, at) in self.ends[e].iter().enumerate() {
            if let EndAt::Node(node) = at {
                for i in 0..3 {
                    out[6 * k + i] += offsets[*node][i];
                }
            }
        }
        out
    }

    /// Scatter `map^T f` of element `e` into an equation vector.
    pub fn scatter(&self, e: usize, trans: &[[Option<usize>; 3]], f: &Vector12, out: &mut [f64]) {
        let (eqs, map) = self.element_map(e, trans);
        let fe = nalgebra::DVector::from_fn(12, |i, _| f[i]);
        let fr = map.transpose() * fe;
        for (i, &g) in eqs.iter().enumerate() {
            out[g] += fr[i];
        }
    }

    /// `map^T K map` of element matrix `k` scattered into a skyline (lower triangle).
    pub fn assemble(
        &self,
        e: usize,
        trans: &[[Option<usize>; 3]],
        k: &Matrix12,
        out: &mut super::SkylineMatrix,
    ) {
        let (eqs, map) = self.element_map(e, trans);
        let ke = DMatrix::from_fn(12, 12, |i, j| k[(i, j)]);
        let kr = map.transpose() * ke * &map;
        for (i, &gi) in eqs.iter().enumerate() {
            for (j, &gj) in eqs.iter().enumerate() {
                if gi >= gj {
                    out.add(gi, gj, kr[(i, j)]);
                }
            }
        }
    }

    /// The rotation of every structure node (zero where it has no rotation equations).
    pub fn node_rotations(&self, x: &[f64]) -> Vec<Vector3<f64>> {
        self.node_rotations
            .iter()
            .zip(&self.node_rot_eq)
            .map(|(dirs, eqs)| {
                dirs.iter().zip(eqs).fold(Vector3::zeros(), |acc, (d, &q)| {
                    acc + Vector3::from(*d) * x[q]
                })
            })
            .collect()
    }
}
