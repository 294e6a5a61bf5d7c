//! Every class of malformed input gives a typed error with its line:column.

mod urdf_support;

use thermal_creak::structure::StructureError;
use thermal_creak::urdf::{load_str, LoadError, LoadErrorKind};

use urdf_support::{pos, BASE};

fn err(text: &str) -> LoadError {
    match load_str(text, "test.urdf") {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "`{from}` not in BASE");
    BASE.replacen(from, to, 1)
}

fn at(e: &LoadError) -> (u32, u32) {
    (e.line, e.column)
}

#[test]
fn base_document_loads() {
    let s = load_str(BASE, "test.urdf").unwrap();
    assert_eq!(s.members().len(), 2);
    assert_eq!(s.friction_joints().len(), 1);
    assert_eq!(s.closures().len(), 1);
}

#[test]
fn malformed_xml() {
    let t = edit("<link name=\"pin\">", "<link name=\"pin\"><oops>");
    let e = err(&t);
    assert!(matches!(e.kind, LoadErrorKind::Xml(_)), "{e}");
    // roxmltree reports the mismatched closing tag on the same line.
    assert_eq!(e.line, pos(&t, "<oops>", 0, 0).0);
    assert!(e.to_string().starts_with("test.urdf:8:"), "{e}");
}

#[test]
fn unknown_link_reference_in_joint() {
    let t = edit("<child link=\"pin\"/>", "<child link=\"pim\"/>");
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::UnknownReference {
            name, attribute, ..
        } => {
            assert_eq!(name, "pim");
            assert_eq!(attribute, "link");
        }
        k => panic!("{k:?}"),
    }
    assert_eq!(at(&e), pos(&t, "pim\"", 0, 0));
    assert!(e.to_string().contains("unknown link `pim`"), "{e}");
}

#[test]
fn unknown_link_reference_in_closure_and_support() {
    let t = edit("b=\"ground\"", "b=\"groud\"");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::UnknownReference { name, .. } if name == "groud"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "groud", 0, 0));
    let t = edit("ref=\"pin\"", "ref=\"pinn\"");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::UnknownReference { name, .. } if name == "pinn"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "pinn", 0, 0));
}

#[test]
fn missing_required_attribute() {
    let t = edit(
        "youngs_modulus=\"1e10\" area=\"1e-4\" cte=\"0\"",
        "area=\"1e-4\" cte=\"0\"",
    );
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::MissingAttribute { element, attribute } => {
            assert_eq!(element, "creak:member");
            assert_eq!(attribute, "youngs_modulus");
        }
        k => panic!("{k:?}"),
    }
    assert_eq!(at(&e), pos(&t, "<creak:member", 1, 0));
    let t = edit("<creak:structure t_ref=\"293.15\"/>", "<creak:structure/>");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::MissingAttribute { attribute, .. } if attribute == "t_ref"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<creak:structure", 0, 0));
}

fn assert_nonphysical(from: &str, to: &str, attr: &str, needle: &str) {
    let t = edit(from, to);
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::NonPhysical { attribute, .. } => assert_eq!(attribute, attr, "{e}"),
        k => panic!("{to}: {k:?}"),
    }
    assert_eq!(at(&e), pos(&t, needle, 0, 0), "{e}");
}

#[test]
fn non_physical_values() {
    assert_nonphysical(
        "youngs_modulus=\"1e10\" area=\"1e-4\" cte=\"1e-5\"",
        "youngs_modulus=\"0\" area=\"1e-4\" cte=\"1e-5\"",
        "youngs_modulus",
        "0\" area",
    );
    assert_nonphysical(
        "area=\"1e-4\" cte=\"1e-5\"",
        "area=\"-2e-4\" cte=\"1e-5\"",
        "area",
        "-2e-4",
    );
    assert_nonphysical(
        "density=\"100\" length",
        "density=\"-1\" length",
        "density",
        "-1\" length",
    );
    assert_nonphysical("length=\"1\"", "length=\"0\"", "length", "0\"/>");
    assert_nonphysical(
        "kinetic_ratio=\"0.8\"",
        "kinetic_ratio=\"1.2\"",
        "kinetic_ratio",
        "1.2",
    );
    assert_nonphysical(
        "kinetic_ratio=\"0.8\"",
        "kinetic_ratio=\"0\"",
        "kinetic_ratio",
        "0\"/>\n  </joint>",
    );
    assert_nonphysical(
        "static_force=\"10\"",
        "static_force=\"-10\"",
        "static_force",
        "-10",
    );
    assert_nonphysical(
        "<link name=\"pin\"><creak:fitting mass=\"1\"/>",
        "<link name=\"pin\"><creak:fitting mass=\"-1\"/>",
        "mass",
        "-1\"/>",
    );
}

#[test]
fn kinetic_above_static() {
    let t = edit("kinetic_ratio=\"0.8\"", "kinetic_force=\"12\"");
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::KineticExceedsStatic {
            joint,
            kinetic,
            static_force,
        } => {
            assert_eq!(joint, "fj");
            assert_eq!(*kinetic, 12.0);
            assert_eq!(*static_force, 10.0);
        }
        k => panic!("{k:?}"),
    }
    assert_eq!(at(&e), pos(&t, "12\"", 0, 0));
    // Coefficient form: mu_k > mu_s.
    let t = edit(
        "static_force=\"10\" kinetic_ratio=\"0.8\"",
        "mu_static=\"0.1\" mu_kinetic=\"0.2\" normal_load=\"100\"",
    );
    let e = err(&t);
    assert!(
        matches!(e.kind, LoadErrorKind::KineticExceedsStatic { .. }),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "0.2\"", 0, 0));
}

#[test]
fn duplicated_names() {
    let t = edit("<link name=\"bar2\">", "<link name=\"bar1\">");
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::Duplicate {
            what,
            name,
            first_line,
        } => {
            assert_eq!(*what, "link");
            assert_eq!(name, "bar1");
            assert_eq!(*first_line, 5);
        }
        k => panic!("{k:?}"),
    }
    assert_eq!(at(&e), pos(&t, "bar1\">", 1, 0));
    let t = edit("<joint name=\"j3\"", "<joint name=\"j1\"");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::Duplicate { what: "joint", .. }),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "j1\"", 1, 0));
}

#[test]
fn mechanism_reports_its_free_node() {
    let t = edit("  <creak:support ref=\"pin\" fix=\"yz\"/>\n", "");
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::Structure(StructureError::Mechanism {
            node, direction, ..
        }) => {
            assert!(node == "pin" || node == "slider", "{node}");
            assert!(direction[0].abs() < 1e-9, "{direction:?}");
        }
        k => panic!("{k:?}"),
    }
    let expect = pos(&t, "<link name=\"pin\"", 0, 0);
    let expect_s = pos(&t, "<link name=\"slider\"", 0, 0);
    assert!(at(&e) == expect || at(&e) == expect_s, "{e}");
    assert!(e.to_string().contains("mechanism"), "{e}");
}

#[test]
fn disconnected_tree_has_two_roots() {
    let t = edit(
        "<link name=\"ground\"/>",
        "<link name=\"ground\"/>\n  <link name=\"orphan\"/>",
    );
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::Topology { item, message } => {
            assert_eq!(item, "orphan");
            assert!(message.contains("2 root links"), "{message}");
        }
        k => panic!("{k:?}"),
    }
    assert_eq!(at(&e), pos(&t, "<link name=\"orphan\"", 0, 0));
}

#[test]
fn member_with_one_end_and_bare_prismatic() {
    let t = edit("  <creak:closure id=\"c\" a=\"bar2\" b=\"ground\"/>\n", "");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::Topology { item, .. } if item == "bar2"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<link name=\"bar2\"", 0, 0));
    let t = edit(
        "    <creak:friction static_force=\"10\" kinetic_ratio=\"0.8\"/>\n",
        "",
    );
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::Topology { item, .. } if item == "fj"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<joint name=\"fj\"", 0, 0));
}

#[test]
fn closure_frames_must_coincide() {
    let t = edit(
        "a=\"bar2\" b=\"ground\"",
        "a=\"bar2\" b=\"ground\" at_b=\"0 0.01 0\"",
    );
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::ClosureMismatch { id, distance, .. } => {
            assert_eq!(id, "c");
            assert!((distance - 0.01).abs() < 1e-12);
        }
        k => panic!("{k:?}"),
    }
    assert_eq!(at(&e), pos(&t, "<creak:closure", 0, 0));
}

#[test]
fn typos_and_bad_numbers() {
    let t = edit(
        "youngs_modulus=\"1e10\" area=\"1e-4\" cte=\"1e-5\"",
        "youngs_modulu=\"1e10\" area=\"1e-4\" cte=\"1e-5\"",
    );
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::UnknownAttribute { attribute, .. } if attribute == "youngs_modulu"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "youngs_modulu=", 0, 0));
    let t = edit(
        "<creak:fitting mass=\"1\"/></link>\n  <link name=\"slider\">",
        "<creak:fiting mass=\"1\"/></link>\n  <link name=\"slider\">",
    );
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::UnexpectedElement { name, .. } if name == "fiting"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<creak:fiting", 0, 0));
    let t = edit("cte=\"1e-5\"", "cte=\"abc\"");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::InvalidValue { value, .. } if value == "abc"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "abc", 0, 0));
}

#[test]
fn other_namespace_versions_are_refused() {
    let t = BASE.replace(
        "https://thermal-creak.dev/urdf/1",
        "https://thermal-creak.dev/urdf/2",
    );
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::UnsupportedNamespace { uri } if uri.ends_with("/2")),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<creak:structure", 0, 0));
}

#[test]
fn length_declared_wrong() {
    let t = edit("length=\"1\"", "length=\"1.5\"");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::Structure(StructureError::LengthMismatch { item, .. }) if item == "bar1"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<link name=\"bar1\"", 0, 0));
}

#[test]
fn builder_reports_disconnected_structures() {
    use thermal_creak::structure::*;
    let sec = Section::new(1e9, 1e-4, 0.0, 100.0);
    let mut b = StructureBuilder::new("d");
    let a = b.add_node(NodeDesc::new("a", [0.0, 0.0, 0.0]));
    let c = b.add_node(NodeDesc::new("c", [1.0, 0.0, 0.0]));
    b.add_node(NodeDesc::new("lonely", [2.0, 0.0, 0.0]));
    b.add_member(MemberDesc::new("m", a, c, sec));
    b.add_support(SupportDesc::fixed(a, FixedDofs::ALL));
    match b.build() {
        Err(StructureError::Disconnected { count, example, .. }) => {
            assert_eq!(count, 1);
            assert_eq!(example, "lonely");
        }
        other => panic!("{other:?}"),
    }
}

// ---- Sensors (creak:accelerometer, creak:strain_gauge, creak:thermocouple,
// creak:displacement_gauge inside a link) ----

const PIN_LINK: &str = "<link name=\"pin\"><creak:fitting mass=\"1\"/></link>";

fn with_pin_sensor(xml: &str) -> String {
    edit(
        PIN_LINK,
        &format!("<link name=\"pin\"><creak:fitting mass=\"1\"/>{xml}</link>"),
    )
}

#[test]
fn sensors_load_in_file_order_with_their_targets() {
    use thermal_creak::structure::SensorKind;
    use thermal_creak::structure::SensorTarget;
    let t = with_pin_sensor(
        r#"<creak:accelerometer name="a_pin" direction="2 0 0" band="5 8000" filter_order="4" noise_rms="0.01"/><creak:thermocouple name="tc_pin" band="0 10"/>"#,
    )
    .replacen(
        "density=\"100\" length=\"1\"/>",
        "density=\"100\" length=\"1\"/>\n    <creak:strain_gauge name=\"sg1\"/><creak:displacement_gauge name=\"d1\" direction=\"1 0 0\" at=\"0.25\"/>",
        1,
    );
    let s = load_str(&t, "test.urdf").unwrap();
    let names: Vec<&str> = s.sensors().iter().map(|x| x.name()).collect();
    assert_eq!(names, ["sg1", "d1", "a_pin", "tc_pin"]);
    let a = s.sensor_by_name("a_pin").unwrap();
    assert_eq!(a.spec.band, Some([5.0, 8000.0]));
    assert_eq!(a.spec.filter_order, Some(4));
    assert_eq!(a.spec.noise_rms, 0.01);
    assert_eq!(a.direction, Some([1.0, 0.0, 0.0]));
    assert_eq!(a.target, SensorTarget::Node(s.node_by_name("pin").unwrap()));
    assert!(matches!(
        s.sensor_by_name("sg1").unwrap().target,
        SensorTarget::Member(m) if m == s.member_by_name("bar1").unwrap()
    ));
    match s.sensor_by_name("d1").unwrap().target {
        SensorTarget::Point { fraction, .. } => assert_eq!(fraction, 0.25),
        t => panic!("{t:?}"),
    }
    assert!(matches!(
        s.sensor_by_name("tc_pin").unwrap().spec.kind,
        SensorKind::Thermocouple { ref link } if link == "pin"
    ));
}

#[test]
fn sensor_missing_name_or_direction() {
    let t = with_pin_sensor(r#"<creak:accelerometer direction="1 0 0"/>"#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::MissingAttribute { element, attribute } if element == "creak:accelerometer" && attribute == "name"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<creak:accelerometer", 0, 0));
    let t = with_pin_sensor(r#"<creak:displacement_gauge name="d"/>"#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::MissingAttribute { attribute, .. } if attribute == "direction"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<creak:displacement_gauge", 0, 0));
}

#[test]
fn sensor_bad_values_are_placed_on_their_attribute() {
    // Malformed numbers.
    let t = with_pin_sensor(r#"<creak:accelerometer name="a" direction="1 0" />"#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::InvalidValue { attribute, .. } if attribute == "direction"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "1 0\"", 0, 0));
    let t = with_pin_sensor(r#"<creak:accelerometer name="a" direction="1 0 0" band="5"/>"#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::InvalidValue { attribute, .. } if attribute == "band"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "band=\"5", 0, 6));
    let t = with_pin_sensor(r#"<creak:thermocouple name="t" filter_order="two"/>"#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::InvalidValue { attribute, .. } if attribute == "filter_order"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "two", 0, 0));
    // Out-of-range values.
    for (xml, field, needle) in [
        (
            r#"<creak:accelerometer name="a" direction="0 0 0"/>"#,
            "direction",
            "0 0 0",
        ),
        (
            r#"<creak:accelerometer name="a" direction="1 0 0" band="8000 5"/>"#,
            "band",
            "8000 5",
        ),
        (
            r#"<creak:accelerometer name="a" direction="1 0 0" noise_rms="-1"/>"#,
            "noise_rms",
            "-1",
        ),
        (
            r#"<creak:thermocouple name="t" filter_order="30"/>"#,
            "filter_order",
            "30",
        ),
        (
            r#"<creak:thermocouple name="bad name"/>"#,
            "name",
            "bad name",
        ),
        (
            r#"<creak:accelerometer name="a" direction="1 0 0" at="0.5"/>"#,
            "at",
            "0.5",
        ),
    ] {
        let t = with_pin_sensor(xml);
        let e = err(&t);
        match &e.kind {
            LoadErrorKind::Structure(StructureError::InvalidSensor { field: f, .. }) => {
                assert_eq!(*f, field, "{e}")
            }
            k => panic!("{xml}: {k:?}"),
        }
        assert_eq!(at(&e), pos(&t, needle, 0, 0), "{xml}: {e}");
        assert!(e.to_string().starts_with("test.urdf:"), "{e}");
    }
}

#[test]
fn sensor_unknown_attribute_wrong_link_and_duplicate() {
    let t = with_pin_sensor(r#"<creak:strain_gauge name="s" direction="1 0 0"/>"#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::UnknownAttribute { element, attribute, .. } if element == "strain_gauge" && attribute == "direction"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "direction=", 0, 0));
    // A strain gauge measures a member, not a node.
    let t = with_pin_sensor(r#"<creak:strain_gauge name="s"/>"#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::Structure(StructureError::SensorPlacement { sensor, link, .. }) if sensor == "s" && link == "pin"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "<creak:strain_gauge", 0, 0));
    let t = with_pin_sensor(
        r#"<creak:thermocouple name="x"/><creak:accelerometer name="x" direction="1 0 0"/>"#,
    );
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::Duplicate { what: "sensor", name, .. } if name == "x"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "x\" direction", 0, 0));
    // `sensor` is a URDF/SDF element name: the extension does not use it.
    let t = with_pin_sensor(r#"<creak:sensor name="x"/>"#);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::UnexpectedElement { name, .. } if name == "sensor"),
        "{e}"
    );
}
