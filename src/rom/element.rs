//! The creak element: pin and slider on their load paths, held by friction.

use super::error::{non_negative, positive, RomError};

/// Static (massless) or dynamic (with masses) element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ElementKind {
    /// Massless pin and slider: the element is algebraic and slips by jumps.
    Static,
    /// Pin and slider with masses `m1, m2` (and dampers `c1, c2`).
    Dynamic,
}

/// Dimensional parameters of a creak element (SI units). Friction limits live in the
/// [`FrictionLaw`](crate::friction::FrictionLaw) of the model.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct CreakElement {
    /// Static or dynamic.
    pub kind: ElementKind,
    /// Pin load-path stiffness `k1` (N/m).
    pub k1: f64,
    /// Slider load-path stiffness `k2` (N/m).
    pub k2: f64,
    /// Pin mass `m1` (kg), zero for a static element.
    pub m1: f64,
    /// Slider mass `m2` (kg), zero for a static element.
    pub m2: f64,
    /// Pin damping `c1` (N s/m).
    pub c1: f64,
    /// Slider damping `c2` (N s/m).
    pub c2: f64,
}

impl CreakElement {
    /// A static (massless) element with stiffnesses `k1, k2 > 0`.
    pub fn static_element(k1: f64, k2: f64) -> Result<Self, RomError> {
        Ok(Self {
            kind: ElementKind::Static,
            k1: positive("k1", k1)?,
            k2: positive("k2", k2)?,
            m1: 0.0,
            m2: 0.0,
            c1: 0.0,
            c2: 0.0,
        })
    }

    /// A dynamic element with stiffnesses and masses `> 0` and no damping.
    pub fn dynamic(k1: f64, k2: f64, m1: f64, m2: f64) -> Result<Self, RomError> {
        Ok(Self {
            kind: ElementKind::Dynamic,
            k1: positive("k1", k1)?,
            k2: positive("k2", k2)?,
            m1: positive("m1", m1)?,
            m2: positive("m2", m2)?,
            c1: 0.0,
            c2: 0.0,
        })
    }

    /// The same dynamic element with dampers `c1, c2 >= 0` (an error for a static one).
    pub fn with_damping(mut self, c1: f64, c2: f64) -> Result<Self, RomError> {
        let c1 = non_negative("c1", c1)?;
        let c2 = non_negative("c2", c2)?;
        if self.kind == ElementKind::Static && (c1 > 0.0 || c2 > 0.0) {
            return Err(RomError::Invalid {
                message: "a static (massless) element has no dampers c1, c2".into(),
            });
        }
        self.c1 = c1;
        self.c2 = c2;
        Ok(self)
    }

    /// Stiffness of the two load paths in series, `k1 k2 / (k1 + k2)`.
    pub fn series_stiffness(&self) -> f64 {
        self.k1 * self.k2 / (self.k1 + self.k2)
    }

    /// The pin's natural frequency `sqrt(k1/m1)` (rad/s), `None` for a static element.
    pub fn omega(&self) -> Option<f64> {
        (self.kind == ElementKind::Dynamic).then(|| (self.k1 / self.m1).sqrt())
    }
}
