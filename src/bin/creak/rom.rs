//! `creak rom`: the reduced-order creak models.

use std::path::PathBuf;

use anyhow::Context;
use clap::{Args, Subcommand, ValueEnum};

use thermal_creak::load::parse_spec;
use thermal_creak::rom::{
    closed_form, Dimensionless, DimensionlessRun, Initial, RunOptions, SweepRun,
    TransmissibilitySweep,
};

use crate::law_flags::{LawFlags, ParsedLaw};
use crate::{usage, CliError};

/// Reduced-order creak models: `creak rom --element ...` runs one element under a load;
/// `creak rom transmissibility ...` sweeps the transmissibility to an attached structure.
#[derive(Args, Debug)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = "Examples:\n  creak rom --element static --kappa 1 --alpha-r 0.3 --fk 0.96 --load ramp:rate=1e-3 --t-end 6000 --json\n  creak rom --element dynamic --kappa 1 --mu 1 --fk 0.8 --load exp:amp=2,offset=1.78,tau0=100 --t-end 200 --plot exp.png\n  creak rom --element dynamic --kappa 1 --law lugre --fc 0.8 --sigma0 100 --sigma1 5 --vs 0.05 --load ramp:rate=1e-2 --t-end 2000\n  creak rom --element static --alpha-r 0.3 --law iwan --kt 4 --chi -0.5 --beta 0.2 --fk 0.9 --load ramp:rate=1e-2 --t-end 4000\n  creak rom transmissibility --kappa 1 --fk 0.95 --plot h.png\n\nWith --law the joint's law replaces Coulomb friction of ratio --fk: --law coulomb|jenkins|dahl|lugre|iwan takes the flags of `creak hysteresis --law` (--fs defaults to 1, the force unit; --fk to 0.8), in the model's units (forces in Fs, stiffnesses in k1, damping in sqrt(k1 m1), velocities in x* omega). A compliant law (presliding) runs by the stepped integrator; lugre needs --element dynamic."
)]
pub struct RomArgs {
    #[command(subcommand)]
    sub: Option<RomSub>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Subcommand, Debug)]
enum RomSub {
    /// Transmissibility H(omega_c/omega) of a weakly coupled static element to an SDOF structure.
    #[command(
        after_help = "Example:\n  creak rom transmissibility --kappa 1 --fk 0.95 --ratio-min 0.2 --ratio-max 1.3 --points 111 --plot h.png"
    )]
    Transmissibility(TransArgs),
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum ElementArg {
    Static,
    Dynamic,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum InitialArg {
    Steady,
    Rest,
}

#[derive(Args, Debug)]
struct RunArgs {
    /// Element model: static (massless) or dynamic (masses m1, m2).
    #[arg(long, value_enum, required = true)]
    element: Option<ElementArg>,
    /// Stiffness ratio kappa = k2/k1, > 0.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    kappa: f64,
    /// Thermal strain mismatch alpha_r = x2t/x1t.
    #[arg(long = "alpha-r", default_value_t = 0.0, allow_negative_numbers = true)]
    alpha_r: f64,
    /// The joint's friction law (default Coulomb of ratio --fk, default 0.8) and its
    /// parameters, in the model's units: forces in Fs (--fs default 1), stiffnesses in
    /// k1, damping in sqrt(k1 m1), velocities in x* omega.
    #[command(flatten)]
    law: LawFlags,
    /// Mass ratio mu = m2/m1 > 0 (dynamic element).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    mu: f64,
    /// Attached SDOF structure: stiffness ratio kappa0 = K/k1 > 0.
    #[arg(long, allow_negative_numbers = true)]
    kappa0: Option<f64>,
    /// Attached SDOF structure: mass ratio mu0 = M/m1 > 0 (dynamic element).
    #[arg(long, allow_negative_numbers = true)]
    mu0: Option<f64>,
    /// Damping ratio zeta = c1/(2 m1 omega) (static + SDOF: the structure's ratio), >= 0.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    zeta: f64,
    /// gamma = c2/c1 >= 0.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    gamma: f64,
    /// gamma0 = C/c1 >= 0.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    gamma0: f64,
    /// Pin thermal displacement xi1t(tau): ramp:rate=..[,offset=..] | exp:amp=..,offset=..,tau0=.. |
    /// cycle:amp=..,t_on=..,tc=..[,cycles=N] | table:PATH.
    #[arg(long, required = true)]
    load: Option<String>,
    /// Explicit slider thermal displacement xi2t(tau) (same grammar as --load); replaces
    /// alpha_r * xi1t.
    #[arg(long = "load-slider")]
    load_slider: Option<String>,
    /// End of the run (dimensionless time tau).
    #[arg(long = "t-end", required = true, allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Initial condition: steady (forced response, no free vibration) or rest.
    #[arg(long, value_enum, default_value_t = InitialArg::Steady)]
    initial: InitialArg,
    /// Sampling interval of the histories for --csv/--plot (default: t_end/4000, refined
    /// to 16 samples per period of the fastest mode, at most 200000 samples).
    #[arg(long = "sample-dt", allow_negative_numbers = true)]
    sample_dt: Option<f64>,
    /// Stop after this many slips.
    #[arg(long = "max-slips")]
    max_slips: Option<usize>,
    /// Print one JSON object on stdout.
    #[arg(long)]
    json: bool,
    /// Write the sampled histories as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Write a PNG of the histories.
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct TransArgs {
    /// Stiffness ratio kappa = k2/k1 > 0.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    kappa: f64,
    /// Friction ratio fk = Fk/Fs in (0, 1).
    #[arg(long, default_value_t = 0.95, allow_negative_numbers = true)]
    fk: f64,
    /// Coupling stiffness ratio kappa0 = K/k1 (weak coupling, << 1).
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    kappa0: f64,
    /// Structural damping ratio > 0.
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    zeta: f64,
    /// Smallest omega_c/omega.
    #[arg(
        long = "ratio-min",
        default_value_t = 0.2,
        allow_negative_numbers = true
    )]
    ratio_min: f64,
    /// Largest omega_c/omega.
    #[arg(
        long = "ratio-max",
        default_value_t = 1.3,
        allow_negative_numbers = true
    )]
    ratio_max: f64,
    /// Number of ratios.
    #[arg(long, default_value_t = 111)]
    points: usize,
    /// Print JSON on stdout.
    #[arg(long)]
    json: bool,
    /// Write a PNG of H against omega_c/omega.
    #[arg(long)]
    plot: Option<PathBuf>,
}

/// Append a line to the output buffer.
macro_rules! outln {
    ($o:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($o, $($arg)*);
    }};
}

/// Write the buffered output to stdout; a closed pipe (`creak ... | head`) is not an error.
fn emit(text: &str) -> Result<(), CliError> {
    use std::io::Write as _;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Run(
            anyhow::Error::new(e).context("cannot write to stdout"),
        )),
    }
}

/// Run `creak rom`.
pub fn run(args: RomArgs) -> Result<(), CliError> {
    match args.sub {
        Some(RomSub::Transmissibility(t)) => transmissibility(t),
        None => run_element(args.run),
    }
}

fn run_element(a: RunArgs) -> Result<(), CliError> {
    let element = a
        .element
        .ok_or_else(|| usage(anyhow::anyhow!("--element static|dynamic is required")))?;
    let spec = a
        .load
        .clone()
        .ok_or_else(|| usage(anyhow::anyhow!("--load SPEC is required")))?;
    let t_end = a
        .t_end
        .ok_or_else(|| usage(anyhow::anyhow!("--t-end is required")))?;
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(usage(anyhow::anyhow!(
            "parameter `t-end` = {t_end} is outside its allowed range (0, inf)"
        )));
    }
    if let Some(dt) = a.sample_dt {
        if !(dt.is_finite() && dt > 0.0 && t_end / dt <= 1e7) {
            return Err(usage(anyhow::anyhow!(
                "parameter `sample-dt` = {dt} is outside its allowed range [t_end/1e7, inf)"
            )));
        }
    }
    let load = parse_spec(&spec).map_err(usage)?;
    let (law, fk) = joint_law(&a.law, element)?;
    let mut dims = match element {
        ElementArg::Static => Dimensionless::static_element(a.kappa, a.alpha_r, fk),
        ElementArg::Dynamic => Dimensionless::dynamic(a.kappa, a.alpha_r, fk, a.mu),
    }
    .zeta(a.zeta)
    .gammas(a.gamma, a.gamma0);
    if let Some(k0) = a.kappa0 {
        dims = dims.structure(k0, a.mu0);
    } else if let Some(m0) = a.mu0 {
        dims.mu0 = Some(m0);
    }
    dims.validate().map_err(usage)?;
    let slider = match &a.load_slider {
        Some(spec2) => {
            if a.alpha_r != 0.0 {
                return Err(usage(anyhow::anyhow!(
                    "give either --alpha-r or --load-slider, not both"
                )));
            }
            Some(parse_spec(spec2).map_err(usage)?)
        }
        None => None,
    };
    let law_json = law.as_ref().map(ParsedLaw::to_json);
    let built = law.as_ref().map(ParsedLaw::build).transpose()?;
    let model = dims
        .model_with_law(load.clone(), slider.clone(), built)
        .map_err(usage)?;
    let want_samples = a.csv.is_some() || a.plot.is_some();
    let initial = match a.initial {
        InitialArg::Steady => Initial::Steady,
        InitialArg::Rest => Initial::Rest,
    };
    let mut opts = RunOptions::default().initial(initial);
    if want_samples {
        // Default: 4000 samples, refined to 16 per period of the fastest mode (at most
        // 200000 samples).
        let w = model.omega_max();
        let fine = if w > 0.0 {
            2.0 * std::f64::consts::PI / w / 16.0
        } else {
            f64::INFINITY
        };
        let dt = (t_end / 4000.0).min(fine).max(t_end / 200_000.0);
        opts = opts.sample_dt(a.sample_dt.unwrap_or(dt));
    }
    if let Some(n) = a.max_slips {
        opts = opts.max_slips(n);
    }
    let run = model.run(t_end, opts).context("reduced-order run failed")?;
    let out = DimensionlessRun {
        dims: &dims,
        initial,
        load: (&spec, &load),
        load_slider: a.load_slider.as_deref().zip(slider.as_ref()),
        t_end,
        run: &run,
        law: law_json.as_ref(),
    };
    if let Some(path) = &a.csv {
        out.write_csv(path)?;
    }
    if let Some(path) = &a.plot {
        out.write_png(path)?;
    }
    let mut o = String::new();
    if a.json {
        outln!(o, "{}", out.to_json()?);
    } else {
        text_report(&mut o, element, &dims, law.as_ref(), &run, t_end);
    }
    emit(&o)
}

/// The text report of an element run.
fn text_report(
    o: &mut String,
    element: ElementArg,
    dims: &Dimensionless,
    law: Option<&ParsedLaw>,
    run: &thermal_creak::rom::RomRun,
    t_end: f64,
) {
    outln!(
        o,
        "{} element, kappa {}, alpha_r {}, fk {}{}: {} slips in tau [0, {}]",
        match element {
            ElementArg::Static => "static",
            ElementArg::Dynamic => "dynamic",
        },
        dims.kappa,
        dims.alpha_r,
        dims.fk,
        if element == ElementArg::Dynamic {
            format!(", mu {}", dims.mu)
        } else {
            String::new()
        },
        run.slips.len(),
        t_end
    );
    if let Some(l) = &law {
        outln!(
            o,
            "law {}: {} (closed forms below: rigid Coulomb of the same fk)",
            l.name,
            serde_json::Value::Object(l.params.clone())
        );
    }
    outln!(
        o,
        "closed form: xi1t_cr {:.6}, step A_c {:.6}, load between slips {:.6}",
        closed_form::xi1t_cr(dims.kappa, dims.alpha_r),
        closed_form::step(dims.kappa, dims.fk),
        closed_form::load_between_slips(dims.kappa, dims.alpha_r, dims.fk)
    );
    for (k, s) in run.slips.iter().take(20).enumerate() {
        outln!(
            o,
            "slip {:>4}: tau {:>12.6} xi1t {:>10.6} step {:>+10.6} duration {:>9.6} dir {:+}",
            k + 1,
            s.t,
            s.x1t,
            s.step,
            s.duration,
            s.direction
        );
    }
    if run.slips.len() > 20 {
        outln!(o, "... ({} more; use --json)", run.slips.len() - 20);
    }
    let e = &run.energy;
    outln!(
        o,
        "energy: work {:.6e}, d(kinetic) {:.3e}, d(elastic) {:.6e}, friction {:.6e}, damping {:.3e}, jump release {:.3e}, residual {:.2e} (relative {:.1e}, {})",
        e.work_thermal,
        e.kinetic_end - e.kinetic_start,
        e.elastic_end - e.elastic_start,
        e.friction,
        e.damping,
        e.jump_release,
        e.residual,
        e.relative_residual,
        thermal_creak::rundir::residual_verdict(e.relative_residual)
    );
}

/// The joint's law of `--law` (`None`: Coulomb of ratio `--fk`) and the friction ratio
/// `Fk / Fs` of the model.
fn joint_law(flags: &LawFlags, element: ElementArg) -> Result<(Option<ParsedLaw>, f64), CliError> {
    let Some(parsed) = flags.parse(&[("fs", 1.0), ("fk", 0.8)])? else {
        if let Some((flag, _)) = flags
            .given()
            .iter()
            .find(|(f, v)| v.is_some() && *f != "fk")
        {
            return Err(usage(anyhow::anyhow!(
                "--{flag} is a law parameter: give --law coulomb|jenkins|dahl|lugre|iwan"
            )));
        }
        return Ok((None, flags.fk.unwrap_or(0.8)));
    };
    let built = parsed.build()?;
    if built.name() == "lugre" && element == ElementArg::Static {
        return Err(usage(anyhow::anyhow!(
            "--law lugre needs --element dynamic: its breakaway depends on the slip velocity, \
             which the static (massless) element does not define"
        )));
    }
    let fk = (built.kinetic_limit() / built.static_limit()).min(1.0);
    Ok((Some(parsed), fk))
}

fn transmissibility(a: TransArgs) -> Result<(), CliError> {
    if !(a.kappa.is_finite() && a.kappa > 0.0) {
        return Err(usage(anyhow::anyhow!(
            "parameter `kappa` = {} is outside its allowed range (0, inf)",
            a.kappa
        )));
    }
    if !(a.fk.is_finite() && a.fk > 0.0 && a.fk < 1.0) {
        return Err(usage(anyhow::anyhow!(
            "parameter `fk` = {} is outside its allowed range (0, 1)",
            a.fk
        )));
    }
    for (name, v, range) in [("kappa0", a.kappa0, "(0, inf)"), ("zeta", a.zeta, "(0, 1)")] {
        if !(v.is_finite() && v > 0.0) || (name == "zeta" && v >= 1.0) {
            return Err(usage(anyhow::anyhow!(
                "parameter `{name}` = {v} is outside its allowed range {range}"
            )));
        }
    }
    if !(a.ratio_min.is_finite()
        && a.ratio_min > 0.0
        && a.ratio_max.is_finite()
        && a.ratio_max >= a.ratio_min)
    {
        return Err(usage(anyhow::anyhow!(
            "need 0 < ratio-min <= ratio-max (got {}, {})",
            a.ratio_min,
            a.ratio_max
        )));
    }
    if !(2..=100_000).contains(&a.points) {
        return Err(usage(anyhow::anyhow!(
            "parameter `points` = {} is outside its allowed range [2, 100000]",
            a.points
        )));
    }
    let sweep = TransmissibilitySweep::new(a.kappa, a.fk)
        .kappa0(a.kappa0)
        .zeta(a.zeta);
    let pts = sweep.run(a.ratio_min, a.ratio_max, a.points).map_err(|e| {
        CliError::Run(anyhow::Error::new(e).context("transmissibility sweep failed"))
    })?;
    let out = SweepRun {
        sweep: &sweep,
        ratio_min: a.ratio_min,
        ratio_max: a.ratio_max,
        points: &pts,
    };
    if let Some(path) = &a.plot {
        out.write_png(path)?;
    }
    let mut o = String::new();
    if a.json {
        outln!(o, "{}", out.to_json()?);
    } else {
        outln!(o, "omega_c/omega          H   H_periodic  slips");
        for p in &pts {
            outln!(
                o,
                "{:>13.5} {:>10.5} {:>12.5} {:>6}",
                p.ratio,
                p.h,
                p.h_periodic,
                p.slips
            );
        }
    }
    emit(&o)
}
