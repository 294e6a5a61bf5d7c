//! [`StructureBuilder`]: construct and validate a [`Structure`] in code.

use nalgebra::{Unit, Vector3};

use super::{
    Boundary, Buckling, Cable, CableId, Closure, FixedDofs, FrictionJoint, FrictionJointId, Member,
    MemberId, Node, NodeId, Pretension, Section, SensorSpec, Structure, StructureError, Support,
    SupportId, ThermalProps,
};

/// Relative tolerance of a declared member length against the node distance.
pub const LENGTH_TOLERANCE: f64 = 1e-4;

/// Description of a node for [`StructureBuilder::add_node`].
#[derive(Clone, Debug, PartialEq)]
pub struct NodeDesc {
    name: String,
    position: Vector3<f64>,
    mass: f64,
    group: Option<String>,
    thermal: ThermalProps,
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
    name: String,
    a: NodeId,
    b: NodeId,
    section: Section,
    group: String,
    length: Option<f64>,
    buckling: Option<Buckling>,
    thermal: ThermalProps,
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
        }
    }
    /// Group label.
    #[must_use]
    pub fn group(mut self, group: impl Into<String>) -> Self {
        self.group = group.into();
        self
    }
    /// Declared length, m, checked against the node distance (relative tolerance
    /// [`LENGTH_TOLERANCE`]).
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
    name: String,
    a: NodeId,
    b: NodeId,
    section: Section,
    group: String,
    length: Option<f64>,
    pretension: Pretension,
    thermal: ThermalProps,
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
    name: String,
    pin: NodeId,
    slider: NodeId,
    axis: Vector3<f64>,
    static_force: f64,
    kinetic_force: f64,
    tangential_stiffness: Option<f64>,
    initial_offset: f64,
    slipping_members: Vec<MemberId>,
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
            tangential_stiffness: None,
            initial_offset: 0.0,
            slipping_members: Vec::new(),
        }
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
    node: NodeId,
    fixed: FixedDofs,
    springs: Vector3<f64>,
}

impl SupportDesc {
    /// Fixed DOFs at a node.
    pub fn fixed(node: NodeId, fixed: FixedDofs) -> Self {
        Self {
            node,
            fixed,
            springs: Vector3::zeros(),
        }
    }
    /// Grounded springs (N/m along x, y, z) at a node.
    pub fn springs(node: NodeId, springs: [f64; 3]) -> Self {
        Self {
            node,
            fixed: FixedDofs::NONE,
            springs: Vector3::from(springs),
        }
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
    name: String,
    reference_temperature: f64,
    boundary: Boundary,
    nodes: Vec<NodeDesc>,
    members: Vec<MemberDesc>,
    cables: Vec<CableDesc>,
    joints: Vec<FrictionJointDesc>,
    supports: Vec<SupportDesc>,
    closures: Vec<Closure>,
    sensors: Vec<SensorSpec>,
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
        if !self.reference_temperature.is_finite() || self.reference_temperature <= 0.0 {
            return Err(nonphys(
                &self.name,
                "reference_temperature",
                self.reference_temperature,
                "(0, inf) K",
            ));
        }
        let n = self.nodes.len();
        let mut names = std::collections::BTreeSet::new();
        let mut nodes = Vec::with_capacity(n);
        for d in self.nodes {
            if !names.insert(d.name.clone()) {
                return Err(StructureError::DuplicateName {
                    kind: "node",
                    name: d.name,
                });
            }
            if !d.position.iter().all(|v| v.is_finite()) {
                return Err(nonphys(&d.name, "position", f64::NAN, "finite coordinates"));
            }
            if !(d.mass.is_finite() && d.mass >= 0.0) {
                return Err(nonphys(&d.name, "mass", d.mass, "[0, inf) kg"));
            }
            check_thermal(&d.name, &d.thermal)?;
            nodes.push(Node {
                name: d.name,
                position: d.position,
                mass: d.mass,
                group: d.group,
                thermal: d.thermal,
            });
        }
        let check_node = |item: &str, id: NodeId| {
            if id.0 >= n {
                Err(StructureError::InvalidHandle {
                    item: item.to_string(),
                    what: "node",
                    index: id.0,
                })
            } else {
                Ok(())
            }
        };
        let span = |item: &str, a: NodeId, b: NodeId, declared: Option<f64>| {
            check_node(item, a)?;
            check_node(item, b)?;
            if a == b {
                return Err(StructureError::SameEnds {
                    item: item.to_string(),
                    node: nodes[a.0].name.clone(),
                });
            }
            let l = (nodes[b.0].position - nodes[a.0].position).norm();
            if l <= 0.0 {
                return Err(nonphys(
                    item,
                    "length",
                    l,
                    "(0, inf) m (coincident end nodes)",
                ));
            }
            if let Some(d) = declared {
                if !(d.is_finite() && d > 0.0) {
                    return Err(nonphys(item, "length", d, "(0, inf) m"));
                }
                if (d - l).abs() > LENGTH_TOLERANCE * l {
                    return Err(StructureError::LengthMismatch {
                        item: item.to_string(),
                        declared: d,
                        geometric: l,
                    });
                }
            }
            Ok(l)
        };
        let mut link_names = std::collections::BTreeSet::new();
        let mut members = Vec::with_capacity(self.members.len());
        for d in self.members {
            if !link_names.insert(d.name.clone()) {
                return Err(StructureError::DuplicateName {
                    kind: "member",
                    name: d.name,
                });
            }
            check_section(&d.name, &d.section)?;
            let length = span(&d.name, d.a, d.b, d.length)?;
            if let Some(bk) = d.buckling {
                if !(bk.second_moment.is_finite() && bk.second_moment > 0.0) {
                    return Err(nonphys(
                        &d.name,
                        "second_moment",
                        bk.second_moment,
                        "(0, inf) m^4",
                    ));
                }
                if !(bk.end_fixity.is_finite() && bk.end_fixity > 0.0) {
                    return Err(nonphys(&d.name, "end_fixity", bk.end_fixity, "(0, inf)"));
                }
            }
            check_thermal(&d.name, &d.thermal)?;
            members.push(Member {
                name: d.name,
                a: d.a,
                b: d.b,
                group: d.group,
                section: d.section,
                length,
                buckling: d.buckling,
                thermal: d.thermal,
            });
        }
        let mut cables = Vec::with_capacity(self.cables.len());
        for d in self.cables {
            if !link_names.insert(d.name.clone()) {
                return Err(StructureError::DuplicateName {
                    kind: "member",
                    name: d.name,
                });
            }
            check_section(&d.name, &d.section)?;
            let length = span(&d.name, d.a, d.b, d.length)?;
            match d.pretension {
                Pretension::Force(p) if !(p.is_finite() && p >= 0.0) => {
                    return Err(nonphys(&d.name, "pretension", p, "[0, inf) N"));
                }
                Pretension::RestLength(l0) if !(l0.is_finite() && l0 > 0.0) => {
                    return Err(nonphys(&d.name, "rest_length", l0, "(0, inf) m"));
                }
                _ => {}
            }
            check_thermal(&d.name, &d.thermal)?;
            cables.push(Cable {
                name: d.name,
                a: d.a,
                b: d.b,
                group: d.group,
                section: d.section,
                length,
                pretension: d.pretension,
                thermal: d.thermal,
            });
        }
        let mut joint_names = std::collections::BTreeSet::new();
        let mut slider_of: Vec<Option<usize>> = vec![None; n];
        let mut joints = Vec::with_capacity(self.joints.len());
        for d in self.joints {
            if !joint_names.insert(d.name.clone()) {
                return Err(StructureError::DuplicateName {
                    kind: "friction joint",
                    name: d.name,
                });
            }
            check_node(&d.name, d.pin)?;
            check_node(&d.name, d.slider)?;
            if d.pin == d.slider {
                return Err(StructureError::SameEnds {
                    item: d.name.clone(),
                    node: nodes[d.pin.0].name.clone(),
                });
            }
            let norm = d.axis.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(nonphys(&d.name, "axis", norm, "a non-zero finite vector"));
            }
            if !(d.static_force.is_finite() && d.static_force > 0.0) {
                return Err(nonphys(
                    &d.name,
                    "static_force",
                    d.static_force,
                    "(0, inf) N",
                ));
            }
            if !(d.kinetic_force.is_finite() && d.kinetic_force > 0.0) {
                return Err(nonphys(
                    &d.name,
                    "kinetic_force",
                    d.kinetic_force,
                    "(0, Fs] N",
                ));
            }
            if d.kinetic_force > d.static_force {
                return Err(StructureError::KineticExceedsStatic {
                    joint: d.name,
                    kinetic: d.kinetic_force,
                    static_force: d.static_force,
                });
            }
            if let Some(k) = d.tangential_stiffness {
                if !(k.is_finite() && k > 0.0) {
                    return Err(nonphys(&d.name, "tangential_stiffness", k, "(0, inf) N/m"));
                }
            }
            if !d.initial_offset.is_finite() {
                return Err(nonphys(
                    &d.name,
                    "initial_offset",
                    d.initial_offset,
                    "finite m",
                ));
            }
            for m in &d.slipping_members {
                if m.0 >= members.len() {
                    return Err(StructureError::InvalidHandle {
                        item: d.name.clone(),
                        what: "member",
                        index: m.0,
                    });
                }
            }
            if slider_of[d.slider.0].is_some() {
                return Err(StructureError::JointTopology {
                    joint: d.name,
                    node: nodes[d.slider.0].name.clone(),
                });
            }
            slider_of[d.slider.0] = Some(joints.len());
            joints.push(FrictionJoint {
                name: d.name,
                pin: d.pin,
                slider: d.slider,
                axis: Unit::new_normalize(d.axis),
                static_force: d.static_force,
                kinetic_force: d.kinetic_force,
                tangential_stiffness: d.tangential_stiffness,
                initial_offset: d.initial_offset,
                slipping_members: d.slipping_members,
            });
        }
        // Chains pin <- slider must not loop back.
        for (start, start_node) in nodes.iter().enumerate() {
            let mut cur = start;
            for _ in 0..=n {
                match slider_of[cur] {
                    Some(j) => {
                        cur = joints[j].pin.0;
                        if cur == start {
                            return Err(StructureError::JointTopology {
                                joint: joints[j].name.clone(),
                                node: start_node.name.clone(),
                            });
                        }
                    }
                    None => break,
                }
            }
        }
        let mut supports = Vec::with_capacity(self.supports.len());
        for d in self.supports {
            check_node("support", d.node)?;
            let name = &nodes[d.node.0].name;
            for &k in d.springs.iter() {
                if !(k.is_finite() && k >= 0.0) {
                    return Err(nonphys(name, "spring", k, "[0, inf) N/m"));
                }
            }
            if let Some(j) = slider_of[d.node.0] {
                return Err(StructureError::SupportOnSlider {
                    node: name.clone(),
                    joint: joints[j].name.clone(),
                });
            }
            supports.push(Support {
                node: d.node,
                fixed: d.fixed,
                springs: d.springs,
            });
        }
        match self.boundary {
            Boundary::Free if supports.iter().any(|s| s.fixed.any()) => {
                return Err(StructureError::Boundary {
                    boundary: "free",
                    reason:
                        "a free-free structure has no fixed DOFs (use springs for a suspension)",
                })
            }
            Boundary::Supported if supports.is_empty() => {
                return Err(StructureError::Boundary {
                    boundary: "supported",
                    reason:
                        "no supports given (declare the boundary free for a free-free structure)",
                })
            }
            _ => {}
        }
        let mut s = Structure {
            name: self.name,
            reference_temperature: self.reference_temperature,
            boundary: self.boundary,
            nodes,
            members,
            cables,
            friction_joints: joints,
            supports,
            closures: self.closures,
            sensors: Vec::new(),
        };
        check_connected(&s)?;
        let mut sensor_names = std::collections::BTreeSet::new();
        let mut sensors = Vec::with_capacity(self.sensors.len());
        for spec in &self.sensors {
            if !sensor_names.insert(spec.name.clone()) {
                return Err(StructureError::DuplicateName {
                    kind: "sensor",
                    name: spec.name.clone(),
                });
            }
            sensors.push(s.resolve_sensor(spec)?);
        }
        s.sensors = sensors;
        Ok(s)
    }
}

fn nonphys(item: &str, parameter: &'static str, value: f64, range: &'static str) -> StructureError {
    StructureError::NonPhysical {
        item: item.to_string(),
        parameter,
        value,
        range,
    }
}

fn check_section(item: &str, s: &Section) -> Result<(), StructureError> {
    if !(s.youngs_modulus.is_finite() && s.youngs_modulus > 0.0) {
        return Err(nonphys(
            item,
            "youngs_modulus",
            s.youngs_modulus,
            "(0, inf) Pa",
        ));
    }
    if !(s.area.is_finite() && s.area > 0.0) {
        return Err(nonphys(item, "area", s.area, "(0, inf) m^2"));
    }
    if !(s.density.is_finite() && s.density > 0.0) {
        return Err(nonphys(item, "density", s.density, "(0, inf) kg/m^3"));
    }
    if !s.cte.is_finite() {
        return Err(nonphys(item, "cte", s.cte, "finite 1/K"));
    }
    Ok(())
}

fn check_thermal(item: &str, t: &ThermalProps) -> Result<(), StructureError> {
    let pos = [
        ("specific_heat", t.specific_heat, "(0, inf) J/(kg K)"),
        ("conductivity", t.conductivity, "(0, inf) W/(m K)"),
        ("diameter", t.diameter, "(0, inf) m"),
        ("surface_area", t.surface_area, "(0, inf) m^2"),
        ("projected_area", t.projected_area, "(0, inf) m^2"),
        ("mass", t.mass, "(0, inf) kg"),
    ];
    for (p, v, r) in pos {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(nonphys(item, p, v, r));
            }
        }
    }
    for (p, v) in [
        ("absorptivity", t.absorptivity),
        ("emissivity", t.emissivity),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && (0.0..=1.0).contains(&v)) {
                return Err(nonphys(item, p, v, "[0, 1]"));
            }
        }
    }
    Ok(())
}

fn check_connected(s: &Structure) -> Result<(), StructureError> {
    let n = s.nodes.len();
    if n == 0 {
        return Ok(());
    }
    let mut adj: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut link = |a: NodeId, b: NodeId| {
        adj[a.0].push(b.0);
        adj[b.0].push(a.0);
    };
    for m in &s.members {
        link(m.a, m.b);
    }
    for c in &s.cables {
        link(c.a, c.b);
    }
    for j in &s.friction_joints {
        link(j.pin, j.slider);
    }
    let mut seen = vec![false; n];
    let mut stack = vec![0usize];
    seen[0] = true;
    while let Some(i) = stack.pop() {
        for &k in &adj[i] {
            if !seen[k] {
                seen[k] = true;
                stack.push(k);
            }
        }
    }
    let count = seen.iter().filter(|v| !**v).count();
    if count > 0 {
        let ex = seen.iter().position(|v| !*v).unwrap_or(0);
        return Err(StructureError::Disconnected {
            root: s.nodes[0].name.clone(),
            count,
            example: s.nodes[ex].name.clone(),
        });
    }
    Ok(())
}
