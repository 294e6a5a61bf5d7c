//! Frame members: the bending section, segmentation and end connections of a member that
//! carries moments (a 3D Euler-Bernoulli beam) instead of an axial force only.
//!
//! A [`Member`](super::Member) is a frame member only when it is given a [`FrameDesc`]
//! ([`MemberDesc::frame`](super::MemberDesc::frame), URDF `frame="true"`); every other
//! member stays an axial (pin-jointed) bar.
//!
//! Section axes (the convention of [`crate::fe::FrameElement`]): local `x` runs from end `a`
//! to end `b`; local `y` is the global axis most nearly normal to the member (smallest
//! `|e_x . axis|`, ties to global Z, then Y): a member along global X or Y has local
//! `y` = global Z, one along global Z has local `y` = global Y; local `z = x × y`.
//! `second_moment_y` (`iy`) is about local `y` (bending in the x-z plane), `iz` about
//! local `z` (the x-y plane).

use nalgebra::{Unit, Vector3};

use crate::fe::{FrameSection, SectionShape};

/// Largest number of segments of one frame member.
pub const MAX_FRAME_SEGMENTS: usize = crate::fe::MAX_SEGMENTS;

/// The bending geometry of a frame member's section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BendingSection {
    /// A solid round section of diameter `d` (m): `A = pi d^2 / 4`, `I = pi d^4 / 64`,
    /// `J = pi d^4 / 32`, depth `d`.
    Solid {
        /// Diameter, m.
        diameter: f64,
    },
    /// A round tube, outer diameter `D` and wall `t` (m, `0 < t <= D / 2`).
    Tube {
        /// Outer diameter, m.
        outer_diameter: f64,
        /// Wall thickness, m.
        wall: f64,
    },
    /// Second moments about the two section axes (m^4) with the member's area; the
    /// gradient depths are the round equivalents `(64 I / pi)^(1/4)`.
    SecondMoments {
        /// About local y.
        iy: f64,
        /// About local z.
        iz: f64,
    },
}

/// How a frame member's end joins its node.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum EndConnection {
    /// Moment-connected: the end rotates with the node (URDF `fixed`).
    Moment,
    /// A pin: free to rotate about `axis` (structure frame), moment-connected about the
    /// other two directions (URDF `revolute` / `continuous`).
    Pinned {
        /// The pin axis, unit vector in the structure frame.
        axis: Unit<Vector3<f64>>,
    },
    /// A ball: moment-free about all three axes (translations held); any friction in the
    /// seat is a separate item.
    Ball,
}

impl EndConnection {
    /// A short keyword (`moment`, `pinned`, `ball`).
    pub fn keyword(&self) -> &'static str {
        match self {
            EndConnection::Moment => "moment",
            EndConnection::Pinned { .. } => "pinned",
            EndConnection::Ball => "ball",
        }
    }
}

/// Description of a frame member's bending data for [`MemberDesc::frame`](super::MemberDesc::frame).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameDesc {
    pub(super) bending: BendingSection,
    pub(super) shear_modulus: Option<f64>,
    pub(super) poisson_ratio: Option<f64>,
    pub(super) torsion_constant: Option<f64>,
    pub(super) segments: usize,
    pub(super) ends: [EndConnection; 2],
}

impl FrameDesc {
    /// A frame member with this section, one segment, both ends moment-connected; shear
    /// modulus from `nu = 0.3`, torsion constant `J = iy + iz` (round-section defaults).
    pub fn new(bending: BendingSection) -> Self {
        Self {
            bending,
            shear_modulus: None,
            poisson_ratio: None,
            torsion_constant: None,
            segments: 1,
            ends: [EndConnection::Moment; 2],
        }
    }
    /// Shear modulus G, Pa (instead of one from Poisson's ratio).
    #[must_use]
    pub fn shear_modulus(mut self, g: f64) -> Self {
        self.shear_modulus = Some(g);
        self
    }
    /// Poisson's ratio for `G = E / (2 (1 + nu))`, in `(-1, 0.5]` (default 0.3).
    #[must_use]
    pub fn poisson_ratio(mut self, nu: f64) -> Self {
        self.poisson_ratio = Some(nu);
        self
    }
    /// Saint-Venant torsion constant J, m^4 (default `iy + iz`).
    #[must_use]
    pub fn torsion_constant(mut self, j: f64) -> Self {
        self.torsion_constant = Some(j);
        self
    }
    /// The smaller second moment of the section (m^4), for the Euler buckling check.
    pub fn smallest_second_moment(&self) -> Option<f64> {
        use std::f64::consts::PI;
        Some(match self.bending {
            BendingSection::Solid { diameter } => PI * diameter.powi(4) / 64.0,
            BendingSection::Tube {
                outer_diameter: d,
                wall,
            } => PI * (d.powi(4) - (d - 2.0 * wall).powi(4)) / 64.0,
            BendingSection::SecondMoments { iy, iz } => iy.min(iz),
        })
    }
    /// Number of equal segments (`1..=MAX_FRAME_SEGMENTS`).
    #[must_use]
    pub fn segments(mut self, n: usize) -> Self {
        self.segments = n;
        self
    }
    /// The connections at end `a` and end `b`.
    #[must_use]
    pub fn ends(mut self, a: EndConnection, b: EndConnection) -> Self {
        self.ends = [a, b];
        self
    }
}

/// The frame data of a validated member.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The section as given.
    pub bending: BendingSection,
    /// The full section (E, G, rho, alpha, A, iy, iz, J, depths): the member's
    /// [`Section`](super::Section) area is this area.
    pub section: FrameSection,
    /// Number of equal segments.
    pub segments: usize,
    /// The connections at end `a` and end `b`.
    pub ends: [EndConnection; 2],
}

impl Frame {
    /// Bending rigidities `[E iy, E iz]`, N m^2.
    pub fn bending_rigidity(&self) -> [f64; 2] {
        self.section.bending_rigidity()
    }
}

/// The area a bending section implies (`None` for second moments, which take the
/// member's area).
pub fn section_area(bending: &BendingSection) -> Option<f64> {
    use std::f64::consts::PI;
    match *bending {
        BendingSection::Solid { diameter } => Some(PI * diameter * diameter / 4.0),
        BendingSection::Tube {
            outer_diameter: d,
            wall,
        } => {
            let di = d - 2.0 * wall;
            Some(PI * (d * d - di * di) / 4.0)
        }
        BendingSection::SecondMoments { .. } => None,
    }
}

impl BendingSection {
    /// The fe section shape with `area` for second moments.
    pub(super) fn shape(&self, area: f64) -> SectionShape {
        match *self {
            BendingSection::Solid { diameter } => SectionShape::SolidRound { diameter },
            BendingSection::Tube {
                outer_diameter,
                wall,
            } => SectionShape::Tube {
                outer_diameter,
                wall,
            },
            BendingSection::SecondMoments { iy, iz } => SectionShape::SecondMoments {
                area,
                iy,
                iz,
                depth_y: None,
                depth_z: None,
            },
        }
    }
}
