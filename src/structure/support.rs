//! Supports: fixed translational DOFs and springs to ground.

use nalgebra::Vector3;

use super::NodeId;

/// Which translational DOFs of a node are fixed (structure frame).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FixedDofs {
    /// x fixed.
    pub x: bool,
    /// y fixed.
    pub y: bool,
    /// z fixed.
    pub z: bool,
}

impl FixedDofs {
    /// All three fixed.
    pub const ALL: FixedDofs = FixedDofs {
        x: true,
        y: true,
        z: true,
    };
    /// None fixed.
    pub const NONE: FixedDofs = FixedDofs {
        x: false,
        y: false,
        z: false,
    };

    /// Parse a DOF list such as `xyz`, `yz` or `x`; `None` on any other character.
    pub fn parse(s: &str) -> Option<FixedDofs> {
        let mut f = FixedDofs::NONE;
        for c in s.trim().chars() {
            match c {
                'x' | 'X' => f.x = true,
                'y' | 'Y' => f.y = true,
                'z' | 'Z' => f.z = true,
                _ => return None,
            }
        }
        Some(f)
    }

    /// The flags as an array `[x, y, z]`.
    pub fn as_array(&self) -> [bool; 3] {
        [self.x, self.y, self.z]
    }

    /// Whether any DOF is fixed.
    pub fn any(&self) -> bool {
        self.x || self.y || self.z
    }
}

/// A support at a node: fixed DOFs and/or grounded springs (suspension).
#[derive(Clone, Debug, PartialEq)]
pub struct Support {
    /// The supported node.
    pub node: NodeId,
    /// Fixed DOFs.
    pub fixed: FixedDofs,
    /// Fixed rotations about the global x, y, z axes (effective only at nodes that a frame
    /// member gives rotational DOFs).
    pub rotations: FixedDofs,
    /// Spring stiffness to ground along x, y, z, N/m (>= 0; zero = none).
    pub springs: Vector3<f64>,
}
