//! Seats of a scene model: friction joints that slip in rotation between two node bodies.

use super::seat_joint::SeatKind;
use crate::friction::FrictionLaw;
use crate::structure::NodeId;

/// What presses a scene seat (its normal load, for a load-dependent law).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SeatNormal {
    /// Axial members (indices into [`super::SceneModel::members`]).
    pub members: Vec<usize>,
    /// Frame members and the end at the seat: `(index into` [`super::SceneModel::frames`]`,
    /// end 0 or 1)`.
    pub frames: Vec<(usize, usize)>,
}

impl SeatNormal {
    /// `true` when nothing is listed (the law's limits are fixed).
    pub fn is_empty(&self) -> bool {
        self.members.is_empty() && self.frames.is_empty()
    }
}

/// A seat between a pin node (the socket or clevis) and a slider node (the member end that
/// turns in it): one [`super::SeatJoint`] in the assembled scene.
#[derive(Clone, Debug)]
pub struct SceneSeat {
    /// The socket / clevis node.
    pub pin: NodeId,
    /// The node of the member end that turns in the seat (its rotations must be free).
    pub slider: NodeId,
    /// Pin (one axis) or ball.
    pub kind: SeatKind,
    /// The law (limits in N m; load-dependent when `normal` lists members).
    pub law: Box<dyn FrictionLaw>,
    /// The members pressing the seat.
    pub normal: SeatNormal,
    /// The event id of the seat (the index of the structure joint it lowers).
    pub id: usize,
}
