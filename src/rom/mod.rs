//! Reduced-order creak models (spec `creak-model.md`): the static (massless) and the
//! dynamic creak element, alone or coupled to an SDOF or a general MDOF structure (by
//! matrices or by modes), integrated *exactly* between located stick/slip events.
//!
//! Between two events every model is linear and every built-in load is
//! exponential-polynomial on each segment between its breakpoints, so the state is a
//! closed-form sum of modal exponentials (`modal`); breakaway (`|F| = Fs`) and re-stick
//! (`dx' = 0`) are found by a guarded one-sided Newton iteration on these closed forms
//! that cannot step over a root (`signal`). The friction law decides every switch
//! through its trial/commit interface ([`crate::friction::FrictionLaw`]); the slip force
//! it returns is held constant over the slip (Coulomb-type laws).
//!
//! ```
//! use thermal_creak::load::LoadProfile;
//! use thermal_creak::rom::{closed_form, Dimensionless, RunOptions};
//!
//! let dims = Dimensionless::static_element(1.0, 0.3, 0.96);
//! let model = dims.model(LoadProfile::ramp(1e-3, 0.0)).unwrap();
//! let run = model.run(4000.0, RunOptions::default()).unwrap();
//! let first = &run.slips[0];
//! assert!((first.x1t - closed_form::xi1t_cr(1.0, 0.3)).abs() < 1e-9);
//! assert!((first.step - closed_form::step(1.0, 0.96)).abs() < 1e-9);
//! ```

pub mod closed_form;
mod dimensionless;
mod element;
mod energy;
mod error;
#[cfg(feature = "plot")]
mod figure;
mod modal;
mod model;
mod output;
mod run;
mod segment;
mod signal;
mod simulator;
mod stepped;
mod structure;
mod system;
mod transmissibility;

pub use dimensionless::Dimensionless;
pub use element::{CreakElement, ElementKind};
pub use error::RomError;
pub use model::{CreakModel, CreakModelBuilder, SliderLoad};
pub use output::{ClosedForms, DimensionlessRun, SweepRun};
pub use run::{EnergyBalance, RomRun, Sample, SlipEnd, SlipEvent};
pub use simulator::{Initial, RomSimulator, RunOptions};
pub use structure::{normal_modes, Coupling, Structure};
pub use transmissibility::{TransmissibilityPoint, TransmissibilitySweep};
