//! The immutable creak model: element, friction law, optional structure and loads.

use nalgebra::{DMatrix, DVector};

use crate::friction::{Coulomb, FrictionInput, FrictionLaw, Presliding};
use crate::load::LoadProfile;

use super::element::{CreakElement, ElementKind};
use super::error::{finite, positive, RomError};
use super::modal::NI;
use super::structure::{Coupling, Structure};
use super::system::{FullSystem, Lin, PhaseKind, PhaseSystem};

/// The slider's free thermal displacement `x2t(t)`.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SliderLoad {
    /// `x2t = alpha_r * x1t`.
    Ratio(f64),
    /// An explicit history.
    Profile(LoadProfile),
}

/// A creak model (immutable; runs keep their state in a
/// [`RomSimulator`](super::RomSimulator)).
#[derive(Debug, Clone)]
pub struct CreakModel {
    element: CreakElement,
    law: Box<dyn FrictionLaw>,
    structure: Option<(Structure, Coupling)>,
    x1t: LoadProfile,
    x2t: SliderLoad,
    reference_force: f64,
    x1_reference: f64,
    pub(crate) compiled: Compiled,
}

#[derive(Debug, Clone)]
pub(crate) struct Compiled {
    pub full: FullSystem,
    pub stick: PhaseSystem,
    pub slip: PhaseSystem,
}

/// Builder of a [`CreakModel`].
#[derive(Debug, Clone)]
pub struct CreakModelBuilder {
    element: CreakElement,
    law: Option<Box<dyn FrictionLaw>>,
    fs_fk: Option<(f64, f64)>,
    structure: Option<(Structure, Coupling)>,
    x1t: LoadProfile,
    x2t: SliderLoad,
    reference_force: f64,
}

impl CreakModelBuilder {
    /// Start from an element; the default load is zero, `x2t = 0`.
    pub fn new(element: CreakElement) -> Self {
        Self {
            element,
            law: None,
            fs_fk: None,
            structure: None,
            x1t: LoadProfile::ramp(0.0, 0.0),
            x2t: SliderLoad::Ratio(0.0),
            reference_force: 0.0,
        }
    }

    /// Coulomb friction with static limit `fs` (N) and kinetic limit `fk` (N).
    #[must_use]
    pub fn coulomb(mut self, fs: f64, fk: f64) -> Self {
        self.fs_fk = Some((fs, fk));
        self.law = None;
        self
    }

    /// Any friction law: a rigid one (Coulomb-type, slip force constant between events)
    /// runs exactly, a compliant one (presliding) by the stepped integrator.
    #[must_use]
    pub fn friction(mut self, law: Box<dyn FrictionLaw>) -> Self {
        self.law = Some(law);
        self.fs_fk = None;
        self
    }

    /// Attach a structure to the pin through a coupling spring/damper.
    #[must_use]
    pub fn structure(mut self, structure: Structure, coupling: Coupling) -> Self {
        self.structure = Some((structure, coupling));
        self
    }

    /// The pin's free thermal displacement `x1t(t)` (m).
    #[must_use]
    pub fn x1t(mut self, load: LoadProfile) -> Self {
        self.x1t = load;
        self
    }

    /// `x2t = alpha_r x1t`.
    #[must_use]
    pub fn alpha_r(mut self, alpha_r: f64) -> Self {
        self.x2t = SliderLoad::Ratio(alpha_r);
        self
    }

    /// An explicit slider history `x2t(t)` (m).
    #[must_use]
    pub fn x2t(mut self, load: LoadProfile) -> Self {
        self.x2t = SliderLoad::Profile(load);
        self
    }

    /// The interface force at zero thermal load (N, the element's sign convention
    /// `F = k1 k2/(k1+k2) (x1t - x2t - dx)`): the pre-stressed reference state of a joint
    /// in a structure (cable pretension, initial offsets). It enters as a constant offset
    /// of the pin's free position, `F0 / g` with `g` the stuck force per unit `x1t`, so a
    /// run starts stuck with `dx = 0` carrying `F0` (a compliant law on its virgin curve).
    /// Samples and events report `x1t` without it. Default 0.
    #[must_use]
    pub fn reference_force(mut self, force: f64) -> Self {
        self.reference_force = force;
        self
    }

    /// Validate and compile.
    pub fn build(self) -> Result<CreakModel, RomError> {
        let law = match (self.law, self.fs_fk) {
            (Some(l), _) => l,
            (None, Some((fs, fk))) => Box::new(Coulomb::new(fs, fk)?),
            (None, None) => {
                return Err(RomError::Invalid {
                    message: "no friction law: call .coulomb(fs, fk) or .friction(law)".into(),
                })
            }
        };
        positive("Fs (static friction limit)", law.static_limit())?;
        positive("Fk (kinetic friction limit)", law.kinetic_limit())?;
        if let SliderLoad::Ratio(a) = self.x2t {
            finite("alpha_r", a)?;
        }
        let full = assemble(&self.element, self.structure.as_ref())?;
        let stick = PhaseSystem::build(&full, PhaseKind::Stick, None)?;
        let slip = PhaseSystem::build(&full, PhaseKind::Slip, Some(&stick.force))?;
        finite("reference force", self.reference_force)?;
        let x1_reference = if self.reference_force == 0.0 {
            0.0
        } else {
            reference_offset(self.reference_force, &stick, law.as_ref())?
        };
        Ok(CreakModel {
            element: self.element,
            law,
            structure: self.structure,
            x1t: self.x1t,
            x2t: self.x2t,
            reference_force: self.reference_force,
            x1_reference,
            compiled: Compiled { full, stick, slip },
        })
    }
}

/// The offset of the pin's free position that makes the joint carry `f0` in static
/// equilibrium at zero thermal load: `F = g x1 + c dx` stuck (`g` per unit pin
/// displacement, `c` per unit offset: `k1 k2 / (k1 + k2)` and its negative for the bare
/// element), with `dx` the law's presliding displacement at `f0` on its virgin curve
/// (zero for a rigid law).
fn reference_offset(f0: f64, stick: &PhaseSystem, law: &dyn FrictionLaw) -> Result<f64, RomError> {
    let static_force = |input: usize| {
        let mut w = [[0.0; NI]; 3];
        w[0][input] = 1.0;
        let z = stick.equilibrium(&w[0]);
        stick.force.eval(&z, &w)[0]
    };
    let (g, c) = (static_force(0), static_force(2));
    let u = match law.presliding() {
        Presliding::Rigid => 0.0,
        Presliding::Compliant { stiffness } => virgin_slip(law, f0, stiffness)?,
    };
    Ok((f0 - c * u) / g)
}

/// The slip at which a compliant law, loaded from its committed (virgin) state, carries
/// `f0`: bracketed from `f0 / k0` by doubling, then bisected.
fn virgin_slip(law: &dyn FrictionLaw, f0: f64, k0: f64) -> Result<f64, RomError> {
    if f0.abs() >= law.static_limit() {
        return Err(RomError::Invalid {
            message: format!(
                "the reference force {f0} N reaches the static limit {} N: the joint slips at the reference state",
                law.static_limit()
            ),
        });
    }
    let mut l = law.boxed_clone();
    let mut force = |u: f64| {
        let o = l.trial(&FrictionInput::displacement(u, 0.0, 0.0));
        l.revert_to_last_commit();
        o.force
    };
    let (target, sign) = (f0.abs(), f0.signum());
    let mut hi = target / k0;
    let mut n = 0;
    while sign * force(sign * hi) < target {
        hi *= 2.0;
        n += 1;
        if n > 200 {
            return Err(RomError::Invalid {
                message: format!("the friction law does not reach the reference force {f0} N"),
            });
        }
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if sign * force(sign * mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(sign * 0.5 * (lo + hi))
}

fn assemble(
    el: &CreakElement,
    structure: Option<&(Structure, Coupling)>,
) -> Result<FullSystem, RomError> {
    let ns = structure.map_or(0, |(s, _)| s.dofs());
    let n = 2 + ns;
    let mut m = DMatrix::zeros(n, n);
    let mut c = DMatrix::zeros(n, n);
    let mut k = DMatrix::zeros(n, n);
    m[(0, 0)] = el.m1;
    m[(1, 1)] = el.m2;
    c[(0, 0)] = el.c1;
    c[(1, 1)] = el.c2;
    k[(0, 0)] = el.k1;
    k[(1, 1)] = el.k2;
    let mut attach = None;
    if let Some((s, cp)) = structure {
        if el.kind == ElementKind::Static && cp.damping > 0.0 {
            return Err(RomError::Invalid {
                message: "a static (massless) element cannot be coupled through a damper; \
                          put the structure's damping to ground instead"
                    .into(),
            });
        }
        m.view_mut((2, 2), (ns, ns)).copy_from(&s.mass);
        c.view_mut((2, 2), (ns, ns)).copy_from(&s.damping);
        k.view_mut((2, 2), (ns, ns)).copy_from(&s.stiffness);
        // Coupling between x1 and a . q.
        let mut row = DVector::zeros(n);
        row[0] = 1.0;
        for j in 0..ns {
            row[2 + j] = -s.attach[j];
        }
        k += &row * row.transpose() * cp.stiffness;
        c += &row * row.transpose() * cp.damping;
        let mut a = DVector::zeros(n);
        for j in 0..ns {
            a[2 + j] = s.attach[j];
        }
        attach = Some(a);
    }
    let mut e = DMatrix::zeros(n, NI);
    e[(0, 0)] = el.k1;
    e[(1, 1)] = el.k2;
    e[(0, 3)] = -1.0;
    e[(1, 3)] = 1.0;
    Ok(FullSystem {
        m,
        c,
        k,
        e,
        k1: el.k1,
        k2: el.k2,
        m1: el.m1,
        m2: el.m2,
        massless: el.kind == ElementKind::Static,
        attach,
    })
}

impl CreakModel {
    /// A builder.
    pub fn builder(element: CreakElement) -> CreakModelBuilder {
        CreakModelBuilder::new(element)
    }

    /// The element.
    pub fn element(&self) -> &CreakElement {
        &self.element
    }

    /// The friction law (its committed state is the initial state of every run).
    pub fn friction(&self) -> &dyn FrictionLaw {
        self.law.as_ref()
    }

    /// The attached structure, if any.
    pub fn structure(&self) -> Option<&(Structure, Coupling)> {
        self.structure.as_ref()
    }

    /// The pin's thermal history.
    pub fn x1t(&self) -> &LoadProfile {
        &self.x1t
    }

    /// The slider's thermal history.
    pub fn x2t(&self) -> &SliderLoad {
        &self.x2t
    }

    /// The interface force at zero thermal load (N; see
    /// [`CreakModelBuilder::reference_force`]).
    pub fn reference_force(&self) -> f64 {
        self.reference_force
    }

    /// The constant offset of the pin's free position that carries the reference force
    /// (m; 0 without one).
    pub fn x1_reference(&self) -> f64 {
        self.x1_reference
    }

    pub(crate) fn law_clone(&self) -> Box<dyn FrictionLaw> {
        self.law.clone()
    }

    /// The same model with another pin load.
    pub fn with_x1t(&self, load: LoadProfile) -> Self {
        let mut m = self.clone();
        m.x1t = load;
        m
    }

    /// Largest natural frequency of the stuck and slipping systems (rad/s), zero for a
    /// static element alone.
    pub fn omega_max(&self) -> f64 {
        self.compiled
            .stick
            .modal
            .omega_max
            .max(self.compiled.slip.modal.omega_max)
    }

    /// Derivative of the stuck interface force with respect to the offset `dx` (N/m).
    pub(crate) fn stick_dforce_ddx(&self) -> f64 {
        let f: &Lin = &self.compiled.stick.force;
        f.w[0][(0, 2)]
    }
}
