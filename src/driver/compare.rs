//! Rapier scene against the reduced-order model of the same joint, under the same load.

use std::path::Path;

use serde::Serialize;

use crate::fe::FeError;
use crate::load::LoadProfile;
use crate::reduce::{reduce, CreakElementParams, ReduceOptions};
use crate::rom::{CreakElement, CreakModel, Initial, RomRun, RunOptions};
use crate::scenario::{LoadFile, TemperatureField, TemperatureSpec};
use crate::scene::{scene_from_structure, SolverSettings};
use crate::structure::Structure;

use super::fixed::{run_fixed, FixedRunOptions};
use super::DriverError;

/// One slip in a comparison.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CompareSlip {
    /// Breakaway time (s).
    pub t: f64,
    /// Change of the relative displacement over the slip (m).
    pub step: f64,
    /// `+1` / `-1`.
    pub direction: f64,
}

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

/// The result of [`compare`].
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// The joint.
    pub joint: String,
    /// Creak-element parameters of the joint (from `reduce`).
    pub element: ElementSummary,
    /// The rapier run's slips.
    pub rapier: Vec<CompareSlip>,
    /// The ROM's slips.
    pub rom: Vec<CompareSlip>,
    /// Differences.
    pub errors: CompareErrors,
    /// The ROM run (samples for plots).
    #[serde(skip)]
    pub rom_run: RomRun,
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
}

fn fe(e: FeError) -> DriverError {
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
    rom_for_joint_with(structure, joint, |p| (delta_t.scaled(p.x1t), None))
}

/// The dynamic creak element of `joint`, with thermal displacements from `loads(params)`:
/// `(x1t, Some(x2t))`, or `(x1t, None)` for `x2t = alpha_r x1t`.
fn rom_for_joint_with(
    structure: &Structure,
    joint: &str,
    loads: impl FnOnce(&CreakElementParams) -> (LoadProfile, Option<LoadProfile>),
) -> Result<(CreakModel, CreakElementParams), DriverError> {
    let id = structure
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
        })?;
    let p = reduce(structure, id, &ReduceOptions::default()).map_err(fe)?;
    let element =
        CreakElement::dynamic(p.k1, p.k2, p.m1, p.m2).map_err(|e| DriverError::Input {
            message: e.to_string(),
        })?;
    let (x1t, x2t) = loads(&p);
    let builder = CreakModel::builder(element)
        .coulomb(p.fs, p.fk_force)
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

fn intervals(s: &[CompareSlip]) -> Vec<f64> {
    s.windows(2).map(|w| w[1].t - w[0].t).collect()
}

fn max_rel(a: &[f64], b: &[f64]) -> Option<f64> {
    a.iter()
        .zip(b)
        .map(|(x, y)| ((x - y) / y).abs())
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
}

/// Compare two slip lists (the second is the reference). `load_at(t)` converts a breakaway
/// time into the thermal load at which it happened (for the first-slip error).
pub fn compare_slips(
    rapier: &[CompareSlip],
    rom: &[CompareSlip],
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
        interval_rel_max: max_rel(&intervals(rapier), &intervals(rom)),
        direction_mismatches: rapier
            .iter()
            .zip(rom)
            .filter(|(a, b)| a.direction != b.direction)
            .count(),
    }
}

/// Run the rapier scene of `structure` (into `out/rapier`) and the ROM of `joint` under the
/// same load file (uniform or per-group histories, or a thermal environment), and compare
/// their slips (the first-slip error is on the pin's thermal displacement `x1t`).
pub fn compare(
    structure: &Structure,
    joint: &str,
    load: &LoadFile,
    t_end: f64,
    solver: SolverSettings,
    out: &Path,
) -> Result<Comparison, DriverError> {
    let field =
        TemperatureField::new(structure, load, Some(t_end)).map_err(|e| DriverError::Input {
            message: e.to_string(),
        })?;
    let (model, p, x1t_profile) = match &load.temperature {
        TemperatureSpec::Prescribed {
            uniform: Some(u),
            groups,
        } if groups.is_empty() => {
            let (model, p) = rom_for_joint(structure, joint, u)?;
            let x1t = u.scaled(p.x1t);
            (model, p, x1t)
        }
        _ => {
            // Per-group histories or a thermal environment: x1t and x2t are linear in the
            // member and cable temperature changes; their influence coefficients come from
            // one reduction per unit temperature change, then the histories are sampled.
            let (x1t, x2t) = thermal_displacements(structure, joint, &field, t_end)?;
            let x1 = x1t.clone();
            let (model, p) = rom_for_joint_with(structure, joint, move |_| (x1t, Some(x2t)))?;
            (model, p, x1)
        }
    };
    let rom_run = model
        .run(
            t_end,
            RunOptions::default()
                .initial(Initial::Steady)
                .sample_dt(t_end / 4000.0),
        )
        .map_err(|e| DriverError::Input {
            message: e.to_string(),
        })?;
    let scene = scene_from_structure(structure, solver)?;
    let field =
        TemperatureField::new(structure, load, Some(t_end)).map_err(|e| DriverError::Input {
            message: e.to_string(),
        })?;
    let opts = FixedRunOptions {
        t_end,
        load_name: load.path.display().to_string(),
        ..FixedRunOptions::default()
    };
    let rapier_dir = out.join("rapier");
    run_fixed(
        structure,
        &scene,
        &field,
        &opts,
        &rapier_dir,
        &mut |_, _, _| {},
    )?;
    let jid = structure
        .friction_joint_by_name(joint)
        .map(|j| j.index())
        .unwrap_or(0);
    let text =
        std::fs::read_to_string(rapier_dir.join("events.json")).map_err(|e| DriverError::Io {
            path: rapier_dir.join("events.json"),
            message: e.to_string(),
        })?;
    let events: Vec<serde_json::Value> =
        serde_json::from_str(&text).map_err(|e| DriverError::Io {
            path: rapier_dir.join("events.json"),
            message: e.to_string(),
        })?;
    let name = &structure.friction_joints()[jid].name;
    let rapier: Vec<CompareSlip> = events
        .iter()
        .filter(|e| e["joint"].as_str() == Some(name))
        .map(|e| CompareSlip {
            t: e["t"].as_f64().unwrap_or(f64::NAN),
            step: e["step"].as_f64().unwrap_or(f64::NAN),
            direction: e["direction"].as_f64().unwrap_or(0.0),
        })
        .collect();
    let rom: Vec<CompareSlip> = rom_run
        .slips
        .iter()
        .map(|s| CompareSlip {
            t: s.t,
            step: s.step,
            direction: s.direction,
        })
        .collect();
    let errors = compare_slips(&rapier, &rom, |t| x1t_profile.value(t));
    Ok(Comparison {
        joint: name.clone(),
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
        },
        rapier,
        rom,
        errors,
        rom_run,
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
    use crate::load::Table;
    let id = structure
        .friction_joint_by_name(joint)
        .ok_or_else(|| DriverError::Input {
            message: format!(
                "`{joint}` is not a friction joint of `{}`",
                structure.name()
            ),
        })?;
    let (nm, nc) = (structure.members().len(), structure.cables().len());
    let mut a = Vec::with_capacity(nm + nc);
    for c in 0..nm + nc {
        let mut load = ThermalLoad {
            members: vec![0.0; nm],
            cables: vec![0.0; nc],
            uniform: None,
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
    let table = |v: Vec<f64>| {
        Table::new(times.clone(), v)
            .map(LoadProfile::Table)
            .map_err(|e| DriverError::Input {
                message: e.to_string(),
            })
    };
    Ok((table(x1)?, table(x2)?))
}
