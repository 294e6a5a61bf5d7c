//! Linear statics and natural modes of a [`FrameModel`].

use std::f64::consts::PI;

use super::dense_eigen::generalized_symmetric;
use super::frame::Vector12;
use super::frame_error::FrameError;
use super::frame_model::{FrameMemberId, FrameModel, FrameNodeId};
use super::frame_section::FrameThermal;
use super::{MassModel, SINGULAR_PIVOT};

/// Loads of a frame statics run: a thermal state per member and nodal loads.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameLoad {
    /// One thermal state per member (applied to all its segments).
    pub thermal: Vec<FrameThermal>,
    /// Nodal loads `[Fx, Fy, Fz, Mx, My, Mz]` (N, N m; global axes).
    pub nodal: Vec<(FrameNodeId, [f64; 6])>,
}

impl FrameLoad {
    /// No load.
    pub fn none(model: &FrameModel) -> Self {
        Self::thermal(model, FrameThermal::default())
    }

    /// The same thermal state on every member.
    pub fn thermal(model: &FrameModel, t: FrameThermal) -> Self {
        Self {
            thermal: vec![t; model.members().len()],
            nodal: Vec::new(),
        }
    }

    /// Set one member's thermal state.
    #[must_use]
    pub fn member(mut self, member: FrameMemberId, t: FrameThermal) -> Self {
        if let Some(m) = self.thermal.get_mut(member.0) {
            *m = t;
        }
        self
    }

    /// Add a nodal load.
    #[must_use]
    pub fn force(mut self, node: FrameNodeId, f: [f64; 6]) -> Self {
        self.nodal.push((node, f));
        self
    }
}

/// The result of [`frame_statics`].
#[derive(Clone, Debug, PartialEq)]
pub struct FrameStatics {
    /// Global `[ux, uy, uz, rx, ry, rz]` of every node (m, rad).
    pub displacements: Vec<[f64; 6]>,
    /// Local end forces of every element (see [`super::FrameElement::end_forces`]).
    pub end_forces: Vec<Vector12>,
}

fn check_load(model: &FrameModel, load: &FrameLoad) -> Result<(), FrameError> {
    if load.thermal.len() != model.members().len() {
        return Err(FrameError::BadLoad {
            parameter: "thermal",
            message: format!(
                "{} thermal states for {} members",
                load.thermal.len(),
                model.members().len()
            ),
        });
    }
    if let Some(t) = load.thermal.iter().find(|t| !t.is_finite()) {
        return Err(FrameError::BadLoad {
            parameter: "thermal",
            message: format!("non-finite thermal state {t:?}"),
        });
    }
    for (node, f) in &load.nodal {
        if node.0 >= model.positions().len() {
            return Err(FrameError::UnknownIndex {
                element: "nodal load".into(),
                what: "node",
                index: node.0,
                count: model.positions().len(),
            });
        }
        if !f.iter().all(|v| v.is_finite()) {
            return Err(FrameError::BadLoad {
                parameter: "nodal",
                message: format!("non-finite load {f:?} at node {}", node.0),
            });
        }
    }
    Ok(())
}

/// Solve `K u = f` for the thermal and nodal loads; element end forces include the
/// thermal initial strains (a free thermal deformation carries no force).
pub fn frame_statics(model: &FrameModel, load: &FrameLoad) -> Result<FrameStatics, FrameError> {
    check_load(model, load)?;
    let n = model.equations();
    let mut rhs = vec![0.0; n];
    let mut thermal = vec![FrameThermal::default(); model.elements().len()];
    for (m, t) in model.members().iter().zip(&load.thermal) {
        for e in m.elements.clone() {
            thermal[e] = *t;
        }
    }
    for (ei, e) in model.elements().iter().enumerate() {
        model.scatter_element(ei, &e.thermal_load(&thermal[ei]), &mut rhs);
    }
    for (node, f) in &load.nodal {
        model.scatter_node(node.0, f, &mut rhs);
    }
    let chol = model
        .stiffness()
        .cholesky(SINGULAR_PIVOT)
        .map_err(|e| mechanism(model, e.equation))?;
    let x = chol.solve(&rhs);
    let displacements = model.node_dofs(&x);
    let end_forces = model
        .elements()
        .iter()
        .zip(model.element_nodes())
        .zip(&thermal)
        .map(|((e, &[p, q]), t)| {
            let u = Vector12::from_fn(|i, _| {
                if i < 6 {
                    displacements[p][i]
                } else {
                    displacements[q][i - 6]
                }
            });
            e.end_forces(&u, t)
        })
        .collect();
    Ok(FrameStatics {
        displacements,
        end_forces,
    })
}

fn mechanism(model: &FrameModel, equation: usize) -> FrameError {
    let (node, dof) = model.describe(equation);
    FrameError::Mechanism { node, dof }
}

/// Options of [`frame_modes`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameModeOptions {
    /// Number of modes, lowest first.
    pub count: usize,
    /// Consistent or lumped element mass.
    pub mass_model: MassModel,
    /// Include the sections' rotary inertia in bending (Rayleigh beam).
    pub rotary_inertia: bool,
}

impl Default for FrameModeOptions {
    /// Ten modes, consistent mass, rotary inertia included.
    fn default() -> Self {
        Self {
            count: 10,
            mass_model: MassModel::Consistent,
            rotary_inertia: true,
        }
    }
}

/// One natural mode of a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameMode {
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Eigenvalue omega^2 ((rad/s)^2).
    pub eigenvalue: f64,
    /// Global `[ux, uy, uz, rx, ry, rz]` of every node, mass-normalised (`x^T M x = 1`).
    pub shape: Vec<[f64; 6]>,
}

/// The result of [`frame_modes`].
#[derive(Clone, Debug, PartialEq)]
pub struct FrameModes {
    /// Modes, lowest frequency first.
    pub modes: Vec<FrameMode>,
    /// Number of equations.
    pub equations: usize,
}

impl FrameModes {
    /// The frequencies (Hz).
    pub fn frequencies_hz(&self) -> Vec<f64> {
        self.modes.iter().map(|m| m.frequency_hz).collect()
    }
}

/// The lowest `opts.count` modes by a dense generalized eigen solve (rigid-body modes of a
/// free frame come out at about zero).
pub fn frame_modes(model: &FrameModel, opts: &FrameModeOptions) -> Result<FrameModes, FrameError> {
    let n = model.equations();
    let k = model.stiffness().to_dense();
    let m = model.mass(opts.mass_model, opts.rotary_inertia).to_dense();
    if let Some(i) = (0..n).find(|&i| !(m[(i, i)] > 0.0)) {
        let (node, dof) = model.describe(i);
        return Err(FrameError::BadLoad {
            parameter: "mass",
            message: format!("node {node} has no mass in {dof}"),
        });
    }
    let pairs = generalized_symmetric(&k, &m).map_err(FrameError::Eigen)?;
    let modes = pairs
        .into_iter()
        .take(opts.count)
        .map(|(lambda, x)| FrameMode {
            frequency_hz: lambda.max(0.0).sqrt() / (2.0 * PI),
            eigenvalue: lambda,
            shape: model.node_dofs(x.as_slice()),
        })
        .collect();
    Ok(FrameModes {
        modes,
        equations: n,
    })
}
