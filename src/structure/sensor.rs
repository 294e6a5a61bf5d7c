//! Sensors of a structure: what a sensor measures and where ([`SensorKind`]), its
//! declaration with its signal chain ([`SensorSpec`], from the structure file or a run
//! file) and the sensor resolved against the structure's items ([`Sensor`]).

use crate::instruments::{ChainSpec, InstrumentError};

use super::{CableId, MemberId, NodeId, Structure, StructureError};

/// What a sensor measures and where. `link` names a link of the structure file: a node
/// (fitting) link, a member link or a cable link; which are allowed depends on the kind.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[non_exhaustive]
pub enum SensorKind {
    /// Acceleration along a direction (m/s²) at a node, or at a point of a member or
    /// cable (linear between its end nodes: the truss idealisation has no bending).
    Accelerometer {
        /// Node, member or cable link.
        link: String,
        /// On a member or cable: the fraction of the way from its first to its second
        /// end node, in `[0, 1]` (default 0.5). Not allowed on a node.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<f64>,
        /// Measuring direction in the structure (root) frame; normalised on use.
        direction: [f64; 3],
    },
    /// Mechanical axial strain of a member or cable (thermal part removed):
    /// `(l - l_rest(T)) / l_rest(T)`.
    StrainGauge {
        /// Member or cable link.
        link: String,
    },
    /// Temperature (K) of a member, a cable or a node (a node reads its thermal fitting
    /// when the thermal network has one, else the mean of the members and cables at it).
    Thermocouple {
        /// Any link.
        link: String,
    },
    /// Displacement from the reference position along a direction (m), e.g. a laser
    /// interferometer; placed like an accelerometer.
    #[serde(rename = "displacement_gauge")]
    Displacement {
        /// Node, member or cable link.
        link: String,
        /// Fraction along a member or cable, as for an accelerometer.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<f64>,
        /// Measuring direction in the structure (root) frame; normalised on use.
        direction: [f64; 3],
    },
}

impl SensorKind {
    /// The kind named by `keyword` (see [`SensorKind::keyword`]) on `link`; `point` is the
    /// fraction along a member or cable and the measuring direction, used by
    /// accelerometers and displacement gauges only. `None` for an unknown keyword or a
    /// point sensor without a direction.
    pub fn from_keyword(
        keyword: &str,
        link: String,
        at: Option<f64>,
        direction: Option<[f64; 3]>,
    ) -> Option<Self> {
        Some(match keyword {
            "accelerometer" => SensorKind::Accelerometer {
                link,
                at,
                direction: direction?,
            },
            "displacement_gauge" => SensorKind::Displacement {
                link,
                at,
                direction: direction?,
            },
            "strain_gauge" => SensorKind::StrainGauge { link },
            "thermocouple" => SensorKind::Thermocouple { link },
            _ => return None,
        })
    }

    /// The link the sensor sits on.
    pub fn link(&self) -> &str {
        match self {
            SensorKind::Accelerometer { link, .. }
            | SensorKind::StrainGauge { link }
            | SensorKind::Thermocouple { link }
            | SensorKind::Displacement { link, .. } => link,
        }
    }

    /// The keyword used in files (`accelerometer`, `strain_gauge`, `thermocouple`,
    /// `displacement_gauge`).
    pub fn keyword(&self) -> &'static str {
        match self {
            SensorKind::Accelerometer { .. } => "accelerometer",
            SensorKind::StrainGauge { .. } => "strain_gauge",
            SensorKind::Thermocouple { .. } => "thermocouple",
            SensorKind::Displacement { .. } => "displacement_gauge",
        }
    }

    /// The unit as a column-name suffix (`m_s2`, `strain`, `K`, `m`).
    pub fn unit(&self) -> &'static str {
        match self {
            SensorKind::Accelerometer { .. } => "m_s2",
            SensorKind::StrainGauge { .. } => "strain",
            SensorKind::Thermocouple { .. } => "K",
            SensorKind::Displacement { .. } => "m",
        }
    }

    /// The unit for people (`m/s²`, `-`, `K`, `m`).
    pub fn unit_symbol(&self) -> &'static str {
        match self {
            SensorKind::Accelerometer { .. } => "m/s²",
            SensorKind::StrainGauge { .. } => "-",
            SensorKind::Thermocouple { .. } => "K",
            SensorKind::Displacement { .. } => "m",
        }
    }

    /// The position along a member, for the kinds that have one.
    pub fn at(&self) -> Option<f64> {
        match self {
            SensorKind::Accelerometer { at, .. } | SensorKind::Displacement { at, .. } => *at,
            _ => None,
        }
    }

    /// The measuring direction, for the kinds that have one.
    pub fn direction(&self) -> Option<[f64; 3]> {
        match self {
            SensorKind::Accelerometer { direction, .. }
            | SensorKind::Displacement { direction, .. } => Some(*direction),
            _ => None,
        }
    }
}

/// The sensor-kind keywords accepted in files.
pub const SENSOR_KINDS: &[&str] = &[
    "accelerometer",
    "strain_gauge",
    "thermocouple",
    "displacement_gauge",
];

/// A sensor: what it measures and its signal chain.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorSpec {
    /// Channel name (letters, digits, `_`, `-`, `.`; used in column and file names).
    pub name: String,
    /// The measured quantity.
    #[serde(flatten)]
    pub kind: SensorKind,
    /// Pass band (Hz): `[low, high]`; `low = 0` means a low-pass only (e.g. 0-500 Hz
    /// piezoresistive), both edges a band-pass (5-8000 Hz piezoelectric). `None`: ideal.
    #[serde(default)]
    pub band: Option<[f64; 2]>,
    /// Filter order of each edge (1 to 20; default 2, a typical sensor roll-off).
    #[serde(default)]
    pub filter_order: Option<usize>,
    /// RMS of the additive white noise floor per recorded sample (units of the channel).
    #[serde(default)]
    pub noise_rms: f64,
}

/// Characters allowed in a sensor name.
pub fn valid_sensor_name(name: &str) -> bool {
    !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
}

impl SensorSpec {
    /// A sensor without band-limiting or noise.
    pub fn new(name: impl Into<String>, kind: SensorKind) -> Self {
        Self {
            name: name.into(),
            kind,
            band: None,
            filter_order: None,
            noise_rms: 0.0,
        }
    }

    /// Pass band `[low, high]` (Hz; `low = 0` for a low-pass).
    #[must_use]
    pub fn band(mut self, low: f64, high: f64) -> Self {
        self.band = Some([low, high]);
        self
    }

    /// Filter order of each band edge.
    #[must_use]
    pub fn filter_order(mut self, order: usize) -> Self {
        self.filter_order = Some(order);
        self
    }

    /// RMS noise floor (units of the channel).
    #[must_use]
    pub fn noise_rms(mut self, rms: f64) -> Self {
        self.noise_rms = rms;
        self
    }

    /// The signal chain of the sensor's channel (band-limit and noise floor).
    pub fn chain(&self) -> ChainSpec {
        ChainSpec {
            band: self.band,
            filter_order: self.filter_order,
            noise_rms: self.noise_rms,
        }
    }

    /// Check the parameters that do not depend on the structure or the sample rate.
    /// The error ([`StructureError::InvalidSensor`]) names the offending field (`name`,
    /// `direction`, `at`, `band`, `filter_order`, `noise_rms`).
    pub fn validate(&self) -> Result<(), StructureError> {
        let bad = |field: &'static str, message: String| StructureError::InvalidSensor {
            sensor: self.name.clone(),
            field,
            message,
        };
        if !valid_sensor_name(&self.name) {
            return Err(bad(
                "name",
                format!(
                    "`{}` is not a valid sensor name (letters, digits, `_`, `-`, `.`)",
                    self.name
                ),
            ));
        }
        if let Some(d) = self.kind.direction() {
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            if !(n.is_finite() && n > 0.0) {
                return Err(bad(
                    "direction",
                    format!(
                        "({}, {}, {}) is not a non-zero finite vector",
                        d[0], d[1], d[2]
                    ),
                ));
            }
        }
        if let Some(a) = self.kind.at() {
            if !(a.is_finite() && (0.0..=1.0).contains(&a)) {
                return Err(bad("at", format!("{a} is outside [0, 1]")));
            }
        }
        self.chain().validate(&self.name).map_err(|e| match e {
            InstrumentError::InvalidSensor { field, message, .. } => bad(field, message),
            other => bad("name", other.to_string()),
        })
    }
}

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
        spec.validate()?;
        let link = spec.kind.link();
        let node = self.node_by_name(link);
        let member = self.member_by_name(link);
        let cable = self.cable_by_name(link);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn accel(name: &str) -> SensorSpec {
        SensorSpec::new(
            name,
            SensorKind::Accelerometer {
                link: "n".into(),
                at: None,
                direction: [1.0, 0.0, 0.0],
            },
        )
    }

    #[test]
    fn validation_names_the_field() {
        let field = |s: SensorSpec| match s.validate() {
            Err(StructureError::InvalidSensor { field, .. }) => field,
            other => panic!("{other:?}"),
        };
        assert_eq!(field(accel("a b")), "name");
        assert_eq!(field(accel("a").band(10.0, 5.0)), "band");
        assert_eq!(field(accel("a").filter_order(0)), "filter_order");
        assert_eq!(field(accel("a").noise_rms(-1.0)), "noise_rms");
        let mut s = accel("a");
        s.kind = SensorKind::Accelerometer {
            link: "n".into(),
            at: Some(1.5),
            direction: [1.0, 0.0, 0.0],
        };
        assert_eq!(field(s), "at");
        s = accel("a");
        s.kind = SensorKind::Displacement {
            link: "n".into(),
            at: None,
            direction: [0.0; 3],
        };
        assert_eq!(field(s), "direction");
        assert!(matches!(
            accel("a").band(5.0, 8000.0).chain().filter("a", 10_000.0),
            Err(InstrumentError::InvalidSensor { field: "band", .. })
        ));
    }
}
