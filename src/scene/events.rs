//! The slip events a creak joint records.

use crate::friction::StickSlip;

/// One slip of a friction joint, from breakaway to re-stick.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SlipEvent {
    /// Index of the joint in its [`super::CreakJointSet`] (insertion order).
    pub joint: usize,
    /// Slip direction (`SlipPositive`: `dx` grew).
    pub direction: StickSlip,
    /// Time at the end of the step in which the joint broke away (s).
    pub breakaway_time: f64,
    /// Index of that step (the first step is 0).
    pub breakaway_step: u64,
    /// Time at the end of the step in which the joint stuck again (s); `NaN` while slipping.
    pub stick_time: f64,
    /// Index of that step.
    pub stick_step: u64,
    /// Relative slip `dx` at the end of the last stuck step (m).
    pub slip_before: f64,
    /// Relative slip when it stuck again (m).
    pub slip_after: f64,
    /// The step `slip_after - slip_before` (m).
    pub step: f64,
    /// Interface (holding) force at the end of the last stuck step (N).
    pub force_before: f64,
    /// Interface holding force at the end of the re-stick step (N).
    pub force_after: f64,
    /// Drop of the scene's stored elastic energy from the last stuck step to the re-stick (J).
    pub energy_released: f64,
    /// Work dissipated by this interface during the slip, `integral F d(dx)` (J).
    pub friction_work: f64,
}

impl SlipEvent {
    /// `true` once the joint has stuck again.
    pub fn is_complete(&self) -> bool {
        self.stick_time.is_finite()
    }
}

/// Sort events by breakaway step, then joint (the order every event list is given in).
pub(crate) fn sort_events(events: &mut [SlipEvent]) {
    events.sort_by(|a, b| {
        a.breakaway_step
            .cmp(&b.breakaway_step)
            .then(a.joint.cmp(&b.joint))
    });
}
