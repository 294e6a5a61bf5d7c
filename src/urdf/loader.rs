//! The two-pass loader.

use std::collections::BTreeMap;
use std::path::Path;

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use roxmltree::{Document, Node as XNode};

use super::{LoadError, LoadErrorKind, NAMESPACE, NAMESPACE_PREFIX};
use crate::fe;
use crate::structure::{
    Boundary, CableDesc, Closure, FixedDofs, FrictionJointDesc, MemberDesc, MemberId, NodeDesc,
    Section, SensorKind, SensorSpec, Structure, StructureBuilder, StructureError, SupportDesc,
    ThermalProps, SENSOR_KINDS,
};

/// Load a structure file; checks the structure is not a mechanism.
pub fn load_file(path: impl AsRef<Path>) -> Result<Structure, LoadError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| LoadError {
        file: file.clone(),
        line: 0,
        column: 0,
        kind: LoadErrorKind::Io(e.to_string()),
    })?;
    load_str(&text, &file)
}

/// Load a structure from text; `file` names it in errors. Checks stability.
pub fn load_str(text: &str, file: &str) -> Result<Structure, LoadError> {
    let (s, ctx) = parse(text, file)?;
    if let Err(e) = fe::check_stability(&s) {
        let se = match e {
            fe::FeError::Structure(se) => se,
            other => StructureError::Mechanism {
                node: String::new(),
                direction: [0.0; 3],
                others: format!(" ({other})"),
            },
        };
        return Err(ctx.structure_error(se));
    }
    Ok(s)
}

/// Load a structure from text without the stiffness (mechanism) check.
pub fn load_str_unchecked(text: &str, file: &str) -> Result<Structure, LoadError> {
    parse(text, file).map(|(s, _)| s)
}

/// Positions of named items, to place structure-level errors.
struct Located {
    file: String,
    names: BTreeMap<String, (u32, u32)>,
    sensors: BTreeMap<String, (u32, u32)>,
    robot: (u32, u32),
}

impl Located {
    fn structure_error(&self, e: StructureError) -> LoadError {
        let sensor = match &e {
            StructureError::UnknownSensorLink { sensor, .. }
            | StructureError::SensorPlacement { sensor, .. }
            | StructureError::InvalidSensor { sensor, .. } => self.sensors.get(sensor).copied(),
            StructureError::DuplicateName {
                kind: "sensor",
                name,
            } => self.sensors.get(name).copied(),
            _ => None,
        };
        if let Some((line, column)) = sensor {
            return LoadError {
                file: self.file.clone(),
                line,
                column,
                kind: LoadErrorKind::Structure(e),
            };
        }
        let name = match &e {
            StructureError::NonPhysical { item, .. }
            | StructureError::InvalidHandle { item, .. }
            | StructureError::SameEnds { item, .. }
            | StructureError::LengthMismatch { item, .. } => Some(item.clone()),
            StructureError::KineticExceedsStatic { joint, .. }
            | StructureError::JointTopology { joint, .. } => Some(joint.clone()),
            StructureError::DuplicateName { name, .. } => Some(name.clone()),
            StructureError::Disconnected { example, .. } => Some(example.clone()),
            StructureError::Mechanism { node, .. } => Some(node.clone()),
            StructureError::SupportOnSlider { node, .. } => Some(node.clone()),
            _ => None,
        };
        let (line, column) = name
            .and_then(|n| self.names.get(&n).copied())
            .unwrap_or(self.robot);
        LoadError {
            file: self.file.clone(),
            line,
            column,
            kind: LoadErrorKind::Structure(e),
        }
    }
}

struct Ctx<'a, 'input> {
    file: &'a str,
    doc: &'a Document<'input>,
}

type R<T> = Result<T, LoadError>;

impl<'a, 'input> Ctx<'a, 'input> {
    fn at(&self, pos: usize, kind: LoadErrorKind) -> LoadError {
        let p = self.doc.text_pos_at(pos);
        LoadError {
            file: self.file.to_string(),
            line: p.row,
            column: p.col,
            kind,
        }
    }
    fn node_err(&self, n: XNode<'_, '_>, kind: LoadErrorKind) -> LoadError {
        self.at(n.range().start, kind)
    }
    fn lc(&self, n: XNode<'_, '_>) -> (u32, u32) {
        let p = self.doc.text_pos_at(n.range().start);
        (p.row, p.col)
    }
    fn attr_pos(&self, n: XNode<'_, '_>, name: &str) -> usize {
        n.attributes()
            .find(|a| a.name() == name && a.namespace().is_none())
            .map(|a| a.range_value().start)
            .unwrap_or(n.range().start)
    }
    /// Reject attributes outside `allowed` on a creak element.
    fn check_attrs(&self, n: XNode<'_, '_>, allowed: &[&str]) -> R<()> {
        for a in n.attributes() {
            if a.namespace().is_some() || !allowed.contains(&a.name()) {
                return Err(self.at(
                    a.range().start,
                    LoadErrorKind::UnknownAttribute {
                        element: n.tag_name().name().to_string(),
                        attribute: a.name().to_string(),
                        allowed: allowed.join(", "),
                    },
                ));
            }
        }
        Ok(())
    }
    fn req_str<'n>(&self, n: XNode<'n, '_>, name: &str) -> R<&'n str> {
        n.attribute(name).ok_or_else(|| {
            self.node_err(
                n,
                LoadErrorKind::MissingAttribute {
                    element: qualified(n),
                    attribute: name.to_string(),
                },
            )
        })
    }
    fn opt_f64(&self, n: XNode<'_, '_>, name: &str) -> R<Option<f64>> {
        match n.attribute(name) {
            None => Ok(None),
            Some(t) => match t.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Ok(Some(v)),
                _ => Err(self.at(
                    self.attr_pos(n, name),
                    LoadErrorKind::InvalidValue {
                        attribute: name.to_string(),
                        value: t.to_string(),
                        expected: "a finite number",
                    },
                )),
            },
        }
    }
    fn req_f64(&self, n: XNode<'_, '_>, name: &str) -> R<f64> {
        self.opt_f64(n, name)?.ok_or_else(|| {
            self.node_err(
                n,
                LoadErrorKind::MissingAttribute {
                    element: qualified(n),
                    attribute: name.to_string(),
                },
            )
        })
    }
    fn check_range(
        &self,
        n: XNode<'_, '_>,
        item: &str,
        name: &str,
        v: f64,
        ok: bool,
        range: &'static str,
    ) -> R<f64> {
        if ok {
            Ok(v)
        } else {
            Err(self.at(
                self.attr_pos(n, name),
                LoadErrorKind::NonPhysical {
                    item: item.to_string(),
                    attribute: name.to_string(),
                    value: v,
                    range,
                },
            ))
        }
    }
    fn positive(&self, n: XNode<'_, '_>, item: &str, name: &str, range: &'static str) -> R<f64> {
        let v = self.req_f64(n, name)?;
        self.check_range(n, item, name, v, v > 0.0, range)
    }
    fn opt_positive(
        &self,
        n: XNode<'_, '_>,
        item: &str,
        name: &str,
        range: &'static str,
    ) -> R<Option<f64>> {
        match self.opt_f64(n, name)? {
            None => Ok(None),
            Some(v) => self.check_range(n, item, name, v, v > 0.0, range).map(Some),
        }
    }
    fn opt_vec3(&self, n: XNode<'_, '_>, name: &str) -> R<Option<Vector3<f64>>> {
        let Some(t) = n.attribute(name) else {
            return Ok(None);
        };
        let v: Vec<f64> = t
            .split_whitespace()
            .map(|x| x.parse::<f64>())
            .collect::<Result<_, _>>()
            .unwrap_or_default();
        if v.len() != 3 || !v.iter().all(|x| x.is_finite()) {
            return Err(self.at(
                self.attr_pos(n, name),
                LoadErrorKind::InvalidValue {
                    attribute: name.to_string(),
                    value: t.to_string(),
                    expected: "three finite numbers",
                },
            ));
        }
        Ok(Some(Vector3::new(v[0], v[1], v[2])))
    }
    fn unknown_ref(
        &self,
        n: XNode<'_, '_>,
        attribute: &str,
        what: &'static str,
        name: &str,
    ) -> LoadError {
        self.at(
            self.attr_pos(n, attribute),
            LoadErrorKind::UnknownReference {
                attribute: attribute.to_string(),
                what,
                name: name.to_string(),
            },
        )
    }
}

fn qualified(n: XNode<'_, '_>) -> String {
    if n.tag_name().namespace() == Some(NAMESPACE) {
        format!("creak:{}", n.tag_name().name())
    } else {
        n.tag_name().name().to_string()
    }
}

fn is_creak(n: &XNode<'_, '_>) -> bool {
    n.is_element() && n.tag_name().namespace() == Some(NAMESPACE)
}

fn is_urdf(n: &XNode<'_, '_>, name: &str) -> bool {
    n.is_element() && n.tag_name().namespace().is_none() && n.tag_name().name() == name
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum LinkKind {
    Node,
    Member,
    Cable,
}

struct LinkInfo<'a, 'input> {
    name: String,
    x: XNode<'a, 'input>,
    kind: LinkKind,
    body: Option<XNode<'a, 'input>>,
    fitting: Option<XNode<'a, 'input>>,
    thermal: Option<XNode<'a, 'input>>,
    sensors: Vec<XNode<'a, 'input>>,
    world: Isometry3<f64>,
    parent_joint: Option<usize>,
    ends: Vec<(usize, usize)>, // (node link index, byte position of the connection)
}

struct JointInfo<'a, 'input> {
    name: String,
    x: XNode<'a, 'input>,
    parent: usize,
    child: usize,
    friction: Option<XNode<'a, 'input>>,
}

const MEMBER_ATTRS: &[&str] = &[
    "group",
    "youngs_modulus",
    "area",
    "diameter",
    "cte",
    "density",
    "length",
    "second_moment",
    "end_fixity",
];
const CABLE_ATTRS: &[&str] = &[
    "group",
    "youngs_modulus",
    "area",
    "diameter",
    "cte",
    "density",
    "length",
    "pretension",
    "rest_length",
];
const FITTING_ATTRS: &[&str] = &["mass", "group"];
const THERMAL_ATTRS: &[&str] = &[
    "specific_heat",
    "conductivity",
    "absorptivity",
    "emissivity",
    "diameter",
    "surface_area",
    "projected_area",
    "mass",
];
const FRICTION_ATTRS: &[&str] = &[
    "static_force",
    "kinetic_force",
    "kinetic_ratio",
    "mu_static",
    "mu_kinetic",
    "normal_load",
    "interfaces",
    "tangential_stiffness",
    "initial_offset",
    "slipping_members",
];
const STRUCTURE_ATTRS: &[&str] = &["t_ref", "boundary"];
const CLOSURE_ATTRS: &[&str] = &["id", "a", "b", "at_a", "at_b"];
const SUPPORT_ATTRS: &[&str] = &["ref", "fix", "springs"];

fn parse(text: &str, file: &str) -> R<(Structure, Located)> {
    let doc = Document::parse(text).map_err(|e| {
        let p = e.pos();
        LoadError {
            file: file.to_string(),
            line: p.row,
            column: p.col,
            kind: LoadErrorKind::Xml(e.to_string()),
        }
    })?;
    let cx = Ctx { file, doc: &doc };
    let robot = doc.root_element();
    if !is_urdf(&robot, "robot") {
        return Err(cx.node_err(
            robot,
            LoadErrorKind::Urdf(format!(
                "root element is <{}>, expected <robot>",
                robot.tag_name().name()
            )),
        ));
    }
    // Any element of another version of the extension namespace.
    for n in doc.descendants().filter(|n| n.is_element()) {
        if let Some(ns) = n.tag_name().namespace() {
            if ns.starts_with(NAMESPACE_PREFIX) && ns != NAMESPACE {
                return Err(cx.node_err(
                    n,
                    LoadErrorKind::UnsupportedNamespace {
                        uri: ns.to_string(),
                    },
                ));
            }
        }
    }
    let mut located = Located {
        file: file.to_string(),
        names: BTreeMap::new(),
        sensors: BTreeMap::new(),
        robot: cx.lc(robot),
    };
    // Pass 1a (roxmltree): names, duplicates, references.
    let mut links: Vec<LinkInfo<'_, '_>> = Vec::new();
    let mut link_index: BTreeMap<String, usize> = BTreeMap::new();
    for n in robot.children().filter(|n| is_urdf(n, "link")) {
        let name = cx.req_str(n, "name")?.to_string();
        if let Some(&i) = link_index.get(&name) {
            return Err(cx.at(
                cx.attr_pos(n, "name"),
                LoadErrorKind::Duplicate {
                    what: "link",
                    name,
                    first_line: cx.lc(links[i].x).0,
                },
            ));
        }
        let mut body = None;
        let mut kind = LinkKind::Node;
        let mut fitting = None;
        let mut thermal = None;
        let mut sensors = Vec::new();
        for c in n.children().filter(is_creak) {
            if SENSOR_KINDS.contains(&c.tag_name().name()) {
                sensors.push(c);
                continue;
            }
            let slot = match c.tag_name().name() {
                "member" => {
                    kind = LinkKind::Member;
                    &mut body
                }
                "cable" => {
                    kind = LinkKind::Cable;
                    &mut body
                }
                "fitting" => &mut fitting,
                "thermal" => &mut thermal,
                other => {
                    return Err(cx.node_err(
                        c,
                        LoadErrorKind::UnexpectedElement {
                            name: other.to_string(),
                            context: "in <link> (allowed: creak:member, creak:cable, creak:fitting, creak:thermal, creak:accelerometer, creak:strain_gauge, creak:thermocouple, creak:displacement_gauge)".into(),
                        },
                    ))
                }
            };
            if slot.is_some() {
                return Err(cx.node_err(
                    c,
                    LoadErrorKind::UnexpectedElement {
                        name: c.tag_name().name().to_string(),
                        context: format!("repeated in link `{name}` (one member/cable, fitting and thermal element per link)"),
                    },
                ));
            }
            *slot = Some(c);
        }
        if kind != LinkKind::Node && fitting.is_some() {
            return Err(cx.node_err(
                fitting.unwrap_or(n),
                LoadErrorKind::UnexpectedElement {
                    name: "fitting".into(),
                    context: format!("in member link `{name}` (fittings are node links)"),
                },
            ));
        }
        located.names.insert(name.clone(), cx.lc(n));
        link_index.insert(name.clone(), links.len());
        links.push(LinkInfo {
            name,
            x: n,
            kind,
            body,
            fitting,
            thermal,
            sensors,
            world: Isometry3::identity(),
            parent_joint: None,
            ends: Vec::new(),
        });
    }
    if links.is_empty() {
        return Err(cx.node_err(robot, LoadErrorKind::Urdf("the robot has no links".into())));
    }
    let mut joints: Vec<JointInfo<'_, '_>> = Vec::new();
    let mut joint_index: BTreeMap<String, usize> = BTreeMap::new();
    for n in robot.children().filter(|n| is_urdf(n, "joint")) {
        let name = cx.req_str(n, "name")?.to_string();
        if let Some(&i) = joint_index.get(&name) {
            return Err(cx.at(
                cx.attr_pos(n, "name"),
                LoadErrorKind::Duplicate {
                    what: "joint",
                    name,
                    first_line: cx.lc(joints[i].x).0,
                },
            ));
        }
        let mut ends = [0usize; 2];
        for (k, tag) in ["parent", "child"].iter().enumerate() {
            let e = n.children().find(|c| is_urdf(c, tag)).ok_or_else(|| {
                cx.node_err(
                    n,
                    LoadErrorKind::Urdf(format!("joint `{name}` has no <{tag}>")),
                )
            })?;
            let l = cx.req_str(e, "link")?;
            ends[k] = *link_index
                .get(l)
                .ok_or_else(|| cx.unknown_ref(e, "link", "link", l))?;
        }
        let mut friction = None;
        for c in n.children().filter(is_creak) {
            if c.tag_name().name() != "friction" || friction.is_some() {
                return Err(cx.node_err(
                    c,
                    LoadErrorKind::UnexpectedElement {
                        name: c.tag_name().name().to_string(),
                        context: "in <joint> (allowed: one creak:friction)".into(),
                    },
                ));
            }
            friction = Some(c);
        }
        if located.names.contains_key(&name) {
            // Joint names share the error-location table with links; links win.
        } else {
            located.names.insert(name.clone(), cx.lc(n));
        }
        joint_index.insert(name.clone(), joints.len());
        joints.push(JointInfo {
            name,
            x: n,
            parent: ends[0],
            child: ends[1],
            friction,
        });
    }
    // Pass 1b (urdf-rs): the standard part; joint origins and axes.
    let robot_rs = urdf_rs::read_from_string(text)
        .map_err(|e| cx.node_err(robot, LoadErrorKind::Urdf(e.to_string())))?;
    let rs_joints: BTreeMap<&str, &urdf_rs::Joint> = robot_rs
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j))
        .collect();
    let rs_links: BTreeMap<&str, &urdf_rs::Link> = robot_rs
        .links
        .iter()
        .map(|l| (l.name.as_str(), l))
        .collect();
    // Tree and forward kinematics.
    for (ji, j) in joints.iter().enumerate() {
        if let Some(prev) = links[j.child].parent_joint {
            return Err(cx.node_err(
                j.x,
                LoadErrorKind::Topology {
                    item: j.name.clone(),
                    message: format!(
                        "link `{}` already has parent joint `{}`: URDF is a tree, close loops with <creak:closure>",
                        links[j.child].name, joints[prev].name
                    ),
                },
            ));
        }
        links[j.child].parent_joint = Some(ji);
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|&i| links[i].parent_joint.is_none())
        .collect();
    if roots.len() != 1 {
        let at = roots.get(1).map(|&i| links[i].x).unwrap_or(robot);
        return Err(cx.node_err(
            at,
            LoadErrorKind::Topology {
                item: roots
                    .get(1)
                    .map(|&i| links[i].name.clone())
                    .unwrap_or_default(),
                message: format!(
                    "the joints must form one tree; found {} root links ({})",
                    roots.len(),
                    roots
                        .iter()
                        .map(|&i| links[i].name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            },
        ));
    }
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); links.len()];
    for (ji, j) in joints.iter().enumerate() {
        children[j.parent].push(ji);
    }
    let mut placed = vec![false; links.len()];
    placed[roots[0]] = true;
    let mut stack = vec![roots[0]];
    while let Some(l) = stack.pop() {
        for &ji in &children[l] {
            let j = &joints[ji];
            let rs = rs_joints.get(j.name.as_str()).ok_or_else(|| {
                cx.node_err(
                    j.x,
                    LoadErrorKind::Urdf(format!("urdf-rs did not read joint `{}`", j.name)),
                )
            })?;
            let o = &rs.origin;
            let t = Translation3::new(o.xyz[0], o.xyz[1], o.xyz[2]);
            let r = UnitQuaternion::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]);
            let w = links[l].world * Isometry3::from_parts(t, r);
            links[j.child].world = w;
            placed[j.child] = true;
            stack.push(j.child);
        }
    }
    if let Some(i) = placed.iter().position(|p| !p) {
        return Err(cx.node_err(
            links[i].x,
            LoadErrorKind::Topology {
                item: links[i].name.clone(),
                message: "link is on a loop of joints and not reachable from the root".into(),
            },
        ));
    }
    // Member ends from joints; friction joints.
    let mut friction_joints: Vec<usize> = Vec::new();
    for (ji, j) in joints.iter().enumerate() {
        let rs = *rs_joints.get(j.name.as_str()).ok_or_else(|| {
            cx.node_err(
                j.x,
                LoadErrorKind::Urdf(format!("urdf-rs did not read joint `{}`", j.name)),
            )
        })?;
        let (kp, kc) = (links[j.parent].kind, links[j.child].kind);
        let jt = &rs.joint_type;
        let bad = |msg: String| {
            cx.node_err(
                j.x,
                LoadErrorKind::Topology {
                    item: j.name.clone(),
                    message: msg,
                },
            )
        };
        if matches!(
            jt,
            urdf_rs::JointType::Floating | urdf_rs::JointType::Planar
        ) {
            return Err(bad(
                "floating and planar joints do not connect a truss".into()
            ));
        }
        if j.friction.is_some() || *jt == urdf_rs::JointType::Prismatic {
            if *jt != urdf_rs::JointType::Prismatic {
                return Err(bad(
                    "<creak:friction> requires a prismatic joint (its axis is the slip axis)"
                        .into(),
                ));
            }
            if j.friction.is_none() {
                return Err(bad("a prismatic joint must carry <creak:friction> (the only sliding DOF of a truss)".into()));
            }
            if kp != LinkKind::Node || kc != LinkKind::Node {
                return Err(bad(
                    "a friction joint must join two node (fitting) links".into()
                ));
            }
            friction_joints.push(ji);
            continue;
        }
        match (kp == LinkKind::Node, kc == LinkKind::Node) {
            (true, true) => {
                return Err(bad(format!(
                    "joins node links `{}` and `{}`: put a member between them, or make it a prismatic friction joint",
                    links[j.parent].name, links[j.child].name
                )))
            }
            (false, false) => {
                return Err(bad(format!(
                    "joins member links `{}` and `{}`: members meet at node (fitting) links",
                    links[j.parent].name, links[j.child].name
                )))
            }
            (true, false) => links[j.child].ends.push((j.parent, j.x.range().start)),
            (false, true) => links[j.parent].ends.push((j.child, j.x.range().start)),
        }
    }
    // Top-level extension elements.
    let mut structure_el = None;
    let mut closures = Vec::new();
    let mut supports = Vec::new();
    for c in robot.children().filter(is_creak) {
        match c.tag_name().name() {
            "structure" if structure_el.is_none() => structure_el = Some(c),
            "closure" => closures.push(c),
            "support" => supports.push(c),
            other => return Err(cx.node_err(
                c,
                LoadErrorKind::UnexpectedElement {
                    name: other.to_string(),
                    context:
                        "in <robot> (allowed: one creak:structure, creak:closure, creak:support)"
                            .into(),
                },
            )),
        }
    }
    let Some(st) = structure_el else {
        return Err(cx.node_err(
            robot,
            LoadErrorKind::MissingAttribute {
                element: "creak:structure".into(),
                attribute: "t_ref".into(),
            },
        ));
    };
    cx.check_attrs(st, STRUCTURE_ATTRS)?;
    let t_ref = cx.positive(st, &robot_rs.name, "t_ref", "(0, inf) K")?;
    let boundary = match st.attribute("boundary").unwrap_or("supported") {
        "supported" => Boundary::Supported,
        "free" => Boundary::Free,
        other => {
            return Err(cx.at(
                cx.attr_pos(st, "boundary"),
                LoadErrorKind::InvalidValue {
                    attribute: "boundary".into(),
                    value: other.to_string(),
                    expected: "`supported` or `free`",
                },
            ))
        }
    };
    let extent = links
        .iter()
        .map(|l| l.world.translation.vector.norm())
        .fold(0.0, f64::max);
    let tol = 1e-6 * (1.0 + extent);
    let mut closure_ids: BTreeMap<String, u32> = BTreeMap::new();
    let mut closure_records = Vec::new();
    for c in &closures {
        cx.check_attrs(*c, CLOSURE_ATTRS)?;
        let id = cx.req_str(*c, "id")?.to_string();
        if let Some(&first_line) = closure_ids.get(&id) {
            return Err(cx.at(
                cx.attr_pos(*c, "id"),
                LoadErrorKind::Duplicate {
                    what: "closure",
                    name: id,
                    first_line,
                },
            ));
        }
        closure_ids.insert(id.clone(), cx.lc(*c).0);
        let a = cx.req_str(*c, "a")?;
        let b = cx.req_str(*c, "b")?;
        let ia = *link_index
            .get(a)
            .ok_or_else(|| cx.unknown_ref(*c, "a", "link", a))?;
        let ib = *link_index
            .get(b)
            .ok_or_else(|| cx.unknown_ref(*c, "b", "link", b))?;
        let (m, nd) = match (
            links[ia].kind == LinkKind::Node,
            links[ib].kind == LinkKind::Node,
        ) {
            (false, true) => (ia, ib),
            (true, false) => (ib, ia),
            _ => {
                return Err(cx.node_err(
                    *c,
                    LoadErrorKind::Topology {
                        item: id,
                        message: "a closure joins one member (or cable) link and one node link"
                            .into(),
                    },
                ))
            }
        };
        let pa = cx.opt_vec3(*c, "at_a")?.unwrap_or_else(Vector3::zeros);
        let pb = cx.opt_vec3(*c, "at_b")?.unwrap_or_else(Vector3::zeros);
        let wa = links[ia].world * Point3::from(pa);
        let wb = links[ib].world * Point3::from(pb);
        let d = (wa - wb).norm();
        if d > tol {
            return Err(cx.node_err(
                *c,
                LoadErrorKind::ClosureMismatch {
                    id,
                    a: a.to_string(),
                    b: b.to_string(),
                    distance: d,
                },
            ));
        }
        links[m].ends.push((nd, c.range().start));
        closure_records.push((id, m, nd));
    }
    // Nodes.
    let mut b = StructureBuilder::new(robot_rs.name.clone())
        .reference_temperature(t_ref)
        .boundary(boundary);
    let mut node_of_link: Vec<Option<crate::structure::NodeId>> = vec![None; links.len()];
    for (li, l) in links.iter().enumerate() {
        if l.kind != LinkKind::Node {
            continue;
        }
        let p = l.world.translation.vector;
        let mut desc = NodeDesc::new(l.name.clone(), [p.x, p.y, p.z]);
        let mut mass = rs_links
            .get(l.name.as_str())
            .map(|r| r.inertial.mass.value)
            .unwrap_or(0.0);
        if let Some(f) = l.fitting {
            cx.check_attrs(f, FITTING_ATTRS)?;
            if let Some(m) = cx.opt_f64(f, "mass")? {
                mass = cx.check_range(f, &l.name, "mass", m, m >= 0.0, "[0, inf) kg")?;
            }
            if let Some(g) = f.attribute("group") {
                desc = desc.group(g);
            }
        }
        if mass.is_nan() || mass < 0.0 {
            return Err(cx.node_err(
                l.x,
                LoadErrorKind::NonPhysical {
                    item: l.name.clone(),
                    attribute: "inertial mass".into(),
                    value: mass,
                    range: "[0, inf) kg",
                },
            ));
        }
        desc = desc.mass(mass);
        if let Some(t) = l.thermal {
            desc = desc.thermal(thermal(&cx, t, &l.name)?);
        }
        node_of_link[li] = Some(b.add_node(desc));
    }
    // Members and cables.
    let mut member_of_link: BTreeMap<String, MemberId> = BTreeMap::new();
    for l in links.iter() {
        if l.kind == LinkKind::Node {
            continue;
        }
        let body = l.body.unwrap_or(l.x);
        // Ends in node (file) order, so a member's direction does not depend on the tree.
        let mut ends: Vec<usize> = l.ends.iter().map(|e| e.0).collect();
        ends.sort_by_key(|&i| node_of_link[i].map(|n| n.0));
        ends.dedup();
        if ends.len() != 2 || ends[0] == ends[1] {
            return Err(cx.node_err(
                l.x,
                LoadErrorKind::Topology {
                    item: l.name.clone(),
                    message: format!(
                        "a member spans exactly two node links, this one is joined to {} ({}); add a joint or a <creak:closure>",
                        ends.len(),
                        ends.iter().map(|&i| links[i].name.as_str()).collect::<Vec<_>>().join(", ")
                    ),
                },
            ));
        }
        let (na, nb) = match (node_of_link[ends[0]], node_of_link[ends[1]]) {
            (Some(a), Some(b)) => (a, b),
            _ => unreachable_node(&cx, l)?,
        };
        let is_cable = l.kind == LinkKind::Cable;
        cx.check_attrs(body, if is_cable { CABLE_ATTRS } else { MEMBER_ATTRS })?;
        let e = cx.positive(body, &l.name, "youngs_modulus", "(0, inf) Pa")?;
        let diameter = cx.opt_positive(body, &l.name, "diameter", "(0, inf) m")?;
        let area = match (cx.opt_f64(body, "area")?, diameter) {
            (Some(_), Some(_)) => {
                return Err(cx.node_err(
                    body,
                    LoadErrorKind::Conflict {
                        element: body.tag_name().name().into(),
                        message: "give `area` or `diameter`, not both".into(),
                    },
                ))
            }
            (Some(a), None) => cx.check_range(body, &l.name, "area", a, a > 0.0, "(0, inf) m^2")?,
            (None, Some(d)) => std::f64::consts::PI * d * d / 4.0,
            (None, None) => {
                return Err(cx.node_err(
                    body,
                    LoadErrorKind::MissingAttribute {
                        element: qualified(body),
                        attribute: "area".into(),
                    },
                ))
            }
        };
        let cte = cx.req_f64(body, "cte")?;
        let density = cx.positive(body, &l.name, "density", "(0, inf) kg/m^3")?;
        let length = cx.opt_positive(body, &l.name, "length", "(0, inf) m")?;
        let group = cx.req_str(body, "group")?.to_string();
        let section = Section::new(e, area, cte, density);
        let th = match l.thermal {
            Some(t) => thermal(&cx, t, &l.name)?,
            None => ThermalProps::default(),
        };
        if is_cable {
            let mut d = CableDesc::new(l.name.clone(), na, nb, section)
                .group(group)
                .thermal(th);
            if let Some(len) = length {
                d = d.length(len);
            }
            match (
                cx.opt_f64(body, "pretension")?,
                cx.opt_f64(body, "rest_length")?,
            ) {
                (Some(_), Some(_)) => {
                    return Err(cx.node_err(
                        body,
                        LoadErrorKind::Conflict {
                            element: "cable".into(),
                            message: "give `pretension` or `rest_length`, not both".into(),
                        },
                    ))
                }
                (Some(p), None) => {
                    d = d.pretension(cx.check_range(
                        body,
                        &l.name,
                        "pretension",
                        p,
                        p >= 0.0,
                        "[0, inf) N",
                    )?)
                }
                (None, Some(r)) => {
                    d = d.rest_length(cx.check_range(
                        body,
                        &l.name,
                        "rest_length",
                        r,
                        r > 0.0,
                        "(0, inf) m",
                    )?)
                }
                (None, None) => {}
            }
            b.add_cable(d);
        } else {
            let mut d = MemberDesc::new(l.name.clone(), na, nb, section)
                .group(group)
                .thermal(th);
            if let Some(len) = length {
                d = d.length(len);
            }
            let i = match cx.opt_positive(body, &l.name, "second_moment", "(0, inf) m^4")? {
                Some(i) => Some(i),
                None => diameter.map(|dd| std::f64::consts::PI * dd.powi(4) / 64.0),
            };
            let kf = cx.opt_positive(body, &l.name, "end_fixity", "(0, inf)")?;
            if kf.is_some() && i.is_none() {
                return Err(cx.node_err(
                    body,
                    LoadErrorKind::MissingAttribute {
                        element: "creak:member".into(),
                        attribute: "second_moment".into(),
                    },
                ));
            }
            if let Some(i) = i {
                d = d.buckling(i, kf.unwrap_or(1.0));
            }
            let id = b.add_member(d);
            member_of_link.insert(l.name.clone(), id);
        }
    }
    for (id, m, nd) in closure_records {
        if let Some(node) = node_of_link[nd] {
            b.add_closure(Closure {
                name: id,
                member: links[m].name.clone(),
                node,
            });
        }
    }
    // Friction joints.
    for ji in friction_joints {
        let j = &joints[ji];
        let f = j.friction.unwrap_or(j.x);
        cx.check_attrs(f, FRICTION_ATTRS)?;
        let rs = *rs_joints.get(j.name.as_str()).ok_or_else(|| {
            cx.node_err(
                j.x,
                LoadErrorKind::Urdf(format!("urdf-rs did not read joint `{}`", j.name)),
            )
        })?;
        let axis_local = Vector3::new(rs.axis.xyz[0], rs.axis.xyz[1], rs.axis.xyz[2]);
        if axis_local.norm().is_nan() || axis_local.norm() <= 0.0 {
            return Err(cx.node_err(
                j.x,
                LoadErrorKind::NonPhysical {
                    item: j.name.clone(),
                    attribute: "axis".into(),
                    value: 0.0,
                    range: "a non-zero vector",
                },
            ));
        }
        let axis = links[j.child].world.rotation * axis_local.normalize();
        let name = &j.name;
        let interfaces = match f.attribute("interfaces") {
            None => 1.0,
            Some(t) => match t.trim().parse::<u32>() {
                Ok(n) if n >= 1 => n as f64,
                _ => {
                    return Err(cx.at(
                        cx.attr_pos(f, "interfaces"),
                        LoadErrorKind::InvalidValue {
                            attribute: "interfaces".into(),
                            value: t.to_string(),
                            expected: "a positive integer",
                        },
                    ))
                }
            },
        };
        let normal = cx.opt_positive(f, name, "normal_load", "(0, inf) N")?;
        let need_normal = |attr: &str| -> R<f64> {
            normal.ok_or_else(|| {
                cx.node_err(
                    f,
                    LoadErrorKind::Conflict {
                        element: "friction".into(),
                        message: format!("`{attr}` needs `normal_load`"),
                    },
                )
            })
        };
        let fs = match (
            cx.opt_positive(f, name, "static_force", "(0, inf) N")?,
            cx.opt_positive(f, name, "mu_static", "(0, inf)")?,
        ) {
            (Some(_), Some(_)) => {
                return Err(cx.node_err(
                    f,
                    LoadErrorKind::Conflict {
                        element: "friction".into(),
                        message: "give `static_force` or `mu_static`, not both".into(),
                    },
                ))
            }
            (Some(v), None) => v,
            (None, Some(mu)) => mu * need_normal("mu_static")? * interfaces,
            (None, None) => {
                return Err(cx.node_err(
                    f,
                    LoadErrorKind::MissingAttribute {
                        element: "creak:friction".into(),
                        attribute: "static_force".into(),
                    },
                ))
            }
        };
        let kin = [
            f.attribute("kinetic_force").map(|_| "kinetic_force"),
            f.attribute("kinetic_ratio").map(|_| "kinetic_ratio"),
            f.attribute("mu_kinetic").map(|_| "mu_kinetic"),
        ];
        let given: Vec<&str> = kin.iter().flatten().copied().collect();
        if given.len() > 1 {
            return Err(cx.node_err(
                f,
                LoadErrorKind::Conflict {
                    element: "friction".into(),
                    message: format!(
                        "give one of kinetic_force, kinetic_ratio, mu_kinetic (got {})",
                        given.join(", ")
                    ),
                },
            ));
        }
        let (fk, kattr) = match given.first().copied() {
            Some("kinetic_force") => (
                cx.positive(f, name, "kinetic_force", "(0, static] N")?,
                "kinetic_force",
            ),
            Some("kinetic_ratio") => {
                let r = cx.req_f64(f, "kinetic_ratio")?;
                let r =
                    cx.check_range(f, name, "kinetic_ratio", r, r > 0.0 && r <= 1.0, "(0, 1]")?;
                (r * fs, "kinetic_ratio")
            }
            Some(_) => {
                let mu = cx.positive(f, name, "mu_kinetic", "(0, mu_static]")?;
                (mu * need_normal("mu_kinetic")? * interfaces, "mu_kinetic")
            }
            None => {
                return Err(cx.node_err(
                    f,
                    LoadErrorKind::MissingAttribute {
                        element: "creak:friction".into(),
                        attribute: "kinetic_force".into(),
                    },
                ))
            }
        };
        if fk > fs * (1.0 + 1e-12) {
            return Err(cx.at(
                cx.attr_pos(f, kattr),
                LoadErrorKind::KineticExceedsStatic {
                    joint: name.clone(),
                    kinetic: fk,
                    static_force: fs,
                },
            ));
        }
        let (Some(pin), Some(slider)) = (node_of_link[j.parent], node_of_link[j.child]) else {
            return Err(cx.node_err(
                j.x,
                LoadErrorKind::Topology {
                    item: name.clone(),
                    message: "friction joint ends must be node links".into(),
                },
            ));
        };
        let mut d = FrictionJointDesc::new(
            name.clone(),
            pin,
            slider,
            [axis.x, axis.y, axis.z],
            fs,
            fk.min(fs),
        );
        if let Some(k) = cx.opt_positive(f, name, "tangential_stiffness", "(0, inf) N/m")? {
            d = d.tangential_stiffness(k);
        }
        if let Some(o) = cx.opt_f64(f, "initial_offset")? {
            d = d.initial_offset(o);
        }
        if let Some(list) = f.attribute("slipping_members") {
            let mut ms = Vec::new();
            for nm in list.split_whitespace() {
                let id = member_of_link
                    .get(nm)
                    .ok_or_else(|| cx.unknown_ref(f, "slipping_members", "member link", nm))?;
                ms.push(*id);
            }
            d = d.slipping_members(ms);
        }
        b.add_friction_joint(d);
    }
    // Supports.
    for sp in &supports {
        cx.check_attrs(*sp, SUPPORT_ATTRS)?;
        let r = cx.req_str(*sp, "ref")?;
        let li = *link_index
            .get(r)
            .ok_or_else(|| cx.unknown_ref(*sp, "ref", "link", r))?;
        let Some(node) = node_of_link[li] else {
            return Err(cx.node_err(
                *sp,
                LoadErrorKind::Topology {
                    item: r.to_string(),
                    message: "supports act on node (fitting) links, not members".into(),
                },
            ));
        };
        let fixed = match sp.attribute("fix") {
            None => FixedDofs::NONE,
            Some(t) => FixedDofs::parse(t).ok_or_else(|| {
                cx.at(
                    cx.attr_pos(*sp, "fix"),
                    LoadErrorKind::InvalidValue {
                        attribute: "fix".into(),
                        value: t.to_string(),
                        expected: "a list of the letters x, y, z",
                    },
                )
            })?,
        };
        let springs = cx.opt_vec3(*sp, "springs")?.unwrap_or_else(Vector3::zeros);
        for k in springs.iter() {
            cx.check_range(*sp, r, "springs", *k, *k >= 0.0, "[0, inf) N/m")?;
        }
        if !fixed.any() && springs.iter().all(|k| *k == 0.0) {
            return Err(cx.node_err(
                *sp,
                LoadErrorKind::Conflict {
                    element: "support".into(),
                    message: "give `fix` and/or non-zero `springs`".into(),
                },
            ));
        }
        b.add_support(
            SupportDesc::fixed(node, fixed).with_springs([springs.x, springs.y, springs.z]),
        );
    }
    // Sensors, in file order.
    let mut sensor_lines: BTreeMap<String, u32> = BTreeMap::new();
    for l in &links {
        for &c in &l.sensors {
            let spec = sensor(&cx, c, l)?;
            if let Some(&first_line) = sensor_lines.get(&spec.name) {
                return Err(cx.at(
                    cx.attr_pos(c, "name"),
                    LoadErrorKind::Duplicate {
                        what: "sensor",
                        name: spec.name,
                        first_line,
                    },
                ));
            }
            sensor_lines.insert(spec.name.clone(), cx.lc(c).0);
            located.sensors.insert(spec.name.clone(), cx.lc(c));
            b.add_sensor(spec);
        }
    }
    let s = b.build().map_err(|e| located.structure_error(e))?;
    Ok((s, located))
}

const POINT_SENSOR_ATTRS: &[&str] = &[
    "name",
    "direction",
    "at",
    "band",
    "filter_order",
    "noise_rms",
];
const SCALAR_SENSOR_ATTRS: &[&str] = &["name", "band", "filter_order", "noise_rms"];

/// A `creak:accelerometer`, `creak:strain_gauge`, `creak:thermocouple` or
/// `creak:displacement_gauge` inside link `l`.
fn sensor(cx: &Ctx<'_, '_>, c: XNode<'_, '_>, l: &LinkInfo<'_, '_>) -> R<SensorSpec> {
    let tag = c.tag_name().name();
    let point = matches!(tag, "accelerometer" | "displacement_gauge");
    cx.check_attrs(
        c,
        if point {
            POINT_SENSOR_ATTRS
        } else {
            SCALAR_SENSOR_ATTRS
        },
    )?;
    let name = cx.req_str(c, "name")?.to_string();
    let link = l.name.clone();
    let (at, direction) = if point {
        let direction = cx.opt_vec3(c, "direction")?.ok_or_else(|| {
            cx.node_err(
                c,
                LoadErrorKind::MissingAttribute {
                    element: qualified(c),
                    attribute: "direction".into(),
                },
            )
        })?;
        (
            cx.opt_f64(c, "at")?,
            Some([direction.x, direction.y, direction.z]),
        )
    } else {
        (None, None)
    };
    // `tag` is one of the four sensor elements (the caller dispatches on it).
    let Some(kind) = SensorKind::from_keyword(tag, link, at, direction) else {
        return Err(cx.node_err(
            c,
            LoadErrorKind::UnexpectedElement {
                name: tag.to_string(),
                context: "not a sensor element".into(),
            },
        ));
    };
    let band = match c.attribute("band") {
        None => None,
        Some(t) => {
            let v: Vec<f64> = t
                .split_whitespace()
                .map(str::parse::<f64>)
                .collect::<Result<_, _>>()
                .unwrap_or_default();
            if v.len() != 2 || !v.iter().all(|x| x.is_finite()) {
                return Err(cx.at(
                    cx.attr_pos(c, "band"),
                    LoadErrorKind::InvalidValue {
                        attribute: "band".into(),
                        value: t.to_string(),
                        expected: "two finite numbers `low high` (Hz; low 0 for a low-pass)",
                    },
                ));
            }
            Some([v[0], v[1]])
        }
    };
    let filter_order = match c.attribute("filter_order") {
        None => None,
        Some(t) => Some(t.trim().parse::<usize>().map_err(|_| {
            cx.at(
                cx.attr_pos(c, "filter_order"),
                LoadErrorKind::InvalidValue {
                    attribute: "filter_order".into(),
                    value: t.to_string(),
                    expected: "a positive integer",
                },
            )
        })?),
    };
    let spec = SensorSpec {
        name,
        kind,
        band,
        filter_order,
        noise_rms: cx.opt_f64(c, "noise_rms")?.unwrap_or(0.0),
    };
    let structure_err =
        |field: &str, e: StructureError| cx.at(cx.attr_pos(c, field), LoadErrorKind::Structure(e));
    if let Err(e @ StructureError::InvalidSensor { field, .. }) = spec.validate() {
        return Err(structure_err(field, e));
    }
    match l.kind {
        LinkKind::Node if tag == "strain_gauge" => {
            return Err(cx.node_err(
                c,
                LoadErrorKind::Structure(StructureError::SensorPlacement {
                    sensor: spec.name,
                    kind: "strain_gauge",
                    link: l.name.clone(),
                    needs: "a member or cable link",
                }),
            ))
        }
        LinkKind::Node if spec.kind.at().is_some() => {
            return Err(structure_err(
                "at",
                StructureError::InvalidSensor {
                    sensor: spec.name,
                    field: "at",
                    message: format!(
                        "places a sensor along a member or cable; `{}` is a node",
                        l.name
                    ),
                },
            ))
        }
        _ => {}
    }
    Ok(spec)
}

fn unreachable_node<T>(cx: &Ctx<'_, '_>, l: &LinkInfo<'_, '_>) -> R<T> {
    Err(cx.node_err(
        l.x,
        LoadErrorKind::Topology {
            item: l.name.clone(),
            message: "member ends must be node links".into(),
        },
    ))
}

fn thermal(cx: &Ctx<'_, '_>, t: XNode<'_, '_>, item: &str) -> R<ThermalProps> {
    cx.check_attrs(t, THERMAL_ATTRS)?;
    let mut p = ThermalProps {
        specific_heat: cx.opt_positive(t, item, "specific_heat", "(0, inf) J/(kg K)")?,
        conductivity: cx.opt_positive(t, item, "conductivity", "(0, inf) W/(m K)")?,
        diameter: cx.opt_positive(t, item, "diameter", "(0, inf) m")?,
        surface_area: cx.opt_positive(t, item, "surface_area", "(0, inf) m^2")?,
        projected_area: cx.opt_positive(t, item, "projected_area", "(0, inf) m^2")?,
        mass: cx.opt_positive(t, item, "mass", "(0, inf) kg")?,
        ..Default::default()
    };
    for attr in ["absorptivity", "emissivity"] {
        if let Some(v) = cx.opt_f64(t, attr)? {
            let v = cx.check_range(t, item, attr, v, (0.0..=1.0).contains(&v), "[0, 1]")?;
            if attr == "absorptivity" {
                p.absorptivity = Some(v);
            } else {
                p.emissivity = Some(v);
            }
        }
    }
    Ok(p)
}
