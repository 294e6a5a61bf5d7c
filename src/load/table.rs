//! Piecewise-linear tables read from CSV.

use std::path::{Path, PathBuf};

use super::LoadError;

/// A piecewise-linear history through `(t, value)` points with strictly increasing `t`,
/// held constant before the first and after the last point.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Table {
    /// Where the table was read from, if from a file.
    pub source: Option<PathBuf>,
    times: Vec<f64>,
    values: Vec<f64>,
}

impl Table {
    /// A table from points; `times` must be finite and strictly increasing.
    pub fn new(times: Vec<f64>, values: Vec<f64>) -> Result<Self, LoadError> {
        if times.is_empty() || times.len() != values.len() {
            return Err(LoadError::Table {
                path: PathBuf::new(),
                line: 0,
                message: format!(
                    "a table needs at least one point and as many values as times (got {} times, {} values)",
                    times.len(),
                    values.len()
                ),
            });
        }
        for (i, w) in times.windows(2).enumerate() {
            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                return Err(LoadError::Table {
                    path: PathBuf::new(),
                    line: i + 2,
                    message: format!("times must increase strictly ({} then {})", w[0], w[1]),
                });
            }
        }
        Ok(Self {
            source: None,
            times,
            values,
        })
    }

    /// Read a CSV file with two numeric columns `t,value` (a non-numeric first row is taken
    /// as a header; `#` starts a comment line).
    pub fn from_csv(path: &Path) -> Result<Self, LoadError> {
        use crate::limits::{read_text, TextError, MAX_RUN_FILE_BYTES};
        let text = read_text(path, MAX_RUN_FILE_BYTES).map_err(|e| match e {
            TextError::Utf8 { line, column, .. } => LoadError::Table {
                path: path.to_path_buf(),
                line,
                message: format!("column {column}: {e}"),
            },
            e => LoadError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            },
        })?;
        Self::parse_csv(&text, path)
    }

    /// Parse CSV text (see [`Table::from_csv`]); `path` is used in error messages only.
    pub fn parse_csv(text: &str, path: &Path) -> Result<Self, LoadError> {
        let err = |line: usize, message: String| LoadError::Table {
            path: path.to_path_buf(),
            line,
            message,
        };
        let mut times = Vec::new();
        let mut values = Vec::new();
        let mut seen_data = false;
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let row = raw.trim();
            if row.is_empty() || row.starts_with('#') {
                continue;
            }
            let cols: Vec<&str> = row.split([',', ';', '\t']).map(str::trim).collect();
            if cols.len() < 2 {
                return Err(err(
                    line,
                    format!(
                        "expected two columns `t,value`, found `{}`",
                        crate::limits::echo(row, 200)
                    ),
                ));
            }
            let parsed = (cols[0].parse::<f64>(), cols[1].parse::<f64>());
            match parsed {
                (Ok(t), Ok(v)) if t.is_finite() && v.is_finite() => {
                    if let Some(&last) = times.last() {
                        if t <= last {
                            return Err(err(
                                line,
                                format!("times must increase strictly ({last} then {t})"),
                            ));
                        }
                    }
                    times.push(t);
                    values.push(v);
                    seen_data = true;
                }
                _ if !seen_data && cols[0].parse::<f64>().is_err() => {} // header row
                _ => {
                    return Err(err(
                        line,
                        format!(
                            "`{}` is not two finite numbers `t,value`",
                            crate::limits::echo(row, 200)
                        ),
                    ))
                }
            }
        }
        if times.is_empty() {
            // At the end of the file, where the data rows were expected.
            let last = text.lines().count().max(1);
            return Err(err(
                last,
                "the table has no data rows (only blank, comment or header lines)".into(),
            ));
        }
        Ok(Self {
            source: Some(path.to_path_buf()),
            times,
            values,
        })
    }

    /// The sample times.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The sample values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    fn segment(&self, t: f64) -> Option<usize> {
        let n = self.times.len();
        if n < 2 || t < self.times[0] || t >= self.times[n - 1] {
            return None;
        }
        // partition_point: first index with time > t
        Some(self.times.partition_point(|&x| x <= t) - 1)
    }

    /// Linear interpolation at `t`.
    pub fn value(&self, t: f64) -> f64 {
        match self.segment(t) {
            Some(i) => {
                let (t0, t1) = (self.times[i], self.times[i + 1]);
                let (v0, v1) = (self.values[i], self.values[i + 1]);
                v0 + (v1 - v0) * (t - t0) / (t1 - t0)
            }
            None if t < self.times[0] => self.values[0],
            None => *self.values.last().expect("non-empty table"),
        }
    }

    /// The slope at `t` (right derivative; zero outside the table).
    pub fn slope(&self, t: f64) -> f64 {
        match self.segment(t) {
            Some(i) => (self.values[i + 1] - self.values[i]) / (self.times[i + 1] - self.times[i]),
            None => 0.0,
        }
    }

    pub(crate) fn time_scaled(&self, factor: f64) -> Self {
        Self {
            source: self.source.clone(),
            times: self.times.iter().map(|t| t / factor).collect(),
            values: self.values.clone(),
        }
    }

    pub(crate) fn scaled(&self, gain: f64) -> Self {
        Self {
            source: self.source.clone(),
            times: self.times.clone(),
            values: self.values.iter().map(|v| v * gain).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_clamps() {
        let t = Table::parse_csv("t_s,value\n0,0\n1,2\n3,0\n", Path::new("x.csv")).unwrap();
        assert_eq!(t.value(-1.0), 0.0);
        assert_eq!(t.value(0.5), 1.0);
        assert_eq!(t.value(2.0), 1.0);
        assert_eq!(t.slope(2.0), -1.0);
        assert_eq!(t.value(10.0), 0.0);
    }

    #[test]
    fn reports_the_offending_line() {
        let e = Table::parse_csv("t,v\n0,0\n1,abc\n", Path::new("bad.csv")).unwrap_err();
        let msg = e.to_string();
        assert!(msg.contains("bad.csv:3"), "{msg}");
        let e = Table::parse_csv("0,0\n2,1\n1,0\n", Path::new("b.csv")).unwrap_err();
        assert!(e.to_string().contains("b.csv:3"), "{e}");
        assert!(Table::parse_csv("# nothing\n", Path::new("e.csv")).is_err());
    }
}
