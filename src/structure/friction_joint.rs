//! Friction joints: a slip DOF between two nodes, rigidly coupled in the other directions.

use nalgebra::{Unit, Vector3};

use super::{MemberId, NodeId};
use crate::friction::{FrictionError, FrictionLaw, LawSpec, NormalLoad};

/// What slips at a friction joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum SlipKind {
    /// A translation along the joint axis (a slider, a bolted lap joint); limits in N.
    #[default]
    Axial,
    /// A rotation about the joint axis (a pin in a clevis); translations locked, the other
    /// two rotations held by the clevis; limits in N m.
    Pin,
    /// Three rotations (a ball in a spherical socket); translations locked; the limit is on
    /// the magnitude of the moment vector (isotropic); limits in N m.
    Ball,
}

impl SlipKind {
    /// `true` for a seat (the slip is a rotation: [`SlipKind::Pin`], [`SlipKind::Ball`]).
    pub fn is_rotation(self) -> bool {
        !matches!(self, SlipKind::Axial)
    }

    /// The normal load through a joint of this kind from the axial forces `n` (tension
    /// positive, N) of the members that press on it, each with its unit vector pointing
    /// away from the joint: a ball's is their compression `-sum n`; a pin's (and an axial
    /// joint's clamp) the magnitude of their resultant `|sum n e|`. The one rule `fe`, the
    /// scene's seats and the multi-rate driver's linear model read the normal load by.
    pub fn normal_load(self, forces: impl IntoIterator<Item = (f64, [f64; 3])>) -> f64 {
        let mut compression = 0.0;
        let mut resultant = Vector3::zeros();
        for (n, e) in forces {
            compression -= n;
            resultant += Vector3::from(e) * n;
        }
        match self {
            SlipKind::Ball => compression,
            _ => resultant.norm(),
        }
    }

    /// The kind's name as written in files (`axial`, `pin`, `ball`).
    pub fn name(self) -> &'static str {
        match self {
            SlipKind::Axial => "axial",
            SlipKind::Pin => "pin",
            SlipKind::Ball => "ball",
        }
    }
}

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
    /// What slips: a translation along `axis` (axial) or a rotation (a seat: a pin about
    /// `axis`, a ball about any axis).
    pub kind: SlipKind,
    /// Static friction limit Fs, N (a seat: moment Ms, N m; > 0). For a load-dependent
    /// joint (`normal_load`), the limit with no load through the joint (the preload's,
    /// possibly 0): the current limit is [`FrictionJoint::static_limit_at`].
    pub static_force: f64,
    /// Kinetic friction limit Fk, N (a seat: N m; 0 < Fk <= Fs). Load-dependent: as
    /// `static_force`.
    pub kinetic_force: f64,
    /// Limits proportional to the normal load through the joint (`mu N_eff r`), `None` for
    /// fixed limits. The normal load of a ball seat is the compression of its slipping
    /// members (tension lifts the ball); that of a pin the magnitude of the force they
    /// carry through it.
    pub normal_load: Option<NormalLoad>,
    /// Optional tangential (pre-slip) stiffness of the interface, N/m (a seat: N m/rad).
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
    /// The friction ratio fk = Fk / Fs (`mu_k / mu_s` for a load-dependent joint).
    pub fn friction_ratio(&self) -> f64 {
        match self.normal_load {
            Some(n) => n.mu_kinetic / n.mu_static,
            None => self.kinetic_force / self.static_force,
        }
    }

    /// The static limit at normal load `normal` (N, compressive positive); the fixed limit
    /// when the joint is not load-dependent.
    pub fn static_limit_at(&self, normal: f64) -> f64 {
        self.normal_load
            .map_or(self.static_force, |n| n.static_limit(normal))
    }

    /// The kinetic limit at normal load `normal`.
    pub fn kinetic_limit_at(&self, normal: f64) -> f64 {
        self.normal_load
            .map_or(self.kinetic_force, |n| n.kinetic_limit(normal))
    }

    /// The normal load through the joint from the axial forces (tension positive, N) of
    /// its slipping members and their unit vectors pointing away from the slider: a ball's
    /// is the members' compression `-sum N_i`; a pin's (and a slider's) the magnitude of
    /// the resultant `|sum N_i e_i|` they carry through it.
    pub fn normal_from_members(&self, forces: &[(f64, Vector3<f64>)]) -> f64 {
        self.kind
            .normal_load(forces.iter().map(|(n, e)| (*n, [e.x, e.y, e.z])))
    }

    /// The joint's friction law, in its virgin state.
    pub fn friction_law(&self) -> Result<Box<dyn FrictionLaw>, FrictionError> {
        self.law.build(self.static_force, self.kinetic_force)
    }
}
