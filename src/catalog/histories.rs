//! Reading a run's `histories.csv` by column name.

use std::path::{Path, PathBuf};

use super::CatalogError;

/// The columns of `histories.csv`: `t_s`, then named columns of equal length.
#[derive(Clone, Debug, PartialEq)]
pub struct Histories {
    /// The file read.
    pub path: PathBuf,
    /// Column names in file order (the first is `t_s`).
    pub names: Vec<String>,
    /// Column values, `columns[c][row]`.
    pub columns: Vec<Vec<f64>>,
}

/// One acceleration sensor: a node with its `acc_<node>_<x|y|z>_m_s2` columns.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorColumns {
    /// Node name.
    pub node: String,
    /// Column index of each component present (`None` if the file lacks it).
    pub components: [Option<usize>; 3],
}

impl Histories {
    /// Read `path`. Errors name the file and the line/column of a malformed value.
    pub fn read(path: &Path) -> Result<Self, CatalogError> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| CatalogError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
        let names: Vec<String> = reader
            .headers()
            .map_err(|e| CatalogError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?
            .iter()
            .map(str::to_string)
            .collect();
        if names.first().map(String::as_str) != Some("t_s") {
            return Err(CatalogError::MissingColumn {
                path: path.to_path_buf(),
                column: "t_s".into(),
            });
        }
        let mut columns = vec![Vec::new(); names.len()];
        for (row, record) in reader.records().enumerate() {
            let line = row + 2;
            let record = record.map_err(|e| CatalogError::Malformed {
                path: path.to_path_buf(),
                line,
                column: String::new(),
                message: e.to_string(),
            })?;
            if record.len() != names.len() {
                return Err(CatalogError::Malformed {
                    path: path.to_path_buf(),
                    line,
                    column: String::new(),
                    message: format!("{} fields, the header has {}", record.len(), names.len()),
                });
            }
            for (c, field) in record.iter().enumerate() {
                let v = match field {
                    "NaN" | "nan" => f64::NAN,
                    s => s.parse::<f64>().map_err(|e| CatalogError::Malformed {
                        path: path.to_path_buf(),
                        line,
                        column: names[c].clone(),
                        message: format!("`{s}` is not a number ({e})"),
                    })?,
                };
                columns[c].push(v);
            }
        }
        Ok(Self {
            path: path.to_path_buf(),
            names,
            columns,
        })
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// `true` when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The time column (s).
    pub fn time(&self) -> &[f64] {
        &self.columns[0]
    }

    /// Index of a column, if present.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// A column by name, if present.
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        self.index(name).map(|i| self.columns[i].as_slice())
    }

    /// A column that must be present: a typed error naming the file and column otherwise.
    pub fn require(&self, name: &str) -> Result<&[f64], CatalogError> {
        self.get(name).ok_or_else(|| CatalogError::MissingColumn {
            path: self.path.clone(),
            column: name.to_string(),
        })
    }

    /// Temperature groups: `(group, column index)` for every `T_<group>_K` column.
    pub fn temperature_columns(&self) -> Vec<(String, usize)> {
        self.names
            .iter()
            .enumerate()
            .filter_map(|(i, n)| {
                n.strip_prefix("T_")
                    .and_then(|s| s.strip_suffix("_K"))
                    .map(|g| (g.to_string(), i))
            })
            .collect()
    }

    /// Acceleration sensors in order of first appearance.
    pub fn sensors(&self) -> Vec<SensorColumns> {
        let mut out: Vec<SensorColumns> = Vec::new();
        for (i, n) in self.names.iter().enumerate() {
            let Some(rest) = n.strip_prefix("acc_").and_then(|s| s.strip_suffix("_m_s2")) else {
                continue;
            };
            let Some((node, axis)) = rest.rsplit_once('_') else {
                continue;
            };
            let c = match axis {
                "x" => 0,
                "y" => 1,
                "z" => 2,
                _ => continue,
            };
            match out.iter_mut().find(|s| s.node == node) {
                Some(s) => s.components[c] = Some(i),
                None => {
                    let mut components = [None; 3];
                    components[c] = Some(i);
                    out.push(SensorColumns {
                        node: node.to_string(),
                        components,
                    });
                }
            }
        }
        out
    }

    /// Mean sample rate (Hz) from the time column; `None` with fewer than two rows or a
    /// non-increasing time column.
    pub fn sample_rate(&self) -> Option<f64> {
        let t = self.time();
        let n = t.len();
        if n < 2 {
            return None;
        }
        let span = t[n - 1] - t[0];
        (span.is_finite() && span > 0.0).then(|| (n - 1) as f64 / span)
    }

    /// Linear interpolation of column `c` at time `t` (clamped to the record).
    pub fn at(&self, c: usize, t: f64) -> f64 {
        interpolate(self.time(), &self.columns[c], t)
    }
}

/// Linear interpolation of `y(x)` at `t`, clamped at the ends; NaN for empty data.
pub(crate) fn interpolate(x: &[f64], y: &[f64], t: f64) -> f64 {
    let n = x.len().min(y.len());
    if n == 0 {
        return f64::NAN;
    }
    if t <= x[0] {
        return y[0];
    }
    if t >= x[n - 1] {
        return y[n - 1];
    }
    let k = x[..n].partition_point(|&v| v <= t);
    let (x0, x1) = (x[k - 1], x[k]);
    let (y0, y1) = (y[k - 1], y[k]);
    if x1 > x0 {
        y0 + (y1 - y0) * (t - x0) / (x1 - x0)
    } else {
        y1
    }
}
