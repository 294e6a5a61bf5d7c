//! A truss as a rapier3d-f64 scene whose friction joints stick and slip inside rapier's own
//! solver while the members strain thermally.
//!
//! # Layers
//!
//! * [`SceneModel`] (built with [`SceneModelBuilder`]) is the immutable, backend-facing
//!   description of a structure: point-mass nodes, axial members and cables with thermal
//!   elongation, soft suspension springs and friction joints. It knows nothing about URDF;
//!   an adapter lowers a `Structure` to it.
//! * [`CreakPipeline`] is the plugin for a user's own rapier loop: call
//!   [`CreakPipeline::before_step`] before `PhysicsPipeline::step` (moves the thermal rest
//!   offsets of the members, switches cables slack/taut, sets each friction joint's row for
//!   its stick/slip state) and [`CreakPipeline::after_step`] after it (reads the joint
//!   impulses, runs the shared [`FrictionLaw`](crate::friction::FrictionLaw) trial/commit,
//!   records [`SlipEvent`]s and the [`EnergyLedger`]). Members live in a
//!   [`ThermalMemberSet`], friction joints in a [`CreakJointSet`] (sets with handles, like
//!   rapier's own).
//! * [`CreakWorld`] owns everything (rapier sets, the physics pipeline, the creak pipeline)
//!   built from a [`SceneModel`], with [`CreakWorld::step`].
//!
//! # How the physics maps onto rapier
//!
//! Every free node is one dynamic rigid body with its rotations locked (a point mass);
//! every fixed node is an anchor on one fixed ground body; a partially fixed node (a
//! roller) is a free body with a [`Restraint`]: an impulse joint to the ground locking only
//! its fixed translations. A member is a joint between its
//! two node bodies whose local X axis is the member axis and whose only row is an implicit
//! spring of stiffness `k = E A / L` on that axis (a `ForceBased` position motor for an
//! impulse joint, a per-DOF implicit spring for a multibody joint); its rest offset is
//! moved every step to the free thermal elongation `alpha L dT`. The elastic force is the
//! linearised axial force `k ((x2 - x1) . e - L0 - alpha L dT)`, exactly the small-strain
//! truss model of a linear FE solve.
//!
//! A friction joint is an impulse joint between slider (body 1) and pin (body 2) with its
//! local X axis on the slip axis, lateral translations locked (pin in clevis) or free.
//! While stuck its X row is a *position anchor*: a hard position motor targeting the slip
//! at which the joint stuck, capped at `Fs`, so the solver itself lets go when the holding
//! force reaches `Fs`, and a stuck joint has no creep (the row corrects the position error,
//! not a velocity, so PGS residuals do not accumulate). While slipping the row is a
//! velocity row (target relative velocity zero) capped at `Fk`: the interface carries
//! `Fk` against the slip and the row arrests the slip on its own when the force needed to
//! stop falls below `Fk`. The decision which row to use comes from the joint's
//! [`FrictionLaw`](crate::friction::FrictionLaw), the same code the reduced-order models use.
//!
//! Assembly modes ([`AssemblyMode`]): impulse joints only ([`AssemblyMode::ImpulseOnly`],
//! the default: fastest on real trusses), or a spanning tree of multibody joints rooted at
//! the ground with the loop-closing members and all friction joints as impulse joints
//! ([`AssemblyMode::MultibodyTree`]: exact implicit springs, for small or quasi-static
//! scenes). See `docs/rapier-scene.md` for measurements of both.

pub mod beam_chain;
mod builder;
mod creak_joint;
mod creak_joint_set;
mod energy;
mod error;
mod event_drain;
mod events;
mod frame_assembly;
mod frame_chain;
mod frame_member;
mod friction_joint;
mod handles;
pub(crate) mod linear;
mod lowering;
mod lowering_frames;
mod member;
mod model;
mod node;
mod pipeline;
mod placement;
mod rapier_assembly;
mod rapier_sets;
pub mod reference;
mod relax;
mod seat_joint;
mod seat_joint_set;
mod seat_model;
mod set;
mod solver;
mod supports;
mod thermal_member;
mod thermal_member_set;
mod world;

pub use crate::structure::NodeId;
pub use builder::{SceneModelBuilder, GROUND_SPRING_LENGTH};
pub(crate) use creak_joint::spring_theta;
pub use creak_joint::{CreakJoint, CreakJointBuilder, JointRow};
pub use creak_joint_set::{CreakJointHandle, CreakJointSet};
pub use energy::EnergyLedger;
pub use error::SceneError;
pub use event_drain::{DrainedEvent, EventSource};
pub use events::SlipEvent;
pub use frame_chain::{FrameChain, FrameChainHandle, FrameChainSet};
pub use frame_member::{FrameEndJoint, SceneFrame};
pub use friction_joint::{FrictionJointModel, Lateral};
pub use handles::{NamedHandles, SceneHandles};
pub use linear::LinearTruss;
pub use lowering::{scene_from_structure, scene_from_structure_damped, LoweredScene};
pub use member::{MemberKind, SceneMember};
pub use model::SceneModel;
pub use node::{NodeSupport, SceneNode};
pub use pipeline::CreakPipeline;
pub(crate) use placement::PlacedBody;
pub use seat_joint::{NormalSource, SeatJoint, SeatJointBuilder, SeatKind, SeatRow};
pub use seat_joint_set::{SeatJointHandle, SeatJointSet};
pub use seat_model::{SceneSeat, SeatNormal};
pub use solver::{AssemblyMode, SolverSettings};
pub use supports::{Restraint, Suspension};
pub use thermal_member::{JointRef, ThermalMember, ThermalMemberBuilder};
pub use thermal_member_set::{ThermalMemberHandle, ThermalMemberSet};
pub use world::CreakWorld;
