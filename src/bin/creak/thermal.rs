//! `creak thermal`: member and fitting temperatures of a structure in a thermal environment.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use serde_json::json;

use thermal_creak::plot::{Panel, TimeSeriesFigure};
use thermal_creak::thermal::{network_from_structure, Environment, ThermalSolver, CELSIUS_OFFSET};

use crate::{usage, CliError};

/// Solve the lumped thermal network of a structure in an environment file.
#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  creak thermal urdf/ipex.urdf --env scenarios/ipex_sunrise.toml --at 100 --json\n  creak thermal urdf/mode.urdf --env scenarios/mode_convection.toml --t-end 14400 --csv out/mode_t.csv --plot out/mode_t.png"
)]
pub struct ThermalArgs {
    /// The structure (URDF with the creak: extension).
    file: PathBuf,
    /// The environment file (TOML).
    #[arg(long)]
    env: PathBuf,
    /// Report the temperatures at this time (s).
    #[arg(value_parser = crate::finite_f64, long, conflicts_with = "t_end", allow_negative_numbers = true)]
    at: Option<f64>,
    /// Solve up to this time (s; default: the environment's duration).
    #[arg(value_parser = crate::finite_f64, long, allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Write every node's history (degC) as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Plot the temperature histories per group (PNG).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Write the member and cable temperatures (K) at the end time as `name,temperature`
    /// CSV, the input of `creak statics --temps`.
    #[arg(long)]
    temps_out: Option<PathBuf>,
    /// Print JSON on stdout.
    #[arg(long)]
    json: bool,
}

/// Run `creak thermal`.
pub fn run(args: ThermalArgs) -> Result<(), CliError> {
    let structure = thermal_creak::urdf::load_file(&args.file).map_err(usage)?;
    let env = Environment::from_file(&args.env).map_err(usage)?;
    let (network, map) = network_from_structure(&structure, Some(&env)).map_err(usage)?;
    let held = map.held_items(&structure);
    if let (Some(t), false) = (map.held_temperature, held.is_empty()) {
        eprintln!(
            "note: {} member(s)/cable(s) without thermal slots stay at the initial temperature {:.2} degC and are not in the network: {}",
            held.len(),
            t - CELSIUS_OFFSET,
            held.join(", ")
        );
    }
    let solver = ThermalSolver::new(&network, &env).map_err(usage)?;
    let end = match (args.at, args.t_end) {
        (Some(t), _) | (None, Some(t)) if !(t.is_finite() && t >= 0.0) => {
            return Err(usage(anyhow::anyhow!(
                "--at / --t-end = {t} must be a time >= 0 s"
            )))
        }
        (Some(t), _) => t,
        (None, Some(t)) => t,
        (None, None) => env.duration,
    };
    let solution = solver.solve_until(end.max(1e-9)).map_err(usage)?;
    if let Some(path) = &args.csv {
        solution
            .write_csv(path, &network)
            .with_context(|| format!("writing {}", path.display()))?;
    }
    if let Some(path) = &args.plot {
        // Mean per group (the CSV has every node).
        let mut groups: BTreeMap<String, Vec<usize>> = BTreeMap::new();
        for (i, n) in network.nodes().iter().enumerate() {
            groups.entry(n.group.clone()).or_default().push(i);
        }
        let times = solution.times().to_vec();
        let mut panel = Panel::new("temperature (degC)");
        for (g, idx) in &groups {
            let stat = |f: &dyn Fn(&[f64]) -> f64| -> Vec<f64> {
                (0..times.len())
                    .map(|k| {
                        let t = solution.temperatures_at_step(k);
                        let v: Vec<f64> = idx.iter().map(|&i| t[i] - CELSIUS_OFFSET).collect();
                        f(&v)
                    })
                    .collect()
            };
            let mean = stat(&|v| v.iter().sum::<f64>() / v.len() as f64);
            panel = panel.series(format!("{g} (mean of {})", idx.len()), &times, &mean);
        }
        TimeSeriesFigure::new(format!("{}: {} (group means)", structure.name(), env.title))
            .x_label("time (s)")
            .size(1400, 700)
            .panel(panel)
            .save_png(path)?;
    }
    let last = solution.temperatures_at(end);
    let (member_t, cable_t) = (
        map.member_temperatures(&last),
        map.cable_temperatures(&last),
    );
    if let Some(path) = &args.temps_out {
        let mut text = String::from("name,temperature_k\n");
        for (m, t) in structure.members().iter().zip(&member_t) {
            text.push_str(&format!("{},{t}\n", m.name));
        }
        for (c, t) in structure.cables().iter().zip(&cable_t) {
            text.push_str(&format!("{},{t}\n", c.name));
        }
        std::fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
    }
    let item =
        |name: &str, group: &str, t: f64| json!({"name": name, "group": group, "temperature_k": t});
    let members: Vec<_> = structure
        .members()
        .iter()
        .zip(&member_t)
        .map(|(m, &t)| item(&m.name, &m.group, t))
        .chain(
            structure
                .cables()
                .iter()
                .zip(&cable_t)
                .map(|(c, &t)| item(&c.name, &c.group, t)),
        )
        .collect();
    let fittings: Vec<_> = structure
        .nodes()
        .iter()
        .zip(&map.fittings)
        .filter_map(|(n, f)| {
            f.map(|i| item(&n.name, n.group.as_deref().unwrap_or("fitting"), last[i]))
        })
        .collect();
    if args.json {
        let out = json!({
            "t": end,
            "structure": structure.name(),
            "environment": env.title,
            "thermal_nodes": network.nodes().len(),
            "steps": solution.times().len() - 1,
            "members": members,
            "fittings": fittings,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{}: {} thermal nodes, {} steps to t = {end} s ({})",
            structure.name(),
            network.nodes().len(),
            solution.times().len() - 1,
            env.title
        );
        let mut by_group: BTreeMap<&str, Vec<f64>> = BTreeMap::new();
        for n in network.nodes().iter().zip(&last) {
            by_group
                .entry(&n.0.group)
                .or_default()
                .push(n.1 - CELSIUS_OFFSET);
        }
        for (g, v) in by_group {
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            println!(
                "  {g:>12}: {:3} nodes, mean {mean:8.3} degC (min {lo:8.3}, max {hi:8.3})",
                v.len()
            );
        }
    }
    Ok(())
}
