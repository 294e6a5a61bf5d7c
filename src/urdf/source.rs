//! The document being read and the positions of its errors.
//!
//! Items keep their roxmltree nodes (byte ranges); a byte offset becomes a line:column
//! only for the error being reported (`text_pos_at` scans the text up to the offset).

use roxmltree::{Document, Node as XNode};

use super::{Limits, LoadError, LoadErrorKind, NAMESPACE};

/// A load result.
pub(super) type R<T> = Result<T, LoadError>;

/// The file name and the parsed document.
pub(super) struct Source<'a, 'input> {
    /// The file (or `<string>`), as shown in errors.
    pub file: &'a str,
    /// The parsed document.
    pub doc: &'a Document<'input>,
    /// The input limits.
    pub limits: Limits,
}

impl Source<'_, '_> {
    /// An error at a byte offset of the text (echoed input clipped).
    pub fn at(&self, pos: usize, kind: LoadErrorKind) -> LoadError {
        let p = self.doc.text_pos_at(pos);
        LoadError {
            file: self.file.to_string(),
            line: p.row,
            column: p.col,
            kind: kind.clipped(),
        }
    }

    /// An error at the start of an element.
    pub fn node_err(&self, n: XNode<'_, '_>, kind: LoadErrorKind) -> LoadError {
        self.at(n.range().start, kind)
    }

    /// An error at the value of attribute `name` (else at the element).
    pub fn attr_err(&self, n: XNode<'_, '_>, name: &str, kind: LoadErrorKind) -> LoadError {
        self.at(attr_pos(n, name), kind)
    }

    /// The line of an element.
    pub fn line(&self, n: XNode<'_, '_>) -> u32 {
        self.doc.text_pos_at(n.range().start).row
    }
}

/// 1-based line and column (in characters) of byte offset `pos` of `text`, as roxmltree
/// counts them.
pub(super) fn text_pos(text: &str, pos: usize) -> (u32, u32) {
    let mut end = pos.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let column = before.chars().rev().take_while(|&c| c != '\n').count() + 1;
    (
        u32::try_from(line).unwrap_or(u32::MAX),
        u32::try_from(column).unwrap_or(u32::MAX),
    )
}

/// Byte offset of the value of attribute `name` (no namespace), else of the element.
pub(super) fn attr_pos(n: XNode<'_, '_>, name: &str) -> usize {
    n.attributes()
        .find(|a| a.name() == name && a.namespace().is_none())
        .map(|a| a.range_value().start)
        .unwrap_or(n.range().start)
}

/// `creak:name` for extension elements, `name` for URDF ones.
pub(super) fn qualified(n: XNode<'_, '_>) -> String {
    if n.tag_name().namespace() == Some(NAMESPACE) {
        format!("creak:{}", n.tag_name().name())
    } else {
        n.tag_name().name().to_string()
    }
}

/// An element of the extension namespace.
pub(super) fn is_creak(n: &XNode<'_, '_>) -> bool {
    n.is_element() && n.tag_name().namespace() == Some(NAMESPACE)
}

/// A URDF element (no namespace) named `name`.
pub(super) fn is_urdf(n: &XNode<'_, '_>, name: &str) -> bool {
    n.is_element() && n.tag_name().namespace().is_none() && n.tag_name().name() == name
}
