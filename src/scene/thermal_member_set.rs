//! The thermal members of a scene.

use super::set::element_set;
use super::thermal_member::ThermalMember;

element_set! {
    /// Handle of a [`ThermalMember`] in a [`ThermalMemberSet`].
    handle ThermalMemberHandle;
    /// The thermal members of a scene, in insertion order.
    set ThermalMemberSet of ThermalMember;
}

impl ThermalMemberSet {
    /// Insert a member; its initial rest elongation is that at `dT = 0`.
    pub fn insert(&mut self, mut member: ThermalMember) -> ThermalMemberHandle {
        member.rest = member.rest_elongation(0.0);
        member.taut = true;
        member.applied = None;
        self.push(member)
    }

    /// Mutable access to the member behind `handle`.
    pub fn get_mut(&mut self, handle: ThermalMemberHandle) -> Option<&mut ThermalMember> {
        self.items.get_mut(handle.0)
    }
}
