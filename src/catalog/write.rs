//! `catalog.json` and `events.csv`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::{Catalog, CatalogError};
use crate::rundir::RunDirError;

fn opt(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or_else(String::new, |x| format!("{x}"))
}

impl Catalog {
    /// The `events.csv` text: one row per event, units in the header.
    pub fn events_csv(&self) -> String {
        let mut s = String::from(
            "index,joint,t_s,stick_time_s,duration_s,step_m,direction,force_before_n,force_after_n,energy_released_j,friction_work_j,mean_temperature_k",
        );
        for g in &self.groups {
            let _ = write!(s, ",T_{g}_K");
        }
        for (i, n) in self.sensors.iter().enumerate() {
            let unit = self.sensor_units.get(i).map_or("m_s2", String::as_str);
            let _ = write!(
                s,
                ",peak_{n}_{unit},peak_time_{n}_s,arrival_{n}_s,arrival_rank_{n},f1_{n}_Hz"
            );
        }
        s.push_str(",arrival_order\n");
        for e in &self.events {
            let r = &e.event;
            let joint = if r.joint.contains([',', '"']) {
                format!("\"{}\"", r.joint.replace('"', "\"\""))
            } else {
                r.joint.clone()
            };
            let _ = write!(
                s,
                "{},{joint},{},{},{},{},{},{},{},{},{},{}",
                e.index,
                r.t,
                opt(r.stick_time),
                opt(r.duration),
                r.step,
                r.direction,
                r.force_before,
                r.force_after,
                r.energy_released,
                opt(Some(r.friction_work)),
                opt(Some(r.mean_temperature_k)),
            );
            for g in &self.groups {
                let _ = write!(s, ",{}", opt(e.temperatures_k.get(g).copied()));
            }
            for n in &self.sensors {
                match e.sensors.iter().find(|x| &x.node == n) {
                    Some(x) => {
                        let _ = write!(
                            s,
                            ",{},{},{},{},{}",
                            x.peak,
                            opt(x.peak_time),
                            opt(x.arrival_time),
                            x.arrival_rank.map_or_else(String::new, |k| k.to_string()),
                            opt(x.dominant_frequencies.first().map(|p| p.frequency)),
                        );
                    }
                    None => s.push_str(",,,,,"),
                }
            }
            let _ = writeln!(s, ",{}", e.arrival_order.join(" "));
        }
        s
    }

    /// Write `dir/catalog.json` and `dir/events.csv`; returns their paths.
    pub fn write(&self, dir: &Path) -> Result<[PathBuf; 2], CatalogError> {
        let io = |path: &Path, e: &dyn std::fmt::Display| RunDirError::io(path, e);
        let json = dir.join("catalog.json");
        let text = serde_json::to_string_pretty(self).map_err(|e| io(&json, &e))?;
        std::fs::write(&json, text + "\n").map_err(|e| io(&json, &e))?;
        let csv = dir.join("events.csv");
        std::fs::write(&csv, self.events_csv()).map_err(|e| io(&csv, &e))?;
        Ok([json, csv])
    }
}
