//! Node geometry: wetted/radiating surface and projected area towards the sun.

use nalgebra::Vector3;

/// The shape a thermal node presents to its environment.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
#[non_exhaustive]
pub enum NodeGeometry {
    /// A cylinder (strut, cable) of diameter `d` and length `l` along the unit `axis`.
    Cylinder {
        /// Diameter (m).
        diameter: f64,
        /// Length (m).
        length: f64,
        /// Unit axis in the structure frame.
        axis: Vector3<f64>,
    },
    /// A box (fitting, joint block) with edge lengths along the structure's x, y, z axes.
    Block {
        /// Edge lengths (m).
        size: Vector3<f64>,
    },
    /// Explicit areas (e.g. a panel or a part of unknown shape): the surface area and a
    /// constant projected area towards any direction.
    Areas {
        /// Exchanging surface area (m^2).
        surface: f64,
        /// Projected area (m^2).
        projected: f64,
    },
}

impl NodeGeometry {
    /// Surface area exchanging heat by convection and radiation (m^2). The end caps of
    /// cylinders are neglected (slender members).
    pub fn surface_area(&self) -> f64 {
        match self {
            NodeGeometry::Cylinder {
                diameter, length, ..
            } => std::f64::consts::PI * diameter * length,
            NodeGeometry::Block { size } => {
                2.0 * (size.x * size.y + size.y * size.z + size.z * size.x)
            }
            NodeGeometry::Areas { surface, .. } => *surface,
        }
    }

    /// Area projected onto a plane normal to the unit vector `towards` (m^2): `d l sin(theta)`
    /// for a cylinder at angle `theta` to it, the sum of the face areas weighted by
    /// `|n . u|` / 2 for a block.
    pub fn projected_area(&self, towards: &Vector3<f64>) -> f64 {
        match self {
            NodeGeometry::Cylinder {
                diameter,
                length,
                axis,
            } => {
                let c = axis.dot(towards).clamp(-1.0, 1.0);
                diameter * length * (1.0 - c * c).max(0.0).sqrt()
            }
            NodeGeometry::Block { size } => {
                size.y * size.z * towards.x.abs()
                    + size.z * size.x * towards.y.abs()
                    + size.x * size.y * towards.z.abs()
            }
            NodeGeometry::Areas { projected, .. } => *projected,
        }
    }

    /// Check the dimensions are positive and finite; returns the offending key and value.
    pub(crate) fn invalid(&self) -> Option<(&'static str, f64)> {
        let bad = |v: f64| !(v.is_finite() && v > 0.0);
        match self {
            NodeGeometry::Cylinder {
                diameter,
                length,
                axis,
            } => {
                if bad(*diameter) {
                    Some(("diameter", *diameter))
                } else if bad(*length) {
                    Some(("length", *length))
                } else if !((axis.norm() - 1.0).abs() < 1e-9) {
                    Some(("axis norm", axis.norm()))
                } else {
                    None
                }
            }
            NodeGeometry::Block { size } => {
                size.iter().find(|v| bad(**v)).map(|v| ("block size", *v))
            }
            NodeGeometry::Areas { surface, projected } => {
                if bad(*surface) {
                    Some(("surface area", *surface))
                } else if !(projected.is_finite() && *projected >= 0.0) {
                    Some(("projected area", *projected))
                } else {
                    None
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_projection_is_d_l_sin_theta() {
        let g = NodeGeometry::Cylinder {
            diameter: 0.01,
            length: 0.3,
            axis: Vector3::z(),
        };
        let s = Vector3::new(1.0, 0.0, 1.0).normalize();
        let expect = 0.01 * 0.3 * (std::f64::consts::FRAC_PI_4).sin();
        assert!((g.projected_area(&s) - expect).abs() < 1e-15);
        assert!(g.projected_area(&Vector3::z()) < 1e-15);
        assert!((g.surface_area() - std::f64::consts::PI * 0.003).abs() < 1e-15);
    }

    #[test]
    fn block_projection_along_an_axis_is_the_face() {
        let g = NodeGeometry::Block {
            size: Vector3::new(0.012, 0.012, 0.019),
        };
        assert!((g.projected_area(&Vector3::x()) - 0.012 * 0.019).abs() < 1e-15);
    }
}
