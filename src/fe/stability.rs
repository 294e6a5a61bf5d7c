//! The structure's stability under its statics forces: the geometric (initial-stress)
//! stiffness `K_G` of every member's and cable's axial force and the load factor
//! `lambda` at which `K + lambda K_G` becomes singular (linear buckling).
//!
//! The member-by-member Euler check ([`super::BucklingCheck`]) takes each strut alone
//! with an assumed effective length; this one sees the whole structure: how stiffly the
//! neighbours hold a compressed member's ends, cables whose tension stiffens the nodes
//! laterally, and a compressed frame member's bending. `lambda > 1` means the forces of
//! the statics result would have to grow by `lambda` before the structure buckles;
//! `lambda <= 1` means the linear statics describes a state that is not stable, which a
//! geometrically nonlinear integrator (the rapier scene) will not hold.
//!
//! Axial members and cables: `K_G = N / L (I - n n^T)` on the end translations (the
//! string stiffness; slack cables carry nothing). Frame members: the consistent beam
//! `K_G` of each segment ([`super::FrameElement::geometric_stiffness`]) with the segment's
//! own axial force. Stuck friction joints and seats as in the statics. Dense: for models
//! of at most [`MAX_STABILITY_EQUATIONS`] equations.

use nalgebra::Vector3;

use super::dense_eigen::generalized_symmetric;
use super::model::{ElementMask, Model};
use super::statics::StaticsResult;
use super::FeError;
use crate::structure::Structure;

/// The largest model (equations) the dense stability check solves.
pub const MAX_STABILITY_EQUATIONS: usize = 1500;

/// A load factor above this is reported as none (round-off of a structure in tension or
/// unloaded).
pub const MAX_LOAD_FACTOR: f64 = 1e12;

/// The linear buckling load factor of a statics result.
#[derive(Clone, Debug, PartialEq)]
pub struct Stability {
    /// `lambda`: the forces times `lambda` make `K + lambda K_G` singular; `None` when no
    /// compression can buckle the structure (every `K_G` direction stiffens it, or
    /// `lambda` would exceed [`MAX_LOAD_FACTOR`]).
    pub load_factor: Option<f64>,
    /// The equations of the model.
    pub equations: usize,
    /// The buckling mode's largest translation, by node name (the node that moves most;
    /// `None` without a buckling mode).
    pub dominant_node: Option<String>,
}

/// The linear buckling load factor of `structure` under the forces of `result` (a
/// statics result of the same structure: its member forces, frame end forces and slack
/// cables).
pub fn stability(structure: &Structure, result: &StaticsResult) -> Result<Stability, FeError> {
    let model = Model::new(structure, true)?;
    let n = model.equations();
    if n > MAX_STABILITY_EQUATIONS {
        return Err(FeError::BadInput {
            parameter: "stability",
            message: format!(
                "the dense stability check takes at most {MAX_STABILITY_EQUATIONS} equations; \
                 this model has {n}"
            ),
        });
    }
    let mut mask = ElementMask::all(structure);
    for (flag, c) in mask.cables.iter_mut().zip(&result.cables) {
        *flag = !c.slack;
    }
    let k = model.stiffness(&mask).to_dense();
    let kg = model.geometric_stiffness(&mask, result).to_dense();
    // -K_G x = mu K x: mu = 1 / lambda for the compressive directions (mu > 0).
    let pairs = generalized_symmetric(&(-&kg), &k)
        .map_err(|message| FeError::Eigen(format!("stability check: {message}")))?;
    let Some((mu, x)) = pairs.last().filter(|(mu, _)| *mu > 1.0 / MAX_LOAD_FACTOR) else {
        return Ok(Stability {
            load_factor: None,
            equations: n,
            dominant_node: None,
        });
    };
    let dominant_node = dominant(&model, x.as_slice()).map(|i| structure.nodes()[i].name.clone());
    Ok(Stability {
        load_factor: Some(1.0 / mu),
        equations: n,
        dominant_node,
    })
}

/// The node whose translation is largest in the equation-space vector `x`.
fn dominant(model: &Model<'_>, x: &[f64]) -> Option<usize> {
    let u = model.node_displacements(x, &vec![Vector3::zeros(); model.structure().nodes().len()]);
    (0..u.len()).max_by(|&a, &b| u[a].norm().total_cmp(&u[b].norm()))
}

impl Model<'_> {
    /// The geometric stiffness of the active elements' axial forces in `result`.
    pub(crate) fn geometric_stiffness(
        &self,
        mask: &ElementMask,
        result: &StaticsResult,
    ) -> super::SkylineMatrix {
        let mut k = super::SkylineMatrix::new(self.first.clone());
        let nm = self.s.members().len();
        for (ei, e) in self.elements.iter().enumerate() {
            if !self.is_active(mask, ei) || self.is_frame(ei) {
                continue;
            }
            let force = if ei < nm {
                result.members[ei].force
            } else {
                result.cables[ei - nm].tension
            };
            let l = (self.s.nodes()[e.b].position - self.s.nodes()[e.a].position).norm();
            let g = (nalgebra::Matrix3::identity() - e.n * e.n.transpose()) * (force / l);
            self.add_pair_block(&mut k, e.a, e.b, &g);
        }
        if let Some(fp) = &self.frames {
            for (e, el) in fp.elements.iter().enumerate() {
                let member = fp.element_member[e];
                if !mask.members[member] {
                    continue;
                }
                let first = fp.member_elements[member].start;
                let p = result.members[member]
                    .end_forces
                    .get(e - first)
                    .map_or(result.members[member].force, |f| f[6]);
                fp.assemble(e, &self.eq, &el.geometric_stiffness(p), &mut k);
            }
        }
        k
    }
}
