//! One reader per `creak:` element. Each checks the element's attributes and their
//! syntax, resolves its references, and returns what the compile step hands to the
//! [`StructureBuilder`](crate::structure::StructureBuilder), which checks the ranges.

mod body;
mod closure;
mod fitting;
mod friction;
mod seat;
mod sensor;
mod structure;
mod support;
mod thermal;

pub(super) use body::{body, BodyKind};
pub(super) use closure::closures;
pub(super) use fitting::fitting;
pub(super) use friction::friction;
pub(super) use seat::seat;
pub(super) use sensor::sensor;
pub(super) use structure::{structure, top_level, TopLevel};
pub(super) use support::support;
pub(super) use thermal::thermal;
