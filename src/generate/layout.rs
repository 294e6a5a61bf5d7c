//! [`TrussLayout`]: a loader-independent truss description that becomes a
//! [`Structure`](crate::structure::Structure) or a URDF file (spanning tree + closures).

use std::fmt::Write as _;

use crate::friction::NormalLoad;
use crate::structure::{
    BendingSection, Boundary, CableDesc, FixedDofs, FrameDesc, FrictionJointDesc, MemberDesc,
    MemberId, NodeDesc, Section, SlipKind, Structure, StructureBuilder, SupportDesc, ThermalProps,
};

use super::GenerateError;

/// Material and section data of a member family.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MemberProps {
    /// Young's modulus, Pa.
    pub youngs_modulus: f64,
    /// Area, m^2 (or give `diameter`).
    pub area: Option<f64>,
    /// Solid round diameter, m (area pi d^2/4, second moment pi d^4/64).
    pub diameter: Option<f64>,
    /// CTE, 1/K.
    pub cte: f64,
    /// Density, kg/m^3.
    pub density: f64,
    /// Second moment, m^4 (buckling).
    pub second_moment: Option<f64>,
    /// End-fixity factor K.
    pub end_fixity: Option<f64>,
    /// Thermal slots.
    pub thermal: ThermalProps,
    /// Frame (bending) member data; `None`: an axial member.
    pub frame: Option<LayoutFrame>,
}

/// A member family that bends: written as `frame="true"` with its segment count and
/// Poisson's ratio; the bending section is the solid round `diameter`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LayoutFrame {
    /// Elements per member (1..=10000).
    pub segments: usize,
    /// Poisson's ratio for the shear modulus.
    pub poisson_ratio: f64,
}

/// A seat: a friction joint that slips in rotation with load-dependent limits
/// `mu (N + preload) r`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeatSpec {
    /// [`SlipKind::Ball`] or [`SlipKind::Pin`] (about the joint axis).
    pub kind: SlipKind,
    /// Static coefficient.
    pub mu_static: f64,
    /// Kinetic coefficient.
    pub mu_kinetic: f64,
    /// Seat radius (ball or pin), m.
    pub radius: f64,
    /// Clamp or latch preload added to the member load, N.
    pub preload: f64,
}

impl MemberProps {
    /// Cross-section area, m^2.
    pub fn area(&self) -> f64 {
        self.area
            .or(self.diameter.map(|d| std::f64::consts::PI * d * d / 4.0))
            .unwrap_or(f64::NAN)
    }
    /// Second moment (explicit, or from the diameter).
    pub fn second_moment(&self) -> Option<f64> {
        self.second_moment.or(self
            .diameter
            .map(|d| std::f64::consts::PI * d.powi(4) / 64.0))
    }
    /// Radius for visuals.
    fn radius(&self) -> f64 {
        (self.area() / std::f64::consts::PI).sqrt()
    }
}

/// Member or cable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ElementKind {
    /// Axial strut.
    Member,
    /// Tension-only cable with installation pretension, N.
    Cable {
        /// Pretension, N.
        pretension: f64,
    },
}

/// A node of a layout.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutNode {
    /// Name.
    pub name: String,
    /// Position, m.
    pub position: [f64; 3],
    /// Fitting mass, kg.
    pub mass: f64,
    /// Group.
    pub group: Option<String>,
    /// Thermal slots.
    pub thermal: ThermalProps,
}

/// A member or cable of a layout.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutElement {
    /// Name.
    pub name: String,
    /// End node index.
    pub a: usize,
    /// End node index.
    pub b: usize,
    /// Group.
    pub group: String,
    /// Properties.
    pub props: MemberProps,
    /// Member or cable.
    pub kind: ElementKind,
}

/// Friction limits of a layout joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionLimits {
    /// Fs (N) and the ratio fk = Fk/Fs.
    Forces {
        /// Fs, N.
        fs: f64,
        /// fk = Fk/Fs.
        fk: f64,
    },
    /// Coefficients, normal load and number of interfaces.
    Coefficients {
        /// mu_s.
        mu_static: f64,
        /// mu_k.
        mu_kinetic: f64,
        /// N, N.
        normal_load: f64,
        /// Number of friction interfaces.
        interfaces: u32,
    },
}

impl FrictionLimits {
    /// (Fs, Fk) in N.
    pub fn forces(&self) -> (f64, f64) {
        match *self {
            FrictionLimits::Forces { fs, fk } => (fs, fk * fs),
            FrictionLimits::Coefficients {
                mu_static,
                mu_kinetic,
                normal_load,
                interfaces,
            } => (
                mu_static * normal_load * interfaces as f64,
                mu_kinetic * normal_load * interfaces as f64,
            ),
        }
    }
}

/// A friction joint of a layout (pin = parent, slider = child).
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutJoint {
    /// Name.
    pub name: String,
    /// Pin node.
    pub pin: usize,
    /// Slider node.
    pub slider: usize,
    /// Slip axis (world).
    pub axis: [f64; 3],
    /// Friction limits.
    pub limits: FrictionLimits,
    /// Tangential stiffness, N/m.
    pub tangential_stiffness: Option<f64>,
    /// Initial offset, m.
    pub initial_offset: f64,
    /// A seat (rotation slip, load-dependent limits) instead of an axial slider: `limits`
    /// are then unused.
    pub seat: Option<SeatSpec>,
}

/// A support of a layout.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutSupport {
    /// Node.
    pub node: usize,
    /// Fixed DOFs.
    pub fixed: FixedDofs,
    /// Springs, N/m.
    pub springs: [f64; 3],
    /// Fixed rotations (nodes where a frame member holds them).
    pub fix_rotation: FixedDofs,
}

/// A complete truss description.
#[derive(Clone, Debug, PartialEq)]
pub struct TrussLayout {
    /// Robot / structure name.
    pub name: String,
    /// T_ref, K.
    pub t_ref: f64,
    /// Boundary kind.
    pub boundary: Boundary,
    /// Nodes.
    pub nodes: Vec<LayoutNode>,
    /// Members and cables.
    pub elements: Vec<LayoutElement>,
    /// Friction joints.
    pub joints: Vec<LayoutJoint>,
    /// Supports.
    pub supports: Vec<LayoutSupport>,
    /// Header comment lines (assumptions).
    pub notes: Vec<String>,
    /// Comment lines placed next to a group's first member, by group.
    pub group_notes: Vec<(String, String)>,
    /// Comment lines placed next to a named item (node, element, joint).
    pub item_notes: Vec<(String, String)>,
}

impl TrussLayout {
    /// Build the [`Structure`] directly (no URDF round trip).
    pub fn to_structure(&self) -> Result<Structure, GenerateError> {
        let mut b = StructureBuilder::new(self.name.clone())
            .reference_temperature(self.t_ref)
            .boundary(self.boundary);
        let ids: Vec<_> = self
            .nodes
            .iter()
            .map(|n| {
                let mut d = NodeDesc::new(n.name.clone(), n.position)
                    .mass(n.mass)
                    .thermal(n.thermal.clone());
                if let Some(g) = &n.group {
                    d = d.group(g.clone());
                }
                b.add_node(d)
            })
            .collect();
        let mut member_ids: Vec<Option<MemberId>> = Vec::new();
        for e in &self.elements {
            let p = &e.props;
            let sec = Section::new(p.youngs_modulus, p.area(), p.cte, p.density);
            match e.kind {
                ElementKind::Member => {
                    let mut d = MemberDesc::new(e.name.clone(), ids[e.a], ids[e.b], sec)
                        .group(e.group.clone())
                        .thermal(p.thermal.clone());
                    if let Some(i) = p.second_moment() {
                        d = d.buckling(i, p.end_fixity.unwrap_or(1.0));
                    }
                    if let (Some(f), Some(diameter)) = (p.frame, p.diameter) {
                        d = d.frame(
                            FrameDesc::new(BendingSection::Solid { diameter })
                                .segments(f.segments)
                                .poisson_ratio(f.poisson_ratio),
                        );
                    }
                    member_ids.push(Some(b.add_member(d)));
                }
                ElementKind::Cable { pretension } => {
                    b.add_cable(
                        CableDesc::new(e.name.clone(), ids[e.a], ids[e.b], sec)
                            .group(e.group.clone())
                            .pretension(pretension)
                            .thermal(p.thermal.clone()),
                    );
                    member_ids.push(None);
                }
            }
        }
        for j in &self.joints {
            let (fs, fk) = j.limits.forces();
            let mut d =
                FrictionJointDesc::new(j.name.clone(), ids[j.pin], ids[j.slider], j.axis, fs, fk)
                    .initial_offset(j.initial_offset);
            if let Some(k) = j.tangential_stiffness {
                d = d.tangential_stiffness(k);
            }
            if let Some(seat) = j.seat {
                let n = NormalLoad::new(seat.mu_static, seat.mu_kinetic, seat.radius, seat.preload)
                    .map_err(|e| GenerateError::Layout(format!("seat `{}`: {e}", j.name)))?;
                d = d.kind(seat.kind).normal_load(n);
            }
            b.add_friction_joint(d);
        }
        for s in &self.supports {
            b.add_support(
                SupportDesc::fixed(ids[s.node], s.fixed)
                    .with_springs(s.springs)
                    .fix_rotations(s.fix_rotation),
            );
        }
        Ok(b.build()?)
    }

    /// Write the layout as URDF with the `creak:` extension. The assembly tree is a
    /// breadth-first spanning tree from the first supported node (friction joints are
    /// tree edges, pin to slider, or slider to pin where a fitting is reached only through
    /// sliders); members that would close a loop get a `<creak:closure>`.
    pub fn to_urdf(&self) -> Result<String, GenerateError> {
        let n = self.nodes.len();
        let mut out = String::new();
        let _ = writeln!(out, "<?xml version=\"1.0\"?>");
        let _ = writeln!(out, "<!--");
        let _ = writeln!(
            out,
            "  Generated by `creak generate` (thermal-creak). Pin-jointed truss idealisation:"
        );
        let _ = writeln!(
            out,
            "  node links = fittings; member/cable links span the two node links they join."
        );
        for l in &self.notes {
            let _ = writeln!(out, "  {}", xml_comment(l));
        }
        let _ = writeln!(out, "-->");
        let _ = writeln!(
            out,
            "<robot name=\"{}\" xmlns:creak=\"{}\">",
            xml_attr(&self.name),
            crate::urdf::NAMESPACE
        );
        let _ = writeln!(
            out,
            "  <creak:structure t_ref=\"{}\" boundary=\"{}\"/>",
            self.t_ref,
            self.boundary.keyword()
        );
        // The spanning tree with every friction joint from pin to slider; where that
        // cannot reach a node (a fitting all of whose members end in sliders, as with
        // friction joints at every longeron and batten end), one with axial sliders also
        // entered from the slider side. Files the first tree can write stay as they were.
        let tree = match self.spanning_tree(false) {
            Ok(t) => t,
            Err(_) => self.spanning_tree(true)?,
        };
        let (elem_parent, tree_joints, closures) = (tree.elem_parent, tree.joints, tree.closures);
        // Links.
        let mut radius_at = vec![0.0_f64; n];
        for e in &self.elements {
            let r = e.props.radius();
            radius_at[e.a] = radius_at[e.a].max(r);
            radius_at[e.b] = radius_at[e.b].max(r);
        }
        let mut noted_groups = std::collections::BTreeSet::new();
        for (i, nd) in self.nodes.iter().enumerate() {
            self.item_comment(&mut out, &nd.name);
            let _ = writeln!(out, "  <link name=\"{}\">", xml_attr(&nd.name));
            let _ = writeln!(
                out,
                "    <visual><geometry><sphere radius=\"{}\"/></geometry></visual>",
                fmt_num((1.6 * radius_at[i]).max(1e-3))
            );
            if nd.mass > 0.0 || nd.group.is_some() {
                let g = nd
                    .group
                    .as_ref()
                    .map(|g| format!(" group=\"{}\"", xml_attr(g)))
                    .unwrap_or_default();
                let _ = writeln!(out, "    <creak:fitting mass=\"{}\"{g}/>", fmt_num(nd.mass));
            }
            thermal_xml(&mut out, &nd.thermal);
            let _ = writeln!(out, "  </link>");
        }
        for (ei, e) in self.elements.iter().enumerate() {
            if let Some(from) = elem_parent[ei] {
                self.element_link_xml(&mut out, e, from, &mut noted_groups);
            }
        }
        for j in &tree_joints {
            out.push_str(j);
        }
        for c in &closures {
            let _ = writeln!(out, "{c}");
        }
        for s in &self.supports {
            let mut attrs = String::new();
            if s.fixed.any() {
                let _ = write!(attrs, " fix=\"{}\"", axes_letters(s.fixed));
            }
            if s.springs.iter().any(|k| *k != 0.0) {
                let _ = write!(
                    attrs,
                    " springs=\"{} {} {}\"",
                    fmt_num(s.springs[0]),
                    fmt_num(s.springs[1]),
                    fmt_num(s.springs[2])
                );
            }
            if s.fix_rotation.any() {
                let _ = write!(attrs, " fix_rotation=\"{}\"", axes_letters(s.fix_rotation));
            }
            let _ = writeln!(
                out,
                "  <creak:support ref=\"{}\"{attrs}/>",
                xml_attr(&self.nodes[s.node].name)
            );
        }
        let _ = writeln!(out, "</robot>");
        Ok(out)
    }

    fn item_comment(&self, out: &mut String, name: &str) {
        for (item, note) in &self.item_notes {
            if item == name {
                let _ = writeln!(out, "  <!-- {} -->", xml_comment(note));
            }
        }
    }

    /// A friction joint's XML, from pin to slider, or `reversed` (axial sliders only)
    /// from slider to pin with the axis and the initial offset negated.
    fn friction_joint_xml(&self, ji: usize, reversed: bool) -> String {
        let j = &self.joints[ji];
        if let Some(seat) = j.seat {
            return self.seat_xml(ji, seat);
        }
        let (mut pin, mut sl) = (&self.nodes[j.pin], &self.nodes[j.slider]);
        let (mut axis, mut offset) = (j.axis, j.initial_offset);
        if reversed {
            std::mem::swap(&mut pin, &mut sl);
            axis = axis.map(|a| -a);
            offset = -offset;
        }
        let d = sub(sl.position, pin.position);
        let (fs, _) = j.limits.forces();
        let limits = match j.limits {
            FrictionLimits::Forces { fs, fk } => {
                format!(
                    "static_force=\"{}\" kinetic_ratio=\"{}\"",
                    fmt_num(fs),
                    fmt_num(fk)
                )
            }
            FrictionLimits::Coefficients {
                mu_static,
                mu_kinetic,
                normal_load,
                interfaces,
            } => format!(
                "mu_static=\"{}\" mu_kinetic=\"{}\" normal_load=\"{}\" interfaces=\"{interfaces}\"",
                fmt_num(mu_static),
                fmt_num(mu_kinetic),
                fmt_num(normal_load)
            ),
        };
        let mut extra = String::new();
        if let Some(k) = j.tangential_stiffness {
            let _ = write!(extra, " tangential_stiffness=\"{}\"", fmt_num(k));
        }
        if offset != 0.0 {
            let _ = write!(extra, " initial_offset=\"{}\"", fmt_num(offset));
        }
        let mut s = String::new();
        let mut note = String::new();
        self.item_comment(&mut note, &j.name);
        s.push_str(&note);
        joint_head(&mut s, j, axis, "prismatic", Some(d), &pin.name, &sl.name);
        let _ = writeln!(
            s,
            "    <limit lower=\"-0.001\" upper=\"0.001\" effort=\"{}\" velocity=\"1\"/>",
            fmt_num(fs)
        );
        let _ = writeln!(s, "    <creak:friction {limits}{extra}/>");
        let _ = writeln!(s, "  </joint>");
        s
    }
}

impl TrussLayout {
    /// The link of element `e`, placed from node `from`, with its group's notes before
    /// the group's first link.
    fn element_link_xml(
        &self,
        out: &mut String,
        e: &LayoutElement,
        from: usize,
        noted_groups: &mut std::collections::BTreeSet<String>,
    ) {
        let to = if e.a == from { e.b } else { e.a };
        let d = sub(self.nodes[to].position, self.nodes[from].position);
        let len = norm(d);
        let mid = [d[0] / 2.0, d[1] / 2.0, d[2] / 2.0];
        let pitch = (d[0] * d[0] + d[1] * d[1]).sqrt().atan2(d[2]);
        let yaw = d[1].atan2(d[0]);
        if noted_groups.insert(e.group.clone()) {
            for (g, note) in &self.group_notes {
                if *g == e.group {
                    let _ = writeln!(out, "  <!-- {} -->", xml_comment(note));
                }
            }
        }
        self.item_comment(out, &e.name);
        let _ = writeln!(out, "  <link name=\"{}\">", xml_attr(&e.name));
        let geom = format!(
            "<origin xyz=\"{} {} {}\" rpy=\"0 {} {}\"/><geometry><cylinder radius=\"{}\" length=\"{}\"/></geometry>",
            fmt_num(mid[0]),
            fmt_num(mid[1]),
            fmt_num(mid[2]),
            fmt_num(pitch),
            fmt_num(yaw),
            fmt_num(e.props.radius()),
            fmt_num(len)
        );
        let _ = writeln!(out, "    <visual>{geom}</visual>");
        let _ = writeln!(out, "    <collision>{geom}</collision>");
        let p = &e.props;
        let section = match (p.area, p.diameter) {
            (Some(a), _) => format!("area=\"{}\"", fmt_num(a)),
            (None, Some(d)) => format!("diameter=\"{}\"", fmt_num(d)),
            (None, None) => String::new(),
        };
        let mut extra = String::new();
        if let ElementKind::Member = e.kind {
            if let Some(i) = p.second_moment {
                let _ = write!(extra, " second_moment=\"{}\"", fmt_num(i));
            }
            if let Some(k) = p.end_fixity {
                let _ = write!(extra, " end_fixity=\"{}\"", fmt_num(k));
            }
            if let Some(f) = p.frame {
                let _ = write!(
                    extra,
                    " frame=\"true\" segments=\"{}\" poisson_ratio=\"{}\"",
                    f.segments,
                    fmt_num(f.poisson_ratio)
                );
            }
        }
        let tag = match e.kind {
            ElementKind::Member => "member".to_string(),
            ElementKind::Cable { pretension } => {
                let _ = write!(extra, " pretension=\"{}\"", fmt_num(pretension));
                "cable".to_string()
            }
        };
        let _ = writeln!(
            out,
            "    <creak:{tag} group=\"{}\" youngs_modulus=\"{}\" {section} cte=\"{}\" density=\"{}\" length=\"{}\"{extra}/>",
            xml_attr(&e.group),
            fmt_num(p.youngs_modulus),
            fmt_num(p.cte),
            fmt_num(p.density),
            fmt_num(len)
        );
        thermal_xml(out, &p.thermal);
        let _ = writeln!(out, "  </link>");
    }
}

/// The assembly tree of a layout: each element's parent node, the tree joints (XML) and
/// the loop closures (XML).
struct SpanningTree {
    elem_parent: Vec<Option<usize>>,
    joints: Vec<String>,
    closures: Vec<String>,
}

impl TrussLayout {
    /// Breadth-first spanning tree from the first supported node. Friction joints are tree
    /// edges from pin to slider; with `reverse`, an axial slider reached (through its
    /// member) before its pin is also entered from the slider side: the joint is written
    /// with parent the slider and child the pin, its axis and initial offset negated (the
    /// same relative motion, the same slip sign). Members that would close a loop get a
    /// `<creak:closure>`.
    fn spanning_tree(&self, reverse: bool) -> Result<SpanningTree, GenerateError> {
        let n = self.nodes.len();
        let (inc, slider_of, joints_at) = self.incidence();
        let master = |mut x: usize| {
            let mut guard = 0;
            while let Some(j) = slider_of[x] {
                x = self.joints[j].pin;
                guard += 1;
                if guard > n {
                    break;
                }
            }
            x
        };
        let root = self
            .supports
            .first()
            .map(|s| master(s.node))
            .unwrap_or_else(|| master(0));
        let mut placed = vec![false; n];
        let mut elem_parent: Vec<Option<usize>> = vec![None; self.elements.len()];
        let mut tree_joints: Vec<String> = Vec::new();
        let mut closures: Vec<String> = Vec::new();
        let mut queue = std::collections::VecDeque::new();
        let place_group = |start: usize,
                           placed: &mut Vec<bool>,
                           queue: &mut std::collections::VecDeque<usize>,
                           tree: &mut Vec<String>| {
            let mut stack = vec![start];
            placed[start] = true;
            queue.push_back(start);
            while let Some(p) = stack.pop() {
                for &ji in &joints_at[p] {
                    let j = &self.joints[ji];
                    if placed[j.slider] {
                        continue;
                    }
                    placed[j.slider] = true;
                    queue.push_back(j.slider);
                    stack.push(j.slider);
                    tree.push(self.friction_joint_xml(ji, false));
                }
            }
        };
        // An unplaced slider whose pin (and its pin's, up the chain) is unplaced too, and
        // whose joints are axial sliders: it can be entered from the slider side.
        let enterable = |x: usize, placed: &[bool]| {
            reverse
                && !placed[x]
                && !placed[master(x)]
                && std::iter::successors(slider_of[x], |&j| slider_of[self.joints[j].pin])
                    .all(|j| self.joints[j].seat.is_none())
        };
        let closure = |e: &LayoutElement, other: usize, d: [f64; 3]| {
            closure_xml(&e.name, &self.nodes[other].name, d)
        };
        // Members that reach an enterable slider: entered from there only once the tree
        // has grown as far as it can from pin to slider (so a fitting reachable through
        // another member, a supported one in particular, is entered through that member).
        let mut pending: Vec<(usize, usize)> = Vec::new();
        let mut supported = vec![false; n];
        for sp in &self.supports {
            supported[sp.node] = true;
        }
        place_group(root, &mut placed, &mut queue, &mut tree_joints);
        loop {
            while let Some(x) = queue.pop_front() {
                for &ei in &inc[x] {
                    if elem_parent[ei].is_some() {
                        continue;
                    }
                    let e = &self.elements[ei];
                    let other = if e.a == x { e.b } else { e.a };
                    elem_parent[ei] = Some(x);
                    tree_joints.push(fixed_joint(&self.nodes[x].name, &e.name, [0.0; 3]));
                    let d = sub(self.nodes[other].position, self.nodes[x].position);
                    if !placed[other] && master(other) == other {
                        tree_joints.push(fixed_joint(&e.name, &self.nodes[other].name, d));
                        place_group(other, &mut placed, &mut queue, &mut tree_joints);
                    } else if enterable(other, &placed) {
                        pending.push((ei, x));
                    } else {
                        closures.push(closure(e, other, d));
                    }
                }
            }
            // A supported fitting entered through a slider would be the slider's joint's
            // child, which the loader refuses: enter unsupported fittings first.
            let candidate = |&(ei, x): &(usize, usize), supported_ok: bool| {
                let e = &self.elements[ei];
                let other = if e.a == x { e.b } else { e.a };
                enterable(other, &placed) && (supported_ok || !supported[master(other)])
            };
            let next = pending
                .iter()
                .position(|p| candidate(p, false))
                .or_else(|| pending.iter().position(|p| candidate(p, true)));
            let Some(k) = next else { break };
            let (ei, x) = pending.remove(k);
            let e = &self.elements[ei];
            let other = if e.a == x { e.b } else { e.a };
            let d = sub(self.nodes[other].position, self.nodes[x].position);
            tree_joints.push(fixed_joint(&e.name, &self.nodes[other].name, d));
            placed[other] = true;
            queue.push_back(other);
            let mut s = other;
            while let Some(ji) = slider_of[s] {
                let pin = self.joints[ji].pin;
                if placed[pin] {
                    break;
                }
                tree_joints.push(self.friction_joint_xml(ji, true));
                place_group(pin, &mut placed, &mut queue, &mut tree_joints);
                s = pin;
            }
        }
        for (ei, x) in pending {
            let e = &self.elements[ei];
            let other = if e.a == x { e.b } else { e.a };
            closures.push(closure(
                e,
                other,
                sub(self.nodes[other].position, self.nodes[x].position),
            ));
        }
        // Anything unplaced (a group reached only through a slider): not supported.
        if let Some(i) = (0..n).find(|&i| !placed[i]) {
            return Err(GenerateError::Layout(format!(
                "node `{}` cannot be reached by the spanning tree (is it connected only to a friction-joint slider?)",
                self.nodes[i].name
            )));
        }
        Ok(SpanningTree {
            elem_parent,
            joints: tree_joints,
            closures,
        })
    }
}

impl TrussLayout {
    /// Per node: the elements at it, the joint whose slider it is, the joints it is the
    /// pin of.
    #[allow(clippy::type_complexity)]
    fn incidence(&self) -> (Vec<Vec<usize>>, Vec<Option<usize>>, Vec<Vec<usize>>) {
        let n = self.nodes.len();
        let mut inc: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (i, e) in self.elements.iter().enumerate() {
            inc[e.a].push(i);
            inc[e.b].push(i);
        }
        let mut slider_of = vec![None; n];
        let mut joints_at: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (ji, j) in self.joints.iter().enumerate() {
            slider_of[j.slider] = Some(ji);
            joints_at[j.pin].push(ji);
        }
        (inc, slider_of, joints_at)
    }
}

/// A loop closure of member link `a` at node link `b`, `d` from `a`'s origin.
fn closure_xml(a: &str, b: &str, d: [f64; 3]) -> String {
    format!(
        "  <creak:closure id=\"{}_at_{}\" a=\"{}\" b=\"{}\" at_a=\"{} {} {}\"/>",
        xml_attr(a),
        xml_attr(b),
        xml_attr(a),
        xml_attr(b),
        d[0],
        d[1],
        d[2]
    )
}

/// The opening of a friction joint's `<joint>`: name and type, origin (if any), parent,
/// child and axis (`axis`) lines.
fn joint_head(
    s: &mut String,
    j: &LayoutJoint,
    axis: [f64; 3],
    kind: &str,
    origin: Option<[f64; 3]>,
    parent: &str,
    child: &str,
) {
    let _ = writeln!(
        s,
        "  <joint name=\"{}\" type=\"{kind}\">",
        xml_attr(&j.name)
    );
    if let Some(d) = origin {
        let _ = writeln!(
            s,
            "    <origin xyz=\"{} {} {}\"/>",
            fmt_num(d[0]),
            fmt_num(d[1]),
            fmt_num(d[2])
        );
    }
    let _ = writeln!(s, "    <parent link=\"{}\"/>", xml_attr(parent));
    let _ = writeln!(s, "    <child link=\"{}\"/>", xml_attr(child));
    let _ = writeln!(
        s,
        "    <axis xyz=\"{} {} {}\"/>",
        fmt_num(axis[0]),
        fmt_num(axis[1]),
        fmt_num(axis[2])
    );
}

/// `"xyz"`-style letters of the fixed axes.
fn axes_letters(f: FixedDofs) -> String {
    ["x", "y", "z"]
        .iter()
        .zip(f.as_array())
        .filter(|(_, b)| *b)
        .map(|(l, _)| *l)
        .collect()
}

impl TrussLayout {
    /// A seat as a `continuous` joint (a ball or a pin in its clevis) with load-dependent
    /// limits.
    fn seat_xml(&self, ji: usize, seat: SeatSpec) -> String {
        let j = &self.joints[ji];
        let (pin, sl) = (&self.nodes[j.pin], &self.nodes[j.slider]);
        let d = sub(sl.position, pin.position);
        let mut s = String::new();
        self.item_comment(&mut s, &j.name);
        let origin = (d != [0.0; 3]).then_some(d);
        joint_head(&mut s, j, j.axis, "continuous", origin, &pin.name, &sl.name);
        let preload = if seat.preload > 0.0 {
            format!(" preload=\"{}\"", fmt_num(seat.preload))
        } else {
            String::new()
        };
        let _ = writeln!(
            s,
            "    <creak:friction seat=\"{}\" mu_static=\"{}\" mu_kinetic=\"{}\" radius=\"{}\"{preload}/>",
            seat.kind.name(),
            fmt_num(seat.mu_static),
            fmt_num(seat.mu_kinetic),
            fmt_num(seat.radius)
        );
        let _ = writeln!(s, "  </joint>");
        s
    }
}

fn fixed_joint(parent: &str, child: &str, xyz: [f64; 3]) -> String {
    let origin = if xyz == [0.0; 3] {
        String::new()
    } else {
        format!(
            "<origin xyz=\"{} {} {}\"/>",
            fmt_num(xyz[0]),
            fmt_num(xyz[1]),
            fmt_num(xyz[2])
        )
    };
    format!(
        "  <joint name=\"{p}__{c}\" type=\"fixed\">{origin}<parent link=\"{p}\"/><child link=\"{c}\"/></joint>\n",
        p = xml_attr(parent),
        c = xml_attr(child)
    )
}

fn thermal_xml(out: &mut String, t: &ThermalProps) {
    if t.is_empty() {
        return;
    }
    let mut a = String::new();
    for (k, v) in [
        ("specific_heat", t.specific_heat),
        ("conductivity", t.conductivity),
        ("transverse_conductivity", t.transverse_conductivity),
        ("absorptivity", t.absorptivity),
        ("emissivity", t.emissivity),
        ("diameter", t.diameter),
        ("surface_area", t.surface_area),
        ("projected_area", t.projected_area),
        ("mass", t.mass),
    ] {
        if let Some(v) = v {
            let _ = write!(a, " {k}=\"{}\"", fmt_num(v));
        }
    }
    let _ = writeln!(out, "    <creak:thermal{a}/>");
}

/// Shortest round-trip formatting, with tiny rounding noise removed.
pub(crate) fn fmt_num(v: f64) -> String {
    let r = (v * 1e12).round() / 1e12;
    let v = if (r - v).abs() <= 1e-15 * v.abs().max(1.0) && v.abs() > 1e-6 {
        r
    } else {
        v
    };
    let v = if v == 0.0 { 0.0 } else { v };
    format!("{v}")
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

fn xml_attr(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn xml_comment(s: &str) -> String {
    s.replace("--", "- -")
}
