//! Sweeps over uncertain parameters: Monte Carlo cases of one structure and load, run on
//! every core or as a Slurm job array, merged into Parquet tables.
//!
//! A sweep is a folder:
//!
//! ```text
//! SWEEP/plan.toml                  the base files, the specs, every case's drawn values
//! SWEEP/cases/case_000000/         a complete case: inputs/ (structure.urdf, load.toml,
//!                                  environment.toml), the run directory's files
//!                                  (events.json, histories.csv, summary.json, records/)
//!                                  and sweep_case.json (what the merge reads)
//! SWEEP/cases/case_000001.failed/  a case that failed or diverged (rerun by the next run)
//! SWEEP/cases.parquet              one row per case
//! SWEEP/events.parquet             one row per event per case
//! SWEEP/stats.json                 distribution figures
//! ```
//!
//! [`PlanBuilder`] draws a plan, [`PreparedSweep::open`] reads it back (refusing base
//! files that changed), [`SweepRun`] runs a [`CaseSelection`] on a rayon pool, [`merge`]
//! writes the tables.
//!
//! # Parameter paths (`--vary PATH=DISTRIBUTION`)
//!
//! | path | the value |
//! |---|---|
//! | `joints.SEL.ATTR` | an attribute of a `creak:friction` (`static_force`, `kinetic_force`, `kinetic_ratio`, `mu_static`, `mu_kinetic`, `normal_load`, `tangential_stiffness`, `initial_offset`); `SEL` names the joint |
//! | `members.SEL.ATTR` | an attribute of a `creak:member` or `creak:cable` (`youngs_modulus`, `area`, `diameter`, `cte`, `density`, `second_moment`, `end_fixity`; cables `pretension`, `rest_length`); `SEL` names the link |
//! | `fittings.SEL.mass` | a `creak:fitting` mass |
//! | `thermal.SEL.ATTR` | a `creak:thermal` slot (`specific_heat`, `conductivity`, `absorptivity`, `emissivity`, `diameter`, `surface_area`, `projected_area`, `mass`) |
//! | `structure.t_ref` | the reference temperature |
//! | `temperature.uniform.KEY`, `temperature.groups.G.KEY` | a key of a prescribed load SPEC (`ramp:rate=10` has `rate`); `G` may be `*` |
//! | `run.KEY` | a number of the load file's `[run]` table (`damping_ratio`, `dt`, ...) |
//! | `environment.KEY.KEY...` | a number of the environment (the load file when it is one, else the file its `temperature.environment` names); array elements by index (`heaters.0.power_w`) |
//! | `environment.sun_angle` | the elevation (deg) of `[solar] direction` above the structure's x-y plane, its azimuth kept |
//!
//! `SEL` is a name, `*` (every element of the kind) or `group:NAME` (members, cables and
//! fittings of that group; a thermal slot takes the group of its link's member, cable or
//! fitting). A wildcard or group selector with a *relative* distribution takes the
//! elements that state the attribute; an absolute one also those that omit it (the
//! attribute is added). Paths name values the files state: a missing `run` or
//! `environment` key, or a spec key that is not written, is an error.
//!
//! # Distributions
//!
//! | spec | value |
//! |---|---|
//! | `uniform(lo, hi)` | uniform on `[lo, hi)` |
//! | `uniform(rel=r)` | `base (1 + r (2u - 1))` |
//! | `normal(mean, sd)` | Gaussian |
//! | `normal(rel=r)` | `base (1 + r z)` |
//! | `normal(sd=s)` | `base + s z` |
//! | `lognormal(sigma=s)` | `base exp(s z)` (median at the base) |
//! | `lognormal(median=m, sigma=s)` | `m exp(s z)` |
//! | `loguniform(lo, hi)` | `exp` of a uniform on `[ln lo, ln hi)` |
//!
//! `base` is the file's value. A trailing `shared` argument (`normal(rel=0.05, shared)`)
//! draws one variate for every parameter the path matches (a common factor) instead of
//! one each. Widths (`sd`, `sigma`, `rel`) must be positive and bounds ordered. Values are
//! not truncated: a draw the loaders refuse (Fk > Fs, a negative area) is an error when
//! the plan is written, naming the case, the values and their specs.
//!
//! # Reproducibility
//!
//! Case `k`'s seed derives from the sweep seed and `k` only (see [`case_seed`]); each
//! parameter draws from its own stream of that seed. The plan stores the drawn values, so
//! a case runs alone (`creak sweep run SWEEP --cases k..k+1`), in any shard, on any host,
//! with the same inputs; every run is deterministic, so its events are bit-identical.

mod case;
mod distribution;
mod error;
mod inputs;
mod merge;
mod params;
mod plan;
mod prepared;
mod record;
#[cfg(feature = "report")]
mod report;
mod runner;
mod stats;
mod table;
mod toml_sites;
mod urdf_sites;
pub(crate) mod variates;
mod vary;

pub use distribution::Distribution;
pub use error::SweepError;
pub use inputs::{BaseInputs, CaseTexts};
pub use merge::{merge, read_records, MergeReport};
pub use params::Parameter;
pub use plan::{
    CaseRunOptions, Integrator, PlanBuilder, PlanCase, PlanParameter, SweepPlan, MAX_SAMPLES,
    PLAN_FORMAT,
};
pub use prepared::PreparedSweep;
pub use record::{CaseEvent, CaseRecord, CaseStatus, SensorChannel, RECORD_FORMAT};
#[cfg(feature = "report")]
pub use report::{write_sweep_report, CycleBasis, SweepReport};
pub use runner::{case_dir, failed_case_dir, CaseOutcome, CaseSelection, RunReport, SweepRun};
pub use stats::{spearman, JointFigures, Sensitivity, SensorFigures, Summary, SweepStats};
pub use variates::case_seed;
pub use vary::VarySpec;
