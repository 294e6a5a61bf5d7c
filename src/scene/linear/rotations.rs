//! Bodies that rotate in the linear assembly: six DOFs per rotating body (the translation
//! of its origin and a small rotation vector, world axes), and the rows that couple them.
//!
//! A scene with frame members or seats has, beside its point nodes (three DOFs, exactly as
//! in a truss), rotating bodies: the node bodies that carry merged frame ends or turn in a
//! seat, the rotors of split nodes (a point body and a rotor joined by a spherical joint
//! at the node) and the chains' own segment bodies. Their DOFs follow the point nodes':
//! nodes in node order (a rotating node body six, a point body three), then the rotors,
//! then each chain's bodies (frame order, end 0 to end 1; a merged end is its node's body).
//!
//! Every coupling is a row `g` on those DOFs (a linear functional of the displacements)
//! with a stiffness: energy `k (g . u - r)^2 / 2` with the rest value `r` affine in the
//! inputs (the channel temperatures, then each frame's two through-section differences).
//! They are the chains' joint axes (the linearisation of [`BeamChain::joint_linear`], the
//! one `beam_chain`'s own linear model uses), the locked axes of the pinned and ball ends,
//! the split nodes' spherical joints, the rotation axes a support locks, and each seat's
//! locked translations and rotations and its anchored slip rotations.

use nalgebra::{Matrix3, Matrix6, Vector3};

use super::assembly::perpendiculars;
use crate::fe::FrameThermal;
use crate::scene::beam_chain::{AxisSpring, BeamChain};
use crate::scene::frame_assembly::{node_mass_properties, split_node};
use crate::scene::{FrameEndJoint, NodeSupport, SceneModel, SeatKind};

/// Which rapier body a six-DOF block is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum BodyKey {
    /// The body of node `i` (it rotates).
    Node(usize),
    /// The rotor of split node `i`.
    Rotor(usize),
    /// Body `body` of frame `frame`'s chain (not a merged end).
    Chain { frame: usize, body: usize },
}

/// A rotating body on the DOFs.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BodyBlock {
    pub key: BodyKey,
    /// First of its six DOFs.
    pub dof: usize,
    /// Reference position of its origin (m, world).
    pub origin: Vector3<f64>,
    /// Mass matrix about its origin (world axes; kg, kg m, kg m^2).
    pub mass: Matrix6<f64>,
}

/// What a coupling row is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum CouplingKind {
    /// Axis `axis` (`[LinX .. AngZ]`, member axes) of joint `joint` of frame `frame`.
    ChainAxis {
        frame: usize,
        joint: usize,
        axis: usize,
    },
    /// A locked axis of frame `frame`'s pinned or ball end `end`.
    EndLock { frame: usize, end: usize },
    /// A translation of split node `node`'s spherical joint.
    SplitLock { node: usize },
    /// A rotation a support locks on node `node`'s body or rotor.
    RotationLock { node: usize },
    /// A locked translation or rotation of seat `seat`.
    SeatLock { seat: usize },
    /// Slip rotation `axis` of seat `seat` (a pin: its axis, 0; a ball: world x, y, z),
    /// held by its anchor.
    SeatAxis { seat: usize, axis: usize },
}

/// A coupling row (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Coupling {
    /// `(DOF, coefficient)` of the row `g`.
    pub terms: Vec<(usize, f64)>,
    pub kind: CouplingKind,
    /// Physical stiffness; `None`: a constraint (a consumer's penalty of `scale`).
    pub stiffness: Option<f64>,
    /// The stiffness scale of a constraint's penalty (N/m or N m/rad).
    pub scale: f64,
    /// Viscous damping (N s/m or N m s/rad).
    pub damping: f64,
    /// Rest value per unit input: `(input, value)`.
    pub rest: Vec<(usize, f64)>,
}

impl Coupling {
    /// `g . u`.
    pub fn value(&self, u: &[f64]) -> f64 {
        self.terms.iter().map(|&(d, c)| c * u[d]).sum()
    }

    /// Rest value at inputs `x`.
    pub fn rest_at(&self, x: &[f64]) -> f64 {
        self.rest.iter().map(|&(i, r)| r * x[i]).sum()
    }
}

/// The DOFs of a rotating scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct RotatingLayout {
    /// First DOF of each node's body (three for a point body, six for a rotating one).
    pub dof_of: Vec<Option<usize>>,
    /// Whether node `i`'s body block has six DOFs.
    pub node_rotates: Vec<bool>,
    /// First DOF of each split node's rotor.
    pub rotor_of: Vec<Option<usize>>,
    /// First DOF of each chain body (a merged end: its node's rotating body).
    pub chain_dof: Vec<Vec<Option<usize>>>,
    pub bodies: Vec<BodyBlock>,
    pub ndof: usize,
}

fn skew(r: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0)
}

/// The 6x6 mass about a body's origin of mass `m` with its centre of mass at `c` (from
/// the origin) and inertia `j` about the centre (world axes).
fn mass_about_origin(m: f64, c: Vector3<f64>, j: Matrix3<f64>) -> Matrix6<f64> {
    let s = skew(&c);
    let mut out = Matrix6::zeros();
    out.fixed_view_mut::<3, 3>(0, 0)
        .copy_from(&(Matrix3::identity() * m));
    out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s * m));
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&(s * m));
    out.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(j + s.transpose() * s * m));
    out
}

/// Mass block of node `i`'s rotating body (or rotor, `point_mass` 0) about the node.
/// (A node the scene could not give rotary inertia gets its point mass alone: the scene
/// refuses to build then, so no run meets it.)
fn node_block_mass(model: &SceneModel, i: usize, point_mass: f64) -> Matrix6<f64> {
    let Ok(p) = node_mass_properties(model, i, point_mass) else {
        return mass_about_origin(point_mass, Vector3::zeros(), Matrix3::zeros());
    };
    let c = p.local_com;
    let j = p.reconstruct_inertia_matrix();
    let jm = Matrix3::from_fn(|r, k| j.col(k)[r]);
    mass_about_origin(p.mass(), Vector3::new(c.x, c.y, c.z), jm)
}

fn merged_node(model: &SceneModel, fi: usize, k: usize) -> Option<usize> {
    let f = &model.frames()[fi];
    let n = f.chain.bodies().len();
    let end = match k {
        0 => 0,
        _ if k + 1 == n => 1,
        _ => return None,
    };
    (f.ends[end] == FrameEndJoint::Merged).then(|| f.node(end).0)
}

impl RotatingLayout {
    /// The layout of a scene with rotations (module documentation).
    pub fn new(model: &SceneModel) -> Self {
        let nn = model.nodes().len();
        let mut l = Self {
            dof_of: vec![None; nn],
            node_rotates: vec![false; nn],
            rotor_of: vec![None; nn],
            ..Self::default()
        };
        let rotates = |i: usize| model.node_rotations(i).iter().any(|x| *x);
        for (i, n) in model.nodes().iter().enumerate() {
            if n.support != NodeSupport::Free {
                continue;
            }
            l.dof_of[i] = Some(l.ndof);
            let six = rotates(i) && !split_node(model, i);
            if six {
                let mass = node_block_mass(model, i, n.mass);
                l.push(BodyKey::Node(i), Vector3::from(n.position), mass);
                l.node_rotates[i] = true;
            } else {
                l.ndof += 3;
            }
        }
        for (i, n) in model.nodes().iter().enumerate() {
            if l.dof_of[i].is_some() && rotates(i) && split_node(model, i) {
                l.rotor_of[i] = Some(l.ndof);
                let mass = node_block_mass(model, i, 0.0);
                l.push(BodyKey::Rotor(i), Vector3::from(n.position), mass);
            }
        }
        for (fi, f) in model.frames().iter().enumerate() {
            let r = f.chain.rotation();
            let mut dofs = Vec::with_capacity(f.chain.bodies().len());
            for (k, b) in f.chain.bodies().iter().enumerate() {
                if let Some(node) = merged_node(model, fi, k) {
                    dofs.push(l.rotating_block(node));
                    continue;
                }
                dofs.push(Some(l.ndof));
                let j = r.transpose() * Matrix3::from_diagonal(&Vector3::from(b.inertia)) * r;
                let mass = mass_about_origin(b.mass, Vector3::zeros(), j);
                let key = BodyKey::Chain { frame: fi, body: k };
                l.push(key, f.chain.point(b.center), mass);
            }
            l.chain_dof.push(dofs);
        }
        l
    }

    fn push(&mut self, key: BodyKey, origin: Vector3<f64>, mass: Matrix6<f64>) {
        self.bodies.push(BodyBlock {
            key,
            dof: self.ndof,
            origin,
            mass,
        });
        self.ndof += 6;
    }

    /// The rotating block of node `i` (its rotor, or its own body if that rotates).
    pub fn rotating_block(&self, i: usize) -> Option<usize> {
        self.rotor_of[i].or(self.dof_of[i].filter(|_| self.node_rotates[i]))
    }

    /// Whether the block starting at `d` has six DOFs.
    fn is_six(&self, d: usize) -> bool {
        self.bodies.iter().any(|b| b.dof == d)
    }

    /// Reference origin of the block at `d`.
    fn origin(&self, model: &SceneModel, d: usize) -> Vector3<f64> {
        if let Some(b) = self.bodies.iter().find(|b| b.dof == d) {
            return b.origin;
        }
        let i = self.dof_of.iter().position(|x| *x == Some(d)).unwrap_or(0);
        Vector3::from(model.nodes()[i].position)
    }

    /// The translation at world point `x` of block `d` along `e`, scaled by `sign`, as
    /// row terms (`e . (u + theta x (x - o))`).
    fn point_terms(
        &self,
        model: &SceneModel,
        d: Option<usize>,
        x: Vector3<f64>,
        e: Vector3<f64>,
        sign: f64,
        out: &mut Vec<(usize, f64)>,
    ) {
        let Some(d) = d else { return };
        for p in 0..3 {
            out.push((d + p, sign * e[p]));
        }
        if self.is_six(d) {
            let arm = (x - self.origin(model, d)).cross(&e);
            for p in 0..3 {
                out.push((d + 3 + p, sign * arm[p]));
            }
        }
    }

    /// The rotation of block `d` about `e`, scaled by `sign`, as row terms (nothing for a
    /// point body or the ground).
    fn rotation_terms(
        d: Option<usize>,
        six: bool,
        e: Vector3<f64>,
        sign: f64,
        out: &mut Vec<(usize, f64)>,
    ) {
        let Some(d) = d.filter(|_| six) else { return };
        for p in 0..3 {
            out.push((d + 3 + p, sign * e[p]));
        }
    }
}

/// Scales of the penalties: the stiffest linear and angular springs (N/m, N m/rad).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scales {
    pub linear: f64,
    pub angular: f64,
}

/// A constraint row.
fn lock(terms: Vec<(usize, f64)>, kind: CouplingKind, scale: f64) -> Coupling {
    Coupling {
        terms,
        kind,
        stiffness: None,
        scale,
        damping: 0.0,
        rest: Vec::new(),
    }
}

fn world_axes() -> [Vector3<f64>; 3] {
    [Vector3::x(), Vector3::y(), Vector3::z()]
}

fn perp(a: Vector3<f64>) -> [Vector3<f64>; 2] {
    let (t1, t2) = perpendiculars([a.x, a.y, a.z]);
    [Vector3::from(t1), Vector3::from(t2)]
}

/// The rows of every chain's joints: one per spring or locked axis.
fn chain_couplings(model: &SceneModel, l: &RotatingLayout, out: &mut Vec<Coupling>) {
    let channels = model.channels();
    for (fi, f) in model.frames().iter().enumerate() {
        let chain: &BeamChain = &f.chain;
        let r = chain.rotation();
        let dofs = &l.chain_dof[fi];
        let unit = |t: FrameThermal| chain.rest_values(&t);
        let per = [
            (
                f.channel,
                unit(FrameThermal {
                    mean: 1.0,
                    ..FrameThermal::default()
                }),
            ),
            (
                channels + 2 * fi,
                unit(FrameThermal {
                    gradient_y: 1.0,
                    ..FrameThermal::default()
                }),
            ),
            (
                channels + 2 * fi + 1,
                unit(FrameThermal {
                    gradient_z: 1.0,
                    ..FrameThermal::default()
                }),
            ),
        ];
        let scales = Scales {
            linear: chain.largest_stiffness(false),
            angular: chain.largest_stiffness(true),
        };
        for (ji, j) in chain.joints().iter().enumerate() {
            let (_, ends) = chain.joint_linear(j, |bi| l.origin(model, dofs[bi].unwrap_or(0)));
            for (axis, spring) in j.axes.iter().enumerate() {
                let stiffness = match *spring {
                    AxisSpring::Free => continue,
                    AxisSpring::Locked => None,
                    AxisSpring::Spring { stiffness, .. } => Some(stiffness),
                };
                // Local axis `axis` of the relative motion: R e_axis on its half.
                let e = r.row(axis % 3).transpose();
                let mut terms = Vec::new();
                for (bi, bm) in &ends {
                    let Some(d) = dofs[*bi] else { continue };
                    for c in 0..6 {
                        let v: f64 = (0..3).map(|p| e[p] * bm[(3 * (axis / 3) + p, c)]).sum();
                        if v != 0.0 {
                            terms.push((d + c, v));
                        }
                    }
                }
                let rest = per
                    .iter()
                    .map(|(input, values)| (*input, values[ji][axis]))
                    .filter(|(_, v)| *v != 0.0)
                    .collect();
                let scale = if axis < 3 {
                    scales.linear
                } else {
                    scales.angular
                };
                out.push(Coupling {
                    terms,
                    kind: CouplingKind::ChainAxis {
                        frame: fi,
                        joint: ji,
                        axis,
                    },
                    stiffness,
                    scale,
                    damping: stiffness.map_or(0.0, |k| chain.damping() * k),
                    rest,
                });
            }
        }
    }
}

/// Translation locks between blocks `a` and `b` at point `x` (three world axes).
fn translation_locks(
    model: &SceneModel,
    l: &RotatingLayout,
    (a, b): (Option<usize>, Option<usize>),
    x: Vector3<f64>,
    kind: CouplingKind,
    scale: f64,
    out: &mut Vec<Coupling>,
) {
    for e in world_axes() {
        let mut terms = Vec::new();
        l.point_terms(model, b, x, e, 1.0, &mut terms);
        l.point_terms(model, a, x, e, -1.0, &mut terms);
        out.push(lock(terms, kind, scale));
    }
}

/// Relative rotation rows `(theta_b - theta_a) . e`.
fn rotation_row(
    l: &RotatingLayout,
    a: Option<usize>,
    b: Option<usize>,
    e: Vector3<f64>,
) -> Vec<(usize, f64)> {
    let mut terms = Vec::new();
    RotatingLayout::rotation_terms(b, b.is_some_and(|d| l.is_six(d)), e, 1.0, &mut terms);
    RotatingLayout::rotation_terms(a, a.is_some_and(|d| l.is_six(d)), e, -1.0, &mut terms);
    terms
}

/// The pinned and ball ends' joints, the split nodes' spherical joints and the rotation
/// locks of supports.
fn joint_couplings(model: &SceneModel, l: &RotatingLayout, s: Scales, out: &mut Vec<Coupling>) {
    for (fi, f) in model.frames().iter().enumerate() {
        for end in 0..2 {
            let axis = match f.ends[end] {
                FrameEndJoint::Pinned { axis } => Some(Vector3::from(axis)),
                FrameEndJoint::Ball => None,
                _ => continue,
            };
            let node = f.node(end).0;
            let bn = l.rotating_block(node).or(l.dof_of[node]);
            let bk = l.chain_dof[fi][f.end_body(end)];
            let x = Vector3::from(model.nodes()[node].position);
            let kind = CouplingKind::EndLock { frame: fi, end };
            translation_locks(model, l, (bn, bk), x, kind, s.linear, out);
            if let Some(a) = axis {
                for e in perp(a) {
                    out.push(lock(rotation_row(l, bn, bk, e), kind, s.angular));
                }
            }
        }
    }
    for (i, n) in model.nodes().iter().enumerate() {
        if let Some(rotor) = l.rotor_of[i] {
            let kind = CouplingKind::SplitLock { node: i };
            let x = Vector3::from(n.position);
            translation_locks(model, l, (l.dof_of[i], Some(rotor)), x, kind, s.linear, out);
        }
        let Some(d) = l.rotating_block(i) else {
            continue;
        };
        for (a, free) in model.node_rotations(i).iter().enumerate() {
            if !free {
                let e = world_axes()[a];
                let row = rotation_row(l, None, Some(d), e);
                out.push(lock(row, CouplingKind::RotationLock { node: i }, s.angular));
            }
        }
    }
}

/// Each seat's locked translations (at the pin's centre) and rotations, and its anchored
/// slip rotations (a pin: its axis; a ball: world x, y, z), pin less slider.
fn seat_couplings(model: &SceneModel, l: &RotatingLayout, s: Scales, out: &mut Vec<Coupling>) {
    for (si, seat) in model.seats().iter().enumerate() {
        let pin = l.rotating_block(seat.pin.0).or(l.dof_of[seat.pin.0]);
        let slider = l.rotating_block(seat.slider.0);
        let x = Vector3::from(model.nodes()[seat.pin.0].position);
        let kind = CouplingKind::SeatLock { seat: si };
        translation_locks(model, l, (slider, pin), x, kind, s.linear, out);
        let (slip, locked): (Vec<Vector3<f64>>, Vec<Vector3<f64>>) = match seat.kind {
            SeatKind::Pin { axis } => {
                let a = Vector3::from(axis).normalize();
                (vec![a], perp(a).to_vec())
            }
            SeatKind::Ball => (world_axes().to_vec(), Vec::new()),
        };
        for e in locked {
            out.push(lock(rotation_row(l, slider, pin, e), kind, s.angular));
        }
        for (axis, e) in slip.into_iter().enumerate() {
            let kind = CouplingKind::SeatAxis { seat: si, axis };
            out.push(lock(rotation_row(l, slider, pin, e), kind, s.angular));
        }
    }
}

/// Every coupling row of a rotating scene, in a fixed order: chains, end joints, split
/// nodes and rotation locks, seats.
pub(crate) fn couplings(
    model: &SceneModel,
    l: &RotatingLayout,
    linear_scale: f64,
) -> Vec<Coupling> {
    let angular = model
        .frames()
        .iter()
        .map(|f| f.chain.largest_stiffness(true))
        .fold(0.0, f64::max)
        .max(1e-300);
    let s = Scales {
        linear: linear_scale,
        angular,
    };
    let mut out = Vec::new();
    chain_couplings(model, l, &mut out);
    joint_couplings(model, l, s, &mut out);
    seat_couplings(model, l, s, &mut out);
    out
}
