//! Where a sensor's raw value comes from, and its value in a state of the structure.

use crate::scenario::TemperatureField;
use crate::structure::{NodeId, Sensor, SensorKind, SensorTarget, Structure};

use super::super::DriverError;

/// Where a raw value comes from.
#[derive(Clone, Debug)]
pub(super) enum Probe {
    /// Acceleration along `dir` at `(1 - w) a + w b`.
    Accel {
        a: usize,
        b: usize,
        w: f64,
        dir: [f64; 3],
    },
    /// Displacement along `dir` at `(1 - w) a + w b`.
    Disp {
        a: usize,
        b: usize,
        w: f64,
        dir: [f64; 3],
    },
    /// Mechanical strain between `a` and `b` (reference positions `pa`, `pb`).
    Strain {
        a: usize,
        b: usize,
        pa: [f64; 3],
        pb: [f64; 3],
        rest: f64,
        cte: f64,
        temp: Temp,
    },
    /// A temperature.
    Temp(Temp),
}

#[derive(Clone, Debug)]
pub(super) enum Temp {
    Member(usize),
    Cable(usize),
    /// A node: its thermal fitting if the field has one, else the mean of `around`.
    Node {
        node: usize,
        around: Vec<Temp>,
    },
}

/// A state of the structure as the probes read it.
pub(super) struct ProbeInput<'a> {
    /// Time (s).
    pub t: f64,
    /// Node displacement (m) by node index.
    pub displacement: &'a dyn Fn(usize) -> [f64; 3],
    /// Node velocity (m/s) by node index; `None` in a quasi-static state (accelerations
    /// zero).
    pub velocity: Option<&'a dyn Fn(usize) -> [f64; 3]>,
    /// Member temperatures (K).
    pub member_temps: &'a [f64],
    /// Cable temperatures (K).
    pub cable_temps: &'a [f64],
    /// The run's temperatures (fittings).
    pub field: &'a TemperatureField,
    /// The structure's reference temperature (K).
    pub reference: f64,
    /// The dynamic step (s): accelerations are velocity differences over it.
    pub dt: f64,
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn lerp3(a: [f64; 3], b: [f64; 3], w: f64) -> [f64; 3] {
    [
        a[0] + (b[0] - a[0]) * w,
        a[1] + (b[1] - a[1]) * w,
        a[2] + (b[2] - a[2]) * w,
    ]
}

impl Probe {
    /// The probe of sensor `s` on `structure`.
    pub(super) fn new(structure: &Structure, s: &Sensor) -> Result<Self, DriverError> {
        let mismatch = || DriverError::Input {
            message: format!(
                "sensor `{}`: a {} cannot read {:?}",
                s.spec.name,
                s.spec.kind.keyword(),
                s.target
            ),
        };
        let point = || match s.target {
            SensorTarget::Node(n) => Ok((n.index(), n.index(), 0.0)),
            SensorTarget::Point { a, b, fraction } => Ok((a.index(), b.index(), fraction)),
            SensorTarget::Member(_) | SensorTarget::Cable(_) => Err(mismatch()),
        };
        let dir = s.direction.unwrap_or([1.0, 0.0, 0.0]);
        Ok(match &s.spec.kind {
            SensorKind::Accelerometer { .. } => {
                let (a, b, w) = point()?;
                Probe::Accel { a, b, w, dir }
            }
            SensorKind::Displacement { .. } => {
                let (a, b, w) = point()?;
                Probe::Disp { a, b, w, dir }
            }
            SensorKind::StrainGauge { .. } => match s.target {
                SensorTarget::Cable(c) => {
                    let cable = structure.cable(c);
                    let rest = cable.length - cable.preload_elongation();
                    let temp = Temp::Cable(c.index());
                    strain(structure, [cable.a, cable.b], rest, cable.section.cte, temp)
                }
                SensorTarget::Member(m) => {
                    let member = structure.member(m);
                    let (rest, cte) = (member.length, member.section.cte);
                    let temp = Temp::Member(m.index());
                    strain(structure, [member.a, member.b], rest, cte, temp)
                }
                SensorTarget::Node(_) | SensorTarget::Point { .. } => return Err(mismatch()),
            },
            SensorKind::Thermocouple { .. } => Probe::Temp(match s.target {
                SensorTarget::Member(m) => Temp::Member(m.index()),
                SensorTarget::Cable(c) => Temp::Cable(c.index()),
                SensorTarget::Node(n) | SensorTarget::Point { a: n, .. } => Temp::Node {
                    node: n.index(),
                    around: structure
                        .members_at(n)
                        .into_iter()
                        .map(|m| Temp::Member(m.index()))
                        .chain(
                            structure
                                .cables_at(n)
                                .into_iter()
                                .map(|c| Temp::Cable(c.index())),
                        )
                        .collect(),
                },
            }),
        })
    }

    /// `true` for an accelerometer.
    pub(super) fn is_acceleration(&self) -> bool {
        matches!(self, Probe::Accel { .. })
    }

    /// Whether the probe reads displacements (which a quasi-static row has to solve for).
    pub(super) fn reads_displacement(&self) -> bool {
        matches!(self, Probe::Disp { .. } | Probe::Strain { .. })
    }

    /// The raw value in state `s`. An accelerometer differences its projected velocity
    /// against `last_velocity` over `s.dt` and stores the new one there (zero without
    /// velocities, `last_velocity` kept).
    pub(super) fn read(&self, s: &ProbeInput<'_>, last_velocity: &mut f64) -> f64 {
        match self {
            Probe::Accel { a, b, w, dir } => match s.velocity {
                Some(v) => {
                    let vp = dot(lerp3(v(*a), v(*b), *w), *dir);
                    let acc = (vp - *last_velocity) / s.dt;
                    *last_velocity = vp;
                    acc
                }
                None => 0.0,
            },
            Probe::Disp { a, b, w, dir } => {
                dot(lerp3((s.displacement)(*a), (s.displacement)(*b), *w), *dir)
            }
            Probe::Strain {
                a,
                b,
                pa,
                pb,
                rest,
                cte,
                temp,
            } => {
                let (ua, ub) = ((s.displacement)(*a), (s.displacement)(*b));
                let d = [
                    pb[0] + ub[0] - pa[0] - ua[0],
                    pb[1] + ub[1] - pa[1] - ua[1],
                    pb[2] + ub[2] - pa[2] - ua[2],
                ];
                let l = dot(d, d).sqrt();
                let temperature = temp.read(s);
                let l_rest = rest * (1.0 + cte * (temperature - s.reference));
                (l - l_rest) / l_rest
            }
            Probe::Temp(temp) => temp.read(s),
        }
    }
}

/// The strain probe between `ends` (rest length `rest` at the reference temperature,
/// expansion coefficient `cte`) reading its temperature from `temp`.
fn strain(structure: &Structure, ends: [NodeId; 2], rest: f64, cte: f64, temp: Temp) -> Probe {
    let pos = |n: NodeId| {
        let p = structure.node(n).position;
        [p.x, p.y, p.z]
    };
    Probe::Strain {
        a: ends[0].index(),
        b: ends[1].index(),
        pa: pos(ends[0]),
        pb: pos(ends[1]),
        rest,
        cte,
        temp,
    }
}

impl Temp {
    fn read(&self, s: &ProbeInput<'_>) -> f64 {
        match self {
            Temp::Member(i) => s.member_temps.get(*i).copied().unwrap_or(s.reference),
            Temp::Cable(i) => s.cable_temps.get(*i).copied().unwrap_or(s.reference),
            Temp::Node { node, around } => {
                s.field.fitting_temperature(*node, s.t).unwrap_or_else(|| {
                    if around.is_empty() {
                        s.reference
                    } else {
                        around.iter().map(|x| x.read(s)).sum::<f64>() / around.len() as f64
                    }
                })
            }
        }
    }
}
