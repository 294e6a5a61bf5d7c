//! Frame member sections: material, geometry (round, tube or two second moments) and
//! the thermal state of a member (mean temperature and through-section gradients).
//!
//! Section axes: local `x` along the member, `y` and `z` the section axes (see
//! [`super::FrameElement`] for how they are placed). `iy` is the second moment about `y`
//! (bending in the x-z plane, resisting the deflection `w`), `iz` about `z` (bending in the
//! x-y plane, deflection `v`). `depth_y` is the extent of the section along `y`: a gradient
//! across `y` (faces at `+y` and `-y`) bends the member about `z`.

use std::f64::consts::PI;

use super::frame_error::{positive, FrameError};

/// Poisson's ratio assumed when neither a shear modulus nor a Poisson's ratio is given:
/// `G = E / (2 (1 + 0.3))`.
pub const DEFAULT_POISSON_RATIO: f64 = 0.3;

/// The cross-section geometry of a frame member.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SectionShape {
    /// A solid round section of diameter `d`: `A = pi d^2 / 4`, `I = pi d^4 / 64`,
    /// depth `d` about both axes.
    SolidRound {
        /// Diameter (m).
        diameter: f64,
    },
    /// A round tube: outer diameter `D`, wall `t`, inner `Di = D - 2 t`:
    /// `A = pi (D^2 - Di^2) / 4`, `I = pi (D^4 - Di^4) / 64`, depth `D`.
    Tube {
        /// Outer diameter (m).
        outer_diameter: f64,
        /// Wall thickness (m), `0 < t <= D / 2` (`D / 2` is a solid rod).
        wall: f64,
    },
    /// A general section from its area and second moments about the two section axes.
    /// Depths default to the round-section equivalent `(64 I / pi)^(1/4)` of the second
    /// moment they bend with (`depth_y` with `iz`, `depth_z` with `iy`).
    SecondMoments {
        /// Area (m^2).
        area: f64,
        /// Second moment about local y (m^4).
        iy: f64,
        /// Second moment about local z (m^4).
        iz: f64,
        /// Extent along local y (m) for a gradient across y; `None` = round equivalent.
        depth_y: Option<f64>,
        /// Extent along local z (m) for a gradient across z; `None` = round equivalent.
        depth_z: Option<f64>,
    },
}

/// The stiffness, mass and thermal properties of a frame member's section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameSection {
    /// Young's modulus E (Pa).
    pub youngs_modulus: f64,
    /// Shear modulus G (Pa).
    pub shear_modulus: f64,
    /// Density rho (kg/m^3).
    pub density: f64,
    /// Coefficient of thermal expansion alpha (1/K, any sign).
    pub cte: f64,
    /// Area A (m^2).
    pub area: f64,
    /// Second moment about local y (m^4).
    pub iy: f64,
    /// Second moment about local z (m^4).
    pub iz: f64,
    /// Saint-Venant torsion constant J (m^4); `iy + iz` (= 2 I) by default, exact for round
    /// sections.
    pub torsion_constant: f64,
    /// Extent along local y (m): the `h` of a gradient across y.
    pub depth_y: f64,
    /// Extent along local z (m): the `h` of a gradient across z.
    pub depth_z: f64,
}

impl FrameSection {
    /// Start a section of material `E` (Pa), `rho` (kg/m^3), `alpha` (1/K) and `shape`.
    pub fn builder(
        youngs_modulus: f64,
        density: f64,
        cte: f64,
        shape: SectionShape,
    ) -> FrameSectionBuilder {
        FrameSectionBuilder {
            youngs_modulus,
            density,
            cte,
            shape,
            poisson_ratio: None,
            shear_modulus: None,
            torsion_constant: None,
        }
    }

    /// A solid round section with the default shear modulus and torsion constant.
    pub fn solid_round(
        youngs_modulus: f64,
        density: f64,
        cte: f64,
        diameter: f64,
    ) -> Result<Self, FrameError> {
        Self::builder(
            youngs_modulus,
            density,
            cte,
            SectionShape::SolidRound { diameter },
        )
        .build()
    }

    /// Polar moment of area `iy + iz` (m^4): the rotary inertia in torsion is
    /// `rho (iy + iz)` per length (equal to `rho J` for a round section).
    pub fn polar_moment(&self) -> f64 {
        self.iy + self.iz
    }

    /// Mass per length `rho A` (kg/m).
    pub fn mass_per_length(&self) -> f64 {
        self.density * self.area
    }

    /// Axial rigidity `E A` (N).
    pub fn axial_rigidity(&self) -> f64 {
        self.youngs_modulus * self.area
    }

    /// Torsional rigidity `G J` (N m^2).
    pub fn torsional_rigidity(&self) -> f64 {
        self.shear_modulus * self.torsion_constant
    }

    /// Bending rigidities `[E iy, E iz]` (N m^2).
    pub fn bending_rigidity(&self) -> [f64; 2] {
        [self.youngs_modulus * self.iy, self.youngs_modulus * self.iz]
    }

    /// The free thermal strains of a member in the thermal state `t`: the axial strain
    /// `alpha dT_mean` and the free rotation rates (curvatures, 1/m) `[d ry/dx, d rz/dx]`
    /// of its section about local y and z (see [`FrameThermal`]).
    pub fn free_strains(&self, t: &FrameThermal) -> (f64, [f64; 2]) {
        let a = self.cte;
        (
            a * t.mean,
            [
                a * t.gradient_z / self.depth_z,
                -a * t.gradient_y / self.depth_y,
            ],
        )
    }
}

/// Builds a [`FrameSection`]; the setters override the round-section defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameSectionBuilder {
    youngs_modulus: f64,
    density: f64,
    cte: f64,
    shape: SectionShape,
    poisson_ratio: Option<f64>,
    shear_modulus: Option<f64>,
    torsion_constant: Option<f64>,
}

impl FrameSectionBuilder {
    /// Poisson's ratio for `G = E / (2 (1 + nu))`, in `(-1, 0.5]`.
    #[must_use]
    pub fn poisson_ratio(mut self, nu: f64) -> Self {
        self.poisson_ratio = Some(nu);
        self
    }

    /// The shear modulus G (Pa), instead of one from Poisson's ratio.
    #[must_use]
    pub fn shear_modulus(mut self, g: f64) -> Self {
        self.shear_modulus = Some(g);
        self
    }

    /// The Saint-Venant torsion constant J (m^4), instead of `iy + iz`.
    #[must_use]
    pub fn torsion_constant(mut self, j: f64) -> Self {
        self.torsion_constant = Some(j);
        self
    }

    /// Validate and finish.
    pub fn build(self) -> Result<FrameSection, FrameError> {
        let e = positive("section.youngs_modulus", self.youngs_modulus)?;
        let rho = positive("section.density", self.density)?;
        if !self.cte.is_finite() {
            return Err(FrameError::OutOfRange {
                parameter: "section.cte".into(),
                value: self.cte,
                range: "finite",
            });
        }
        let (area, iy, iz, depth_y, depth_z) = geometry(&self.shape)?;
        let g = match (self.shear_modulus, self.poisson_ratio) {
            (Some(_), Some(_)) => {
                return Err(FrameError::OutOfRange {
                    parameter: "section.poisson_ratio".into(),
                    value: self.poisson_ratio.unwrap_or(f64::NAN),
                    range: "unset when a shear modulus is given",
                })
            }
            (Some(g), None) => positive("section.shear_modulus", g)?,
            (None, nu) => {
                let nu = nu.unwrap_or(DEFAULT_POISSON_RATIO);
                if !(nu > -1.0 && nu <= 0.5) {
                    return Err(FrameError::OutOfRange {
                        parameter: "section.poisson_ratio".into(),
                        value: nu,
                        range: "(-1, 0.5]",
                    });
                }
                e / (2.0 * (1.0 + nu))
            }
        };
        let j = match self.torsion_constant {
            Some(j) => positive("section.torsion_constant", j)?,
            None => iy + iz,
        };
        Ok(FrameSection {
            youngs_modulus: e,
            shear_modulus: g,
            density: rho,
            cte: self.cte,
            area,
            iy,
            iz,
            torsion_constant: j,
            depth_y,
            depth_z,
        })
    }
}

/// `(A, iy, iz, depth_y, depth_z)` of a shape.
fn geometry(shape: &SectionShape) -> Result<(f64, f64, f64, f64, f64), FrameError> {
    match *shape {
        SectionShape::SolidRound { diameter } => {
            let d = positive("section.diameter", diameter)?;
            let i = PI * d.powi(4) / 64.0;
            Ok((PI * d * d / 4.0, i, i, d, d))
        }
        SectionShape::Tube {
            outer_diameter,
            wall,
        } => {
            let d = positive("section.outer_diameter", outer_diameter)?;
            let t = positive("section.wall", wall)?;
            if t > 0.5 * d {
                return Err(FrameError::OutOfRange {
                    parameter: "section.wall".into(),
                    value: t,
                    range: "(0, outer_diameter / 2]",
                });
            }
            let di = d - 2.0 * t;
            let i = PI * (d.powi(4) - di.powi(4)) / 64.0;
            Ok((PI * (d * d - di * di) / 4.0, i, i, d, d))
        }
        SectionShape::SecondMoments {
            area,
            iy,
            iz,
            depth_y,
            depth_z,
        } => {
            let a = positive("section.area", area)?;
            let iy = positive("section.second_moment_y", iy)?;
            let iz = positive("section.second_moment_z", iz)?;
            let round = |i: f64| (64.0 * i / PI).powf(0.25);
            let hy = match depth_y {
                Some(h) => positive("section.depth_y", h)?,
                None => round(iz),
            };
            let hz = match depth_z {
                Some(h) => positive("section.depth_z", h)?,
                None => round(iy),
            };
            Ok((a, iy, iz, hy, hz))
        }
    }
}

/// The thermal state of a frame member relative to the stress-free reference.
///
/// Sign convention: `gradient_y = T(+y face) - T(-y face)` (K) across the section depth
/// `depth_y`, likewise `gradient_z`. The hot face lengthens, so the free curvature bends
/// the member away from it: `v'' = -alpha gradient_y / depth_y`,
/// `w'' = -alpha gradient_z / depth_z`, i.e. the free rotation rates are
/// `d ry/dx = alpha gradient_z / depth_z` and `d rz/dx = -alpha gradient_y / depth_y`
/// (the curvature vector is `alpha (grad T x e_x)`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameThermal {
    /// Mean temperature change `T_mean - T_ref` (K).
    pub mean: f64,
    /// `T(+y) - T(-y)` across the section (K).
    pub gradient_y: f64,
    /// `T(+z) - T(-z)` across the section (K).
    pub gradient_z: f64,
}

impl FrameThermal {
    /// A uniform temperature change `mean` (K), no gradient.
    pub fn uniform(mean: f64) -> Self {
        Self {
            mean,
            ..Self::default()
        }
    }

    /// Whether every field is finite.
    pub fn is_finite(&self) -> bool {
        self.mean.is_finite() && self.gradient_y.is_finite() && self.gradient_z.is_finite()
    }
}
