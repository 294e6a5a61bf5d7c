//! Validation of a [`StructureBuilder`] into a [`Structure`], one step per item kind.
//!
//! Every error is tagged with the item it is about (kind and insertion index) so that a
//! reader (the URDF loader) can place it on the element and attribute it came from.

use std::collections::{HashMap, HashSet};

use nalgebra::Unit;

use crate::fe::FrameSection;

use super::builder::LENGTH_TOLERANCE;
use super::builder::{CableDesc, FrictionJointDesc, MemberDesc, NodeDesc, SupportDesc};
use super::SensorSpec;

use super::{
    section_area, Boundary, Cable, CableId, EndConnection, Frame, FrameDesc, FrictionJoint, Member,
    MemberId, Node, NodeId, Pretension, Section, Sensor, Structure, StructureBuilder,
    StructureError, Support, ThermalProps, MAX_FRAME_SEGMENTS,
};

/// Relative round-off allowed when kinetic friction exceeds static friction (Fk computed
/// as mu_k N n against Fs = mu_s N n); within it Fk is clamped to Fs.
pub(crate) const KINETIC_ROUNDOFF: f64 = 1e-12;

/// Largest coordinate of a node, and largest slip offset, m: 1000 km (f64 then still
/// resolves lengths to better than 1e-9 m).
pub const MAX_COORDINATE: f64 = 1e6;

/// Largest coefficient of thermal expansion, 1/K (a thousand times that of aluminium:
/// beyond it a temperature change of a few kelvin strains a member past any material).
pub const MAX_CTE: f64 = 1e-2;

/// Largest tangential (presliding) stiffness of a friction joint, N/m (beyond a rigid
/// steel bolt's by orders of magnitude; stiffer interfaces overflow the scene's energy).
pub const MAX_TANGENTIAL_STIFFNESS: f64 = 1e12;

/// The item a build error is about: its kind and insertion index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Item {
    /// The structure as a whole (reference temperature, boundary).
    Structure,
    /// A node.
    Node(usize),
    /// An axial member.
    Member(usize),
    /// A cable.
    Cable(usize),
    /// A friction joint.
    FrictionJoint(usize),
    /// A support.
    Support(usize),
    /// A sensor.
    Sensor(usize),
}

/// Which part of an item's description a rejected quantity belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Part {
    /// A value given in the description (or the item's name, ends, handles).
    Given,
    /// One of the item's thermal slots.
    Thermal,
    /// A quantity the builder computed (a length from the node positions).
    Derived,
}

/// A failed build: the error, the item and the part of it at fault.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct BuildFailure {
    /// The error.
    pub error: StructureError,
    /// The item it is about.
    pub item: Item,
    /// The part of the item at fault.
    pub part: Part,
}

type V<T> = Result<T, BuildFailure>;

fn tag(item: Item, part: Part) -> impl Fn(StructureError) -> BuildFailure {
    move |error| BuildFailure { error, item, part }
}

fn given(item: Item) -> impl Fn(StructureError) -> BuildFailure {
    tag(item, Part::Given)
}

pub(super) fn nonphys(
    item: &str,
    parameter: &'static str,
    value: f64,
    range: &'static str,
) -> StructureError {
    StructureError::NonPhysical {
        item: item.to_string(),
        parameter,
        value,
        range,
    }
}

/// `Ok` when `v` is finite and positive.
fn positive(
    item: &str,
    parameter: &'static str,
    v: f64,
    range: &'static str,
) -> Result<(), StructureError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(nonphys(item, parameter, v, range))
    }
}

impl StructureBuilder {
    /// Validate and freeze, naming the item at fault on failure.
    pub(crate) fn build_traced(self) -> V<Structure> {
        positive(
            &self.name,
            "reference_temperature",
            self.reference_temperature,
            "(0, inf) K",
        )
        .map_err(given(Item::Structure))?;
        let nodes = build_nodes(self.nodes)?;
        // Members and cables share one namespace.
        let mut link_repeats = repeats(
            self.members
                .iter()
                .map(|d| d.name.as_str())
                .chain(self.cables.iter().map(|d| d.name.as_str())),
        );
        let cable_repeats = link_repeats.split_off(self.members.len());
        let members = build_members(self.members, &nodes, &link_repeats)?;
        let cables = build_cables(self.cables, &nodes, &cable_repeats)?;
        let (friction_joints, slider_of) = build_joints(self.joints, &nodes, &members)?;
        check_joint_loops(&friction_joints, &slider_of, &nodes)?;
        let supports = build_supports(self.supports, &nodes, &slider_of, &friction_joints)?;
        check_boundary(self.boundary, &supports).map_err(given(Item::Structure))?;
        let mut s = Structure {
            name: self.name,
            reference_temperature: self.reference_temperature,
            boundary: self.boundary,
            nodes,
            members,
            cables,
            friction_joints,
            supports,
            closures: self.closures,
            sensors: Vec::new(),
        };
        check_connected(&s)?;
        s.sensors = resolve_sensors(&s, &self.sensors)?;
        Ok(s)
    }
}

/// The items named by sensors: node, member and cable handles by name.
type LinkIndex<'s> = HashMap<&'s str, (Option<NodeId>, Option<MemberId>, Option<CableId>)>;

/// Resolve the sensors against the structure through a name index (linear in the
/// number of items and sensors).
fn resolve_sensors(s: &Structure, specs: &[SensorSpec]) -> V<Vec<Sensor>> {
    if specs.is_empty() {
        return Ok(Vec::new());
    }
    let mut index: LinkIndex<'_> = HashMap::new();
    for (i, n) in s.nodes.iter().enumerate().rev() {
        index.entry(&n.name).or_default().0 = Some(NodeId(i));
    }
    for (i, m) in s.members.iter().enumerate().rev() {
        index.entry(&m.name).or_default().1 = Some(MemberId(i));
    }
    for (i, c) in s.cables.iter().enumerate().rev() {
        index.entry(&c.name).or_default().2 = Some(CableId(i));
    }
    let mut names = HashSet::new();
    let mut sensors = Vec::with_capacity(specs.len());
    for (i, spec) in specs.iter().enumerate() {
        let e = given(Item::Sensor(i));
        if !names.insert(spec.name.as_str()) {
            return Err(e(StructureError::DuplicateName {
                kind: "sensor",
                name: spec.name.clone(),
            }));
        }
        let (node, member, cable) = index.get(spec.kind.link()).copied().unwrap_or_default();
        sensors.push(s.resolve_sensor_at(spec, node, member, cable).map_err(&e)?);
    }
    Ok(sensors)
}

/// Per name, whether it repeats an earlier one.
fn repeats<'a>(names: impl Iterator<Item = &'a str>) -> Vec<bool> {
    let mut seen = HashSet::new();
    names.map(|n| !seen.insert(n)).collect()
}

fn build_nodes(descs: Vec<NodeDesc>) -> V<Vec<Node>> {
    let repeated = repeats(descs.iter().map(|d| d.name.as_str()));
    let mut nodes = Vec::with_capacity(descs.len());
    for (i, d) in descs.into_iter().enumerate() {
        let at = Item::Node(i);
        let e = given(at);
        if repeated[i] {
            return Err(e(StructureError::DuplicateName {
                kind: "node",
                name: d.name,
            }));
        }
        if let Some(&x) = d.position.iter().find(|x| !(x.abs() <= MAX_COORDINATE)) {
            let range = "finite coordinates, |x| <= 1e6 m";
            return Err(e(nonphys(&d.name, "position", x, range)));
        }
        if !(d.mass.is_finite() && d.mass >= 0.0) {
            return Err(e(nonphys(&d.name, "mass", d.mass, "[0, inf) kg")));
        }
        check_thermal(&d.name, &d.thermal).map_err(tag(at, Part::Thermal))?;
        nodes.push(Node {
            name: d.name,
            position: d.position,
            mass: d.mass,
            group: d.group,
            thermal: d.thermal,
        });
    }
    Ok(nodes)
}

fn check_node(nodes: &[Node], item: &str, id: NodeId) -> Result<(), StructureError> {
    if id.0 >= nodes.len() {
        Err(StructureError::InvalidHandle {
            item: item.to_string(),
            what: "node",
            index: id.0,
        })
    } else {
        Ok(())
    }
}

/// The length between two end nodes, checked against a declared length.
fn span(nodes: &[Node], at: Item, name: &str, ends: [NodeId; 2], declared: Option<f64>) -> V<f64> {
    let e = given(at);
    let [a, b] = ends;
    check_node(nodes, name, a).map_err(&e)?;
    check_node(nodes, name, b).map_err(&e)?;
    if a == b {
        return Err(e(StructureError::SameEnds {
            item: name.to_string(),
            node: nodes[a.0].name.clone(),
        }));
    }
    let l = (nodes[b.0].position - nodes[a.0].position).norm();
    if l <= 0.0 {
        let range = "(0, inf) m (coincident end nodes)";
        return Err(tag(at, Part::Derived)(nonphys(name, "length", l, range)));
    }
    if let Some(d) = declared {
        positive(name, "length", d, "(0, inf) m").map_err(&e)?;
        if (d - l).abs() > LENGTH_TOLERANCE * l {
            return Err(e(StructureError::LengthMismatch {
                item: name.to_string(),
                declared: d,
                geometric: l,
            }));
        }
    }
    Ok(l)
}

fn unique_link(repeated: bool, name: &str) -> Result<(), StructureError> {
    if repeated {
        Err(StructureError::DuplicateName {
            kind: "member",
            name: name.to_string(),
        })
    } else {
        Ok(())
    }
}

/// What members and cables share: a unique name, the section, the length between the
/// end nodes (returned) and the products of the section and the length.
fn check_axial(
    nodes: &[Node],
    at: Item,
    repeated: bool,
    name: &str,
    ends: [NodeId; 2],
    section: &Section,
    declared: Option<f64>,
) -> V<f64> {
    let e = given(at);
    unique_link(repeated, name).map_err(&e)?;
    check_section(name, section).map_err(&e)?;
    let length = span(nodes, at, name, ends, declared)?;
    check_products(name, section, length).map_err(tag(at, Part::Derived))?;
    Ok(length)
}

fn build_members(descs: Vec<MemberDesc>, nodes: &[Node], repeated: &[bool]) -> V<Vec<Member>> {
    let mut members = Vec::with_capacity(descs.len());
    for (i, d) in descs.into_iter().enumerate() {
        let at = Item::Member(i);
        let e = given(at);
        let ends = [d.a, d.b];
        let length = check_axial(nodes, at, repeated[i], &d.name, ends, &d.section, d.length)?;
        if let Some(bk) = d.buckling {
            positive(&d.name, "second_moment", bk.second_moment, "(0, inf) m^4").map_err(&e)?;
            positive(&d.name, "end_fixity", bk.end_fixity, "(0, inf)").map_err(&e)?;
            let ei = d.section.youngs_modulus * bk.second_moment;
            positive(&d.name, "bending rigidity E I", ei, OVERFLOW)
                .map_err(tag(at, Part::Derived))?;
        }
        check_thermal(&d.name, &d.thermal).map_err(tag(at, Part::Thermal))?;
        let frame = match &d.frame {
            Some(f) => Some(build_frame(&d.name, &d.section, f, nodes, ends).map_err(&e)?),
            None => None,
        };
        members.push(Member {
            name: d.name,
            a: d.a,
            b: d.b,
            group: d.group,
            section: d.section,
            length,
            buckling: d.buckling,
            thermal: d.thermal,
            frame,
        });
    }
    Ok(members)
}

/// A frame member's section, segments and end connections.
fn build_frame(
    name: &str,
    section: &Section,
    f: &FrameDesc,
    nodes: &[Node],
    ends: [NodeId; 2],
) -> Result<Frame, StructureError> {
    if !(1..=MAX_FRAME_SEGMENTS).contains(&f.segments) {
        return Err(StructureError::Segments {
            member: name.to_string(),
            segments: f.segments,
            max: MAX_FRAME_SEGMENTS,
        });
    }
    let mut b = FrameSection::builder(
        section.youngs_modulus,
        section.density,
        section.cte,
        f.bending.shape(section.area),
    );
    if let Some(g) = f.shear_modulus {
        b = b.shear_modulus(g);
    }
    if let Some(nu) = f.poisson_ratio {
        b = b.poisson_ratio(nu);
    }
    if let Some(j) = f.torsion_constant {
        b = b.torsion_constant(j);
    }
    let fs = b.build().map_err(|e| frame_error(name, e))?;
    if let Some(a) = section_area(&f.bending) {
        if !(a.is_finite() && (a - section.area).abs() <= 1e-9 * a) {
            let range = "the area of the frame section (pi d^2 / 4, or the tube's)";
            return Err(nonphys(name, "area", section.area, range));
        }
    }
    let axis = (nodes[ends[1].0].position - nodes[ends[0].0].position).normalize();
    let mut torsion_free = 0;
    for end in &f.ends {
        if let EndConnection::Pinned { axis: pin } = end {
            if !pin.iter().all(|x| x.is_finite()) {
                return Err(nonphys(name, "axis", f64::NAN, "a non-zero finite vector"));
            }
            if pin.dot(&axis).abs() > 1.0 - 1e-9 {
                torsion_free += 1;
            }
        }
        if matches!(end, EndConnection::Ball) {
            torsion_free += 1;
        }
    }
    if torsion_free == 2 {
        return Err(StructureError::FrameEnds {
            member: name.to_string(),
            message: "both ends are free to rotate about the member axis (torsion mechanism): moment-connect one end or pin it about another axis".into(),
        });
    }
    let gj = fs.torsional_rigidity();
    positive(name, "torsional rigidity G J", gj, OVERFLOW)?;
    let ei = fs.bending_rigidity();
    positive(name, "bending rigidity E I", ei[0].min(ei[1]), OVERFLOW)?;
    Ok(Frame {
        bending: f.bending,
        section: fs,
        segments: f.segments,
        ends: f.ends,
    })
}

/// A frame-section error as a non-physical value of the attribute it names.
fn frame_error(name: &str, e: crate::fe::FrameError) -> StructureError {
    match e {
        crate::fe::FrameError::OutOfRange {
            parameter,
            value,
            range,
        } => {
            let p = match parameter.as_str() {
                "section.diameter" => "diameter",
                "section.outer_diameter" => "outer_diameter",
                "section.wall" => "wall",
                "section.area" => "area",
                "section.second_moment_y" | "section.second_moment_z" => "second_moment",
                "section.shear_modulus" => "shear_modulus",
                "section.poisson_ratio" => "poisson_ratio",
                "section.torsion_constant" => "torsion_constant",
                "section.youngs_modulus" => "youngs_modulus",
                "section.density" => "density",
                _ => "cte",
            };
            nonphys(name, p, value, range)
        }
        other => StructureError::FrameEnds {
            member: name.to_string(),
            message: other.to_string(),
        },
    }
}

fn build_cables(descs: Vec<CableDesc>, nodes: &[Node], repeated: &[bool]) -> V<Vec<Cable>> {
    let mut cables = Vec::with_capacity(descs.len());
    for (i, d) in descs.into_iter().enumerate() {
        let at = Item::Cable(i);
        let e = given(at);
        let ends = [d.a, d.b];
        let length = check_axial(nodes, at, repeated[i], &d.name, ends, &d.section, d.length)?;
        match d.pretension {
            Pretension::Force(p) if !(p.is_finite() && p >= 0.0) => {
                return Err(e(nonphys(&d.name, "pretension", p, "[0, inf) N")));
            }
            Pretension::RestLength(l0) => {
                positive(&d.name, "rest_length", l0, "(0, inf) m").map_err(&e)?;
            }
            Pretension::Force(p) if !(p / d.section.axial_rigidity()).is_finite() => {
                let range = "[0, inf) N with P / (E A) finite";
                return Err(e(nonphys(&d.name, "pretension", p, range)));
            }
            _ => {}
        }
        check_thermal(&d.name, &d.thermal).map_err(tag(at, Part::Thermal))?;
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
    Ok(cables)
}

/// A joint's limits and law alone (a run file's override); returns Fk.
pub(super) fn check_joint_law(d: &FrictionJointDesc) -> Result<f64, StructureError> {
    check_friction(d)
}

/// The joint's friction law with its limits: a parameter out of range is named as the
/// joint's (`static_force`, `kinetic_force` for the levels). A compliant law carries its
/// own presliding stiffness, so `tangential_stiffness` is refused with one.
fn check_law(d: &FrictionJointDesc) -> Result<(), StructureError> {
    if d.law.is_compliant() && d.tangential_stiffness.is_some() {
        return Err(nonphys(
            &d.name,
            "tangential_stiffness",
            d.tangential_stiffness.unwrap_or(f64::NAN),
            "not allowed with a compliant law (the law carries its presliding stiffness)",
        ));
    }
    let fk = d.kinetic_force.min(d.static_force);
    match d.law.build(d.static_force, fk) {
        Ok(_) => Ok(()),
        Err(crate::friction::FrictionError::OutOfRange {
            parameter,
            value,
            range,
        }) => {
            let parameter = match parameter {
                "fs" => "static_force",
                "fk" | "fc" => "kinetic_force",
                p => p,
            };
            Err(nonphys(&d.name, parameter, value, range))
        }
    }
}

/// One friction joint's limits, stiffness and offset; returns Fk (clamped to Fs within
/// [`KINETIC_ROUNDOFF`]).
fn check_friction(d: &FrictionJointDesc) -> Result<f64, StructureError> {
    let norm = d.axis.norm();
    positive(&d.name, "axis", norm, "a non-zero finite vector")?;
    if d.kind.is_rotation() && d.initial_offset != 0.0 {
        return Err(StructureError::SeatOffset {
            joint: d.name.clone(),
            kind: d.kind.name(),
            value: d.initial_offset,
        });
    }
    if let Some(n) = d.normal_load {
        // Re-checked here for joints built in code (the URDF reader checks each attribute).
        crate::friction::NormalLoad::new(n.mu_static, n.mu_kinetic, n.arm, n.preload).map_err(
            |crate::friction::FrictionError::OutOfRange {
                 parameter,
                 value,
                 range,
             }| nonphys(&d.name, parameter, value, range),
        )?;
        if let Some(k) = d.tangential_stiffness {
            positive(&d.name, "tangential_stiffness", k, "(0, inf)")?;
        }
        return Ok(n.kinetic_limit(0.0));
    }
    positive(&d.name, "static_force", d.static_force, "(0, inf) N")?;
    positive(&d.name, "kinetic_force", d.kinetic_force, "(0, Fs] N")?;
    if d.kinetic_force > d.static_force * (1.0 + KINETIC_ROUNDOFF) {
        return Err(StructureError::KineticExceedsStatic {
            joint: d.name.clone(),
            kinetic: d.kinetic_force,
            static_force: d.static_force,
        });
    }
    if let Some(k) = d.tangential_stiffness {
        positive(&d.name, "tangential_stiffness", k, "(0, 1e12] N/m")?;
        if k > MAX_TANGENTIAL_STIFFNESS {
            return Err(nonphys(&d.name, "tangential_stiffness", k, "(0, 1e12] N/m"));
        }
    }
    check_law(d)?;
    if !(d.initial_offset.abs() <= MAX_COORDINATE) {
        let v = d.initial_offset;
        return Err(nonphys(
            &d.name,
            "initial_offset",
            v,
            "finite, |offset| <= 1e6 m",
        ));
    }
    Ok(d.kinetic_force.min(d.static_force))
}

/// A load-dependent joint needs a member at its slider (among its slipping members when
/// they are given).
fn check_compressive_path(
    d: &FrictionJointDesc,
    nodes: &[Node],
    members: &[Member],
) -> Result<(), StructureError> {
    if d.normal_load.is_none() {
        return Ok(());
    }
    let at_slider = |m: &Member| m.a == d.slider || m.b == d.slider;
    let ok = if d.slipping_members.is_empty() {
        members.iter().any(at_slider)
    } else {
        d.slipping_members.iter().any(|m| at_slider(&members[m.0]))
    };
    if ok {
        Ok(())
    } else {
        Err(StructureError::NoCompressivePath {
            joint: d.name.clone(),
            node: nodes[d.slider.0].name.clone(),
        })
    }
}

fn build_joints(
    descs: Vec<FrictionJointDesc>,
    nodes: &[Node],
    members: &[Member],
) -> V<(Vec<FrictionJoint>, Vec<Option<usize>>)> {
    let member_count = members.len();
    let repeated = repeats(descs.iter().map(|d| d.name.as_str()));
    let mut slider_of: Vec<Option<usize>> = vec![None; nodes.len()];
    let mut joints = Vec::with_capacity(descs.len());
    for (i, d) in descs.into_iter().enumerate() {
        let e = given(Item::FrictionJoint(i));
        if repeated[i] {
            return Err(e(StructureError::DuplicateName {
                kind: "friction joint",
                name: d.name,
            }));
        }
        check_node(nodes, &d.name, d.pin).map_err(&e)?;
        check_node(nodes, &d.name, d.slider).map_err(&e)?;
        if d.pin == d.slider {
            return Err(e(StructureError::SameEnds {
                item: d.name.clone(),
                node: nodes[d.pin.0].name.clone(),
            }));
        }
        let kinetic_force = check_friction(&d).map_err(&e)?;
        if let Some(m) = d.slipping_members.iter().find(|m| m.0 >= member_count) {
            return Err(e(StructureError::InvalidHandle {
                item: d.name.clone(),
                what: "member",
                index: m.0,
            }));
        }
        check_compressive_path(&d, nodes, members).map_err(&e)?;
        if slider_of[d.slider.0].is_some() {
            return Err(e(StructureError::JointTopology {
                joint: d.name,
                node: nodes[d.slider.0].name.clone(),
            }));
        }
        slider_of[d.slider.0] = Some(joints.len());
        joints.push(FrictionJoint {
            name: d.name,
            pin: d.pin,
            slider: d.slider,
            axis: Unit::new_normalize(d.axis),
            kind: d.kind,
            static_force: d
                .normal_load
                .map_or(d.static_force, |n| n.static_limit(0.0)),
            kinetic_force,
            normal_load: d.normal_load,
            tangential_stiffness: d.tangential_stiffness,
            initial_offset: d.initial_offset,
            slipping_members: d.slipping_members,
            law: d.law,
        });
    }
    Ok((joints, slider_of))
}

/// Chains slider -> pin must not loop back. Each node is the slider of at most one joint,
/// so the chains form a functional graph: one linear pass finds its cycles. The error
/// names the first node (in node order) on a cycle and the joint whose pin it is.
fn check_joint_loops(
    joints: &[FrictionJoint],
    slider_of: &[Option<usize>],
    nodes: &[Node],
) -> V<()> {
    // 0 unvisited, 1 on the current walk, 2 done.
    let mut state = vec![0u8; nodes.len()];
    let mut on_cycle = vec![false; nodes.len()];
    let mut walk = Vec::new();
    for start in 0..nodes.len() {
        let mut cur = start;
        while state[cur] == 0 {
            state[cur] = 1;
            walk.push(cur);
            match slider_of[cur] {
                Some(j) => cur = joints[j].pin.0,
                None => break,
            }
        }
        if state[cur] == 1 && slider_of[cur].is_some() {
            // `cur` was reached again on this walk: the walk's tail from `cur` is a cycle.
            if let Some(k) = walk.iter().position(|&n| n == cur) {
                for &n in &walk[k..] {
                    on_cycle[n] = true;
                }
            }
        }
        for n in walk.drain(..) {
            state[n] = 2;
        }
    }
    let Some(start) = on_cycle.iter().position(|&c| c) else {
        return Ok(());
    };
    // The joint closing the cycle on `start`: the one whose pin is `start`, walking the
    // cycle from it.
    let mut cur = start;
    loop {
        let j = slider_of[cur].unwrap_or(0);
        cur = joints[j].pin.0;
        if cur == start {
            return Err(given(Item::FrictionJoint(j))(
                StructureError::JointTopology {
                    joint: joints[j].name.clone(),
                    node: nodes[start].name.clone(),
                },
            ));
        }
    }
}

fn build_supports(
    descs: Vec<SupportDesc>,
    nodes: &[Node],
    slider_of: &[Option<usize>],
    joints: &[FrictionJoint],
) -> V<Vec<Support>> {
    let mut supports = Vec::with_capacity(descs.len());
    for (i, d) in descs.into_iter().enumerate() {
        let e = given(Item::Support(i));
        check_node(nodes, "support", d.node).map_err(&e)?;
        let name = &nodes[d.node.0].name;
        if let Some(&k) = d.springs.iter().find(|k| !(k.is_finite() && **k >= 0.0)) {
            return Err(e(nonphys(name, "spring", k, "[0, inf) N/m")));
        }
        if let Some(j) = slider_of[d.node.0] {
            return Err(e(StructureError::SupportOnSlider {
                node: name.clone(),
                joint: joints[j].name.clone(),
            }));
        }
        supports.push(Support {
            node: d.node,
            fixed: d.fixed,
            rotations: d.rotations,
            springs: d.springs,
        });
    }
    Ok(supports)
}

fn check_boundary(boundary: Boundary, supports: &[Support]) -> Result<(), StructureError> {
    match boundary {
        Boundary::Free if supports.iter().any(|s| s.fixed.any() || s.rotations.any()) => {
            Err(StructureError::Boundary {
                boundary: "free",
                reason: "a free-free structure has no fixed DOFs (use springs for a suspension)",
            })
        }
        Boundary::Supported if supports.is_empty() => Err(StructureError::Boundary {
            boundary: "supported",
            reason: "no supports given (declare the boundary free for a free-free structure)",
        }),
        _ => Ok(()),
    }
}

fn check_section(item: &str, s: &Section) -> Result<(), StructureError> {
    positive(item, "youngs_modulus", s.youngs_modulus, "(0, inf) Pa")?;
    positive(item, "area", s.area, "(0, inf) m^2")?;
    positive(item, "density", s.density, "(0, inf) kg/m^3")?;
    if !(s.cte.abs() <= MAX_CTE) {
        return Err(nonphys(item, "cte", s.cte, "|cte| <= 1e-2 1/K"));
    }
    Ok(())
}

/// The range of a product that must stay finite and non-zero.
const OVERFLOW: &str = "(0, inf): the product overflows or underflows";

/// Products of a section and a length: E A (an overflow would read as a mechanism),
/// E A / L, rho A L.
fn check_products(item: &str, s: &Section, length: f64) -> Result<(), StructureError> {
    let ea = s.axial_rigidity();
    positive(item, "axial rigidity E A", ea, OVERFLOW)?;
    positive(item, "axial stiffness E A / L", ea / length, OVERFLOW)?;
    positive(item, "mass rho A L", s.density * s.area * length, OVERFLOW)
}

fn check_thermal(item: &str, t: &ThermalProps) -> Result<(), StructureError> {
    let pos = [
        ("specific_heat", t.specific_heat, "(0, inf) J/(kg K)"),
        ("conductivity", t.conductivity, "(0, inf) W/(m K)"),
        (
            "transverse_conductivity",
            t.transverse_conductivity,
            "(0, inf) W/(m K)",
        ),
        ("diameter", t.diameter, "(0, inf) m"),
        ("surface_area", t.surface_area, "(0, inf) m^2"),
        ("projected_area", t.projected_area, "(0, inf) m^2"),
        ("mass", t.mass, "(0, inf) kg"),
    ];
    for (p, v, r) in pos {
        if let Some(v) = v {
            positive(item, p, v, r)?;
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

fn check_connected(s: &Structure) -> V<()> {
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
        return Err(given(Item::Node(ex))(StructureError::Disconnected {
            root: s.nodes[0].name.clone(),
            count,
            example: s.nodes[ex].name.clone(),
        }));
    }
    Ok(())
}
