//! Thermal environments and their TOML files.
//!
//! ```toml
//! title = "MODE convection chamber day"
//! duration = 14400.0            # s
//!
//! [initial]
//! temperature_c = 23.0          # or: steady = true (steady state of the t = 0 environment)
//!
//! [solver]
//! dt = 5.0                      # s, implicit: chosen for accuracy only
//! scheme = "bdf2"               # or "backward_euler"
//!
//! [convection]
//! h = 100.0                     # W/m^2 K
//! air_c = { points = [[0, 23], [3700, -40], [7200, -40], [11250, 23]] }
//!
//! [radiation]
//! sink_c = -273.15              # deep space; or a history (shroud, cold plate)
//! gradient = { axis = [0, 0, 1], top_c = -130.0 }   # optional: sink seen by the top nodes
//!
//! [solar]
//! flux = 1350.0                 # W/m^2
//! direction = [-0.7071, 0.0, 0.7071]   # towards the sun, structure frame
//! sunlit = [[40.0, 1e9]]        # sunlit windows (s); or sunrise = 40.0
//! penumbra = 8.0                # s, linear ramp at each edge
//!
//! [earth]
//! albedo = 0.2
//! ir_flux = 250.0               # W/m^2
//! view_factor = 0.4
//!
//! [[heaters]]
//! target = "group:aluminum"     # or "node:NAME"
//! power_w = { points = [[0, 7.5], [900, 7.5], [900.001, 0]] }
//! ```
//!
//! Histories are a number, a load SPEC string (`"ramp:rate=-0.03,offset=23"`) or
//! `{ points = [[t, v], ...] }`. Temperatures in files are degC; internally kelvin.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;

use super::history::{History, RawHistory};
use super::{ThermalError, CELSIUS_OFFSET};

/// How the temperatures start.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub enum InitialState {
    /// Every node at this temperature (K).
    Uniform(f64),
    /// The steady state of the environment at `t = 0`.
    Steady,
}

/// Convection to a prescribed air history.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Convection {
    /// Film coefficient (W/m^2 K).
    pub h: f64,
    /// Air temperature (degC).
    pub air_c: History,
}

/// Radiation to a sink (deep space, shroud, cold plate).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Radiation {
    /// Sink temperature (degC); `-273.15` for deep space.
    pub sink_c: History,
    /// Optional linear variation of the sink along a unit axis: `sink_c` is the sink seen
    /// by the lowest nodes along the axis, this history (degC) the one seen by the
    /// highest; nodes in between see the linear interpolation (e.g. an LN2 shroud whose
    /// top lags the bottom).
    pub gradient: Option<(Vector3<f64>, History)>,
}

/// Solar flux with sunlit windows.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Solar {
    /// Solar constant (W/m^2).
    pub flux: f64,
    /// Unit vector towards the sun in the structure frame.
    pub direction: Vector3<f64>,
    /// Sunlit windows `[start, end]` (s).
    pub sunlit: Vec<[f64; 2]>,
    /// Duration of the linear ramp at each window edge (s); zero for a step.
    pub penumbra: f64,
}

impl Solar {
    /// Fraction of full sun at time `t` (0 in eclipse, 1 in full sun).
    pub fn fraction(&self, t: f64) -> f64 {
        let p = self.penumbra;
        self.sunlit
            .iter()
            .map(|&[a, b]| {
                if p > 0.0 {
                    ((t - a) / p)
                        .clamp(0.0, 1.0)
                        .min(((b - t) / p).clamp(0.0, 1.0))
                } else if t >= a && t < b {
                    1.0
                } else {
                    0.0
                }
            })
            .fold(0.0, f64::max)
    }

    fn breakpoints(&self) -> Vec<f64> {
        let p = self.penumbra;
        self.sunlit
            .iter()
            .flat_map(|&[a, b]| [a, a + p, b - p, b])
            .collect()
    }
}

/// Albedo and Earth infrared.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct EarthView {
    /// Albedo fraction (applied while sunlit).
    pub albedo: f64,
    /// Earth infrared flux (W/m^2).
    pub ir_flux: f64,
    /// View factor to Earth (-).
    pub view_factor: f64,
}

/// Which nodes a heater (or other per-node term) acts on.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[non_exhaustive]
pub enum Target {
    /// Every node of a group.
    Group(String),
    /// One node by name.
    Node(String),
}

/// A heater: a power history applied to each targeted node.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct HeaterSpec {
    /// Which nodes.
    pub target: Target,
    /// Power per node (W).
    pub power_w: History,
}

/// Integration settings.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SolverSettings {
    /// Largest step (s); steps also stop on every breakpoint of the histories.
    pub dt: f64,
    /// The implicit scheme.
    pub scheme: super::Scheme,
}

impl Default for SolverSettings {
    fn default() -> Self {
        Self {
            dt: 1.0,
            scheme: super::Scheme::Bdf2,
        }
    }
}

/// A thermal environment: every load on the network over time.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Environment {
    /// Where it was read from.
    pub path: Option<PathBuf>,
    /// Title.
    pub title: String,
    /// Duration of the scenario (s).
    pub duration: f64,
    /// Initial temperatures.
    pub initial: InitialState,
    /// Convection, if any.
    pub convection: Option<Convection>,
    /// Radiation, if any.
    pub radiation: Option<Radiation>,
    /// Sun, if any.
    pub solar: Option<Solar>,
    /// Earth albedo and IR, if any.
    pub earth: Option<EarthView>,
    /// Heaters.
    pub heaters: Vec<HeaterSpec>,
    /// Solver settings.
    pub solver: SolverSettings,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEnvironment {
    #[serde(default)]
    title: String,
    duration: f64,
    initial: RawInitial,
    #[serde(default)]
    solver: Option<RawSolver>,
    convection: Option<RawConvection>,
    radiation: Option<RawRadiation>,
    solar: Option<RawSolar>,
    earth: Option<EarthRaw>,
    #[serde(default)]
    heaters: Vec<RawHeater>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInitial {
    temperature_c: Option<f64>,
    #[serde(default)]
    steady: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolver {
    dt: Option<f64>,
    scheme: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConvection {
    h: f64,
    air_c: RawHistory,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRadiation {
    sink_c: RawHistory,
    gradient: Option<RawGradient>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGradient {
    axis: [f64; 3],
    top_c: RawHistory,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSolar {
    flux: f64,
    direction: [f64; 3],
    sunrise: Option<f64>,
    sunlit: Option<Vec<[f64; 2]>>,
    #[serde(default)]
    penumbra: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EarthRaw {
    #[serde(default)]
    albedo: f64,
    #[serde(default)]
    ir_flux: f64,
    view_factor: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeater {
    target: String,
    power_w: RawHistory,
}

/// 1-based line and column (in characters, as editors count them) of byte `offset` in
/// `text`: [`crate::limits::line_col`].
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    crate::limits::line_col(text, offset)
}

/// What an environment's values are checked against, and where its errors are placed.
struct Checker<'t> {
    text: &'t str,
    path: &'t Path,
    /// Where relative table paths start.
    base: &'t Path,
}

impl Checker<'_> {
    fn range(&self, key: &str, value: f64, range: &'static str) -> ThermalError {
        ThermalError::OutOfRange {
            path: Some(self.path.to_path_buf()),
            key: key.to_string(),
            value,
            range,
        }
    }

    /// An error found after parsing, placed at the key (or table) it is about.
    fn at(&self, key: &str, message: String) -> ThermalError {
        let (line, column) = crate::limits::key_position(self.text, key);
        ThermalError::Parse {
            path: self.path.to_path_buf(),
            line,
            column,
            message,
        }
    }

    fn history(&self, key: &str, h: &RawHistory) -> Result<History, ThermalError> {
        h.resolve(self.base)
            .map_err(|message| self.at(key, format!("`{key}`: {message}")))
    }

    fn positive(&self, key: &str, v: f64) -> Result<f64, ThermalError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.range(key, v, "(0, inf)"))
        }
    }

    fn unit(&self, key: &str, v: f64) -> Result<f64, ThermalError> {
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(self.range(key, v, "[0, 1]"))
        }
    }

    fn direction(&self, key: &str, d: [f64; 3]) -> Result<Vector3<f64>, ThermalError> {
        let v = Vector3::from(d);
        if v.iter().all(|x| x.is_finite()) && v.norm() > 0.0 {
            Ok(v.normalize())
        } else {
            Err(self.range(key, v.norm(), "a non-zero finite vector"))
        }
    }

    /// `[solar]`: exactly one of `sunrise` or `sunlit` windows, a penumbra >= 0.
    fn solar(&self, s: RawSolar) -> Result<Solar, ThermalError> {
        let sunlit = match (s.sunrise, s.sunlit) {
            (Some(t), None) => vec![[t, f64::INFINITY]],
            (None, Some(w)) => w,
            _ => {
                return Err(self.at(
                    "solar",
                    "[solar] needs exactly one of `sunrise` or `sunlit`".into(),
                ))
            }
        };
        for (i, w) in sunlit.iter().enumerate() {
            if !(w[1] > w[0]) {
                return Err(self.range(&format!("solar.sunlit[{i}] end"), w[1], "> start"));
            }
        }
        if !(s.penumbra.is_finite() && s.penumbra >= 0.0) {
            return Err(self.range("solar.penumbra", s.penumbra, "[0, inf) s"));
        }
        Ok(Solar {
            flux: self.positive("solar.flux", s.flux)?,
            direction: self.direction("solar.direction", s.direction)?,
            sunlit,
            penumbra: s.penumbra,
        })
    }

    /// `[[heaters]]`: a `group:` or `node:` target and a power history each.
    fn heaters(&self, raw: &[RawHeater]) -> Result<Vec<HeaterSpec>, ThermalError> {
        let mut heaters = Vec::new();
        for (i, h) in raw.iter().enumerate() {
            let target = match h.target.split_once(':') {
                Some(("group", g)) => Target::Group(g.to_string()),
                Some(("node", n)) => Target::Node(n.to_string()),
                _ => {
                    return Err(self.at(
                        &format!("heaters[{i}].target"),
                        format!(
                            "`heaters[{i}].target` = `{}`: expected `group:NAME` or `node:NAME`",
                            h.target
                        ),
                    ))
                }
            };
            heaters.push(HeaterSpec {
                target,
                power_w: self.history(&format!("heaters[{i}].power_w"), &h.power_w)?,
            });
        }
        Ok(heaters)
    }
}

impl Environment {
    /// Read an environment file.
    pub fn from_file(path: &Path) -> Result<Self, ThermalError> {
        use crate::limits::{read_text, TextError, MAX_RUN_FILE_BYTES};
        let text = read_text(path, MAX_RUN_FILE_BYTES).map_err(|e| match e {
            TextError::Utf8 { line, column, .. } => ThermalError::Parse {
                path: path.to_path_buf(),
                line,
                column,
                message: e.to_string(),
            },
            e => ThermalError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            },
        })?;
        Self::from_toml_str(&text, path)
    }

    /// Parse environment TOML; `path` names the file in messages and anchors relative
    /// table paths.
    pub fn from_toml_str(text: &str, path: &Path) -> Result<Self, ThermalError> {
        let raw: RawEnvironment = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map_or((0, 0), |s| line_col(text, s.start));
            ThermalError::Parse {
                path: path.to_path_buf(),
                line,
                column,
                message: e.message().trim().to_string(),
            }
        })?;
        let c = Checker {
            text,
            path,
            base: path.parent().unwrap_or(Path::new(".")),
        };
        let duration = c.positive("duration", raw.duration)?;
        let initial = match (raw.initial.temperature_c, raw.initial.steady) {
            (Some(t), false) if t.is_finite() && t > -CELSIUS_OFFSET => {
                InitialState::Uniform(t + CELSIUS_OFFSET)
            }
            (Some(t), false) => {
                return Err(c.range("initial.temperature_c", t, "(-273.15, inf) degC"))
            }
            (None, true) => InitialState::Steady,
            _ => {
                return Err(c.at(
                    "initial",
                    "[initial] needs exactly one of `temperature_c` or `steady = true`".into(),
                ))
            }
        };
        let mut solver = SolverSettings::default();
        if let Some(s) = raw.solver {
            if let Some(dt) = s.dt {
                solver.dt = c.positive("solver.dt", dt)?;
            }
            if let Some(name) = s.scheme {
                solver.scheme = name.parse().map_err(|message: String| {
                    c.at("solver.scheme", format!("`solver.scheme`: {message}"))
                })?;
            }
        }
        let convection = match raw.convection {
            Some(cv) => Some(Convection {
                h: c.positive("convection.h", cv.h)?,
                air_c: c.history("convection.air_c", &cv.air_c)?,
            }),
            None => None,
        };
        let radiation = match raw.radiation {
            Some(r) => Some(Radiation {
                sink_c: c.history("radiation.sink_c", &r.sink_c)?,
                gradient: match r.gradient {
                    Some(g) => Some((
                        c.direction("radiation.gradient.axis", g.axis)?,
                        c.history("radiation.gradient.top_c", &g.top_c)?,
                    )),
                    None => None,
                },
            }),
            None => None,
        };
        let solar = raw.solar.map(|s| c.solar(s)).transpose()?;
        let earth = match raw.earth {
            Some(e) => {
                if !(e.ir_flux.is_finite() && e.ir_flux >= 0.0) {
                    return Err(c.range("earth.ir_flux", e.ir_flux, "[0, inf) W/m^2"));
                }
                Some(EarthView {
                    albedo: c.unit("earth.albedo", e.albedo)?,
                    ir_flux: e.ir_flux,
                    view_factor: c.unit("earth.view_factor", e.view_factor)?,
                })
            }
            None => None,
        };
        let heaters = c.heaters(&raw.heaters)?;
        Ok(Environment {
            path: Some(path.to_path_buf()),
            title: raw.title,
            duration,
            initial,
            convection,
            radiation,
            solar,
            earth,
            heaters,
            solver,
        })
    }

    /// Every time in `(0, duration)` where a history has a kink or a jump, sorted.
    pub fn breakpoints(&self) -> Vec<f64> {
        let end = self.duration;
        let mut out: Vec<f64> = Vec::new();
        if let Some(c) = &self.convection {
            out.extend(c.air_c.breakpoints(end));
        }
        if let Some(r) = &self.radiation {
            out.extend(r.sink_c.breakpoints(end));
            if let Some((_, top)) = &r.gradient {
                out.extend(top.breakpoints(end));
            }
        }
        if let Some(s) = &self.solar {
            out.extend(s.breakpoints());
        }
        for h in &self.heaters {
            out.extend(h.power_w.breakpoints(end));
        }
        out.retain(|t| t.is_finite() && *t > 0.0 && *t < end);
        out.sort_by(f64::total_cmp);
        out.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * end.max(1.0));
        out
    }
}
