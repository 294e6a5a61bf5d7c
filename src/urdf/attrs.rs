//! Attribute helpers: presence, syntax (numbers, vectors, integers) and the ranges of the
//! file-only inputs (ratios, coefficients, diameters) that the builder never sees.
//! Ranges of the structure's own quantities are checked by the builder.

use std::str::FromStr;

use roxmltree::Node as XNode;

use super::source::{qualified, Source, R};
use super::{LoadError, LoadErrorKind};

impl Source<'_, '_> {
    /// Reject attributes outside `allowed` on a creak element.
    pub fn check_attrs(&self, n: XNode<'_, '_>, allowed: &[&str]) -> R<()> {
        for a in n.attributes() {
            if a.namespace().is_some() || !allowed.contains(&a.name()) {
                return Err(self.at(
                    a.range().start,
                    LoadErrorKind::UnknownAttribute {
                        element: n.tag_name().name().to_string(),
                        attribute: a.name().to_string(),
                        allowed: allowed.join(", "),
                    },
                ));
            }
        }
        Ok(())
    }

    /// A missing required attribute of `n`.
    pub fn missing(&self, n: XNode<'_, '_>, attribute: &str) -> LoadError {
        self.node_err(
            n,
            LoadErrorKind::MissingAttribute {
                element: qualified(n),
                attribute: attribute.to_string(),
            },
        )
    }

    /// Two attributes that exclude each other, or a missing companion.
    pub fn conflict(&self, n: XNode<'_, '_>, message: impl Into<String>) -> LoadError {
        self.node_err(
            n,
            LoadErrorKind::Conflict {
                element: n.tag_name().name().into(),
                message: message.into(),
            },
        )
    }

    /// A value that does not parse.
    pub fn invalid(&self, n: XNode<'_, '_>, name: &str, expected: &'static str) -> LoadError {
        self.attr_err(
            n,
            name,
            LoadErrorKind::InvalidValue {
                attribute: name.to_string(),
                value: n.attribute(name).unwrap_or_default().to_string(),
                expected,
            },
        )
    }

    /// Name `name` (attribute `attr` of `n`) already defined by element `first`.
    pub fn duplicate(
        &self,
        n: XNode<'_, '_>,
        attr: &str,
        what: &'static str,
        name: &str,
        first: XNode<'_, '_>,
    ) -> LoadError {
        let kind = LoadErrorKind::Duplicate {
            what,
            name: name.to_string(),
            first_line: self.line(first),
        };
        self.attr_err(n, attr, kind)
    }

    /// A reference to no known item.
    pub fn unknown_ref(
        &self,
        n: XNode<'_, '_>,
        attribute: &str,
        what: &'static str,
        name: &str,
    ) -> LoadError {
        self.attr_err(
            n,
            attribute,
            LoadErrorKind::UnknownReference {
                attribute: attribute.to_string(),
                what,
                name: name.to_string(),
            },
        )
    }

    /// A required name (robot, link, joint, closure id, sensor) within the length limit.
    pub fn name<'n>(&self, n: XNode<'n, '_>, attr: &str) -> R<&'n str> {
        let name = self.req_str(n, attr)?;
        if name.len() > self.limits.max_name_bytes {
            return Err(self.attr_err(
                n,
                attr,
                LoadErrorKind::Limit {
                    what: "name length, bytes",
                    limit: self.limits.max_name_bytes,
                },
            ));
        }
        Ok(name)
    }

    /// A required attribute's text.
    pub fn req_str<'n>(&self, n: XNode<'n, '_>, name: &str) -> R<&'n str> {
        n.attribute(name).ok_or_else(|| self.missing(n, name))
    }

    /// An optional value parsed with `FromStr` (surrounding blanks ignored).
    pub fn opt_parse<T: FromStr>(
        &self,
        n: XNode<'_, '_>,
        name: &str,
        expected: &'static str,
    ) -> R<Option<T>> {
        n.attribute(name)
            .map(|t| {
                t.trim()
                    .parse::<T>()
                    .map_err(|_| self.invalid(n, name, expected))
            })
            .transpose()
    }

    /// An optional finite number.
    pub fn opt_f64(&self, n: XNode<'_, '_>, name: &str) -> R<Option<f64>> {
        match self.opt_parse::<f64>(n, name, "a finite number")? {
            Some(v) if !v.is_finite() => Err(self.invalid(n, name, "a finite number")),
            v => Ok(v),
        }
    }

    /// A required finite number.
    pub fn req_f64(&self, n: XNode<'_, '_>, name: &str) -> R<f64> {
        self.opt_f64(n, name)?.ok_or_else(|| self.missing(n, name))
    }

    /// `N` blank-separated finite numbers.
    pub fn opt_array<const N: usize>(
        &self,
        n: XNode<'_, '_>,
        name: &str,
        expected: &'static str,
    ) -> R<Option<[f64; N]>> {
        let Some(t) = n.attribute(name) else {
            return Ok(None);
        };
        let v: Vec<f64> = t
            .split_whitespace()
            .map(str::parse::<f64>)
            .collect::<Result<_, _>>()
            .unwrap_or_default();
        match <[f64; N]>::try_from(v) {
            Ok(a) if a.iter().all(|x| x.is_finite()) => Ok(Some(a)),
            _ => Err(self.invalid(n, name, expected)),
        }
    }

    /// `v` if `ok`, else a non-physical-value error at attribute `name` of `n`.
    pub fn check_range(
        &self,
        n: XNode<'_, '_>,
        item: &str,
        name: &str,
        v: f64,
        ok: bool,
        range: &'static str,
    ) -> R<f64> {
        if ok {
            Ok(v)
        } else {
            Err(self.attr_err(
                n,
                name,
                LoadErrorKind::NonPhysical {
                    item: item.to_string(),
                    attribute: name.to_string(),
                    value: v,
                    range,
                },
            ))
        }
    }

    /// An optional positive number (for inputs the builder does not see).
    pub fn opt_positive(
        &self,
        n: XNode<'_, '_>,
        item: &str,
        name: &str,
        range: &'static str,
    ) -> R<Option<f64>> {
        match self.opt_f64(n, name)? {
            None => Ok(None),
            Some(v) => self.check_range(n, item, name, v, v > 0.0, range).map(Some),
        }
    }
}
