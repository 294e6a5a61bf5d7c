//! Rapier scene against the reduced-order model of the same joint, under the same load.

use std::path::Path;

use serde::{Serialize, Serializer};

use crate::fe::FeError;
use crate::friction::Presliding;
use crate::load::LoadProfile;
use crate::reduce::{reduce, CreakElementParams, ReduceOptions};
use crate::rom::{
    CreakElement, CreakModel, CreakModelBuilder, ElementKind, Initial, RomRun, RunOptions,
    SlipEvent,
};
use crate::rundir::{read_events, EventRecord, InputFile, EVENTS_FILE};
use crate::scenario::{LoadFile, TemperatureField, TemperatureSpec};
use crate::scene::{
    scene_from_structure, scene_from_structure_damped, AssemblyMode, SolverSettings,
};
use crate::structure::{FrictionJoint, FrictionJointId, Structure};

use super::fixed::{run_fixed, FixedRunOptions, Progress};
use super::DriverError;

/// Differences between the two runs (relative errors are against the ROM).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareErrors {
    /// Slips in the rapier run.
    pub count_rapier: usize,
    /// Slips in the ROM run.
    pub count_rom: usize,
    /// Relative error of the pin's thermal displacement `x1t` at the first breakaway.
    pub first_slip_rel: Option<f64>,
    /// Largest relative error of the paired steps.
    pub step_rel_max: Option<f64>,
    /// Largest relative error of the paired intervals between slips.
    pub interval_rel_max: Option<f64>,
    /// Paired slips whose directions differ.
    pub direction_mismatches: usize,
}

/// `omega h` at and above which an element counts as inertia-free at the scene's
/// resolution (the static regime), with `h = dt / substeps` and `omega` the lower of
/// the element's two path frequencies `sqrt(k1/m1)`, `sqrt(k2/m2)`.
///
/// Why `omega h` and not the masses alone: an undamped element does not become the
/// static element as its masses shrink (its slip overshoots to `2 A_c` for `kappa/mu = 1`
/// whatever the mass scale), and a physical damper in parallel arrests the slip early
/// instead. What is static is an element whose inertia is negligible *at the time scale
/// the run resolves*: in the scene's backward-Euler springs the inertia of a path enters
/// against its stiffness as `m / (k h^2) = 1 / (omega h)^2`, and the free ring of a path
/// decays by `1 / sqrt(1 + (omega h)^2)` per substep. At `omega h >= 10` the inertia is
/// at most 1 % of the stiffness and a ring is gone within two substeps, so a slip is the
/// static jump to `|F| = Fk` (measured: `A_c` to 0.05 %). Below 1 the scene resolves the
/// element's dynamics (numerical damping ratio `omega h / 2`) and the dynamic element is
/// the reference; in between the scene is neither (measured at `omega h = 2.5`: steps of
/// 1.45 `A_c`).
pub const STATIC_OMEGA_H: f64 = 10.0;

/// Which reduced-order element a comparison runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RomChoice {
    /// The static element when the element is inertia-free at the scene's resolution
    /// (`omega h >= STATIC_OMEGA_H`, see [`STATIC_OMEGA_H`]), the dynamic one otherwise.
    #[default]
    Auto,
    /// The static (massless) element.
    Static,
    /// The dynamic element with the reduced masses `m1, m2`.
    Dynamic,
}

/// Options of [`compare_with`].
#[derive(Clone, Debug, PartialEq)]
pub struct CompareOptions {
    /// Solver settings of the rapier scene (its `assembly` unless `auto_assembly`).
    pub solver: SolverSettings,
    /// The reduced-order element.
    pub rom: RomChoice,
    /// Choose the assembly from the element kind: the multibody tree for a static
    /// element (`omega h >> 1`, where PGS on impulse joints does not converge), impulse
    /// joints only for a dynamic one.
    pub auto_assembly: bool,
    /// Stiffness-proportional damping `beta` (s) of the scene's members (the load file's
    /// `damping_ratio`), matched in the dynamic element as `c1 = beta k1`, `c2 = beta k2`;
    /// zero: both undamped (rapier keeps its numerical damping).
    pub damping_beta: f64,
    /// The structure file, recorded in the rapier run's `summary.json` (`None`: a
    /// structure built in code).
    pub structure_file: Option<InputFile>,
}

impl Default for CompareOptions {
    /// Default solver settings, automatic element and assembly.
    fn default() -> Self {
        Self {
            solver: SolverSettings::default(),
            rom: RomChoice::Auto,
            auto_assembly: true,
            damping_beta: 0.0,
            structure_file: None,
        }
    }
}

/// How a comparison was set up: the element kind, the scene's assembly, and the numbers
/// the automatic choice looked at.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CompareSetup {
    /// The reduced-order element that was run.
    pub rom_element: ElementKind,
    /// The scene's assembly: `"impulse"` or `"multibody"`.
    pub assembly: &'static str,
    /// `omega1 h = sqrt(k1/m1) dt / substeps` of the pin path.
    pub omega_h_pin: f64,
    /// `omega2 h = sqrt(k2/m2) dt / substeps` of the slider path.
    pub omega_h_slider: f64,
    /// Why this element (the rule, or that it was asked for).
    pub reason: String,
    /// The compliant joint's own mode and the damping each side gives it (`None` for a
    /// rigid law or the static element); serialised only when present.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_mode: Option<JointMode>,
}

/// The mode of a compliant joint's own spring in the dynamic element (pin against
/// slider across the law's presliding stiffness `k0`), and how each integrator damps it.
///
/// The scene integrates the joint's spring row implicitly in each substep (a
/// backward-Euler spring, like its members), which damps a free ring at `omega h / 2`
/// whatever the physical damping; the ROM's trapezoidal rule does not damp it at all,
/// so its only damping is the element's path dampers. Ringing left at a re-stick
/// (the spring carries `Fk`, the load paths less) decides the next breakaway and whether
/// the joint sticks again, so where the two dampings differ much the runs differ after
/// the first slip: a difference of integrators, not of the law (measured on the creak
/// element with a Jenkins joint, `docs/friction-laws.md`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JointMode {
    /// `sqrt(k0 (1/m1 + 1/m2)) / (2 pi)` (Hz).
    pub frequency_hz: f64,
    /// The scene's numerical damping ratio of the mode, `theta omega h / 2` with the
    /// implicit fraction `theta` of its spring row (1e-6 while `omega h < 1`: explicit;
    /// 1/4 above).
    pub zeta_scene: f64,
    /// The ROM's damping ratio of the mode from its path dampers,
    /// `(c1/m1 + c2/m2) / (4 omega)`.
    pub zeta_rom: f64,
    /// A warning when the scene damps the mode more than twice as much as the ROM.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
}

/// A numerical damping ratio below this is not worth a note.
const NOTABLE_ZETA: f64 = 1e-4;

impl JointMode {
    /// The joint mode of a dynamic element with masses `m1, m2`, path dampers `c1, c2`
    /// and a compliant joint of presliding stiffness `k0`, for a scene substep `h`.
    pub fn new(k0: f64, (m1, m2): (f64, f64), (c1, c2): (f64, f64), h: f64) -> Self {
        let omega = (k0 * (1.0 / m1 + 1.0 / m2)).sqrt();
        let theta = crate::scene::spring_theta((omega * h).powi(2));
        let zeta_scene = theta * omega * h / 2.0;
        let zeta_rom = (c1 / m1 + c2 / m2) / (4.0 * omega);
        let note = (zeta_scene > 2.0 * zeta_rom && zeta_scene > NOTABLE_ZETA).then(|| {
            format!(
                "the scene damps the compliant joint's own mode ({:.0} Hz) numerically at \
                 zeta = omega h / 8 = {:.2} % (omega h >= 1: its spring row is implicit), the \
                 ROM at {:.2} % (its path dampers): ringing left at a re-stick decays faster \
                 in the scene, so slips after the first may differ (a smaller substep brings \
                 the scene towards the ROM)",
                omega / (2.0 * std::f64::consts::PI),
                100.0 * zeta_scene,
                100.0 * zeta_rom
            )
        });
        Self {
            frequency_hz: omega / (2.0 * std::f64::consts::PI),
            zeta_scene,
            zeta_rom,
            note,
        }
    }
}

/// The element kind for `choice` given the reduced element `p` and the scene's substep
/// `h` (s), with the reason.
pub fn choose_element(choice: RomChoice, p: &CreakElementParams, h: f64) -> (ElementKind, String) {
    choose_for_omega_h(choice, (p.k1 / p.m1).sqrt() * h, (p.k2 / p.m2).sqrt() * h)
}

/// The element kind for `choice` given the two paths' `omega h`, with the reason.
pub(super) fn choose_for_omega_h(choice: RomChoice, w1: f64, w2: f64) -> (ElementKind, String) {
    let w = w1.min(w2);
    match choice {
        RomChoice::Static => (ElementKind::Static, "asked for (--rom static)".into()),
        RomChoice::Dynamic => (ElementKind::Dynamic, "asked for (--rom dynamic)".into()),
        RomChoice::Auto if w >= STATIC_OMEGA_H => (
            ElementKind::Static,
            format!("omega h = {w:.3} >= {STATIC_OMEGA_H}: inertia-free at the scene's resolution"),
        ),
        RomChoice::Auto if w > 1.0 => (
            ElementKind::Dynamic,
            format!(
                "omega h = {w:.3} is between the dynamic (<= 1) and static (>= {STATIC_OMEGA_H}) regimes: the scene resolves neither well; dynamic element"
            ),
        ),
        RomChoice::Auto => (
            ElementKind::Dynamic,
            format!("omega h = {w:.3} <= 1: the scene resolves the element's dynamics"),
        ),
    }
}

/// The result of [`compare`]; serialises as `compare.json`.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The structure's name.
    pub structure: String,
    /// The joint.
    pub joint: String,
    /// The load file.
    pub load: String,
    /// End of both runs (s).
    pub t_end: f64,
    /// The rapier scene's step (s).
    pub dt: f64,
    /// The rapier scene's solver substeps.
    pub substeps: usize,
    /// Creak-element parameters of the joint (from `reduce`).
    pub element: ElementSummary,
    /// Element kind and assembly used.
    pub setup: CompareSetup,
    /// The rapier run's slips of the joint (as in its `events.json`); serialised as
    /// `{"slips": [{"t_s", "step_m", "direction"}, ...]}`.
    #[serde(serialize_with = "rapier_slips")]
    pub rapier: Vec<EventRecord>,
    /// The ROM's slips; serialised as the rapier ones.
    #[serde(serialize_with = "rom_slips")]
    pub rom: Vec<SlipEvent>,
    /// Differences.
    pub errors: CompareErrors,
    /// The other friction joints that slipped in the rapier run (the ROM models one
    /// joint: their slips change its load path); serialised only when there are some.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub other_joints: Vec<OtherJointSlips>,
    /// What the comparison left out: one warning per other joint that slipped in the
    /// rapier run; serialised only when there are some.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// What the comparison took in that a reader should know (the reference state's
    /// interface force); serialised only when there are some.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
    /// The ROM run (samples for plots).
    #[serde(skip)]
    pub rom_run: RomRun,
    /// The rapier run's relative energy residual (its `summary.json`'s
    /// `energy_residual_relative`; bound [`crate::rundir::ENERGY_RESIDUAL_BOUND`]).
    #[serde(skip)]
    pub rapier_energy_residual: f64,
}

/// `{"slips": [{"t_s", "step_m", "direction"}, ...]}`: what a comparison reads of a slip,
/// whichever integrator recorded it.
fn write_slips<S: Serializer>(
    slips: impl Iterator<Item = (f64, f64, f64)>,
    s: S,
) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Slip {
        #[serde(rename = "t_s")]
        t: f64,
        #[serde(rename = "step_m")]
        step: f64,
        direction: f64,
    }
    #[derive(Serialize)]
    struct Slips {
        slips: Vec<Slip>,
    }
    Slips {
        slips: slips
            .map(|(t, step, direction)| Slip { t, step, direction })
            .collect(),
    }
    .serialize(s)
}

fn rapier_slips<S: Serializer>(events: &[EventRecord], s: S) -> Result<S::Ok, S::Error> {
    write_slips(events.iter().map(|e| (e.t, e.step, e.direction)), s)
}

fn rom_slips<S: Serializer>(slips: &[SlipEvent], s: S) -> Result<S::Ok, S::Error> {
    write_slips(slips.iter().map(|e| (e.t, e.step, e.direction)), s)
}

/// Slips of another friction joint in the rapier run of a comparison.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OtherJointSlips {
    /// The joint.
    pub joint: String,
    /// Its slips in the run's window.
    pub slips: usize,
    /// Its first breakaway (s).
    #[serde(rename = "first_t_s")]
    pub first_t: f64,
}

/// The other joints' slips in `events` (all joints of a rapier run) besides `joint`, in
/// order of their first breakaway.
pub fn other_joint_slips(events: &[EventRecord], joint: &str) -> Vec<OtherJointSlips> {
    let mut out: Vec<OtherJointSlips> = Vec::new();
    for e in events.iter().filter(|e| e.joint != joint) {
        match out.iter_mut().find(|o| o.joint == e.joint) {
            Some(o) => {
                o.slips += 1;
                o.first_t = o.first_t.min(e.t);
            }
            None => out.push(OtherJointSlips {
                joint: e.joint.clone(),
                slips: 1,
                first_t: e.t,
            }),
        }
    }
    out.sort_by(|a, b| a.first_t.total_cmp(&b.first_t));
    out
}

/// The warnings of a comparison of `joint` (first rapier breakaway `first`): the other
/// joints' slips.
fn other_joint_warnings(
    joint: &str,
    first: Option<f64>,
    others: &[OtherJointSlips],
) -> Vec<String> {
    let mut notes = Vec::new();
    for o in others {
        let before = match first {
            Some(t) if o.first_t < t => format!(", before `{joint}`'s first slip at {t:.6} s"),
            Some(_) => String::new(),
            None => format!(" (`{joint}` did not slip)"),
        };
        notes.push(format!(
            "friction joint `{}` also slipped in the rapier run: {} slip(s), the first at {:.6} s{before}; the ROM models `{joint}` alone with the other joints stuck, so the runs differ from then on",
            o.joint, o.slips, o.first_t
        ));
    }
    notes
}

/// The notes of a comparison: the reference state's interface force, when there is one.
pub(super) fn reference_notes(reference_force: f64) -> Vec<String> {
    if reference_force == 0.0 {
        return Vec::new();
    }
    vec![format!(
        "the interface force at T_ref ({reference_force:.6e} N, from cable pretension and initial offsets) is included: the ROM starts from that pre-stressed state"
    )]
}

/// The parameters of the joint's creak element used by the ROM.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ElementSummary {
    /// k1 (N/m).
    pub k1: f64,
    /// k2 (N/m).
    pub k2: f64,
    /// m1 (kg).
    pub m1: f64,
    /// m2 (kg).
    pub m2: f64,
    /// Fs (N).
    pub fs: f64,
    /// Fk (N).
    pub fk_force: f64,
    /// Pin thermal displacement per kelvin of uniform change (m/K).
    pub x1t_per_k: f64,
    /// alpha_r.
    pub alpha_r: f64,
    /// kappa.
    pub kappa: f64,
    /// mu.
    pub mu: f64,
    /// omega (rad/s).
    pub omega: f64,
    /// Interface force at T_ref (N): cable pretension and initial offsets; serialised
    /// only when non-zero.
    #[serde(skip_serializing_if = "is_zero")]
    pub reference_force: f64,
    /// A seat's element (rotational units: k in N m/rad, m in kg m^2, forces in N m,
    /// `x1t_per_k` the socket's free rotation at the end of the run, rad); serialised only
    /// for a seat.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat: Option<SeatSummary>,
}

/// What a seat's comparison adds to its element summary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SeatSummary {
    /// `pin` or `ball`.
    pub kind: crate::structure::SlipKind,
    /// The unit slip direction `d` (structure frame): a pin's axis, a ball's moment
    /// direction under the load at the end of the run.
    pub direction: [f64; 3],
    /// `k1` is infinite (the socket is held rigidly): the element is run with the
    /// socket side [`RIGID_SOCKET_RATIO`] times stiffer and heavier than the slider's.
    pub rigid_socket: bool,
    /// Normal load through the seat at the reference state, N (0 for fixed limits).
    pub normal_load_n: f64,
    /// Change of the normal load by the end of the run, N (the element's limits stay at
    /// the reference state's).
    pub normal_load_change_n: f64,
}

/// The socket side's stiffness and inertia over the slider side's for a seat whose socket
/// is held rigidly (its element has one DOF): the series stiffness is the slider's to
/// 1e-6, the socket rings at the slider's frequency with 1e-6 of its velocity.
pub const RIGID_SOCKET_RATIO: f64 = 1e6;

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

pub(super) fn fe(e: FeError) -> DriverError {
    DriverError::Input {
        message: e.to_string(),
    }
}

/// The dynamic creak element of `joint` reduced from `structure`, driven by the uniform
/// temperature change `delta_t` (K): `x1t = (x1t per K) dT(t)`, `x2t = alpha_r x1t`.
pub fn rom_for_joint(
    structure: &Structure,
    joint: &str,
    delta_t: &LoadProfile,
) -> Result<(CreakModel, CreakElementParams), DriverError> {
    rom_for_joint_with(
        structure,
        joint,
        |_| ElementKind::Dynamic,
        |p| (delta_t.scaled(p.x1t), None),
        0.0,
    )
}

/// The creak element of `joint` of the kind `kind(params)`, with thermal displacements
/// from `loads(params)`: `(x1t, Some(x2t))`, or `(x1t, None)` for `x2t = alpha_r x1t`.
fn rom_for_joint_with(
    structure: &Structure,
    joint: &str,
    kind: impl FnOnce(&CreakElementParams) -> ElementKind,
    loads: impl FnOnce(&CreakElementParams) -> (LoadProfile, Option<LoadProfile>),
    beta: f64,
) -> Result<(CreakModel, CreakElementParams), DriverError> {
    let id = joint_id(structure, joint)?;
    let p = reduce(structure, id, &ReduceOptions::default()).map_err(fe)?;
    let element = match kind(&p) {
        ElementKind::Static => CreakElement::static_element(p.k1, p.k2),
        ElementKind::Dynamic if beta > 0.0 => CreakElement::dynamic(p.k1, p.k2, p.m1, p.m2)
            .and_then(|e| e.with_damping(beta * p.k1, beta * p.k2)),
        ElementKind::Dynamic => CreakElement::dynamic(p.k1, p.k2, p.m1, p.m2),
    }
    .map_err(|e| DriverError::Input {
        message: e.to_string(),
    })?;
    let (x1t, x2t) = loads(&p);
    let builder = element_builder(
        element,
        structure.friction_joint(id),
        p.reference_force,
        (p.fs, p.fk_force),
    )?
    .x1t(x1t);
    let builder = match x2t {
        Some(x2t) => builder.x2t(x2t),
        None => builder.alpha_r(p.alpha_r),
    };
    let model = builder.build().map_err(|e| DriverError::Input {
        message: e.to_string(),
    })?;
    Ok((model, p))
}

/// A creak model of `element` for `joint` from the pre-stressed reference state
/// `reference` (cable pretension, initial offsets): the joint's own law when it is
/// compliant (the ROM's stepped integrator), else Coulomb at the reduced `(fs, fk)`.
pub(super) fn element_builder(
    element: CreakElement,
    joint: &FrictionJoint,
    reference: f64,
    (fs, fk): (f64, f64),
) -> Result<CreakModelBuilder, DriverError> {
    let builder = CreakModel::builder(element).reference_force(reference);
    Ok(if joint.law.is_compliant() {
        let law = joint.friction_law().map_err(|e| DriverError::Input {
            message: format!("friction joint `{}`: {e}", joint.name),
        })?;
        builder.friction(law)
    } else {
        builder.coulomb(fs, fk)
    })
}

/// The compliant joint's mode of a dynamic `model` for the scene substep `h`.
fn joint_mode(model: &CreakModel, h: f64) -> Option<JointMode> {
    let Presliding::Compliant { stiffness } = model.friction().presliding() else {
        return None;
    };
    let e = model.element();
    (e.kind == ElementKind::Dynamic)
        .then(|| JointMode::new(stiffness, (e.m1, e.m2), (e.c1, e.c2), h))
}

/// Intervals between successive breakaway times.
fn intervals(t: impl Iterator<Item = f64>) -> Vec<f64> {
    let t: Vec<f64> = t.collect();
    t.windows(2).map(|w| w[1] - w[0]).collect()
}

fn max_rel(a: &[f64], b: &[f64]) -> Option<f64> {
    a.iter()
        .zip(b)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
}

/// Compare the rapier run's slips of a joint with the ROM's (the reference). `load_at(t)`
/// converts a breakaway time into the thermal load at which it happened (for the
/// first-slip error).
pub fn compare_slips(
    rapier: &[EventRecord],
    rom: &[SlipEvent],
    load_at: impl Fn(f64) -> f64,
) -> CompareErrors {
    let first_slip_rel = match (rapier.first(), rom.first()) {
        (Some(a), Some(b)) => {
            let (la, lb) = (load_at(a.t), load_at(b.t));
            Some(((la - lb) / lb).abs())
        }
        _ => None,
    };
    let sa: Vec<f64> = rapier.iter().map(|s| s.step).collect();
    let sb: Vec<f64> = rom.iter().map(|s| s.step).collect();
    CompareErrors {
        count_rapier: rapier.len(),
        count_rom: rom.len(),
        first_slip_rel,
        step_rel_max: max_rel(&sa, &sb),
        interval_rel_max: max_rel(
            &intervals(rapier.iter().map(|e| e.t)),
            &intervals(rom.iter().map(|e| e.t)),
        ),
        direction_mismatches: rapier
            .iter()
            .zip(rom)
            .filter(|(a, b)| a.direction != b.direction)
            .count(),
    }
}

/// Run the rapier scene of `structure` (into `out/rapier`) and the ROM of `joint` under the
/// same load file (uniform or per-group histories, or a thermal environment), and compare
/// their slips (the first-slip error is on the pin's thermal displacement `x1t`). The
/// element kind and the assembly are chosen automatically ([`CompareOptions::default`]
/// with `solver`).
pub fn compare(
    structure: &Structure,
    joint: &str,
    load: &LoadFile,
    t_end: f64,
    solver: SolverSettings,
    out: &Path,
) -> Result<Comparison, DriverError> {
    let opts = CompareOptions {
        solver,
        ..CompareOptions::default()
    };
    compare_with(structure, joint, load, t_end, &opts, out, &mut |_, _, _| {})
}

/// [`compare`] with explicit options and a progress callback for the rapier run: the reduced-order element (static, dynamic or
/// chosen by [`STATIC_OMEGA_H`]) and the scene's assembly.
///
/// The multibody assembly cannot be placed in quasi-static equilibrium, so it starts
/// from the reference state with the `t = 0` temperatures applied at once (in the
/// static regime that settles within a few substeps without overshoot).
pub fn compare_with(
    structure: &Structure,
    joint: &str,
    load: &LoadFile,
    t_end: f64,
    options: &CompareOptions,
    out: &Path,
    progress: Progress<'_>,
) -> Result<Comparison, DriverError> {
    let field =
        TemperatureField::new(structure, load, Some(t_end)).map_err(|e| DriverError::Input {
            message: e.to_string(),
        })?;
    let id = joint_id(structure, joint)?;
    let rom = if structure.friction_joint(id).kind.is_rotation() {
        super::compare_seat::seat_rom(structure, id, &field, t_end, options)?
    } else {
        axial_rom(structure, joint, load, &field, t_end, options)?
    };
    run_and_compare(
        structure, id, load, &field, t_end, options, rom, out, progress,
    )
}

/// The friction joint `joint` of `structure`, or an error listing its joints.
pub(super) fn joint_id(structure: &Structure, joint: &str) -> Result<FrictionJointId, DriverError> {
    structure
        .friction_joint_by_name(joint)
        .ok_or_else(|| DriverError::Input {
            message: format!(
                "`{joint}` is not a friction joint of `{}` (joints: {})",
                structure.name(),
                structure
                    .friction_joints()
                    .iter()
                    .map(|j| j.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })
}

/// The reduced-order side of a comparison, ready to run against the scene.
pub(super) struct RomSide {
    /// The element model with its loads.
    pub model: CreakModel,
    /// What the comparison reports of the element.
    pub element: ElementSummary,
    /// The element kind and why.
    pub chosen: (ElementKind, String),
    /// `omega h` of the two paths.
    pub omega_h: (f64, f64),
    /// The load measure at a breakaway time (for the first-slip error).
    pub load_at: LoadProfile,
    /// Notes for the reader.
    pub notes: Vec<String>,
    /// Warnings for the reader.
    pub warnings: Vec<String>,
}

/// The axial joint `joint`'s ROM side: its creak element under `load`.
fn axial_rom(
    structure: &Structure,
    joint: &str,
    load: &LoadFile,
    field: &TemperatureField,
    t_end: f64,
    options: &CompareOptions,
) -> Result<RomSide, DriverError> {
    let h = options.solver.substep_dt();
    let beta = options.damping_beta;
    let mut chosen = None;
    let choose = |p: &CreakElementParams| {
        let c = choose_element(options.rom, p, h);
        let k = c.0;
        chosen = Some(c);
        k
    };
    let (model, p, x1t_profile) = match &load.temperature {
        TemperatureSpec::Prescribed {
            uniform: Some(u),
            groups,
        } if groups.is_empty() => {
            let (model, p) =
                rom_for_joint_with(structure, joint, choose, |p| (u.scaled(p.x1t), None), beta)?;
            let x1t = u.scaled(p.x1t);
            (model, p, x1t)
        }
        _ => {
            // Per-group histories or a thermal environment: x1t and x2t are linear in the
            // member and cable temperature changes; their influence coefficients come from
            // one reduction per unit temperature change, then the histories are sampled.
            let (x1t, x2t) = thermal_displacements(structure, joint, field, t_end)?;
            let x1 = x1t.clone();
            let (model, p) =
                rom_for_joint_with(structure, joint, choose, move |_| (x1t, Some(x2t)), beta)?;
            (model, p, x1)
        }
    };
    Ok(RomSide {
        model,
        element: ElementSummary {
            k1: p.k1,
            k2: p.k2,
            m1: p.m1,
            m2: p.m2,
            fs: p.fs,
            fk_force: p.fk_force,
            x1t_per_k: p.x1t,
            alpha_r: p.alpha_r,
            kappa: p.kappa,
            mu: p.mu,
            omega: p.omega,
            reference_force: p.reference_force,
            seat: None,
        },
        chosen: chosen.unwrap_or((ElementKind::Dynamic, String::new())),
        omega_h: ((p.k1 / p.m1).sqrt() * h, (p.k2 / p.m2).sqrt() * h),
        load_at: x1t_profile,
        notes: reference_notes(p.reference_force),
        warnings: Vec::new(),
    })
}

/// Run `rom` and the rapier scene of `structure` (into `out/rapier`) under `field`, and
/// compare the slips of joint `id`.
#[allow(clippy::too_many_arguments)]
fn run_and_compare(
    structure: &Structure,
    id: FrictionJointId,
    load: &LoadFile,
    field: &TemperatureField,
    t_end: f64,
    options: &CompareOptions,
    rom: RomSide,
    out: &Path,
    progress: Progress<'_>,
) -> Result<Comparison, DriverError> {
    let h = options.solver.substep_dt();
    let beta = options.damping_beta;
    let rom_run = rom
        .model
        .run(
            t_end,
            RunOptions::default()
                .initial(Initial::Steady)
                .sample_dt(t_end / 4000.0),
        )
        .map_err(|e| DriverError::Input {
            message: e.to_string(),
        })?;
    let (rom_element, reason) = rom.chosen;
    let mut solver = options.solver;
    if options.auto_assembly {
        solver.assembly = match rom_element {
            ElementKind::Static => AssemblyMode::MultibodyTree,
            ElementKind::Dynamic => AssemblyMode::ImpulseOnly,
        };
    }
    let setup = CompareSetup {
        rom_element,
        assembly: match solver.assembly {
            AssemblyMode::MultibodyTree => "multibody",
            AssemblyMode::ImpulseOnly => "impulse",
        },
        omega_h_pin: rom.omega_h.0,
        omega_h_slider: rom.omega_h.1,
        reason,
        joint_mode: joint_mode(&rom.model, h),
    };
    let scene = if beta > 0.0 {
        scene_from_structure_damped(structure, solver, beta)?
    } else {
        scene_from_structure(structure, solver)?
    };
    let opts = FixedRunOptions {
        t_end,
        load_name: load.path.display().to_string(),
        // A load built in code has no file behind it.
        load_file: InputFile::record(&load.path).ok(),
        structure_file: options.structure_file.clone(),
        start_in_equilibrium: solver.assembly == AssemblyMode::ImpulseOnly,
        ..FixedRunOptions::default()
    };
    let rapier_dir = out.join("rapier");
    let rapier_summary = run_fixed(structure, &scene, field, &opts, &rapier_dir, progress)?;
    let name = &structure.friction_joint(id).name;
    let mut rapier = read_events(&rapier_dir.join(EVENTS_FILE))?;
    let other_joints = other_joint_slips(&rapier, name);
    rapier.retain(|e| &e.joint == name);
    let mut warnings = rom.warnings;
    warnings.extend(other_joint_warnings(
        name,
        rapier.first().map(|e| e.t),
        &other_joints,
    ));
    let rom_slips = rom_run.slips.clone();
    let errors = compare_slips(&rapier, &rom_slips, |t| rom.load_at.value(t));
    Ok(Comparison {
        structure: structure.name().to_string(),
        joint: name.clone(),
        load: load.path.display().to_string(),
        t_end,
        dt: options.solver.dt,
        substeps: options.solver.substeps,
        element: rom.element,
        setup,
        rapier,
        rom: rom_slips,
        errors,
        other_joints,
        warnings,
        notes: rom.notes,
        rom_run,
        rapier_energy_residual: rapier_summary.energy_residual_relative,
    })
}

/// Sampled `x1t(t)`, `x2t(t)` of `joint` under `field` (2000 intervals plus the field's
/// breakpoints), from per-channel influence coefficients.
fn thermal_displacements(
    structure: &Structure,
    joint: &str,
    field: &TemperatureField,
    t_end: f64,
) -> Result<(LoadProfile, LoadProfile), DriverError> {
    use crate::fe::ThermalLoad;
    let id = joint_id(structure, joint)?;
    let (nm, nc) = (structure.members().len(), structure.cables().len());
    let mut a = Vec::with_capacity(nm + nc);
    for c in 0..nm + nc {
        let mut load = ThermalLoad {
            members: vec![0.0; nm],
            cables: vec![0.0; nc],
            uniform: None,
            gradients: Vec::new(),
        };
        if c < nm {
            load.members[c] = 1.0;
        } else {
            load.cables[c - nm] = 1.0;
        }
        let opts = ReduceOptions {
            load: Some(load),
            attached_modes: 0,
            ..ReduceOptions::default()
        };
        let p = reduce(structure, id, &opts).map_err(fe)?;
        a.push((p.x1t, p.x2t));
    }
    let times = sample_times(field, t_end);
    let reference = field.reference();
    let (mut tm, mut tc) = (Vec::new(), Vec::new());
    let (mut x1, mut x2) = (Vec::new(), Vec::new());
    for &t in &times {
        field.member_temperatures(t, &mut tm);
        field.cable_temperatures(t, &mut tc);
        let (mut s1, mut s2) = (0.0, 0.0);
        for (dt, (c1, c2)) in tm.iter().chain(&tc).map(|x| x - reference).zip(&a) {
            s1 += c1 * dt;
            s2 += c2 * dt;
        }
        x1.push(s1);
        x2.push(s2);
    }
    Ok((table(&times, x1)?, table(&times, x2)?))
}

/// The times at which a comparison samples its thermal loads: 2000 intervals of
/// `[0, t_end]` plus the field's breakpoints.
pub(super) fn sample_times(field: &TemperatureField, t_end: f64) -> Vec<f64> {
    let mut times: Vec<f64> = (0..=2000).map(|k| t_end * k as f64 / 2000.0).collect();
    times.extend(
        field
            .breakpoints()
            .iter()
            .copied()
            .filter(|t| *t > 0.0 && *t < t_end),
    );
    times.sort_by(f64::total_cmp);
    times.dedup_by(|x, y| (*x - *y).abs() < 1e-12 * t_end);
    times
}

/// A piecewise-linear profile through `(times, values)`.
pub(super) fn table(times: &[f64], values: Vec<f64>) -> Result<LoadProfile, DriverError> {
    crate::load::Table::new(times.to_vec(), values)
        .map(LoadProfile::Table)
        .map_err(|e| DriverError::Input {
            message: e.to_string(),
        })
}
