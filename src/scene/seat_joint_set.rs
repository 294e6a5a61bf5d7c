//! The seats of a scene.

use super::events::SlipEvent;
use super::seat_joint::SeatJoint;
use super::set::element_set;

element_set! {
    /// Handle of a [`SeatJoint`] in a [`SeatJointSet`].
    handle SeatJointHandle;
    /// The seats of a scene, in insertion order.
    set SeatJointSet of SeatJoint;
}

impl SeatJointSet {
    /// Insert a (bound) seat.
    pub fn insert(&mut self, mut seat: SeatJoint) -> SeatJointHandle {
        seat.index = self.items.len();
        self.push(seat)
    }

    /// All completed slip events of all seats, ordered by breakaway step then seat.
    pub fn events(&self) -> Vec<SlipEvent> {
        let mut all: Vec<SlipEvent> = self
            .items
            .iter()
            .flat_map(|j| j.events().iter().cloned())
            .collect();
        super::events::sort_events(&mut all);
        all
    }
}
