//! Thermal network against closed forms: convection time constant, radiative equilibrium,
//! conservation by conduction, order of convergence, and environment-file errors.

use std::path::Path;

use nalgebra::Vector3;
use thermal_creak::thermal::{
    Environment, NodeGeometry, Scheme, ThermalError, ThermalNetwork, ThermalNode, ThermalSolver,
    CELSIUS_OFFSET, STEFAN_BOLTZMANN,
};

fn env(text: &str) -> Environment {
    Environment::from_toml_str(text, Path::new("test_env.toml")).expect("valid environment")
}

fn rod(name: &str, capacity: f64) -> ThermalNode {
    ThermalNode::new(
        name,
        "rod",
        capacity,
        NodeGeometry::Cylinder {
            diameter: 0.01,
            length: 0.5,
            axis: Vector3::x(),
        },
    )
}

#[test]
fn single_node_in_convection_approaches_air_with_rho_v_cp_over_h_a() {
    // Aluminium rod: rho 2700, cp 962, d 10 mm, l 0.5 m.
    let (d, l, rho, cp, h) = (0.01f64, 0.5f64, 2700.0, 962.0, 25.0);
    let volume = std::f64::consts::PI / 4.0 * d * d * l;
    let capacity = rho * volume * cp;
    let area = std::f64::consts::PI * d * l;
    let tau = capacity / (h * area);
    let net = ThermalNetwork::builder()
        .node(rod("r", capacity))
        .build()
        .unwrap();
    let e = env(&format!(
        "duration = {}\n[initial]\ntemperature_c = 80.0\n[solver]\ndt = {}\n[convection]\nh = {h}\nair_c = 20.0\n",
        3.0 * tau,
        tau / 200.0
    ));
    let sol = ThermalSolver::new(&net, &e).unwrap().solve().unwrap();
    let mut worst: f64 = 0.0;
    for (k, &t) in sol.times().iter().enumerate() {
        let exact = 20.0 + 60.0 * (-t / tau).exp();
        let got = sol.temperatures_at_step(k)[0] - CELSIUS_OFFSET;
        worst = worst.max((got - exact).abs());
    }
    assert!(
        worst < 2e-3,
        "max error {worst} K over 60 K with dt = tau/200"
    );
    // The 1/e time: interpolated temperature at t = tau.
    let at_tau = sol.temperatures_at(tau)[0] - CELSIUS_OFFSET;
    assert!((at_tau - (20.0 + 60.0 / std::f64::consts::E)).abs() < 2e-3);
}

#[test]
fn single_node_in_radiation_reaches_eps_sigma_a_t4_equals_q() {
    let capacity = 50.0;
    let surface = 0.02;
    let projected = 0.005;
    let (eps, a_s, flux) = (0.8, 0.6, 1350.0);
    let node = ThermalNode::new(
        "plate",
        "panel",
        capacity,
        NodeGeometry::Areas { surface, projected },
    )
    .with_optics(a_s, eps);
    let net = ThermalNetwork::builder().node(node).build().unwrap();
    let q = a_s * flux * projected;
    let k = eps * STEFAN_BOLTZMANN * surface;
    let te = (q / k).powf(0.25);
    let e = env(&format!(
        "duration = 20000\n[initial]\ntemperature_c = -150\n[solver]\ndt = 5\n[radiation]\nsink_c = -273.15\n[solar]\nflux = {flux}\ndirection = [0, 0, 1]\nsunrise = 0.0\n"
    ));
    let sol = ThermalSolver::new(&net, &e).unwrap().solve().unwrap();
    let end = *sol
        .temperatures_at_step(sol.times().len() - 1)
        .first()
        .unwrap();
    assert!(
        (end - te).abs() < 1e-6 * te,
        "equilibrium {end} K vs {te} K"
    );
    // Approach: closed form t(T) = C/k [F(T) - F(T0)], F = (ln((Te+T)/(Te-T)) + 2 atan(T/Te)) / (4 Te^3).
    let f = |t: f64| (((te + t) / (te - t)).ln() + 2.0 * (t / te).atan()) / (4.0 * te.powi(3));
    let t0 = -150.0 + CELSIUS_OFFSET;
    for &t_check in &[200.0, 1000.0, 3000.0] {
        let temp = sol.temperatures_at(t_check)[0];
        let t_exact = capacity / k * (f(temp) - f(t0));
        assert!(
            (t_exact - t_check).abs() < 1e-3 * t_check,
            "at {t_check} s the solver has {temp} K, which the closed form reaches at {t_exact} s"
        );
    }
}

fn conduction_chain(scheme: Scheme) -> (ThermalNetwork, Vec<f64>, Vec<f64>) {
    let net = ThermalNetwork::builder()
        .node(rod("a", 10.0))
        .node(rod("b", 25.0))
        .node(rod("c", 5.0))
        .conductance(0, 1, 0.3)
        .conductance(1, 2, 0.05)
        .build()
        .unwrap();
    let e = env(&format!(
        "duration = 3000\n[initial]\ntemperature_c = 0\n[solver]\ndt = 7.3\nscheme = \"{}\"\n[[heaters]]\ntarget = \"node:a\"\npower_w = {{ points = [[0, 2.0], [100, 2.0], [100.5, 0.0]] }}\n",
        match scheme {
            Scheme::Bdf2 => "bdf2",
            _ => "backward_euler",
        }
    ));
    let sol = ThermalSolver::new(&net, &e).unwrap().solve().unwrap();
    let first = sol.temperatures_at_step(0).to_vec();
    let last = sol.temperatures_at_step(sol.times().len() - 1).to_vec();
    (net, first, last)
}

#[test]
fn conduction_only_conserves_energy_and_equalises() {
    for scheme in [Scheme::BackwardEuler, Scheme::Bdf2] {
        let (net, first, last) = conduction_chain(scheme);
        // Heater energy: 2 W for 100 s, then a 0.5 s switch-off ramp. The ramp is a single
        // step right after a breakpoint, which both schemes take as backward Euler: it
        // samples the power at the step's end (0 W), so the scheme's input is 200 J exactly.
        let gained = net.heat_content(&last) - net.heat_content(&first);
        let expected = 200.0;
        assert!(
            (gained - expected).abs() < 1e-9 * expected,
            "{scheme:?}: gained {gained} J, expected {expected} J"
        );
        let spread = last.iter().cloned().fold(f64::MIN, f64::max)
            - last.iter().cloned().fold(f64::MAX, f64::min);
        assert!(spread < 1e-6, "{scheme:?}: final spread {spread} K");
    }
}

fn ramp_error(dt: f64, scheme: Scheme) -> f64 {
    // Convection to an air ramp: T' = (T_air(t) - T)/tau, T_air = 20 - r t;
    // exact T = 20 - r t + r tau (1 - exp(-t/tau)) from T(0) = 20.
    let net = ThermalNetwork::builder()
        .node(rod("r", 100.0))
        .build()
        .unwrap();
    let area = std::f64::consts::PI * 0.01 * 0.5;
    let h = 20.0;
    let tau = 100.0 / (h * area);
    let r = 0.02;
    let e = env(&format!(
        "duration = 600\n[initial]\ntemperature_c = 20\n[convection]\nh = {h}\nair_c = \"ramp:rate={},offset=20\"\n",
        -r
    ));
    let sol = ThermalSolver::new(&net, &e)
        .unwrap()
        .with_step(dt, scheme)
        .solve()
        .unwrap();
    let t = 600.0;
    let exact = 20.0 - r * t + r * tau * (1.0 - (-t / tau).exp());
    (sol.temperatures_at_step(sol.times().len() - 1)[0] - CELSIUS_OFFSET - exact).abs()
}

#[test]
fn halving_the_step_reduces_the_error_by_the_scheme_order() {
    for (scheme, order) in [(Scheme::BackwardEuler, 1.0), (Scheme::Bdf2, 2.0)] {
        let e1 = ramp_error(20.0, scheme);
        let e2 = ramp_error(10.0, scheme);
        let e3 = ramp_error(5.0, scheme);
        let p1 = (e1 / e2).log2();
        let p2 = (e2 / e3).log2();
        assert!(
            (p1 - order).abs() < 0.25 && (p2 - order).abs() < 0.15,
            "{scheme:?}: observed orders {p1:.3}, {p2:.3} (errors {e1:.3e}, {e2:.3e}, {e3:.3e})"
        );
    }
}

#[test]
fn steady_initial_state_balances_the_environment() {
    let node = ThermalNode::new(
        "s",
        "strut",
        30.0,
        NodeGeometry::Areas {
            surface: 0.01,
            projected: 0.003,
        },
    )
    .with_optics(0.97, 0.86);
    let net = ThermalNetwork::builder().node(node).build().unwrap();
    let e = env("duration = 10\n[initial]\nsteady = true\n[radiation]\nsink_c = -273.15\n[earth]\nir_flux = 250\nview_factor = 0.4\n");
    let solver = ThermalSolver::new(&net, &e).unwrap();
    let t0 = solver.initial_temperatures().unwrap()[0];
    let expect = (250.0 * 0.4 / STEFAN_BOLTZMANN).powf(0.25);
    assert!((t0 - expect).abs() < 1e-6, "{t0} vs {expect}");
    assert!(solver.heat_flow(0.0, &[t0])[0].abs() < 1e-9);
}

fn parse_err(text: &str) -> String {
    Environment::from_toml_str(text, Path::new("scenarios/bad.toml"))
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_environment_files_name_the_file_and_the_key() {
    let msg = parse_err(
        "duration = 10\n[initial]\ntemperature_c = 0\n[convection]\nh = 10\nair_c = 0\nwind = 3\n",
    );
    assert!(msg.starts_with("scenarios/bad.toml:7:1:"), "{msg}");
    assert!(msg.contains("wind"), "{msg}");
    let msg =
        parse_err("duration = 10\n[initial]\ntemperature_c = 0\n[convection]\nh = -5\nair_c = 0\n");
    assert!(
        msg.contains("scenarios/bad.toml") && msg.contains("convection.h") && msg.contains("-5"),
        "{msg}"
    );
    let msg = parse_err("duration = 10\n[initial]\ntemperature_c = 0\n[convection]\nh = 5\n");
    assert!(msg.contains("air_c"), "missing history: {msg}");
    let msg = parse_err("duration = 10\n[initial]\ntemperature_c = 0\n[[heaters]]\ntarget = \"node:x\"\npower_w = \"ramp:speed=1\"\n");
    assert!(
        msg.contains("heaters[0].power_w") && msg.contains("speed"),
        "{msg}"
    );
    let msg = parse_err("duration = 10\n[initial]\n");
    assert!(
        msg.contains("temperature_c") && msg.contains("steady"),
        "{msg}"
    );
    let msg = parse_err("duration = 10\n[initial]\ntemperature_c = 0\n[radiation]\nsink_c = \"table:missing.csv\"\n");
    assert!(msg.contains("missing.csv"), "{msg}");
}

#[test]
fn negative_capacity_and_unknown_heater_targets_are_rejected() {
    let err = ThermalNetwork::builder()
        .node(rod("a", -1.0))
        .build()
        .unwrap_err();
    assert!(matches!(err, ThermalError::OutOfRange { .. }));
    assert!(err.to_string().contains("capacity"), "{err}");
    let net = ThermalNetwork::builder()
        .node(rod("a", 1.0))
        .build()
        .unwrap();
    let e = env("duration = 10\n[initial]\ntemperature_c = 0\n[[heaters]]\ntarget = \"group:nope\"\npower_w = 1.0\n");
    let err = ThermalSolver::new(&net, &e).unwrap_err().to_string();
    assert!(
        err.contains("heaters[0].target") && err.contains("nope"),
        "{err}"
    );
}

#[test]
fn shroud_gradient_interpolates_the_sink_along_the_axis() {
    let at = |z: f64, name: &str| {
        ThermalNode::new(
            name,
            "rod",
            5.0,
            NodeGeometry::Areas {
                surface: 0.01,
                projected: 0.0,
            },
        )
        .with_optics(0.0, 0.9)
        .with_position(Vector3::new(0.0, 0.0, z))
    };
    let net = ThermalNetwork::builder()
        .node(at(0.0, "low"))
        .node(at(0.5, "mid"))
        .node(at(1.0, "high"))
        .build()
        .unwrap();
    let e = env("duration = 10\n[initial]\nsteady = true\n[radiation]\nsink_c = -170\ngradient = { axis = [0, 0, 1], top_c = -130 }\n");
    let t = ThermalSolver::new(&net, &e)
        .unwrap()
        .initial_temperatures()
        .unwrap();
    let c: Vec<f64> = t.iter().map(|k| k - CELSIUS_OFFSET).collect();
    for (got, want) in c.iter().zip([-170.0, -150.0, -130.0]) {
        assert!((got - want).abs() < 1e-6, "{c:?}");
    }
}
