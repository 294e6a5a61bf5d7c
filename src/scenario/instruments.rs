//! `[[sensors]]` and `[analyser]` of a load file.
//!
//! ```toml
//! [[sensors]]
//! name = "a_tip"                 # channel name (letters, digits, _ - .)
//! kind = "accelerometer"         # accelerometer | strain_gauge | thermocouple | displacement_gauge
//! link = "tip"                   # a node, member or cable link of the structure
//! direction = [1.0, 0.0, 0.0]    # accelerometer, displacement_gauge (structure frame)
//! at = 0.5                       # on a member or cable: fraction from its first end
//! band = [5.0, 8000.0]           # Hz; [0, f] is a low-pass; absent: ideal
//! filter_order = 2               # per band edge (Butterworth)
//! noise_rms = 0.01               # white noise floor per recorded sample (channel units)
//!
//! [analyser]
//! sample_rate = 51200.0          # Hz
//! record_points = 4096
//! pre_trigger = 0.1              # fraction of a record before the trigger
//! threshold = 0.0980665          # |value| that triggers (m/s² for accelerometers)
//! source = "any"                 # any accelerometer, or a sensor name
//! max_records = 1000
//! ```
//!
//! An entry whose `name` is a sensor of the structure file replaces that sensor; other
//! entries add sensors. Every error names the file, line, column and key.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;
use toml::Spanned;

use crate::instruments::{AnalyserConfig, TriggerSource};
use crate::structure::{SensorKind, SensorSpec, Structure, StructureError, SENSOR_KINDS};

use super::{Instrumentation, ScenarioError};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawSensor {
    name: Spanned<String>,
    kind: Spanned<String>,
    link: Spanned<String>,
    at: Option<Spanned<f64>>,
    direction: Option<Spanned<[f64; 3]>>,
    band: Option<Spanned<[f64; 2]>>,
    filter_order: Option<Spanned<i64>>,
    noise_rms: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawAnalyser {
    sample_rate: Option<Spanned<f64>>,
    record_points: Option<Spanned<i64>>,
    pre_trigger: Option<Spanned<f64>>,
    threshold: Option<Spanned<f64>>,
    source: Option<Spanned<String>>,
    max_records: Option<Spanned<i64>>,
}

/// Where things are in the file: 1-based line and column.
type Pos = (usize, usize);

/// One `[[sensors]]` entry of a load file.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorEntry {
    /// The declaration (its link not yet checked against a structure).
    pub spec: SensorSpec,
    /// Position of each key given, by key name (`name`, `link`, `band`, ...).
    pub positions: BTreeMap<&'static str, (usize, usize)>,
}

/// The `[analyser]` table of a load file.
#[derive(Clone, Debug, PartialEq)]
pub struct AnalyserEntry {
    /// The settings (defaults for keys not given); `source` is [`TriggerSource::Any`]
    /// until resolved against the sensors.
    pub config: AnalyserConfig,
    /// The `source` sensor name (`None`: any accelerometer).
    pub source: Option<String>,
    /// Position of each key given.
    pub positions: BTreeMap<&'static str, (usize, usize)>,
}

struct Cx<'a> {
    text: &'a str,
    path: &'a Path,
}

impl Cx<'_> {
    fn pos<T>(&self, s: &Spanned<T>) -> Pos {
        crate::thermal::line_col(self.text, s.span().start)
    }
    fn err(&self, pos: Pos, key: &str, message: impl std::fmt::Display) -> ScenarioError {
        ScenarioError::Parse {
            path: self.path.to_path_buf(),
            line: pos.0,
            column: pos.1,
            message: format!("`{key}`: {message}"),
        }
    }
}

pub(super) fn parse_sensors(
    raw: Vec<Spanned<RawSensor>>,
    text: &str,
    path: &Path,
) -> Result<Vec<SensorEntry>, ScenarioError> {
    let cx = Cx { text, path };
    let mut out: Vec<SensorEntry> = Vec::with_capacity(raw.len());
    for (i, entry) in raw.into_iter().enumerate() {
        let key = |k: &str| format!("sensors[{i}].{k}");
        let r = entry.into_inner();
        let mut positions = BTreeMap::new();
        positions.insert("name", cx.pos(&r.name));
        positions.insert("kind", cx.pos(&r.kind));
        positions.insert("link", cx.pos(&r.link));
        let kind_word = r.kind.get_ref().as_str();
        if !SENSOR_KINDS.contains(&kind_word) {
            return Err(cx.err(
                cx.pos(&r.kind),
                &key("kind"),
                format!(
                    "`{kind_word}` is not a sensor kind (one of {})",
                    SENSOR_KINDS.join(", ")
                ),
            ));
        }
        let point = matches!(kind_word, "accelerometer" | "displacement_gauge");
        if !point {
            for (k, given) in [
                ("direction", r.direction.as_ref().map(|d| cx.pos(d))),
                ("at", r.at.as_ref().map(|d| cx.pos(d))),
            ] {
                if let Some(p) = given {
                    return Err(cx.err(
                        p,
                        &key(k),
                        format!("a {kind_word} has no `{k}` (accelerometers and displacement gauges do)"),
                    ));
                }
            }
        }
        let link = r.link.get_ref().clone();
        let (at, direction) = if point {
            let Some(d) = &r.direction else {
                return Err(cx.err(
                    cx.pos(&r.kind),
                    &key("direction"),
                    format!("a {kind_word} needs `direction = [x, y, z]`"),
                ));
            };
            positions.insert("direction", cx.pos(d));
            let at = r.at.as_ref().map(|a| {
                positions.insert("at", cx.pos(a));
                *a.get_ref()
            });
            (at, Some(*d.get_ref()))
        } else {
            (None, None)
        };
        let kind = SensorKind::from_keyword(kind_word, link, at, direction).ok_or_else(|| {
            cx.err(
                cx.pos(&r.kind),
                &key("kind"),
                format!("unknown sensor kind `{kind_word}`"),
            )
        })?;
        let filter_order = match &r.filter_order {
            None => None,
            Some(o) => {
                positions.insert("filter_order", cx.pos(o));
                let v = *o.get_ref();
                if !(1..=20).contains(&v) {
                    return Err(cx.err(
                        cx.pos(o),
                        &key("filter_order"),
                        format!("{v} is outside 1 to 20"),
                    ));
                }
                Some(v as usize)
            }
        };
        if let Some(b) = &r.band {
            positions.insert("band", cx.pos(b));
        }
        if let Some(n) = &r.noise_rms {
            positions.insert("noise_rms", cx.pos(n));
        }
        let spec = SensorSpec {
            name: r.name.get_ref().clone(),
            kind,
            band: r.band.as_ref().map(|b| *b.get_ref()),
            filter_order,
            noise_rms: r.noise_rms.as_ref().map_or(0.0, |n| *n.get_ref()),
        };
        if let Err(StructureError::InvalidSensor { field, message, .. }) = spec.validate() {
            let p = positions.get(field).copied().unwrap_or(positions["name"]);
            return Err(cx.err(p, &key(field), message));
        }
        if let Some(first) = out.iter().find(|e| e.spec.name == spec.name) {
            return Err(cx.err(
                positions["name"],
                &key("name"),
                format!(
                    "sensor `{}` is declared twice (first at line {})",
                    spec.name, first.positions["name"].0
                ),
            ));
        }
        out.push(SensorEntry { spec, positions });
    }
    Ok(out)
}

pub(super) fn parse_analyser(
    raw: Spanned<RawAnalyser>,
    text: &str,
    path: &Path,
) -> Result<AnalyserEntry, ScenarioError> {
    let cx = Cx { text, path };
    let table_pos = cx.pos(&raw);
    let r = raw.into_inner();
    let mut config = AnalyserConfig::default();
    let mut positions = BTreeMap::new();
    positions.insert("analyser", table_pos);
    if let Some(v) = &r.sample_rate {
        positions.insert("sample_rate", cx.pos(v));
        let x = *v.get_ref();
        if !(x.is_finite() && x > 0.0) {
            return Err(cx.err(
                cx.pos(v),
                "analyser.sample_rate",
                format!("{x} is outside (0, inf) Hz"),
            ));
        }
        config.sample_rate = x;
    }
    if let Some(v) = &r.record_points {
        positions.insert("record_points", cx.pos(v));
        let x = *v.get_ref();
        if !(2..=(1 << 24)).contains(&x) {
            return Err(cx.err(
                cx.pos(v),
                "analyser.record_points",
                format!("{x} is outside 2 to 16777216"),
            ));
        }
        config.record_points = x as usize;
    }
    if let Some(v) = &r.pre_trigger {
        positions.insert("pre_trigger", cx.pos(v));
        let x = *v.get_ref();
        if !(0.0..1.0).contains(&x) {
            return Err(cx.err(
                cx.pos(v),
                "analyser.pre_trigger",
                format!("{x} is outside [0, 1)"),
            ));
        }
        config.pre_trigger = x;
    }
    if let Some(v) = &r.threshold {
        positions.insert("threshold", cx.pos(v));
        let x = *v.get_ref();
        if !(x.is_finite() && x > 0.0) {
            return Err(cx.err(
                cx.pos(v),
                "analyser.threshold",
                format!("{x} is outside (0, inf)"),
            ));
        }
        config.threshold = x;
    }
    if let Some(v) = &r.max_records {
        positions.insert("max_records", cx.pos(v));
        let x = *v.get_ref();
        if !(0..=1_000_000).contains(&x) {
            return Err(cx.err(
                cx.pos(v),
                "analyser.max_records",
                format!("{x} is outside 0 to 1000000"),
            ));
        }
        config.max_records = x as usize;
    }
    let source = match &r.source {
        None => None,
        Some(s) => {
            positions.insert("source", cx.pos(s));
            let v = s.get_ref();
            (v != "any").then(|| v.clone())
        }
    };
    Ok(AnalyserEntry {
        config,
        source,
        positions,
    })
}

/// Merge the structure's sensors with the load file's, resolve links and the trigger
/// source; `path` names the load file in errors (placed by the entries' positions).
pub(super) fn instrumentation(
    path: &Path,
    structure: &Structure,
    sensors: &[SensorEntry],
    analyser: Option<&AnalyserEntry>,
) -> Result<Instrumentation, ScenarioError> {
    let err = |pos: (usize, usize), key: String, message: String| ScenarioError::Parse {
        path: path.to_path_buf(),
        line: pos.0,
        column: pos.1,
        message: format!("`{key}`: {message}"),
    };
    let mut all = structure.sensors().to_vec();
    for (i, e) in sensors.iter().enumerate() {
        let resolved = structure.resolve_sensor(&e.spec).map_err(|se| {
            let field = match &se {
                StructureError::UnknownSensorLink { .. }
                | StructureError::SensorPlacement { .. } => "link",
                StructureError::InvalidSensor { field, .. } => field,
                _ => "name",
            };
            let pos = e
                .positions
                .get(field)
                .copied()
                .unwrap_or(e.positions["name"]);
            let message = match &se {
                StructureError::UnknownSensorLink { link, .. } => format!(
                    "`{link}` is not a link (node, member or cable) of structure `{}`",
                    structure.name()
                ),
                other => other.to_string(),
            };
            err(pos, format!("sensors[{i}].{field}"), message)
        })?;
        match all.iter_mut().find(|s| s.spec.name == e.spec.name) {
            Some(s) => *s = resolved,
            None => all.push(resolved),
        }
    }
    let mut config = analyser.map_or_else(AnalyserConfig::default, |a| a.config.clone());
    if let Some(a) = analyser {
        if let Some(name) = &a.source {
            let idx = all
                .iter()
                .position(|s| &s.spec.name == name)
                .ok_or_else(|| {
                    err(
                        a.positions["source"],
                        "analyser.source".into(),
                        format!(
                            "`{name}` is neither `any` nor a sensor (sensors: {})",
                            if all.is_empty() {
                                "none".to_string()
                            } else {
                                all.iter()
                                    .map(|s| s.spec.name.as_str())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            }
                        ),
                    )
                })?;
            config.source = TriggerSource::Channel(idx);
        }
    }
    Ok(Instrumentation {
        sensors: all,
        analyser: config,
        noise_seed: 0,
    })
}
