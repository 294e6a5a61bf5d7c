//! Axial elements of a scene: struts and tension-only cables with thermal elongation.

use crate::structure::NodeId;

/// What kind of axial element a [`SceneMember`] is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MemberKind {
    /// A strut: carries tension and compression.
    Strut,
    /// A cable: tension only (no force while slack), with a pretension set at the
    /// reference temperature.
    Cable {
        /// Tension at the reference temperature in the assembled (undeformed) state (N), `>= 0`.
        pretension: f64,
    },
}

/// An axial element between two nodes.
///
/// Its axial force (tension positive) is
/// `N = k (e - alpha_l dT[channel]) + P0` with `e = (x_b - x_a) . u - L0` the elongation
/// (`u` the unit vector from node a to node b in the reference state, `L0` the reference
/// length), `P0` the cable pretension (zero for a strut), plus `c e'` when damped.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneMember {
    /// First node.
    pub a: NodeId,
    /// Second node.
    pub b: NodeId,
    /// Axial stiffness `k = E A / L` (N/m).
    pub stiffness: f64,
    /// Free thermal elongation per unit temperature change, `alpha L` (m/K).
    pub thermal_elongation: f64,
    /// Temperature channel whose change `dT` drives this member.
    pub channel: usize,
    /// Axial viscous damping (N s/m), `>= 0`.
    pub damping: f64,
    /// Strut or cable.
    pub kind: MemberKind,
}

impl SceneMember {
    /// A strut of axial stiffness `k` (N/m) between `a` and `b`, thermally inert and undamped
    /// until [`SceneMember::thermal`] / [`SceneMember::damping`] say otherwise.
    pub fn strut(a: NodeId, b: NodeId, stiffness: f64) -> Self {
        Self {
            a,
            b,
            stiffness,
            thermal_elongation: 0.0,
            channel: 0,
            damping: 0.0,
            kind: MemberKind::Strut,
        }
    }

    /// A tension-only cable of stiffness `k` with pretension `p0` (N) at the reference state.
    pub fn cable(a: NodeId, b: NodeId, stiffness: f64, pretension: f64) -> Self {
        Self {
            kind: MemberKind::Cable { pretension },
            ..Self::strut(a, b, stiffness)
        }
    }

    /// Free thermal elongation `alpha L` per kelvin (m/K) driven by temperature `channel`.
    #[must_use]
    pub fn thermal(mut self, elongation_per_kelvin: f64, channel: usize) -> Self {
        self.thermal_elongation = elongation_per_kelvin;
        self.channel = channel;
        self
    }

    /// Axial viscous damping (N s/m).
    #[must_use]
    pub fn damping(mut self, damping: f64) -> Self {
        self.damping = damping;
        self
    }

    /// The cable pretension `P0` (N); zero for a strut.
    pub fn pretension(&self) -> f64 {
        match self.kind {
            MemberKind::Strut => 0.0,
            MemberKind::Cable { pretension } => pretension,
        }
    }
}
