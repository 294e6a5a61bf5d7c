//! Dimensionless constructors (spec section 2): `x* = Fs/k1`, `omega^2 = k1/m1`.
//!
//! The models are built with `k1 = 1`, `Fs = 1` and (dynamic) `m1 = 1`, so lengths come
//! out in `x*`, forces in `Fs` and time in `tau = omega t`. For the static element coupled
//! to an SDOF structure the time unit is the stuck system's frequency
//! `omega^2 = K (k1 + k2) / (M (k1 + k2 + K))`, which fixes `M`; its damping `zeta`
//! acts from the mass to ground (`xi3'' + 2 zeta xi3' + ...`, spec section 4).

use crate::friction::FrictionLaw;
use crate::load::LoadProfile;

use super::element::{CreakElement, ElementKind};
use super::error::{finite, non_negative, positive, RomError};
use super::model::CreakModel;
use super::structure::{Coupling, Structure};

/// Dimensionless parameters of a creak model.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Dimensionless {
    /// Static or dynamic element.
    pub element: ElementKind,
    /// `kappa = k2 / k1`.
    pub kappa: f64,
    /// `alpha_r = x2t / x1t`.
    pub alpha_r: f64,
    /// `fk = Fk / Fs` in `(0, 1]`.
    pub fk: f64,
    /// `mu = m2 / m1` (dynamic element).
    pub mu: f64,
    /// `kappa0 = K / k1` (attached SDOF structure).
    pub kappa0: Option<f64>,
    /// `mu0 = M / m1` (dynamic element with structure).
    pub mu0: Option<f64>,
    /// `zeta = c1 / (2 m1 omega)` (dynamic) or the structure's damping ratio (static + SDOF).
    pub zeta: f64,
    /// `gamma = c2 / c1`.
    pub gamma: f64,
    /// `gamma0 = C / c1`.
    pub gamma0: f64,
}

impl Dimensionless {
    /// A static element.
    pub fn static_element(kappa: f64, alpha_r: f64, fk: f64) -> Self {
        Self {
            element: ElementKind::Static,
            kappa,
            alpha_r,
            fk,
            mu: 1.0,
            kappa0: None,
            mu0: None,
            zeta: 0.0,
            gamma: 0.0,
            gamma0: 0.0,
        }
    }

    /// A dynamic element with mass ratio `mu`.
    pub fn dynamic(kappa: f64, alpha_r: f64, fk: f64, mu: f64) -> Self {
        Self {
            element: ElementKind::Dynamic,
            mu,
            ..Self::static_element(kappa, alpha_r, fk)
        }
    }

    /// Attach an SDOF structure of stiffness ratio `kappa0` (and, dynamic element, mass
    /// ratio `mu0`).
    #[must_use]
    pub fn structure(mut self, kappa0: f64, mu0: Option<f64>) -> Self {
        self.kappa0 = Some(kappa0);
        self.mu0 = mu0;
        self
    }

    /// Damping ratio `zeta`.
    #[must_use]
    pub fn zeta(mut self, zeta: f64) -> Self {
        self.zeta = zeta;
        self
    }

    /// Damping ratios `gamma = c2/c1`, `gamma0 = C/c1`.
    #[must_use]
    pub fn gammas(mut self, gamma: f64, gamma0: f64) -> Self {
        self.gamma = gamma;
        self.gamma0 = gamma0;
        self
    }

    /// Check every value against its allowed range.
    pub fn validate(&self) -> Result<(), RomError> {
        positive("kappa", self.kappa)?;
        finite("alpha_r", self.alpha_r)?;
        if !(self.fk.is_finite() && self.fk > 0.0 && self.fk <= 1.0) {
            return Err(RomError::OutOfRange {
                parameter: "fk".into(),
                value: self.fk,
                range: "(0, 1]",
            });
        }
        positive("mu", self.mu)?;
        if let Some(k0) = self.kappa0 {
            positive("kappa0", k0)?;
        }
        if let Some(m0) = self.mu0 {
            positive("mu0", m0)?;
        }
        non_negative("zeta", self.zeta)?;
        non_negative("gamma", self.gamma)?;
        non_negative("gamma0", self.gamma0)?;
        match self.element {
            ElementKind::Static => {
                if self.mu0.is_some() {
                    return Err(RomError::Invalid {
                        message: "mu0 applies to the dynamic element only (the static element's \
                                  structure mass follows from omega = 1)"
                            .into(),
                    });
                }
                if self.kappa0.is_none() && self.zeta > 0.0 {
                    return Err(RomError::Invalid {
                        message: "zeta applies to the dynamic element or to the static element's \
                                  attached structure (give kappa0)"
                            .into(),
                    });
                }
                if self.gamma > 0.0 || self.gamma0 > 0.0 {
                    return Err(RomError::Invalid {
                        message: "gamma and gamma0 apply to the dynamic element only".into(),
                    });
                }
            }
            ElementKind::Dynamic => {
                if self.kappa0.is_some() != self.mu0.is_some() {
                    return Err(RomError::Invalid {
                        message: "the dynamic element's structure needs both kappa0 and mu0".into(),
                    });
                }
            }
        }
        Ok(())
    }

    /// The model under the pin load `xi1t(tau)` (with `xi2t = alpha_r xi1t`).
    pub fn model(&self, load: LoadProfile) -> Result<CreakModel, RomError> {
        self.model_with_slider(load, None)
    }

    /// The model under the pin load `xi1t(tau)` and, if given, an explicit slider load
    /// `xi2t(tau)` (which replaces `alpha_r xi1t`).
    pub fn model_with_slider(
        &self,
        load: LoadProfile,
        slider: Option<LoadProfile>,
    ) -> Result<CreakModel, RomError> {
        self.model_with_law(load, slider, None)
    }

    /// [`Dimensionless::model_with_slider`] with the joint's friction `law` (in the
    /// model's units: forces in `Fs`, stiffnesses in `k1`, damping in `sqrt(k1 m1)`,
    /// velocities in `x* omega`) instead of Coulomb friction of ratio `fk` (`None`).
    /// A compliant law runs by the stepped integrator.
    pub fn model_with_law(
        &self,
        load: LoadProfile,
        slider: Option<LoadProfile>,
        law: Option<Box<dyn FrictionLaw>>,
    ) -> Result<CreakModel, RomError> {
        self.validate()?;
        let b = match self.element {
            ElementKind::Static => {
                let el = CreakElement::static_element(1.0, self.kappa)?;
                let mut b = CreakModel::builder(el);
                if let Some(k0) = self.kappa0 {
                    let m = k0 * (1.0 + self.kappa) / (1.0 + self.kappa + k0);
                    let s = Structure::sdof(m, 0.0, 2.0 * self.zeta * m)?;
                    b = b.structure(s, Coupling::new(k0, 0.0)?);
                }
                b
            }
            ElementKind::Dynamic => {
                let c1 = 2.0 * self.zeta;
                let el = CreakElement::dynamic(1.0, self.kappa, 1.0, self.mu)?
                    .with_damping(c1, self.gamma * c1)?;
                let mut b = CreakModel::builder(el);
                if let (Some(k0), Some(m0)) = (self.kappa0, self.mu0) {
                    let s = Structure::sdof(m0, 0.0, 0.0)?;
                    b = b.structure(s, Coupling::new(k0, self.gamma0 * c1)?);
                }
                b
            }
        };
        let b = match law {
            Some(law) => b.friction(law),
            None => b.coulomb(1.0, self.fk),
        }
        .x1t(load);
        match slider {
            Some(p) => b.x2t(p),
            None => b.alpha_r(self.alpha_r),
        }
        .build()
    }
}
