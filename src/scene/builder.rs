//! Building a [`SceneModel`] node by node and element by element.

use super::error::{finite, non_negative, positive, range};
use super::frame_member::{FrameEndJoint, SceneFrame};
use super::friction_joint::FrictionJointModel;
use super::member::{MemberKind, SceneMember};
use super::model::SceneModel;
use super::node::{NodeSupport, SceneNode};
use super::seat_model::SceneSeat;
use super::solver::SolverSettings;
use super::supports::{Restraint, Suspension};
use super::SceneError;
use crate::structure::NodeId;

/// Reference length of the strut that realises a one-directional ground spring (m): its
/// anchor sits this far from the node, against the spring's direction.
pub const GROUND_SPRING_LENGTH: f64 = 1.0;

/// Builds a [`SceneModel`]. Nodes get consecutive ids (`NodeId(0)`, `NodeId(1)`, ...);
/// everything is validated by [`SceneModelBuilder::build`].
///
/// ```
/// use thermal_creak::friction::Coulomb;
/// use thermal_creak::scene::{FrictionJointModel, SceneMember, SceneModel};
/// let mut b = SceneModel::builder();
/// let g1 = b.add_fixed_node([-1.0, 0.0, 0.0]);
/// let pin = b.add_node([0.0, 0.0, 0.0], 1.0);
/// let g2 = b.add_fixed_node([-1.0, 0.1, 0.0]);
/// let slider = b.add_node([0.0, 0.1, 0.0], 1.0);
/// b.add_member(SceneMember::strut(g1, pin, 1e6).thermal(1.0, 0));
/// b.add_member(SceneMember::strut(g2, slider, 1e6).thermal(1.0, 1));
/// let law = Coulomb::new(100.0, 80.0).unwrap();
/// b.add_friction_joint(FrictionJointModel::new(pin, slider, [1.0, 0.0, 0.0], Box::new(law)));
/// let model = b.build().unwrap();
/// assert_eq!(model.channels(), 2);
/// ```
#[derive(Clone, Debug, Default)]
pub struct SceneModelBuilder {
    nodes: Vec<SceneNode>,
    members: Vec<SceneMember>,
    suspensions: Vec<Suspension>,
    restraints: Vec<Restraint>,
    joints: Vec<FrictionJointModel>,
    frames: Vec<SceneFrame>,
    seats: Vec<SceneSeat>,
    rotations: Vec<[bool; 3]>,
    joint_ids: Vec<usize>,
    channels: Option<usize>,
    solver: SolverSettings,
}

impl SceneModel {
    /// Start building a model.
    pub fn builder() -> SceneModelBuilder {
        SceneModelBuilder::new()
    }
}

impl SceneModelBuilder {
    /// An empty builder with default [`SolverSettings`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Add a free node of mass `mass` (kg) at `position` (m).
    pub fn add_node(&mut self, position: [f64; 3], mass: f64) -> NodeId {
        self.nodes.push(SceneNode {
            position,
            mass,
            support: NodeSupport::Free,
        });
        NodeId(self.nodes.len() - 1)
    }

    /// Add a node fixed to the ground at `position` (m).
    pub fn add_fixed_node(&mut self, position: [f64; 3]) -> NodeId {
        self.nodes.push(SceneNode {
            position,
            mass: 0.0,
            support: NodeSupport::Fixed,
        });
        NodeId(self.nodes.len() - 1)
    }

    /// Add a member; returns its index.
    pub fn add_member(&mut self, member: SceneMember) -> usize {
        self.members.push(member);
        self.members.len() - 1
    }
    /// Add an isotropic suspension spring from `node` to the ground; returns its index.
    pub fn add_suspension(&mut self, node: NodeId, stiffness: f64, damping: f64) -> usize {
        self.suspensions.push(Suspension {
            node,
            stiffness,
            damping,
        });
        self.suspensions.len() - 1
    }

    /// Add a spring of stiffness `stiffness` (N/m) and viscous damping `damping` (N s/m)
    /// from `node` to the ground along the unit `direction` only (one axis of an
    /// anisotropic support spring). It is a thermally inert strut from a new fixed anchor
    /// node at `position - GROUND_SPRING_LENGTH * direction` to `node`: the linearised
    /// axial force `k (u . direction)` of the small-strain model, exactly a spring on
    /// that axis, so every consumer of the model (scene, linear and quasi-static models)
    /// sees it as a member. Returns the strut's member index. A zero `direction` makes a
    /// zero-length member, which [`SceneModelBuilder::build`] rejects.
    pub fn add_ground_spring(
        &mut self,
        node: NodeId,
        direction: [f64; 3],
        stiffness: f64,
        damping: f64,
    ) -> usize {
        let p = self.nodes.get(node.0).map_or([0.0; 3], |n| n.position);
        let l = dist(direction, [0.0; 3]);
        let d = if l.is_finite() && l > 0.0 {
            [direction[0] / l, direction[1] / l, direction[2] / l]
        } else {
            [0.0; 3]
        };
        let g = GROUND_SPRING_LENGTH;
        let anchor = self.add_fixed_node([p[0] - g * d[0], p[1] - g * d[1], p[2] - g * d[2]]);
        self.add_member(SceneMember::strut(anchor, node, stiffness).damping(damping))
    }

    /// Lock the world translations of `node` marked in `fixed` (x, y, z) to the ground
    /// (a roller or slotted support); returns the restraint's index.
    pub fn add_restraint(&mut self, node: NodeId, fixed: [bool; 3]) -> usize {
        self.restraints.push(Restraint { node, fixed });
        self.restraints.len() - 1
    }

    /// Add a friction joint; returns its index (the order of the world's creak joints).
    pub fn add_friction_joint(&mut self, joint: FrictionJointModel) -> usize {
        self.joints.push(joint);
        self.joints.len() - 1
    }

    /// Add a frame member (a segment chain between two nodes); returns its index.
    pub fn add_frame(&mut self, frame: SceneFrame) -> usize {
        self.frames.push(frame);
        self.frames.len() - 1
    }

    /// Add a seat; returns its index (the order of the world's seats).
    pub fn add_seat(&mut self, seat: SceneSeat) -> usize {
        self.seats.push(seat);
        self.seats.len() - 1
    }

    /// Free the rotations of `node` about the world axes marked in `free` (a node that a
    /// frame member or a seat turns). Nodes are rotation-locked point masses otherwise.
    pub fn node_rotations(&mut self, node: NodeId, free: [bool; 3]) -> &mut Self {
        if self.rotations.len() <= node.0 {
            self.rotations.resize(node.0 + 1, [false; 3]);
        }
        self.rotations[node.0] = free;
        self
    }

    /// The event ids of the friction joints (one per joint, in order; the default is the
    /// joint's index).
    pub fn joint_ids(&mut self, ids: Vec<usize>) -> &mut Self {
        self.joint_ids = ids;
        self
    }

    /// Declare the number of temperature channels (default: one past the highest used).
    #[must_use]
    pub fn channels(mut self, channels: usize) -> Self {
        self.channels = Some(channels);
        self
    }

    /// Replace the solver settings.
    #[must_use]
    pub fn solver(mut self, solver: SolverSettings) -> Self {
        self.solver = solver;
        self
    }

    /// Set the solver settings in place (for builders held by `&mut`).
    pub fn set_solver(&mut self, solver: SolverSettings) -> &mut Self {
        self.solver = solver;
        self
    }

    /// Number of nodes added so far.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Validate and build the model.
    pub fn build(&self) -> Result<SceneModel, SceneError> {
        self.solver.validate()?;
        self.check_nodes()?;
        let max_channel = self.check_members()?;
        self.check_supports()?;
        let joints = self.checked_joints()?;
        let max_channel = max_channel.max(self.check_frames()?);
        self.check_seats()?;
        let mut rotations = self.rotations.clone();
        if rotations.iter().any(|r| r.iter().any(|x| *x)) || !self.frames.is_empty() {
            rotations.resize(self.nodes.len(), [false; 3]);
        } else {
            rotations.clear();
        }
        let channels = match self.channels {
            Some(c) if c < max_channel => {
                return Err(range(
                    "channels",
                    c as f64,
                    "at least one past the highest member channel",
                ))
            }
            Some(c) => c.max(1),
            None => max_channel.max(1),
        };
        Ok(SceneModel {
            nodes: self.nodes.clone(),
            members: self.members.clone(),
            suspensions: self.suspensions.clone(),
            restraints: self.restraints.clone(),
            joints,
            frames: self.frames.clone(),
            seats: self.seats.clone(),
            rotations,
            joint_ids: self.joint_ids.clone(),
            channels,
            solver: self.solver,
        })
    }

    /// The mass a free node's body gets from the end half-segments merged into it (kg).
    fn merged_mass(&self, node: NodeId) -> f64 {
        let mut m = 0.0;
        for f in &self.frames {
            for end in 0..2 {
                if f.node(end) == node && f.ends[end] == FrameEndJoint::Merged {
                    m += f.chain.bodies()[f.end_body(end)].mass;
                }
            }
        }
        m
    }

    /// Checks the frame members; returns one past the highest channel they read.
    fn check_frames(&self) -> Result<usize, SceneError> {
        if !self.frames.is_empty() && self.solver.assembly != super::AssemblyMode::ImpulseOnly {
            return Err(SceneError::BadTopology {
                element: "frame[0]".into(),
                message:
                    "frame members are lowered with impulse joints only (use the impulse assembly)"
                        .into(),
            });
        }
        let mut max_channel = 0;
        for (i, f) in self.frames.iter().enumerate() {
            let el = format!("frame[{i}]");
            self.check_node(&el, f.a)?;
            self.check_node(&el, f.b)?;
            if f.a == f.b {
                return Err(SceneError::BadTopology {
                    element: el,
                    message: format!("connects node {} to itself", f.a.0),
                });
            }
            for end in 0..2 {
                let fixed = self.nodes[f.node(end).0].support == NodeSupport::Fixed;
                let ok = match f.ends[end] {
                    FrameEndJoint::Merged => !fixed,
                    FrameEndJoint::Clamped => fixed,
                    _ => true,
                };
                if !ok {
                    return Err(SceneError::BadTopology {
                        element: el,
                        message: format!(
                            "end {end}: a merged end needs a free node, a clamped end a fixed one"
                        ),
                    });
                }
            }
            max_channel = max_channel.max(f.channel + 1);
        }
        Ok(max_channel)
    }

    /// Seats join two distinct nodes, not both fixed; the slider's rotations are free.
    fn check_seats(&self) -> Result<(), SceneError> {
        for (i, s) in self.seats.iter().enumerate() {
            let el = format!("seat[{i}]");
            self.check_pair(&el, s.pin, s.slider)?;
            let free = self
                .rotations
                .get(s.slider.0)
                .copied()
                .unwrap_or([false; 3]);
            if self.nodes[s.slider.0].support == NodeSupport::Fixed || !free.iter().any(|x| *x) {
                return Err(SceneError::BadTopology {
                    element: el,
                    message: format!("its slider node {} does not rotate", s.slider.0),
                });
            }
            for &m in &s.normal.members {
                if m >= self.members.len() {
                    return Err(range(
                        &format!("{el}.normal.members"),
                        m as f64,
                        "a member index",
                    ));
                }
            }
            for &(f, end) in &s.normal.frames {
                if f >= self.frames.len() || end > 1 {
                    return Err(range(
                        &format!("{el}.normal.frames"),
                        f as f64,
                        "a frame index, end 0 or 1",
                    ));
                }
            }
        }
        Ok(())
    }

    fn check_nodes(&self) -> Result<(), SceneError> {
        for (i, node) in self.nodes.iter().enumerate() {
            for (c, &x) in node.position.iter().enumerate() {
                finite(&format!("node[{i}].position[{c}]"), x)?;
            }
            let merged = self.merged_mass(NodeId(i));
            if node.support == NodeSupport::Free
                && !(node.mass.is_finite() && node.mass >= 0.0 && node.mass + merged > 0.0)
            {
                return Err(range(&format!("node[{i}].mass"), node.mass, "(0, inf) kg"));
            }
        }
        Ok(())
    }

    /// `id` must name a node.
    fn check_node(&self, element: &str, id: NodeId) -> Result<(), SceneError> {
        let count = self.nodes.len();
        if id.0 >= count {
            Err(SceneError::UnknownNode {
                element: element.to_string(),
                node: id.0,
                count,
            })
        } else {
            Ok(())
        }
    }

    /// `id` must name a free node.
    fn check_free(&self, element: String, id: NodeId, what: &str) -> Result<(), SceneError> {
        self.check_node(&element, id)?;
        if self.nodes[id.0].support == NodeSupport::Free {
            return Ok(());
        }
        Err(SceneError::BadTopology {
            element,
            message: format!("node {} is {what}", id.0),
        })
    }

    /// Checks the members; returns one past the highest channel they read.
    fn check_members(&self) -> Result<usize, SceneError> {
        let mut max_channel = 0usize;
        for (i, m) in self.members.iter().enumerate() {
            let el = format!("member[{i}]");
            self.check_pair(&el, m.a, m.b)?;
            positive(&format!("{el}.stiffness"), m.stiffness)?;
            finite(&format!("{el}.thermal_elongation"), m.thermal_elongation)?;
            non_negative(&format!("{el}.damping"), m.damping)?;
            if let MemberKind::Cable { pretension } = m.kind {
                non_negative(&format!("{el}.pretension"), pretension)?;
            }
            let pa = self.nodes[m.a.0].position;
            let pb = self.nodes[m.b.0].position;
            if dist(pa, pb) <= 0.0 {
                return Err(SceneError::BadTopology {
                    element: el,
                    message: "its two nodes coincide (zero length)".into(),
                });
            }
            max_channel = max_channel.max(m.channel + 1);
        }
        Ok(max_channel)
    }

    fn check_supports(&self) -> Result<(), SceneError> {
        for (i, s) in self.suspensions.iter().enumerate() {
            let el = format!("suspension[{i}]");
            self.check_free(
                el.clone(),
                s.node,
                "fixed; only free nodes can be suspended",
            )?;
            positive(&format!("{el}.stiffness"), s.stiffness)?;
            non_negative(&format!("{el}.damping"), s.damping)?;
        }
        for (i, r) in self.restraints.iter().enumerate() {
            let el = format!("restraint[{i}]");
            self.check_free(el.clone(), r.node, "already fixed")?;
            if !r.fixed.iter().any(|f| *f) {
                return Err(SceneError::BadTopology {
                    element: el,
                    message: "locks no axis (at least one of x, y, z must be fixed)".into(),
                });
            }
        }
        Ok(())
    }

    /// The friction joints, checked, with their slip axes normalised.
    fn checked_joints(&self) -> Result<Vec<FrictionJointModel>, SceneError> {
        let mut joints = self.joints.clone();
        for (i, j) in joints.iter_mut().enumerate() {
            let el = format!("friction_joint[{i}]");
            self.check_pair(&el, j.pin, j.slider)?;
            for (c, &x) in j.axis.iter().enumerate() {
                finite(&format!("{el}.axis[{c}]"), x)?;
            }
            let l = dist(j.axis, [0.0; 3]);
            if l <= 1e-300 {
                return Err(range(&format!("{el}.axis"), l, "non-zero length"));
            }
            j.axis = [j.axis[0] / l, j.axis[1] / l, j.axis[2] / l];
            if let Some(kt) = j.tangential_stiffness {
                positive(&format!("{el}.tangential_stiffness"), kt)?;
            }
            finite(&format!("{el}.initial_slip"), j.initial_slip)?;
        }
        Ok(joints)
    }

    /// Both ends must be nodes, distinct and not both fixed.
    fn check_pair(&self, element: &str, a: NodeId, b: NodeId) -> Result<(), SceneError> {
        self.check_node(element, a)?;
        self.check_node(element, b)?;
        if a == b {
            return Err(SceneError::BadTopology {
                element: element.to_string(),
                message: format!("connects node {} to itself", a.0),
            });
        }
        let fixed = |n: NodeId| self.nodes[n.0].support == NodeSupport::Fixed;
        if fixed(a) && fixed(b) {
            return Err(SceneError::BadTopology {
                element: element.to_string(),
                message: format!("connects two fixed nodes ({} and {})", a.0, b.0),
            });
        }
        Ok(())
    }
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::Coulomb;
    use crate::friction::FrictionLaw;
    use crate::scene::CreakWorld;

    fn law() -> Box<dyn FrictionLaw> {
        Box::new(Coulomb::new(10.0, 8.0).unwrap())
    }

    #[test]
    fn rejects_bad_input_with_the_parameter_named() {
        let mut b = SceneModelBuilder::new();
        b.add_fixed_node([0.0; 3]);
        b.add_node([1.0, 0.0, 0.0], 0.0);
        match b.build() {
            Err(SceneError::OutOfRange { parameter, .. }) => assert_eq!(parameter, "node[1].mass"),
            other => panic!("{other:?}"),
        }
        let mut b = SceneModelBuilder::new();
        let g = b.add_fixed_node([0.0; 3]);
        let n = b.add_node([1.0, 0.0, 0.0], 1.0);
        b.add_member(SceneMember::strut(g, n, -1.0));
        assert!(
            matches!(b.build(), Err(SceneError::OutOfRange { parameter, .. }) if parameter == "member[0].stiffness")
        );
        let mut b = SceneModelBuilder::new();
        b.add_fixed_node([0.0; 3]);
        b.add_node([1.0, 0.0, 0.0], 1.0);
        b.add_member(SceneMember::strut(g, NodeId(7), 1.0));
        assert!(matches!(
            b.build(),
            Err(SceneError::UnknownNode {
                node: 7,
                count: 2,
                ..
            })
        ));
        let mut b = SceneModelBuilder::new();
        let g2 = b.add_fixed_node([0.0; 3]);
        let g3 = b.add_fixed_node([1.0, 0.0, 0.0]);
        b.add_member(SceneMember::strut(g2, g3, 1.0));
        assert!(matches!(b.build(), Err(SceneError::BadTopology { .. })));
        let mut b = SceneModelBuilder::new();
        b.add_fixed_node([0.0; 3]);
        b.add_node([1.0, 0.0, 0.0], 1.0);
        b.add_friction_joint(FrictionJointModel::new(g, n, [0.0; 3], law()));
        assert!(
            matches!(b.build(), Err(SceneError::OutOfRange { parameter, .. }) if parameter == "friction_joint[0].axis")
        );
        let b = SceneModelBuilder::new().solver(SolverSettings {
            dt: 0.0,
            ..SolverSettings::default()
        });
        assert!(
            matches!(b.build(), Err(SceneError::OutOfRange { parameter, .. }) if parameter == "solver.dt")
        );
        let mut b = SceneModelBuilder::new();
        let g = b.add_fixed_node([0.0; 3]);
        let n = b.add_node([1.0, 0.0, 0.0], 1.0);
        b.add_member(SceneMember::cable(g, n, 1.0, -5.0));
        assert!(
            matches!(b.build(), Err(SceneError::OutOfRange { parameter, .. }) if parameter == "member[0].pretension")
        );
    }

    #[test]
    fn world_rejects_bad_temperatures() {
        let mut b = SceneModelBuilder::new();
        let g = b.add_fixed_node([0.0; 3]);
        let n = b.add_node([1.0, 0.0, 0.0], 1.0);
        b.add_member(SceneMember::strut(g, n, 1e3).thermal(1e-5, 1));
        let model = b.build().unwrap();
        assert_eq!(model.channels(), 2);
        let mut w = CreakWorld::new(&model).unwrap();
        assert!(matches!(
            w.step(&[0.0]),
            Err(SceneError::TemperatureChannels {
                expected: 2,
                got: 1
            })
        ));
        assert!(matches!(
            w.step(&[0.0, f64::NAN]),
            Err(SceneError::NonFiniteTemperature { channel: 1, .. })
        ));
        assert!(w.step(&[0.0, 1.0]).is_ok());
        let f = w.member_force(0).unwrap();
        assert!(f.is_finite());
    }

    #[test]
    fn rejects_bad_restraints_and_ground_springs() {
        let mut b = SceneModelBuilder::new();
        let g = b.add_fixed_node([0.0; 3]);
        let n = b.add_node([1.0, 0.0, 0.0], 1.0);
        b.add_member(SceneMember::strut(g, n, 1e3));
        b.add_restraint(g, [true, false, false]);
        assert!(
            matches!(b.build(), Err(SceneError::BadTopology { element, .. }) if element == "restraint[0]")
        );
        let mut b = SceneModelBuilder::new();
        let n = b.add_node([1.0, 0.0, 0.0], 1.0);
        b.add_restraint(n, [false; 3]);
        assert!(matches!(b.build(), Err(SceneError::BadTopology { .. })));
        let mut b = SceneModelBuilder::new();
        let n = b.add_node([1.0, 0.0, 0.0], 1.0);
        b.add_ground_spring(n, [0.0; 3], 1e3, 0.0);
        assert!(matches!(b.build(), Err(SceneError::BadTopology { .. })));
        // A good one: anchor one metre against the direction, member index returned.
        let mut b = SceneModelBuilder::new();
        let n = b.add_node([1.0, 2.0, 3.0], 1.0);
        let m = b.add_ground_spring(n, [0.0, 0.0, 2.0], 1e3, 1.0);
        b.add_restraint(n, [true, true, false]);
        let model = b.build().unwrap();
        assert_eq!(m, 0);
        assert_eq!(model.nodes()[1].position, [1.0, 2.0, 2.0]);
        assert_eq!(model.nodes()[1].support, NodeSupport::Fixed);
        assert_eq!(model.member_geometry(0).unwrap().1, [0.0, 0.0, 1.0]);
        assert_eq!(model.restraints().len(), 1);
    }

    #[test]
    fn normalises_the_slip_axis() {
        let mut b = SceneModelBuilder::new();
        let p = b.add_node([0.0; 3], 1.0);
        let s = b.add_node([0.0, 0.0, 0.1], 1.0);
        b.add_friction_joint(FrictionJointModel::new(p, s, [0.0, 3.0, 4.0], law()));
        let m = b.build().unwrap();
        assert_eq!(m.joints()[0].axis, [0.0, 0.6, 0.8]);
    }
}
