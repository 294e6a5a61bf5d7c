//! `creak reduce FILE --joint NAME`: creak-element parameters of a friction joint.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::Args;
use serde_json::json;

use crate::{usage, CliError};
use thermal_creak::fe::ThermalLoad;
use thermal_creak::reduce::{reduce, reduce_seat, ReduceOptions, SeatElementParams};

/// Arguments of `creak reduce`.
#[derive(Args, Debug)]
#[command(after_help = "Example: creak reduce urdf/slip_joint.urdf --joint right_bolt --json")]
pub struct ReduceArgs {
    /// The URDF file.
    pub file: PathBuf,
    /// The friction joint.
    #[arg(long)]
    pub joint: String,
    /// Uniform temperature change defining x1t and x2t, K (default 1).
    #[arg(value_parser = crate::finite_f64, long, allow_hyphen_values = true, conflicts_with = "temps")]
    pub delta_t: Option<f64>,
    /// Member temperatures (CSV, as for `creak statics`) defining x1t and x2t.
    #[arg(long)]
    pub temps: Option<PathBuf>,
    /// Number of attached (pin-side) modes reported.
    #[arg(long, default_value_t = 12)]
    pub modes: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Run `creak reduce`.
pub fn run(args: ReduceArgs) -> Result<(), CliError> {
    let s = crate::check::load(&args.file)?;
    let j = s.friction_joint_by_name(&args.joint).ok_or_else(|| {
        let names: Vec<&str> = s
            .friction_joints()
            .iter()
            .map(|j| j.name.as_str())
            .collect();
        usage(anyhow!(
            "no friction joint `{}` (joints: {})",
            args.joint,
            names.join(", ")
        ))
    })?;
    let load = match (&args.temps, args.delta_t) {
        (Some(p), _) => crate::statics::read_temps(&s, p)?,
        (None, Some(dt)) => ThermalLoad::uniform(&s, dt),
        (None, None) => ThermalLoad::uniform(&s, 1.0),
    };
    if s.friction_joints()[j.0].kind.is_rotation() {
        let r = reduce_seat(&s, j, Some(&load)).map_err(usage)?;
        print_seat(&args, &r)?;
        return Ok(());
    }
    let r = reduce(
        &s,
        j,
        &ReduceOptions {
            load: Some(load),
            attached_modes: args.modes,
            ..Default::default()
        },
    )
    .map_err(usage)?;
    if args.json {
        let v = json!({
            "joint": args.joint,
            "kappa": r.kappa, "alpha_r": finite(r.alpha_r), "fk": r.fk, "mu": r.mu, "omega": r.omega,
            "k1": r.k1, "k2": r.k2, "fs": r.fs, "fk_force": r.fk_force, "m1": r.m1, "m1_mode": r.m1_mode, "m2": r.m2,
            "x_star": r.x_star, "x1t": r.x1t, "x2t": r.x2t, "xi1t": r.xi1t,
            "xi1t_cr": finite(r.xi1t_cr), "critical_load_factor": finite(r.critical_load_factor),
            "critical_load_factor_reverse": finite(r.critical_load_factor_reverse),
            "reference_interface_force": r.reference_force,
            "pin_mode_hz": r.pin_mode_hz, "pin_mode_mac": r.pin_mode_mac,
            "element_interface_force": r.element_force, "fe_interface_force": r.fe_force,
            "attached_modes": r.attached.iter().map(|a| json!({
                "frequency_hz": a.frequency_hz, "participation": a.participation,
                "interface_mass": finite(a.interface_mass), "mac": a.mac})).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("joint {}: creak element", args.joint);
        println!(
            "  k1 {:.6e} N/m, k2 {:.6e} N/m, kappa {:.6}",
            r.k1, r.k2, r.kappa
        );
        println!(
            "  x1t {:.6e} m, x2t {:.6e} m, alpha_r {:.6}",
            r.x1t, r.x2t, r.alpha_r
        );
        println!(
            "  Fs {:.6e} N, Fk {:.6e} N, fk {:.6}, x* {:.6e} m",
            r.fs, r.fk_force, r.fk, r.x_star
        );
        println!(
            "  m1 {:.6e} kg (Ritz; closest pin mode {:.3} Hz, MAC {:.3}, interface mass {:.6e} kg)",
            r.m1, r.pin_mode_hz, r.pin_mode_mac, r.m1_mode
        );
        println!("  m2 {:.6e} kg, mu {:.6}", r.m2, r.mu);
        println!("  omega {:.6e} rad/s", r.omega);
        if r.reference_force == 0.0 {
            println!(
                "  xi1t per load {:.6}, xi1t_cr {:.6}: first slip at {:.6} x the load",
                r.xi1t, r.xi1t_cr, r.critical_load_factor
            );
        } else {
            println!(
                "  xi1t per load {:.6}, xi1t_cr {:.6} (unstressed element)",
                r.xi1t, r.xi1t_cr
            );
            println!(
                "  interface force at T_ref {:.6e} N (cable pretension, initial offsets): first slip at {:.6} x the load (reverse {:.6})",
                r.reference_force, r.critical_load_factor, r.critical_load_factor_reverse
            );
        }
        println!(
            "  stuck interface force per load: element {:.6e} N, full FE {:.6e} N",
            r.element_force, r.fe_force
        );
    }
    Ok(())
}

/// `None` for a value JSON cannot hold (infinite, NaN).
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Print a seat's rotational creak element.
fn print_seat(args: &ReduceArgs, r: &SeatElementParams) -> Result<(), CliError> {
    if args.json {
        let v = json!({
            "joint": args.joint, "kind": r.kind.name(), "units": {
                "stiffness": "N m/rad", "rotation": "rad", "moment": "N m", "inertia": "kg m^2",
                "normal_load": "N"},
            "direction": r.direction,
            "k1": finite(r.k1), "k1_rigid": !r.k1.is_finite(), "k2": r.k2, "k_series": r.k_series,
            "kappa": r.kappa, "x1t": r.x1t, "x2t": r.x2t, "alpha_r": finite(r.alpha_r),
            "normal_load": r.normal_load, "normal_load_per_load": r.normal_load_per_load,
            "ms": r.ms, "mk": r.mk, "fk": r.fk,
            "m1": finite(r.m1), "m2": r.m2, "omega1": finite(r.omega1), "omega2": r.omega2,
            "reference_moment": r.reference_moment, "element_moment": r.element_moment,
            "fe_moment": r.fe_moment,
            "critical_load_factor": finite(r.critical_load_factor),
            "critical_load_factor_reverse": finite(r.critical_load_factor_reverse),
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    let [dx, dy, dz] = r.direction;
    println!(
        "joint {}: {} seat, rotational creak element about ({dx:.6}, {dy:.6}, {dz:.6})",
        args.joint,
        r.kind.name()
    );
    if r.k1.is_finite() {
        println!(
            "  k1 {:.6e} N m/rad, k2 {:.6e} N m/rad, kappa {:.6}",
            r.k1, r.k2, r.kappa
        );
    } else {
        println!(
            "  k1 rigid (the socket is held), k2 {:.6e} N m/rad: a single-DOF element",
            r.k2
        );
    }
    println!(
        "  x1t {:.6e} rad, x2t {:.6e} rad, alpha_r {:.6}",
        r.x1t, r.x2t, r.alpha_r
    );
    println!(
        "  normal load {:.6e} N at T_ref ({:+.6e} N per load): Ms {:.6e} N m, Mk {:.6e} N m, fk {:.6}",
        r.normal_load, r.normal_load_per_load, r.ms, r.mk, r.fk
    );
    println!(
        "  m1 {:.6e} kg m^2, m2 {:.6e} kg m^2 (Rayleigh-Ritz, consistent mass); omega1 {:.6e} rad/s, omega2 {:.6e} rad/s",
        r.m1, r.m2, r.omega1, r.omega2
    );
    println!(
        "  stuck moment about the slip direction: at T_ref {:.6e} N m; per load: element {:.6e} N m, full FE {:.6e} N m",
        r.reference_moment, r.element_moment, r.fe_moment
    );
    println!(
        "  first slip at {} x the load (reverse {}), with the load-dependent limit",
        fmt_factor(r.critical_load_factor),
        fmt_factor(r.critical_load_factor_reverse)
    );
    Ok(())
}

/// A load factor, or `never`.
fn fmt_factor(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.6}")
    } else {
        "never".into()
    }
}
