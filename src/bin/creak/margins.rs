//! `creak margins`: every friction joint's demand against its limit through a thermal
//! environment, all joints stuck (quasi-static linear statics at each thermal step).

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use serde_json::json;

use thermal_creak::fe::{self, StaticsOptions, ThermalLoad};
use thermal_creak::plot::{Panel, TimeSeriesFigure};
use thermal_creak::structure::{SlipKind, Structure};
use thermal_creak::thermal::{
    network_from_structure, Environment, GradientHistory, SectionGradients, StructureThermalMap,
    ThermalSolution, ThermalSolver,
};

use crate::{usage, CliError};

/// Demand against limit of every friction joint (axial sliders and seats) through an
/// environment, every joint stuck from T_ref: the margin a joint has before it slips.
#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  creak margins urdf/ipex_seats.urdf --env scenarios/ipex_sunrise.toml --json\n  creak margins urdf/mode_seats.urdf --env scenarios/mode_convection.toml --every 60 --csv out/m.csv --plot out/m.png"
)]
pub struct MarginsArgs {
    /// The structure (URDF with the creak: extension).
    file: PathBuf,
    /// The environment file (TOML).
    #[arg(long)]
    env: PathBuf,
    /// Evaluate every this many seconds (default: every thermal step).
    #[arg(value_parser = crate::finite_f64, long)]
    every: Option<f64>,
    /// Solve up to this time (s; default: the environment's duration).
    #[arg(value_parser = crate::finite_f64, long)]
    t_end: Option<f64>,
    /// Write the history (`t_s,joint,kind,demand,limit,normal_load_n,ratio`) as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Plot demand / limit of every joint against time (PNG).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Let seats over their static limit slip quasi-statically (each along its moment until
    /// it carries its kinetic limit) and carry the slips on; list them as events with the
    /// modal content of the slip. Seats only: an axial joint over its limit is reported
    /// (`first_breakaway_t_s`), not slipped (`creak run` slips those).
    #[arg(long)]
    slip: bool,
    /// Modes used for an event's modal content (with --slip).
    #[arg(long, default_value_t = 60)]
    modes: usize,
    /// Nodes where an event's modal content is read (comma-separated link names; default:
    /// the slipping seat's pin node).
    #[arg(long, value_delimiter = ',')]
    response_nodes: Vec<String>,
    /// Only modes in this band count for an event's dominant frequencies (`LO,HI` in Hz,
    /// e.g. a sensor's pass band).
    #[arg(long, value_parser = parse_band)]
    band: Option<(f64, f64)>,
    /// Leave out the sun-driven through-section differences of frame members (by default
    /// each frame member with a conductivity gets one when the environment has a sun).
    #[arg(long)]
    no_gradients: bool,
    /// Print JSON on stdout.
    #[arg(long)]
    json: bool,
}

/// `LO,HI` in Hz with `0 <= LO < HI`.
fn parse_band(v: &str) -> Result<(f64, f64), String> {
    let parts: Vec<&str> = v.split(',').collect();
    let [lo, hi] = parts[..] else {
        return Err(format!("`{v}`: give LO,HI in Hz"));
    };
    let lo = crate::finite_f64(lo)?;
    let hi = crate::finite_f64(hi)?;
    if lo >= 0.0 && hi > lo {
        Ok((lo, hi))
    } else {
        Err(format!("`{v}`: need 0 <= LO < HI (Hz)"))
    }
}

/// One joint's history.
struct JointHistory {
    demand: Vec<f64>,
    limit: Vec<f64>,
    normal: Vec<f64>,
}

/// Run `creak margins`.
pub fn run(args: MarginsArgs) -> Result<(), CliError> {
    let s = thermal_creak::urdf::load_file(&args.file).map_err(usage)?;
    if s.friction_joints().is_empty() {
        return Err(usage(anyhow::anyhow!(
            "{}: the structure has no friction joints",
            args.file.display()
        )));
    }
    let env = Environment::from_file(&args.env).map_err(usage)?;
    let (network, map) = network_from_structure(&s, Some(&env)).map_err(usage)?;
    let solver = ThermalSolver::new(&network, &env).map_err(usage)?;
    let end = args.t_end.unwrap_or(env.duration);
    if !(end > 0.0) {
        return Err(usage(anyhow::anyhow!(
            "--t-end = {end} must be a time > 0 s"
        )));
    }
    if let Some(e) = args.every {
        if !(e > 0.0 && e <= end) {
            return Err(usage(anyhow::anyhow!(
                "--every = {e} must be in (0, t_end = {end}] s"
            )));
        }
    }
    let solution = solver.solve_until(end).map_err(usage)?;
    let times: Vec<f64> = match args.every {
        None => solution.times().to_vec(),
        Some(e) => {
            let n = (end / e).floor() as usize;
            (0..=n).map(|k| k as f64 * e).collect()
        }
    };
    let response = response_nodes(&s, &args)?;
    let modes = if args.slip {
        Some(
            fe::modes(
                &s,
                &fe::ModeOptions {
                    count: args.modes.max(1),
                    ..Default::default()
                },
            )
            .context("modes of the stuck structure")?,
        )
    } else {
        None
    };
    let gradients = (!args.no_gradients)
        .then(|| SectionGradients::new(&s, &network, &map, &env))
        .filter(|g| !g.is_empty())
        .map(|g| g.history(&env, &solution));
    let step = SeatSlipper {
        s: &s,
        modes: modes.as_ref(),
        response: &response,
        band: args.band.unwrap_or((0.0, f64::INFINITY)),
    };
    let sampled = step.sample_all(&map, &solution, gradients.as_ref(), &times, args.slip)?;
    let (hist, events, stopped) = (sampled.hist, sampled.events, sampled.stopped);
    let done = hist.first().map_or(0, |h| h.demand.len());
    let times = &times[..done];
    if done == 0 {
        return Err(CliError::Run(
            stopped.unwrap_or_else(|| anyhow::anyhow!("no sample")),
        ));
    }
    if let Some(path) = &args.csv {
        write_csv(path, &s, times, &hist)?;
    }
    if let Some(path) = &args.plot {
        plot_margins(path, &s, &env.title, times, &hist)?;
    }
    let mut summary: Vec<_> = s
        .friction_joints()
        .iter()
        .zip(&hist)
        .map(|(j, h)| joint_summary(j, h, times))
        .collect();
    if args.slip {
        // Relaxed states never stay over the limit: the events say when a joint broke away.
        for v in summary.iter_mut() {
            let first = events
                .iter()
                .find(|e| e["joint"] == v["joint"])
                .map(|e| e["t_s"].clone());
            let count = events.iter().filter(|e| e["joint"] == v["joint"]).count();
            v["first_breakaway_t_s"] = first.unwrap_or(serde_json::Value::Null);
            v["slips"] = json!(count);
        }
    }
    if args.json {
        let out = json!({
            "structure": s.name(),
            "environment": env.title,
            "samples": times.len(),
            "stopped_at_t_s": stopped.as_ref().map(|_| times.last()),
            "stopped_because": stopped.as_ref().map(|e| format!("{e:#}")),
            "t_end_s": end,
            "max_gradient_k": gradients.as_ref().map(|g| g.max_magnitude()),
            "joints": summary,
            "events": events,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        if let Some(g) = &gradients {
            println!(
                "through-section differences of the frame members in the sun: up to {:.4} K",
                g.max_magnitude()
            );
        }
        print_table(&s, &summary);
        if args.slip {
            print_events(&events);
        }
    }
    match stopped {
        None => Ok(()),
        Some(e) => Err(CliError::Run(e.context(format!(
            "stopped after t = {} s ({} of the requested samples reported above)",
            times.last().copied().unwrap_or(0.0),
            times.len()
        )))),
    }
}

/// What the samples gave: per-joint histories, the slips, and the error that stopped them.
struct Sampled {
    hist: Vec<JointHistory>,
    events: Vec<serde_json::Value>,
    stopped: Option<anyhow::Error>,
}

impl SeatSlipper<'_> {
    /// Statics at every time of `times` (temperatures from `solution`, through-section
    /// gradients from `gradients`); a failing sample stops the loop, keeping the others.
    fn sample_all(
        &self,
        map: &StructureThermalMap,
        solution: &ThermalSolution,
        gradients: Option<&GradientHistory>,
        times: &[f64],
        slip: bool,
    ) -> Result<Sampled, CliError> {
        let s = self.s;
        let mut opts = StaticsOptions::default();
        let mut events = Vec::new();
        let mut hist: Vec<JointHistory> = (0..s.friction_joints().len())
            .map(|_| JointHistory {
                demand: Vec::with_capacity(times.len()),
                limit: Vec::with_capacity(times.len()),
                normal: Vec::with_capacity(times.len()),
            })
            .collect();
        let mut stopped = None;
        for &t in times {
            let temps = solution.temperatures_at(t);
            let members = map.member_temperatures(&temps);
            let cables = map.cable_temperatures(&temps);
            let mut load = ThermalLoad::from_temperatures(s, &members, &cables).map_err(usage)?;
            if let Some(g) = gradients {
                load.gradients = g.at(t);
            }
            let r = match self.at(t, &load, &mut opts, slip, &mut events) {
                Ok(r) => r,
                Err(e) => {
                    // Keep what was computed: report up to here, then fail.
                    stopped = Some(e);
                    break;
                }
            };
            for (h, j) in hist.iter_mut().zip(&r.joints) {
                h.demand.push(j.demand);
                h.limit.push(j.static_limit);
                h.normal.push(j.normal_load.unwrap_or(f64::NAN));
            }
        }
        Ok(Sampled {
            hist,
            events,
            stopped,
        })
    }
}

/// One sample's statics; with `slip`, the seats relaxed and their slips pushed as events.
struct SeatSlipper<'a> {
    s: &'a Structure,
    modes: Option<&'a fe::Modes>,
    response: &'a [thermal_creak::structure::NodeId],
    band: (f64, f64),
}

impl SeatSlipper<'_> {
    fn at(
        &self,
        t: f64,
        load: &ThermalLoad,
        opts: &mut StaticsOptions,
        slip: bool,
        events: &mut Vec<serde_json::Value>,
    ) -> anyhow::Result<fe::StaticsResult> {
        if !slip {
            return fe::statics(self.s, load, opts)
                .with_context(|| format!("statics at t = {t} s"));
        }
        let (r, slips) = fe::relax_seats(self.s, load, opts)
            .with_context(|| format!("seat slips at t = {t} s"))?;
        for slip in slips {
            let pin = self.s.friction_joints()[slip.joint.0].pin;
            let nodes = if self.response.is_empty() {
                vec![pin]
            } else {
                self.response.to_vec()
            };
            let content = match self.modes {
                Some(m) => {
                    fe::seat_release_response(self.s, m, slip.joint, &slip.rotation, &nodes)?
                }
                None => Vec::new(),
            };
            let (lo, hi) = self.band;
            let content: Vec<_> = content
                .into_iter()
                .filter(|m| m.frequency_hz >= lo && m.frequency_hz <= hi)
                .collect();
            events.push(event_json(self.s, t, &slip, &content));
        }
        Ok(r)
    }
}

/// One quasi-static seat slip as JSON, with the three modes that ring hardest at the
/// response nodes.
fn event_json(
    s: &Structure,
    t: f64,
    slip: &fe::SeatSlip,
    content: &[fe::ReleaseMode],
) -> serde_json::Value {
    let mut top: Vec<&fe::ReleaseMode> = content.iter().filter(|m| m.frequency_hz > 0.0).collect();
    top.sort_by(|a, b| b.acceleration.total_cmp(&a.acceleration));
    let total: f64 = content.iter().map(|m| m.acceleration.powi(2)).sum();
    json!({
        "t_s": t,
        "joint": s.friction_joints()[slip.joint.0].name,
        "slip_rad": slip.rotation.norm(),
        "demand_before_n_m": slip.demand_before,
        "demand_after_n_m": slip.demand_after,
        "static_limit_n_m": slip.static_limit,
        "normal_load_n": slip.normal_load,
        "energy_j": slip.energy,
        "dominant_modes": top.iter().take(6).map(|m| json!({
            "frequency_hz": m.frequency_hz,
            "acceleration_m_s2": m.acceleration,
            "share": if total > 0.0 { m.acceleration.powi(2) / total } else { 0.0 },
        })).collect::<Vec<_>>(),
    })
}

fn print_events(events: &[serde_json::Value]) {
    println!("{} quasi-static seat slip(s)", events.len());
    for e in events {
        let modes: Vec<String> = e["dominant_modes"]
            .as_array()
            .map(|a| {
                a.iter()
                    .take(3)
                    .map(|m| {
                        format!(
                            "{:.1} Hz ({:.0} %)",
                            m["frequency_hz"].as_f64().unwrap_or(f64::NAN),
                            100.0 * m["share"].as_f64().unwrap_or(f64::NAN)
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        println!(
            "  t {:>8.2} s  {:<26} slip {:.3e} rad  M {:.4} -> {:.4} N m  E {:.3e} J  modes: {}",
            e["t_s"].as_f64().unwrap_or(f64::NAN),
            e["joint"].as_str().unwrap_or(""),
            e["slip_rad"].as_f64().unwrap_or(f64::NAN),
            e["demand_before_n_m"].as_f64().unwrap_or(f64::NAN),
            e["demand_after_n_m"].as_f64().unwrap_or(f64::NAN),
            e["energy_j"].as_f64().unwrap_or(f64::NAN),
            modes.join(", ")
        );
    }
}

/// The `--response-nodes` as node ids (exit 2 naming an unknown one).
fn response_nodes(
    s: &Structure,
    args: &MarginsArgs,
) -> Result<Vec<thermal_creak::structure::NodeId>, CliError> {
    args.response_nodes
        .iter()
        .map(|n| {
            s.node_by_name(n).ok_or_else(|| {
                usage(anyhow::anyhow!(
                    "--response-nodes: `{n}` is not a node link of {}",
                    args.file.display()
                ))
            })
        })
        .collect::<Result<_, _>>()
}

/// Demand / static limit of every joint against time (PNG).
fn plot_margins(
    path: &std::path::Path,
    s: &Structure,
    title: &str,
    times: &[f64],
    hist: &[JointHistory],
) -> anyhow::Result<()> {
    let mut panel = Panel::new("demand / static limit");
    for (j, h) in s.friction_joints().iter().zip(hist) {
        let ratio: Vec<f64> = h.demand.iter().zip(&h.limit).map(|(d, l)| d / l).collect();
        panel = panel.series(j.name.clone(), times, &ratio);
    }
    TimeSeriesFigure::new(format!("{}: joint margins, {title}", s.name()))
        .x_label("time (s)")
        .size(1400, 700)
        .panel(panel)
        .save_png(path)?;
    Ok(())
}

/// Units of a joint's demand and limit.
fn unit(kind: SlipKind) -> &'static str {
    if kind.is_rotation() {
        "N m"
    } else {
        "N"
    }
}

/// The summary of one joint: the largest demand / limit and when, the first breakaway,
/// the smallest margin, and for a load-dependent joint the friction coefficient at which
/// the largest ratio would just reach breakaway (`mu_s` times that ratio).
fn joint_summary(
    j: &thermal_creak::structure::FrictionJoint,
    h: &JointHistory,
    times: &[f64],
) -> serde_json::Value {
    let ratio: Vec<f64> = h.demand.iter().zip(&h.limit).map(|(d, l)| d / l).collect();
    let (imax, rmax) =
        ratio
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |a, (i, r)| if r > a.1 { (i, r) } else { a },
            );
    let first = ratio.iter().position(|r| *r >= 1.0).map(|i| times[i]);
    let (imin, margin) = h
        .limit
        .iter()
        .zip(&h.demand)
        .map(|(l, d)| l - d)
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |a, (i, m)| if m < a.1 { (i, m) } else { a },
        );
    let mu_to_slip = j.normal_load.map(|n| n.mu_static * rmax);
    json!({
        "joint": j.name,
        "kind": j.kind.name(),
        "unit": unit(j.kind),
        "max_ratio": rmax,
        "max_ratio_t_s": times.get(imax),
        "demand_at_max": h.demand.get(imax),
        "limit_at_max": h.limit.get(imax),
        "normal_load_n_at_max": h.normal.get(imax).filter(|v| v.is_finite()),
        "first_breakaway_t_s": first,
        "smallest_margin": margin,
        "smallest_margin_t_s": times.get(imin),
        "mu_static_to_slip": mu_to_slip,
        "demand_range": [
            h.demand.iter().copied().fold(f64::INFINITY, f64::min),
            h.demand.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        ],
        "normal_load_n_range": [
            h.normal.iter().copied().filter(|v| v.is_finite()).fold(f64::INFINITY, f64::min),
            h.normal.iter().copied().filter(|v| v.is_finite()).fold(f64::NEG_INFINITY, f64::max)
        ],
    })
}

fn print_table(s: &Structure, summary: &[serde_json::Value]) {
    println!(
        "{:<28} {:>5} {:>12} {:>10} {:>12} {:>12} {:>12}",
        "joint", "kind", "max ratio", "at (s)", "demand", "limit", "mu_s to slip"
    );
    for v in summary {
        let num = |k: &str| {
            v[k].as_f64()
                .map_or("-".to_string(), |x| format!("{x:.4e}"))
        };
        println!(
            "{:<28} {:>5} {:>12} {:>10} {:>12} {:>12} {:>12}  ({})",
            v["joint"].as_str().unwrap_or(""),
            v["kind"].as_str().unwrap_or(""),
            num("max_ratio"),
            v["max_ratio_t_s"]
                .as_f64()
                .map_or("-".to_string(), |x| format!("{x:.1}")),
            num("demand_at_max"),
            num("limit_at_max"),
            num("mu_static_to_slip"),
            v["unit"].as_str().unwrap_or("")
        );
    }
    let slipping: Vec<&str> = summary
        .iter()
        .filter(|v| v["first_breakaway_t_s"].is_number())
        .filter_map(|v| v["joint"].as_str())
        .collect();
    if slipping.is_empty() {
        println!(
            "{}: no joint reaches its static limit (every joint stuck from T_ref)",
            s.name()
        );
    } else {
        println!(
            "{}: {} joint(s) reach their static limit: {}",
            s.name(),
            slipping.len(),
            slipping.join(", ")
        );
    }
}

fn write_csv(
    path: &std::path::Path,
    s: &Structure,
    times: &[f64],
    hist: &[JointHistory],
) -> anyhow::Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    w.write_record([
        "t_s",
        "joint",
        "kind",
        "demand",
        "limit",
        "normal_load_n",
        "ratio",
    ])?;
    for (k, t) in times.iter().enumerate() {
        for (j, h) in s.friction_joints().iter().zip(hist) {
            w.write_record([
                format!("{t}"),
                j.name.clone(),
                j.kind.name().to_string(),
                format!("{}", h.demand[k]),
                format!("{}", h.limit[k]),
                format!("{}", h.normal[k]),
                format!("{}", h.demand[k] / h.limit[k]),
            ])?;
        }
    }
    w.flush()?;
    Ok(())
}
