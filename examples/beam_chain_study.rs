//! The rigid-segment chain study of a frame member (issue 12, `docs/frames.md`): a 1 m
//! aluminium rod of 20 mm diameter as a chain of rigid bodies in rapier, in both forms
//! (impulse joints with `ForceBased` motors; a multibody with implicit joint springs),
//! against Euler-Bernoulli, plus the MODE longeron's local modes.
//!
//! `cargo run --release --example beam_chain_study [fe|linear|ringdown|dt|cost|gradient|mode|all]`
//! prints the Markdown tables of `docs/frames.md` (all: about 5 min of CPU; the multibody
//! rows dominate). Cost columns are CPU time of this thread per step (from
//! `/proc/thread-self/schedstat`, robust to other load on the machine), wall time in
//! brackets.

use std::f64::consts::PI;
use std::time::Instant;

use thermal_creak::fe::{FrameSection, FrameThermal, SectionShape};
use thermal_creak::scene::beam_chain::{
    pick_modes, ringdown, select_modes, BeamChain, BeamChainSpec, BeamChainWorld, ChainEnd,
    ChainLayout, ChainMode, ChainModeKind,
};
use thermal_creak::scene::{AssemblyMode, SolverSettings};

type Res<T> = Result<T, Box<dyn std::error::Error>>;

fn aluminium() -> Res<FrameSection> {
    Ok(FrameSection::builder(
        69e9,
        2700.0,
        23.6e-6,
        SectionShape::SolidRound { diameter: 0.02 },
    )
    .poisson_ratio(0.33)
    .build()?)
}

/// The MODE longeron as `urdf/mode.urdf` assumes it: Lexan E 2.4 GPa, rho 1200, d 9.7 mm
/// (Euler load about 250 N at 0.2025 m), the longerons' effective CTE 42e-6 /K, nu 0.37
/// (assumed).
fn lexan() -> Res<FrameSection> {
    Ok(FrameSection::builder(
        2.4e9,
        1200.0,
        42e-6,
        SectionShape::SolidRound { diameter: 0.0097 },
    )
    .poisson_ratio(0.37)
    .build()?)
}

/// A boundary case with its Euler-Bernoulli / bar / shaft closed forms.
struct Case {
    name: &'static str,
    ends: [ChainEnd; 2],
    betas: [f64; 3],
    /// Axial and torsion: fixed-fixed (2) or fixed-free (4) denominators.
    axial_quarter: f64,
}

const CASES: [Case; 2] = [
    Case {
        name: "pinned-pinned",
        ends: [ChainEnd::Pinned, ChainEnd::Pinned],
        betas: [PI, 2.0 * PI, 3.0 * PI],
        axial_quarter: 2.0,
    },
    Case {
        name: "cantilever",
        ends: [ChainEnd::Clamped, ChainEnd::Free],
        betas: [1.87510, 4.69409, 7.85476],
        axial_quarter: 4.0,
    },
];

/// `[bending 1, 2, 3, axial 1, torsion 1]` closed forms (Hz) for a member of length `l`.
fn closed_forms(s: &FrameSection, case: &Case, l: f64) -> [f64; 5] {
    let c = (s.youngs_modulus * s.iz / (s.density * s.area)).sqrt();
    let b = case.betas.map(|bl| bl * bl * c / (2.0 * PI * l * l));
    let axial = (s.youngs_modulus / s.density).sqrt() / (case.axial_quarter * l);
    // A pinned end holds torsion: fixed-fixed like the axial, fixed-free for the cantilever.
    let torsion = (s.shear_modulus / s.density).sqrt() / (case.axial_quarter * l);
    [b[0], b[1], b[2], axial, torsion]
}

/// The chain's first three bending, first axial and first torsion linear modes.
fn five_modes(chain: &BeamChain) -> Res<Vec<ChainMode>> {
    let modes = chain.linear_modes(6 * chain.bodies().len())?;
    Ok(pick_modes(
        &modes,
        &[
            (ChainModeKind::Bending, 3),
            (ChainModeKind::Axial, 1),
            (ChainModeKind::Torsion, 1),
        ],
    ))
}

fn chain(s: FrameSection, case: &Case, n: usize, layout: ChainLayout, l: f64) -> Res<BeamChain> {
    Ok(BeamChainSpec::new([0.0; 3], [l, 0.0, 0.0], s)
        .segments(n)
        .ends(case.ends[0], case.ends[1])
        .layout(layout)
        .rotary_inertia(false)
        .build()?)
}

fn pct(x: f64, exact: f64) -> String {
    format!("{:+.3}", 100.0 * (x / exact - 1.0))
}

/// Thread CPU time (s) from `/proc/thread-self/schedstat`; `None` off Linux.
fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn linear_table() -> Res<()> {
    let s = aluminium()?;
    println!("### Discretisation (linear chain, no rotary inertia): error vs closed form, %\n");
    println!(
        "| case | layout | segments | bending 1 | bending 2 | bending 3 | axial 1 | torsion 1 |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for case in &CASES {
        let exact = closed_forms(&s, case, 1.0);
        for layout in [ChainLayout::HalfEnds, ChainLayout::EqualSegments] {
            for n in [4, 8, 16, 32] {
                let m = five_modes(&chain(s, case, n, layout, 1.0)?)?;
                let cells: Vec<String> = m
                    .iter()
                    .zip(&exact)
                    .map(|(md, &e)| pct(md.frequency_hz, e))
                    .collect();
                println!(
                    "| {} | {layout:?} | {n} | {} |",
                    case.name,
                    cells.join(" | ")
                );
            }
        }
    }
    println!();
    Ok(())
}

fn solver(dt: f64, assembly: AssemblyMode) -> SolverSettings {
    // The scene's 4 substeps x 4 PGS iterations, 1 stabilisation iteration.
    SolverSettings {
        dt,
        assembly,
        ..SolverSettings::default()
    }
}

fn form_name(a: AssemblyMode) -> &'static str {
    match a {
        AssemblyMode::ImpulseOnly => "impulse",
        AssemblyMode::MultibodyTree => "multibody",
    }
}

/// One rapier free-vibration row: errors vs the closed forms and the cost.
fn ringdown_row(case: &Case, n: usize, dt: f64, assembly: AssemblyMode, periods: f64) -> Res<()> {
    let s = aluminium()?;
    let c = chain(s, case, n, ChainLayout::HalfEnds, 1.0)?;
    let modes = five_modes(&c)?;
    let exact = closed_forms(&s, case, 1.0);
    let mut w = BeamChainWorld::new(&c, solver(dt, assembly))?;
    let refs: Vec<&ChainMode> = modes.iter().collect();
    let (cpu0, wall0) = (cpu_seconds(), Instant::now());
    let r = ringdown(&mut w, &refs, periods, 1e-6)?;
    let wall = wall0.elapsed().as_secs_f64() / w.steps() as f64;
    let cpu = match (cpu0, cpu_seconds()) {
        (Some(a), Some(b)) => (b - a) / w.steps() as f64,
        _ => f64::NAN,
    };
    let cells: Vec<String> = r
        .iter()
        .zip(&exact)
        .map(|(m, &e)| {
            format!(
                "{} ({})",
                pct(m.measured_hz, e),
                pct(m.measured_hz, m.linear_hz)
            )
        })
        .collect();
    let (bodies, ij, links) = w.counts();
    println!(
        "| {} | {} | {n} | {dt:.0e} | {} | {:.0} ({:.0}) | {bodies}/{ij}/{links} |",
        case.name,
        form_name(assembly),
        cells.join(" | "),
        cpu * 1e6,
        wall * 1e6
    );
    Ok(())
}

fn ringdown_header(title: &str) {
    println!("### {title}\n");
    println!("Error vs closed form, % (in brackets: vs the linear chain), 4 substeps x 4 PGS iterations.\n");
    println!("| case | form | segments | dt (s) | bending 1 | bending 2 | bending 3 | axial 1 | torsion 1 | CPU us/step (wall) | bodies/impulse joints/links |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
}

fn ringdown_table() -> Res<()> {
    ringdown_header("Free vibration in rapier, 16 segments, dt = 1e-5 s");
    for case in &CASES {
        ringdown_row(case, 16, 1e-5, AssemblyMode::ImpulseOnly, 6.0)?;
        ringdown_row(case, 16, 1e-5, AssemblyMode::MultibodyTree, 3.0)?;
    }
    println!();
    Ok(())
}

fn dt_table() -> Res<()> {
    ringdown_header("Time step (cantilever, 16 segments)");
    let case = &CASES[1];
    for dt in [2e-5, 5e-5, 1e-4, 2e-4] {
        ringdown_row(case, 16, dt, AssemblyMode::ImpulseOnly, 6.0)?;
    }
    for dt in [1e-4, 1e-3] {
        ringdown_row(case, 16, dt, AssemblyMode::MultibodyTree, 6.0)?;
    }
    ringdown_header("Segment count (cantilever, dt = 1e-5 s)");
    for n in [8, 32] {
        ringdown_row(case, n, 1e-5, AssemblyMode::ImpulseOnly, 6.0)?;
    }
    println!();
    Ok(())
}

fn gradient_table() -> Res<()> {
    let s = aluminium()?;
    let t = FrameThermal {
        gradient_y: 10.0,
        ..FrameThermal::default()
    };
    let (_, [_, kz]) = s.free_strains(&t);
    // Critical damping of the first bending mode: beta = 2 / omega_1 (multibody, on the
    // joint springs) or alpha = 2 omega_1 (impulse, on the bodies).
    let omega1 = 2.0 * PI * 14.1443;
    let beta = 2.0 / omega1;
    let alpha = 2.0 * omega1;
    println!("### Cantilever under a through-section gradient (10 K across y, 16 segments)\n");
    println!("Settled with critical damping of the first mode: impulse form body damping alpha = {alpha:.0} /s, multibody form joint damping beta = {beta:.4} s (rapier applies no body damping to multibody links).\n");
    println!(
        "Closed form: tip rotation kappa L = {:.6e} rad, tip deflection kappa L^2 / 2.\n",
        kz
    );
    println!(
        "| form | dt (s) | time (s) | tip rotation error | tip deflection error | CPU us/step |"
    );
    println!("|---|---|---|---|---|---|");
    for (assembly, dt) in [
        (AssemblyMode::ImpulseOnly, 1e-5),
        (AssemblyMode::MultibodyTree, 1e-4),
        (AssemblyMode::MultibodyTree, 1e-3),
    ] {
        let spec = BeamChainSpec::new([0.0; 3], [1.0, 0.0, 0.0], s)
            .ends(ChainEnd::Clamped, ChainEnd::Free);
        let c = match assembly {
            AssemblyMode::ImpulseOnly => spec.mass_damping(alpha),
            AssemblyMode::MultibodyTree => spec.stiffness_damping(beta),
        }
        .build()?;
        let mut w = BeamChainWorld::new(&c, solver(dt, assembly))?;
        w.set_thermal(&t)?;
        let steps = (0.3 / dt).round() as u64;
        let cpu0 = cpu_seconds();
        for _ in 0..steps {
            w.step()?;
        }
        let cpu = match (cpu0, cpu_seconds()) {
            (Some(a), Some(b)) => (b - a) / steps as f64,
            _ => f64::NAN,
        };
        let d = *w.displacements().last().ok_or("no body")?;
        let body = c.bodies().last().ok_or("no body")?;
        // In the member's axes (local y = global Z here, local z = -Y).
        let r = c.rotation();
        let u = r * nalgebra::Vector3::new(d[0], d[1], d[2]);
        let rot = r * nalgebra::Vector3::new(d[3], d[4], d[5]);
        let tip = [u.x, u.y, u.z, rot.x, rot.y, rot.z];
        // Deflection at the tip point: the body's centre plus its rotation over l/4.
        let v_tip = tip[1] + tip[5] * (1.0 - body.center);
        println!(
            "| {} | {dt:.0e} | 0.3 | {:+.2e} | {:+.2e} | {:.0} |",
            form_name(assembly),
            tip[5] / kz - 1.0,
            v_tip / (0.5 * kz) - 1.0,
            cpu * 1e6
        );
    }
    println!();
    Ok(())
}

fn mode_table() -> Res<()> {
    let s = lexan()?;
    let l = 0.2025;
    let c = (s.youngs_modulus * s.iz / (s.density * s.area)).sqrt();
    let eb = |n: f64| (n * PI / l).powi(2) * c / (2.0 * PI);
    println!("### MODE longeron (Lexan, d 9.7 mm, L 0.2025 m, pinned-pinned): local modes\n");
    println!("Euler-Bernoulli bending n^2 x {:.1} Hz; axial fixed-fixed n x {:.0} Hz. Linear chain error, %, no rotary inertia (with it: Rayleigh, in brackets).\n", eb(1.0), (s.youngs_modulus / s.density).sqrt() / (2.0 * l));
    println!("| segments | bending 5 ({:.0} Hz) | bending 6 ({:.0} Hz) | bending 7 ({:.0} Hz) | bending 8 ({:.0} Hz) | axial 1 | axial 2 |", eb(5.0), eb(6.0), eb(7.0), eb(8.0));
    println!("|---|---|---|---|---|---|---|");
    let axial = |n: f64| n * (s.youngs_modulus / s.density).sqrt() / (2.0 * l);
    for n in [8, 12, 16, 24, 32] {
        let row = |rotary: bool| -> Res<(Vec<f64>, Vec<f64>)> {
            let ch = BeamChainSpec::new([0.0; 3], [l, 0.0, 0.0], s)
                .segments(n)
                .ends(ChainEnd::Pinned, ChainEnd::Pinned)
                .rotary_inertia(rotary)
                .build()?;
            let modes = ch.linear_modes(6 * ch.bodies().len())?;
            let b = select_modes(&modes, ChainModeKind::Bending, 8);
            let a = select_modes(&modes, ChainModeKind::Axial, 2);
            let f = |v: Vec<usize>| v.into_iter().map(|i| modes[i].frequency_hz).collect();
            Ok((f(b), f(a)))
        };
        let (b, a) = row(false)?;
        let (br, _) = row(true)?;
        let cell = |k: usize| -> String {
            match (b.get(k), br.get(k)) {
                (Some(&x), Some(&y)) => format!(
                    "{} ({})",
                    pct(x, eb(k as f64 + 1.0)),
                    pct(y, eb(k as f64 + 1.0))
                ),
                _ => "-".into(),
            }
        };
        let ax = |k: usize| {
            a.get(k)
                .map(|&x| pct(x, axial(k as f64 + 1.0)))
                .unwrap_or("-".into())
        };
        println!(
            "| {n} | {} | {} | {} | {} | {} | {} |",
            cell(4),
            cell(5),
            cell(6),
            cell(7),
            ax(0),
            ax(1)
        );
    }
    println!();
    Ok(())
}

fn mode_cost() -> Res<()> {
    let s = lexan()?;
    let l = 0.2025;
    println!("### MODE longeron in rapier (impulse form, 16 segments, dt = 3.5e-6 s: omega h = 0.05 at 9 kHz)\n");
    println!("| mode | linear chain (Hz) | rapier (Hz) | error |");
    println!("|---|---|---|---|");
    let ch = BeamChainSpec::new([0.0; 3], [l, 0.0, 0.0], s)
        .segments(16)
        .ends(ChainEnd::Pinned, ChainEnd::Pinned)
        .build()?;
    let modes = ch.linear_modes(6 * ch.bodies().len())?;
    let pick: Vec<usize> = select_modes(&modes, ChainModeKind::Bending, 8)
        .into_iter()
        .skip(4)
        .chain(select_modes(&modes, ChainModeKind::Axial, 2))
        .collect();
    let refs: Vec<&ChainMode> = pick.iter().map(|&i| &modes[i]).collect();
    let mut w = BeamChainWorld::new(&ch, solver(3.5e-6, AssemblyMode::ImpulseOnly))?;
    let cpu0 = cpu_seconds();
    let r = ringdown(&mut w, &refs, 10.0, 1e-6)?;
    let cpu = match (cpu0, cpu_seconds()) {
        (Some(a), Some(b)) => (b - a) / w.steps() as f64,
        _ => f64::NAN,
    };
    for (k, m) in r.iter().enumerate() {
        let name = if k < 4 {
            format!("bending {}", k + 5)
        } else {
            format!("axial {}", k - 3)
        };
        println!(
            "| {name} | {:.1} | {:.1} | {} % |",
            m.linear_hz,
            m.measured_hz,
            pct(m.measured_hz, m.linear_hz)
        );
    }
    println!(
        "\nCost: {:.0} us CPU per step for one 16-segment longeron ({} steps).\n",
        cpu * 1e6,
        w.steps()
    );
    Ok(())
}

/// CPU time per step of both forms against the segment count (cantilever, a gradient
/// applied at the start, dt = 1e-5 s).
fn cost_table() -> Res<()> {
    println!("### Cost per step (cantilever, dt = 1e-5 s, 4 substeps x 4 PGS iterations)\n");
    println!("| segments | impulse: CPU us/step | multibody: CPU us/step | ratio |");
    println!("|---|---|---|---|");
    let t = FrameThermal {
        gradient_y: 10.0,
        ..FrameThermal::default()
    };
    for n in [8, 16, 32, 64] {
        let mut row = Vec::new();
        for (assembly, steps) in [
            (AssemblyMode::ImpulseOnly, 4000u64),
            (AssemblyMode::MultibodyTree, 4000 / n as u64),
        ] {
            let c = chain(aluminium()?, &CASES[1], n, ChainLayout::HalfEnds, 1.0)?;
            let mut w = BeamChainWorld::new(&c, solver(1e-5, assembly))?;
            w.set_thermal(&t)?;
            let cpu0 = cpu_seconds();
            for _ in 0..steps {
                w.step()?;
            }
            row.push(match (cpu0, cpu_seconds()) {
                (Some(a), Some(b)) => (b - a) / steps as f64 * 1e6,
                _ => f64::NAN,
            });
        }
        println!(
            "| {n} | {:.0} | {:.0} | {:.0} |",
            row[0],
            row[1],
            row[1] / row[0]
        );
    }
    println!();
    Ok(())
}

/// The fe frame element on the same rod (16 segments): first three distinct bending, first
/// axial and first torsion frequencies against the closed forms.
fn fe_table() -> Res<()> {
    use thermal_creak::fe::{
        frame_modes, FrameMemberDesc, FrameModeOptions, FrameModel, MassModel, CLAMPED,
    };
    let s = aluminium()?;
    println!("### fe::FrameElement, 16 segments: error vs closed form, %\n");
    println!("| case | mass | bending 1 | bending 2 | bending 3 | axial 1 | torsion 1 |");
    println!("|---|---|---|---|---|---|---|");
    let pinned = [true, true, true, true, false, false];
    let ends: [[[bool; 6]; 2]; 2] = [
        [pinned, [true, true, true, false, false, false]],
        [CLAMPED, [false; 6]],
    ];
    for (case, ends) in CASES.iter().zip(ends) {
        let mut b = FrameModel::builder();
        let a = b.add_node([0.0; 3]);
        let c = b.add_node([1.0, 0.0, 0.0]);
        b.fix(a, ends[0]).fix(c, ends[1]);
        b.add_member(
            FrameMemberDesc::new(a, c, s)
                .segments(16)
                .reference([0.0, 1.0, 0.0]),
        );
        let model = b.build()?;
        let mut exact = closed_forms(&s, case, 1.0);
        if case.axial_quarter == 2.0 {
            // The fe pinned-pinned rod holds torsion at one end only (fixed-free).
            exact[4] *= 0.5;
        }
        for (name, mass_model, rotary_inertia) in [
            ("consistent", MassModel::Consistent, false),
            ("consistent + rotary", MassModel::Consistent, true),
            ("lumped (HRZ)", MassModel::Lumped, false),
        ] {
            let m = frame_modes(
                &model,
                &FrameModeOptions {
                    count: 60,
                    mass_model,
                    rotary_inertia,
                },
            )?;
            // Classify by the shape: lateral (bending), ux (axial) or rx (torsion).
            let mut got: [Vec<f64>; 3] = Default::default();
            for mode in &m.modes {
                let e = |i: usize| mode.shape.iter().map(|u| u[i] * u[i]).sum::<f64>();
                let k = if e(1) + e(2) > e(0).max(e(3)) {
                    0
                } else if e(0) > e(3) {
                    1
                } else {
                    2
                };
                let f = mode.frequency_hz;
                if got[k].last().is_none_or(|&p| (f - p).abs() > 1e-4 * f) {
                    got[k].push(f);
                }
            }
            let f = [got[0][0], got[0][1], got[0][2], got[1][0], got[2][0]];
            let cells: Vec<String> = f.iter().zip(&exact).map(|(&x, &e)| pct(x, e)).collect();
            println!("| {} | {name} | {} |", case.name, cells.join(" | "));
        }
    }
    println!();
    Ok(())
}

fn main() -> Res<()> {
    let what = std::env::args().nth(1).unwrap_or_else(|| "all".into());
    let all = what == "all";
    if all || what == "fe" {
        fe_table()?;
    }
    if all || what == "linear" {
        linear_table()?;
    }
    if all || what == "ringdown" {
        ringdown_table()?;
    }
    if all || what == "dt" {
        dt_table()?;
    }
    if all || what == "cost" {
        cost_table()?;
    }
    if all || what == "gradient" {
        gradient_table()?;
    }
    if all || what == "mode" {
        mode_table()?;
        mode_cost()?;
    }
    Ok(())
}
