//! Lowering a [`Structure`] (from URDF) to a [`SceneModel`].
//!
//! * Nodes: the structure's nodes, with the fitting mass plus half the mass of every
//!   member and cable attached (lumped mass matrix, as in `fe`'s lumped model). A node
//!   whose three DOFs are fixed becomes a fixed (ground) node. A node with some but not
//!   all DOFs fixed (a roller) stays free with a [`Restraint`](super::Restraint) locking
//!   the fixed translations to the ground (listed in [`LoweredScene::partial_supports`]).
//! * Support springs: equal rates on all three axes of an otherwise free node become one
//!   isotropic suspension; any other combination (different rates, springs on some axes
//!   only, springs on the free axes of a roller) becomes one ground spring per axis with
//!   a non-zero rate that is not fixed
//!   ([`SceneModelBuilder::add_ground_spring`](super::SceneModelBuilder::add_ground_spring);
//!   such nodes are listed in [`LoweredScene::anisotropic_springs`]). Their anchor nodes
//!   and struts come after the structure's nodes, members and cables, so structure node
//!   `i` is scene node `i`.
//! * Members are struts of stiffness `E A / L`, cables tension-only with the structure's
//!   pretension; each member and cable reads its own temperature channel: channel `i` for
//!   member `i`, `members + j` for cable `j`, in kelvin of change from `T_ref`.
//! * Friction joints: the joint's law (default Coulomb) with the structure's limits, its slip axis,
//!   tangential stiffness and initial offset, laterally locked.
//! * Frame members (`frame="true"`) are segment chains ([`super::SceneFrame`]): their mass
//!   is in the chain's bodies, not lumped at the nodes. A node rotates where a frame end
//!   holds its rotations (moment-connected or pinned) or a seat turns it, about the axes
//!   no support fixes; a moment-connected end at a free node is merged into the node's
//!   body, at a fixed node clamped to the ground; pinned and ball ends are joints at the
//!   node. A node fixed in translation that must rotate stays a free body with its
//!   translations locked to the ground (a restraint).
//! * Seats (pin and ball friction joints) are [`super::SceneSeat`]s between the slider's
//!   and the pin's bodies; a load-dependent seat reads the axial forces of its slipping
//!   members (the chain's axial spring nearest the seat for a frame member).

use super::lowering_frames::{node_rotation_needs, scene_frame, scene_seat};
use crate::structure::{Pretension, Structure};

use super::{
    FrictionJointModel, SceneError, SceneMember, SceneModel, SceneModelBuilder, SolverSettings,
};
use crate::structure::NodeId;

/// The scene of a structure and how its items map onto the scene.
#[derive(Clone, Debug)]
pub struct LoweredScene {
    /// The scene model.
    pub model: SceneModel,
    /// Temperature channel of each member (structure order).
    pub member_channels: Vec<usize>,
    /// Scene member index of each structure member (`None`: between two fixed nodes,
    /// omitted from the scene).
    pub member_scene_index: Vec<Option<usize>>,
    /// Temperature channel of each cable (structure order).
    pub cable_channels: Vec<usize>,
    /// Scene member index of each cable (structure order; `usize::MAX` for a cable
    /// between two fixed nodes, which the scene omits like such members).
    pub cable_members: Vec<usize>,
    /// Names of nodes with some but not all DOFs fixed (free nodes with a ground lock of
    /// the fixed translations).
    pub partial_supports: Vec<String>,
    /// Names of nodes whose support springs are not one isotropic rate (one ground spring
    /// per axis with a rate).
    pub anisotropic_springs: Vec<String>,
    /// Scene member index of every per-axis ground spring: `(structure node, axis, member)`.
    pub ground_springs: Vec<(usize, usize, usize)>,
    /// Scene frame index of each structure member (`None`: an axial member).
    pub member_frame_index: Vec<Option<usize>>,
    /// Structure joint index of each scene friction joint (the axial ones).
    pub joint_structure_index: Vec<usize>,
    /// Structure joint index of each scene seat.
    pub seat_structure_index: Vec<usize>,
}

impl LoweredScene {
    /// Temperature changes per channel (K) from member and cable temperatures (K).
    pub fn channel_values(
        &self,
        reference: f64,
        members: &[f64],
        cables: &[f64],
        out: &mut Vec<f64>,
    ) {
        out.clear();
        out.extend(members.iter().map(|t| t - reference));
        out.extend(cables.iter().map(|t| t - reference));
    }
}

/// Lower `structure` to a scene with `solver` settings (undamped members).
pub fn scene_from_structure(
    structure: &Structure,
    solver: SolverSettings,
) -> Result<LoweredScene, SceneError> {
    scene_from_structure_damped(structure, solver, 0.0)
}

/// Lower `structure` with stiffness-proportional (Rayleigh `beta`) damping: every member,
/// cable and support spring gets `c = beta k` (N s/m), i.e. a damping ratio
/// `beta omega / 2` in a mode of angular frequency `omega`.
pub fn scene_from_structure_damped(
    structure: &Structure,
    solver: SolverSettings,
    beta: f64,
) -> Result<LoweredScene, SceneError> {
    if !(beta.is_finite() && beta >= 0.0) {
        return Err(SceneError::OutOfRange {
            parameter: "stiffness-proportional damping beta".into(),
            value: beta,
            range: "[0, inf) s",
        });
    }
    let mut l = Lowering::new(structure, beta);
    l.nodes()?;
    let per_axis = l.supports();
    l.members();
    l.cables();
    // Per-axis ground springs after the members and cables (their anchors after the
    // structure's nodes), so structure indices stay scene indices.
    l.ground_springs(per_axis);
    l.frames()?;
    l.friction_joints()?;
    l.seats()?;
    let model =
        l.b.channels((structure.members().len() + structure.cables().len()).max(1))
            .solver(solver)
            .build()?;
    let m = l.maps;
    Ok(LoweredScene {
        model,
        member_channels: m.member_channels,
        member_scene_index: m.member_scene_index,
        cable_channels: m.cable_channels,
        cable_members: m.cable_members,
        partial_supports: m.partial_supports,
        anisotropic_springs: m.anisotropic_springs,
        ground_springs: m.ground_springs,
        member_frame_index: m.member_frame_index,
        joint_structure_index: m.joint_structure_index,
        seat_structure_index: m.seat_structure_index,
    })
}

/// The state of a lowering: the builder and the maps collected so far.
struct Lowering<'a> {
    structure: &'a Structure,
    beta: f64,
    /// Fixed DOFs per node (a node may appear in more than one support).
    dofs: Vec<[bool; 3]>,
    /// Whether all three DOFs of a node are fixed (a ground node).
    fixed: Vec<bool>,
    /// Whether a frame end or a seat turns a node, and the rotations its supports fix.
    rot_need: Vec<bool>,
    rot_fixed: Vec<[bool; 3]>,
    b: SceneModelBuilder,
    maps: Maps,
}

/// The maps of a [`LoweredScene`] (see its fields).
#[derive(Default)]
struct Maps {
    member_channels: Vec<usize>,
    member_scene_index: Vec<Option<usize>>,
    cable_channels: Vec<usize>,
    cable_members: Vec<usize>,
    partial_supports: Vec<String>,
    anisotropic_springs: Vec<String>,
    ground_springs: Vec<(usize, usize, usize)>,
    member_frame_index: Vec<Option<usize>>,
    joint_structure_index: Vec<usize>,
    seat_structure_index: Vec<usize>,
}

impl<'a> Lowering<'a> {
    fn new(structure: &'a Structure, beta: f64) -> Self {
        let mut dofs = vec![[false; 3]; structure.nodes().len()];
        for s in structure.supports() {
            let f = s.fixed.as_array();
            for (d, x) in dofs[s.node.index()].iter_mut().zip(f) {
                *d |= x;
            }
        }
        let (rot_need, rot_fixed) = node_rotation_needs(structure);
        // A node fixed in translation that must turn is a free body locked in translation.
        let fixed = dofs
            .iter()
            .zip(rot_need.iter().zip(&rot_fixed))
            .map(|(f, (need, rf))| f.iter().all(|x| *x) && (!*need || rf.iter().all(|x| *x)))
            .collect();
        Self {
            structure,
            beta,
            dofs,
            fixed,
            rot_need,
            rot_fixed,
            b: SceneModel::builder(),
            maps: Maps::default(),
        }
    }

    /// The structure's nodes in order (scene node `i` is structure node `i`), with the
    /// fitting mass plus half of every attached member and cable; restraints of the
    /// partially fixed ones.
    fn nodes(&mut self) -> Result<(), SceneError> {
        let s = self.structure;
        let mut mass: Vec<f64> = s.nodes().iter().map(|x| x.mass).collect();
        // A frame member's mass is in its chain's bodies.
        for m in s.members().iter().filter(|m| !m.is_frame()) {
            mass[m.a.index()] += 0.5 * m.mass();
            mass[m.b.index()] += 0.5 * m.mass();
        }
        for c in s.cables() {
            mass[c.a.index()] += 0.5 * c.mass();
            mass[c.b.index()] += 0.5 * c.mass();
        }
        for (i, node) in s.nodes().iter().enumerate() {
            let p = [node.position.x, node.position.y, node.position.z];
            if self.fixed[i] {
                self.b.add_fixed_node(p);
                continue;
            }
            let merged = self.rot_need[i]
                && s.members().iter().any(|m| {
                    m.frame.as_ref().is_some_and(|f| {
                        (m.a.index() == i
                            && !matches!(
                                f.ends[0],
                                crate::structure::EndConnection::Ball
                                    | crate::structure::EndConnection::Pinned { .. }
                            ))
                            || (m.b.index() == i
                                && !matches!(
                                    f.ends[1],
                                    crate::structure::EndConnection::Ball
                                        | crate::structure::EndConnection::Pinned { .. }
                                ))
                    })
                });
            if mass[i] <= 0.0 && !merged {
                return Err(SceneError::OutOfRange {
                    parameter: format!(
                        "node `{}` mass (fitting + half the attached members)",
                        node.name
                    ),
                    value: mass[i],
                    range: "(0, inf) kg for a free node",
                });
            }
            self.b.add_node(p, mass[i]);
            if self.rot_need[i] {
                let f = self.rot_fixed[i];
                self.b.node_rotations(NodeId(i), [!f[0], !f[1], !f[2]]);
            }
        }
        for (i, f) in self.dofs.iter().enumerate() {
            if f.iter().any(|x| *x) && !self.fixed[i] {
                self.maps.partial_supports.push(s.nodes()[i].name.clone());
                self.b.add_restraint(NodeId(i), *f);
            }
        }
        Ok(())
    }

    /// Support springs on the DOFs left free: one isotropic suspension per node with equal
    /// rates on all three axes; returns the other nodes' rates (per-axis ground springs).
    fn supports(&mut self) -> Vec<(usize, [f64; 3])> {
        let s = self.structure;
        let mut springs = vec![[0.0f64; 3]; s.nodes().len()];
        for sp in s.supports() {
            let i = sp.node.index();
            let fixed = self.dofs[i];
            for (d, k) in springs[i].iter_mut().enumerate() {
                if !fixed[d] && sp.springs[d] > 0.0 {
                    *k += sp.springs[d];
                }
            }
        }
        let mut per_axis = Vec::new();
        for (i, k) in springs.iter().enumerate() {
            if self.fixed[i] || k.iter().all(|x| *x <= 0.0) {
                continue;
            }
            let isotropic = k.iter().all(|x| (x - k[0]).abs() <= 1e-12 * k[0]);
            if isotropic {
                self.b.add_suspension(NodeId(i), k[0], self.beta * k[0]);
            } else {
                self.maps
                    .anisotropic_springs
                    .push(s.nodes()[i].name.clone());
                per_axis.push((i, *k));
            }
        }
        per_axis
    }

    /// Members as struts of stiffness `E A / L` on channel `i` (member `i`); members
    /// between two fixed nodes are left out.
    fn members(&mut self) {
        for (i, m) in self.structure.members().iter().enumerate() {
            self.maps.member_channels.push(i);
            if m.is_frame() || self.fixed[m.a.index()] && self.fixed[m.b.index()] {
                // Between two fixed nodes: it loads only the supports, not the scene.
                self.maps.member_scene_index.push(None);
                continue;
            }
            let k = m.axial_stiffness();
            let index = self.b.add_member(
                SceneMember::strut(m.a, m.b, k)
                    .thermal(m.section.cte * m.length, i)
                    .damping(self.beta * k),
            );
            self.maps.member_scene_index.push(Some(index));
        }
    }

    /// Cables, tension-only with the structure's pretension, on channel `members + j`.
    fn cables(&mut self) {
        let members = self.structure.members().len();
        for (j, c) in self.structure.cables().iter().enumerate() {
            self.maps.cable_channels.push(members + j);
            if self.fixed[c.a.index()] && self.fixed[c.b.index()] {
                self.maps.cable_members.push(usize::MAX);
                continue;
            }
            let k = c.axial_stiffness();
            let p0 = match c.pretension {
                Pretension::Force(p) => p,
                Pretension::RestLength(_) => k * c.preload_elongation(),
            };
            let index = self.b.add_member(
                SceneMember::cable(c.a, c.b, k, p0.max(0.0))
                    .thermal(c.section.cte * c.length, members + j)
                    .damping(self.beta * k),
            );
            self.maps.cable_members.push(index);
        }
    }

    /// One ground spring per axis with a rate.
    fn ground_springs(&mut self, per_axis: Vec<(usize, [f64; 3])>) {
        for (i, k) in per_axis {
            for (d, &kd) in k.iter().enumerate() {
                if kd > 0.0 {
                    let mut dir = [0.0; 3];
                    dir[d] = 1.0;
                    let m = self.b.add_ground_spring(NodeId(i), dir, kd, self.beta * kd);
                    self.maps.ground_springs.push((i, d, m));
                }
            }
        }
    }

    /// Frame members as segment chains (members between two ground nodes are left out).
    fn frames(&mut self) -> Result<(), SceneError> {
        let s = self.structure;
        for i in 0..s.members().len() {
            // A frame member between two ground nodes still moves (its interior bodies).
            let index = match scene_frame(s, i, &self.fixed, self.beta)? {
                Some(f) => Some(self.b.add_frame(f)),
                None => None,
            };
            self.maps.member_frame_index.push(index);
        }
        Ok(())
    }

    /// Seats (pin and ball friction joints) between the slider's and the pin's bodies.
    fn seats(&mut self) -> Result<(), SceneError> {
        let s = self.structure;
        for (ji, j) in s.friction_joints().iter().enumerate() {
            if !j.kind.is_rotation() {
                continue;
            }
            let seat = scene_seat(
                s,
                ji,
                &self.rot_need,
                &self.maps.member_frame_index,
                &self.maps.member_scene_index,
            )?;
            self.b.add_seat(seat);
            self.maps.seat_structure_index.push(ji);
        }
        if !self.maps.seat_structure_index.is_empty() {
            self.b.joint_ids(self.maps.joint_structure_index.clone());
        }
        Ok(())
    }

    /// Friction joints: each joint's law (Coulomb unless the structure says otherwise)
    /// with the structure's limits, laterally locked. Seats are lowered by
    /// [`Lowering::seats`]; an axial joint with load-dependent limits is refused (the
    /// scene reads no normal load for a slider yet).
    fn friction_joints(&mut self) -> Result<(), SceneError> {
        for (ji, j) in self.structure.friction_joints().iter().enumerate() {
            if j.kind.is_rotation() {
                continue;
            }
            if j.normal_load.is_some() {
                return Err(SceneError::BadTopology {
                    element: format!("friction joint `{}`", j.name),
                    message: "an axial joint with load-dependent limits is not lowered into the scene yet (give it a fixed static_force)".into(),
                });
            }
            self.maps.joint_structure_index.push(ji);
            let law = joint_law(j)?;
            let a = j.axis.into_inner();
            let mut fj = FrictionJointModel::new(j.pin, j.slider, [a.x, a.y, a.z], law)
                .initial_slip(j.initial_offset);
            if let Some(k) = j.tangential_stiffness {
                fj = fj.tangential_stiffness(k);
            }
            self.b.add_friction_joint(fj);
        }
        Ok(())
    }
}

/// A structure joint's friction law (in its virgin state), its range errors named by the
/// joint.
pub(super) fn joint_law(
    j: &crate::structure::FrictionJoint,
) -> Result<Box<dyn crate::friction::FrictionLaw>, SceneError> {
    j.friction_law().map_err(|e| {
        let crate::friction::FrictionError::OutOfRange {
            parameter,
            value,
            range,
        } = e;
        SceneError::OutOfRange {
            parameter: format!("friction joint `{}` {parameter}", j.name),
            value,
            range,
        }
    })
}
