//! Friction joints: a slip DOF between two nodes, rigidly coupled in the other directions.

use nalgebra::{Unit, Vector3};

use super::{MemberId, NodeId};
use crate::friction::{FrictionError, FrictionLaw, LawSpec};

/// A friction joint between a *pin* node (the creak element's x1, parent side) and a
/// *slider* node (x2, child side). The relative displacement
/// `slip = (u_slider - u_pin) . axis` is the slip DOF; the two nodes move together in the
/// directions normal to the axis. While stuck the slip stays at its current offset.
///
/// Sign convention (as [`crate::friction`]): the interface force F acts `-F axis` on the
/// pin and `+F axis` on the slider; `dx = x1 - x2 = -slip`.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionJoint {
    /// Unique name (the URDF joint name for loaded structures).
    pub name: String,
    /// The pin node (creak element x1).
    pub pin: NodeId,
    /// The slider node (creak element x2).
    pub slider: NodeId,
    /// Slip axis, unit vector in the structure frame.
    pub axis: Unit<Vector3<f64>>,
    /// Static friction limit Fs, N (> 0).
    pub static_force: f64,
    /// Kinetic friction limit Fk, N (0 < Fk <= Fs).
    pub kinetic_force: f64,
    /// Optional tangential (pre-slip) stiffness of the interface, N/m.
    pub tangential_stiffness: Option<f64>,
    /// Slip offset at the reference state, m (slider minus pin, along the axis).
    pub initial_offset: f64,
    /// The members forming the slider's load path (the "slipping member"); empty means
    /// every member attached to the slider node.
    pub slipping_members: Vec<MemberId>,
    /// The friction law (Coulomb by default); its force levels are `static_force` and
    /// `kinetic_force` ([`LawSpec`]).
    pub law: LawSpec,
}

impl FrictionJoint {
    /// The friction ratio fk = Fk / Fs.
    pub fn friction_ratio(&self) -> f64 {
        self.kinetic_force / self.static_force
    }

    /// The joint's friction law, in its virgin state.
    pub fn friction_law(&self) -> Result<Box<dyn FrictionLaw>, FrictionError> {
        self.law.build(self.static_force, self.kinetic_force)
    }
}
