//! The immutable truss model: nodes, axial members, cables, friction joints, supports.
//!
//! A [`Structure`] is a pin-jointed truss idealisation of a space structure: every node
//! carries three translational DOFs and a lumped mass; members and cables are axial
//! elements between two nodes; a [`FrictionJoint`] couples two nodes rigidly except
//! along its slip axis, where the relative displacement is held by friction. It is built
//! by the URDF loader ([`crate::urdf`]) or in code with [`StructureBuilder`], and is
//! consumed by linear statics and modes ([`crate::fe`]), the joint reduction
//! ([`crate::reduce`]), the rapier scene and the thermal network.
//!
//! Items live in `Vec`s in insertion (file) order and are addressed by typed handles
//! ([`NodeId`], [`MemberId`], ...); iteration is deterministic.
//!
//! ```
//! use thermal_creak::structure::{FixedDofs, MemberDesc, NodeDesc, Section, StructureBuilder, SupportDesc};
//! let mut b = StructureBuilder::new("bar").reference_temperature(293.15);
//! let n0 = b.add_node(NodeDesc::new("ground", [0.0, 0.0, 0.0]));
//! let n1 = b.add_node(NodeDesc::new("tip", [1.0, 0.0, 0.0]).mass(0.5));
//! b.add_member(MemberDesc::new("bar", n0, n1, Section::new(70e9, 1e-4, 23e-6, 2700.0)).group("aluminum"));
//! b.add_support(SupportDesc::fixed(n0, FixedDofs::ALL));
//! b.add_support(SupportDesc::fixed(n1, FixedDofs::parse("yz").unwrap()));
//! let s = b.build().unwrap();
//! assert_eq!(s.members().len(), 1);
//! assert!((s.members()[0].axial_stiffness() - 7e6).abs() < 1e-6);
//! ```

mod builder;
mod cable;
mod error;
mod frame;
mod friction_joint;
mod handles;
mod member;
mod node;
mod sensor;
mod support;
mod thermal;
mod validate;

pub use builder::{
    CableDesc, FrictionJointDesc, MemberDesc, NodeDesc, StructureBuilder, SupportDesc,
};
pub use cable::{Cable, Pretension};
pub use error::StructureError;
pub use frame::{
    section_area, BendingSection, EndConnection, Frame, FrameDesc, MAX_FRAME_SEGMENTS,
};
pub use friction_joint::{FrictionJoint, SlipKind};
pub use handles::{CableId, FrictionJointId, MemberId, NodeId, SupportId};
pub use member::{Buckling, Member, Section};
pub use node::Node;
pub use sensor::{valid_sensor_name, Sensor, SensorKind, SensorSpec, SensorTarget, SENSOR_KINDS};
pub use support::{FixedDofs, Support};
pub use thermal::ThermalProps;
pub(crate) use validate::{BuildFailure, Item, Part};

/// The intended boundary condition of a structure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Boundary {
    /// Supported (fixed DOFs and/or springs): the stiffness must be non-singular.
    #[default]
    Supported,
    /// Free-free: six rigid-body modes are expected; statics uses a statically
    /// determinate (3-2-1) restraint that carries no load for self-equilibrated loads.
    Free,
}

impl Boundary {
    /// The keyword used in files and messages (`supported`, `free`).
    pub fn keyword(self) -> &'static str {
        match self {
            Boundary::Supported => "supported",
            Boundary::Free => "free",
        }
    }
}

/// A loop closure recorded by the loader: member `member` reaches node `node` through a
/// `creak:closure` instead of a URDF joint (information only; the topology is already in
/// the members' end nodes).
#[derive(Clone, Debug, PartialEq)]
pub struct Closure {
    /// The closure's id.
    pub name: String,
    /// The member or cable link name whose end is closed.
    pub member: String,
    /// The node reached.
    pub node: NodeId,
}

/// An immutable pin-jointed truss model. Build with [`StructureBuilder`] or
/// [`crate::urdf::load_file`].
#[derive(Clone, Debug, PartialEq)]
pub struct Structure {
    pub(crate) name: String,
    pub(crate) reference_temperature: f64,
    pub(crate) boundary: Boundary,
    pub(crate) nodes: Vec<Node>,
    pub(crate) members: Vec<Member>,
    pub(crate) cables: Vec<Cable>,
    pub(crate) friction_joints: Vec<FrictionJoint>,
    pub(crate) supports: Vec<Support>,
    pub(crate) closures: Vec<Closure>,
    pub(crate) sensors: Vec<Sensor>,
}

impl Structure {
    /// A copy with friction joint `joint`'s law replaced by `law`, and its limits by
    /// `static_force` / `kinetic_force` where given (a run file's study override). A
    /// compliant law carries its own presliding stiffness: the joint's
    /// `tangential_stiffness` is dropped with one. Checked as the builder checks a joint.
    pub fn with_friction_law(
        &self,
        joint: &str,
        law: crate::friction::LawSpec,
        static_force: Option<f64>,
        kinetic_force: Option<f64>,
    ) -> Result<Structure, StructureError> {
        let mut out = self.clone();
        let Some(j) = out.friction_joints.iter_mut().find(|j| j.name == joint) else {
            return Err(StructureError::InvalidHandle {
                item: joint.to_string(),
                what: "friction joint",
                index: self.friction_joints.len(),
            });
        };
        let mut d = FrictionJointDesc::new(
            j.name.clone(),
            j.pin,
            j.slider,
            j.axis.into_inner().into(),
            static_force.unwrap_or(j.static_force),
            kinetic_force.unwrap_or(j.kinetic_force),
        )
        .law(law);
        if !law.is_compliant() {
            d.tangential_stiffness = j.tangential_stiffness;
        }
        let fk = validate::check_joint_law(&d)?;
        j.static_force = d.static_force;
        j.kinetic_force = fk;
        j.tangential_stiffness = d.tangential_stiffness;
        j.law = law;
        Ok(out)
    }

    /// The structure's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Stress-free reference temperature T_ref, K (thermal strain = alpha (T - T_ref)).
    pub fn reference_temperature(&self) -> f64 {
        self.reference_temperature
    }
    /// The intended boundary condition.
    pub fn boundary(&self) -> Boundary {
        self.boundary
    }
    /// All nodes, indexed by [`NodeId`].
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }
    /// All members (axial and frame), indexed by [`MemberId`].
    pub fn members(&self) -> &[Member] {
        &self.members
    }
    /// All cables, indexed by [`CableId`].
    pub fn cables(&self) -> &[Cable] {
        &self.cables
    }
    /// All friction joints, indexed by [`FrictionJointId`].
    pub fn friction_joints(&self) -> &[FrictionJoint] {
        &self.friction_joints
    }
    /// All supports, indexed by [`SupportId`].
    pub fn supports(&self) -> &[Support] {
        &self.supports
    }
    /// Loop closures recorded by the loader (empty for structures built in code).
    pub fn closures(&self) -> &[Closure] {
        &self.closures
    }
    /// One node.
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.0]
    }
    /// One member.
    pub fn member(&self, id: MemberId) -> &Member {
        &self.members[id.0]
    }
    /// One cable.
    pub fn cable(&self, id: CableId) -> &Cable {
        &self.cables[id.0]
    }
    /// One friction joint.
    pub fn friction_joint(&self, id: FrictionJointId) -> &FrictionJoint {
        &self.friction_joints[id.0]
    }
    /// The node with this name.
    pub fn node_by_name(&self, name: &str) -> Option<NodeId> {
        self.nodes.iter().position(|n| n.name == name).map(NodeId)
    }
    /// The member with this name.
    pub fn member_by_name(&self, name: &str) -> Option<MemberId> {
        self.members
            .iter()
            .position(|n| n.name == name)
            .map(MemberId)
    }
    /// The cable with this name.
    pub fn cable_by_name(&self, name: &str) -> Option<CableId> {
        self.cables.iter().position(|n| n.name == name).map(CableId)
    }
    /// The friction joint with this name.
    pub fn friction_joint_by_name(&self, name: &str) -> Option<FrictionJointId> {
        self.friction_joints
            .iter()
            .position(|n| n.name == name)
            .map(FrictionJointId)
    }
    /// Total mass: fittings plus members plus cables, kg.
    pub fn total_mass(&self) -> f64 {
        self.nodes.iter().map(|n| n.mass).sum::<f64>()
            + self.members.iter().map(|m| m.mass()).sum::<f64>()
            + self.cables.iter().map(|c| c.mass()).sum::<f64>()
    }
    /// The members (in order) attached to a node.
    pub fn members_at(&self, node: NodeId) -> Vec<MemberId> {
        self.members
            .iter()
            .enumerate()
            .filter(|(_, m)| m.a == node || m.b == node)
            .map(|(i, _)| MemberId(i))
            .collect()
    }
    /// The cables (in order) attached to a node.
    pub fn cables_at(&self, node: NodeId) -> Vec<CableId> {
        self.cables
            .iter()
            .enumerate()
            .filter(|(_, m)| m.a == node || m.b == node)
            .map(|(i, _)| CableId(i))
            .collect()
    }
    /// The members forming a joint's slider load path: the joint's explicit list, or every
    /// member attached to the slider node.
    pub fn slider_path(&self, joint: FrictionJointId) -> Vec<MemberId> {
        let j = &self.friction_joints[joint.0];
        if j.slipping_members.is_empty() {
            self.members_at(j.slider)
        } else {
            j.slipping_members.clone()
        }
    }
    /// Whether any member is a frame (bending) member.
    pub fn has_frames(&self) -> bool {
        self.members.iter().any(|m| m.frame.is_some())
    }
    /// Sorted distinct group labels of members and cables.
    pub fn groups(&self) -> Vec<String> {
        let set: std::collections::BTreeSet<String> = self
            .members
            .iter()
            .map(|m| m.group.clone())
            .chain(self.cables.iter().map(|c| c.group.clone()))
            .collect();
        set.into_iter().collect()
    }
}
