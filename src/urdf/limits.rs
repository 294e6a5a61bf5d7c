//! Input limits, checked before the text reaches urdf-rs (which recurses on nesting and
//! holds several copies of the document): file size, markup count, nesting depth, name
//! length. See `docs/urdf-extension.md`, "Input limits".

use roxmltree::Document;

use super::source::{text_pos, Source, R};
use super::{LoadError, LoadErrorKind};

/// The loader's input limits. [`Limits::DEFAULT`] is what [`load_file`](super::load_file)
/// and [`load_str`](super::load_str) use; a [`Loader`](super::Loader) takes others.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest text accepted, bytes (a file is read up to one byte past it).
    pub max_bytes: usize,
    /// Most XML start tags (elements, comments, processing instructions; a `<` inside
    /// a comment counts too).
    pub max_elements: usize,
    /// Deepest element nesting (`<robot>` is at depth 1, a `<link>` at 2).
    pub max_depth: usize,
    /// Longest name (robot, link, joint, closure id, sensor), bytes.
    pub max_name_bytes: usize,
}

impl Limits {
    /// 128 MiB, 4 Mi start tags, depth 64, names of 256 bytes.
    pub const DEFAULT: Limits = Limits {
        max_bytes: 128 << 20,
        max_elements: 4 << 20,
        max_depth: 64,
        max_name_bytes: 256,
    };
}

impl Default for Limits {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A limit error at a position of `text`.
pub(super) fn limit_at(
    file: &str,
    text: &str,
    pos: usize,
    what: &'static str,
    limit: usize,
) -> LoadError {
    let (line, column) = text_pos(text, pos);
    LoadError {
        file: file.to_string(),
        line,
        column,
        kind: LoadErrorKind::Limit { what, limit },
    }
}

/// Size and markup count of the raw text, before it is parsed: the error is placed at
/// the first start tag beyond the limit.
pub(super) fn check_text(text: &str, file: &str, limits: &Limits) -> R<()> {
    if text.len() > limits.max_bytes {
        return Err(limit_at(file, "", 0, "file size, bytes", limits.max_bytes));
    }
    let bytes = text.as_bytes();
    let mut tags = 0usize;
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'<' && bytes.get(i + 1) != Some(&b'/') {
            tags += 1;
            if tags > limits.max_elements {
                let what = "XML start tags";
                return Err(limit_at(file, text, i, what, limits.max_elements));
            }
        }
    }
    Ok(())
}

/// The node limit handed to roxmltree: every text node lies between two tags, so a
/// document within [`Limits::max_elements`] never reaches it.
pub(super) fn nodes_limit(limits: &Limits) -> u32 {
    u32::try_from(limits.max_elements.saturating_mul(2).saturating_add(16)).unwrap_or(u32::MAX)
}

/// Nesting depth of the parsed document, before any recursive reader sees it: an
/// element's ancestors are counted up to one past the limit.
pub(super) fn check_depth(src: &Source<'_, '_>, doc: &Document<'_>) -> R<()> {
    let max = src.limits.max_depth;
    for n in doc.descendants().filter(|n| n.is_element()) {
        // The ancestors include the element and the document root.
        if n.ancestors().take(max + 2).count() > max + 1 {
            let kind = LoadErrorKind::Limit {
                what: "nesting depth",
                limit: max,
            };
            return Err(src.node_err(n, kind));
        }
    }
    Ok(())
}
