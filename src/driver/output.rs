//! Result files of a run.

use std::path::Path;

use serde::Serialize;

use crate::scene::{EnergyLedger, SlipEvent};
use crate::structure::Structure;

use super::DriverError;

/// One slip event as written to `events.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventRecord {
    /// Joint name.
    pub joint: String,
    /// Breakaway time (s).
    pub t: f64,
    /// Re-stick time (s; `null` if the run ended while slipping).
    pub stick_time: Option<f64>,
    /// Slip duration (s).
    pub duration: Option<f64>,
    /// Change of the relative displacement over the slip (m).
    pub step: f64,
    /// `+1` or `-1`.
    pub direction: f64,
    /// Interface force before the slip (N).
    pub force_before: f64,
    /// Interface force after re-sticking (N).
    pub force_after: f64,
    /// Stored elastic energy released (J).
    pub energy_released: f64,
    /// Work dissipated at the interface during the slip (J).
    pub friction_work: f64,
    /// Mean member temperature at breakaway (K).
    pub mean_temperature_k: f64,
}

impl EventRecord {
    /// Convert a scene event.
    pub fn from_scene(e: &SlipEvent, structure: &Structure, mean_temperature_k: f64) -> Self {
        let done = e.is_complete();
        Self {
            joint: structure
                .friction_joints()
                .get(e.joint)
                .map_or_else(|| format!("joint{}", e.joint), |j| j.name.clone()),
            t: e.breakaway_time,
            stick_time: done.then_some(e.stick_time),
            duration: done.then_some(e.stick_time - e.breakaway_time),
            step: e.step,
            direction: e.direction.direction(),
            force_before: e.force_before,
            force_after: e.force_after,
            energy_released: e.energy_released,
            friction_work: e.friction_work,
            mean_temperature_k,
        }
    }
}

/// `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunSummary {
    /// Structure name.
    pub structure: String,
    /// Load file.
    pub load: String,
    /// Integrator (`fixed` or `multirate`).
    pub integrator: String,
    /// `completed` or `diverged`.
    pub status: String,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// Wall-clock time (s).
    pub wall_seconds: f64,
    /// Dynamic steps taken.
    pub steps: u64,
    /// Slip events.
    pub events: usize,
    /// Step (s) and substeps.
    pub dt: f64,
    /// Solver substeps per step.
    pub substeps: usize,
    /// Energy balance (J).
    pub energy: EnergyLedger,
    /// `energy.residual / max(|thermal_work|, stored + kinetic)`.
    pub energy_residual_relative: f64,
}

pub(crate) fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), DriverError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| DriverError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    std::fs::write(path, text + "\n").map_err(|e| DriverError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Streams `histories.csv`: time, mean temperature per group, each joint's slip and
/// interface force, chosen nodes' accelerations, each sensor's band-limited value
/// (`sensor_<name>_<unit>`, no noise floor), kinetic and stored energy.
pub(crate) struct HistoryWriter {
    path: std::path::PathBuf,
    out: std::io::BufWriter<std::fs::File>,
    member_group: Vec<usize>,
    cable_group: Vec<usize>,
    sums: Vec<(f64, usize)>,
    row: String,
}

/// One history row's dynamic data.
pub(crate) struct HistoryRow<'a> {
    pub t: f64,
    pub member_temps: &'a [f64],
    pub cable_temps: &'a [f64],
    pub joints: &'a [(f64, f64)],
    pub accelerations: &'a [[f64; 3]],
    pub sensors: &'a [f64],
    pub kinetic: f64,
    pub stored: f64,
}

impl HistoryWriter {
    pub(crate) fn create(
        dir: &Path,
        structure: &Structure,
        accel_names: &[String],
        sensor_columns: &[String],
    ) -> Result<Self, DriverError> {
        use std::io::Write;
        let path = dir.join("histories.csv");
        let io = |e: std::io::Error| DriverError::Io {
            path: dir.join("histories.csv"),
            message: e.to_string(),
        };
        let mut out = std::io::BufWriter::new(std::fs::File::create(&path).map_err(io)?);
        let groups = structure.groups();
        let find = |g: &str| groups.iter().position(|x| x == g).unwrap_or(0);
        let member_group = structure.members().iter().map(|m| find(&m.group)).collect();
        let cable_group = structure.cables().iter().map(|c| find(&c.group)).collect();
        let mut header = String::from("t_s");
        for g in &groups {
            header.push_str(&format!(",T_{g}_K"));
        }
        for j in structure.friction_joints() {
            header.push_str(&format!(",slip_{}_m,force_{}_N", j.name, j.name));
        }
        for n in accel_names {
            for c in ["x", "y", "z"] {
                header.push_str(&format!(",acc_{n}_{c}_m_s2"));
            }
        }
        for c in sensor_columns {
            header.push(',');
            header.push_str(c);
        }
        header.push_str(",kinetic_J,stored_J");
        writeln!(out, "{header}").map_err(io)?;
        Ok(Self {
            path,
            out,
            member_group,
            cable_group,
            sums: vec![(0.0, 0); groups.len()],
            row: String::new(),
        })
    }

    pub(crate) fn write(&mut self, r: &HistoryRow<'_>) -> Result<(), DriverError> {
        use std::fmt::Write as _;
        use std::io::Write;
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
        writeln!(self.out, "{}", self.row).map_err(|e| DriverError::Io {
            path: self.path.clone(),
            message: e.to_string(),
        })
    }

    pub(crate) fn flush(&mut self) -> Result<(), DriverError> {
        use std::io::Write;
        self.out.flush().map_err(|e| DriverError::Io {
            path: self.path.clone(),
            message: e.to_string(),
        })
    }
}
