//! Input limits of runs and run files (the URDF loader has its own,
//! [`crate::urdf::Limits`]). Each is checked before the work it bounds starts, and a
//! value beyond it is bad input (exit status 2 on the command line), never a hang or an
//! allocation failure. `docs/run-files.md` ("Limits") lists them.

use std::io::Read;
use std::path::Path;

/// Largest load, environment or table file read (bytes; a file is read up to one byte
/// past it, so `/dev/zero` stops there).
pub const MAX_RUN_FILE_BYTES: usize = 16 << 20;

/// Most dynamic steps a run may take (`t_end / dt` for the fixed-step driver).
pub const MAX_DYNAMIC_STEPS: f64 = 1e9;

/// Most quasi-static scan steps of the multi-rate driver (`t_end / scan_dt`).
pub const MAX_SCAN_STEPS: f64 = 1e8;

/// Most rows a run's `histories.csv` may get (`t_end / (dt * sample_every)` for the
/// fixed-step driver): about 1 GB of CSV for a small structure. A longer record takes a
/// larger `--sample-every`.
pub const MAX_HISTORY_ROWS: f64 = 1e7;

/// Most steps of the lumped thermal solver (`t_end / solver.dt`).
pub const MAX_THERMAL_STEPS: f64 = 1e7;

/// Most node temperatures the thermal solution stores (steps times nodes; 8 bytes each).
pub const MAX_THERMAL_VALUES: f64 = 1e8;

/// Most breakpoints (kinks, jumps) of the temperature histories inside one run: the
/// drivers and the thermal solver stop on each.
pub const MAX_BREAKPOINTS: usize = 1_000_000;

/// Why [`read_text`] failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TextError {
    /// The file could not be opened or read.
    Io(String),
    /// The file is larger than the limit (bytes).
    TooBig(usize),
    /// The text is not UTF-8: the first invalid byte's 1-based line and column (in
    /// characters) and byte offset.
    Utf8 {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// Byte offset.
        offset: usize,
    },
}

impl std::fmt::Display for TextError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TextError::Io(m) => f.write_str(m),
            TextError::TooBig(max) => write!(f, "larger than the limit of {max} bytes"),
            TextError::Utf8 { offset, .. } => {
                write!(f, "not UTF-8 text (invalid byte at offset {offset})")
            }
        }
    }
}

/// Read at most `max` bytes of `path` as UTF-8 text.
pub fn read_text(path: &Path, max: usize) -> Result<String, TextError> {
    let io = |e: std::io::Error| TextError::Io(e.to_string());
    let f = std::fs::File::open(path).map_err(io)?;
    if let Ok(meta) = f.metadata() {
        if meta.is_file() && meta.len() > max as u64 {
            return Err(TextError::TooBig(max));
        }
    }
    let mut bytes = Vec::new();
    f.take(max as u64 + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() > max {
        return Err(TextError::TooBig(max));
    }
    String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let prefix = std::str::from_utf8(&e.as_bytes()[..offset]).unwrap_or_default();
        let (line, column) = line_col(prefix, offset);
        TextError::Utf8 {
            line,
            column,
            offset,
        }
    })
}

/// 1-based line and column (in characters) of byte `offset` of `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |p| p + 1);
    (line, before[start..].chars().count() + 1)
}

/// 1-based line and column of a TOML key or table named by a dotted path (`initial`,
/// `solver.scheme`, `heaters[1].target`: the second `[[heaters]]`), for errors found
/// after parsing; `(0, 0)` when the text does not spell it as `[table]` and `key = ...`
/// lines (e.g. a dotted or inline-table key).
pub fn key_position(text: &str, dotted: &str) -> (usize, usize) {
    let mut parts = dotted.splitn(3, '.');
    let first = parts.next().unwrap_or("");
    let key = parts.next();
    let (table, index) = match first.split_once('[') {
        Some((name, rest)) => (name, rest.trim_end_matches(']').parse::<usize>().ok()),
        None => (first, None),
    };
    let mut current: Option<&str> = None;
    let mut seen = 0usize;
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let start = offset;
        offset += line.len();
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        if let Some(header) = trimmed.strip_prefix('[') {
            let name = header
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            current = Some(name);
            if name == table {
                if key.is_none() && index.is_none_or(|i| i == seen) {
                    return line_col(text, start + indent);
                }
                seen += 1;
            }
            continue;
        }
        let (want_table, want_key) = match key {
            Some(k) => (Some(table), k),
            None => (None, table),
        };
        let in_table = match want_table {
            None => current.is_none(),
            Some(t) => current == Some(t) && index.is_none_or(|i| i + 1 == seen),
        };
        if in_table {
            if let Some(rest) = trimmed.strip_prefix(want_key) {
                if rest.trim_start().starts_with('=') {
                    return line_col(text, start + indent);
                }
            }
        }
    }
    (0, 0)
}

/// `s` cut to at most `max` characters, with `... (N bytes)` when cut: what messages echo
/// of the input.
pub fn echo(s: &str, max: usize) -> String {
    match s.char_indices().nth(max) {
        Some((i, _)) => format!("{}... ({} bytes)", &s[..i], s.len()),
        None => s.to_string(),
    }
}

/// A count `value` implied by the inputs (steps, rows) within `max`, finite.
pub fn within(value: f64, max: f64) -> bool {
    value.is_finite() && value <= max
}
