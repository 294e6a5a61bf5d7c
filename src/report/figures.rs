//! The PNG figures of a run directory (`DIR/*.png`, `DIR/plots/*.png`), placed by name
//! in the report's sections; whatever no section places is shown at the end.

use std::path::{Path, PathBuf};

use crate::rundir::RunDirError;

use super::html::inline_png;

/// The figures found, in file-name order, and which were placed.
pub(crate) struct Figures {
    found: Vec<(String, Vec<u8>, bool)>,
}

impl Figures {
    /// Every PNG of `dir` and `dir/plots`, named by their path relative to `dir`.
    pub(crate) fn read(dir: &Path) -> Result<Self, RunDirError> {
        let mut found = Vec::new();
        for d in [dir.to_path_buf(), dir.join("plots")] {
            let Ok(entries) = std::fs::read_dir(&d) else {
                continue;
            };
            let mut paths: Vec<PathBuf> = entries
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x.eq_ignore_ascii_case("png")))
                .collect();
            paths.sort();
            for p in paths {
                let bytes = std::fs::read(&p).map_err(|e| RunDirError::io(&p, &e))?;
                let name = p.strip_prefix(dir).unwrap_or(&p).display().to_string();
                found.push((name, bytes, false));
            }
        }
        Ok(Self { found })
    }

    /// Whether `plots/<file>` exists.
    pub(crate) fn has(&self, file: &str) -> bool {
        let name = format!("plots/{file}");
        self.found.iter().any(|(n, _, _)| *n == name)
    }

    /// `plots/<file>` as an inlined figure (and marked placed), or nothing.
    pub(crate) fn take(&mut self, file: &str) -> String {
        let name = format!("plots/{file}");
        match self.found.iter_mut().find(|(n, _, _)| *n == name) {
            Some((n, bytes, used)) => {
                *used = true;
                inline_png(n, bytes)
            }
            None => String::new(),
        }
    }

    /// Every `plots/<prefix>*.png` not yet placed, inlined (and marked placed).
    pub(crate) fn take_prefixed(&mut self, prefix: &str) -> String {
        let prefix = format!("plots/{prefix}");
        let mut out = String::new();
        for (n, bytes, used) in &mut self.found {
            if !*used && n.starts_with(&prefix) {
                *used = true;
                out.push_str(&inline_png(n, bytes));
            }
        }
        out
    }

    /// Every figure not placed yet, inlined.
    pub(crate) fn rest(&mut self) -> String {
        let mut out = String::new();
        for (n, bytes, used) in &mut self.found {
            if !*used {
                *used = true;
                out.push_str(&inline_png(n, bytes));
            }
        }
        out
    }
}
