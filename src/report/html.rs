//! HTML building blocks shared by the run report and the sweep report: escaping, the
//! page head, inlined PNG figures, number formatting, table rows, collapsible blocks.

use std::fmt::Write as _;

use base64::Engine as _;
use serde_json::Value;

use crate::plot::format_sig;

/// Significant digits of the run report's numbers.
pub const DIGITS: usize = 4;

/// Tables longer than this many rows are collapsed (`<details>`).
pub const COLLAPSE_ROWS: usize = 20;

/// Escape text for HTML.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// The opening of a self-contained HTML page: head, style sheet, `<h1>` title.
pub(crate) fn html_head(title: &str) -> String {
    let t = escape(title);
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{t}</title>\n<style>\
body{{font-family:sans-serif;margin:2em;max-width:1200px}}table{{border-collapse:collapse;margin:1em 0}}\
td,th{{border:1px solid #bbb;padding:3px 8px;text-align:right;font-size:13px}}th{{background:#eee}}\
td.k{{text-align:left}}img{{max-width:100%;border:1px solid #ddd;margin:0.5em 0}}\
details{{margin:0.5em 0}}summary{{cursor:pointer;font-weight:bold}}\
section.event{{border-top:2px solid #ccc;margin-top:1.5em}}p.note{{color:#555;font-size:13px}}</style></head>\n<body>\n<h1>{t}</h1>\n"
    )
}

/// A PNG inlined as a data URI in a `<figure>` captioned with `name`.
pub(crate) fn inline_png(name: &str, png: &[u8]) -> String {
    let n = escape(name);
    let data = base64::engine::general_purpose::STANDARD.encode(png);
    format!("<figure><img alt=\"{n}\" src=\"data:image/png;base64,{data}\"><figcaption>{n}</figcaption></figure>\n")
}

/// Numbers with 6 significant digits (the sweep report's tables).
pub(crate) fn format_number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        let s = format!("{x:.6}");
        let s = s.trim_end_matches('0').trim_end_matches('.');
        s.to_string()
    } else {
        format!("{x:.5e}")
    }
}

/// A number of the run report: [`DIGITS`] significant digits.
pub(crate) fn num(x: f64) -> String {
    format_sig(x, DIGITS)
}

/// A time in a run (breakaway, trigger) to the microsecond: `5158.183613` (an event's
/// time needs its resolution more than its significant digits).
pub(crate) fn time_s(t: f64) -> String {
    format!("{t:.6}")
}

/// A JSON value as a table cell: numbers with [`DIGITS`] significant digits (integers as
/// they are), arrays of scalars joined with commas, `–` for null or absent.
pub(crate) fn cell(v: Option<&Value>) -> String {
    match v {
        None | Some(Value::Null) => "–".into(),
        Some(Value::Bool(b)) => b.to_string(),
        Some(Value::Number(n)) => match n.as_f64() {
            Some(x) if n.is_f64() => num(x),
            _ => n.to_string(),
        },
        Some(Value::String(s)) => s.clone(),
        Some(Value::Array(a)) => a
            .iter()
            .map(|x| cell(Some(x)))
            .collect::<Vec<_>>()
            .join(", "),
        Some(other) => other.to_string(),
    }
}

/// A two-column row: a label (left-aligned) and a value, both escaped.
pub(crate) fn row(html: &mut String, key: &str, value: &str) {
    let _ = writeln!(
        html,
        "<tr><td class=\"k\">{}</td><td>{}</td></tr>",
        escape(key),
        escape(value)
    );
}

/// A header row of escaped labels.
pub(crate) fn header(html: &mut String, labels: &[&str]) {
    html.push_str("<tr>");
    for l in labels {
        let _ = write!(html, "<th>{}</th>", escape(l));
    }
    html.push_str("</tr>\n");
}

/// `body` in a `<details>` block with `summary` (open when `open`).
pub(crate) fn details(summary: &str, open: bool, body: &str) -> String {
    format!(
        "<details{}><summary>{}</summary>\n{body}</details>\n",
        if open { " open" } else { "" },
        escape(summary)
    )
}

/// `table` (with `rows` rows) as it is, or collapsed in a `<details>` block when it is
/// longer than [`COLLAPSE_ROWS`] (open when `open`).
pub(crate) fn collapsible(summary: &str, rows: usize, open: bool, table: String) -> String {
    if rows > COLLAPSE_ROWS {
        details(&format!("{summary} ({rows} rows)"), open, &table)
    } else {
        table
    }
}
