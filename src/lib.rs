//! # thermal-creak
//!
//! Thermal creak — stick-slip release of thermally stored strain energy at the friction
//! joints of space structures — simulated three ways that share one model of the joint:
//!
//! * [`rom`]: the classic reduced-order creak elements (static and dynamic, alone or
//!   coupled to SDOF / MDOF structures), integrated exactly with located stick/slip events;
//! * the truss [`Structure`](crate::structure) read from URDF with a `creak:` extension,
//!   with linear statics, modes and reduction of a joint to a creak element;
//! * a rapier3d-f64 scene in which the friction joints stick and slip inside the solver.
//!
//! All three drive their joints through the same [`friction::FrictionLaw`] (trial/commit)
//! and the same [`load`] histories. Units are SI throughout; every physical quantity is f64.

#![warn(missing_docs)]

pub mod catalog;
pub mod driver;
pub mod fe;
pub mod friction;
pub mod generate;
pub mod instruments;
pub mod limits;
pub mod load;
#[cfg(feature = "plot")]
pub mod plot;
pub mod reduce;
#[cfg(feature = "report")]
pub mod report;
pub mod rom;
pub mod rundir;
pub mod scenario;
pub mod scene;
pub mod signal;
pub mod structure;
pub mod sweep;
pub mod thermal;
pub mod urdf;
