//! Linear finite-element analysis of a pin-jointed [`Structure`]: stiffness and mass
//! assembly, statics under thermal loads (with pretension, tension-only cables, slip
//! offsets at friction joints), natural modes and the linear buckling load factor of a
//! statics state ([`stability`]).
//!
//! Idealisation: every member and cable is an axial two-node bar; nodes carry three
//! translations and a lumped fitting mass; friction joints are *stuck* (the slider follows
//! the pin, plus its slip offset along the axis); supports fix DOFs or add grounded
//! springs. Linear small-displacement theory; pretension adds no geometric stiffness to the
//! statics (the stability check adds it).
//!
//! Frame members (3D Euler-Bernoulli beams with six DOFs per node, [`FrameElement`],
//! [`FrameModel`], [`frame_statics`], [`frame_modes`]) are a separate model for now; see
//! `docs/frames.md` for how they join the truss [`Model`].
//!
//! Solvers: envelope (skyline) Cholesky in reverse Cuthill-McKee node order for statics;
//! modes by dense symmetric eigen (small models) or shift-invert Lanczos on the skyline
//! factor (large models).

pub(crate) mod dense_eigen;
mod frame;
mod frame_analysis;
mod frame_error;
mod frame_model;
mod frame_parts;
mod frame_section;
mod model;
pub(crate) mod modes;
mod seat_slip;
mod seat_statics;
mod seat_tie;
mod skyline;
mod stability;
mod statics;

pub use frame::{default_reference, EndReleases, FrameElement, Matrix12, Vector12};
pub use frame_analysis::{
    frame_modes, frame_statics, FrameLoad, FrameMode, FrameModeOptions, FrameModes, FrameStatics,
};
pub use frame_error::{FrameError, DOF_NAMES};
pub use frame_model::{
    DofMask, FrameMember, FrameMemberDesc, FrameMemberId, FrameModel, FrameModelBuilder,
    FrameNodeId, CLAMPED, MAX_SEGMENTS, TRANSLATIONS,
};
pub use frame_section::{
    FrameSection, FrameSectionBuilder, FrameThermal, SectionShape, DEFAULT_POISSON_RATIO,
};
pub use model::{ElementMask, MassModel, Model, SINGULAR_PIVOT};
pub use modes::{modes, Mode, ModeOptions, Modes};
pub use seat_slip::{relax_seats, seat_release_response, ReleaseMode, SeatSlip, MAX_SEAT_SLIPS};
pub use seat_tie::SEAT_PENALTY;
pub use skyline::{NotPositiveDefinite, SkylineCholesky, SkylineMatrix};
pub use stability::{stability, Stability, MAX_LOAD_FACTOR, MAX_STABILITY_EQUATIONS};
pub use statics::{
    statics, BucklingCheck, CableResult, JointResult, MemberResult, Reaction, StaticsOptions,
    StaticsResult, ThermalLoad,
};

use crate::structure::{Structure, StructureError};

/// Errors of the finite-element analyses.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FeError {
    /// The structure is invalid (mechanism, joint topology).
    #[error(transparent)]
    Structure(#[from] StructureError),
    /// A load or option does not match the structure.
    #[error("{parameter}: {message}")]
    BadInput {
        /// The parameter.
        parameter: &'static str,
        /// What is wrong.
        message: String,
    },
    /// The tension-only active set did not settle.
    #[error("cable active set did not converge in {iterations} iterations")]
    CablesNotConverged {
        /// Iterations tried.
        iterations: usize,
    },
    /// Slack cables leave the structure a mechanism at this load.
    #[error("{slack} cable(s) went slack (e.g. `{example}`) and the structure became a mechanism: {cause}")]
    SlackMechanism {
        /// Number of slack cables.
        slack: usize,
        /// One of them.
        example: String,
        /// The free mode.
        cause: StructureError,
    },
    /// The eigen solver did not converge.
    #[error("eigen solver: {0}")]
    Eigen(String),
}

/// Check that a structure is not a mechanism (free-free structures are checked with
/// their automatic 3-2-1 restraint), all cables taut.
pub fn check_stability(s: &Structure) -> Result<(), FeError> {
    let model = Model::new(s, true)?;
    let k = model.stiffness(&ElementMask::all(s));
    match k.cholesky(SINGULAR_PIVOT) {
        Ok(_) => Ok(()),
        Err(e) => Err(FeError::Structure(describe_mechanism(
            &model, &k, e.equation,
        ))),
    }
}

/// Up to this many equations a mechanism's free mode is found by a dense eigen solve.
pub const MECHANISM_DENSE_LIMIT: usize = 1200;

/// Describe the free mode of a singular stiffness: for up to [`MECHANISM_DENSE_LIMIT`] equations the
/// eigenvector of the smallest eigenvalue of the diagonally scaled matrix, otherwise the
/// DOF whose pivot vanished.
pub fn describe_mechanism(model: &Model<'_>, k: &SkylineMatrix, equation: usize) -> StructureError {
    let s = model.structure();
    let n = model.equations();
    let mut shape = vec![0.0; n];
    if n <= MECHANISM_DENSE_LIMIT {
        let mut d = k.to_dense();
        let scale: Vec<f64> = (0..n)
            .map(|i| {
                let v = d[(i, i)];
                if v > 0.0 {
                    1.0 / v.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        for i in 0..n {
            for j in 0..n {
                d[(i, j)] *= scale[i] * scale[j];
            }
        }
        let eig = nalgebra::SymmetricEigen::new(d);
        let imin = (0..n)
            .min_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]))
            .unwrap_or(0);
        for i in 0..n {
            shape[i] = eig.eigenvectors[(i, imin)] * scale[i];
        }
    } else if equation < n {
        shape[equation] = 1.0;
    }
    let zero = vec![nalgebra::Vector3::zeros(); s.nodes().len()];
    let u = model.node_displacements(&shape, &zero);
    let mut idx: Vec<usize> = (0..u.len()).collect();
    idx.sort_by(|&a, &b| u[b].norm().total_cmp(&u[a].norm()).then(a.cmp(&b)));
    let top = idx.first().copied().unwrap_or(0);
    let umax = u.get(top).map(|v| v.norm()).unwrap_or(0.0);
    let dir = if umax > 0.0 {
        u[top] / umax
    } else {
        nalgebra::Vector3::zeros()
    };
    let others: Vec<String> = idx
        .iter()
        .skip(1)
        .filter(|&&i| {
            umax > 0.0 && u[i].norm() > 0.5 * umax && model.master[i] != model.master[top]
        })
        .take(3)
        .map(|&i| s.nodes()[i].name.clone())
        .collect();
    StructureError::Mechanism {
        node: s
            .nodes()
            .get(top)
            .map(|n| n.name.clone())
            .unwrap_or_default(),
        direction: [dir.x, dir.y, dir.z],
        others: if others.is_empty() {
            String::new()
        } else {
            format!(" (also {})", others.join(", "))
        },
    }
}
