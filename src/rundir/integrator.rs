//! Which driver ran (or runs) a case: recorded in `summary.json`, a sweep's plan and
//! chosen on the command line (`--integrator`).

use serde::{Deserialize, Serialize};

/// The driver of a run: written `multirate` or `fixed` in every file.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Integrator {
    /// The multi-rate driver: quasi-static between slips, dynamic windows around them.
    #[default]
    Multirate,
    /// The fixed-step driver: every step at dt.
    Fixed,
}

impl Integrator {
    /// The name written in files and taken on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Multirate => "multirate",
            Integrator::Fixed => "fixed",
        }
    }
}

impl std::fmt::Display for Integrator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
