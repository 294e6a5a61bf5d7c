//! Errors building a [`Structure`](super::Structure).

/// Why a structure is invalid. The URDF loader wraps these with file positions.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StructureError {
    /// A physical parameter outside its allowed range.
    #[error("{item}: `{parameter}` = {value:?} is non-physical (allowed: {range})")]
    NonPhysical {
        /// The item's name.
        item: String,
        /// The parameter's name.
        parameter: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// Kinetic friction above static friction.
    #[error("friction joint `{joint}`: kinetic friction {kinetic} N exceeds static friction {static_force} N")]
    KineticExceedsStatic {
        /// The joint's name.
        joint: String,
        /// Kinetic limit Fk, N.
        kinetic: f64,
        /// Static limit Fs, N.
        static_force: f64,
    },
    /// Two items of one kind share a name.
    #[error("duplicate {kind} name `{name}`")]
    DuplicateName {
        /// `node`, `member` (members and cables share a namespace), `friction joint`, `sensor`.
        kind: &'static str,
        /// The repeated name.
        name: String,
    },
    /// A handle that does not belong to this builder.
    #[error("{item}: {what} index {index} does not exist")]
    InvalidHandle {
        /// The item holding the handle.
        item: String,
        /// `node` or `member`.
        what: &'static str,
        /// The bad index.
        index: usize,
    },
    /// A member, cable or joint whose two ends are the same node.
    #[error("{item}: both ends are node `{node}`")]
    SameEnds {
        /// The item's name.
        item: String,
        /// The node.
        node: String,
    },
    /// A declared member length that disagrees with the node positions.
    #[error("{item}: declared length {declared} m differs from the node distance {geometric} m")]
    LengthMismatch {
        /// The member's name.
        item: String,
        /// Declared length, m.
        declared: f64,
        /// Distance between the end nodes, m.
        geometric: f64,
    },
    /// The node graph (members, cables, friction joints) is not connected.
    #[error(
        "structure is disconnected: {count} node(s) not connected to `{root}`, e.g. `{example}`"
    )]
    Disconnected {
        /// The first node (the connected part's root).
        root: String,
        /// How many nodes are not connected to it.
        count: usize,
        /// One disconnected node (the first in node order).
        example: String,
    },
    /// The stiffness matrix is singular: the structure is a mechanism.
    #[error("structure is a mechanism: free mode with node `{node}` moving along ({:.3}, {:.3}, {:.3}){others}", direction[0], direction[1], direction[2])]
    Mechanism {
        /// The node with the largest motion in the free mode.
        node: String,
        /// Its direction of motion (unit vector).
        direction: [f64; 3],
        /// Other participating nodes, in words (may be empty).
        others: String,
    },
    /// A support placed on a friction joint's slider node (its DOFs follow the pin).
    #[error(
        "support on node `{node}`, the slider of friction joint `{joint}`: put it on the pin node"
    )]
    SupportOnSlider {
        /// The slider node.
        node: String,
        /// The joint.
        joint: String,
    },
    /// A node that is the slider of two friction joints, or a loop of friction joints.
    #[error("friction joint `{joint}`: node `{node}` is already the slider of another joint or closes a loop of joints")]
    JointTopology {
        /// The joint.
        joint: String,
        /// The node.
        node: String,
    },
    /// A load-dependent friction joint (or seat) whose slider carries no member: nothing
    /// could press it together.
    #[error("friction joint `{joint}`: load-dependent limits need a compressive path, but node `{node}` carries no member (its slipping members, or every member at it)")]
    NoCompressivePath {
        /// The joint.
        joint: String,
        /// The slider node.
        node: String,
    },
    /// A seat (rotational slip) given a slip offset, which is a translation.
    #[error("friction joint `{joint}`: a {kind} seat slips in rotation; `initial_offset` (a translation) must be 0, got {value}")]
    SeatOffset {
        /// The joint.
        joint: String,
        /// `pin` or `ball`.
        kind: &'static str,
        /// The rejected offset, m.
        value: f64,
    },
    /// A fixed-boundary structure needs supports; a free one must have none fixed.
    #[error("boundary `{boundary}` is inconsistent with the supports: {reason}")]
    Boundary {
        /// The declared boundary.
        boundary: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// A sensor whose link is not a node, member or cable of the structure.
    #[error("sensor `{sensor}`: `{link}` is not a link (node, member or cable) of the structure")]
    UnknownSensorLink {
        /// The sensor.
        sensor: String,
        /// The link it names.
        link: String,
    },
    /// A sensor on a link of a kind it cannot measure.
    #[error("sensor `{sensor}`: a {kind} cannot sit on `{link}` (it needs {needs})")]
    SensorPlacement {
        /// The sensor.
        sensor: String,
        /// The sensor kind (`strain_gauge`, ...).
        kind: &'static str,
        /// The link.
        link: String,
        /// What the sensor needs, in words (`a member or cable link`).
        needs: &'static str,
    },
    /// A sensor declaration with a bad field.
    #[error("sensor `{sensor}`: `{field}` {message}")]
    InvalidSensor {
        /// The sensor.
        sensor: String,
        /// The field (`name`, `direction`, `at`, `band`, `filter_order`, `noise_rms`).
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// A frame member's segment count outside `1..=max`.
    #[error("frame member `{member}`: `segments` = {segments} is outside 1..={max}")]
    Segments {
        /// The member.
        member: String,
        /// The rejected count.
        segments: usize,
        /// The largest allowed count.
        max: usize,
    },
    /// End connections that leave a frame member a mechanism.
    #[error("frame member `{member}`: {message}")]
    FrameEnds {
        /// The member.
        member: String,
        /// What is wrong.
        message: String,
    },
}
