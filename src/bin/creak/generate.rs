//! `creak generate`: write truss URDF files.

use std::path::PathBuf;

use anyhow::anyhow;
use clap::{Args, Subcommand, ValueEnum};

use crate::{usage, CliError};
use thermal_creak::generate::{
    box_truss, parse_member_props, reference_layout, reference_layout_with, strut_urdf,
    BoxBoundary, BoxTrussParams, ClassJoints, Diagonals, FrameDiagonals, FrictionJointSpec,
    FrictionLimits, JointClass, LayoutFrame, MemberProps, PreloadTarget, StrutEnds, StrutParams,
    REFERENCE_NAMES,
};

/// Arguments of `creak generate`.
#[derive(Args, Debug)]
#[command(
    after_help = "Examples:\n  creak generate reference mode -o urdf/mode.urdf\n  creak generate box-truss --bays 10 --width 0.3 --bay-length 0.26 ... -o truss.urdf   (see creak generate box-truss --help)"
)]
pub struct GenerateArgs {
    /// What to generate.
    #[command(subcommand)]
    pub what: GenerateWhat,
}

/// Generators.
#[derive(Subcommand, Debug)]
pub enum GenerateWhat {
    /// A parametric box truss.
    #[command(
        after_help = "Example: creak generate box-truss --bays 10 --width 0.3 --bay-length 0.26 \\\n  \
        --longeron E=2.34e11,d=0.0116,cte=-4.3e-7,rho=1605 --batten E=2.34e11,d=0.0116,cte=-8.55e-7,rho=1605 \\\n  \
        --diagonal E=5.62e10,d=3.175e-3,cte=1.53e-5,rho=7900 --diagonals x --cable-diagonals --pretension 500 \\\n  \
        --friction-joint member=longeron_b0_c0,end=b,fs=2500,fk=0.9 -o truss.urdf\n\
        Member properties: E (Pa), A (m^2) or d (m), cte (1/K), rho (kg/m^3), optional I, K, cp, k, as, eps."
    )]
    BoxTruss(Box<BoxTrussArgs>),
    /// One round strut as a frame member (urdf/strut_pinned.urdf, urdf/strut_cantilever.urdf).
    #[command(after_help = "Example: creak generate strut pinned -o urdf/strut_pinned.urdf")]
    Strut {
        /// pinned or cantilever.
        ends: String,
        /// Frame segments.
        #[arg(long, default_value_t = 16)]
        segments: usize,
        /// Output file (default: stdout).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// One of the shipped reference structures (mode, ipex, petal, ipex_seats, mode_seats).
    #[command(
        after_help = "Examples:\n  creak generate reference ipex -o urdf/ipex.urdf\n  \
        creak generate reference mode --friction-joints longerons --friction-scatter 0.2 --seed 7 -o urdf/mode_all_joints.urdf"
    )]
    Reference {
        /// mode, ipex, petal, or the frame variants with seats ipex_seats, mode_seats.
        name: String,
        /// Class friction joints (the reference's own joint is kept; their median limits
        /// default to its limits).
        #[command(flatten)]
        class: ClassJointArgs,
        /// Output file (default: stdout).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

/// Friction joints by member class.
#[derive(Args, Debug)]
pub struct ClassJointArgs {
    /// Make both ends of every member of a class an axial friction joint: longerons,
    /// battens, all (both) or none.
    #[arg(long = "friction-joints", id = "joint_class", default_value = "none")]
    pub joint_class: String,
    /// Median limits of the class joints: fs=N,fk=RATIO or mu_s=..,mu_k=..,normal=N
    /// [,interfaces=n], optional kt=N/m.
    #[arg(long, value_name = "SPEC")]
    pub joint_limits: Option<String>,
    /// Log-normal scatter (sigma of ln Fs, or of ln mu) of the class joints, in [0, 2].
    #[arg(long, default_value_t = 0.0)]
    pub friction_scatter: f64,
    /// Seed of the scatter draws.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
}

impl ClassJointArgs {
    /// The class joints, with `default` limits (and tangential stiffness) where
    /// `--joint-limits` is not given.
    fn to_class(
        &self,
        default: Option<(FrictionLimits, Option<f64>)>,
    ) -> Result<ClassJoints, CliError> {
        let class = JointClass::parse(&self.joint_class)
            .map_err(|e| usage(anyhow!("--friction-joints: {e}")))?;
        let (limits, kt) = match (&self.joint_limits, default) {
            (Some(spec), _) => {
                let j = FrictionJointSpec::parse(&format!("member=-,{spec}"))
                    .map_err(|e| usage(anyhow!("--joint-limits: {e}")))?;
                (j.limits, j.tangential_stiffness)
            }
            (None, Some(d)) => d,
            (None, None) if class == JointClass::None => {
                (FrictionLimits::Forces { fs: 1.0, fk: 1.0 }, None)
            }
            (None, None) => {
                return Err(usage(anyhow!(
                    "--friction-joints {} needs --joint-limits fs=N,fk=RATIO",
                    self.joint_class
                )))
            }
        };
        Ok(ClassJoints {
            class,
            limits,
            tangential_stiffness: kt,
            scatter: self.friction_scatter,
            seed: self.seed,
        })
    }
}

/// Diagonal pattern.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum DiagonalsArg {
    /// One per side face and bay.
    Single,
    /// Two crossing.
    X,
}

/// Frame diagonals.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum FrameDiagonalsArg {
    /// None.
    None,
    /// End frames.
    Ends,
    /// All frames.
    All,
}

/// Arguments of `creak generate box-truss`.
#[derive(Args, Debug)]
pub struct BoxTrussArgs {
    /// Number of bays.
    #[arg(long)]
    pub bays: usize,
    /// Square frame width, m.
    #[arg(value_parser = crate::finite_f64, long)]
    pub width: f64,
    /// Bay length, m.
    #[arg(value_parser = crate::finite_f64, long)]
    pub bay_length: f64,
    /// Longeron properties.
    #[arg(long, default_value = "E=70e9,A=1e-4,cte=23e-6,rho=2700")]
    pub longeron: String,
    /// Batten properties.
    #[arg(long, default_value = "E=70e9,A=1e-4,cte=23e-6,rho=2700")]
    pub batten: String,
    /// Diagonal properties.
    #[arg(long, default_value = "E=70e9,A=1e-4,cte=23e-6,rho=2700")]
    pub diagonal: String,
    /// Diagonal pattern.
    #[arg(long, value_enum, default_value = "single")]
    pub diagonals: DiagonalsArg,
    /// Make the diagonals tension-only cables.
    #[arg(long)]
    pub cable_diagonals: bool,
    /// Diagonals in the batten frames.
    #[arg(long, value_enum, default_value = "ends")]
    pub frame_diagonals: FrameDiagonalsArg,
    /// Cable pretension (installation force), N.
    #[arg(value_parser = crate::finite_f64, long, default_value_t = 0.0)]
    pub pretension: f64,
    /// Scale the pretension so the largest longeron compression is this, N.
    #[arg(value_parser = crate::finite_f64, long, conflicts_with = "cable_tension")]
    pub longeron_preload: Option<f64>,
    /// Scale the pretension so the mean assembled cable tension is this, N.
    #[arg(value_parser = crate::finite_f64, long)]
    pub cable_tension: Option<f64>,
    /// Fitting mass per node, kg.
    #[arg(value_parser = crate::finite_f64, long, default_value_t = 0.0)]
    pub fitting_mass: f64,
    /// Boundary: cantilever, free or suspended:HZ.
    #[arg(long, default_value = "cantilever")]
    pub boundary: String,
    /// Friction joint: member=NAME,end=a|b,fs=N,fk=RATIO [,name=..] [,axis=member|x|y|z] [,kt=..]
    /// or mu_s=..,mu_k=..,normal=N[,interfaces=n] instead of fs, fk. Repeatable.
    #[arg(long = "friction-joint", value_name = "SPEC")]
    pub friction_joints: Vec<String>,
    /// Class friction joints.
    #[command(flatten)]
    pub class: ClassJointArgs,
    /// Make the longerons frame members (bending, moment-connected at their fittings) with
    /// this many segments each (1..=10000); needs `d=` in --longeron. A cantilever's base
    /// fittings are then clamped in rotation too.
    #[arg(long, value_name = "SEGMENTS")]
    pub frame_longerons: Option<usize>,
    /// Make the battens (and frame diagonals) frame members with this many segments each;
    /// needs `d=` in --batten. A free or suspended truss with frame longerons needs it:
    /// otherwise nothing holds a fitting's spin about its longerons.
    #[arg(long, value_name = "SEGMENTS")]
    pub frame_battens: Option<usize>,
    /// Poisson's ratio of the frame members (shear modulus G = E / (2 (1 + nu))).
    #[arg(value_parser = crate::finite_f64, long, default_value_t = 0.3)]
    pub poisson_ratio: f64,
    /// Stress-free temperature, K.
    #[arg(value_parser = crate::finite_f64, long, default_value_t = 293.15)]
    pub t_ref: f64,
    /// Structure name.
    #[arg(long, default_value = "box_truss")]
    pub name: String,
    /// Output file (default: stdout).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
}

/// Make a member family frame members of `segments` segments (checked: a whole number in
/// 1..=MAX_FRAME_SEGMENTS, a solid round section given by its diameter).
fn frame_props(
    flag: &str,
    segments: usize,
    poisson_ratio: f64,
    props: &mut MemberProps,
) -> Result<(), CliError> {
    let max = thermal_creak::structure::MAX_FRAME_SEGMENTS;
    if !(1..=max).contains(&segments) {
        return Err(usage(anyhow!(
            "{flag} {segments}: segments must be in 1..={max}"
        )));
    }
    if props.diameter.is_none() {
        return Err(usage(anyhow!(
            "{flag} needs a solid round section: give d= (diameter, m) in the member properties"
        )));
    }
    props.frame = Some(LayoutFrame {
        segments,
        poisson_ratio,
    });
    Ok(())
}

fn write(out: &Option<PathBuf>, text: &str) -> Result<(), CliError> {
    match out {
        Some(p) => {
            std::fs::write(p, text).map_err(|e| CliError::Run(anyhow!("{}: {e}", p.display())))
        }
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

/// Run `creak generate`.
pub fn run(args: GenerateArgs) -> Result<(), CliError> {
    match args.what {
        GenerateWhat::Strut {
            ends,
            segments,
            output,
        } => {
            let ends = match ends.as_str() {
                "pinned" => StrutEnds::Pinned,
                "cantilever" => StrutEnds::Cantilever,
                other => {
                    return Err(usage(anyhow!(
                        "unknown strut `{other}` (known: pinned, cantilever)"
                    )))
                }
            };
            let mut p = StrutParams::aluminium(ends);
            p.segments = segments;
            write(&output, &strut_urdf(&p).map_err(usage)?)
        }
        GenerateWhat::Reference {
            name,
            class,
            output,
        } => {
            if !REFERENCE_NAMES.contains(&name.as_str()) {
                return Err(usage(anyhow!(
                    "unknown reference `{name}` (known: {})",
                    REFERENCE_NAMES.join(", ")
                )));
            }
            let plain = reference_layout(&name).map_err(usage)?;
            let own = plain
                .joints
                .first()
                .map(|j| (j.limits, j.tangential_stiffness));
            let class = class.to_class(own)?;
            let l = reference_layout_with(&name, Some(&class)).map_err(usage)?;
            write(&output, &l.to_urdf().map_err(usage)?)
        }
        GenerateWhat::BoxTruss(a) => {
            let a = *a;
            let mut p = BoxTrussParams::new(a.name.clone());
            p.bays = a.bays;
            p.width = a.width;
            p.bay_length = a.bay_length;
            p.longeron = parse_member_props(&a.longeron).map_err(usage)?;
            p.batten = parse_member_props(&a.batten).map_err(usage)?;
            p.diagonal = parse_member_props(&a.diagonal).map_err(usage)?;
            p.diagonals = match a.diagonals {
                DiagonalsArg::Single => Diagonals::Single,
                DiagonalsArg::X => Diagonals::Crossing,
            };
            p.diagonal_cables = a.cable_diagonals;
            p.frame_diagonals = match a.frame_diagonals {
                FrameDiagonalsArg::None => FrameDiagonals::None,
                FrameDiagonalsArg::Ends => FrameDiagonals::Ends,
                FrameDiagonalsArg::All => FrameDiagonals::All,
            };
            p.pretension = a.pretension;
            p.preload = match (a.longeron_preload, a.cable_tension) {
                (Some(v), _) => PreloadTarget::LongeronCompression(v),
                (None, Some(v)) => PreloadTarget::CableTension(v),
                _ => PreloadTarget::None,
            };
            p.fitting_mass = a.fitting_mass;
            p.boundary = match a.boundary.as_str() {
                "cantilever" => BoxBoundary::Cantilever,
                "free" => BoxBoundary::Free,
                other => match other
                    .strip_prefix("suspended:")
                    .and_then(|f| f.parse::<f64>().ok())
                {
                    Some(f) => BoxBoundary::Suspended { frequency_hz: f },
                    None => {
                        return Err(usage(anyhow!(
                            "--boundary `{other}`: use cantilever, free or suspended:HZ"
                        )))
                    }
                },
            };
            p.t_ref = a.t_ref;
            for (flag, segments, props) in [
                ("--frame-longerons", a.frame_longerons, &mut p.longeron),
                ("--frame-battens", a.frame_battens, &mut p.batten),
            ] {
                if let Some(n) = segments {
                    frame_props(flag, n, a.poisson_ratio, props)?;
                }
            }
            for spec in &a.friction_joints {
                p.friction_joints
                    .push(FrictionJointSpec::parse(spec).map_err(usage)?);
            }
            let class = a.class.to_class(None)?;
            let class_note = class.add_to(&mut p).map_err(usage)?;
            let mut layout = box_truss(&p).map_err(usage)?;
            layout.notes.extend(class_note);
            let text = layout.to_urdf().map_err(usage)?;
            // Round-trip check: what we write must load.
            thermal_creak::urdf::load_str(&text, "<generated>").map_err(usage)?;
            write(&a.output, &text)
        }
    }
}
