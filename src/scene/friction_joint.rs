//! Friction (stick-slip) joints of a scene between a pin node and a slider node.

use crate::friction::FrictionLaw;
use crate::structure::NodeId;

/// Whether a friction joint also holds the two nodes together across the slip axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Lateral {
    /// The two perpendicular translations are locked (a pin in a clevis, a latch).
    #[default]
    Locked,
    /// Only the slip axis is coupled; the nodes are otherwise independent.
    Free,
}

/// A friction (stick-slip) joint between a pin node and a slider node.
///
/// Sign convention (that of [`crate::friction`]): the slip is `dx = (x_pin - x_slider) . s
/// - d0 + initial_slip` along the unit slip axis `s` (`d0` the reference offset of the two
/// nodes along `s`); the interface force `F` acts as `-F s` on the pin and `+F s` on the
/// slider; slipping, `F = Fk sign(dx')`.
#[derive(Clone, Debug)]
pub struct FrictionJointModel {
    /// The pin node ("1" in the creak element).
    pub pin: NodeId,
    /// The slider node ("2" in the creak element).
    pub slider: NodeId,
    /// Unit slip axis (normalised by the builder).
    pub axis: [f64; 3],
    /// The friction law (its committed state is the joint's initial state).
    pub law: Box<dyn FrictionLaw>,
    /// Physical tangential (presliding) stiffness of the stuck interface (N/m); `None` for
    /// a rigid anchor.
    pub tangential_stiffness: Option<f64>,
    /// Residual slip at the start (m): the stuck anchor's initial target. A non-zero value
    /// is an assembly misfit that the first steps close against the structure.
    pub initial_slip: f64,
    /// Lateral coupling.
    pub lateral: Lateral,
}

impl FrictionJointModel {
    /// A friction joint between `pin` and `slider` slipping along `axis` (normalised by the
    /// builder), rigidly anchored while stuck, laterally locked, no residual slip.
    pub fn new(pin: NodeId, slider: NodeId, axis: [f64; 3], law: Box<dyn FrictionLaw>) -> Self {
        Self {
            pin,
            slider,
            axis,
            law,
            tangential_stiffness: None,
            initial_slip: 0.0,
            lateral: Lateral::Locked,
        }
    }

    /// Physical tangential stiffness of the stuck interface (N/m).
    #[must_use]
    pub fn tangential_stiffness(mut self, stiffness: f64) -> Self {
        self.tangential_stiffness = Some(stiffness);
        self
    }

    /// Residual slip at the start (m).
    #[must_use]
    pub fn initial_slip(mut self, slip: f64) -> Self {
        self.initial_slip = slip;
        self
    }

    /// Lateral coupling across the slip axis.
    #[must_use]
    pub fn lateral(mut self, lateral: Lateral) -> Self {
        self.lateral = lateral;
        self
    }
}
