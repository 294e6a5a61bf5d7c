//! The outputs of a dimensionless run (what `creak rom` writes): the JSON document
//! ([`DimensionlessRun::to_json`]) and the sampled histories as CSV
//! ([`DimensionlessRun::write_csv`]), and of a transmissibility sweep
//! ([`SweepRun::to_json`]); the figures are in `figure.rs`. Names are the dimensionless
//! ones: time `tau`, displacements `xi` (units of `x* = Fs / k1`), forces in units of
//! `Fs`.

use std::path::Path;

use serde::{Serialize, Serializer};

use crate::load::LoadProfile;

use super::{closed_form, Dimensionless, ElementKind, EnergyBalance, Initial, RomError, RomRun};
use super::{SlipEnd, SlipEvent, TransmissibilityPoint, TransmissibilitySweep};

/// A dimensionless run with what it was run from.
#[derive(Clone, Copy, Debug)]
pub struct DimensionlessRun<'a> {
    /// The element's dimensionless parameters.
    pub dims: &'a Dimensionless,
    /// The initial condition.
    pub initial: Initial,
    /// The pin's thermal displacement `xi1t(tau)`: its SPEC text and profile.
    pub load: (&'a str, &'a LoadProfile),
    /// An explicit slider thermal displacement `xi2t(tau)` (else `alpha_r xi1t`).
    pub load_slider: Option<(&'a str, &'a LoadProfile)>,
    /// End of the run (tau).
    pub t_end: f64,
    /// The run.
    pub run: &'a RomRun,
    /// The joint's friction law as given (`{"name": ..., "parameters": {...}}`), when it
    /// is not the Coulomb friction of `dims.fk`; written as `law`.
    pub law: Option<&'a serde_json::Value>,
}

/// The closed forms of the element (spec creak model) for its parameters and load.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ClosedForms {
    /// Pin thermal displacement at the first breakaway.
    pub xi1t_cr: f64,
    /// Step of a slip of the static element, `A_c`.
    pub step: f64,
    /// Load change between successive slips.
    pub load_between_slips: f64,
    /// Slips per unit time under a ramp load.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub creak_frequency: Option<f64>,
    /// Jump of the relative acceleration at breakaway (dynamic element).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub accel_jump: Option<f64>,
    /// Upper bound of a dynamic element's step (matched masses).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_upper_bound: Option<f64>,
}

impl ClosedForms {
    /// The closed forms of `d` under the pin load `load`.
    pub fn new(d: &Dimensionless, load: &LoadProfile) -> Self {
        let dynamic = d.element == ElementKind::Dynamic;
        Self {
            xi1t_cr: closed_form::xi1t_cr(d.kappa, d.alpha_r),
            step: closed_form::step(d.kappa, d.fk),
            load_between_slips: closed_form::load_between_slips(d.kappa, d.alpha_r, d.fk),
            creak_frequency: match load {
                LoadProfile::Ramp { rate, .. } => Some(closed_form::creak_frequency(
                    1.0, *rate, d.kappa, d.alpha_r, d.fk,
                )),
                _ => None,
            },
            accel_jump: dynamic.then(|| closed_form::dynamic_accel_jump(d.mu, d.fk)),
            step_upper_bound: dynamic.then(|| closed_form::dynamic_matched_step(d.kappa, d.fk)),
        }
    }
}

#[derive(Serialize)]
struct Parameters {
    kappa: f64,
    alpha_r: f64,
    fk: f64,
    mu: Option<f64>,
    kappa0: Option<f64>,
    mu0: Option<f64>,
    zeta: f64,
    gamma: f64,
    gamma0: f64,
    initial: Initial,
}

#[derive(Serialize)]
struct Load<'a> {
    spec: &'a str,
    profile: &'a LoadProfile,
}

/// The JSON document of a run.
#[derive(Serialize)]
struct Document<'a> {
    element: ElementKind,
    parameters: Parameters,
    #[serde(skip_serializing_if = "Option::is_none")]
    law: Option<&'a serde_json::Value>,
    load: Load<'a>,
    load_slider: Option<Load<'a>>,
    t_end: f64,
    closed_form: ClosedForms,
    #[serde(serialize_with = "dimensionless_slips")]
    slips: &'a [SlipEvent],
    slip_count: usize,
    energy: &'a EnergyBalance,
    pieces: usize,
    iterations: usize,
}

/// The slips with their dimensionless names (`tau`, `xi1t`).
fn dimensionless_slips<S: Serializer>(slips: &&[SlipEvent], s: S) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Slip {
        tau: f64,
        xi1t: f64,
        step: f64,
        duration: f64,
        direction: f64,
        force_before: f64,
        force_after: f64,
        accel_jump_start: f64,
        accel_jump_end: f64,
        end: SlipEnd,
    }
    s.collect_seq(slips.iter().map(|e| Slip {
        tau: e.t,
        xi1t: e.x1t,
        step: e.step,
        duration: e.duration,
        direction: e.direction,
        force_before: e.force_before,
        force_after: e.force_after,
        accel_jump_start: e.accel_jump_start,
        accel_jump_end: e.accel_jump_end,
        end: e.end,
    }))
}

impl DimensionlessRun<'_> {
    /// The run as a pretty-printed JSON document: element, parameters, loads, end time,
    /// closed forms, the slips (`tau`, `xi1t`, step, duration, direction, forces,
    /// acceleration jumps, how each ended), their count, the energy balance, pieces and
    /// root-finder iterations.
    pub fn to_json(&self) -> serde_json::Result<String> {
        let d = self.dims;
        let (spec, profile) = self.load;
        let doc = Document {
            element: d.element,
            parameters: Parameters {
                kappa: d.kappa,
                alpha_r: d.alpha_r,
                fk: d.fk,
                mu: (d.element == ElementKind::Dynamic).then_some(d.mu),
                kappa0: d.kappa0,
                mu0: d.mu0,
                zeta: d.zeta,
                gamma: d.gamma,
                gamma0: d.gamma0,
                initial: self.initial,
            },
            law: self.law,
            load: Load { spec, profile },
            load_slider: self
                .load_slider
                .map(|(spec, profile)| Load { spec, profile }),
            t_end: self.t_end,
            closed_form: ClosedForms::new(d, profile),
            slips: &self.run.slips,
            slip_count: self.run.slips.len(),
            energy: &self.run.energy,
            pieces: self.run.pieces,
            iterations: self.run.iterations,
        };
        serde_json::to_string_pretty(&doc)
    }

    /// Write the sampled histories to `path` as CSV: `tau, xi1t, xi2t, xi1, xi2, xi3,
    /// dxi, dxi_ddot, xi3_ddot, f, state` (`xi3` and `xi3_ddot` NaN without a structure).
    pub fn write_csv(&self, path: &Path) -> Result<(), RomError> {
        let io = |e: &dyn std::fmt::Display| RomError::Io {
            path: path.to_path_buf(),
            message: e.to_string(),
        };
        let mut w = csv::Writer::from_path(path).map_err(|e| io(&e))?;
        w.write_record([
            "tau", "xi1t", "xi2t", "xi1", "xi2", "xi3", "dxi", "dxi_ddot", "xi3_ddot", "f", "state",
        ])
        .map_err(|e| io(&e))?;
        for s in &self.run.samples {
            let state = format!("{:?}", s.state);
            w.write_record(&[
                s.t.to_string(),
                s.x1t.to_string(),
                s.x2t.to_string(),
                s.x1.to_string(),
                s.x2.to_string(),
                s.x3.to_string(),
                s.dx.to_string(),
                s.rel_acc.to_string(),
                s.a3.to_string(),
                s.force.to_string(),
                state,
            ])
            .map_err(|e| io(&e))?;
        }
        w.flush().map_err(|e| io(&e))
    }
}

/// A transmissibility sweep with the range it ran over (what `creak rom
/// transmissibility` writes).
#[derive(Clone, Copy, Debug)]
pub struct SweepRun<'a> {
    /// The sweep's parameters.
    pub sweep: &'a TransmissibilitySweep,
    /// Smallest `omega_c / omega`.
    pub ratio_min: f64,
    /// Largest `omega_c / omega`.
    pub ratio_max: f64,
    /// The points, in ratio order.
    pub points: &'a [TransmissibilityPoint],
}

impl SweepRun<'_> {
    /// The sweep as a pretty-printed JSON document: the parameters (kappa, fk, kappa0,
    /// zeta, the ratio range and the number of points) and the points.
    pub fn to_json(&self) -> serde_json::Result<String> {
        #[derive(Serialize)]
        struct Parameters {
            kappa: f64,
            fk: f64,
            kappa0: f64,
            zeta: f64,
            ratio_min: f64,
            ratio_max: f64,
            points: usize,
        }
        #[derive(Serialize)]
        struct Document<'a> {
            parameters: Parameters,
            points: &'a [TransmissibilityPoint],
        }
        let s = self.sweep;
        serde_json::to_string_pretty(&Document {
            parameters: Parameters {
                kappa: s.kappa,
                fk: s.fk,
                kappa0: s.kappa0,
                zeta: s.zeta,
                ratio_min: self.ratio_min,
                ratio_max: self.ratio_max,
                points: self.points.len(),
            },
            points: self.points,
        })
    }
}
