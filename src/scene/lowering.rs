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
//! * Friction joints: a [`Coulomb`] law with the structure's limits, its slip axis,
//!   tangential stiffness and initial offset, laterally locked.

use crate::friction::Coulomb;
use crate::structure::{Pretension, Structure};

use super::model::{FrictionJointModel, Member, NodeId, SceneModel, SolverSettings};
use super::SceneError;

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
    let n = structure.nodes().len();
    let mut mass: Vec<f64> = structure.nodes().iter().map(|x| x.mass).collect();
    for m in structure.members() {
        mass[m.a.index()] += 0.5 * m.mass();
        mass[m.b.index()] += 0.5 * m.mass();
    }
    for c in structure.cables() {
        mass[c.a.index()] += 0.5 * c.mass();
        mass[c.b.index()] += 0.5 * c.mass();
    }
    // Fixed DOFs per node (a node may appear in more than one support).
    let mut dofs = vec![[false; 3]; n];
    for s in structure.supports() {
        let f = s.fixed.as_array();
        for (d, x) in dofs[s.node.index()].iter_mut().zip(f) {
            *d |= x;
        }
    }
    let fixed: Vec<bool> = dofs.iter().map(|f| f.iter().all(|x| *x)).collect();
    let mut partial_supports = Vec::new();
    let mut anisotropic_springs = Vec::new();
    let mut ground_springs = Vec::new();
    let mut b = SceneModel::builder();
    let mut ids = Vec::with_capacity(n);
    for (i, node) in structure.nodes().iter().enumerate() {
        let p = [node.position.x, node.position.y, node.position.z];
        ids.push(if fixed[i] {
            b.add_fixed_node(p)
        } else {
            if mass[i] <= 0.0 {
                return Err(SceneError::OutOfRange {
                    parameter: format!(
                        "node `{}` mass (fitting + half the attached members)",
                        node.name
                    ),
                    value: mass[i],
                    range: "(0, inf) kg for a free node",
                });
            }
            b.add_node(p, mass[i])
        });
    }
    let id = |n: crate::structure::NodeId| -> NodeId { ids[n.index()] };
    for (i, f) in dofs.iter().enumerate() {
        if f.iter().any(|x| *x) && !fixed[i] {
            partial_supports.push(structure.nodes()[i].name.clone());
            b.add_restraint(ids[i], *f);
        }
    }
    // Spring rates per node and axis (summed over supports), on the DOFs left free.
    let mut springs = vec![[0.0f64; 3]; n];
    for s in structure.supports() {
        let i = s.node.index();
        for d in 0..3 {
            if !dofs[i][d] && s.springs[d] > 0.0 {
                springs[i][d] += s.springs[d];
            }
        }
    }
    let mut per_axis = Vec::new();
    for (i, k) in springs.iter().enumerate() {
        if fixed[i] || k.iter().all(|x| *x <= 0.0) {
            continue;
        }
        let isotropic = k.iter().all(|x| (x - k[0]).abs() <= 1e-12 * k[0]);
        if isotropic {
            b.add_suspension(ids[i], k[0], beta * k[0]);
        } else {
            anisotropic_springs.push(structure.nodes()[i].name.clone());
            per_axis.push((i, *k));
        }
    }
    let members = structure.members().len();
    let mut member_channels = Vec::with_capacity(members);
    let mut member_scene_index = Vec::with_capacity(members);
    for (i, m) in structure.members().iter().enumerate() {
        member_channels.push(i);
        if fixed[m.a.index()] && fixed[m.b.index()] {
            // Between two fixed nodes: it loads only the supports, not the scene.
            member_scene_index.push(None);
            continue;
        }
        member_scene_index.push(Some(
            b.add_member(
                Member::strut(id(m.a), id(m.b), m.axial_stiffness())
                    .thermal(m.section.cte * m.length, i)
                    .damping(beta * m.axial_stiffness()),
            ),
        ));
    }
    let mut cable_channels = Vec::new();
    let mut cable_members = Vec::new();
    for (j, c) in structure.cables().iter().enumerate() {
        cable_channels.push(members + j);
        if fixed[c.a.index()] && fixed[c.b.index()] {
            cable_members.push(usize::MAX);
            continue;
        }
        let k = c.axial_stiffness();
        let p0 = match c.pretension {
            Pretension::Force(p) => p,
            Pretension::RestLength(_) => k * c.preload_elongation(),
        };
        cable_members.push(
            b.add_member(
                Member::cable(id(c.a), id(c.b), k, p0.max(0.0))
                    .thermal(c.section.cte * c.length, members + j)
                    .damping(beta * k),
            ),
        );
    }
    // Per-axis ground springs after the members and cables (their anchors after the
    // structure's nodes), so structure indices stay scene indices.
    for (i, k) in per_axis {
        for (d, &kd) in k.iter().enumerate() {
            if kd > 0.0 {
                let mut dir = [0.0; 3];
                dir[d] = 1.0;
                let m = b.add_ground_spring(ids[i], dir, kd, beta * kd);
                ground_springs.push((i, d, m));
            }
        }
    }
    for j in structure.friction_joints() {
        let law = Coulomb::new(j.static_force, j.kinetic_force).map_err(|e| {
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
        })?;
        let a = j.axis.into_inner();
        let mut fj =
            FrictionJointModel::new(id(j.pin), id(j.slider), [a.x, a.y, a.z], Box::new(law))
                .initial_slip(j.initial_offset);
        if let Some(k) = j.tangential_stiffness {
            fj = fj.tangential_stiffness(k);
        }
        b.add_friction_joint(fj);
    }
    let model = b
        .channels((members + structure.cables().len()).max(1))
        .solver(solver)
        .build()?;
    Ok(LoweredScene {
        model,
        member_channels,
        member_scene_index,
        cable_channels,
        cable_members,
        partial_supports,
        anisotropic_springs,
        ground_springs,
    })
}
