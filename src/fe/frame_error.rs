//! Errors of the frame (beam) elements and their assembly.

/// Names of the six DOFs of a frame node, in order.
pub const DOF_NAMES: [&str; 6] = ["ux", "uy", "uz", "rx", "ry", "rz"];

/// Errors building or analysing frame elements and frame models.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FrameError {
    /// A scalar parameter outside its allowed range.
    #[error("`{parameter}` = {value} is outside its allowed range {range}")]
    OutOfRange {
        /// The parameter, e.g. `section.wall` or `member[2].segments`.
        parameter: String,
        /// The rejected value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// An element whose geometry cannot define its section axes.
    #[error("{element}: {message}")]
    Geometry {
        /// The element, e.g. `member[0]` or `element[4]`.
        element: String,
        /// What is wrong.
        message: String,
    },
    /// End releases that leave an element a mechanism (e.g. torsion released at both ends).
    #[error("{element}: the end releases leave it a mechanism about local {axis}")]
    ReleasedMechanism {
        /// The element.
        element: String,
        /// The local rotation axis, `x`, `y` or `z`.
        axis: &'static str,
    },
    /// A reference to a node or member that does not exist.
    #[error("{element} refers to {what} {index}, but the model has {count}")]
    UnknownIndex {
        /// Where the reference sits.
        element: String,
        /// `node` or `member`.
        what: &'static str,
        /// The rejected index.
        index: usize,
        /// How many exist.
        count: usize,
    },
    /// A load that does not match the model.
    #[error("{parameter}: {message}")]
    BadLoad {
        /// The load item.
        parameter: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The stiffness is singular: the model (or a slice of it) can move freely.
    #[error("the frame is a mechanism: node {node} can move freely in {dof}")]
    Mechanism {
        /// The node whose pivot vanished.
        node: usize,
        /// The DOF (`ux` .. `rz`).
        dof: &'static str,
    },
    /// The eigen solver failed.
    #[error("eigen solver: {0}")]
    Eigen(String),
}

/// `Ok(v)` when `v` is finite and `> 0`, else [`FrameError::OutOfRange`].
pub(crate) fn positive(parameter: &str, v: f64) -> Result<f64, FrameError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(FrameError::OutOfRange {
            parameter: parameter.to_string(),
            value: v,
            range: "(0, inf)",
        })
    }
}
