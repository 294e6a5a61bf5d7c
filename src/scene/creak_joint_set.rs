//! The friction joints of a scene.

use super::creak_joint::CreakJoint;
use super::events::SlipEvent;
use super::set::element_set;

element_set! {
    /// Handle of a [`CreakJoint`] in a [`CreakJointSet`].
    handle CreakJointHandle;
    /// The friction joints of a scene, in insertion order.
    set CreakJointSet of CreakJoint;
}

impl CreakJointSet {
    /// Insert a (bound) joint.
    pub fn insert(&mut self, mut joint: CreakJoint) -> CreakJointHandle {
        joint.index = self.items.len();
        self.push(joint)
    }

    /// Number of completed slip events of all joints (without collecting them).
    pub fn event_count(&self) -> usize {
        self.items.iter().map(|j| j.events().len()).sum()
    }

    /// All completed slip events of all joints, ordered by breakaway step then joint.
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
