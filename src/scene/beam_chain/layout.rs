//! The rigid-segment layout of a frame member: bodies (mass and rotary inertia from the
//! section) and the joints between them (springs of the section's axial, torsion and
//! bending stiffness, rest values from the thermal state).

use nalgebra::{Matrix3, Vector3};

use crate::fe::{FrameElement, FrameSection, FrameThermal, MAX_SEGMENTS};
use crate::scene::SceneError;

/// How one end of a segmented member is held.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ChainEnd {
    /// Clamped: translations and rotations held (a moment connection to the ground).
    Clamped,
    /// Pinned: translations and torsion held, both bending rotations free.
    Pinned,
    /// Free.
    Free,
}

/// Where the bodies and springs of a chain sit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ChainLayout {
    /// `n + 1` bodies centred on the stations `x_i = i L / n` (the two end bodies are
    /// half-segments, `l / 2` long, `l = L / n`), `n` joints at the midpoints with springs
    /// `E I / l`, `G J / l`, `E A / l`. A held end's half-segment is joined to the ground at
    /// the member end with translations and torsion locked; pinned: bending free; clamped:
    /// bending springs `E I / (l / 12)`, the joint next to it `E I / (11 l / 12)`
    /// ([`CLAMP_TRIBUTARY`]). Every bending spring is `E I / t` for the member length `t` it
    /// lumps and the `t` add up to `L`, so a free tip rotates by exactly `kappa L` and a
    /// clamped-clamped member carries exactly `E I kappa` under a free curvature `kappa`.
    #[default]
    HalfEnds,
    /// `n` equal bodies (`l` long, centred at `(i + 1/2) l`), `n - 1` interior joints with
    /// `E I / l` etc. and, at a held end, a joint to the ground with twice those springs (the
    /// half-segment between the end and the first body's centre). The end bodies' rotations
    /// are the slopes half a segment in from the ends.
    EqualSegments,
}

/// Fraction of a segment lumped by the bending springs of a clamped end's support joint
/// (the rest of that first segment, `1 - 1/12`, by the next joint). With it a cantilever's
/// tip flexibility `sum t_j (L - x_j)^2 / E I` equals `L^3 / 3 E I` to `O(l^3)`: the
/// midpoint rule at the joints misses `l^2 L / 12`, which moving `l / 12` of tributary from
/// `x = l/2` to the clamp at `x = 0` restores. Without it (the clamp's half-segment rigid)
/// a 16-segment cantilever's bending frequencies come out 0.09, 0.31, 0.51 % high.
pub const CLAMP_TRIBUTARY: f64 = 1.0 / 12.0;

/// One axis of a chain joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AxisSpring {
    /// Held rigidly.
    Locked,
    /// No stiffness.
    Free,
    /// A spring of `stiffness` (N/m or N m/rad) whose rest value is the free strain of that
    /// axis times `tributary` (m): the member length the joint stands for.
    Spring {
        /// Stiffness (N/m on linear axes, N m/rad on angular axes).
        stiffness: f64,
        /// Length of member the joint lumps (m).
        tributary: f64,
    },
}

/// A rigid segment of the chain. Its local axes are the member's (x along it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainBody {
    /// Arc position of the centre of mass along the member (m from end 0).
    pub center: f64,
    /// Length of member the body stands for (m).
    pub length: f64,
    /// Mass `rho A length` (kg).
    pub mass: f64,
    /// Principal inertia about local x, y, z (kg m^2): `rho (iy + iz) length` in torsion,
    /// `rho A length^3 / 12 (+ rho I length)` in bending.
    pub inertia: [f64; 3],
}

/// A joint between two bodies of the chain (or a body and the ground). Its frame has the
/// member's axes; the relative motion measured is that of `b` with respect to `a`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainJoint {
    /// Body on the end-0 side (`None` = ground).
    pub a: Option<usize>,
    /// Body on the end-1 side (`None` = ground).
    pub b: Option<usize>,
    /// Arc position along the member (m from end 0).
    pub position: f64,
    /// `[LinX, LinY, LinZ, AngX, AngY, AngZ]` in the member's axes.
    pub axes: [AxisSpring; 6],
}

/// A segmented frame member to be built as a chain of rigid bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct BeamChainSpec {
    start: [f64; 3],
    end: [f64; 3],
    section: FrameSection,
    reference: Option<[f64; 3]>,
    segments: usize,
    ends: [ChainEnd; 2],
    layout: ChainLayout,
    rotary_inertia: bool,
    damping: f64,
    mass_damping: f64,
}

impl BeamChainSpec {
    /// A member from `start` to `end` (m) of `section`: 16 segments, clamped at the start
    /// and free at the end, [`ChainLayout::HalfEnds`], rotary inertia on, undamped.
    pub fn new(start: [f64; 3], end: [f64; 3], section: FrameSection) -> Self {
        Self {
            start,
            end,
            section,
            reference: None,
            segments: 16,
            ends: [ChainEnd::Clamped, ChainEnd::Free],
            layout: ChainLayout::HalfEnds,
            rotary_inertia: true,
            damping: 0.0,
            mass_damping: 0.0,
        }
    }

    /// Number of segments (`1..=fe::MAX_SEGMENTS`).
    #[must_use]
    pub fn segments(mut self, n: usize) -> Self {
        self.segments = n;
        self
    }

    /// How the two ends are held.
    #[must_use]
    pub fn ends(mut self, start: ChainEnd, end: ChainEnd) -> Self {
        self.ends = [start, end];
        self
    }

    /// The layout of bodies and springs.
    #[must_use]
    pub fn layout(mut self, layout: ChainLayout) -> Self {
        self.layout = layout;
        self
    }

    /// Reference vector of the section axes (as for `fe::FrameElement`).
    #[must_use]
    pub fn reference(mut self, v: [f64; 3]) -> Self {
        self.reference = Some(v);
        self
    }

    /// Whether the bodies carry the section's rotary inertia `rho I` per length in bending
    /// (Rayleigh; Euler-Bernoulli neglects it).
    #[must_use]
    pub fn rotary_inertia(mut self, on: bool) -> Self {
        self.rotary_inertia = on;
        self
    }

    /// Stiffness-proportional damping `c = beta k` on every spring (s, `>= 0`).
    #[must_use]
    pub fn stiffness_damping(mut self, beta: f64) -> Self {
        self.damping = beta;
        self
    }

    /// Mass-proportional damping `alpha` (1/s, `>= 0`): rapier's linear and angular body
    /// damping (`v /= 1 + dt alpha` every step), which damps every mode at the rate
    /// `alpha / 2`. Impulse form only: rapier 0.36 does not apply body damping to
    /// multibody links ([`super::BeamChainWorld::new`] refuses it there).
    #[must_use]
    pub fn mass_damping(mut self, alpha: f64) -> Self {
        self.mass_damping = alpha;
        self
    }

    /// Validate and lay out the chain.
    pub fn build(&self) -> Result<BeamChain, SceneError> {
        let n = self.segments;
        if !(1..=MAX_SEGMENTS).contains(&n) {
            return Err(SceneError::OutOfRange {
                parameter: "beam_chain.segments".into(),
                value: n as f64,
                range: "1..=10000",
            });
        }
        for (parameter, v, range) in [
            ("beam_chain.stiffness_damping", self.damping, "[0, inf) s"),
            ("beam_chain.mass_damping", self.mass_damping, "[0, inf) 1/s"),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SceneError::OutOfRange {
                    parameter: parameter.into(),
                    value: v,
                    range,
                });
            }
        }
        let axis = FrameElement::new(
            "beam_chain",
            self.start,
            self.end,
            self.section,
            self.reference,
        )
        .map_err(|e| SceneError::BadTopology {
            element: "beam_chain".into(),
            message: e.to_string(),
        })?;
        let length = axis.length();
        let (bodies, joints) = match self.layout {
            ChainLayout::HalfEnds => self.half_ends(length),
            ChainLayout::EqualSegments => self.equal_segments(length),
        };
        Ok(BeamChain {
            spec: self.clone(),
            length,
            origin: Vector3::from(self.start),
            rotation: *axis.rotation(),
            bodies,
            joints,
        })
    }

    fn body(&self, center: f64, length: f64) -> ChainBody {
        let s = &self.section;
        let m = s.mass_per_length() * length;
        let ri = if self.rotary_inertia {
            s.density * length
        } else {
            0.0
        };
        let bend = m * length * length / 12.0;
        ChainBody {
            center,
            length,
            mass: m,
            inertia: [
                s.density * s.polar_moment() * length,
                bend + ri * s.iy,
                bend + ri * s.iz,
            ],
        }
    }

    /// The springs of a joint lumping `tributary` of member, scaled by `scale` (1 inside,
    /// 2 for the half-segment to a support in the equal-segment layout).
    fn springs(&self, l: f64, scale: f64, tributary: f64) -> [AxisSpring; 6] {
        let s = &self.section;
        let [eiy, eiz] = s.bending_rigidity();
        let spring = |k: f64| AxisSpring::Spring {
            stiffness: scale * k / l,
            tributary,
        };
        [
            spring(s.axial_rigidity()),
            AxisSpring::Locked,
            AxisSpring::Locked,
            spring(s.torsional_rigidity()),
            spring(eiy),
            spring(eiz),
        ]
    }

    fn half_ends(&self, length: f64) -> (Vec<ChainBody>, Vec<ChainJoint>) {
        let n = self.segments;
        let l = length / n as f64;
        let mut bodies = Vec::with_capacity(n + 1);
        for i in 0..=n {
            let (center, len) = if i == 0 {
                (0.25 * l, 0.5 * l)
            } else if i == n {
                (length - 0.25 * l, 0.5 * l)
            } else {
                (i as f64 * l, l)
            };
            bodies.push(self.body(center, len));
        }
        // Bending tributary of the support joint and of the joint next to it.
        let split = |end: ChainEnd| match end {
            ChainEnd::Clamped => CLAMP_TRIBUTARY,
            _ => 0.0,
        };
        let (c0, c1) = (split(self.ends[0]), split(self.ends[1]));
        let mut joints = Vec::with_capacity(n + 2);
        if let Some(axes) = self.support(self.ends[0], c0 * l) {
            joints.push(ChainJoint {
                a: None,
                b: Some(0),
                position: 0.0,
                axes,
            });
        }
        for i in 0..n {
            let mut axes = self.springs(l, 1.0, l);
            let c = if i == 0 { c0 } else { 0.0 } + if i + 1 == n { c1 } else { 0.0 };
            if c > 0.0 {
                self.bending(&mut axes, (1.0 - c) * l);
            }
            joints.push(ChainJoint {
                a: Some(i),
                b: Some(i + 1),
                position: (i as f64 + 0.5) * l,
                axes,
            });
        }
        if let Some(axes) = self.support(self.ends[1], c1 * l) {
            joints.push(ChainJoint {
                a: Some(n),
                b: None,
                position: length,
                axes,
            });
        }
        (bodies, joints)
    }

    /// Set the bending springs of `axes` to those lumping `tributary` of member.
    fn bending(&self, axes: &mut [AxisSpring; 6], tributary: f64) {
        let [eiy, eiz] = self.section.bending_rigidity();
        for (i, ei) in [(4, eiy), (5, eiz)] {
            axes[i] = AxisSpring::Spring {
                stiffness: ei / tributary,
                tributary,
            };
        }
    }

    /// The joint from the ground to a half-segment at a held end of the half-end layout:
    /// translations and torsion locked; bending free (pinned) or springs lumping
    /// `tributary` (clamped).
    fn support(&self, end: ChainEnd, tributary: f64) -> Option<[AxisSpring; 6]> {
        let mut axes = [
            AxisSpring::Locked,
            AxisSpring::Locked,
            AxisSpring::Locked,
            AxisSpring::Locked,
            AxisSpring::Free,
            AxisSpring::Free,
        ];
        match end {
            ChainEnd::Free => None,
            ChainEnd::Pinned => Some(axes),
            ChainEnd::Clamped => {
                self.bending(&mut axes, tributary);
                Some(axes)
            }
        }
    }

    fn equal_segments(&self, length: f64) -> (Vec<ChainBody>, Vec<ChainJoint>) {
        let n = self.segments;
        let l = length / n as f64;
        let bodies = (0..n).map(|i| self.body((i as f64 + 0.5) * l, l)).collect();
        let end_joint = |end: ChainEnd| -> Option<[AxisSpring; 6]> {
            let mut axes = self.springs(l, 2.0, 0.5 * l);
            match end {
                ChainEnd::Clamped => Some(axes),
                ChainEnd::Pinned => {
                    axes[4] = AxisSpring::Free;
                    axes[5] = AxisSpring::Free;
                    Some(axes)
                }
                ChainEnd::Free => None,
            }
        };
        let mut joints = Vec::new();
        if let Some(axes) = end_joint(self.ends[0]) {
            joints.push(ChainJoint {
                a: None,
                b: Some(0),
                position: 0.0,
                axes,
            });
        }
        for i in 1..n {
            joints.push(ChainJoint {
                a: Some(i - 1),
                b: Some(i),
                position: i as f64 * l,
                axes: self.springs(l, 1.0, l),
            });
        }
        if let Some(axes) = end_joint(self.ends[1]) {
            joints.push(ChainJoint {
                a: Some(n - 1),
                b: None,
                position: length,
                axes,
            });
        }
        (bodies, joints)
    }
}

/// A segmented member laid out as rigid bodies and joints (immutable; the rapier state
/// lives in a [`super::BeamChainWorld`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BeamChain {
    spec: BeamChainSpec,
    length: f64,
    origin: Vector3<f64>,
    rotation: Matrix3<f64>,
    bodies: Vec<ChainBody>,
    joints: Vec<ChainJoint>,
}

impl BeamChain {
    /// The specification it was built from.
    pub fn spec(&self) -> &BeamChainSpec {
        &self.spec
    }

    /// The section.
    pub fn section(&self) -> &FrameSection {
        &self.spec.section
    }

    /// The ends.
    pub fn ends(&self) -> [ChainEnd; 2] {
        self.spec.ends
    }

    /// Member length (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Number of segments.
    pub fn segments(&self) -> usize {
        self.spec.segments
    }

    /// The member's axes as the rows of a rotation matrix (local = R world).
    pub fn rotation(&self) -> &Matrix3<f64> {
        &self.rotation
    }

    /// Stiffness-proportional damping `beta` (s).
    pub fn damping(&self) -> f64 {
        self.spec.damping
    }

    /// Mass-proportional damping `alpha` (1/s).
    pub fn mass_damping(&self) -> f64 {
        self.spec.mass_damping
    }

    /// The bodies, from end 0 to end 1.
    pub fn bodies(&self) -> &[ChainBody] {
        &self.bodies
    }

    /// The joints, from end 0 to end 1.
    pub fn joints(&self) -> &[ChainJoint] {
        &self.joints
    }

    /// World position of the point at arc position `s` on the member axis (m).
    pub fn point(&self, s: f64) -> Vector3<f64> {
        self.origin + self.rotation.row(0).transpose() * s
    }

    /// The rest values `[LinX, LinY, LinZ, AngX, AngY, AngZ]` of every joint in the thermal
    /// state `t`: elongation `alpha dT_mean tributary` and bending rest angles
    /// `free curvature x tributary` on spring axes, zero elsewhere.
    pub fn rest_values(&self, t: &FrameThermal) -> Vec<[f64; 6]> {
        let (eps, [ky, kz]) = self.section().free_strains(t);
        let strain = [eps, 0.0, 0.0, 0.0, ky, kz];
        self.joints
            .iter()
            .map(|j| {
                let mut r = [0.0; 6];
                for (i, ax) in j.axes.iter().enumerate() {
                    if let AxisSpring::Spring { tributary, .. } = ax {
                        r[i] = strain[i] * tributary;
                    }
                }
                r
            })
            .collect()
    }

    /// The largest finite spring stiffness on the linear (`angular = false`) or angular axes.
    pub(crate) fn largest_stiffness(&self, angular: bool) -> f64 {
        let range = if angular { 3..6 } else { 0..3 };
        self.joints
            .iter()
            .flat_map(|j| j.axes[range.clone()].iter())
            .filter_map(|a| match a {
                AxisSpring::Spring { stiffness, .. } => Some(*stiffness),
                _ => None,
            })
            .fold(0.0, f64::max)
    }
}
