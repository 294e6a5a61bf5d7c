//! The 3D Euler-Bernoulli frame element: 12 DOF (three translations and three rotations
//! at each end), axial, torsion and bending about both section axes with the cubic
//! (Hermite) shape functions; consistent or lumped mass with optional rotary inertia;
//! thermal loads for a mean temperature change and through-section gradients; end
//! releases by static condensation.
//!
//! # Conventions
//!
//! Local DOF order: `[ux, uy, uz, rx, ry, rz]` at end a, then the same at end b. Local `x`
//! runs from end a to end b. The section axes come from a *reference vector* `v`: local `y`
//! is the component of `v` normal to the axis (normalised), local `z = x × y`. Without a
//! reference the global axis most nearly normal to the member is used (smallest
//! `|e_x . axis|`, ties to global z, then y; [`default_reference`]): a member along global
//! x or y gets local `y` = global Z; a member along global z gets local `y` = global Y
//! (`z` = -X). Local = `R` global, with `R`'s rows the local axes
//! ([`FrameElement::rotation`]).
//!
//! End forces ([`FrameElement::end_forces`]) are the forces the nodes exert on the element,
//! in local axes: the axial force (tension positive) is `N = F[6] = -F[0]`, the torque
//! `T = F[9]`, the bending moments at end b `My = F[10]`, `Mz = F[11]` and at end a
//! `-F[4]`, `-F[5]` (internal moments, `M = E I (curvature - free curvature)`).

use nalgebra::{DMatrix, Matrix3, SMatrix, SVector, Vector3};

use super::frame_error::FrameError;
use super::frame_section::{FrameSection, FrameThermal};
use super::MassModel;

/// A 12 x 12 element matrix.
pub type Matrix12 = SMatrix<f64, 12, 12>;
/// A 12-vector of element DOFs or forces.
pub type Vector12 = SVector<f64, 12>;

/// Which end rotations carry no moment (released: a pin or ball at that end), per end,
/// about local `[x, y, z]`. A released rotation is condensed out statically.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EndReleases {
    /// End a: `[torsion, about y, about z]`.
    pub a: [bool; 3],
    /// End b: `[torsion, about y, about z]`.
    pub b: [bool; 3],
}

impl EndReleases {
    /// Both ends moment-connected.
    pub const NONE: Self = Self {
        a: [false; 3],
        b: [false; 3],
    };
    /// Both bending rotations released at end a (a ball or a two-axis pin; torsion held).
    pub const BENDING_A: Self = Self {
        a: [false, true, true],
        b: [false; 3],
    };
    /// Both bending rotations released at end b.
    pub const BENDING_B: Self = Self {
        a: [false; 3],
        b: [false, true, true],
    };

    /// The released local DOF indices (3..6 at end a, 9..12 at end b).
    fn indices(&self) -> Vec<usize> {
        (0..3)
            .filter(|&i| self.a[i])
            .map(|i| 3 + i)
            .chain((0..3).filter(|&i| self.b[i]).map(|i| 9 + i))
            .collect()
    }

    /// Whether any rotation is released.
    pub fn any(&self) -> bool {
        self.a.iter().chain(&self.b).any(|&r| r)
    }
}

/// The global axis most nearly normal to `ex` (smallest `|ex . axis|`), candidates in the
/// order z, y, x with ties kept by the earlier one.
pub fn default_reference(ex: &Vector3<f64>) -> Vector3<f64> {
    let mut best = (2, ex[2].abs());
    for axis in [1, 0] {
        if ex[axis].abs() < best.1 {
            best = (axis, ex[axis].abs());
        }
    }
    let mut v = Vector3::zeros();
    v[best.0] = 1.0;
    v
}

/// A frame element between two points. Immutable; its condensation (for released ends)
/// is computed once.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameElement {
    name: String,
    length: f64,
    section: FrameSection,
    rotation: Matrix3<f64>,
    releases: EndReleases,
    /// `u_full = condense * u` (identity without releases; released rows recover the
    /// released rotations from the others, released columns zero).
    condense: Matrix12,
    /// `K_rr^-1` scattered into the released rows and columns (zero elsewhere).
    krr_inv: Matrix12,
}

impl FrameElement {
    /// An element named `name` (used in errors) from `xa` to `xb` (m) with `section` and
    /// an optional reference vector for the section axes (see the module documentation).
    pub fn new(
        name: impl Into<String>,
        xa: [f64; 3],
        xb: [f64; 3],
        section: FrameSection,
        reference: Option<[f64; 3]>,
    ) -> Result<Self, FrameError> {
        let name = name.into();
        let d = Vector3::from(xb) - Vector3::from(xa);
        let length = d.norm();
        if !(length.is_finite() && length > 0.0) {
            return Err(FrameError::Geometry {
                element: name,
                message: format!("zero or non-finite length {length} m"),
            });
        }
        let ex = d / length;
        let v = match reference {
            Some(r) => Vector3::from(r),
            None => default_reference(&ex),
        };
        let vy = v - ex * v.dot(&ex);
        if !(vy.norm() > 1e-9 * v.norm()) {
            return Err(FrameError::Geometry {
                element: name,
                message: format!(
                    "reference vector {:?} is parallel to the member axis {:?} (or zero)",
                    [v.x, v.y, v.z],
                    [ex.x, ex.y, ex.z]
                ),
            });
        }
        let ey = vy.normalize();
        let ez = ex.cross(&ey);
        let rotation = Matrix3::from_rows(&[ex.transpose(), ey.transpose(), ez.transpose()]);
        Ok(Self {
            name,
            length,
            section,
            rotation,
            releases: EndReleases::NONE,
            condense: Matrix12::identity(),
            krr_inv: Matrix12::zeros(),
        })
    }

    /// The same element with end `releases` (condensed statically).
    pub fn with_releases(mut self, releases: EndReleases) -> Result<Self, FrameError> {
        if releases.a[0] && releases.b[0] {
            return Err(FrameError::ReleasedMechanism {
                element: self.name,
                axis: "x",
            });
        }
        self.releases = releases;
        self.condense = Matrix12::identity();
        self.krr_inv = Matrix12::zeros();
        let r = releases.indices();
        if r.is_empty() {
            return Ok(self);
        }
        let k = self.raw_stiffness();
        let n = r.len();
        let krr = DMatrix::from_fn(n, n, |i, j| k[(r[i], r[j])]);
        let inv = krr
            .cholesky()
            .ok_or_else(|| FrameError::ReleasedMechanism {
                element: self.name.clone(),
                axis: ["x", "y", "z"][(r[0] - 3) % 3],
            })?
            .inverse();
        for (i, &ri) in r.iter().enumerate() {
            for (j, &rj) in r.iter().enumerate() {
                self.krr_inv[(ri, rj)] = inv[(i, j)];
            }
        }
        // Released rows: u_r = -K_rr^-1 K_rc u_c; released columns: zero.
        let g = self.krr_inv * k;
        for &ri in &r {
            for c in 0..12 {
                self.condense[(ri, c)] = if r.contains(&c) { 0.0 } else { -g[(ri, c)] };
            }
        }
        Ok(self)
    }

    /// The element's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Length (m).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The section.
    pub fn section(&self) -> &FrameSection {
        &self.section
    }

    /// Local axes as the rows of a rotation matrix (local = R global).
    pub fn rotation(&self) -> &Matrix3<f64> {
        &self.rotation
    }

    /// The end releases.
    pub fn releases(&self) -> EndReleases {
        self.releases
    }

    /// The 12 x 12 transformation `T = diag(R, R, R, R)` (local = T global).
    pub fn transformation(&self) -> Matrix12 {
        let mut t = Matrix12::zeros();
        for b in 0..4 {
            t.fixed_view_mut::<3, 3>(3 * b, 3 * b)
                .copy_from(&self.rotation);
        }
        t
    }

    /// Local stiffness without releases.
    pub fn raw_stiffness(&self) -> Matrix12 {
        let s = &self.section;
        let l = self.length;
        let mut k = Matrix12::zeros();
        let ka = s.axial_rigidity() / l;
        let kt = s.torsional_rigidity() / l;
        put2(&mut k, [0, 6], ka);
        put2(&mut k, [3, 9], kt);
        let [eiy, eiz] = s.bending_rigidity();
        put4(&mut k, XY, &bending_stiffness(l), eiz / l.powi(3), false);
        put4(&mut k, XZ, &bending_stiffness(l), eiy / l.powi(3), true);
        k
    }

    /// Local mass without releases: consistent (Hermite cubic for bending, linear for axial
    /// and torsion) or lumped (half the mass at each end, HRZ rotational terms
    /// `rho A L^3 / 78`); with `rotary_inertia` the section's rotary inertia in bending
    /// (`rho I` per length; Rayleigh) is added. Torsion uses `rho (iy + iz)` per length.
    pub fn raw_mass(&self, model: MassModel, rotary_inertia: bool) -> Matrix12 {
        let s = &self.section;
        let l = self.length;
        let m = s.mass_per_length() * l;
        let ip = s.density * s.polar_moment() * l;
        let ri = if rotary_inertia { s.density } else { 0.0 };
        let mut out = Matrix12::zeros();
        match model {
            MassModel::Consistent => {
                put_pair(&mut out, [0, 6], m / 3.0, m / 6.0);
                put_pair(&mut out, [3, 9], ip / 3.0, ip / 6.0);
                put4(&mut out, XY, &bending_mass(l), m / 420.0, false);
                put4(&mut out, XZ, &bending_mass(l), m / 420.0, true);
                put4(&mut out, XY, &rotary_mass(l), ri * s.iz / (30.0 * l), false);
                put4(&mut out, XZ, &rotary_mass(l), ri * s.iy / (30.0 * l), true);
            }
            MassModel::Lumped => {
                for i in [0, 1, 2, 6, 7, 8] {
                    out[(i, i)] = m / 2.0;
                }
                out[(3, 3)] = ip / 2.0;
                out[(9, 9)] = ip / 2.0;
                for (i, ii) in [(4, s.iy), (5, s.iz), (10, s.iy), (11, s.iz)] {
                    out[(i, i)] = m * l * l / 78.0 + ri * ii * l / 2.0;
                }
            }
        }
        out
    }

    /// Local equivalent nodal load of the thermal state `t` without releases: the
    /// initial-strain load `int B^T D eps_0 dx` for the free axial strain and the free
    /// curvatures of [`FrameSection::free_strains`].
    pub fn raw_thermal_load(&self, t: &FrameThermal) -> Vector12 {
        let s = &self.section;
        let (eps, [ky, kz]) = s.free_strains(t);
        let [eiy, eiz] = s.bending_rigidity();
        let mut f = Vector12::zeros();
        f[0] = -s.axial_rigidity() * eps;
        f[6] = -f[0];
        f[4] = -eiy * ky;
        f[10] = -f[4];
        f[5] = -eiz * kz;
        f[11] = -f[5];
        f
    }

    /// Local stiffness with the releases condensed out.
    pub fn local_stiffness(&self) -> Matrix12 {
        let c = &self.condense;
        c.transpose() * self.raw_stiffness() * c
    }

    /// Local mass with the releases condensed out (Guyan: the released rotations follow
    /// statically).
    pub fn local_mass(&self, model: MassModel, rotary_inertia: bool) -> Matrix12 {
        let c = &self.condense;
        c.transpose() * self.raw_mass(model, rotary_inertia) * c
    }

    /// Local thermal load with the releases condensed out.
    pub fn local_thermal_load(&self, t: &FrameThermal) -> Vector12 {
        self.condense.transpose() * self.raw_thermal_load(t)
    }

    /// Global stiffness `T^T K T`.
    pub fn stiffness(&self) -> Matrix12 {
        let t = self.transformation();
        t.transpose() * self.local_stiffness() * t
    }

    /// Global geometric stiffness `T^T C^T K_G C T` of an axial force `p` (N, tension
    /// positive): the consistent (Hermite cubic) `P/L [6/5, L/10, 2L^2/15, -L^2/30]`
    /// terms in both bending planes, no torsional or axial terms. A released end's
    /// rotation is condensed with the elastic stiffness's relation (exact for the end
    /// moments it frees, an approximation for the buckled shape of that one element).
    pub fn geometric_stiffness(&self, p: f64) -> Matrix12 {
        let l = self.length;
        let mut k = Matrix12::zeros();
        put4(&mut k, XY, &geometric_bending(l), p / l, false);
        put4(&mut k, XZ, &geometric_bending(l), p / l, true);
        let c = &self.condense;
        let t = self.transformation();
        t.transpose() * (c.transpose() * k * c) * t
    }

    /// Global mass `T^T M T`.
    pub fn mass(&self, model: MassModel, rotary_inertia: bool) -> Matrix12 {
        let t = self.transformation();
        t.transpose() * self.local_mass(model, rotary_inertia) * t
    }

    /// Global thermal load `T^T f`.
    pub fn thermal_load(&self, t: &FrameThermal) -> Vector12 {
        self.transformation().transpose() * self.local_thermal_load(t)
    }

    /// Local displacements of both ends from the global end displacements `u`, with the
    /// released rotations recovered (`u_r = K_rr^-1 (f_r - K_rc u_c)`).
    pub fn local_displacements(&self, u: &Vector12, t: &FrameThermal) -> Vector12 {
        let ul = self.transformation() * u;
        self.condense * ul + self.krr_inv * self.raw_thermal_load(t)
    }

    /// End forces the nodes exert on the element (local axes) for global end
    /// displacements `u` in the thermal state `t`: `K u_local - f_thermal`. Released
    /// moments come out zero.
    pub fn end_forces(&self, u: &Vector12, t: &FrameThermal) -> Vector12 {
        self.raw_stiffness() * self.local_displacements(u, t) - self.raw_thermal_load(t)
    }
}

/// Local DOFs of bending in the x-y plane `(v_a, rz_a, v_b, rz_b)`.
const XY: [usize; 4] = [1, 5, 7, 11];
/// Local DOFs of bending in the x-z plane `(w_a, ry_a, w_b, ry_b)`; `ry = -w'`.
const XZ: [usize; 4] = [2, 4, 8, 10];

fn bending_stiffness(l: f64) -> [[f64; 4]; 4] {
    let l2 = l * l;
    [
        [12.0, 6.0 * l, -12.0, 6.0 * l],
        [6.0 * l, 4.0 * l2, -6.0 * l, 2.0 * l2],
        [-12.0, -6.0 * l, 12.0, -6.0 * l],
        [6.0 * l, 2.0 * l2, -6.0 * l, 4.0 * l2],
    ]
}

fn geometric_bending(l: f64) -> [[f64; 4]; 4] {
    let l2 = l * l;
    [
        [1.2, 0.1 * l, -1.2, 0.1 * l],
        [0.1 * l, 2.0 * l2 / 15.0, -0.1 * l, -l2 / 30.0],
        [-1.2, -0.1 * l, 1.2, -0.1 * l],
        [0.1 * l, -l2 / 30.0, -0.1 * l, 2.0 * l2 / 15.0],
    ]
}

fn bending_mass(l: f64) -> [[f64; 4]; 4] {
    let l2 = l * l;
    [
        [156.0, 22.0 * l, 54.0, -13.0 * l],
        [22.0 * l, 4.0 * l2, 13.0 * l, -3.0 * l2],
        [54.0, 13.0 * l, 156.0, -22.0 * l],
        [-13.0 * l, -3.0 * l2, -22.0 * l, 4.0 * l2],
    ]
}

fn rotary_mass(l: f64) -> [[f64; 4]; 4] {
    let l2 = l * l;
    [
        [36.0, 3.0 * l, -36.0, 3.0 * l],
        [3.0 * l, 4.0 * l2, -3.0 * l, -l2],
        [-36.0, -3.0 * l, 36.0, -3.0 * l],
        [3.0 * l, -l2, -3.0 * l, 4.0 * l2],
    ]
}

/// Add `scale * block` at DOFs `idx`; `flip` applies the x-z plane's sign change of the
/// rotations (`S block S`, `S = diag(1, -1, 1, -1)`).
fn put4(m: &mut Matrix12, idx: [usize; 4], block: &[[f64; 4]; 4], scale: f64, flip: bool) {
    let s = if flip {
        [1.0, -1.0, 1.0, -1.0]
    } else {
        [1.0; 4]
    };
    for i in 0..4 {
        for j in 0..4 {
            m[(idx[i], idx[j])] += scale * s[i] * s[j] * block[i][j];
        }
    }
}

/// Add the two-node spring `k [1 -1; -1 1]` at DOFs `idx`.
fn put2(m: &mut Matrix12, idx: [usize; 2], k: f64) {
    put_pair(m, idx, k, -k);
}

/// Add `[d o; o d]` at DOFs `idx`.
fn put_pair(m: &mut Matrix12, idx: [usize; 2], d: f64, o: f64) {
    m[(idx[0], idx[0])] += d;
    m[(idx[1], idx[1])] += d;
    m[(idx[0], idx[1])] += o;
    m[(idx[1], idx[0])] += o;
}
