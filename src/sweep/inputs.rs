//! The base inputs of a sweep and a case's inputs: the base files' text with the case's
//! values written into it.
//!
//! A case's inputs are plain files, the base structure and load (and environment) files
//! with the drawn values spliced into their attribute and key values (the shortest
//! decimal text that reads back to the same `f64`), every other byte unchanged: so
//! `creak run inputs/structure.urdf --load inputs/load.toml` reruns a case by hand, and
//! the loaders' own checks (Fk > Fs, a negative area, an out-of-range absorptivity) apply
//! to every case with the line numbers of the base files.

use std::ops::Range;
use std::path::{Path, PathBuf};

use crate::scenario::LoadFile;
use crate::structure::Structure;
use crate::thermal::Environment;

use super::params::{Parameter, Site, TomlFile};
use super::toml_sites::{float_text, string_text, Found, TomlDoc};
use super::urdf_sites::{self, UrdfItem};
use super::SweepError;

/// The environment file a load file names (`temperature.environment`).
#[derive(Clone, Debug)]
pub(crate) struct EnvironmentFile {
    pub path: PathBuf,
    pub text: String,
    /// The range of the `environment = "..."` string token in the load file.
    pub reference: Range<usize>,
}

/// The base structure and load files of a sweep, read and checked once.
#[derive(Debug)]
pub struct BaseInputs {
    pub(crate) structure_path: PathBuf,
    pub(crate) structure_text: String,
    pub(crate) load_path: PathBuf,
    pub(crate) load_text: String,
    /// The separate environment file, when the load names one.
    pub(crate) environment: Option<EnvironmentFile>,
    /// `true` when the load file is itself an environment file.
    pub(crate) load_is_environment: bool,
    pub(crate) items: Vec<UrdfItem>,
    structure: Structure,
    load: LoadFile,
}

/// A case's input texts.
#[derive(Clone, Debug, PartialEq)]
pub struct CaseTexts {
    /// The structure file.
    pub structure: String,
    /// The load file.
    pub load: String,
    /// The environment file, when the base load names a separate one.
    pub environment: Option<String>,
}

/// The keys of one load SPEC string that a case changes.
struct SpecEdit {
    file: TomlFile,
    range: Range<usize>,
    spec: String,
    keys: Vec<(String, f64)>,
}

/// One text replacement: `range` of the base text becomes `text`.
struct Edit {
    range: Range<usize>,
    text: String,
    owner: String,
}

fn read(path: &Path) -> Result<String, SweepError> {
    std::fs::read_to_string(path).map_err(|e| SweepError::input(path, e))
}

impl BaseInputs {
    /// Read and check the structure and load files (the loaders' errors, with file, line
    /// and column, are bad input).
    pub fn read(structure: &Path, load: &Path) -> Result<Self, SweepError> {
        let structure_text = read(structure)?;
        let load_text = read(load)?;
        let parsed = crate::urdf::load_str(&structure_text, &structure.display().to_string())?;
        let load_file = LoadFile::from_toml_str(&load_text, load)?;
        let doc = TomlDoc::parse(&load_text).map_err(|message| SweepError::Plan {
            path: load.to_path_buf(),
            line: 0,
            column: 0,
            message,
        })?;
        let load_is_environment = matches!(doc.get(&["initial"]), Found::Value(..));
        let environment = match doc.string(&["temperature", "environment"]) {
            Ok((reference, name)) if !load_is_environment => {
                let path = load.parent().unwrap_or(Path::new(".")).join(name);
                Some(EnvironmentFile {
                    text: read(&path)?,
                    path,
                    reference,
                })
            }
            _ => None,
        };
        let items = urdf_sites::index(&structure_text).map_err(|message| SweepError::Plan {
            path: structure.to_path_buf(),
            line: 0,
            column: 0,
            message,
        })?;
        Ok(Self {
            structure_path: structure.to_path_buf(),
            structure_text,
            load_path: load.to_path_buf(),
            load_text,
            environment,
            load_is_environment,
            items,
            structure: parsed,
            load: load_file,
        })
    }

    /// The base structure.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// The base load file.
    pub fn load(&self) -> &LoadFile {
        &self.load
    }

    /// The separate environment file's path, when the load names one.
    pub fn environment_path(&self) -> Option<&Path> {
        self.environment.as_ref().map(|e| e.path.as_path())
    }

    /// The text of `file`.
    pub(crate) fn toml_text(&self, file: TomlFile) -> &str {
        match (file, &self.environment) {
            (TomlFile::Environment, Some(e)) => &e.text,
            _ => &self.load_text,
        }
    }

    /// The case's texts for `values`. With `environment_name`, a load that names a
    /// separate environment file names that file instead (the case's own copy).
    pub fn case_texts(
        &self,
        values: &[(&Parameter, f64)],
        environment_name: Option<&str>,
    ) -> Result<CaseTexts, String> {
        let mut xml = Vec::new();
        let mut load = Vec::new();
        let mut env = Vec::new();
        // Load SPEC strings edited by several keys are rebuilt once, with all of them.
        let mut specs: Vec<SpecEdit> = Vec::new();
        for &(p, v) in values {
            let owner = p.name.clone();
            match &p.site {
                Site::Xml { item, attribute } => {
                    let it = &self.items[*item];
                    let (range, text) = match it.attribute(attribute) {
                        Some(a) => (a.value.clone(), float_text(v)),
                        None => (
                            it.insert_at..it.insert_at,
                            format!(" {attribute}=\"{}\"", float_text(v)),
                        ),
                    };
                    xml.push(Edit { range, text, owner });
                }
                Site::Number { file, range } => {
                    let e = Edit {
                        range: range.clone(),
                        text: float_text(v),
                        owner,
                    };
                    self.toml_edits(*file, &mut load, &mut env).push(e);
                }
                Site::SpecKey {
                    file,
                    range,
                    spec,
                    key,
                } => match specs
                    .iter_mut()
                    .find(|s| s.file == *file && s.range == *range)
                {
                    Some(s) => s.keys.push((key.clone(), v)),
                    None => specs.push(SpecEdit {
                        file: *file,
                        range: range.clone(),
                        spec: spec.clone(),
                        keys: vec![(key.clone(), v)],
                    }),
                },
                Site::SunAngle {
                    file,
                    range,
                    azimuth,
                } => {
                    if !(-90.0..=90.0).contains(&v) {
                        return Err(format!("`{owner}` = {v} is outside [-90, 90] deg"));
                    }
                    let (e, a) = (v.to_radians(), *azimuth);
                    let d = [e.cos() * a.cos(), e.cos() * a.sin(), e.sin()];
                    let text = format!(
                        "[{}, {}, {}]",
                        float_text(d[0]),
                        float_text(d[1]),
                        float_text(d[2])
                    );
                    let e = Edit {
                        range: range.clone(),
                        text,
                        owner,
                    };
                    self.toml_edits(*file, &mut load, &mut env).push(e);
                }
            }
        }
        for s in specs {
            let e = Edit {
                range: s.range,
                text: string_text(&rewrite_spec(&s.spec, &s.keys)),
                owner: s
                    .keys
                    .iter()
                    .map(|k| k.0.clone())
                    .collect::<Vec<_>>()
                    .join(", "),
            };
            self.toml_edits(s.file, &mut load, &mut env).push(e);
        }
        if let (Some(name), Some(e)) = (environment_name, &self.environment) {
            load.push(Edit {
                range: e.reference.clone(),
                text: string_text(name),
                owner: "temperature.environment".into(),
            });
        }
        Ok(CaseTexts {
            structure: splice(&self.structure_text, xml)?,
            load: splice(&self.load_text, load)?,
            environment: match &self.environment {
                Some(e) => Some(splice(&e.text, env)?),
                None => None,
            },
        })
    }

    fn toml_edits<'v>(
        &self,
        file: TomlFile,
        load: &'v mut Vec<Edit>,
        env: &'v mut Vec<Edit>,
    ) -> &'v mut Vec<Edit> {
        if file == TomlFile::Environment && self.environment.is_some() {
            env
        } else {
            load
        }
    }

    /// Check a case's texts with the loaders; `Err` is `(line of the structure error if
    /// it was the structure, message)`.
    pub(crate) fn check_texts(&self, texts: &CaseTexts) -> Result<(), (Option<u32>, String)> {
        if texts.structure != self.structure_text {
            let label = self.structure_path.display().to_string();
            crate::urdf::load_str(&texts.structure, &label)
                .map_err(|e| (Some(e.line), e.to_string()))?;
        }
        if texts.load != self.load_text {
            LoadFile::from_toml_str(&texts.load, &self.load_path)
                .map_err(|e| (None, e.to_string()))?;
        }
        if let (Some(text), Some(e)) = (&texts.environment, &self.environment) {
            if *text != e.text {
                Environment::from_toml_str(text, &e.path).map_err(|e| (None, e.to_string()))?;
            }
        }
        Ok(())
    }
}

impl CaseTexts {
    /// Write the texts into `dir` (`structure.urdf`, `load.toml`, `environment.toml`);
    /// returns the structure and load paths.
    pub fn write(&self, dir: &Path) -> Result<(PathBuf, PathBuf), SweepError> {
        std::fs::create_dir_all(dir).map_err(|e| SweepError::io(dir, e))?;
        let write = |name: &str, text: &str| {
            let p = dir.join(name);
            std::fs::write(&p, text).map_err(|e| SweepError::io(&p, e))?;
            Ok::<_, SweepError>(p)
        };
        let s = write("structure.urdf", &self.structure)?;
        let l = write("load.toml", &self.load)?;
        if let Some(env) = &self.environment {
            write("environment.toml", env)?;
        }
        Ok((s, l))
    }
}

/// `kind:k=v,...` with the values of `keys` replaced (order and other keys kept).
fn rewrite_spec(spec: &str, keys: &[(String, f64)]) -> String {
    let (kind, args) = spec.split_once(':').unwrap_or((spec, ""));
    let parts: Vec<String> = args
        .split(',')
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .map(|p| {
            let k = p.split_once('=').map_or(p, |(k, _)| k.trim());
            match keys.iter().find(|(n, _)| n == k) {
                Some((_, v)) => format!("{k}={}", float_text(*v)),
                None => p.to_string(),
            }
        })
        .collect();
    format!("{}:{}", kind.trim(), parts.join(","))
}

/// Apply non-overlapping edits to `text`.
fn splice(text: &str, mut edits: Vec<Edit>) -> Result<String, String> {
    edits.sort_by_key(|e| (e.range.start, e.range.end));
    for w in edits.windows(2) {
        if w[0].range.end > w[1].range.start {
            return Err(format!(
                "`{}` and `{}` change the same value",
                w[0].owner, w[1].owner
            ));
        }
    }
    let mut out = String::with_capacity(text.len() + 64);
    let mut at = 0;
    for e in &edits {
        out.push_str(&text[at..e.range.start]);
        out.push_str(&e.text);
        at = e.range.end;
    }
    out.push_str(&text[at..]);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_keys_are_rewritten_in_place() {
        assert_eq!(
            rewrite_spec("exp:amp=2, offset=1.78,tau0=0.1", &[("tau0".into(), 0.25)]),
            "exp:amp=2,offset=1.78,tau0=0.25"
        );
    }

    #[test]
    fn overlapping_edits_are_refused() {
        let e = |r: Range<usize>, o: &str| Edit {
            range: r,
            text: "x".into(),
            owner: o.into(),
        };
        assert_eq!(
            splice("abcdef", vec![e(4..5, "b"), e(1..2, "a")]).unwrap(),
            "axcdxf"
        );
        assert!(splice("abcdef", vec![e(1..3, "a"), e(2..4, "b")])
            .unwrap_err()
            .contains("`a` and `b`"));
    }
}
