//! The compile step: the elements go to the [`StructureBuilder`], which alone checks the
//! ranges of the structure's quantities and the structure as a whole; its errors are
//! placed back on the element and attribute each quantity came from.

use std::collections::HashMap;

use roxmltree::Node as XNode;

use super::elements::{self, BodyKind, TopLevel};
use super::source::{is_urdf, Source, R};
use super::tree::{LinkKind, Tree};
use super::{LoadError, LoadErrorKind};
use crate::fe::FeError;
use crate::structure::{
    BuildFailure, CableDesc, Closure, EndConnection, FrictionJointDesc, Item, MemberDesc, MemberId,
    NodeDesc, NodeId, Part, Pretension, Structure, StructureBuilder, StructureError, SupportDesc,
    ThermalProps,
};

/// Where each builder item came from, by builder index.
pub(super) struct SourceMap<'a, 'input> {
    structure: XNode<'a, 'input>,
    /// Link index of each node.
    nodes: Vec<usize>,
    /// Link index of each member.
    members: Vec<usize>,
    /// Link index of each cable.
    cables: Vec<usize>,
    /// Joint index and the attributes of Fs and Fk, per friction joint.
    joints: Vec<(usize, &'static str, &'static str)>,
    /// Each support and the attribute that fixes a DOF (`fix`, else `fix_rotation`).
    supports: Vec<(XNode<'a, 'input>, Option<&'static str>)>,
    sensors: Vec<XNode<'a, 'input>>,
}

/// Feeds a builder and records where each item came from.
struct Compiler<'s, 'a, 'input> {
    src: &'s Source<'a, 'input>,
    b: StructureBuilder,
    map: SourceMap<'a, 'input>,
    node_of_link: Vec<Option<NodeId>>,
    member_of_link: HashMap<&'a str, MemberId>,
}

/// Build the structure from the tree and the top-level elements.
pub(super) fn compile<'a, 'input>(
    src: &Source<'a, 'input>,
    tree: &mut Tree<'a, 'input>,
    top: &TopLevel<'a, 'input>,
) -> R<(Structure, SourceMap<'a, 'input>)> {
    let (t_ref, boundary) = elements::structure(src, top.structure)?;
    let closures = elements::closures(src, tree, &top.closures)?;
    let mut c = Compiler {
        src,
        b: StructureBuilder::new(tree.name.clone())
            .reference_temperature(t_ref)
            .boundary(boundary),
        map: SourceMap {
            structure: top.structure,
            nodes: Vec::new(),
            members: Vec::new(),
            cables: Vec::new(),
            joints: Vec::new(),
            supports: Vec::new(),
            sensors: Vec::new(),
        },
        node_of_link: vec![None; tree.links.len()],
        member_of_link: HashMap::new(),
    };
    c.nodes(tree)?;
    c.bodies(tree)?;
    for cl in closures {
        if let Some(node) = c.node_of_link[cl.node] {
            c.b.add_closure(Closure {
                name: cl.id.to_string(),
                member: tree.links[cl.member].name.to_string(),
                node,
            });
        }
    }
    c.friction_joints(tree)?;
    c.supports(tree, &top.supports)?;
    c.sensors(tree)?;
    let Compiler { b, map, .. } = c;
    match b.build_traced() {
        Ok(s) => Ok((s, map)),
        Err(f) => Err(map.locate(src, tree, f)),
    }
}

impl<'a, 'input> Compiler<'_, 'a, 'input> {
    fn thermal(&self, t: Option<XNode<'_, '_>>) -> R<ThermalProps> {
        t.map(|t| elements::thermal(self.src, t))
            .transpose()
            .map(Option::unwrap_or_default)
    }

    fn nodes(&mut self, tree: &Tree<'a, 'input>) -> R<()> {
        for (li, l) in tree.links.iter().enumerate() {
            if l.kind != LinkKind::Node {
                continue;
            }
            let p = l.world.translation.vector;
            let mut desc = NodeDesc::new(l.name, [p.x, p.y, p.z]);
            let mut mass = l.inertial_mass;
            if let Some(f) = l.fitting {
                let f = elements::fitting(self.src, f)?;
                mass = f.mass.unwrap_or(mass);
                if let Some(g) = f.group {
                    desc = desc.group(g);
                }
            }
            desc = desc.mass(mass).thermal(self.thermal(l.thermal)?);
            self.node_of_link[li] = Some(self.b.add_node(desc));
            self.map.nodes.push(li);
        }
        Ok(())
    }

    /// Members and cables, in link order.
    fn bodies(&mut self, tree: &Tree<'a, 'input>) -> R<()> {
        for (li, l) in tree.links.iter().enumerate() {
            if l.kind == LinkKind::Node {
                continue;
            }
            let [na, nb] = self.ends(tree, li)?;
            let cable = l.kind == LinkKind::Cable;
            let body = elements::body(self.src, l.body.unwrap_or(l.x), l.name, cable)?;
            let th = self.thermal(l.thermal)?;
            match body.kind {
                BodyKind::Cable { pretension } => {
                    let mut d = CableDesc::new(l.name, na, nb, body.section)
                        .group(body.group)
                        .thermal(th);
                    if let Some(len) = body.length {
                        d = d.length(len);
                    }
                    d = match pretension {
                        Some(Pretension::Force(p)) => d.pretension(p),
                        Some(Pretension::RestLength(r)) => d.rest_length(r),
                        None => d,
                    };
                    self.b.add_cable(d);
                    self.map.cables.push(li);
                }
                BodyKind::Member { buckling, frame } => {
                    let mut d = MemberDesc::new(l.name, na, nb, body.section)
                        .group(body.group)
                        .thermal(th);
                    if let Some(f) = frame {
                        let ends = [self.connection(tree, li, na), self.connection(tree, li, nb)];
                        d = d.frame(f.ends(ends[0], ends[1]));
                    }
                    if let Some(len) = body.length {
                        d = d.length(len);
                    }
                    if let Some((i, k)) = buckling {
                        d = d.buckling(i, k);
                    }
                    self.member_of_link.insert(l.name, self.b.add_member(d));
                    self.map.members.push(li);
                }
            }
        }
        Ok(())
    }

    /// How member link `li` joins node `node`: `fixed` joints and closures are moment
    /// connections, `revolute` / `continuous` joints pins about the joint axis.
    fn connection(&self, tree: &Tree<'a, 'input>, li: usize, node: NodeId) -> EndConnection {
        let l = &tree.links[li];
        let joint = l
            .ends
            .iter()
            .zip(&l.end_joints)
            .find(|(&e, _)| self.node_of_link[e] == Some(node))
            .and_then(|(_, j)| *j);
        let Some(j) = joint.map(|j| &tree.joints[j]) else {
            return EndConnection::Moment;
        };
        match j.kind {
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                let local = j.axis.try_normalize(0.0).unwrap_or(j.axis);
                let axis = tree.links[j.child].world.rotation * local;
                EndConnection::Pinned {
                    axis: nalgebra::Unit::new_unchecked(axis),
                }
            }
            _ => EndConnection::Moment,
        }
    }

    /// A member's two end nodes, in node (file) order so that its direction does not
    /// depend on the tree.
    fn ends(&self, tree: &Tree<'a, 'input>, li: usize) -> R<[NodeId; 2]> {
        let l = &tree.links[li];
        let mut ends: Vec<usize> = l.ends.clone();
        ends.sort_by_key(|&i| self.node_of_link[i].map(|n| n.0));
        ends.dedup();
        if ends.len() != 2 || ends[0] == ends[1] {
            return Err(self.src.node_err(
                l.x,
                LoadErrorKind::Topology {
                    item: l.name.to_string(),
                    message: format!(
                        "a member spans exactly two node links, this one is joined to {} ({}); add a joint or a <creak:closure>",
                        ends.len(),
                        tree.link_names(&ends)
                    ),
                },
            ));
        }
        match (self.node_of_link[ends[0]], self.node_of_link[ends[1]]) {
            (Some(a), Some(b)) => Ok([a, b]),
            _ => Err(self.src.node_err(
                l.x,
                LoadErrorKind::Topology {
                    item: l.name.to_string(),
                    message: "member ends must be node links".into(),
                },
            )),
        }
    }

    fn friction_joints(&mut self, tree: &Tree<'a, 'input>) -> R<()> {
        for &ji in &tree.friction_joints {
            let j = &tree.joints[ji];
            let fx = j.friction.unwrap_or(j.x);
            let f = if j.kind == urdf_rs::JointType::Prismatic {
                elements::friction(self.src, fx, j.name)?
            } else {
                elements::seat(self.src, fx, j.name)?
            };
            // A zero axis is passed on as is, for the builder to reject.
            let local = j.axis.try_normalize(0.0).unwrap_or(j.axis);
            let axis = tree.links[j.child].world.rotation * local;
            let (Some(pin), Some(slider)) =
                (self.node_of_link[j.parent], self.node_of_link[j.child])
            else {
                return Err(self.src.node_err(
                    j.x,
                    LoadErrorKind::Topology {
                        item: j.name.to_string(),
                        message: "friction joint ends must be node links".into(),
                    },
                ));
            };
            let mut d = FrictionJointDesc::new(
                j.name,
                pin,
                slider,
                [axis.x, axis.y, axis.z],
                f.static_force,
                f.kinetic_force,
            )
            .law(f.law);
            d = d.kind(f.kind);
            if let Some(n) = f.normal_load {
                d = d.normal_load(n);
            }
            if let Some(k) = f.tangential_stiffness {
                d = d.tangential_stiffness(k);
            }
            if let Some(o) = f.initial_offset {
                d = d.initial_offset(o);
            }
            if let Some(list) = f.slipping_members {
                let mut ms = Vec::new();
                for nm in list.split_whitespace() {
                    let id = self.member_of_link.get(nm).ok_or_else(|| {
                        self.src
                            .unknown_ref(fx, "slipping_members", "member link", nm)
                    })?;
                    ms.push(*id);
                }
                d = d.slipping_members(ms);
            }
            self.b.add_friction_joint(d);
            self.map.joints.push((ji, f.static_attr, f.kinetic_attr));
        }
        Ok(())
    }

    fn supports(&mut self, tree: &Tree<'a, 'input>, supports: &[XNode<'a, 'input>]) -> R<()> {
        for &sp in supports {
            let s = elements::support(self.src, tree, sp)?;
            let Some(node) = self.node_of_link[s.link] else {
                continue; // a node link always has a node
            };
            self.b.add_support(
                SupportDesc::fixed(node, s.fixed)
                    .with_springs(s.springs)
                    .fix_rotations(s.rotations),
            );
            let fixing = if s.fixed.any() {
                Some("fix")
            } else if s.rotations.any() {
                Some("fix_rotation")
            } else {
                None
            };
            self.map.supports.push((sp, fixing));
        }
        Ok(())
    }

    /// Sensors, in file order.
    fn sensors(&mut self, tree: &Tree<'a, 'input>) -> R<()> {
        for l in &tree.links {
            for &c in &l.sensors {
                self.b.add_sensor(elements::sensor(self.src, c, l.name)?);
                self.map.sensors.push(c);
            }
        }
        Ok(())
    }
}

/// `e` as the loader's non-physical value of `attribute` when it is one.
fn as_attribute(e: StructureError, attribute: &str) -> LoadErrorKind {
    match e {
        StructureError::NonPhysical {
            item, value, range, ..
        } => LoadErrorKind::NonPhysical {
            item,
            attribute: attribute.to_string(),
            value,
            range,
        },
        e => LoadErrorKind::Structure(e),
    }
}

/// A non-physical value `e` at attribute `attr` of `n` when `n` has it; anything else at
/// the element `fallback`.
fn at_attr(
    src: &Source<'_, '_>,
    n: Option<XNode<'_, '_>>,
    attr: &str,
    fallback: XNode<'_, '_>,
    e: StructureError,
) -> LoadError {
    match n.filter(|n| n.has_attribute(attr)) {
        Some(n) if parameter(&e).is_some() => src.attr_err(n, attr, as_attribute(e, attr)),
        _ => src.node_err(fallback, LoadErrorKind::Structure(e)),
    }
}

/// Any structure error `e` at attribute `attr` of `n` when `n` has it, else at `fallback`.
fn at_attr_any(
    src: &Source<'_, '_>,
    n: XNode<'_, '_>,
    attr: &str,
    fallback: XNode<'_, '_>,
    e: StructureError,
) -> LoadError {
    if n.has_attribute(attr) {
        src.attr_err(n, attr, LoadErrorKind::Structure(e))
    } else {
        src.node_err(fallback, LoadErrorKind::Structure(e))
    }
}

/// The parameter a builder error is about, if it is a non-physical value.
fn parameter(e: &StructureError) -> Option<&'static str> {
    match e {
        StructureError::NonPhysical { parameter, .. } => Some(parameter),
        _ => None,
    }
}

impl SourceMap<'_, '_> {
    /// Place a builder error on its element and attribute.
    fn locate(&self, src: &Source<'_, '_>, tree: &Tree<'_, '_>, f: BuildFailure) -> LoadError {
        let BuildFailure { error, item, part } = f;
        let param = parameter(&error).unwrap_or("");
        match (item, part) {
            (Item::Structure, _) if param == "reference_temperature" => {
                at_attr(src, Some(self.structure), "t_ref", tree.robot, error)
            }
            (Item::Structure, _) => self.boundary_error(src, tree, error),
            (Item::Node(i), Part::Given) => self.node_error(src, tree, self.nodes[i], error),
            (Item::Node(i), _) => self.link_error(src, tree, self.nodes[i], part, error),
            (Item::Member(i), _) => self.link_error(src, tree, self.members[i], part, error),
            (Item::Cable(i), _) => self.link_error(src, tree, self.cables[i], part, error),
            (Item::FrictionJoint(i), _) => self.joint_error(src, tree, i, error),
            (Item::Support(i), _) => {
                let sp = self.supports[i].0;
                at_attr(src, Some(sp), "springs", sp, error)
            }
            (Item::Sensor(i), _) => self.sensor_error(src, i, error),
        }
    }

    /// A node's mass (the fitting's, else the URDF inertial one) or position (given by
    /// its parent joint's `<origin>`).
    fn node_error(
        &self,
        src: &Source<'_, '_>,
        tree: &Tree<'_, '_>,
        li: usize,
        e: StructureError,
    ) -> LoadError {
        let l = &tree.links[li];
        match parameter(&e) {
            Some("mass") => match (l.fitting.filter(|f| f.has_attribute("mass")), l.mass_el) {
                (Some(f), _) => at_attr(src, Some(f), "mass", l.x, e),
                (None, Some(m)) => src.attr_err(m, "value", as_attribute(e, "inertial mass")),
                (None, None) => src.node_err(l.x, as_attribute(e, "inertial mass")),
            },
            Some("position") => {
                let origin = l
                    .parent_joint
                    .and_then(|j| tree.joints[j].x.children().find(|c| is_urdf(c, "origin")));
                match origin {
                    Some(o) => src.attr_err(o, "xyz", LoadErrorKind::Structure(e)),
                    None => src.node_err(l.x, LoadErrorKind::Structure(e)),
                }
            }
            _ => src.node_err(l.x, LoadErrorKind::Structure(e)),
        }
    }

    /// An inconsistent boundary: on the first fixed support of a free structure, on
    /// `<creak:structure boundary>` of a supported one without supports.
    fn boundary_error(
        &self,
        src: &Source<'_, '_>,
        tree: &Tree<'_, '_>,
        e: StructureError,
    ) -> LoadError {
        let fixed = self.supports.iter().find_map(|s| s.1.map(|a| (s.0, a)));
        match (&e, fixed) {
            (
                StructureError::Boundary {
                    boundary: "free", ..
                },
                Some((s, attr)),
            ) => src.attr_err(s, attr, LoadErrorKind::Structure(e)),
            (StructureError::Boundary { .. }, _) => {
                src.attr_err(self.structure, "boundary", LoadErrorKind::Structure(e))
            }
            _ => src.node_err(tree.robot, LoadErrorKind::Structure(e)),
        }
    }

    /// A member's, a cable's or a node's thermal error (nodes' given values go to
    /// [`node_error`](Self::node_error)).
    fn link_error(
        &self,
        src: &Source<'_, '_>,
        tree: &Tree<'_, '_>,
        li: usize,
        part: Part,
        e: StructureError,
    ) -> LoadError {
        let l = &tree.links[li];
        match (part, parameter(&e), l.body) {
            (_, _, Some(body)) if matches!(e, StructureError::Segments { .. }) => {
                at_attr_any(src, body, "segments", l.x, e)
            }
            (Part::Thermal, Some(p), _) => at_attr(src, l.thermal, p, l.x, e),
            (Part::Given, Some(p), Some(body)) => {
                // The area and the second moment of a solid round section come from
                // `diameter`.
                let attr = match p {
                    "area" | "second_moment" if body.has_attribute("outer_diameter") => "wall",
                    "area" | "second_moment" if !body.has_attribute(p) => "diameter",
                    p => p,
                };
                at_attr(src, Some(body), attr, l.x, e)
            }
            _ => src.node_err(l.x, LoadErrorKind::Structure(e)),
        }
    }

    fn joint_error(
        &self,
        src: &Source<'_, '_>,
        tree: &Tree<'_, '_>,
        i: usize,
        e: StructureError,
    ) -> LoadError {
        let (ji, static_attr, kinetic_attr) = self.joints[i];
        let j = &tree.joints[ji];
        let f = j.friction;
        match e {
            StructureError::KineticExceedsStatic {
                joint,
                kinetic,
                static_force,
            } => src.attr_err(
                f.unwrap_or(j.x),
                kinetic_attr,
                LoadErrorKind::KineticExceedsStatic {
                    joint,
                    kinetic,
                    static_force,
                },
            ),
            e => match parameter(&e) {
                Some("static_force") => at_attr(src, f, static_attr, j.x, e),
                Some("kinetic_force") => at_attr(src, f, kinetic_attr, j.x, e),
                Some("axis") => src.node_err(j.x, as_attribute(e, "axis")),
                Some(p) => at_attr(src, f, p, j.x, e),
                None => src.node_err(j.x, LoadErrorKind::Structure(e)),
            },
        }
    }

    fn sensor_error(&self, src: &Source<'_, '_>, i: usize, e: StructureError) -> LoadError {
        let c = self.sensors[i];
        match e {
            StructureError::DuplicateName { name, .. } => {
                let first = self.sensors[..i]
                    .iter()
                    .find(|s| s.attribute("name") == Some(name.as_str()))
                    .map_or(c, |s| *s);
                src.duplicate(c, "name", "sensor", &name, first)
            }
            StructureError::InvalidSensor { field, .. } => {
                src.attr_err(c, field, LoadErrorKind::Structure(e))
            }
            e => src.node_err(c, LoadErrorKind::Structure(e)),
        }
    }

    /// Place an error of the stiffness check (after the build) on the node or joint it
    /// names, else on `<robot>`.
    pub(super) fn locate_stability(
        &self,
        src: &Source<'_, '_>,
        tree: &Tree<'_, '_>,
        e: FeError,
    ) -> LoadError {
        let se = match e {
            FeError::Structure(se) => se,
            other => StructureError::Mechanism {
                node: String::new(),
                direction: [0.0; 3],
                others: format!(" ({other})"),
            },
        };
        let at = match &se {
            StructureError::Mechanism { node, .. } => {
                tree.link_index.get(node.as_str()).map(|&i| tree.links[i].x)
            }
            StructureError::JointTopology { joint, .. } => {
                tree.joints.iter().find(|j| j.name == joint).map(|j| j.x)
            }
            _ => None,
        };
        src.node_err(at.unwrap_or(tree.robot), LoadErrorKind::Structure(se))
    }
}
