//! Where values are in a TOML file (load and environment files): byte ranges of numbers,
//! strings and arrays at a dotted path, found with the `toml` crate's spanned parser.

use std::ops::Range;

use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// A parsed TOML document (borrowing its text).
pub(crate) struct TomlDoc<'i> {
    root: Spanned<DeValue<'i>>,
}

/// What a path points at.
pub(crate) enum Found<'d, 'i> {
    /// Nothing (the last existing prefix is named in messages by the caller).
    Missing,
    /// A value and its byte range.
    Value(&'d DeValue<'i>, Range<usize>),
}

impl<'i> TomlDoc<'i> {
    /// Parse `text`; `Err` is the parser's message (the load-file reader, which ran
    /// first, reports it properly).
    pub(crate) fn parse(text: &'i str) -> Result<Self, String> {
        let table = DeTable::parse(text).map_err(|e| e.to_string())?;
        let span = table.span();
        Ok(Self {
            root: Spanned::new(span, DeValue::Table(table.into_inner())),
        })
    }

    /// The value at `path` (table keys; array indices as decimal segments).
    pub(crate) fn get(&self, path: &[&str]) -> Found<'_, 'i> {
        let mut v = &self.root;
        for seg in path {
            let next = match v.get_ref() {
                DeValue::Table(_) => v.get_ref().get(*seg),
                DeValue::Array(_) => seg.parse::<usize>().ok().and_then(|i| v.get_ref().get(i)),
                _ => None,
            };
            match next {
                Some(n) => v = n,
                None => return Found::Missing,
            }
        }
        Found::Value(v.get_ref(), v.span())
    }

    /// The keys of the table at `path` (empty when it is not a table).
    pub(crate) fn keys(&self, path: &[&str]) -> Vec<String> {
        match self.get(path) {
            Found::Value(DeValue::Table(t), _) => {
                t.keys().map(|k| k.get_ref().to_string()).collect()
            }
            _ => Vec::new(),
        }
    }

    /// The number at `path` and its range.
    pub(crate) fn number(&self, path: &[&str]) -> Result<(Range<usize>, f64), String> {
        match self.get(path) {
            Found::Missing => Err(format!("no `{}`", path.join("."))),
            Found::Value(v, r) => match number_of(v) {
                Some(x) => Ok((r, x)),
                None => Err(format!(
                    "`{}` is a {}, not a number",
                    path.join("."),
                    v.type_str()
                )),
            },
        }
    }

    /// The string at `path` and the range of the whole string token.
    pub(crate) fn string(&self, path: &[&str]) -> Result<(Range<usize>, String), String> {
        match self.get(path) {
            Found::Missing => Err(format!("no `{}`", path.join("."))),
            Found::Value(DeValue::String(s), r) => Ok((r, s.to_string())),
            Found::Value(v, _) => Err(format!(
                "`{}` is a {}, not a string",
                path.join("."),
                v.type_str()
            )),
        }
    }

    /// The array of three numbers at `path` and its range.
    pub(crate) fn vector3(&self, path: &[&str]) -> Result<(Range<usize>, [f64; 3]), String> {
        let bad = || format!("`{}` is not an array of three numbers", path.join("."));
        match self.get(path) {
            Found::Missing => Err(format!("no `{}`", path.join("."))),
            Found::Value(DeValue::Array(a), r) if a.len() == 3 => {
                let mut out = [0.0; 3];
                for (o, v) in out.iter_mut().zip(a.iter()) {
                    *o = number_of(v.get_ref()).ok_or_else(bad)?;
                }
                Ok((r, out))
            }
            Found::Value(..) => Err(bad()),
        }
    }
}

fn number_of(v: &DeValue<'_>) -> Option<f64> {
    match v {
        DeValue::Float(f) => f.as_str().replace('_', "").parse().ok(),
        DeValue::Integer(i) if i.radix() == 10 => i.as_str().replace('_', "").parse().ok(),
        _ => None,
    }
}

/// `value` as a TOML float (shortest text that reads back to the same bits).
pub(crate) fn float_text(value: f64) -> String {
    format!("{value:?}")
}

/// `s` as a TOML basic string.
pub(crate) fn string_text(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "title = \"x\"\n[temperature]\nuniform = \"ramp:rate=10\"\n[run]\ndt = 4e-5\nsubsteps = 4\n[solar]\ndirection = [-0.5, 0, 1_0.0]\n[[heaters]]\npower_w = 7.5\n";

    #[test]
    fn ranges_point_at_the_values() {
        let doc = TomlDoc::parse(TEXT).unwrap();
        let (r, x) = doc.number(&["run", "dt"]).unwrap();
        assert_eq!((&TEXT[r], x), ("4e-5", 4e-5));
        let (r, x) = doc.number(&["run", "substeps"]).unwrap();
        assert_eq!((&TEXT[r], x), ("4", 4.0));
        let (r, s) = doc.string(&["temperature", "uniform"]).unwrap();
        assert_eq!((&TEXT[r], s.as_str()), ("\"ramp:rate=10\"", "ramp:rate=10"));
        let (r, v) = doc.vector3(&["solar", "direction"]).unwrap();
        assert_eq!((&TEXT[r], v), ("[-0.5, 0, 1_0.0]", [-0.5, 0.0, 10.0]));
        let (r, x) = doc.number(&["heaters", "0", "power_w"]).unwrap();
        assert_eq!((&TEXT[r], x), ("7.5", 7.5));
        assert!(doc.number(&["run", "damping_ratio"]).is_err());
        assert!(doc.number(&["title"]).unwrap_err().contains("not a number"));
        assert_eq!(doc.keys(&["run"]), vec!["dt", "substeps"]);
        assert_eq!(float_text(10.0), "10.0");
        for text in ["a\"b", "x'y\"z", "plain"] {
            let doc = format!("k = {}", string_text(text));
            let back: toml::Table = toml::from_str(&doc).unwrap();
            assert_eq!(back["k"].as_str(), Some(text), "{doc}");
        }
    }
}
