//! The command-line load grammar: `ramp:rate=1e-3[,offset=0]`,
//! `exp:amp=2,offset=1.78,tau0=100`, `cycle:amp=..,t_on=..,tc=..[,t_off=..,amp_cool=..,cycles=N,offset=..]`,
//! `table:PATH`.

use std::collections::BTreeMap;
use std::path::Path;

use super::profile::{CycleProfile, LoadProfile};
use super::table::Table;
use super::LoadError;

impl std::str::FromStr for LoadProfile {
    type Err = LoadError;

    fn from_str(spec: &str) -> Result<Self, Self::Err> {
        parse_spec(spec)
    }
}

fn bad(spec: &str, message: impl Into<String>) -> LoadError {
    LoadError::Spec {
        spec: crate::limits::echo(spec, 200),
        message: crate::limits::echo(&message.into(), 400),
    }
}

/// Parse a load SPEC (see the module documentation).
pub fn parse_spec(spec: &str) -> Result<LoadProfile, LoadError> {
    let (kind, rest) = spec.split_once(':').ok_or_else(|| {
        bad(
            spec,
            "expected KIND:ARGS with KIND one of ramp, exp, cycle, table",
        )
    })?;
    let kind = kind.trim();
    if kind == "table" {
        let path = rest.trim();
        if path.is_empty() {
            return Err(bad(spec, "table:PATH needs a file path"));
        }
        return Ok(LoadProfile::Table(Table::from_csv(Path::new(path))?));
    }
    let mut args = BTreeMap::new();
    for part in rest.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (k, v) = part
            .split_once('=')
            .ok_or_else(|| bad(spec, format!("`{part}` is not KEY=VALUE")))?;
        let value: f64 = v.trim().parse().map_err(|_| {
            bad(
                spec,
                format!("`{}` is not a number for `{}`", v.trim(), k.trim()),
            )
        })?;
        if !value.is_finite() {
            return Err(bad(spec, format!("`{}` must be finite", k.trim())));
        }
        if args.insert(k.trim().to_string(), value).is_some() {
            return Err(bad(spec, format!("`{}` given twice", k.trim())));
        }
    }
    let allowed: &[&str] = match kind {
        "ramp" => &["rate", "offset"],
        "exp" => &["amp", "offset", "tau0"],
        "cycle" => &["amp", "amp_cool", "t_on", "t_off", "tc", "cycles", "offset"],
        other => {
            return Err(bad(
                spec,
                format!("unknown load kind `{other}` (expected ramp, exp, cycle or table)"),
            ))
        }
    };
    if let Some(unknown) = args.keys().find(|k| !allowed.contains(&k.as_str())) {
        return Err(bad(
            spec,
            format!(
                "unknown key `{unknown}` for `{kind}` (allowed: {})",
                allowed.join(", ")
            ),
        ));
    }
    // Magnitudes that keep every value finite over any run (a ramp of 1e6 per second
    // reaches 1e15 after 1e9 s): amplitudes, offsets and rates within 1e6, times within
    // 1e12 s.
    for (key, &value) in &args {
        let (ok, range) = match key.as_str() {
            "tau0" | "t_on" | "t_off" | "tc" => (value <= 1e12, "(0, 1e12]"),
            "cycles" => (true, ""),
            _ => (value.abs() <= 1e6, "[-1e6, 1e6]"),
        };
        if !ok {
            return Err(LoadError::OutOfRange {
                parameter: format!("{kind}.{key}"),
                value,
                range,
            });
        }
    }
    let required = |key: &str| {
        args.get(key)
            .copied()
            .ok_or_else(|| bad(spec, format!("`{kind}` needs `{key}`")))
    };
    let positive = |key: &str, value: f64| {
        if value > 0.0 {
            Ok(value)
        } else {
            Err(LoadError::OutOfRange {
                parameter: format!("{kind}.{key}"),
                value,
                range: "(0, inf)",
            })
        }
    };
    let optional = |key: &str, default: f64| args.get(key).copied().unwrap_or(default);
    Ok(match kind {
        "ramp" => LoadProfile::ramp(required("rate")?, optional("offset", 0.0)),
        "exp" => LoadProfile::exp(
            required("amp")?,
            optional("offset", 0.0),
            positive("tau0", required("tau0")?)?,
        ),
        _ => {
            let t_on = positive("t_on", required("t_on")?)?;
            let cycles = optional("cycles", 1.0);
            if cycles < 1.0 || cycles.fract() != 0.0 || cycles > 1e6 {
                return Err(LoadError::OutOfRange {
                    parameter: "cycle.cycles".into(),
                    value: cycles,
                    range: "whole number in [1, 1e6]",
                });
            }
            LoadProfile::Cycle(CycleProfile {
                amp: required("amp")?,
                amp_cool: args.get("amp_cool").copied(),
                t_on,
                t_off: positive("t_off", optional("t_off", t_on))?,
                tc: positive("tc", required("tc")?)?,
                cycles: cycles as u32,
                offset: optional("offset", 0.0),
            })
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_kind() {
        assert_eq!(
            parse_spec("ramp:rate=1e-3").unwrap(),
            LoadProfile::ramp(1e-3, 0.0)
        );
        assert_eq!(
            parse_spec("exp:amp=2,offset=1.78,tau0=100").unwrap(),
            LoadProfile::exp(2.0, 1.78, 100.0)
        );
        match parse_spec("cycle:amp=3,t_on=900,tc=350,cycles=4").unwrap() {
            LoadProfile::Cycle(c) => {
                assert_eq!(
                    (c.amp, c.t_on, c.t_off, c.tc, c.cycles),
                    (3.0, 900.0, 900.0, 350.0, 4)
                )
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn rejects_malformed_specs_with_a_reason() {
        for (spec, needle) in [
            ("ramp", "KIND:ARGS"),
            ("ramp:speed=1", "unknown key `speed`"),
            ("ramp:offset=1", "needs `rate`"),
            ("exp:amp=1,tau0=-1", "exp.tau0"),
            ("exp:amp=x,tau0=1", "not a number"),
            ("cycle:amp=1,t_on=1,tc=1,cycles=1.5", "cycle.cycles"),
            ("sine:amp=1", "unknown load kind"),
            ("table:", "needs a file path"),
            ("table:/nonexistent/file.csv", "/nonexistent/file.csv"),
        ] {
            let e = parse_spec(spec).unwrap_err().to_string();
            assert!(e.contains(needle), "{spec}: {e}");
        }
    }
}
