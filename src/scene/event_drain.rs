//! Completed slip events drained from a [`super::CreakPipeline`] with the handle of the
//! joint or seat that slipped (as rapier's event collectors hand out contact events with
//! the colliders' handles), so a user's loop needs no "events seen so far" index.

use super::creak_joint_set::{CreakJointHandle, CreakJointSet};
use super::events::SlipEvent;
use super::seat_joint_set::{SeatJointHandle, SeatJointSet};

/// What slipped: an axial friction joint or a seat.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum EventSource {
    /// An axial friction joint of the pipeline's [`CreakJointSet`].
    Joint(CreakJointHandle),
    /// A seat of the pipeline's [`SeatJointSet`] (slip in rad, moments in N m).
    Seat(SeatJointHandle),
}

/// One completed slip event and its source.
#[derive(Clone, Debug, PartialEq)]
pub struct DrainedEvent {
    /// The joint or seat that slipped.
    pub source: EventSource,
    /// The event (its `joint` field is the index in the source's own set).
    pub event: SlipEvent,
}

/// How many completed events of each joint and seat have been drained.
#[derive(Clone, Debug, Default)]
pub(crate) struct EventCursor {
    joints: Vec<usize>,
    seats: Vec<usize>,
}

impl EventCursor {
    /// The events completed since the last drain, by breakaway step (joints before seats
    /// on the same step, each set in insertion order).
    pub(crate) fn drain(
        &mut self,
        joints: &CreakJointSet,
        seats: &SeatJointSet,
    ) -> Vec<DrainedEvent> {
        self.joints.resize(joints.len(), 0);
        self.seats.resize(seats.len(), 0);
        let mut out = Vec::new();
        for ((h, j), seen) in joints.iter().zip(self.joints.iter_mut()) {
            out.extend(j.events()[*seen..].iter().map(|e| DrainedEvent {
                source: EventSource::Joint(h),
                event: e.clone(),
            }));
            *seen = j.events().len();
        }
        for ((h, s), seen) in seats.iter().zip(self.seats.iter_mut()) {
            out.extend(s.events()[*seen..].iter().map(|e| DrainedEvent {
                source: EventSource::Seat(h),
                event: e.clone(),
            }));
            *seen = s.events().len();
        }
        out.sort_by(|a, b| {
            a.event
                .breakaway_step
                .cmp(&b.event.breakaway_step)
                .then(a.source.cmp(&b.source))
        });
        out
    }
}
