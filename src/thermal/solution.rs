//! Temperature histories produced by the thermal solver.

use std::io::Write;
use std::path::Path;

use super::network::ThermalNetwork;
use super::CELSIUS_OFFSET;

/// Node temperatures (K) and their rates (K/s) at every solver step.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ThermalSolution {
    nodes: usize,
    times: Vec<f64>,
    /// Row-major: `temps[k * nodes + i]`.
    temps: Vec<f64>,
    rates: Vec<f64>,
}

impl ThermalSolution {
    pub(crate) fn new(nodes: usize) -> Self {
        Self {
            nodes,
            times: Vec::new(),
            temps: Vec::new(),
            rates: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, t: f64, temps: &[f64], rates: &[f64]) {
        self.times.push(t);
        self.temps.extend_from_slice(temps);
        self.rates.extend_from_slice(rates);
    }

    /// The step times (s).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.nodes
    }

    /// Temperatures (K) at step `k`.
    pub fn temperatures_at_step(&self, k: usize) -> &[f64] {
        &self.temps[k * self.nodes..(k + 1) * self.nodes]
    }

    /// The history of node `i` (K), one value per step.
    pub fn node_history(&self, i: usize) -> Vec<f64> {
        (0..self.times.len())
            .map(|k| self.temps[k * self.nodes + i])
            .collect()
    }

    /// Temperatures (K) at any `t` within the solution: cubic Hermite interpolation
    /// between steps using the stored rates (held at the ends).
    pub fn temperatures_at(&self, t: f64) -> Vec<f64> {
        let n = self.nodes;
        let last = self.times.len().saturating_sub(1);
        if self.times.is_empty() {
            return Vec::new();
        }
        if t <= self.times[0] {
            return self.temperatures_at_step(0).to_vec();
        }
        if t >= self.times[last] {
            return self.temperatures_at_step(last).to_vec();
        }
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let h = t1 - t0;
        let s = (t - t0) / h;
        let (h00, h10, h01, h11) = (
            2.0 * s * s * s - 3.0 * s * s + 1.0,
            s * s * s - 2.0 * s * s + s,
            -2.0 * s * s * s + 3.0 * s * s,
            s * s * s - s * s,
        );
        (0..n)
            .map(|i| {
                let y0 = self.temps[k * n + i];
                let y1 = self.temps[(k + 1) * n + i];
                let d0 = self.rates[k * n + i];
                let d1 = self.rates[(k + 1) * n + i];
                h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1
            })
            .collect()
    }

    /// Write `t_s` and one column per node (degC) as CSV.
    pub fn write_csv(&self, path: &Path, network: &ThermalNetwork) -> std::io::Result<()> {
        let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
        write!(out, "t_s")?;
        for node in network.nodes() {
            write!(out, ",{}_degC", node.name)?;
        }
        writeln!(out)?;
        for (k, t) in self.times.iter().enumerate() {
            write!(out, "{t}")?;
            for v in self.temperatures_at_step(k) {
                write!(out, ",{}", v - CELSIUS_OFFSET)?;
            }
            writeln!(out)?;
        }
        out.flush()
    }
}
