//! The shipped reference structures built from the box-truss generator (reference-
//! structures.md C, D, E). Every assumed value is noted in the written file.

use crate::fe::{self, ModeOptions};
use crate::structure::{FixedDofs, SlipKind, ThermalProps};

use super::box_truss::{
    box_truss, BoxBoundary, BoxTrussParams, Diagonals, FrameDiagonals, FrictionJointSpec,
    PreloadTarget,
};
use super::joint_class::{ClassJoints, JointClass};
use super::layout::{
    ElementKind, FrictionLimits, LayoutElement, LayoutFrame, LayoutNode, LayoutSupport,
    MemberProps, SeatSpec, TrussLayout,
};
use super::GenerateError;

/// Names accepted by [`reference_layout`].
pub const REFERENCE_NAMES: &[&str] = &["mode", "ipex", "petal", "ipex_seats", "mode_seats"];

/// The layout of a shipped reference structure (`mode`, `ipex`, `petal`, and the frame
/// variants with seats `ipex_seats`, `mode_seats`).
pub fn reference_layout(name: &str) -> Result<TrussLayout, GenerateError> {
    reference_layout_with(name, None)
}

/// [`reference_layout`] with friction joints of a member class added (`mode` and `ipex`;
/// the reference's own joint is kept). `class.limits` are the class joints' median limits.
pub fn reference_layout_with(
    name: &str,
    class: Option<&ClassJoints>,
) -> Result<TrussLayout, GenerateError> {
    if let (Some(c), "petal") = (class, name) {
        if c.class != JointClass::None {
            return Err(GenerateError::BadSpec {
                spec: name.to_string(),
                message:
                    "the petal takes no class friction joints (its tip latch is its one joint)"
                        .into(),
            });
        }
    }
    match name {
        "mode" => mode(class, false),
        "ipex" => ipex(class, false),
        "mode_seats" => mode(class, true),
        "ipex_seats" => ipex(class, true),
        "petal" => petal(),
        other => Err(GenerateError::BadSpec {
            spec: other.to_string(),
            message: format!(
                "unknown reference structure (known: {})",
                REFERENCE_NAMES.join(", ")
            ),
        }),
    }
}

/// Add the class joints to a reference's parameters; the note for the file.
fn add_class(
    p: &mut BoxTrussParams,
    class: Option<&ClassJoints>,
) -> Result<Option<String>, GenerateError> {
    match class {
        Some(c) => c.add_to(p),
        None => Ok(None),
    }
}

fn note(l: &mut TrussLayout, group: &str, text: &str) {
    l.group_notes.push((group.to_string(), text.to_string()));
}

fn mode(class: Option<&ClassJoints>, seats: bool) -> Result<TrussLayout, GenerateError> {
    let lexan_e = 2.4e9;
    let bay = 0.81 / 4.0;
    // Longeron diameter for an Euler load of about 250 N over one bay, pinned-pinned.
    let i = 250.0 * bay * bay / (std::f64::consts::PI.powi(2) * lexan_e);
    let d = (64.0 * i / std::f64::consts::PI).powf(0.25);
    let d = (d * 1e4).round() / 1e4;
    let lexan = |cte: f64| MemberProps {
        youngs_modulus: lexan_e,
        diameter: Some(d),
        cte,
        density: 1200.0,
        thermal: ThermalProps {
            specific_heat: Some(1300.0),
            conductivity: Some(0.2),
            diameter: Some(d),
            emissivity: Some(0.9),
            absorptivity: Some(0.6),
            ..Default::default()
        },
        ..Default::default()
    };
    let cable = MemberProps {
        youngs_modulus: 193e9,
        diameter: Some(1.0e-3),
        cte: 14.5e-6,
        density: 8000.0,
        thermal: ThermalProps {
            specific_heat: Some(628.0),
            conductivity: Some(16.0),
            diameter: Some(1.0e-3),
            emissivity: Some(0.12),
            absorptivity: Some(0.4),
            ..Default::default()
        },
        ..Default::default()
    };
    let mut p = BoxTrussParams::new("mode");
    p.bays = 4;
    p.width = 0.2;
    p.bay_length = bay;
    p.longeron = lexan(42e-6);
    p.batten = lexan(62.5e-6);
    p.diagonal = cable;
    p.diagonals = Diagonals::Crossing;
    p.diagonal_cables = true;
    p.frame_diagonals = FrameDiagonals::All;
    p.preload = PreloadTarget::CableTension(111.0);
    p.fitting_mass = 0.02;
    p.fitting_thermal = ThermalProps {
        specific_heat: Some(962.0),
        conductivity: Some(200.0),
        mass: Some(0.02),
        surface_area: Some(0.00228),
        emissivity: Some(0.1),
        absorptivity: Some(0.2),
        ..Default::default()
    };
    p.boundary = BoxBoundary::Suspended { frequency_hz: 2.0 };
    p.t_ref = 295.15;
    p.friction_joints.push(FrictionJointSpec {
        name: "end_bay_longeron_pin".into(),
        member: "longeron_b0_c0".into(),
        end_b: false,
        axis: None,
        limits: FrictionLimits::Forces {
            fs: 200.0,
            fk: 0.95,
        },
        tangential_stiffness: None,
        seat: None,
    });
    if seats {
        mode_seats(&mut p);
    }
    let class_note = add_class(&mut p, class)?;
    let mut l = box_truss(&p)?;
    l.notes.extend(class_note);
    if seats {
        mode_seat_notes(&mut l);
    }
    l.notes.splice(
        0..0,
        [
            "Spec C: MODE deployable truss, 4 bays, 0.81 m x 0.2 m x 0.2 m, square batten frames,"
                .to_string(),
            "crossing stainless cable diagonals in the side faces, suspended on soft springs."
                .to_string(),
            "Thermal optics and areas (assumed, not in spec C): Lexan emissivity 0.9, absorptivity 0.6;"
                .to_string(),
            "stainless cables emissivity 0.12, absorptivity 0.4 (spec D's values); bare aluminium"
                .to_string(),
            "fittings emissivity 0.1, absorptivity 0.2, surface 2.28e-3 m^2 (a 19.5 mm cube of 0.02 kg)."
                .to_string(),
            "T_ref = 22 degC (laboratory) assumed.".to_string(),
        ],
    );
    note(&mut l, "longeron", &format!(
        "Longerons: Lexan rods with aluminium knee and end fittings, effective CTE 42e-6 /K (spec). Assumed: E = 2.4 GPa (typical Lexan), rho = 1200, diameter {d} m sized for an Euler load of ~250 N over one bay ({} m, pinned-pinned)."
        , super::layout::fmt_num(bay)));
    note(&mut l, "batten", "Battens: Lexan, CTE 62.5e-6 (spec); E 2.4 GPa, rho 1200 and the longeron diameter assumed. The batten frames are rigid (epoxied into the corner fittings): a pin-jointed frame is a mechanism, so every frame carries one frame diagonal (group batten) standing in for that rigidity.");
    note(&mut l, "diagonal", "Diagonals: stainless 304 cables, CTE 14.5e-6 (spec); E = 193 GPa, rho = 8000 and a 1 mm diameter assumed.");
    l.item_notes.push(("end_bay_longeron_pin".into(), "Test-day-7 source: the pin joint of an end-bay longeron slipping axially (fk 0.95 from the spec). Fs = 200 N is assumed: above the ~125 N longeron preload so the joint sticks at T_ref.".into()));
    l.item_notes.push((
        "f0_c0".into(),
        "Fittings: aluminium corner fittings, 20 g each assumed.".into(),
    ));
    Ok(l)
}

fn ipex(class: Option<&ClassJoints>, seats: bool) -> Result<TrussLayout, GenerateError> {
    let graphite = |cte: f64| MemberProps {
        youngs_modulus: 2.34e11,
        diameter: Some(0.0116),
        cte,
        density: 1605.0,
        thermal: ThermalProps {
            specific_heat: Some(880.0),
            absorptivity: Some(0.97),
            emissivity: Some(0.86),
            diameter: Some(0.0116),
            ..Default::default()
        },
        ..Default::default()
    };
    let steel = MemberProps {
        youngs_modulus: 5.62e10,
        diameter: Some(3.175e-3),
        cte: 1.53e-5,
        density: 7900.0,
        thermal: ThermalProps {
            specific_heat: Some(502.0),
            absorptivity: Some(0.4),
            emissivity: Some(0.12),
            diameter: Some(3.175e-3),
            ..Default::default()
        },
        ..Default::default()
    };
    let block = 7900.0 * 0.012 * 0.012 * 0.019;
    let mut p = BoxTrussParams::new("ipex");
    p.bays = 9;
    p.width = 0.29;
    p.bay_length = 0.26;
    p.longeron = graphite(-4.3e-7);
    p.batten = graphite(-8.55e-7);
    p.diagonal = steel;
    p.diagonals = Diagonals::Crossing;
    p.diagonal_cables = true;
    p.frame_diagonals = FrameDiagonals::Ends;
    p.preload = PreloadTarget::LongeronCompression(1780.0);
    p.fitting_mass = block;
    p.fitting_thermal = ThermalProps {
        specific_heat: Some(502.0),
        absorptivity: Some(0.4),
        emissivity: Some(0.12),
        surface_area: Some(2.0 * (0.012 * 0.012 + 2.0 * 0.012 * 0.019)),
        mass: Some(block),
        ..Default::default()
    };
    p.boundary = BoxBoundary::Cantilever;
    p.t_ref = 293.15;
    p.friction_joints.push(FrictionJointSpec {
        name: "bay1_longeron_ball".into(),
        member: "longeron_b0_c0".into(),
        end_b: true,
        axis: None,
        limits: FrictionLimits::Forces {
            fs: 2500.0,
            fk: 0.9,
        },
        tangential_stiffness: None,
        seat: None,
    });
    if seats {
        ipex_seats(&mut p);
    }
    let class_note = add_class(&mut p, class)?;
    let mut l = box_truss(&p)?;
    l.notes.extend(class_note);
    if seats {
        ipex_seat_notes(&mut l);
    }
    l.notes.splice(
        0..0,
        [
            "Spec D: IPEX-II flight truss, 9 bays cantilevered from the host at frame 0 (fixed),".to_string(),
            "graphite longerons and battens, crossing stainless cable diagonals in every side face.".to_string(),
            "Bay 0.26 m (the longeron length) and frame 0.29 m (the batten length): 2.34 m x 0.29 m.".to_string(),
            "The pulleys at the diagonal crossings are not modelled: each diagonal is its own cable.".to_string(),
            "T_ref = 20 degC assumed (ground integration).".to_string(),
        ],
    );
    note(&mut l, "longeron", "Longerons: E 2.34e11, CTE -4.3e-7, rho 1605, d 0.0116 m (spec); a solid rod is assumed for the area and second moment.");
    note(&mut l, "batten", "Battens: E 2.34e11, CTE -8.55e-7, rho 1605, d 0.0116 m (spec), solid rod assumed. A pin-jointed square frame is a mechanism: the tip frame (and the fixed base frame) carry one frame diagonal each, standing in for the rigid batten-frame corners.");
    note(
        &mut l,
        "diagonal",
        "Diagonals: stainless cables E 5.62e10, CTE 1.53e-5, rho 7900, d 3.175e-3 m (spec).",
    );
    l.item_notes.push(("bay1_longeron_ball".into(), "Spec source: the ball end of a first-bay longeron slipping transversely in its socket. A pin-jointed truss has no transverse stiffness at a ball end, so this model lets it slip axially instead (fk 0.9 from the spec); Fs = 2500 N is assumed, above the 1780 N longeron preload so the joint sticks at T_ref.".into()));
    l.item_notes.push(("f0_c0".into(), "Fittings: joint assemblies as 12 x 12 x 19 mm steel blocks (spec): 21.6 g each, stainless optical properties assumed.".into()));
    Ok(l)
}

/// Segments of a frame longeron in the seat variants (enough for its first local bending
/// modes; end loads and uniform gradients are exact with one).
const SEAT_VARIANT_SEGMENTS: usize = 4;

/// The seat variant's longerons: frame members, the axial slider replaced by seats.
fn frame_longerons(p: &mut BoxTrussParams, poisson_ratio: f64) {
    p.longeron.frame = Some(LayoutFrame {
        segments: SEAT_VARIANT_SEGMENTS,
        poisson_ratio,
    });
    p.friction_joints.clear();
}

/// A seat spec at one end of a member.
fn seat_at(
    name: String,
    member: String,
    end_b: bool,
    axis: Option<[f64; 3]>,
    seat: SeatSpec,
) -> FrictionJointSpec {
    FrictionJointSpec {
        name,
        member,
        end_b,
        axis,
        limits: FrictionLimits::Forces { fs: 1.0, fk: 1.0 },
        tangential_stiffness: None,
        seat: Some(seat),
    }
}

/// IPEX-II with frame longerons and ball seats at both ends of the four first-bay
/// longerons (the thesis's hypothesised source: a first-bay ball slipping in its socket).
fn ipex_seats(p: &mut BoxTrussParams) {
    frame_longerons(p, IPEX_POISSON);
    p.longeron.thermal.transverse_conductivity = Some(IPEX_TRANSVERSE_CONDUCTIVITY);
    let ball = SeatSpec {
        kind: SlipKind::Ball,
        mu_static: IPEX_MU_S,
        mu_kinetic: IPEX_MU_S * 0.9,
        radius: IPEX_BALL_RADIUS,
        preload: 0.0,
    };
    for c in 0..4 {
        for (end_b, at) in [(false, "base"), (true, "f1")] {
            p.friction_joints.push(seat_at(
                format!("bay1_c{c}_{at}_ball"),
                format!("longeron_b0_c{c}"),
                end_b,
                None,
                ball,
            ));
        }
    }
}

/// Assumed IPEX-II ball seat: mu_s (spec: 0.1-0.3, assumed 0.2; fk 0.9 from the spec's
/// creak model) and ball radius.
const IPEX_MU_S: f64 = 0.2;
const IPEX_BALL_RADIUS: f64 = 0.005;
const IPEX_POISSON: f64 = 0.3;
/// Assumed conductivity of the graphite longerons across the fibres (W/(m K); a
/// unidirectional graphite/epoxy rod: 0.5-1 across, far more along): what sets their
/// sun-driven through-section difference. The seat variant only (the axial model has no
/// section to bend).
const IPEX_TRANSVERSE_CONDUCTIVITY: f64 = 1.0;

fn ipex_seat_notes(l: &mut TrussLayout) {
    l.notes.push("Seat variant (issue 12): every longeron is a frame member (solid 11.6 mm graphite rod, 4 segments, Poisson's ratio 0.3 assumed), moment-connected at its fittings (fixed joints); the host clamps the base fittings in rotation.".into());
    l.notes.push("Both ends of the four first-bay longerons sit in ball seats (continuous joints with seat=\"ball\"): limits mu (N + preload) r with N the longeron's compression (about 1780 N at the preload).".into());
    l.notes.push(format!("Assumed (not in the spec): ball radius {} m, mu_s {} (the spec's range 0.1-0.3), mu_k {} (fk 0.9 from the spec's creak model), no preload beyond the longeron's.", IPEX_BALL_RADIUS, IPEX_MU_S, super::layout::fmt_num(IPEX_MU_S * 0.9)));
    l.notes.push(format!("Assumed (not in the spec): the longerons' conductivity across the fibres {} W/(m K) (transverse_conductivity; graphite/epoxy 0.5-1): it sets the sunlit-to-shaded difference of a longeron in the sun.", super::layout::fmt_num(IPEX_TRANSVERSE_CONDUCTIVITY)));
}

/// MODE with frame longerons and pin seats at both ends of the four longerons of the
/// end bay at frame 0 (the test-day-7 source was an end-bay longeron pin).
fn mode_seats(p: &mut BoxTrussParams) {
    frame_longerons(p, MODE_POISSON);
    // The batten frames are rigid (battens epoxied into the corner fittings): frame
    // members too. Without them nothing holds a fitting's spin about its longerons (the
    // free truss has no clamp to ground it, as IPEX-II's host does).
    p.batten.frame = Some(LayoutFrame {
        segments: 1,
        poisson_ratio: MODE_POISSON,
    });
    let pin = SeatSpec {
        kind: SlipKind::Pin,
        mu_static: MODE_MU_S,
        mu_kinetic: MODE_MU_S * 0.95,
        radius: MODE_PIN_RADIUS,
        preload: 0.0,
    };
    for c in 0..4 {
        // The hinge axis: in the frame plane, tangential to the square section (the
        // longeron folds radially), from the corner's position about the centre.
        let (y, z): (f64, f64) = ([0.0, 1.0, 1.0, 0.0][c] - 0.5, [0.0, 0.0, 1.0, 1.0][c] - 0.5);
        let n = (y * y + z * z).sqrt();
        let axis = [0.0, -z / n, y / n];
        for (end_b, at) in [(false, "f0"), (true, "f1")] {
            p.friction_joints.push(seat_at(
                format!("end_bay_c{c}_{at}_pin"),
                format!("longeron_b0_c{c}"),
                end_b,
                Some(axis),
                pin,
            ));
        }
    }
}

/// Assumed MODE hinge pin: radius and mu_s (fk 0.95 from the spec's creak model).
const MODE_MU_S: f64 = 0.3;
const MODE_PIN_RADIUS: f64 = 0.003;
const MODE_POISSON: f64 = 0.37;

fn mode_seat_notes(l: &mut TrussLayout) {
    l.notes.push("Seat variant (issue 12): every longeron is a frame member (solid Lexan rod, 4 segments, Poisson's ratio 0.37 assumed), moment-connected at its fittings (fixed joints); the battens and frame diagonals are frame members too (one segment), the rigid batten frames of the spec.".into());
    l.notes.push("Both ends of the four end-bay longerons at frame 0 are hinge pins (continuous joints, seat=\"pin\"), axis in the frame plane tangential to the square section (assumed): limits mu N r with N the force the longeron carries through the pin.".into());
    l.notes.push(format!("Assumed (not in the spec): pin radius {} m, mu_s {}, mu_k {} (fk 0.95 from the spec's creak model).", MODE_PIN_RADIUS, MODE_MU_S, super::layout::fmt_num(MODE_MU_S * 0.95)));
}

fn petal() -> Result<TrussLayout, GenerateError> {
    let length = 8.0;
    let bays = 8;
    let membrane = MemberProps {
        youngs_modulus: 2.5e9,
        diameter: Some(0.004),
        cte: 20e-6,
        density: 1420.0,
        ..Default::default()
    };
    let mut p = BoxTrussParams::new("petal");
    p.bays = bays;
    p.width = 0.1;
    p.bay_length = length / bays as f64;
    p.longeron = membrane.clone();
    p.batten = membrane.clone();
    p.diagonal = membrane;
    p.diagonals = Diagonals::Single;
    p.frame_diagonals = FrameDiagonals::All;
    p.fitting_mass = 0.2;
    p.boundary = BoxBoundary::Cantilever;
    // Tune E for a 0.1 Hz first bending mode of the bare cantilever.
    let bare = box_truss(&p)?;
    let s = bare.to_structure()?;
    let m = fe::modes(
        &s,
        &ModeOptions {
            count: 1,
            ..Default::default()
        },
    )?;
    let f0 = m.modes.first().map(|x| x.frequency_hz).unwrap_or(f64::NAN);
    let scale = (0.1 / f0).powi(2);
    let e = 2.5e9 * scale;
    for props in [&mut p.longeron, &mut p.batten, &mut p.diagonal] {
        props.youngs_modulus = e;
    }
    p.friction_joints.push(FrictionJointSpec {
        name: "tip_latch".into(),
        member: "longeron_b7_c0".into(),
        end_b: true,
        axis: Some([0.0, 0.0, 1.0]),
        limits: FrictionLimits::Forces { fs: 0.125, fk: 0.5 },
        tangential_stiffness: None,
        seat: None,
    });
    let mut l = box_truss(&p)?;
    // The faces: the spec's creak load is a through-thickness temperature difference, so
    // the top longerons (corners c2, c3 at z = width) and the bottom ones (c0, c1 at z = 0)
    // get groups of their own.
    for el in l.elements.iter_mut().filter(|e| e.group == "longeron") {
        let top =
            l.nodes[el.a].position[2] > 0.5 * p.width && l.nodes[el.b].position[2] > 0.5 * p.width;
        el.group = if top {
            "longeron_top"
        } else {
            "longeron_bottom"
        }
        .into();
    }
    // The tip restraint: a stiff latch strut from a fixed base below the tip corner to the
    // slider node (which box_truss attached to the last longeron: re-attach it to the latch).
    let j = l.joints.len() - 1;
    let slider = l.joints[j].slider;
    let pin = l.joints[j].pin;
    for el in l.elements.iter_mut() {
        if el.name == "longeron_b7_c0" {
            if el.a == slider {
                el.a = pin;
            }
            if el.b == slider {
                el.b = pin;
            }
        }
    }
    let tip = l.nodes[pin].position;
    let base = l.nodes.len();
    l.nodes.push(LayoutNode {
        name: "latch_base".into(),
        position: [tip[0], tip[1], tip[2] - 0.5],
        mass: 0.0,
        group: None,
        thermal: ThermalProps::default(),
    });
    l.elements.push(LayoutElement {
        name: "latch".into(),
        a: slider,
        b: base,
        group: "latch".into(),
        props: MemberProps {
            youngs_modulus: 70e9,
            area: Some(1e-4),
            cte: 0.0,
            density: 2700.0,
            ..Default::default()
        },
        kind: ElementKind::Member,
    });
    l.supports.push(LayoutSupport {
        node: base,
        fixed: FixedDofs::ALL,
        springs: [0.0; 3],
        fix_rotation: FixedDofs::NONE,
    });
    // The latch's slider node only has the latch: restrain nothing else (the joint couples
    // it to the tip in x and y).
    l.notes.splice(
        0..0,
        [
            "Spec E: sunshield petal, a cantilever 8 m long slipping at its tip (Fs 0.125 N, fk 0.5).".to_string(),
            "Truss stand-in for the membrane petal: only its length, first frequency (0.1 Hz), Fs and fk are".to_string(),
            "from the spec. 8 bays of 1 m, 0.1 m square section, 0.2 kg lumped per node (assumed).".to_string(),
            format!(
                "Member E = {} Pa (Kapton-like order) was tuned so the bare cantilever's first mode is 0.1 Hz.",
                super::layout::fmt_num(e)
            ),
            "The tip corner f8_c0 slips along z against a stiff CTE-0 latch strut from a fixed base".to_string(),
            "(kappa -> large, alpha_r = 0); drive it with a through-thickness temperature difference:".to_string(),
            "groups longeron_top (z = 0.1 m) and longeron_bottom (z = 0) at +dT_m/2 and -dT_m/2 move the tip".to_string(),
            "6.4e-3 m per K of dT_m (the spec's alpha l^2 / (2 h)); the latch slips at dT_m = 21 K.".to_string(),
        ],
    );
    note(
        &mut l,
        "latch",
        "Latch: aluminium strut 1e-4 m^2, CTE 0 assumed (rigid, thermally inert tip restraint).",
    );
    Ok(l)
}
