//! The lumped network built from a Structure: capacities, junction elimination, fittings.

use std::path::Path;

use thermal_creak::structure::{
    FixedDofs, MemberDesc, NodeDesc, Section, StructureBuilder, SupportDesc, ThermalProps,
};
use thermal_creak::thermal::{network_from_structure, Environment, ThermalError, ThermalSolver};

fn props(cp: f64, k: f64) -> ThermalProps {
    ThermalProps {
        specific_heat: Some(cp),
        conductivity: Some(k),
        emissivity: Some(0.5),
        absorptivity: Some(0.5),
        ..ThermalProps::default()
    }
}

/// Two aluminium bars in series joined at a bare node (no fitting), plus a fitting at the
/// far end; the bare junction is eliminated exactly.
fn two_bars(fitting: bool) -> thermal_creak::structure::Structure {
    let section = Section::new(70e9, 1e-4, 23e-6, 2700.0);
    let mut b = StructureBuilder::new("two_bars");
    let mut end = NodeDesc::new("end", [2.0, 0.0, 0.0]).mass(0.2);
    if fitting {
        end = end.thermal(ThermalProps {
            specific_heat: Some(500.0),
            surface_area: Some(1e-3),
            emissivity: Some(0.5),
            absorptivity: Some(0.5),
            ..ThermalProps::default()
        });
    }
    let n0 = b.add_node(NodeDesc::new("base", [0.0, 0.0, 0.0]));
    let n1 = b.add_node(NodeDesc::new("mid", [1.0, 0.0, 0.0]));
    let n2 = b.add_node(end);
    b.add_member(MemberDesc::new("bar1", n0, n1, section).thermal(props(962.0, 200.0)));
    b.add_member(MemberDesc::new("bar2", n1, n2, section).thermal(props(962.0, 200.0)));
    b.add_support(SupportDesc::fixed(n0, FixedDofs::ALL));
    b.add_support(SupportDesc::fixed(n1, FixedDofs::parse("yz").unwrap()));
    b.add_support(SupportDesc::fixed(n2, FixedDofs::parse("yz").unwrap()));
    b.build().expect("valid structure")
}

#[test]
fn members_become_nodes_with_rho_a_l_cp_and_series_conductance() {
    let s = two_bars(false);
    let (net, map) = network_from_structure(&s, None).unwrap();
    assert_eq!(net.nodes().len(), 2);
    assert_eq!(map.members, vec![Some(0), Some(1)]);
    assert_eq!(map.held_temperature, None);
    let c = 2700.0 * 1e-4 * 1.0 * 962.0;
    assert!((net.nodes()[0].capacity - c).abs() < 1e-9);
    // Junction "mid": two half-bars k A / (L/2) = 0.04 W/K each in series = 0.02 W/K,
    // i.e. centre-to-centre conduction k A / L.
    let g: Vec<f64> = net.conductances().iter().map(|c| c.g).collect();
    assert_eq!(g.len(), 1);
    assert!((g[0] - 200.0 * 1e-4 / 1.0).abs() < 1e-12, "{g:?}");
}

#[test]
fn fittings_join_the_network_and_energy_is_conserved() {
    let s = two_bars(true);
    let env = Environment::from_toml_str(
        "duration = 5000\n[initial]\ntemperature_c = 0\n[solver]\ndt = 20\n[[heaters]]\ntarget = \"node:bar1\"\npower_w = { points = [[0, 1.0], [500, 1.0], [520, 0.0]] }\n",
        Path::new("heat.toml"),
    )
    .unwrap();
    let (net, map) = network_from_structure(&s, Some(&env)).unwrap();
    assert_eq!(net.nodes().len(), 3);
    assert_eq!(map.fittings[2], Some(2));
    let sol = ThermalSolver::new(&net, &env).unwrap().solve().unwrap();
    let first = sol.temperatures_at_step(0);
    let last = sol.temperatures_at_step(sol.times().len() - 1);
    let gained = net.heat_content(last) - net.heat_content(first);
    assert!((gained - 500.0).abs() < 1e-8, "{gained}");
    let temps = map.member_temperatures(last);
    assert!(
        temps[0] > temps[1] && temps[1] > last[2],
        "heat flows from bar1 to the fitting: {temps:?} {last:?}"
    );
}

#[test]
fn a_missing_slot_names_the_item_and_the_reason() {
    let section = Section::new(70e9, 1e-4, 23e-6, 2700.0);
    let mut b = StructureBuilder::new("bare");
    let n0 = b.add_node(NodeDesc::new("a", [0.0, 0.0, 0.0]));
    let n1 = b.add_node(NodeDesc::new("b", [1.0, 0.0, 0.0]));
    b.add_member(
        MemberDesc::new("strut", n0, n1, section).thermal(ThermalProps {
            specific_heat: Some(900.0),
            ..ThermalProps::default()
        }),
    );
    b.add_support(SupportDesc::fixed(n0, FixedDofs::ALL));
    b.add_support(SupportDesc::fixed(n1, FixedDofs::ALL));
    let s = b.build().unwrap();
    let env = Environment::from_toml_str(
        "duration = 10\n[initial]\ntemperature_c = 0\n[radiation]\nsink_c = -273.15\n",
        Path::new("space.toml"),
    )
    .unwrap();
    let err = network_from_structure(&s, Some(&env)).unwrap_err();
    assert!(
        matches!(
            err,
            ThermalError::MissingProperty {
                slot: "emissivity",
                ..
            }
        ),
        "{err}"
    );
    assert!(err.to_string().contains("strut"));
}
