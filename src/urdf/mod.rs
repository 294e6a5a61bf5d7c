//! URDF loader for trusses: standard URDF for the geometry and assembly tree, plus the
//! `creak:` extension namespace ([`NAMESPACE`]) for the physics. See
//! `docs/urdf-extension.md` for the dialect and a complete example.
//!
//! Split as MuJoCo splits its XML reader: [`Limits`] are checked on the raw text and the
//! roxmltree document (`limits.rs`); attribute helpers (`attrs.rs`, `source.rs`: positions
//! computed only for the error reported); the tree and kinematics pass (`tree.rs`, with
//! the standard URDF data in `standard.rs` and urdf-rs checking the rest of the standard
//! part on a reduced document in `urdf_check.rs`); one reader per `creak:` element
//! (`elements/`); the compile step into the
//! [`StructureBuilder`](crate::structure::StructureBuilder), which alone checks ranges
//! and the structure as a whole, its errors placed back on the element and attribute
//! (`compile.rs`).
//!
//! Mapping to the pin-jointed [`Structure`](crate::structure::Structure):
//! * a link with `<creak:member>` is an axial member, with `<creak:cable>` a cable; its
//!   two ends are the node links it is joined to (by URDF joints, either direction, or by
//!   `<creak:closure>` where the tree cannot reach);
//! * every other link is a node at its frame origin (`<creak:fitting>` gives its mass);
//! * a prismatic joint carrying `<creak:friction>` joins two node links (parent = pin,
//!   child = slider); its axis (in the joint frame) is the slip axis;
//! * `<creak:structure>` gives T_ref and the boundary kind; `<creak:support>` fixes DOFs
//!   or adds suspension springs.

mod attrs;
mod compile;
mod elements;
mod error;
mod limits;
mod loader;
mod source;
mod standard;
mod tree;
mod urdf_check;

pub use error::{LoadError, LoadErrorKind, MAX_ECHO_CHARS};
pub use limits::Limits;
pub use loader::{load_file, load_str, load_str_unchecked, Loader};

/// The extension namespace URI (version 1) read by this loader.
pub const NAMESPACE: &str = "https://thermal-creak.dev/urdf/1";

/// Prefix shared by every version of the extension namespace.
pub const NAMESPACE_PREFIX: &str = "https://thermal-creak.dev/urdf/";
