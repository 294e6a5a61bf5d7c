//! Errors loading a URDF structure file, with file, line and column.

use crate::structure::StructureError;

/// A load failure at a position in a file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}:{column}: {kind}")]
pub struct LoadError {
    /// The file (or `<string>`).
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based column.
    pub column: u32,
    /// What went wrong.
    pub kind: LoadErrorKind,
}

/// Longest piece of the input (a name, a value) echoed in a message, in characters.
pub const MAX_ECHO_CHARS: usize = 200;

/// `s` cut to [`MAX_ECHO_CHARS`] characters, with its full size when cut.
pub(super) fn clip(s: &str) -> String {
    match s.char_indices().nth(MAX_ECHO_CHARS) {
        None => s.to_string(),
        Some((end, _)) => format!("{}... ({} bytes)", &s[..end], s.len()),
    }
}

/// The kinds of load failure. Messages echo at most [`MAX_ECHO_CHARS`] characters of
/// any piece of input.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LoadErrorKind {
    /// The file could not be read.
    #[error("cannot read the file: {0}")]
    Io(String),
    /// The text is not UTF-8.
    #[error("the file is not valid UTF-8 (invalid byte at offset {offset})")]
    Utf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// An input limit exceeded (see [`Limits`](super::Limits)).
    #[error("input limit: {what} exceeds {limit}")]
    Limit {
        /// What is limited (`file size, bytes`, `nesting depth`, ...).
        what: &'static str,
        /// The limit.
        limit: usize,
    },
    /// Not well-formed XML.
    #[error("malformed XML: {0}")]
    Xml(String),
    /// The standard URDF part was rejected by urdf-rs.
    #[error("invalid URDF: {0}")]
    Urdf(String),
    /// A name that refers to no link (or joint).
    #[error("`{attribute}` refers to unknown {what} `{name}`")]
    UnknownReference {
        /// The attribute holding the reference.
        attribute: String,
        /// `link` or `joint`.
        what: &'static str,
        /// The unknown name.
        name: String,
    },
    /// A required attribute is missing.
    #[error("<{element}> is missing required attribute `{attribute}`")]
    MissingAttribute {
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
    },
    /// A value that does not parse.
    #[error("`{attribute}` = \"{value}\" is not {expected}")]
    InvalidValue {
        /// The attribute.
        attribute: String,
        /// The text.
        value: String,
        /// What was expected.
        expected: &'static str,
    },
    /// A physical value out of range.
    #[error("`{attribute}` = {value:?} of `{item}` is non-physical (allowed: {range})")]
    NonPhysical {
        /// The link or joint.
        item: String,
        /// The attribute.
        attribute: String,
        /// The value.
        value: f64,
        /// The allowed range.
        range: &'static str,
    },
    /// Kinetic friction above static friction.
    #[error("friction joint `{joint}`: kinetic friction {kinetic} N exceeds static friction {static_force} N")]
    KineticExceedsStatic {
        /// The joint.
        joint: String,
        /// Fk, N.
        kinetic: f64,
        /// Fs, N.
        static_force: f64,
    },
    /// A repeated name.
    #[error("duplicate {what} name `{name}` (first defined at line {first_line})")]
    Duplicate {
        /// `link`, `joint`, `closure`, ...
        what: &'static str,
        /// The name.
        name: String,
        /// Where it was first defined.
        first_line: u32,
    },
    /// An element of the `creak:` namespace that does not exist or is misplaced.
    #[error("unexpected element <creak:{name}> {context}")]
    UnexpectedElement {
        /// Its local name.
        name: String,
        /// Where it was found / what is allowed.
        context: String,
    },
    /// An attribute a `creak:` element does not have.
    #[error("<creak:{element}> has no attribute `{attribute}` (allowed: {allowed})")]
    UnknownAttribute {
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
        /// The allowed attributes.
        allowed: String,
    },
    /// Two alternative attributes both given, or neither.
    #[error("<creak:{element}>: {message}")]
    Conflict {
        /// The element.
        element: String,
        /// What conflicts.
        message: String,
    },
    /// The link/joint graph does not map to a truss.
    #[error("`{item}`: {message}")]
    Topology {
        /// The link or joint.
        item: String,
        /// What is wrong.
        message: String,
    },
    /// A closure whose two frames do not coincide.
    #[error("closure `{id}`: the frames on `{a}` and `{b}` are {distance} m apart")]
    ClosureMismatch {
        /// The closure id.
        id: String,
        /// Link a.
        a: String,
        /// Link b.
        b: String,
        /// Distance between the two points, m.
        distance: f64,
    },
    /// A `creak` namespace of an unsupported version.
    #[error(
        "unsupported extension namespace `{uri}` (this version reads `{}`)",
        super::NAMESPACE
    )]
    UnsupportedNamespace {
        /// The URI found.
        uri: String,
    },
    /// The structure is invalid as a whole (mechanism, disconnected, ...).
    #[error(transparent)]
    Structure(StructureError),
}

impl LoadErrorKind {
    /// The same error with every piece of echoed input cut to [`MAX_ECHO_CHARS`].
    pub(super) fn clipped(self) -> Self {
        use LoadErrorKind as K;
        match self {
            K::Io(m) => K::Io(clip(&m)),
            K::Xml(m) => K::Xml(clip(&m)),
            K::Urdf(m) => K::Urdf(clip(&m)),
            K::UnknownReference {
                attribute,
                what,
                name,
            } => K::UnknownReference {
                attribute: clip(&attribute),
                what,
                name: clip(&name),
            },
            K::MissingAttribute { element, attribute } => K::MissingAttribute {
                element: clip(&element),
                attribute,
            },
            K::InvalidValue {
                attribute,
                value,
                expected,
            } => K::InvalidValue {
                attribute,
                value: clip(&value),
                expected,
            },
            K::NonPhysical {
                item,
                attribute,
                value,
                range,
            } => K::NonPhysical {
                item: clip(&item),
                attribute,
                value,
                range,
            },
            K::Duplicate {
                what,
                name,
                first_line,
            } => K::Duplicate {
                what,
                name: clip(&name),
                first_line,
            },
            K::UnexpectedElement { name, context } => K::UnexpectedElement {
                name: clip(&name),
                context,
            },
            K::UnknownAttribute {
                element,
                attribute,
                allowed,
            } => K::UnknownAttribute {
                element: clip(&element),
                attribute: clip(&attribute),
                allowed,
            },
            K::Topology { item, message } => K::Topology {
                item: clip(&item),
                message,
            },
            K::ClosureMismatch { id, a, b, distance } => K::ClosureMismatch {
                id: clip(&id),
                a: clip(&a),
                b: clip(&b),
                distance,
            },
            K::UnsupportedNamespace { uri } => K::UnsupportedNamespace { uri: clip(&uri) },
            other => other,
        }
    }
}
