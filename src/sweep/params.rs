//! Parameter paths: from a pattern (`joints.*.static_force`) to the concrete parameters
//! it names (`joints.element.static_force`) and where each one is in the input files.

use std::ops::Range;

use super::inputs::BaseInputs;
use super::toml_sites::TomlDoc;
use super::urdf_sites::{UrdfItem, UrdfKind};

/// Which TOML file a value is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TomlFile {
    /// The load file.
    Load,
    /// The environment: the load file itself when it is one, else the file it names.
    Environment,
}

/// Where a parameter's value is written.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Site {
    /// An attribute of a `creak:` element (absent: inserted).
    Xml { item: usize, attribute: String },
    /// A number in a TOML file.
    Number { file: TomlFile, range: Range<usize> },
    /// A key of a load SPEC string (`ramp:rate=10`) in a TOML file.
    SpecKey {
        file: TomlFile,
        range: Range<usize>,
        spec: String,
        key: String,
    },
    /// The sun's elevation: the `solar.direction` array, azimuth kept.
    SunAngle {
        file: TomlFile,
        range: Range<usize>,
        azimuth: f64,
    },
}

/// One concrete parameter of a sweep: one value in one input file.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Its path (`joints.element.static_force`): the plan's key and the Parquet column.
    pub name: String,
    /// Its unit (`1` for dimensionless, empty if unknown).
    pub unit: &'static str,
    /// The value the base files state (none for an attribute they omit).
    pub base: Option<f64>,
    /// The `--vary` spec that draws it.
    pub spec: String,
    pub(crate) site: Site,
}

/// The path prefixes, for messages.
pub(crate) const PREFIXES: &str =
    "joints, members, fittings, thermal, structure, temperature, run, environment";

/// The parameters `pattern` names. With `relative` (the distribution scales the file's
/// value) a wildcard or group selector keeps only the elements that state the attribute,
/// and an explicit name that does not state it is an error. `Err` is the message.
pub(crate) fn expand(
    base: &BaseInputs,
    pattern: &str,
    spec: &str,
    relative: bool,
) -> Result<Vec<Parameter>, String> {
    let (prefix, rest) = pattern
        .split_once('.')
        .ok_or_else(|| format!("`{pattern}`: expected PREFIX.… with PREFIX one of {PREFIXES}"))?;
    let p = |kinds: &[UrdfKind]| urdf_params(base, prefix, kinds, rest, spec, relative);
    match prefix {
        "joints" => p(&[UrdfKind::Friction]),
        "members" => p(&[UrdfKind::Member, UrdfKind::Cable]),
        "fittings" => p(&[UrdfKind::Fitting]),
        "thermal" => p(&[UrdfKind::Thermal]),
        "structure" if rest == "t_ref" => urdf_params(
            base,
            prefix,
            &[UrdfKind::Structure],
            "structure.t_ref",
            spec,
            relative,
        ),
        "structure" => Err(format!(
            "`{pattern}`: the only structure parameter is structure.t_ref"
        )),
        "temperature" => temperature_params(base, rest, spec),
        "run" => run_params(base, rest, spec),
        "environment" => environment_params(base, rest, spec),
        other => Err(format!(
            "unknown parameter prefix `{other}` (expected one of {PREFIXES})"
        )),
    }
}

/// The single parameter `name` (a plan's key), drawn by `spec`.
pub(crate) fn resolve(base: &BaseInputs, name: &str, spec: &str) -> Result<Parameter, String> {
    let mut found = expand(base, name, spec, false)?;
    match found.len() {
        1 if found[0].name == name => Ok(found.remove(0)),
        _ => Err(format!("`{name}` is not a single parameter")),
    }
}

fn what(prefix: &str) -> &'static str {
    match prefix {
        "joints" => "friction joint",
        "members" => "member or cable",
        "fittings" => "fitting",
        "thermal" => "thermal slot",
        _ => "element",
    }
}

fn list(names: impl Iterator<Item = String>) -> String {
    let mut v: Vec<String> = names.collect();
    v.dedup();
    let more = v.len().saturating_sub(12);
    v.truncate(12);
    let mut s = v.join(", ");
    if more > 0 {
        s.push_str(&format!(", … ({more} more)"));
    }
    s
}

fn urdf_params(
    base: &BaseInputs,
    prefix: &str,
    kinds: &[UrdfKind],
    rest: &str,
    spec: &str,
    relative: bool,
) -> Result<Vec<Parameter>, String> {
    let file = base.structure_path.display();
    let (sel, attr) = rest.rsplit_once('.').ok_or_else(|| {
        format!("expected {prefix}.SELECTOR.ATTRIBUTE (SELECTOR: a name, `*` or `group:NAME`)")
    })?;
    let candidates: Vec<(usize, &UrdfItem)> = base
        .items
        .iter()
        .enumerate()
        .filter(|(_, it)| kinds.contains(&it.kind))
        .collect();
    let group = sel.strip_prefix("group:");
    let selected: Vec<(usize, &UrdfItem)> = candidates
        .iter()
        .copied()
        .filter(|(_, it)| match (sel, group) {
            ("*", _) => true,
            (_, Some(g)) => it.group.as_deref() == Some(g),
            _ => it.name == sel,
        })
        .collect();
    let w = what(prefix);
    if selected.is_empty() {
        let names = list(candidates.iter().map(|(_, it)| it.name.clone()));
        return Err(match (sel, group) {
            ("*", _) => format!("{file} has no {w}"),
            (_, Some(g)) => format!(
                "no {w} in group `{g}` in {file} (groups: {})",
                list(candidates.iter().filter_map(|(_, it)| it.group.clone()))
            ),
            _ => format!("no {w} `{sel}` in {file} ({w}s: {names})"),
        });
    }
    if kinds.iter().all(|k| k.unit(attr).is_none()) {
        let allowed: Vec<&str> = kinds
            .iter()
            .flat_map(|k| k.attributes().iter().map(|(a, _)| *a))
            .collect();
        return Err(format!(
            "`{attr}` is not a variable attribute of a {w} (expected one of {})",
            list(allowed.iter().map(|s| s.to_string()))
        ));
    }
    let explicit = sel != "*" && group.is_none();
    let mut out = Vec::new();
    for (i, it) in selected {
        let Some(unit) = it.kind.unit(attr) else {
            if explicit {
                return Err(format!("`{attr}` is not an attribute of `{}`", it.name));
            }
            continue;
        };
        let value = match it.attribute(attr) {
            Some(a) => Some(a.text.trim().parse::<f64>().map_err(|_| {
                format!("`{attr}` = \"{}\" of `{}` is not a number", a.text, it.name)
            })?),
            None => None,
        };
        if relative && value.is_none() {
            if explicit {
                return Err(format!(
                    "{w} `{}` does not state `{attr}` in {file}: a relative distribution needs the file's value (give an absolute one, e.g. uniform(lo, hi))",
                    it.name
                ));
            }
            continue;
        }
        let name = if it.kind == UrdfKind::Structure {
            "structure.t_ref".to_string()
        } else {
            format!("{prefix}.{}.{attr}", it.name)
        };
        out.push(Parameter {
            name,
            unit,
            base: value,
            spec: spec.to_string(),
            site: Site::Xml {
                item: i,
                attribute: attr.to_string(),
            },
        });
    }
    if out.is_empty() {
        return Err(format!(
            "no selected {w} states `{attr}` in {file} (a relative distribution needs the file's value)"
        ));
    }
    Ok(out)
}

fn spec_key_unit(key: &str) -> &'static str {
    match key {
        "rate" => "K/s",
        "offset" | "amp" | "amp_cool" => "K",
        "tau0" | "t_on" | "t_off" | "tc" => "s",
        "cycles" => "1",
        _ => "",
    }
}

fn temperature_params(base: &BaseInputs, rest: &str, spec: &str) -> Result<Vec<Parameter>, String> {
    let file = base.load_path.display();
    if base.load_is_environment || base.environment.is_some() {
        return Err(format!(
            "the temperatures of {file} come from an environment: vary `environment.…` instead"
        ));
    }
    let doc = TomlDoc::parse(&base.load_text)?;
    let (target, key) = rest.rsplit_once('.').ok_or_else(|| {
        "expected temperature.uniform.KEY or temperature.groups.GROUP.KEY".to_string()
    })?;
    let groups: Vec<String> = match target {
        "uniform" => vec![String::new()],
        "groups.*" => doc.keys(&["temperature", "groups"]),
        t => match t.strip_prefix("groups.") {
            Some(g) => vec![g.to_string()],
            None => {
                return Err(format!(
                    "expected temperature.uniform.{key} or temperature.groups.GROUP.{key}"
                ))
            }
        },
    };
    let wildcard = target == "groups.*";
    let mut out = Vec::new();
    for g in &groups {
        let path: Vec<&str> = if g.is_empty() {
            vec!["temperature", "uniform"]
        } else {
            vec!["temperature", "groups", g]
        };
        let (range, text) = doc.string(&path).map_err(|m| format!("{m} in {file}"))?;
        let (kind, args) = text.split_once(':').unwrap_or((&text, ""));
        let value = args
            .split(',')
            .filter_map(|p| p.split_once('='))
            .find(|(k, _)| k.trim() == key)
            .map(|(_, v)| v.trim().parse::<f64>());
        let Some(Ok(value)) = value else {
            if wildcard {
                continue;
            }
            return Err(format!(
                "`{}` = \"{text}\" in {file} has no number `{key}` (a {} load; give the key explicitly to vary it)",
                path.join("."),
                kind.trim()
            ));
        };
        out.push(Parameter {
            name: format!("{}.{key}", path.join(".")),
            unit: spec_key_unit(key),
            base: Some(value),
            spec: spec.to_string(),
            site: Site::SpecKey {
                file: TomlFile::Load,
                range,
                spec: text.clone(),
                key: key.to_string(),
            },
        });
    }
    if out.is_empty() {
        return Err(format!("no group load in {file} has a key `{key}`"));
    }
    Ok(out)
}

fn run_params(base: &BaseInputs, rest: &str, spec: &str) -> Result<Vec<Parameter>, String> {
    let file = base.load_path.display();
    if base.load_is_environment {
        return Err(format!(
            "{file} is an environment file: it has no [run] table"
        ));
    }
    let doc = TomlDoc::parse(&base.load_text)?;
    let (range, value) = doc
        .number(&["run", rest])
        .map_err(|m| format!("{m} in {file} (write it there to vary it)"))?;
    Ok(vec![Parameter {
        name: format!("run.{rest}"),
        unit: match rest {
            "dt" => "s",
            "damping_ratio" => "1",
            "damping_frequency_hz" => "Hz",
            _ => "",
        },
        base: Some(value),
        spec: spec.to_string(),
        site: Site::Number {
            file: TomlFile::Load,
            range,
        },
    }])
}

fn environment_unit(key: &str) -> &'static str {
    match key {
        "h" => "W/(m^2 K)",
        "flux" | "ir_flux" => "W/m^2",
        "albedo" | "view_factor" => "1",
        "duration" | "sunrise" | "penumbra" | "dt" => "s",
        k if k.ends_with("_c") => "degC",
        k if k.ends_with("_w") => "W",
        _ => "",
    }
}

fn environment_params(base: &BaseInputs, rest: &str, spec: &str) -> Result<Vec<Parameter>, String> {
    let file = if base.load_is_environment {
        TomlFile::Load
    } else if base.environment.is_some() {
        TomlFile::Environment
    } else {
        return Err(format!(
            "{} prescribes temperatures: it has no environment (vary `temperature.…`)",
            base.load_path.display()
        ));
    };
    let shown = base
        .environment_path()
        .unwrap_or(&base.load_path)
        .display()
        .to_string();
    let doc = TomlDoc::parse(base.toml_text(file))?;
    let (unit, value, site) = if rest == "sun_angle" {
        let (range, d) = doc.vector3(&["solar", "direction"]).map_err(|m| {
            format!("{m} in {shown}: environment.sun_angle turns [solar] direction")
        })?;
        let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let elevation = (d[2] / n).clamp(-1.0, 1.0).asin().to_degrees();
        let azimuth = d[1].atan2(d[0]);
        (
            "deg",
            elevation,
            Site::SunAngle {
                file,
                range,
                azimuth,
            },
        )
    } else {
        let segs: Vec<&str> = rest.split('.').collect();
        let (range, value) = doc
            .number(&segs)
            .map_err(|m| format!("{m} in {shown} (write it there to vary it)"))?;
        let last = segs.last().copied().unwrap_or_default();
        (environment_unit(last), value, Site::Number { file, range })
    };
    Ok(vec![Parameter {
        name: format!("environment.{rest}"),
        unit,
        base: Some(value),
        spec: spec.to_string(),
        site,
    }])
}
