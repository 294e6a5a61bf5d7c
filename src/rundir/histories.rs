//! `histories.csv`: the time histories of a run, written row by row and read by column
//! name.
//!
//! Columns, in order: `t_s`; `T_<group>_K` per temperature group (the mean of its members
//! and cables); `slip_<joint>_m`, `force_<joint>_N` per axial friction joint and
//! `slip_<joint>_rad`, `moment_<joint>_N_m` per seat ([`joint_columns`]);
//! `acc_<node>_<x|y|z>_m_s2` per acceleration node; `sensor_<name>_<unit>` per sensor
//! (band-limited, no noise floor; units [`SENSOR_UNITS`]); `kinetic_J`, `stored_J`.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::structure::{SlipKind, Structure};

use super::RunDirError;

/// Unit suffixes of sensor columns (`sensor_<name>_<unit>`), in match order.
pub const SENSOR_UNITS: &[&str] = &["m_s2", "strain", "K", "m"];

/// The column of a sensor: `sensor_<name>_<unit>`.
pub fn sensor_column(name: &str, unit: &str) -> String {
    format!("sensor_{name}_{unit}")
}

/// The column of a node's acceleration component (`axis` = `x`, `y` or `z`):
/// `acc_<node>_<axis>_m_s2`.
pub fn acceleration_column(node: &str, axis: &str) -> String {
    format!("acc_{node}_{axis}_m_s2")
}

/// The columns of a joint's slip and interface force: `slip_<joint>_m` and
/// `force_<joint>_N` for an axial joint; a seat's slip is a rotation and its interface
/// force a moment, `slip_<joint>_rad` and `moment_<joint>_N_m`.
pub fn joint_columns(joint: &str, kind: SlipKind) -> [String; 2] {
    if kind.is_rotation() {
        [format!("slip_{joint}_rad"), format!("moment_{joint}_N_m")]
    } else {
        [format!("slip_{joint}_m"), format!("force_{joint}_N")]
    }
}

/// Streams `histories.csv` (see the module documentation for the columns).
pub struct HistoryWriter {
    path: PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    member_group: Vec<usize>,
    cable_group: Vec<usize>,
    sums: Vec<(f64, usize)>,
    row: String,
}

/// One row of `histories.csv`.
#[derive(Clone, Copy, Debug)]
pub struct HistoryRow<'a> {
    /// Time (s).
    pub t: f64,
    /// Member temperatures (K), in structure order.
    pub member_temps: &'a [f64],
    /// Cable temperatures (K), in structure order.
    pub cable_temps: &'a [f64],
    /// Per friction joint: slip and interface force (m and N; a seat's rad and N m).
    pub joints: &'a [(f64, f64)],
    /// Per acceleration node: acceleration (m/s²).
    pub accelerations: &'a [[f64; 3]],
    /// Per sensor: its band-limited value.
    pub sensors: &'a [f64],
    /// Kinetic energy (J).
    pub kinetic: f64,
    /// Stored elastic energy (J).
    pub stored: f64,
}

impl HistoryWriter {
    /// Create `dir/histories.csv` for `structure` with the acceleration nodes
    /// `accel_names` and the sensor columns `sensor_columns` (from [`sensor_column`]), and
    /// write its header.
    pub fn create(
        dir: &Path,
        structure: &Structure,
        accel_names: &[String],
        sensor_columns: &[String],
    ) -> Result<Self, RunDirError> {
        let path = dir.join(super::HISTORIES_FILE);
        let io = |e: std::io::Error| RunDirError::io(&path, &e);
        let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
        let groups = structure.groups();
        let find = |g: &str| groups.iter().position(|x| x == g).unwrap_or(0);
        let member_group = structure.members().iter().map(|m| find(&m.group)).collect();
        let cable_group = structure.cables().iter().map(|c| find(&c.group)).collect();
        let mut header = String::from("t_s");
        for g in &groups {
            let _ = write!(header, ",T_{g}_K");
        }
        for j in structure.friction_joints() {
            let [slip, force] = joint_columns(&j.name, j.kind);
            let _ = write!(header, ",{slip},{force}");
        }
        for n in accel_names {
            for c in ["x", "y", "z"] {
                let _ = write!(header, ",{}", acceleration_column(n, c));
            }
        }
        for c in sensor_columns {
            header.push(',');
            header.push_str(c);
        }
        header.push_str(",kinetic_J,stored_J");
        writeln!(out, "{header}").map_err(io)?;
        Ok(Self {
            out,
            member_group,
            cable_group,
            sums: vec![(0.0, 0); groups.len()],
            row: String::new(),
            path,
        })
    }

    /// Append one row.
    pub fn write(&mut self, r: &HistoryRow<'_>) -> Result<(), RunDirError> {
        self.sums.iter_mut().for_each(|s| *s = (0.0, 0));
        for (t, &g) in r
            .member_temps
            .iter()
            .zip(&self.member_group)
            .chain(r.cable_temps.iter().zip(&self.cable_group))
        {
            self.sums[g].0 += t;
            self.sums[g].1 += 1;
        }
        self.row.clear();
        let _ = write!(self.row, "{}", r.t);
        for (s, n) in &self.sums {
            let _ = write!(
                self.row,
                ",{}",
                if *n > 0 { s / *n as f64 } else { f64::NAN }
            );
        }
        for (slip, force) in r.joints {
            let _ = write!(self.row, ",{slip},{force}");
        }
        for a in r.accelerations {
            let _ = write!(self.row, ",{},{},{}", a[0], a[1], a[2]);
        }
        for v in r.sensors {
            let _ = write!(self.row, ",{v}");
        }
        let _ = write!(self.row, ",{},{}", r.kinetic, r.stored);
        writeln!(self.out, "{}", self.row).map_err(|e| RunDirError::io(&self.path, &e))
    }

    /// Flush what is buffered to the file.
    pub fn flush(&mut self) -> Result<(), RunDirError> {
        self.out
            .flush()
            .map_err(|e| RunDirError::io(&self.path, &e))
    }
}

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

/// One sensor of the histories: a node with its `acc_<node>_<x|y|z>_m_s2` columns, or a
/// declared sensor with its single `sensor_<name>_<unit>` column.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorColumns {
    /// Node name (`acc_` columns) or the declared sensor's name (`sensor_` column).
    pub node: String,
    /// Column index of each component present (`None` if the file lacks it); a declared
    /// sensor has its one column as component 0.
    pub components: [Option<usize>; 3],
    /// Unit suffix of the columns: `m_s2`, `strain`, `K` or `m`.
    pub unit: String,
    /// `true` for a declared sensor (`sensor_` column).
    pub declared: bool,
}

impl SensorColumns {
    /// `true` for an acceleration sensor (the ones ranked by arrival).
    pub fn is_acceleration(&self) -> bool {
        self.unit == "m_s2"
    }

    /// The unit for axis labels (`m/s²`, `-`, `K`, `m`).
    pub fn unit_symbol(&self) -> &str {
        match self.unit.as_str() {
            "m_s2" => "m/s²",
            "strain" => "-",
            other => other,
        }
    }
}

impl Histories {
    /// Read `path`. Errors name the file and the line/column of a malformed value.
    pub fn read(path: &Path) -> Result<Self, RunDirError> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| RunDirError::io(path, &e))?;
        let names: Vec<String> = reader
            .headers()
            .map_err(|e| RunDirError::io(path, &e))?
            .iter()
            .map(str::to_string)
            .collect();
        if names.first().map(String::as_str) != Some("t_s") {
            return Err(RunDirError::MissingColumn {
                path: path.to_path_buf(),
                column: "t_s".into(),
            });
        }
        let malformed = |line: usize, column: String, message: String| RunDirError::Malformed {
            path: path.to_path_buf(),
            line,
            column,
            message,
        };
        let mut columns = vec![Vec::new(); names.len()];
        for (row, record) in reader.records().enumerate() {
            let line = row + 2;
            let record = record.map_err(|e| malformed(line, String::new(), e.to_string()))?;
            if record.len() != names.len() {
                return Err(malformed(
                    line,
                    String::new(),
                    format!("{} fields, the header has {}", record.len(), names.len()),
                ));
            }
            for (c, field) in record.iter().enumerate() {
                let v = match field {
                    "NaN" | "nan" => f64::NAN,
                    s => s.parse::<f64>().map_err(|e| {
                        malformed(
                            line,
                            names[c].clone(),
                            format!("`{s}` is not a number ({e})"),
                        )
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

    /// Read `dir/histories.csv`.
    pub fn read_dir(dir: &Path) -> Result<Self, RunDirError> {
        Self::read(&dir.join(super::HISTORIES_FILE))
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
    pub fn require(&self, name: &str) -> Result<&[f64], RunDirError> {
        self.get(name).ok_or_else(|| RunDirError::MissingColumn {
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

    /// The sensors the catalogue analyses: the declared sensors (`sensor_<name>_<unit>`
    /// columns) when the run had any, else the acceleration nodes (`acc_` columns), in
    /// column order.
    pub fn sensors(&self) -> Vec<SensorColumns> {
        let declared = self.declared_sensors();
        if declared.is_empty() {
            self.node_sensors()
        } else {
            declared
        }
    }

    /// Declared sensors, one `sensor_<name>_<unit>` column each, in column order.
    pub fn declared_sensors(&self) -> Vec<SensorColumns> {
        self.names
            .iter()
            .enumerate()
            .filter_map(|(i, n)| {
                let rest = n.strip_prefix("sensor_")?;
                SENSOR_UNITS.iter().find_map(|u| {
                    let name = rest.strip_suffix(&format!("_{u}"))?;
                    (!name.is_empty()).then(|| SensorColumns {
                        node: name.to_string(),
                        components: [Some(i), None, None],
                        unit: (*u).to_string(),
                        declared: true,
                    })
                })
            })
            .collect()
    }

    /// Acceleration nodes (`acc_<node>_<x|y|z>_m_s2` columns) in order of first
    /// appearance.
    pub fn node_sensors(&self) -> Vec<SensorColumns> {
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
                        unit: "m_s2".into(),
                        declared: false,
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

    /// `true` when the rows are evenly spaced in time (to 1e-6 of the spacing); the
    /// multi-rate driver's histories are not (dense in its dynamic windows, sparse
    /// between them).
    pub fn is_uniform(&self) -> bool {
        is_uniform(self.time())
    }
}

/// Whether `t` is evenly spaced (to 1e-6 of its median spacing).
pub(crate) fn is_uniform(t: &[f64]) -> bool {
    match median_spacing(t) {
        Some(h) => t.windows(2).all(|w| ((w[1] - w[0]) - h).abs() <= 1e-6 * h),
        None => true,
    }
}

/// Median of the positive row spacings; `None` with fewer than two rows.
pub(crate) fn median_spacing(t: &[f64]) -> Option<f64> {
    let mut d: Vec<f64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| d.is_finite() && *d > 0.0)
        .collect();
    if d.is_empty() {
        return None;
    }
    d.sort_by(f64::total_cmp);
    Some(d[d.len() / 2])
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
