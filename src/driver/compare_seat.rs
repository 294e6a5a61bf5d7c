//! `creak compare` on a seat (a pin in a clevis, a ball in a socket): the rapier scene
//! against the seat's rotational creak element ([`crate::reduce::reduce_seat`]).
//!
//! The element is reduced about one slip direction `d` (a pin's axis; a ball's the
//! direction of the moment the load at the end of the run puts on the stuck seat), and
//! its free thermal rotations `x1t(t)`, `x2t(t)` are linear in the member and cable
//! temperature changes and the members' through-section differences: one `fe` statics per
//! channel that the load moves ([`SeatInfluence`]), then the histories are sampled. Units
//! are rotational: k in N m/rad, m in kg m^2, the interface "force" the seat's moment about
//! `d` in N m, slips in rad. The first-slip error is on the stuck seat's moment demand at
//! the two breakaways.
//!
//! What the element leaves out, said in the comparison's warnings: a load-dependent limit
//! is held at the reference state's normal load (the scene's follows the member's load), a
//! ball slides along `d` only (the scene's along its moment).

use nalgebra::Vector3;

use crate::fe::ThermalLoad;
use crate::reduce::{reduce_seat_with_influence, SeatInfluence};
use crate::rom::CreakElement;
use crate::scenario::TemperatureField;
use crate::structure::{FrictionJointId, Structure};

use super::compare::{
    choose_for_omega_h, element_builder, fe, sample_times, table, CompareOptions, ElementSummary,
    RomSide, SeatSummary, RIGID_SOCKET_RATIO,
};
use super::DriverError;

/// A relative change of a load-dependent limit over the run above this is warned about.
const LIMIT_CHANGE_NOTE: f64 = 1e-3;

/// The load channels of `s` a field can move: member temperatures, cable temperatures,
/// then the three components of each frame member's through-section difference (when
/// `gradients`).
struct Channels {
    members: usize,
    cables: usize,
    frames: Vec<usize>,
}

impl Channels {
    fn new(s: &Structure, gradients: bool) -> Self {
        let frames = if gradients {
            (0..s.members().len())
                .filter(|&i| s.members()[i].is_frame())
                .collect()
        } else {
            Vec::new()
        };
        Self {
            members: s.members().len(),
            cables: s.cables().len(),
            frames,
        }
    }

    fn len(&self) -> usize {
        self.members + self.cables + 3 * self.frames.len()
    }

    /// The values of every channel of `load`.
    fn values(&self, load: &ThermalLoad) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.len());
        v.extend_from_slice(&load.members);
        v.extend_from_slice(&load.cables);
        for &m in &self.frames {
            let g = load.gradients.get(m).copied().unwrap_or_default();
            v.extend_from_slice(g.as_slice());
        }
        v
    }

    /// The unit load of channel `c`.
    fn unit(&self, s: &Structure, c: usize) -> ThermalLoad {
        let mut load = ThermalLoad::zero(s);
        load.uniform = None;
        if c < self.members {
            load.members[c] = 1.0;
        } else if c < self.members + self.cables {
            load.cables[c - self.members] = 1.0;
        } else {
            let k = c - self.members - self.cables;
            load.gradients = vec![Vector3::zeros(); self.members];
            load.gradients[self.frames[k / 3]][k % 3] = 1.0;
        }
        load
    }
}

/// The thermal load of `field` at `t` (changes from the reference temperature).
fn load_at(s: &Structure, field: &TemperatureField, t: f64) -> ThermalLoad {
    let r = field.reference();
    let (mut tm, mut tc, mut g) = (Vec::new(), Vec::new(), Vec::new());
    field.member_temperatures(t, &mut tm);
    field.cable_temperatures(t, &mut tc);
    if field.has_gradients() {
        field.member_gradients(t, s.members().len(), &mut g);
    }
    ThermalLoad {
        members: tm.iter().map(|x| x - r).collect(),
        cables: tc.iter().map(|x| x - r).collect(),
        uniform: None,
        gradients: g,
    }
}

/// Sampled histories of the seat's free rotations, its stuck moment demand and its normal
/// load change under `field`.
struct SeatHistories {
    times: Vec<f64>,
    x1t: Vec<f64>,
    x2t: Vec<f64>,
    normal: Vec<f64>,
}

fn seat_histories(
    s: &Structure,
    influence: &SeatInfluence,
    field: &TemperatureField,
    t_end: f64,
) -> Result<SeatHistories, DriverError> {
    let channels = Channels::new(s, field.has_gradients());
    let times = sample_times(field, t_end);
    let samples: Vec<Vec<f64>> = times
        .iter()
        .map(|&t| channels.values(&load_at(s, field, t)))
        .collect();
    // One statics per channel the field moves.
    let mut coefficients = vec![[0.0; 4]; channels.len()];
    for (c, k) in coefficients.iter_mut().enumerate() {
        if samples.iter().any(|v| v[c] != 0.0) {
            *k = influence.rotations(s, &channels.unit(s, c)).map_err(fe)?;
        }
    }
    let mut h = SeatHistories {
        times,
        x1t: Vec::new(),
        x2t: Vec::new(),
        normal: Vec::new(),
    };
    for v in &samples {
        let mut sum = [0.0; 4];
        for (x, k) in v.iter().zip(&coefficients) {
            for (a, b) in sum.iter_mut().zip(k) {
                *a += x * b;
            }
        }
        h.x1t.push(sum[0]);
        h.x2t.push(sum[1]);
        h.normal.push(sum[3]);
    }
    Ok(h)
}

/// The ROM side of a comparison on seat `id`: its rotational creak element under `field`.
pub(super) fn seat_rom(
    s: &Structure,
    id: FrictionJointId,
    field: &TemperatureField,
    t_end: f64,
    options: &CompareOptions,
) -> Result<RomSide, DriverError> {
    let (p, influence) =
        reduce_seat_with_influence(s, id, Some(&load_at(s, field, t_end))).map_err(fe)?;
    let joint = s.friction_joint(id);
    let h = seat_histories(s, &influence, field, t_end)?;
    let rigid = p.k1.is_infinite();
    // A rigid socket: one DOF, run as a socket side much stiffer and heavier than the
    // slider's (the same frequency, a velocity RIGID_SOCKET_RATIO times smaller: a light
    // stiff socket would ring fast and re-stick the seat at once).
    let (k1, m1) = if rigid {
        (RIGID_SOCKET_RATIO * p.k2, RIGID_SOCKET_RATIO * p.m2)
    } else {
        (p.k1, p.m1)
    };
    let hs = options.solver.substep_dt();
    let w1 = (k1 / m1).sqrt() * hs;
    let w2 = (p.k2 / p.m2).sqrt() * hs;
    let chosen = choose_for_omega_h(options.rom, w1, w2);
    let beta = options.damping_beta;
    let input = |e: crate::rom::RomError| DriverError::Input {
        message: e.to_string(),
    };
    let element = match chosen.0 {
        crate::rom::ElementKind::Static => CreakElement::static_element(k1, p.k2),
        crate::rom::ElementKind::Dynamic => CreakElement::dynamic(k1, p.k2, m1, p.m2)
            .and_then(|e| e.with_damping(beta * k1, beta * p.k2)),
    }
    .map_err(input)?;
    let k_series = k1 * p.k2 / (k1 + p.k2);
    let demand: Vec<f64> = h
        .x1t
        .iter()
        .zip(&h.x2t)
        .map(|(a, b)| (p.reference_moment + k_series * (a - b)).abs())
        .collect();
    let model = element_builder(element, joint, p.reference_moment, (p.ms, p.mk))?
        .x1t(table(&h.times, h.x1t.clone())?)
        .x2t(table(&h.times, h.x2t.clone())?)
        .build()
        .map_err(input)?;
    let change = h
        .normal
        .iter()
        .copied()
        .fold(0.0_f64, |m, n| if n.abs() > m.abs() { n } else { m });
    let mut warnings = Vec::new();
    if joint.normal_load.is_some() {
        let limit_change = (joint.static_limit_at(p.normal_load + change) - p.ms).abs();
        if limit_change > LIMIT_CHANGE_NOTE * p.ms {
            warnings.push(format!(
                "seat `{}`'s static limit follows its normal load in the scene ({:.6e} N at T_ref, {change:+.6e} N at most over the run: {:.3} % of Ms); the element holds it at the reference state's {:.6e} N m",
                joint.name,
                p.normal_load,
                100.0 * limit_change / p.ms,
                p.ms
            ));
        }
    }
    if p.kind == crate::structure::SlipKind::Ball {
        warnings.push(format!(
            "ball seat `{}`: the element slides along d = ({:.6}, {:.6}, {:.6}) only (the moment's direction at the end of the run); the scene's ball slides along its moment",
            joint.name, p.direction[0], p.direction[1], p.direction[2]
        ));
    }
    let mut notes = vec![format!(
        "seat `{}` ({}): a rotational element, k in N m/rad, m in kg m^2, forces in N m, slips in rad{}",
        joint.name,
        p.kind.name(),
        if rigid {
            format!(
                "; its socket is held rigidly, run as k1 = {RIGID_SOCKET_RATIO:e} k2, m1 = {RIGID_SOCKET_RATIO:e} m2 (one DOF)"
            )
        } else {
            String::new()
        }
    )];
    if p.reference_moment != 0.0 {
        notes.push(format!(
            "the seat's moment at T_ref ({:.6e} N m, from cable pretension and initial offsets) is included: the ROM starts from that pre-stressed state",
            p.reference_moment
        ));
    }
    Ok(RomSide {
        model,
        element: ElementSummary {
            k1: p.k1,
            k2: p.k2,
            m1: p.m1,
            m2: p.m2,
            fs: p.ms,
            fk_force: p.mk,
            x1t_per_k: p.x1t,
            alpha_r: p.alpha_r,
            kappa: p.kappa,
            mu: p.m2 / p.m1,
            omega: p.omega1,
            reference_force: p.reference_moment,
            seat: Some(SeatSummary {
                kind: p.kind,
                // `+ 0.0` writes a negative zero as 0.
                direction: p.direction.map(|x| x + 0.0),
                rigid_socket: rigid,
                normal_load_n: p.normal_load + 0.0,
                normal_load_change_n: change,
            }),
        },
        chosen,
        omega_h: (w1, w2),
        load_at: table(&h.times, demand)?,
        notes,
        warnings,
    })
}
