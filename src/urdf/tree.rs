//! The tree and kinematics pass: links and joints with their standard URDF data (joint
//! type, origin, axis; inertial mass), the rest of the standard part checked by urdf-rs,
//! forward kinematics from the root link, and the classification of links into nodes and
//! members and of joints into rigid connections and friction joints.

use std::collections::HashMap;

use nalgebra::{Isometry3, Vector3};
use roxmltree::Node as XNode;

use super::source::{is_creak, is_urdf, Source, R};
use super::{standard, urdf_check, LoadErrorKind};
use crate::structure::SENSOR_KINDS;

/// What a link is in the truss.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum LinkKind {
    /// A node (fitting, ground point, joint half).
    Node,
    /// An axial member (`<creak:member>`).
    Member,
    /// A cable (`<creak:cable>`).
    Cable,
}

/// A `<link>` and its extension elements.
pub(super) struct Link<'a, 'input> {
    /// The link name.
    pub name: &'a str,
    /// The `<link>` element.
    pub x: XNode<'a, 'input>,
    /// Node, member or cable.
    pub kind: LinkKind,
    /// `<creak:member>` or `<creak:cable>`.
    pub body: Option<XNode<'a, 'input>>,
    /// `<creak:fitting>`.
    pub fitting: Option<XNode<'a, 'input>>,
    /// `<creak:thermal>`.
    pub thermal: Option<XNode<'a, 'input>>,
    /// The sensor elements, in file order.
    pub sensors: Vec<XNode<'a, 'input>>,
    /// The URDF `<inertial><mass value>` (0 when absent).
    pub inertial_mass: f64,
    /// The `<mass>` element of `<inertial>`.
    pub mass_el: Option<XNode<'a, 'input>>,
    /// The link frame in the structure (root) frame.
    pub world: Isometry3<f64>,
    /// The joint whose child this link is.
    pub parent_joint: Option<usize>,
    /// For members: the node links joined to it (by joints, then closures).
    pub ends: Vec<usize>,
    /// For members: the joint of each entry of `ends` (`None` for a closure).
    pub end_joints: Vec<Option<usize>>,
}

/// A `<joint>`.
pub(super) struct Joint<'a, 'input> {
    /// The joint name.
    pub name: &'a str,
    /// The `<joint>` element.
    pub x: XNode<'a, 'input>,
    /// Parent link index.
    pub parent: usize,
    /// Child link index.
    pub child: usize,
    /// `<creak:friction>`.
    pub friction: Option<XNode<'a, 'input>>,
    /// The joint origin.
    pub origin: Isometry3<f64>,
    /// The joint axis in the joint frame.
    pub axis: Vector3<f64>,
    /// The joint type.
    pub kind: urdf_rs::JointType,
}

/// Links and joints of a file, placed and classified.
pub(super) struct Tree<'a, 'input> {
    /// The `<robot>` element.
    pub robot: XNode<'a, 'input>,
    /// The robot name.
    pub name: String,
    /// The URDF version of `<robot version>`.
    pub version: (u32, u32),
    /// Links in file order.
    pub links: Vec<Link<'a, 'input>>,
    /// Link index by name.
    pub link_index: HashMap<&'a str, usize>,
    /// Joints in file order.
    pub joints: Vec<Joint<'a, 'input>>,
    /// The friction joints (indices into `joints`), in file order.
    pub friction_joints: Vec<usize>,
}

const LINK_CHILDREN: &str = "in <link> (allowed: creak:member, creak:cable, creak:fitting, creak:thermal, creak:accelerometer, creak:strain_gauge, creak:thermocouple, creak:displacement_gauge)";

impl<'a, 'input> Tree<'a, 'input> {
    /// Read links and joints, check the rest of the standard part with urdf-rs (unless
    /// `check_urdf` is false), place and classify.
    pub fn read(
        src: &Source<'a, 'input>,
        robot: XNode<'a, 'input>,
        text: &str,
        check_urdf: bool,
    ) -> R<Self> {
        let mut tree = Tree {
            robot,
            name: robot.attribute("name").unwrap_or_default().to_string(),
            version: standard::version(robot),
            links: Vec::new(),
            link_index: HashMap::new(),
            joints: Vec::new(),
            friction_joints: Vec::new(),
        };
        tree.read_links(src)?;
        tree.read_joints(src)?;
        if check_urdf {
            urdf_check::check(src, robot, text)?;
        }
        tree.place(src)?;
        tree.connect(src)?;
        Ok(tree)
    }

    fn read_links(&mut self, src: &Source<'a, 'input>) -> R<()> {
        let count = self.robot.children().filter(|n| is_urdf(n, "link")).count();
        self.links.reserve(count);
        self.link_index.reserve(count);
        for n in self.robot.children().filter(|n| is_urdf(n, "link")) {
            let name = src.name(n, "name")?;
            if let Some(&i) = self.link_index.get(name) {
                return Err(src.duplicate(n, "name", "link", name, self.links[i].x));
            }
            let link = read_link(src, n, name)?;
            self.link_index.insert(name, self.links.len());
            self.links.push(link);
        }
        if self.links.is_empty() {
            return Err(src.node_err(
                self.robot,
                LoadErrorKind::Urdf("the robot has no links".into()),
            ));
        }
        Ok(())
    }

    fn read_joints(&mut self, src: &Source<'a, 'input>) -> R<()> {
        let count = self
            .robot
            .children()
            .filter(|n| is_urdf(n, "joint"))
            .count();
        let mut joint_index: HashMap<&str, usize> = HashMap::with_capacity(count);
        self.joints.reserve(count);
        for n in self.robot.children().filter(|n| is_urdf(n, "joint")) {
            let name = src.name(n, "name")?;
            if let Some(&i) = joint_index.get(name) {
                return Err(src.duplicate(n, "name", "joint", name, self.joints[i].x));
            }
            let joint = self.read_joint(src, n, name)?;
            joint_index.insert(name, self.joints.len());
            self.joints.push(joint);
        }
        Ok(())
    }

    fn read_joint(
        &self,
        src: &Source<'a, 'input>,
        n: XNode<'a, 'input>,
        name: &'a str,
    ) -> R<Joint<'a, 'input>> {
        let [parent, child, origin, axis] =
            standard::children(src, n, ["parent", "child", "origin", "axis"])?;
        let mut ends = [0usize; 2];
        for (k, (tag, e)) in [("parent", parent), ("child", child)]
            .into_iter()
            .enumerate()
        {
            let e = e.ok_or_else(|| {
                src.node_err(
                    n,
                    LoadErrorKind::Urdf(format!("joint `{name}` has no <{tag}>")),
                )
            })?;
            let l = src.req_str(e, "link")?;
            ends[k] = *self
                .link_index
                .get(l)
                .ok_or_else(|| src.unknown_ref(e, "link", "link", l))?;
        }
        let mut friction = None;
        for c in n.children().filter(is_creak) {
            if c.tag_name().name() != "friction" || friction.is_some() {
                return Err(src.node_err(
                    c,
                    LoadErrorKind::UnexpectedElement {
                        name: c.tag_name().name().to_string(),
                        context: "in <joint> (allowed: one creak:friction)".into(),
                    },
                ));
            }
            friction = Some(c);
        }
        Ok(Joint {
            name,
            x: n,
            parent: ends[0],
            child: ends[1],
            friction,
            origin: standard::origin(src, origin, self.version)?,
            axis: standard::axis(src, axis)?,
            kind: standard::joint_type(src, n)?,
        })
    }

    /// The tree from the root link and forward kinematics of the joint origins.
    fn place(&mut self, src: &Source<'a, 'input>) -> R<()> {
        for (ji, j) in self.joints.iter().enumerate() {
            let child = &mut self.links[j.child];
            if let Some(prev) = child.parent_joint {
                return Err(src.node_err(
                    j.x,
                    LoadErrorKind::Topology {
                        item: j.name.to_string(),
                        message: format!(
                            "link `{}` already has parent joint `{}`: URDF is a tree, close loops with <creak:closure>",
                            child.name, self.joints[prev].name
                        ),
                    },
                ));
            }
            child.parent_joint = Some(ji);
        }
        let root = self.root(src)?;
        // The child joints of each link, in file order: joints sorted by parent (CSR).
        let mut start = vec![0usize; self.links.len() + 1];
        for j in &self.joints {
            start[j.parent + 1] += 1;
        }
        for i in 0..self.links.len() {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut by_parent = vec![0usize; self.joints.len()];
        for (ji, j) in self.joints.iter().enumerate() {
            by_parent[fill[j.parent]] = ji;
            fill[j.parent] += 1;
        }
        let mut placed = vec![false; self.links.len()];
        placed[root] = true;
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            for &ji in &by_parent[start[l]..start[l + 1]] {
                let j = &self.joints[ji];
                let w = self.links[l].world * j.origin;
                self.links[j.child].world = w;
                placed[j.child] = true;
                stack.push(j.child);
            }
        }
        if let Some(i) = placed.iter().position(|p| !p) {
            return Err(src.node_err(
                self.links[i].x,
                LoadErrorKind::Topology {
                    item: self.links[i].name.to_string(),
                    message: "link is on a loop of joints and not reachable from the root".into(),
                },
            ));
        }
        Ok(())
    }

    /// The names of some links, for a message: the first eight, then `...`.
    pub fn link_names(&self, links: &[usize]) -> String {
        let mut names: Vec<&str> = links.iter().take(8).map(|&i| self.links[i].name).collect();
        if links.len() > names.len() {
            names.push("...");
        }
        names.join(", ")
    }

    /// The one root link (no parent joint).
    fn root(&self, src: &Source<'a, 'input>) -> R<usize> {
        let roots: Vec<usize> = (0..self.links.len())
            .filter(|&i| self.links[i].parent_joint.is_none())
            .collect();
        if roots.len() == 1 {
            return Ok(roots[0]);
        }
        let at = roots.get(1).map(|&i| self.links[i].x).unwrap_or(self.robot);
        Err(src.node_err(
            at,
            LoadErrorKind::Topology {
                item: roots
                    .get(1)
                    .map(|&i| self.links[i].name.to_string())
                    .unwrap_or_default(),
                message: format!(
                    "the joints must form one tree; found {} root links ({})",
                    roots.len(),
                    self.link_names(&roots)
                ),
            },
        ))
    }

    /// Member ends from the joints; friction joints.
    fn connect(&mut self, src: &Source<'a, 'input>) -> R<()> {
        for ji in 0..self.joints.len() {
            let j = &self.joints[ji];
            let (kp, kc) = (self.links[j.parent].kind, self.links[j.child].kind);
            let bad = |msg: String| {
                src.node_err(
                    j.x,
                    LoadErrorKind::Topology {
                        item: j.name.to_string(),
                        message: msg,
                    },
                )
            };
            use urdf_rs::JointType;
            if matches!(j.kind, JointType::Floating | JointType::Planar) {
                return Err(bad(
                    "floating and planar joints do not connect a truss".into()
                ));
            }
            let seat_joint = matches!(j.kind, JointType::Revolute | JointType::Continuous);
            if j.friction.is_some() || j.kind == JointType::Prismatic {
                if j.kind != JointType::Prismatic && !seat_joint {
                    return Err(bad(
                        "<creak:friction> requires a prismatic joint (a slider: its axis is the slip axis) or a revolute / continuous joint (a seat)"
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
                self.friction_joints.push(ji);
                continue;
            }
            let (parent, child) = (j.parent, j.child);
            match (kp == LinkKind::Node, kc == LinkKind::Node) {
                (true, true) => {
                    return Err(bad(format!(
                        "joins node links `{}` and `{}`: put a member between them, or make it a friction joint (prismatic: a slider; revolute / continuous: a seat)",
                        self.links[parent].name, self.links[child].name
                    )))
                }
                (false, false) => {
                    return Err(bad(format!(
                        "joins member links `{}` and `{}`: members meet at node (fitting) links",
                        self.links[parent].name, self.links[child].name
                    )))
                }
                (true, false) => {
                    self.links[child].ends.push(parent);
                    self.links[child].end_joints.push(Some(ji));
                }
                (false, true) => {
                    self.links[parent].ends.push(child);
                    self.links[parent].end_joints.push(Some(ji));
                }
            }
        }
        Ok(())
    }
}

/// One `<link>`: its kind and extension elements.
fn read_link<'a, 'input>(
    src: &Source<'a, 'input>,
    n: XNode<'a, 'input>,
    name: &'a str,
) -> R<Link<'a, 'input>> {
    let (inertial_mass, mass_el) = standard::inertial_mass(src, n)?;
    let mut link = Link {
        name,
        x: n,
        kind: LinkKind::Node,
        body: None,
        fitting: None,
        thermal: None,
        sensors: Vec::new(),
        inertial_mass,
        mass_el,
        world: Isometry3::identity(),
        parent_joint: None,
        ends: Vec::new(),
        end_joints: Vec::new(),
    };
    for c in n.children().filter(is_creak) {
        if SENSOR_KINDS.contains(&c.tag_name().name()) {
            link.sensors.push(c);
            continue;
        }
        let slot = match c.tag_name().name() {
            "member" => {
                link.kind = LinkKind::Member;
                &mut link.body
            }
            "cable" => {
                link.kind = LinkKind::Cable;
                &mut link.body
            }
            "fitting" => &mut link.fitting,
            "thermal" => &mut link.thermal,
            other => {
                return Err(src.node_err(
                    c,
                    LoadErrorKind::UnexpectedElement {
                        name: other.to_string(),
                        context: LINK_CHILDREN.into(),
                    },
                ))
            }
        };
        if slot.is_some() {
            return Err(src.node_err(
                c,
                LoadErrorKind::UnexpectedElement {
                    name: c.tag_name().name().to_string(),
                    context: format!("repeated in link `{name}` (one member/cable, fitting and thermal element per link)"),
                },
            ));
        }
        *slot = Some(c);
    }
    if link.kind != LinkKind::Node {
        if let Some(f) = link.fitting {
            return Err(src.node_err(
                f,
                LoadErrorKind::UnexpectedElement {
                    name: "fitting".into(),
                    context: format!("in member link `{name}` (fittings are node links)"),
                },
            ));
        }
    }
    Ok(link)
}
