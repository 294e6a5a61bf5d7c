//! `creak statics FILE`: linear statics under a temperature change.

use std::collections::BTreeMap;
use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;

use crate::{usage, CliError};
use thermal_creak::fe::{self, StaticsOptions, ThermalLoad};
use thermal_creak::structure::Structure;

/// Arguments of `creak statics`.
#[derive(Args, Debug)]
#[command(
    after_help = "Example: creak statics urdf/slip_joint.urdf --delta-t 10 --json\n\
    Temperatures CSV: header `name,temperature` (K); name = a member or cable, `group:NAME`, or `*`."
)]
pub struct StaticsArgs {
    /// The URDF file.
    pub file: PathBuf,
    /// Uniform temperature change T - T_ref, K.
    #[arg(
        long,
        allow_hyphen_values = true,
        conflicts_with = "temps",
        required_unless_present = "temps",
        value_parser = crate::finite_f64
    )]
    pub delta_t: Option<f64>,
    /// Absolute member temperatures (K) from a CSV file.
    #[arg(long)]
    pub temps: Option<PathBuf>,
    /// Slip offset at a friction joint, NAME=METRES (repeatable).
    #[arg(long = "slip", value_name = "NAME=OFFSET")]
    pub slip: Vec<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Read a temperatures CSV into a thermal load.
pub fn read_temps(s: &Structure, path: &PathBuf) -> Result<ThermalLoad, CliError> {
    let mut rdr = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| usage(anyhow!("{}: {e}", path.display())))?;
    let mut by_name: BTreeMap<String, f64> = BTreeMap::new();
    for (i, rec) in rdr.records().enumerate() {
        let rec = rec.map_err(|e| usage(anyhow!("{}: {e}", path.display())))?;
        let line = i + 2;
        let (Some(n), Some(t)) = (rec.get(0), rec.get(1)) else {
            return Err(usage(anyhow!(
                "{}:{line}: expected `name,temperature`",
                path.display()
            )));
        };
        let t: f64 = t
            .parse()
            .ok()
            .filter(|t: &f64| t.is_finite() && *t > 0.0)
            .ok_or_else(|| {
                usage(anyhow!(
                    "{}:{line}: temperature `{t}` is not a positive number of kelvin",
                    path.display()
                ))
            })?;
        by_name.insert(n.to_string(), t);
    }
    let pick = |name: &str, group: &str| {
        by_name
            .get(name)
            .or_else(|| by_name.get(&format!("group:{group}")))
            .or_else(|| by_name.get("*"))
            .copied()
            .ok_or_else(|| {
                usage(anyhow!(
                    "{}: no temperature for `{name}` (give it, `group:{group}` or `*`)",
                    path.display()
                ))
            })
    };
    let members = s
        .members()
        .iter()
        .map(|m| pick(&m.name, &m.group))
        .collect::<Result<Vec<_>, _>>()?;
    let cables = s
        .cables()
        .iter()
        .map(|c| pick(&c.name, &c.group))
        .collect::<Result<Vec<_>, _>>()?;
    ThermalLoad::from_temperatures(s, &members, &cables).map_err(usage)
}

/// Run `creak statics`.
pub fn run(args: StaticsArgs) -> Result<(), CliError> {
    let s = crate::check::load(&args.file)?;
    let load = match (&args.temps, args.delta_t) {
        (Some(p), _) => read_temps(&s, p)?,
        (None, Some(dt)) => ThermalLoad::uniform(&s, dt),
        (None, None) => return Err(usage(anyhow!("give --delta-t or --temps"))),
    };
    let mut offsets: Vec<f64> = s
        .friction_joints()
        .iter()
        .map(|j| j.initial_offset)
        .collect();
    for spec in &args.slip {
        let (n, v) = spec
            .split_once('=')
            .ok_or_else(|| usage(anyhow!("--slip `{spec}`: expected NAME=OFFSET")))?;
        let j = s
            .friction_joint_by_name(n)
            .ok_or_else(|| usage(anyhow!("--slip: no friction joint `{n}`")))?;
        offsets[j.0] = v
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| usage(anyhow!("--slip `{spec}`: `{v}` is not a number of metres")))?;
    }
    let r = fe::statics(
        &s,
        &load,
        &StaticsOptions {
            slip_offsets: Some(offsets),
            ..Default::default()
        },
    )
    .map_err(usage)?;
    let to_dt = |f: Option<f64>| f.and_then(|x| load.uniform.map(|dt| x * dt));
    let members: Vec<_> = r
        .members
        .iter()
        .map(|m| {
            let mm = s.member(m.id);
            json!({"name": mm.name, "group": mm.group, "force": m.force, "thermal_force": m.thermal_force})
        })
        .collect();
    let cables: Vec<_> = r
        .cables
        .iter()
        .map(|c| {
            let cc = s.cable(c.id);
            json!({"name": cc.name, "group": cc.group, "tension": c.tension, "thermal_tension": c.thermal_tension,
                   "slack": c.slack, "slack_load_factor": c.slack_factor, "slack_delta_t": to_dt(c.slack_factor)})
        })
        .collect();
    let joints: Vec<_> = r
        .joints
        .iter()
        .map(|j| {
            let jj = s.friction_joint(j.id);
            json!({"name": jj.name, "interface_force": j.interface_force, "thermal_interface_force": j.thermal_interface_force,
                   "transverse_force": j.transverse_force, "static_limit": j.static_limit,
                   "slip_load_factor": j.slip_factor, "slip_delta_t": to_dt(j.slip_factor),
                   "slip_delta_t_reverse": to_dt(j.slip_factor_reverse)})
        })
        .collect();
    let buckling: Vec<_> = r
        .buckling
        .iter()
        .map(|b| json!({"name": s.member(b.id).name, "euler_load": b.euler_load, "compression": b.compression, "load_ratio": b.load_ratio}))
        .collect();
    let reactions: Vec<_> = r
        .reactions
        .iter()
        .map(|x| json!({"node": s.node(x.node).name, "force": [x.force.x, x.force.y, x.force.z]}))
        .collect();
    let stability = fe::stability(&s, &r);
    warn_unstable(&stability);
    if args.json {
        let stability = match &stability {
            Ok(st) => json!({"load_factor": st.load_factor, "dominant_node": st.dominant_node,
                             "equations": st.equations}),
            Err(e) => json!({"skipped": e.to_string()}),
        };
        let v = json!({"members": members, "cables": cables, "joints": joints, "buckling": buckling,
                       "stability": stability,
                       "reactions": reactions, "cable_iterations": r.cable_iterations});
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("member forces (N, tension positive):");
    for m in &r.members {
        let mm = s.member(m.id);
        println!(
            "  {:<28} {:<12} {:>14.6e}  thermal {:>14.6e}",
            mm.name, mm.group, m.force, m.thermal_force
        );
    }
    for c in &r.cables {
        let cc = s.cable(c.id);
        println!(
            "  cable {:<22} {:<12} {:>14.6e}{}  slack at dT {}",
            cc.name,
            cc.group,
            c.tension,
            if c.slack { " SLACK" } else { "" },
            to_dt(c.slack_factor)
                .map(|x| format!("{x:.4} K"))
                .unwrap_or_else(|| "-".into())
        );
    }
    for j in &r.joints {
        let jj = s.friction_joint(j.id);
        println!(
            "joint {}: interface force {:.6e} N (Fs {} N), slips at dT {} (reverse {})",
            jj.name,
            j.interface_force,
            j.static_limit,
            to_dt(j.slip_factor)
                .map(|x| format!("{x:.6} K"))
                .unwrap_or_else(|| "-".into()),
            to_dt(j.slip_factor_reverse)
                .map(|x| format!("{x:.6} K"))
                .unwrap_or_else(|| "-".into())
        );
    }
    if let Some(b) = r
        .buckling
        .iter()
        .max_by(|a, b| a.load_ratio.total_cmp(&b.load_ratio))
    {
        println!(
            "most loaded strut: {} compression {:.4e} N of Euler {:.4e} N (ratio {:.4})",
            s.member(b.id).name,
            b.compression,
            b.euler_load,
            b.load_ratio
        );
    }
    print_stability(&stability);
    Ok(())
}

/// Warn when the statics state is past its linear buckling load.
fn warn_unstable(stability: &Result<fe::Stability, fe::FeError>) {
    if let Ok(fe::Stability {
        load_factor: Some(lambda),
        ..
    }) = stability
    {
        if *lambda <= 1.0 {
            eprintln!(
                "warning: the structure is not stable in this state: its forces exceed the \
                 linear buckling load (load factor {lambda:.4} <= 1); a geometrically \
                 nonlinear run (the rapier scene) will not hold it"
            );
        }
    }
}

/// The stability line of the text output.
fn print_stability(stability: &Result<fe::Stability, fe::FeError>) {
    match stability {
        Ok(st) => match st.load_factor {
            Some(lambda) => println!(
                "stability (geometric stiffness, {} equations): the forces x {lambda:.4} buckle \
                 the structure (mode largest at node {})",
                st.equations,
                st.dominant_node.as_deref().unwrap_or("-")
            ),
            None => println!(
                "stability (geometric stiffness, {} equations): no compression can buckle it",
                st.equations
            ),
        },
        Err(e) => println!("stability: not checked ({e})"),
    }
}
