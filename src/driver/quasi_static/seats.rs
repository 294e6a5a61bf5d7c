//! Seats in the quasi-static model: each stuck seat's anchored slip rotations (a pin's
//! one, a ball's three) are penalty rows of the assembly with the anchors' angles as
//! slips (after the axial joints' slips in the slip vector), and a seat's moment and the
//! axial forces of the members that press it are linear functionals of the displacements,
//! so they get influence coefficients like the axial joints' holding forces.
//!
//! A seat breaks away when its law's event function at its moment (a pin: about its axis,
//! signed; a ball: the magnitude of the moment vector) and its normal load (a ball: the
//! compression of its pressing members; a pin: the magnitude of the resultant they carry,
//! as the scene's seat reads it) is not positive.

use nalgebra::DVector;

use super::QuasiStatic;
use crate::friction::{FrictionInput, FrictionLaw};
use crate::scene::linear::{Coupling, CouplingKind, LinearAssembly};
use crate::scene::{SceneModel, SeatKind};

/// A seat's anchored slip rotation as the model holds it.
#[derive(Clone, Debug)]
pub(super) struct HeldRow {
    /// The coupling (a [`CouplingKind::SeatAxis`]).
    pub coupling: usize,
    /// Penalty stiffness of the anchor (N m/rad).
    pub stiffness: f64,
}

/// A linear functional of the state: `g . u + sum c_i x_i + c0` (inputs `x`), plus the
/// slip coefficient `-k` on slip entry `slip` where it is an anchor's moment.
#[derive(Clone, Debug)]
pub(super) struct Functional {
    pub terms: Vec<(usize, f64)>,
    pub inputs: Vec<(usize, f64)>,
    pub constant: f64,
    pub slip: Option<(usize, f64)>,
}

/// One member pressing a seat: its axial force and its unit axis away from the seat.
#[derive(Clone, Debug)]
pub(super) struct Presser {
    pub force: Functional,
    pub away: [f64; 3],
}

/// A seat as the quasi-static model holds it.
#[derive(Clone, Debug)]
pub(super) struct HeldSeat {
    pub kind: SeatKind,
    /// The moment components (one per slip entry).
    pub moments: Vec<Functional>,
    pub pressers: Vec<Presser>,
}

fn coupling_force(c: &Coupling, k: f64) -> Functional {
    Functional {
        terms: c.terms.iter().map(|&(d, g)| (d, k * g)).collect(),
        inputs: c.rest.iter().map(|&(i, r)| (i, -k * r)).collect(),
        constant: 0.0,
        slip: None,
    }
}

/// The held rows and seats of `model` (`first_slip`: the axial joints' count), with the
/// anchors' penalty `penalty` (relative to each row's scale).
pub(super) fn held_seats(
    model: &SceneModel,
    asm: &LinearAssembly,
    first_slip: usize,
    penalty: f64,
) -> (Vec<HeldRow>, Vec<HeldSeat>) {
    let mut rows = Vec::new();
    let mut seats = Vec::new();
    let cs = asm.couplings();
    for (si, seat) in model.seats().iter().enumerate() {
        let mut moments = Vec::new();
        for (ci, c) in cs.iter().enumerate() {
            if !matches!(c.kind, CouplingKind::SeatAxis { seat, .. } if seat == si) {
                continue;
            }
            let k = penalty * c.scale;
            let mut m = coupling_force(c, k);
            m.slip = Some((first_slip + rows.len(), -k));
            moments.push(m);
            rows.push(HeldRow {
                coupling: ci,
                stiffness: k,
            });
        }
        let mut pressers = Vec::new();
        for &(fi, end) in &seat.normal.frames {
            let f = &model.frames()[fi];
            let axial = |ji: &usize| {
                f.chain.joints()[*ji].axes[0] != crate::scene::beam_chain::AxisSpring::Free
                    && f.chain.joints()[*ji].axes[0] != crate::scene::beam_chain::AxisSpring::Locked
            };
            let n = f.chain.joints().len();
            let joint = if end == 0 {
                (0..n).find(axial)
            } else {
                (0..n).rev().find(axial)
            };
            let Some(joint) = joint else { continue };
            let Some(c) = cs.iter().find(|c| {
                c.kind
                    == CouplingKind::ChainAxis {
                        frame: fi,
                        joint,
                        axis: 0,
                    }
            }) else {
                continue;
            };
            let r = f.chain.rotation();
            let a = [r[(0, 0)], r[(0, 1)], r[(0, 2)]];
            let s = if end == 0 { 1.0 } else { -1.0 };
            pressers.push(Presser {
                force: coupling_force(c, c.stiffness.unwrap_or(0.0)),
                away: [s * a[0], s * a[1], s * a[2]],
            });
        }
        for &mi in &seat.normal.members {
            let (Some(m), Some(sm)) = (asm.members().get(mi), model.members().get(mi)) else {
                continue;
            };
            let mut terms = Vec::new();
            for (d, sign) in [(m.b, 1.0), (m.a, -1.0)] {
                if let Some(d) = d {
                    terms.extend((0..3).map(|p| (d + p, sign * m.stiffness * m.axis[p])));
                }
            }
            let s = if sm.a == seat.slider { 1.0 } else { -1.0 };
            pressers.push(Presser {
                force: Functional {
                    terms,
                    inputs: vec![(m.channel, -m.stiffness * m.thermal_elongation)],
                    constant: m.pretension,
                    slip: None,
                },
                away: [s * m.axis[0], s * m.axis[1], s * m.axis[2]],
            });
        }
        seats.push(HeldSeat {
            kind: seat.kind,
            moments,
            pressers,
        });
    }
    (rows, seats)
}

/// Influence rows of a seat: its moment components, then its pressers' forces.
#[derive(Clone, Debug)]
pub(super) struct SeatRows {
    pub moments: Vec<Vec<f64>>,
    pub pressers: Vec<Vec<f64>>,
}

impl QuasiStatic {
    /// The influence row `[constant, per input..., per slip...]` of functional `f` (`self`
    /// factored).
    pub(super) fn functional_row(&self, f: &Functional) -> Vec<f64> {
        let mut g = DVector::zeros(self.ndof());
        for &(d, c) in &f.terms {
            g[d] += c;
        }
        let mut row = self.load_coefficients(&self.refined_solve(g));
        row[0] += f.constant;
        for &(i, c) in &f.inputs {
            row[1 + i] += c;
        }
        if let Some((s, c)) = f.slip {
            row[1 + self.channels + s] += c;
        }
        row
    }

    /// Every seat's influence rows for the current taut set.
    pub(super) fn seat_rows(&self) -> Vec<SeatRows> {
        self.seats
            .iter()
            .map(|s| SeatRows {
                moments: s.moments.iter().map(|f| self.functional_row(f)).collect(),
                pressers: s
                    .pressers
                    .iter()
                    .map(|p| self.functional_row(&p.force))
                    .collect(),
            })
            .collect()
    }

    /// Number of seats.
    pub fn seat_count(&self) -> usize {
        self.seats.len()
    }

    /// Each seat's moment components (N m: a pin's one about its axis, a ball's three,
    /// world axes) and normal load (N) at inputs `x` with slips `slips` (the axial joints'
    /// then the seats' anchor angles), from the influence coefficients.
    pub fn seat_loads(&self, x: &[f64], slips: &[f64]) -> Vec<(Vec<f64>, f64)> {
        let s = self.slips_past_initial(slips);
        self.seats
            .iter()
            .zip(self.influence.seat_rows())
            .map(|(seat, rows)| {
                let m = rows
                    .moments
                    .iter()
                    .map(|r| self.influence.evaluate(r, x, &s))
                    .collect();
                let forces: Vec<f64> = rows
                    .pressers
                    .iter()
                    .map(|r| self.influence.evaluate(r, x, &s))
                    .collect();
                (m, normal_load(seat, &forces))
            })
            .collect()
    }
}

/// A seat's normal load from its pressers' axial forces (tension positive), as the scene's
/// seat reads it.
fn normal_load(seat: &HeldSeat, forces: &[f64]) -> f64 {
    seat.kind
        .slip_kind()
        .normal_load(seat.pressers.iter().zip(forces).map(|(p, n)| (*n, p.away)))
}

/// Whether a seat's law (a copy, its normal load set) breaks away under moment components
/// `m` and normal load `n`; `None` when the seat has no pressers (fixed limits): the law
/// as it is.
pub(crate) fn seat_breaks_away(
    law: &dyn FrictionLaw,
    kind: SeatKind,
    m: &[f64],
    n: Option<f64>,
) -> bool {
    let mut law = law.boxed_clone();
    if let Some(n) = n {
        law.set_normal_load(n);
    }
    let hold = match kind {
        SeatKind::Pin { .. } => m.first().copied().unwrap_or(0.0),
        SeatKind::Ball => m.iter().map(|x| x * x).sum::<f64>().sqrt(),
    };
    law.event_function(&FrictionInput {
        hold_force: hold,
        ..FrictionInput::default()
    }) <= 0.0
}
