//! Reduce a friction joint of a truss to the creak element of creak-model.md.
//!
//! For joint j with pin P, slider S and slider load path (the "slipping members", each
//! from a far node F_i to S with unit vector g_i and stiffness k_i = E A / L):
//!
//! * `k2 = sum k_i c_i^2`, `c_i = g_i . e` (e the slip axis): the slipping path's axial
//!   stiffness along the axis;
//! * the interface functional `l(u) = sum a_i g_i . (u_P - u_F_i)`, `a_i = k_i c_i / k2`,
//!   measures the pin's displacement along the axis relative to the slipping path's base;
//!   `k1 = 1 / (l^T K1^-1 l)` is the static condensation of the pin-side structure K1 (the
//!   structure with the slipping path removed, joint stuck) onto it (exactly the spec's
//!   grounded spring when the far end is fixed);
//! * `x1t = l(u_th)` from the thermal solution of the pin side, `x2t = sum a_i alpha_i dT_i
//!   L_i`, `alpha_r = x2t / x1t`;
//! * `m1` = the Rayleigh-Ritz mass of the static slip shape psi = k1 K1^-1 l normalised to
//!   unit interface displacement, `psi^T M1 psi`, so that `omega^2 = k1 / m1` is its Rayleigh
//!   quotient. When the slip shape is a mode this is that mode's modal mass; the pin-side
//!   mode (group) with the largest mass-weighted MAC against the slip shape is reported
//!   with its own interface mass (`m1_mode`). For a cantilever tip it gives the spec's
//!   0.24 m l;
//! * `m2` = the mass matching the slipping path's first axial mode (fixed far end, slider
//!   mass M_s at the tip): `m2 = m_path / beta^2` with `beta tan beta = m_path / M_s`
//!   (`4 m_path / pi^2` for a massless slider);
//! * `x* = Fs / k1`, `kappa = k2/k1`, `fk = Fk/Fs`, `mu = m2/m1`,
//!   `xi1t_cr = (kappa + 1)/(kappa |1 - alpha_r|)`.
//!
//! The attached-structure data are the pin-side modes with their interface participation
//! `(l^T phi)^2 / (phi^T M phi)`: `sum participation / omega^2 = 1 / k1` over all modes.

mod seat;
pub use seat::{reduce_seat, reduce_seat_with_influence, SeatElementParams, SeatInfluence};

use nalgebra::Vector3;

use crate::fe::SkylineMatrix;
use crate::fe::{
    self, ElementMask, FeError, MassModel, Model, StaticsOptions, ThermalLoad, SINGULAR_PIVOT,
};
use crate::structure::{FrictionJoint, FrictionJointId, MemberId, Structure};

/// Relative eigenvalue spread within which modes are grouped as (near-)degenerate: the
/// slip shape is projected on the group's subspace (symmetric trusses have pairs whose
/// eigenvectors an eigensolver may rotate arbitrarily).
pub const NEAR_DEGENERATE: f64 = 1e-3;

/// Options of a reduction.
#[derive(Clone, Debug, PartialEq)]
pub struct ReduceOptions {
    /// Thermal load defining x1t, x2t (default: uniform 1 K).
    pub load: Option<ThermalLoad>,
    /// Number of pin-side modes reported as attached-structure data.
    pub attached_modes: usize,
    /// Mass model.
    pub mass_model: MassModel,
}

impl Default for ReduceOptions {
    fn default() -> Self {
        Self {
            load: None,
            attached_modes: 12,
            mass_model: MassModel::Consistent,
        }
    }
}

/// A pin-side (attached-structure) mode. Degenerate modes share their subspace's
/// participation and MAC equally.
#[derive(Clone, Debug, PartialEq)]
pub struct AttachedMode {
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Interface participation (l^T phi)^2 / (phi^T M phi), 1/kg.
    pub participation: f64,
    /// Modal mass normalised to unit interface displacement, kg (infinite if l^T phi = 0).
    pub interface_mass: f64,
    /// Mass-weighted MAC against the slip shape.
    pub mac: f64,
}

/// The creak-element parameters of one joint.
#[derive(Clone, Debug, PartialEq)]
pub struct CreakElementParams {
    /// The joint.
    pub joint: FrictionJointId,
    /// Pin-side stiffness k1, N/m.
    pub k1: f64,
    /// Slipping-path stiffness k2, N/m.
    pub k2: f64,
    /// kappa = k2 / k1.
    pub kappa: f64,
    /// Free thermal displacement of the pin path, m (for the reduction's load).
    pub x1t: f64,
    /// Free thermal displacement of the slipping path, m.
    pub x2t: f64,
    /// alpha_r = x2t / x1t (NaN when x1t = 0).
    pub alpha_r: f64,
    /// Static limit Fs, N.
    pub fs: f64,
    /// Kinetic limit Fk, N.
    pub fk_force: f64,
    /// fk = Fk / Fs.
    pub fk: f64,
    /// Pin mass m1, kg: Rayleigh-Ritz mass of the static slip shape normalised to unit
    /// interface displacement (equals the closest mode's interface mass when the slip
    /// shape is a mode; for a cantilever tip it is the classic 0.24 m l).
    pub m1: f64,
    /// Interface mass of the pin-side mode (group) closest to the slip shape, kg.
    pub m1_mode: f64,
    /// Slider mass m2, kg.
    pub m2: f64,
    /// mu = m2 / m1.
    pub mu: f64,
    /// omega = sqrt(k1 / m1), rad/s.
    pub omega: f64,
    /// x* = Fs / k1, m.
    pub x_star: f64,
    /// xi1t for the reduction's load: x1t / x*.
    pub xi1t: f64,
    /// Critical thermal displacement of first slip, dimensionless.
    pub xi1t_cr: f64,
    /// Interface force at the reference temperature, N (same sign convention as
    /// `element_force`): what the cable pretension and the joints' initial offsets put on
    /// the stuck joint at T_ref (the full structure's statics under zero thermal load).
    /// The element starts from this pre-stressed state (`CreakModelBuilder::reference_force`).
    pub reference_force: f64,
    /// Load factor (x the reduction's load, >= 0) of first slip from the reference state:
    /// the smallest `lambda` with `|reference_force + lambda element_force| = Fs`
    /// (`xi1t_cr / |xi1t|` for an unstressed element; 0 if the reference force already
    /// reaches Fs; infinite if the load puts no force on the joint). The same number as
    /// `creak statics`' slip factor of the joint.
    pub critical_load_factor: f64,
    /// The same for the reversed load (<= 0).
    pub critical_load_factor_reverse: f64,
    /// Frequency of the chosen pin mode, Hz.
    pub pin_mode_hz: f64,
    /// Its MAC against the slip shape.
    pub pin_mode_mac: f64,
    /// Interface force of the element per unit load: k1 k2/(k1+k2) (x1t - x2t), N.
    pub element_force: f64,
    /// Interface force of the full (stuck) finite-element model per unit load, N.
    pub fe_force: f64,
    /// Pin-side modes (attached-structure data).
    pub attached: Vec<AttachedMode>,
}

/// One member of the slipping path: its far node, its unit vector towards the slider,
/// axial stiffness, direction cosine with the slip axis, free thermal elongation and mass.
struct PathMember {
    far: usize,
    g: Vector3<f64>,
    k: f64,
    c: f64,
    delta: f64,
    mass: f64,
}

/// The slipping path of joint `j`: its members seen from the slider, and their axial
/// stiffness along the slip axis `k2`.
fn slip_path(
    s: &Structure,
    j: &FrictionJoint,
    path: &[MemberId],
    slider_group: &[bool],
    load: &ThermalLoad,
) -> Result<(Vec<PathMember>, f64), FeError> {
    let e = j.axis.into_inner();
    let mut ps = Vec::with_capacity(path.len());
    for &m in path {
        let mm = s.member(m);
        let (far, near) = if slider_group[mm.b.0] {
            (mm.a, mm.b)
        } else {
            (mm.b, mm.a)
        };
        if !slider_group[near.0] {
            return Err(FeError::BadInput {
                parameter: "slipping_members",
                message: format!(
                    "member `{}` does not end at the slider of `{}`",
                    mm.name, j.name
                ),
            });
        }
        let d = s.node(near).position - s.node(far).position;
        let g = d / d.norm();
        ps.push(PathMember {
            far: far.0,
            g,
            k: mm.axial_stiffness(),
            c: g.dot(&e),
            delta: mm.section.cte * load.members[m.0] * mm.length,
            mass: mm.mass(),
        });
    }
    let k2: f64 = ps.iter().map(|p| p.k * p.c * p.c).sum();
    if k2.is_nan() || k2 <= 0.0 {
        return Err(FeError::BadInput {
            parameter: "joint",
            message: format!(
                "the slipping members of `{}` have no axial stiffness along the slip axis (a pin-jointed truss cannot resist transverse slip)",
                j.name
            ),
        });
    }
    Ok((ps, k2))
}

/// The unit slip load on the pin side: each path member's share `k c / k2` of a unit
/// interface force, at the pin and (opposite) at its far node.
fn slip_load(model: &Model<'_>, ps: &[PathMember], pin: usize, k2: f64) -> Vec<f64> {
    let mut l = vec![0.0; model.equations()];
    for p in ps {
        let a = p.k * p.c / k2;
        model.scatter(&mut l, pin, &(p.g * a));
        model.scatter(&mut l, p.far, &(-p.g * a));
    }
    l
}

/// Joint `joint` of `s`, or the error naming its index.
fn joint_of(s: &Structure, joint: FrictionJointId) -> Result<&FrictionJoint, FeError> {
    s.friction_joints()
        .get(joint.0)
        .ok_or_else(|| FeError::BadInput {
            parameter: "joint",
            message: format!("joint index {} does not exist", joint.0),
        })
}

/// The joint a reduction starts from: an axial slider with fixed limits and a
/// slipping path.
fn reducible(
    s: &Structure,
    joint: FrictionJointId,
) -> Result<(&FrictionJoint, Vec<MemberId>), FeError> {
    let j = joint_of(s, joint)?;
    if j.kind.is_rotation() || j.normal_load.is_some() {
        return Err(FeError::BadInput {
            parameter: "joint",
            message: format!(
                "joint `{}` is {}: {}",
                j.name,
                if j.kind.is_rotation() {
                    format!("a {} seat", j.kind.name())
                } else {
                    "an axial joint with load-dependent limits".into()
                },
                if j.kind.is_rotation() {
                    "reduce it to a rotational creak element with `reduce_seat`"
                } else {
                    "the axial creak element needs fixed limits (Fs, Fk)"
                }
            ),
        });
    }
    let path = s.slider_path(joint);
    if path.is_empty() {
        return Err(FeError::BadInput {
            parameter: "joint",
            message: format!(
                "slider `{}` of joint `{}` has no members",
                s.node(j.slider).name,
                j.name
            ),
        });
    }
    Ok((j, path))
}

/// The pin side's element mask: the slipping path and the slider group removed, cables
/// taut or slack as at the reference state; and the joint's interface force at the
/// reference state (pretension and initial offsets, no thermal load).
fn pin_side_mask(
    s: &Structure,
    joint: FrictionJointId,
    path: &[MemberId],
    slider_group: &[bool],
) -> Result<(ElementMask, f64), FeError> {
    let reference = fe::statics(s, &ThermalLoad::zero(s), &StaticsOptions::default())?;
    let reference_force = reference.joints[joint.0].interface_force;
    let mut mask = ElementMask::all(s);
    for c in &reference.cables {
        mask.cables[c.id.0] = !c.slack;
    }
    for &m in path {
        mask.members[m.0] = false;
    }
    for (x, in_group) in slider_group.iter().enumerate() {
        if *in_group {
            mask.node_masses[x] = false;
        }
    }
    Ok((mask, reference_force))
}

/// The load factors `(forward >= 0, reverse <= 0)` at which `|f0 + lambda f1|` reaches
/// `fs`, from the unstressed element's `forward` when `f0 = 0`.
fn slip_load_factors(f0: f64, f1: f64, fs: f64, unstressed: f64) -> (f64, f64) {
    if f0 == 0.0 {
        return (unstressed, -unstressed);
    }
    if f0.abs() >= fs {
        return (0.0, 0.0);
    }
    if f1 == 0.0 {
        return (f64::INFINITY, f64::NEG_INFINITY);
    }
    let (a, b) = ((fs - f0) / f1, (-fs - f0) / f1);
    (a.max(b), a.min(b))
}

/// The pin side's modes against the slip shape.
struct PinModes {
    attached: Vec<AttachedMode>,
    mac: f64,
    interface_mass: f64,
    hz: f64,
}

/// The slip shape `phi_s` (restrained model) in the equations of `model_modes` (the
/// free structure's model without the automatic restraint), node by node.
fn free_slip_shape(
    s: &Structure,
    model: &Model<'_>,
    model_modes: &Model<'_>,
    phi_s: &[f64],
) -> Vec<f64> {
    let zero = vec![Vector3::zeros(); s.nodes().len()];
    let u = model.node_displacements(phi_s, &zero);
    let mut q = vec![0.0; model_modes.equations()];
    for (x, ux) in u.iter().enumerate() {
        if model_modes.master[x] == x {
            for ax in 0..3 {
                if let Some(eq) = model_modes.eq[x][ax] {
                    q[eq] = ux[ax];
                }
            }
        }
    }
    q
}

/// The pin-side modes, each with its participation in the slip load `l_m`, its
/// interface mass and its MAC against the slip shape `phi_s_m`; the best-matching one.
/// (Near-)degenerate modes (symmetric trusses) are taken together: the slip shape is
/// projected on their subspace, so the choice does not depend on the eigensolver's basis.
fn pin_modes(
    model_modes: &Model<'_>,
    k_m: &SkylineMatrix,
    m_m: &SkylineMatrix,
    l_m: &[f64],
    phi_s_m: &[f64],
    free: bool,
    opts: &ReduceOptions,
) -> Result<PinModes, FeError> {
    let count = opts.attached_modes.max(6);
    let (pairs, _) = fe::modes::eigenpairs(model_modes, k_m, m_m, count, free, 600)?;
    let m_phi_s = m_m.mul_vec(phi_s_m);
    let s_norm: f64 = phi_s_m.iter().zip(&m_phi_s).map(|(a, b)| a * b).sum();
    let fmax = pairs.iter().map(|p| p.0.max(0.0)).fold(0.0, f64::max);
    let mut attached = Vec::new();
    let mut best: Option<(f64, f64, f64)> = None; // (mac, interface mass, hz)
    let mut i = 0;
    while i < pairs.len() {
        let mut jn = i + 1;
        while jn < pairs.len()
            && (pairs[jn].0 - pairs[i].0).abs() <= NEAR_DEGENERATE * pairs[i].0.abs().max(1e-300)
        {
            jn += 1;
        }
        let (lambda, _) = &pairs[i];
        let hz = lambda.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
        if free && *lambda < 1e-8 * fmax {
            i = jn;
            continue; // rigid-body modes
        }
        let mut lq2 = 0.0;
        let mut mac = 0.0;
        for (_, q) in &pairs[i..jn] {
            let lq: f64 = l_m.iter().zip(q).map(|(a, b)| a * b).sum();
            let proj: f64 = q.iter().zip(&m_phi_s).map(|(a, b)| a * b).sum();
            lq2 += lq * lq;
            mac += proj * proj / s_norm; // q is mass-normalised
        }
        let im = if lq2 > 0.0 { 1.0 / lq2 } else { f64::INFINITY };
        for _ in i..jn {
            attached.push(AttachedMode {
                frequency_hz: hz,
                participation: lq2 / (jn - i) as f64,
                interface_mass: im * (jn - i) as f64,
                mac: mac / (jn - i) as f64,
            });
        }
        if best.is_none_or(|b| mac > b.0) {
            best = Some((mac, im, hz));
        }
        i = jn;
    }
    attached.truncate(opts.attached_modes);
    let (mac, interface_mass, hz) =
        best.ok_or_else(|| FeError::Eigen("no pin-side mode found".into()))?;
    Ok(PinModes {
        attached,
        mac,
        interface_mass,
        hz,
    })
}

/// The slider's mass from the slipping path's first axial mode (the path's mass
/// `m_path` with the slider group's tip mass).
fn slider_mass(s: &Structure, ps: &[PathMember], slider_group: &[bool]) -> f64 {
    let m_path: f64 = ps.iter().map(|p| p.mass).sum();
    let tip: f64 = (0..s.nodes().len())
        .filter(|&x| slider_group[x])
        .map(|x| s.nodes()[x].mass)
        .sum();
    if tip > 0.0 {
        m_path / first_root(m_path / tip).powi(2) + 0.0
    } else {
        4.0 * m_path / std::f64::consts::PI.powi(2)
    }
}

/// Reduce joint `joint` of `s` to creak-element parameters.
pub fn reduce(
    s: &Structure,
    joint: FrictionJointId,
    opts: &ReduceOptions,
) -> Result<CreakElementParams, FeError> {
    let (j, path) = reducible(s, joint)?;
    let load = opts
        .load
        .clone()
        .unwrap_or_else(|| ThermalLoad::uniform(s, 1.0));
    let model = Model::new(s, true)?;
    let slider_group: Vec<bool> = (0..s.nodes().len())
        .map(|x| model.chain[x].contains(&joint.0))
        .collect();
    let (ps, k2) = slip_path(s, j, &path, &slider_group, &load)?;
    // Pin side: the slipping path removed; cables as at the reference state.
    let (mask, reference_force) = pin_side_mask(s, joint, &path, &slider_group)?;
    let l = slip_load(&model, &ps, j.pin.0, k2);
    let kmat = model.stiffness(&mask);
    let chol = kmat
        .cholesky(SINGULAR_PIVOT)
        .map_err(|err| FeError::Structure(fe::describe_mechanism(&model, &kmat, err.equation)))?;
    let phi_s = chol.solve(&l);
    let flex: f64 = l.iter().zip(&phi_s).map(|(a, b)| a * b).sum();
    if !(flex > 0.0 && flex.is_finite()) {
        return Err(FeError::BadInput {
            parameter: "joint",
            message: format!(
                "the pin side of `{}` does not move along the slip axis (pin `{}` and the structure it holds are fully restrained: k1 is infinite); free a DOF of the pin side along the axis",
                j.name,
                s.node(j.pin).name
            ),
        });
    }
    let k1 = 1.0 / flex;
    // Thermal displacement of the pin side.
    let pin_side = StaticsOptions {
        no_pretension: true,
        removed_members: path.clone(),
        slip_offsets: Some(vec![0.0; s.friction_joints().len()]),
        taut_cables: Some(mask.cables.clone()),
        ..Default::default()
    };
    let th = fe::statics(s, &load, &pin_side)?;
    let mut x1t = 0.0;
    for p in &ps {
        let a = p.k * p.c / k2;
        x1t += a * p
            .g
            .dot(&(th.thermal_displacements[j.pin.0] - th.thermal_displacements[p.far]));
    }
    let x2t: f64 = ps.iter().map(|p| p.k * p.c / k2 * p.delta).sum();
    let alpha_r = if x1t != 0.0 { x2t / x1t } else { f64::NAN };
    // Pin-side modes (free structures: without the automatic restraint).
    let mmat = model.mass(&mask, opts.mass_model);
    let free = s.boundary() == crate::structure::Boundary::Free;
    let model_modes = Model::new(s, false)?;
    let modes = if free {
        let km = model_modes.stiffness(&mask);
        let mm = model_modes.mass(&mask, opts.mass_model);
        let lm = slip_load(&model_modes, &ps, j.pin.0, k2);
        let q = free_slip_shape(s, &model, &model_modes, &phi_s);
        pin_modes(&model_modes, &km, &mm, &lm, &q, free, opts)?
    } else {
        pin_modes(&model_modes, &kmat, &mmat, &l, &phi_s, free, opts)?
    };
    // Rayleigh-Ritz on the static slip shape psi = k1 K1^-1 l (l^T psi = 1, psi^T K psi = k1).
    let m_phi = mmat.mul_vec(&phi_s);
    let m1: f64 = k1 * k1 * phi_s.iter().zip(&m_phi).map(|(a, b)| a * b).sum::<f64>();
    let m2 = slider_mass(s, &ps, &slider_group);
    let fs = j.static_force;
    let x_star = fs / k1;
    let kappa = k2 / k1;
    let xi1t = x1t / x_star;
    let xi1t_cr = (kappa + 1.0) / (kappa * (1.0 - alpha_r).abs());
    let element_force = k1 * k2 / (k1 + k2) * (x1t - x2t);
    let (critical_load_factor, critical_load_factor_reverse) =
        slip_load_factors(reference_force, element_force, fs, xi1t_cr / xi1t.abs());
    // Full structure, stuck: FE interface force per unit load (pretension excluded).
    let full = fe::statics(
        s,
        &load,
        &StaticsOptions {
            no_pretension: true,
            slip_offsets: Some(vec![0.0; s.friction_joints().len()]),
            taut_cables: Some(mask.cables.clone()),
            ..Default::default()
        },
    )?;
    Ok(CreakElementParams {
        joint,
        k1,
        k2,
        kappa,
        x1t,
        x2t,
        alpha_r,
        fs,
        fk_force: j.kinetic_force,
        fk: j.friction_ratio(),
        m1,
        m1_mode: modes.interface_mass,
        m2,
        mu: m2 / m1,
        omega: (k1 / m1).sqrt(),
        x_star,
        xi1t,
        xi1t_cr,
        reference_force,
        critical_load_factor,
        critical_load_factor_reverse,
        pin_mode_hz: modes.hz,
        pin_mode_mac: modes.mac,
        element_force,
        fe_force: full.joints[joint.0].thermal_interface_force,
        attached: modes.attached,
    })
}

/// The root beta in (0, pi/2) of beta tan(beta) = r (r > 0), by bisection.
fn first_root(r: f64) -> f64 {
    let (mut lo, mut hi) = (0.0_f64, std::f64::consts::FRAC_PI_2);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid * mid.tan() < r {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}
