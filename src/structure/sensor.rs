//! Sensors of a structure: a [`SensorSpec`] resolved against the structure's items.

use crate::instruments::{InstrumentError, SensorKind, SensorSpec};

use super::{CableId, MemberId, NodeId, Structure, StructureError};

/// Where a sensor reads its raw value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SensorTarget {
    /// A node.
    Node(NodeId),
    /// A point on the segment between two nodes (a member's or cable's ends):
    /// `(1 - fraction) * a + fraction * b`.
    Point {
        /// First end node.
        a: NodeId,
        /// Second end node.
        b: NodeId,
        /// Fraction from `a` to `b`, in `[0, 1]`.
        fraction: f64,
    },
    /// A member (strain gauge, thermocouple).
    Member(MemberId),
    /// A cable (strain gauge, thermocouple).
    Cable(CableId),
}

/// A validated sensor of a structure.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensor {
    /// The declaration.
    pub spec: SensorSpec,
    /// Where it reads.
    pub target: SensorTarget,
    /// Unit measuring direction (structure frame) for accelerometers and displacement
    /// gauges.
    pub direction: Option<[f64; 3]>,
}

impl Sensor {
    /// The channel name.
    pub fn name(&self) -> &str {
        &self.spec.name
    }
}

fn invalid(e: InstrumentError) -> StructureError {
    match e {
        InstrumentError::InvalidSensor {
            sensor,
            field,
            message,
        } => StructureError::InvalidSensor {
            sensor,
            field,
            message,
        },
        other => StructureError::InvalidSensor {
            sensor: String::new(),
            field: "",
            message: other.to_string(),
        },
    }
}

impl Structure {
    /// The sensors declared with the structure, in declaration order.
    pub fn sensors(&self) -> &[Sensor] {
        &self.sensors
    }

    /// The declared sensor with this name.
    pub fn sensor_by_name(&self, name: &str) -> Option<&Sensor> {
        self.sensors.iter().find(|s| s.spec.name == name)
    }

    /// Resolve a sensor declaration against this structure: its link must exist and be
    /// of a kind the sensor can sit on (accelerometers and displacement gauges: a node,
    /// member or cable; strain gauges: a member or cable; thermocouples: any link).
    pub fn resolve_sensor(&self, spec: &SensorSpec) -> Result<Sensor, StructureError> {
        let link = spec.kind.link();
        let (node, member, cable) = (
            self.node_by_name(link),
            self.member_by_name(link),
            self.cable_by_name(link),
        );
        self.resolve_sensor_at(spec, node, member, cable)
    }

    /// [`resolve_sensor`](Self::resolve_sensor) with the sensor's link already looked up
    /// (the builder looks names up in an index).
    pub(crate) fn resolve_sensor_at(
        &self,
        spec: &SensorSpec,
        node: Option<NodeId>,
        member: Option<MemberId>,
        cable: Option<CableId>,
    ) -> Result<Sensor, StructureError> {
        spec.validate().map_err(invalid)?;
        let link = spec.kind.link();
        if node.is_none() && member.is_none() && cable.is_none() {
            return Err(StructureError::UnknownSensorLink {
                sensor: spec.name.clone(),
                link: link.to_string(),
            });
        }
        let placement = |needs: &'static str| StructureError::SensorPlacement {
            sensor: spec.name.clone(),
            kind: spec.kind.keyword(),
            link: link.to_string(),
            needs,
        };
        let ends = || {
            member
                .map(|m| (self.member(m).a, self.member(m).b))
                .or_else(|| cable.map(|c| (self.cable(c).a, self.cable(c).b)))
        };
        let target = match &spec.kind {
            SensorKind::Accelerometer { at, .. } | SensorKind::Displacement { at, .. } => {
                match (node, ends()) {
                    (Some(n), _) => {
                        if at.is_some() {
                            return Err(StructureError::InvalidSensor {
                                sensor: spec.name.clone(),
                                field: "at",
                                message: format!(
                                    "places a sensor along a member or cable; `{link}` is a node"
                                ),
                            });
                        }
                        SensorTarget::Node(n)
                    }
                    (None, Some((a, b))) => SensorTarget::Point {
                        a,
                        b,
                        fraction: at.unwrap_or(0.5),
                    },
                    (None, None) => {
                        return Err(placement("a node, member or cable link"));
                    }
                }
            }
            SensorKind::StrainGauge { .. } => match (member, cable) {
                (Some(m), _) => SensorTarget::Member(m),
                (None, Some(c)) => SensorTarget::Cable(c),
                (None, None) => return Err(placement("a member or cable link")),
            },
            SensorKind::Thermocouple { .. } => match (node, member, cable) {
                (Some(n), _, _) => SensorTarget::Node(n),
                (None, Some(m), _) => SensorTarget::Member(m),
                (None, None, Some(c)) => SensorTarget::Cable(c),
                (None, None, None) => return Err(placement("any link")),
            },
        };
        let direction = spec.kind.direction().map(|d| {
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            [d[0] / n, d[1] / n, d[2] / n]
        });
        Ok(Sensor {
            spec: spec.clone(),
            target,
            direction,
        })
    }
}
