//! The standard part checked by urdf-rs, on a reduced document.
//!
//! urdf-rs (an XML tree, a re-serialised copy, then serde) reads well under 1 MB/s, and
//! the truss data it would see again (names, origins, axes, the `creak:` elements) is
//! read with positions by the loader itself. It is given `<robot ...>` with each link's
//! standard children (`<inertial>`, `<visual>`, `<collision>`), each joint that has more
//! than `origin`/`axis`/`parent`/`child` (a `<limit>`, `<dynamics>`, ...), and the
//! materials: everything urdf-rs checks that the loader does not.
//!
//! urdf-rs reports no position. On an error it is re-run on parts of that document:
//! halves of the units until one fails alone, then the unit with one descendant removed
//! at a time, going down while a removal makes it pass. Within the element found, an
//! attribute whose value the message quotes (`[...]`, `(...)`, `` `...` ``), or whose
//! replacement by plain numbers makes it pass, is the position; else the element.

use std::ops::Range;

use roxmltree::Node as XNode;

use super::source::{is_urdf, Source, R};
use super::LoadErrorKind;

/// One element of the reduced document: an element of `<robot>` and its children kept.
struct Unit<'a, 'i> {
    x: XNode<'a, 'i>,
    children: Vec<XNode<'a, 'i>>,
    /// The whole element (a material) rather than its start tag and `children`.
    whole: bool,
}

struct Reduced<'t, 'a, 'i> {
    text: &'t str,
    head: &'t str,
    units: Vec<Unit<'a, 'i>>,
}

/// The children of a joint the loader reads itself.
const JOINT_OWN: &[&str] = &["origin", "axis", "parent", "child"];

impl<'a, 'i> Reduced<'_, 'a, 'i> {
    /// The start tag of an element that has children.
    fn start_tag(&self, n: XNode<'_, '_>) -> &str {
        let end = n.first_child().map_or(n.range().end, |c| c.range().start);
        &self.text[n.range().start..end]
    }

    /// A unit's text with one edit: a byte range of the text cut out or replaced.
    fn unit_text(&self, u: &Unit<'_, '_>, edit: Option<(Range<usize>, &str)>) -> String {
        let start = u.x.range().start;
        let mut pieces: Vec<Range<usize>> = Vec::with_capacity(u.children.len() + 1);
        if u.whole {
            pieces.push(u.x.range());
        } else {
            pieces.push(start..start + self.start_tag(u.x).len());
            pieces.extend(u.children.iter().map(|c| c.range()));
        }
        let mut out = String::new();
        for r in pieces {
            match &edit {
                Some((e, with)) if e.start >= r.start && e.end <= r.end => {
                    out.push_str(&self.text[r.start..e.start]);
                    out.push_str(with);
                    out.push_str(&self.text[e.end..r.end]);
                }
                _ => out.push_str(&self.text[r]),
            }
        }
        if !u.whole {
            out.push_str("</");
            out.push_str(u.x.tag_name().name());
            out.push('>');
        }
        out
    }

    /// Does urdf-rs reject the document made of `body`?
    fn fails(&self, body: &str) -> Option<String> {
        let doc = format!("{}{}</robot>", self.head, body);
        urdf_rs::read_from_string(&doc).err().map(|e| e.to_string())
    }

    fn fails_units(&self, units: &[Unit<'_, '_>]) -> Option<String> {
        self.fails(
            &units
                .iter()
                .map(|u| self.unit_text(u, None))
                .collect::<String>(),
        )
    }
}

/// Check the standard part with urdf-rs; its error is placed on the element at fault.
pub(super) fn check<'a, 'i>(src: &Source<'_, '_>, robot: XNode<'a, 'i>, text: &str) -> R<()> {
    let Some(first) = robot.first_child() else {
        return Ok(());
    };
    let mut units = Vec::new();
    // A unit whose text (apart from the element's name) repeats an earlier one gets the
    // same verdict: only the first is given to urdf-rs (generated trusses repeat the same
    // <visual> and <collision> on every member of a kind).
    let mut seen = std::collections::HashSet::new();
    let mut push = |unit: Unit<'a, 'i>| {
        if seen.insert(unit_key(text, &unit)) {
            units.push(unit);
        }
    };
    for x in robot.children() {
        let std_children = || x.children().filter(|c| is_standard(c)).collect::<Vec<_>>();
        if is_urdf(&x, "link") {
            let children = std_children();
            if !children.is_empty() {
                push(Unit {
                    x,
                    children,
                    whole: false,
                });
            }
        } else if is_urdf(&x, "joint") {
            let children = std_children();
            if children
                .iter()
                .any(|c| !JOINT_OWN.contains(&c.tag_name().name()))
            {
                push(Unit {
                    x,
                    children,
                    whole: false,
                });
            }
        } else if is_urdf(&x, "material") {
            push(Unit {
                x,
                children: Vec::new(),
                whole: true,
            });
        }
    }
    let reduced = Reduced {
        text,
        head: &text[robot.range().start..first.range().start],
        units,
    };
    let Some(message) = reduced.fails_units(&reduced.units) else {
        return Ok(());
    };
    Err(locate(src, robot, &reduced, &message))
}

/// What decides a unit's verdict: its element's tag and attributes other than `name`,
/// and the text of the children (or the whole element) it is given with.
fn unit_key(text: &str, u: &Unit<'_, '_>) -> String {
    if u.whole {
        return text[u.x.range()].to_string();
    }
    let mut key = String::from(u.x.tag_name().name());
    for a in u.x.attributes().filter(|a| a.name() != "name") {
        key.push('\u{0}');
        key.push_str(a.name());
        key.push('=');
        key.push_str(a.value());
    }
    for c in &u.children {
        key.push('\u{1}');
        key.push_str(&text[c.range()]);
    }
    key
}

/// A standard (non-namespaced) element.
fn is_standard(n: &XNode<'_, '_>) -> bool {
    n.is_element() && n.tag_name().namespace().is_none()
}

fn locate(
    src: &Source<'_, '_>,
    robot: XNode<'_, '_>,
    reduced: &Reduced<'_, '_, '_>,
    message: &str,
) -> super::LoadError {
    let kind = LoadErrorKind::Urdf(message.to_string());
    let Some(unit) = failing_unit(reduced) else {
        return src.node_err(robot, kind);
    };
    let at = failing_descendant(reduced, unit);
    match quoted_attribute(at, message).or_else(|| replaced_attribute(reduced, unit, at)) {
        Some(pos) => src.at(pos, kind),
        None => src.node_err(at, kind),
    }
}

/// The one unit urdf-rs rejects alone, by halving.
fn failing_unit<'r, 'a, 'i>(reduced: &'r Reduced<'_, 'a, 'i>) -> Option<&'r Unit<'a, 'i>> {
    let units = &reduced.units;
    let (mut lo, mut hi) = (0, units.len());
    while hi - lo > 1 {
        let mid = (lo + hi) / 2;
        if reduced.fails_units(&units[lo..mid]).is_some() {
            hi = mid;
        } else if reduced.fails_units(&units[mid..hi]).is_some() {
            lo = mid;
        } else {
            return None;
        }
    }
    units
        .get(lo)
        .filter(|u| reduced.fails(&reduced.unit_text(u, None)).is_some())
}

/// Going down from the unit's element: the deepest element whose removal makes the unit
/// pass (the unit's element when no removal does).
fn failing_descendant<'a, 'i>(reduced: &Reduced<'_, 'a, 'i>, unit: &Unit<'a, 'i>) -> XNode<'a, 'i> {
    let mut at = unit.x;
    let top_level: Vec<XNode<'a, 'i>> = if unit.whole {
        unit.x.children().filter(is_standard).collect()
    } else {
        unit.children.clone()
    };
    let mut candidates = top_level;
    'down: loop {
        for c in candidates {
            if reduced
                .fails(&reduced.unit_text(unit, Some((c.range(), ""))))
                .is_none()
            {
                at = c;
                candidates = c.children().filter(is_standard).collect();
                continue 'down;
            }
        }
        return at;
    }
}

/// The byte offset of an attribute value of `n` (or of its descendants) that `message`
/// quotes.
fn quoted_attribute(n: XNode<'_, '_>, message: &str) -> Option<usize> {
    let quoted = quotes(message);
    n.descendants()
        .filter(|d| d.is_element())
        .flat_map(|d| d.attributes())
        .find(|a| {
            let v = a.value().trim();
            !v.is_empty() && quoted.iter().any(|q| q.trim() == v)
        })
        .map(|a| a.range_value().start)
}

/// The byte offset of an attribute value of `at` (or of its descendants) whose
/// replacement by one to four plain numbers makes the unit pass.
fn replaced_attribute(
    reduced: &Reduced<'_, '_, '_>,
    unit: &Unit<'_, '_>,
    at: XNode<'_, '_>,
) -> Option<usize> {
    at.descendants()
        .filter(|d| d.is_element())
        .flat_map(|d| d.attributes())
        .find(|a| {
            ["1", "1 1", "1 1 1", "1 1 1 1"].iter().any(|v| {
                let with = reduced.unit_text(unit, Some((a.range_value(), v)));
                reduced.fails(&with).is_none()
            })
        })
        .map(|a| a.range_value().start)
}

/// The pieces of `message` between `[` `]`, `(` `)` and backticks.
fn quotes(message: &str) -> Vec<&str> {
    let mut out = Vec::new();
    for (open, close) in [('[', ']'), ('(', ')'), ('`', '`')] {
        let mut rest = message;
        while let Some(i) = rest.find(open) {
            let after = &rest[i + open.len_utf8()..];
            let Some(j) = after.find(close) else { break };
            out.push(&after[..j]);
            rest = &after[j + close.len_utf8()..];
        }
    }
    out
}
