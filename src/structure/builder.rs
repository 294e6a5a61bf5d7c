//! [`StructureBuilder`]: construct and validate a [`Structure`] in code.

use crate::friction::LawSpec;
use nalgebra::Vector3;

use super::SensorSpec;
use super::SlipKind;
use crate::friction::NormalLoad;

use super::{
    Boundary, Buckling, CableId, Closure, FixedDofs, FrameDesc, FrictionJointId, MemberId, NodeId,
    Pretension, Section, Structure, StructureError, SupportId, ThermalProps,
};

/// Relative tolerance of a declared member length against the node distance.
pub const LENGTH_TOLERANCE: f64 = 1e-4;

/// Description of a node for [`StructureBuilder::add_node`].
#[derive(Clone, Debug, PartialEq)]
pub struct NodeDesc {
    pub(super) name: String,
    pub(super) position: Vector3<f64>,
    pub(super) mass: f64,
    pub(super) group: Option<String>,
    pub(super) thermal: ThermalProps,
}

impl NodeDesc {
    /// A massless node at `position` (m).
    pub fn new(name: impl Into<String>, position: [f64; 3]) -> Self {
        Self {
            name: name.into(),
            position: Vector3::from(position),
            mass: 0.0,
            group: None,
            thermal: ThermalProps::default(),
        }
    }
    /// Lumped fitting mass, kg.
    #[must_use]
    pub fn mass(mut self, mass: f64) -> Self {
        self.mass = mass;
        self
    }
    /// Group label.
    #[must_use]
    pub fn group(mut self, group: impl Into<String>) -> Self {
        self.group = Some(group.into());
        self
    }
    /// Thermal slots.
    #[must_use]
    pub fn thermal(mut self, thermal: ThermalProps) -> Self {
        self.thermal = thermal;
        self
    }
}

/// Description of an axial member for [`StructureBuilder::add_member`].
#[derive(Clone, Debug, PartialEq)]
pub struct MemberDesc {
    pub(super) name: String,
    pub(super) a: NodeId,
    pub(super) b: NodeId,
    pub(super) section: Section,
    pub(super) group: String,
    pub(super) length: Option<f64>,
    pub(super) buckling: Option<Buckling>,
    pub(super) thermal: ThermalProps,
    pub(super) frame: Option<FrameDesc>,
}

impl MemberDesc {
    /// A member from node `a` to node `b` (group `member` until set).
    pub fn new(name: impl Into<String>, a: NodeId, b: NodeId, section: Section) -> Self {
        Self {
            name: name.into(),
            a,
            b,
            section,
            group: "member".into(),
            length: None,
            buckling: None,
            thermal: ThermalProps::default(),
            frame: None,
        }
    }
    /// Make it a frame (bending) member. For a solid or tube section the member's area
    /// must be the section's (relative 1e-9).
    #[must_use]
    pub fn frame(mut self, frame: FrameDesc) -> Self {
        self.frame = Some(frame);
        self
    }
    /// Group label.
    #[must_use]
    pub fn group(mut self, group: impl Into<String>) -> Self {
        self.group = group.into();
        self
    }
    /// Declared length, m, checked against the node distance (relative tolerance
    /// `LENGTH_TOLERANCE` = 1e-4).
    #[must_use]
    pub fn length(mut self, length: f64) -> Self {
        self.length = Some(length);
        self
    }
    /// Euler buckling data: second moment I (m^4) and end-fixity factor K.
    #[must_use]
    pub fn buckling(mut self, second_moment: f64, end_fixity: f64) -> Self {
        self.buckling = Some(Buckling {
            second_moment,
            end_fixity,
        });
        self
    }
    /// Thermal slots.
    #[must_use]
    pub fn thermal(mut self, thermal: ThermalProps) -> Self {
        self.thermal = thermal;
        self
    }
}

/// Description of a cable for [`StructureBuilder::add_cable`].
#[derive(Clone, Debug, PartialEq)]
pub struct CableDesc {
    pub(super) name: String,
    pub(super) a: NodeId,
    pub(super) b: NodeId,
    pub(super) section: Section,
    pub(super) group: String,
    pub(super) length: Option<f64>,
    pub(super) pretension: Pretension,
    pub(super) thermal: ThermalProps,
}

impl CableDesc {
    /// A cable between anchors `a` and `b`, no pretension, group `cable`.
    pub fn new(name: impl Into<String>, a: NodeId, b: NodeId, section: Section) -> Self {
        Self {
            name: name.into(),
            a,
            b,
            section,
            group: "cable".into(),
            length: None,
            pretension: Pretension::Force(0.0),
            thermal: ThermalProps::default(),
        }
    }
    /// Group label.
    #[must_use]
    pub fn group(mut self, group: impl Into<String>) -> Self {
        self.group = group.into();
        self
    }
    /// Declared anchor distance, m (checked like a member length).
    #[must_use]
    pub fn length(mut self, length: f64) -> Self {
        self.length = Some(length);
        self
    }
    /// Installation pretension, N (see [`Pretension::Force`]).
    #[must_use]
    pub fn pretension(mut self, force: f64) -> Self {
        self.pretension = Pretension::Force(force);
        self
    }
    /// Unstretched length, m (see [`Pretension::RestLength`]).
    #[must_use]
    pub fn rest_length(mut self, rest_length: f64) -> Self {
        self.pretension = Pretension::RestLength(rest_length);
        self
    }
    /// Thermal slots.
    #[must_use]
    pub fn thermal(mut self, thermal: ThermalProps) -> Self {
        self.thermal = thermal;
        self
    }
}

/// Description of a friction joint for [`StructureBuilder::add_friction_joint`].
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionJointDesc {
    pub(super) name: String,
    pub(super) pin: NodeId,
    pub(super) slider: NodeId,
    pub(super) axis: Vector3<f64>,
    pub(super) static_force: f64,
    pub(super) kinetic_force: f64,
    pub(super) kind: SlipKind,
    pub(super) normal_load: Option<NormalLoad>,
    pub(super) tangential_stiffness: Option<f64>,
    pub(super) initial_offset: f64,
    pub(super) slipping_members: Vec<MemberId>,
    pub(super) law: LawSpec,
}

impl FrictionJointDesc {
    /// A joint between `pin` and `slider`, slipping along `axis` (normalised on build),
    /// with static and kinetic limits Fs, Fk (N).
    pub fn new(
        name: impl Into<String>,
        pin: NodeId,
        slider: NodeId,
        axis: [f64; 3],
        static_force: f64,
        kinetic_force: f64,
    ) -> Self {
        Self {
            name: name.into(),
            pin,
            slider,
            axis: Vector3::from(axis),
            static_force,
            kinetic_force,
            kind: SlipKind::Axial,
            normal_load: None,
            tangential_stiffness: None,
            initial_offset: 0.0,
            slipping_members: Vec::new(),
            law: LawSpec::Coulomb,
        }
    }

    /// What slips (default [`SlipKind::Axial`]); a seat's `axis` is its pin axis (a ball's
    /// is kept but not used) and its limits are moments (N m).
    #[must_use]
    pub fn kind(mut self, kind: SlipKind) -> Self {
        self.kind = kind;
        self
    }

    /// Limits proportional to the normal load through the joint; the joint's
    /// `static_force` / `kinetic_force` are then replaced by the limits at zero load
    /// (the preload's). The slider must have a compressive path (a member, not only
    /// cables).
    #[must_use]
    pub fn normal_load(mut self, normal: NormalLoad) -> Self {
        self.normal_load = Some(normal);
        self
    }

    /// The friction law (default Coulomb); its force levels are the joint's limits.
    #[must_use]
    pub fn law(mut self, law: LawSpec) -> Self {
        self.law = law;
        self
    }
    /// Tangential (pre-slip) stiffness, N/m.
    #[must_use]
    pub fn tangential_stiffness(mut self, k: f64) -> Self {
        self.tangential_stiffness = Some(k);
        self
    }
    /// Slip offset at the reference state, m.
    #[must_use]
    pub fn initial_offset(mut self, offset: f64) -> Self {
        self.initial_offset = offset;
        self
    }
    /// The slider's load path (default: every member at the slider node).
    #[must_use]
    pub fn slipping_members(mut self, members: Vec<MemberId>) -> Self {
        self.slipping_members = members;
        self
    }
}

/// Description of a support for [`StructureBuilder::add_support`].
#[derive(Clone, Debug, PartialEq)]
pub struct SupportDesc {
    pub(super) node: NodeId,
    pub(super) fixed: FixedDofs,
    pub(super) rotations: FixedDofs,
    pub(super) springs: Vector3<f64>,
}

impl SupportDesc {
    /// Fixed DOFs at a node.
    pub fn fixed(node: NodeId, fixed: FixedDofs) -> Self {
        Self {
            node,
            fixed,
            rotations: FixedDofs::NONE,
            springs: Vector3::zeros(),
        }
    }
    /// Grounded springs (N/m along x, y, z) at a node.
    pub fn springs(node: NodeId, springs: [f64; 3]) -> Self {
        Self {
            node,
            fixed: FixedDofs::NONE,
            rotations: FixedDofs::NONE,
            springs: Vector3::from(springs),
        }
    }
    /// Fix rotations about the global axes (they act where a frame member gives the node
    /// rotational DOFs; a clamp is `fixed(n, ALL).fix_rotations(ALL)`).
    #[must_use]
    pub fn fix_rotations(mut self, rotations: FixedDofs) -> Self {
        self.rotations = rotations;
        self
    }
    /// Add grounded springs to a support.
    #[must_use]
    pub fn with_springs(mut self, springs: [f64; 3]) -> Self {
        self.springs = Vector3::from(springs);
        self
    }
}

/// Builds a [`Structure`]; [`build`](StructureBuilder::build) validates everything
/// except stiffness singularity (checked by [`crate::fe::check_stability`]).
#[derive(Clone, Debug, Default)]
pub struct StructureBuilder {
    pub(super) name: String,
    pub(super) reference_temperature: f64,
    pub(super) boundary: Boundary,
    pub(super) nodes: Vec<NodeDesc>,
    pub(super) members: Vec<MemberDesc>,
    pub(super) cables: Vec<CableDesc>,
    pub(super) joints: Vec<FrictionJointDesc>,
    pub(super) supports: Vec<SupportDesc>,
    pub(super) closures: Vec<Closure>,
    pub(super) sensors: Vec<SensorSpec>,
}

impl StructureBuilder {
    /// An empty structure, T_ref = 293.15 K, supported boundary.
    pub fn new(name: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            reference_temperature: 293.15,
            ..Default::default()
        }
    }
    /// Stress-free reference temperature, K.
    #[must_use]
    pub fn reference_temperature(mut self, t_ref: f64) -> Self {
        self.reference_temperature = t_ref;
        self
    }
    /// Intended boundary condition.
    #[must_use]
    pub fn boundary(mut self, boundary: Boundary) -> Self {
        self.boundary = boundary;
        self
    }
    /// Add a node; handles are assigned in insertion order.
    pub fn add_node(&mut self, node: NodeDesc) -> NodeId {
        self.nodes.push(node);
        NodeId(self.nodes.len() - 1)
    }
    /// Add an axial member.
    pub fn add_member(&mut self, member: MemberDesc) -> MemberId {
        self.members.push(member);
        MemberId(self.members.len() - 1)
    }
    /// Add a cable.
    pub fn add_cable(&mut self, cable: CableDesc) -> CableId {
        self.cables.push(cable);
        CableId(self.cables.len() - 1)
    }
    /// Add a friction joint.
    pub fn add_friction_joint(&mut self, joint: FrictionJointDesc) -> FrictionJointId {
        self.joints.push(joint);
        FrictionJointId(self.joints.len() - 1)
    }
    /// Add a support.
    pub fn add_support(&mut self, support: SupportDesc) -> SupportId {
        self.supports.push(support);
        SupportId(self.supports.len() - 1)
    }
    /// Declare a sensor (resolved and validated on build; see
    /// [`Structure::resolve_sensor`]).
    pub fn add_sensor(&mut self, sensor: SensorSpec) {
        self.sensors.push(sensor);
    }
    /// Record a loop closure (information only).
    pub fn add_closure(&mut self, closure: Closure) {
        self.closures.push(closure);
    }
    /// Number of nodes added so far.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Validate and freeze.
    pub fn build(self) -> Result<Structure, StructureError> {
        self.build_traced().map_err(|f| f.error)
    }
}
