//! Parametric box trusses: square batten frames, longerons, side-face diagonals.

use crate::fe::{self, StaticsOptions, ThermalLoad};
use crate::structure::{Boundary, FixedDofs, ThermalProps};

use super::layout::{
    ElementKind, FrictionLimits, LayoutElement, LayoutJoint, LayoutNode, LayoutSupport,
    MemberProps, SeatSpec, TrussLayout,
};
use super::{key_values, GenerateError};

/// Side-face diagonals.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Diagonals {
    /// One diagonal per side face and bay.
    Single,
    /// Two crossing diagonals per side face and bay (`x`).
    Crossing,
}

/// Diagonals in the batten frames (a pin-jointed square frame is a mechanism).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameDiagonals {
    /// None.
    None,
    /// In the two end frames.
    Ends,
    /// In every frame.
    All,
}

/// Boundary of a box truss.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BoxBoundary {
    /// The four base-frame nodes fixed.
    Cantilever,
    /// Free-free.
    Free,
    /// Springs at the nodes of both end frames, sized for this bounce frequency, Hz.
    Suspended {
        /// Target rigid-body (bounce) frequency, Hz.
        frequency_hz: f64,
    },
}

/// Scale the cable pretension so that a statics at T_ref gives this preload.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PreloadTarget {
    /// Use the pretension as given.
    None,
    /// Largest longeron compression, N.
    LongeronCompression(f64),
    /// Mean cable tension, N.
    CableTension(f64),
}

/// A friction joint inserted at one end of a member: the member's end node is split into
/// the fitting (pin) and a coincident slider node carrying the member.
#[derive(Clone, Debug, PartialEq)]
pub struct FrictionJointSpec {
    /// Joint name.
    pub name: String,
    /// The member whose end slips.
    pub member: String,
    /// Which end: false = a (first), true = b.
    pub end_b: bool,
    /// Slip axis: None = along the member, else a world axis.
    pub axis: Option<[f64; 3]>,
    /// Friction limits.
    pub limits: FrictionLimits,
    /// Tangential stiffness, N/m.
    pub tangential_stiffness: Option<f64>,
    /// A seat (slips in rotation about `axis` or, a ball, about any axis) instead of an
    /// axial slider; `limits` are then unused.
    pub seat: Option<SeatSpec>,
}

impl FrictionJointSpec {
    /// Parse `member=NAME,end=a|b,fs=N,fk=RATIO[,name=..][,axis=member|x|y|z]
    /// [,mu_s=..,mu_k=..,normal=N,interfaces=n][,kt=N/m]`.
    pub fn parse(spec: &str) -> Result<Self, GenerateError> {
        let bad = |m: String| GenerateError::BadSpec {
            spec: spec.to_string(),
            message: m,
        };
        let mut member = None;
        let mut name = None;
        let mut end_b = true;
        let mut axis = None;
        let mut nums = std::collections::BTreeMap::new();
        for (k, v) in key_values(spec)? {
            match k {
                "member" => member = Some(v.to_string()),
                "name" => name = Some(v.to_string()),
                "end" => {
                    end_b = match v {
                        "a" => false,
                        "b" => true,
                        _ => return Err(bad(format!("end = `{v}`: use a or b"))),
                    }
                }
                "axis" => {
                    axis = match v {
                        "member" => None,
                        "x" => Some([1.0, 0.0, 0.0]),
                        "y" => Some([0.0, 1.0, 0.0]),
                        "z" => Some([0.0, 0.0, 1.0]),
                        _ => return Err(bad(format!("axis = `{v}`: use member, x, y or z"))),
                    }
                }
                "fs" | "fk" | "mu_s" | "mu_k" | "normal" | "interfaces" | "kt" => {
                    let x: f64 = v
                        .parse()
                        .ok()
                        .filter(|x: &f64| x.is_finite())
                        .ok_or_else(|| bad(format!("`{k}` = `{v}` is not a number")))?;
                    nums.insert(k, x);
                }
                other => return Err(bad(format!("unknown key `{other}`"))),
            }
        }
        let member = member.ok_or_else(|| bad("missing member=NAME".into()))?;
        let limits = if let Some(&fs) = nums.get("fs") {
            let fk = *nums
                .get("fk")
                .ok_or_else(|| bad("fs needs fk (the ratio Fk/Fs)".into()))?;
            FrictionLimits::Forces { fs, fk }
        } else {
            let g = |k: &str| {
                nums.get(k)
                    .copied()
                    .ok_or_else(|| bad(format!("missing {k} (or give fs and fk)")))
            };
            FrictionLimits::Coefficients {
                mu_static: g("mu_s")?,
                mu_kinetic: g("mu_k")?,
                normal_load: g("normal")?,
                interfaces: nums.get("interfaces").copied().unwrap_or(1.0).max(1.0) as u32,
            }
        };
        Ok(Self {
            name: name.unwrap_or_else(|| format!("slip_{member}")),
            member,
            end_b,
            axis,
            limits,
            tangential_stiffness: nums.get("kt").copied(),
            seat: None,
        })
    }
}

/// Parameters of a box truss.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxTrussParams {
    /// Name.
    pub name: String,
    /// Number of bays (>= 1).
    pub bays: usize,
    /// Frame width (square), m.
    pub width: f64,
    /// Bay length, m.
    pub bay_length: f64,
    /// Longerons.
    pub longeron: MemberProps,
    /// Battens (and frame diagonals).
    pub batten: MemberProps,
    /// Side-face diagonals.
    pub diagonal: MemberProps,
    /// Single or crossing diagonals.
    pub diagonals: Diagonals,
    /// Diagonals are tension-only cables.
    pub diagonal_cables: bool,
    /// Frame diagonals.
    pub frame_diagonals: FrameDiagonals,
    /// Cable pretension, N.
    pub pretension: f64,
    /// Scale the pretension to a preload target.
    pub preload: PreloadTarget,
    /// Fitting mass per node, kg.
    pub fitting_mass: f64,
    /// Fitting thermal slots.
    pub fitting_thermal: ThermalProps,
    /// Boundary.
    pub boundary: BoxBoundary,
    /// Friction joints.
    pub friction_joints: Vec<FrictionJointSpec>,
    /// T_ref, K.
    pub t_ref: f64,
}

impl BoxTrussParams {
    /// Defaults: 4 bays of 1 m x 1 m aluminium tubes, single strut diagonals, ends braced,
    /// cantilevered.
    pub fn new(name: impl Into<String>) -> Self {
        let al = MemberProps {
            youngs_modulus: 70e9,
            area: Some(1e-4),
            cte: 23e-6,
            density: 2700.0,
            ..Default::default()
        };
        Self {
            name: name.into(),
            bays: 4,
            width: 1.0,
            bay_length: 1.0,
            longeron: al.clone(),
            batten: al.clone(),
            diagonal: al,
            diagonals: Diagonals::Single,
            diagonal_cables: false,
            frame_diagonals: FrameDiagonals::Ends,
            pretension: 0.0,
            preload: PreloadTarget::None,
            fitting_mass: 0.0,
            fitting_thermal: ThermalProps::default(),
            boundary: BoxBoundary::Cantilever,
            friction_joints: Vec::new(),
            t_ref: 293.15,
        }
    }
}

/// Corner offsets (y, z) in units of the width; corner 0 of frame 0 is the origin (the URDF root).
const CORNERS: [[f64; 2]; 4] = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];

/// Build the layout of a box truss. Nodes `f{frame}_c{corner}`; members
/// `longeron_b{bay}_c{corner}`, `batten_f{frame}_s{side}`, `diagonal_b{bay}_s{side}[_p|_m]`,
/// `frame_diagonal_f{frame}`.
pub fn box_truss(p: &BoxTrussParams) -> Result<TrussLayout, GenerateError> {
    check_params(p)?;
    let mut nodes = frame_nodes(p);
    let id = |f: usize, c: usize| 4 * f + (c % 4);
    let mut elements = members(p);
    let joints = split_for_joints(p, &mut nodes, &mut elements)?;
    // Members run from the lower to the higher node index (as the loader reads them).
    for e in elements.iter_mut() {
        if e.a > e.b {
            std::mem::swap(&mut e.a, &mut e.b);
        }
    }
    let mut supports = Vec::new();
    let boundary = match p.boundary {
        BoxBoundary::Cantilever => {
            for c in 0..4 {
                supports.push(LayoutSupport {
                    node: id(0, c),
                    fixed: FixedDofs::ALL,
                    springs: [0.0; 3],
                    // The host clamps the base fittings: their rotations matter only where
                    // a frame longeron holds them.
                    fix_rotation: if p.longeron.frame.is_some() {
                        FixedDofs::ALL
                    } else {
                        FixedDofs::NONE
                    },
                });
            }
            Boundary::Supported
        }
        BoxBoundary::Free => Boundary::Free,
        BoxBoundary::Suspended { frequency_hz } => {
            in_range(
                "suspension frequency",
                frequency_hz,
                frequency_hz > 0.0,
                "(0, inf) Hz",
            )?;
            // Filled in below once the mass is known.
            Boundary::Supported
        }
    };
    let mut layout = TrussLayout {
        name: p.name.clone(),
        t_ref: p.t_ref,
        boundary,
        nodes,
        elements,
        joints,
        supports,
        notes: Vec::new(),
        group_notes: Vec::new(),
        item_notes: Vec::new(),
    };
    if let BoxBoundary::Suspended { frequency_hz } = p.boundary {
        let mass = layout.to_structure_unchecked_mass();
        let w = 2.0 * std::f64::consts::PI * frequency_hz;
        let k = mass * w * w / 8.0;
        for f in [0, p.bays] {
            for c in 0..4 {
                layout.supports.push(LayoutSupport {
                    node: id(f, c),
                    fixed: FixedDofs::NONE,
                    springs: [k, k, k],
                    fix_rotation: FixedDofs::NONE,
                });
            }
        }
        layout.notes.push(format!(
            "Suspension: springs of {} N/m per direction at the 8 end-frame nodes give {} Hz rigid-body modes for the {} kg truss.",
            super::layout::fmt_num(k),
            frequency_hz,
            super::layout::fmt_num(mass)
        ));
    }
    scale_preload(&mut layout, p.preload)?;
    Ok(layout)
}

/// `Ok` when `ok` holds for the finite value `v`, else the parameter's range error.
fn in_range(name: &str, v: f64, ok: bool, range: &'static str) -> Result<(), GenerateError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(GenerateError::OutOfRange {
            parameter: name.to_string(),
            value: v,
            range,
        })
    }
}

/// The ranges of a box truss's scalar parameters.
fn check_params(p: &BoxTrussParams) -> Result<(), GenerateError> {
    in_range("bays", p.bays as f64, p.bays >= 1, "[1, inf)")?;
    in_range("width", p.width, p.width > 0.0, "(0, inf) m")?;
    in_range("bay_length", p.bay_length, p.bay_length > 0.0, "(0, inf) m")?;
    in_range(
        "pretension",
        p.pretension,
        p.pretension >= 0.0,
        "[0, inf) N",
    )?;
    in_range(
        "fitting_mass",
        p.fitting_mass,
        p.fitting_mass >= 0.0,
        "[0, inf) kg",
    )?;
    Ok(())
}

/// The corner fittings of every frame, `f{frame}_c{corner}`.
fn frame_nodes(p: &BoxTrussParams) -> Vec<LayoutNode> {
    let mut nodes = Vec::new();
    for f in 0..=p.bays {
        for (c, yz) in CORNERS.iter().enumerate() {
            nodes.push(LayoutNode {
                name: format!("f{f}_c{c}"),
                position: [f as f64 * p.bay_length, yz[0] * p.width, yz[1] * p.width],
                mass: p.fitting_mass,
                group: Some("fitting".into()),
                thermal: p.fitting_thermal.clone(),
            });
        }
    }
    nodes
}

/// Battens, frame diagonals, longerons and side-face diagonals, in that order per frame
/// and bay.
fn members(p: &BoxTrussParams) -> Vec<LayoutElement> {
    let id = |f: usize, c: usize| 4 * f + (c % 4);
    let mut elements = Vec::new();
    let cable = ElementKind::Cable {
        pretension: p.pretension,
    };
    let diag_kind = if p.diagonal_cables {
        cable
    } else {
        ElementKind::Member
    };
    let mut push =
        |name: String, a: usize, b: usize, group: &str, props: &MemberProps, kind: ElementKind| {
            elements.push(LayoutElement {
                name,
                a,
                b,
                group: group.to_string(),
                props: props.clone(),
                kind,
            })
        };
    for f in 0..=p.bays {
        for s in 0..4 {
            push(
                format!("batten_f{f}_s{s}"),
                id(f, s),
                id(f, s + 1),
                "batten",
                &p.batten,
                ElementKind::Member,
            );
        }
        let braced = match p.frame_diagonals {
            FrameDiagonals::None => false,
            FrameDiagonals::Ends => f == 0 || f == p.bays,
            FrameDiagonals::All => true,
        };
        if braced {
            push(
                format!("frame_diagonal_f{f}"),
                id(f, 0),
                id(f, 2),
                "batten",
                &p.batten,
                ElementKind::Member,
            );
        }
    }
    for b in 0..p.bays {
        for c in 0..4 {
            push(
                format!("longeron_b{b}_c{c}"),
                id(b, c),
                id(b + 1, c),
                "longeron",
                &p.longeron,
                ElementKind::Member,
            );
        }
        for s in 0..4 {
            match p.diagonals {
                Diagonals::Single => {
                    let (a, bb) = if (b + s) % 2 == 0 {
                        (id(b, s), id(b + 1, s + 1))
                    } else {
                        (id(b, s + 1), id(b + 1, s))
                    };
                    push(
                        format!("diagonal_b{b}_s{s}"),
                        a,
                        bb,
                        "diagonal",
                        &p.diagonal,
                        diag_kind,
                    );
                }
                Diagonals::Crossing => {
                    push(
                        format!("diagonal_b{b}_s{s}_p"),
                        id(b, s),
                        id(b + 1, s + 1),
                        "diagonal",
                        &p.diagonal,
                        diag_kind,
                    );
                    push(
                        format!("diagonal_b{b}_s{s}_m"),
                        id(b, s + 1),
                        id(b + 1, s),
                        "diagonal",
                        &p.diagonal,
                        diag_kind,
                    );
                }
            }
        }
    }
    elements
}

/// Insert each friction joint: split the member's end node into the fitting (pin) and a
/// coincident slider node carrying the member.
fn split_for_joints(
    p: &BoxTrussParams,
    nodes: &mut Vec<LayoutNode>,
    elements: &mut [LayoutElement],
) -> Result<Vec<LayoutJoint>, GenerateError> {
    let mut joints = Vec::new();
    for fj in &p.friction_joints {
        let ei = elements
            .iter()
            .position(|e| e.name == fj.member)
            .ok_or_else(|| GenerateError::BadSpec {
                spec: fj.member.clone(),
                message: "no member of that name in the truss".into(),
            })?;
        let e = elements[ei].clone();
        let pin = if fj.end_b { e.b } else { e.a };
        let other = if fj.end_b { e.a } else { e.b };
        let axis = match fj.axis {
            Some(a) => a,
            None => {
                let (pa, pb) = (nodes[other].position, nodes[pin].position);
                let d = [pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]];
                let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                [d[0] / n, d[1] / n, d[2] / n]
            }
        };
        let slider = nodes.len();
        nodes.push(LayoutNode {
            name: format!("{}_{}", nodes[pin].name, fj.name),
            position: nodes[pin].position,
            mass: 0.0,
            group: None,
            thermal: ThermalProps::default(),
        });
        if fj.end_b {
            elements[ei].b = slider;
        } else {
            elements[ei].a = slider;
        }
        joints.push(LayoutJoint {
            name: fj.name.clone(),
            pin,
            slider,
            axis,
            limits: fj.limits,
            tangential_stiffness: fj.tangential_stiffness,
            initial_offset: 0.0,
            seat: fj.seat,
        });
    }
    Ok(joints)
}

impl TrussLayout {
    fn to_structure_unchecked_mass(&self) -> f64 {
        let nodes: f64 = self.nodes.iter().map(|n| n.mass).sum();
        let el: f64 = self
            .elements
            .iter()
            .map(|e| {
                let (a, b) = (self.nodes[e.a].position, self.nodes[e.b].position);
                let l =
                    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
                e.props.density * e.props.area() * l
            })
            .sum();
        nodes + el
    }
}

/// Scale every cable's pretension (linear response) to reach a preload target.
pub(crate) fn scale_preload(
    layout: &mut TrussLayout,
    target: PreloadTarget,
) -> Result<(), GenerateError> {
    let value = match target {
        PreloadTarget::None => return Ok(()),
        PreloadTarget::LongeronCompression(v) | PreloadTarget::CableTension(v) => v,
    };
    if !(value > 0.0 && value.is_finite()) {
        return Err(GenerateError::OutOfRange {
            parameter: "preload target".into(),
            value,
            range: "(0, inf) N",
        });
    }
    for e in layout.elements.iter_mut() {
        if let ElementKind::Cable { .. } = e.kind {
            e.kind = ElementKind::Cable { pretension: 1.0 };
        }
    }
    let s = layout.to_structure()?;
    if s.cables().is_empty() {
        return Err(GenerateError::Layout(
            "a preload target needs cables".into(),
        ));
    }
    let r = fe::statics(&s, &ThermalLoad::zero(&s), &StaticsOptions::default())?;
    let per_newton = match target {
        PreloadTarget::LongeronCompression(_) => s
            .members()
            .iter()
            .zip(&r.members)
            .filter(|(m, _)| m.group == "longeron")
            .map(|(_, f)| -f.force)
            .fold(0.0, f64::max),
        _ => r.cables.iter().map(|c| c.tension).sum::<f64>() / r.cables.len() as f64,
    };
    if per_newton.is_nan() || per_newton <= 0.0 {
        return Err(GenerateError::Layout(
            "the cables do not produce the requested preload".into(),
        ));
    }
    let p = value / per_newton;
    for e in layout.elements.iter_mut() {
        if let ElementKind::Cable { .. } = e.kind {
            e.kind = ElementKind::Cable { pretension: p };
        }
    }
    layout.notes.push(format!(
        "Cable pretension {} N (installation force, ends held) scaled so that {} at T_ref.",
        super::layout::fmt_num(p),
        match target {
            PreloadTarget::LongeronCompression(v) =>
                format!("the largest longeron compression is {v} N"),
            PreloadTarget::CableTension(v) => format!("the mean assembled cable tension is {v} N"),
            PreloadTarget::None => String::new(),
        }
    ));
    Ok(())
}
