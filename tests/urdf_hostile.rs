//! Hostile input to the URDF loader: input limits (size, markup count, nesting depth,
//! name length), bytes that are not UTF-8, I/O errors, urdf-rs errors, values that
//! overflow downstream, far nodes, long echoed input. Each gets a located error, never a
//! panic, a stack overflow or an unbounded read.

#[path = "../examples/urdf_load_scaling/chain.rs"]
mod chain;
mod urdf_support;

use thermal_creak::structure::StructureError;
use thermal_creak::urdf::{load_file, load_str, Limits, LoadError, LoadErrorKind, Loader};

use urdf_support::{pos, BASE};

fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "`{from}` not in BASE");
    BASE.replacen(from, to, 1)
}

fn err(text: &str) -> LoadError {
    match load_str(text, "test.urdf") {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

fn at(e: &LoadError) -> (u32, u32) {
    (e.line, e.column)
}

#[test]
fn base_document_loads() {
    load_str(BASE, "test.urdf").unwrap();
}

/// `depth` nested `<x>` elements inside link `ground` (which is at depth 2).
fn nested(depth: usize) -> String {
    let inner = format!("{}{}", "<x>".repeat(depth), "</x>".repeat(depth));
    edit(
        "<link name=\"ground\"/>",
        &format!("<link name=\"ground\">{inner}</link>"),
    )
}

#[test]
fn deep_nesting_is_refused_before_urdf_rs() {
    // 16 000 levels overflowed urdf-rs's stack (an abort); the limit is checked on the
    // roxmltree document first. The test thread has the default 2 MiB stack.
    let t = nested(16_000);
    let e = err(&t);
    assert!(
        matches!(
            e.kind,
            LoadErrorKind::Limit {
                what: "nesting depth",
                limit: 64
            }
        ),
        "{e}"
    );
    // <robot> 1, <link> 2: the 63rd <x> is at depth 65.
    assert_eq!(at(&e), pos(&t, "<x>", 62, 0), "{e}");
    // At the limit, the file loads (urdf-rs reads it).
    load_str(&nested(62), "test.urdf").unwrap();
    let e = err(&nested(63));
    assert!(matches!(e.kind, LoadErrorKind::Limit { .. }), "{e}");
}

#[test]
fn markup_count_and_size_limits_are_located() {
    let small = Loader::new().limits(Limits {
        max_elements: 20,
        ..Limits::DEFAULT
    });
    let e = small.load_str(BASE, "test.urdf").unwrap_err();
    assert!(
        matches!(
            e.kind,
            LoadErrorKind::Limit {
                what: "XML start tags",
                limit: 20
            }
        ),
        "{e}"
    );
    // The 21st start tag (the XML declaration is the first).
    let mut tags = BASE
        .match_indices('<')
        .filter(|(i, _)| &BASE[i + 1..i + 2] != "/");
    let (i21, _) = tags.nth(20).unwrap();
    let line = BASE[..i21].matches('\n').count() as u32 + 1;
    assert_eq!(e.line, line, "{e}");
    let tiny = Loader::new().limits(Limits {
        max_bytes: 100,
        ..Limits::DEFAULT
    });
    let e = tiny.load_str(BASE, "test.urdf").unwrap_err();
    assert!(
        matches!(
            e.kind,
            LoadErrorKind::Limit {
                what: "file size, bytes",
                limit: 100
            }
        ),
        "{e}"
    );
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("t.urdf");
    std::fs::write(&p, BASE).unwrap();
    let e = tiny.load_file(&p).unwrap_err();
    assert!(matches!(e.kind, LoadErrorKind::Limit { .. }), "{e}");
    assert_eq!(at(&e), (1, 1));
    Loader::new().load_file(&p).unwrap();
}

#[cfg(unix)]
#[test]
fn an_endless_input_is_read_up_to_the_limit_only() {
    let limits = Limits {
        max_bytes: 1 << 20,
        ..Limits::DEFAULT
    };
    let e = Loader::new()
        .limits(limits)
        .load_file("/dev/zero")
        .unwrap_err();
    assert!(
        matches!(
            e.kind,
            LoadErrorKind::Limit {
                what: "file size, bytes",
                ..
            }
        ),
        "{e}"
    );
    // The default limit too (128 MiB read, then refused).
    let e = load_file("/dev/zero").unwrap_err();
    assert!(matches!(e.kind, LoadErrorKind::Limit { .. }), "{e}");
}

#[test]
fn bytes_that_are_not_utf8_are_located() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("t.urdf");
    let mut bytes = BASE.as_bytes().to_vec();
    let i = BASE.find("cte=\"0\"").unwrap() + 5;
    bytes[i] = 0xFF;
    std::fs::write(&p, &bytes).unwrap();
    let e = load_file(&p).unwrap_err();
    assert_eq!(e.kind, LoadErrorKind::Utf8 { offset: i });
    assert_eq!(at(&e), pos(BASE, "cte=\"0\"", 0, 5));
    let e = load_file(dir.path().join("missing.urdf")).unwrap_err();
    assert!(matches!(e.kind, LoadErrorKind::Io(_)), "{e}");
    assert_eq!(at(&e), (1, 1), "1-based, not 0:0");
}

#[test]
fn urdf_errors_are_placed_on_the_element_at_fault() {
    // A joint type urdf-rs does not know: on the attribute.
    let t = edit("name=\"j3\" type=\"fixed\"", "name=\"j3\" type=\"glued\"");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::InvalidValue { attribute, value, .. } if attribute == "type" && value == "glued"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "glued", 0, 0));
    // A two-number origin.
    let t = edit("<origin xyz=\"-1 0 0\"/>", "<origin xyz=\"-1 0\"/>");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::InvalidValue { attribute, .. } if attribute == "xyz"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "-1 0\"", 0, 0));
    // A bad inertial mass.
    let t = edit(
        "<link name=\"ground\"/>",
        "<link name=\"ground\"><inertial><mass value=\"heavy\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>",
    );
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::InvalidValue { attribute, .. } if attribute == "value"),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "heavy", 0, 0));
    // What only urdf-rs checks: a visual without geometry, on the <visual> element.
    let t = edit(
        "<link name=\"slider\">",
        "<link name=\"slider\"><visual><origin xyz=\"0 0 0\"/></visual>",
    );
    let e = err(&t);
    assert!(matches!(&e.kind, LoadErrorKind::Urdf(_)), "{e}");
    assert_eq!(at(&e), pos(&t, "<visual>", 0, 0), "{e}");
    // A joint limit that is not a number: on its attribute.
    let t = edit("upper=\"0.01\"", "upper=\"wide\"");
    let e = err(&t);
    assert!(matches!(&e.kind, LoadErrorKind::Urdf(_)), "{e}");
    assert_eq!(at(&e), pos(&t, "wide", 0, 0), "{e}");
    // A box with two sizes, deep in a link.
    let t = edit(
        "<link name=\"pin\">",
        "<link name=\"pin\"><collision><geometry><box size=\"1 1\"/></geometry></collision>",
    );
    let e = err(&t);
    assert!(matches!(&e.kind, LoadErrorKind::Urdf(_)), "{e}");
    assert_eq!(at(&e), pos(&t, "1 1\"", 0, 0), "{e}");
    // urdf-rs sees a repeated <collision> once: a good one repeated on two links does not
    // hide a bad one on a third, and a bad one repeated is placed on its first link.
    let good = "<collision><geometry><box size=\"2 2 2\"/></geometry></collision>";
    let bad = "<collision><geometry><box size=\"1 1\"/></geometry></collision>";
    let t = edit("<link name=\"pin\">", &format!("<link name=\"pin\">{good}"));
    let t = t.replacen(
        "<link name=\"slider\">",
        &format!("<link name=\"slider\">{good}"),
        1,
    );
    let t = t.replacen(
        "<link name=\"ground\"/>",
        &format!("<link name=\"ground\">{bad}</link>"),
        1,
    );
    let e = err(&t);
    assert!(matches!(&e.kind, LoadErrorKind::Urdf(_)), "{e}");
    assert_eq!(at(&e), pos(&t, "1 1\"", 0, 0), "{e}");
    let t = edit("<link name=\"pin\">", &format!("<link name=\"pin\">{bad}"));
    let t = t.replacen(
        "<link name=\"slider\">",
        &format!("<link name=\"slider\">{bad}"),
        1,
    );
    let e = err(&t);
    assert!(matches!(&e.kind, LoadErrorKind::Urdf(_)), "{e}");
    assert_eq!(at(&e), pos(&t, "1 1\"", 0, 0), "{e}");
}

#[test]
fn echoed_input_is_capped() {
    let huge = "n".repeat(10_000_000);
    // A 10 MB link name: refused by the name limit, without echoing it.
    let t = edit("<link name=\"pin\">", &format!("<link name=\"{huge}\">"));
    let e = err(&t);
    assert!(
        matches!(
            e.kind,
            LoadErrorKind::Limit {
                what: "name length, bytes",
                limit: 256
            }
        ),
        "{e}"
    );
    assert!(e.to_string().len() < 400, "{}", e.to_string().len());
    // A 10 MB value, a 10 MB reference and a 10 MB attribute name.
    for (from, to) in [
        ("cte=\"0\"", format!("cte=\"{huge}\"")),
        ("ref=\"pin\"", format!("ref=\"{huge}\"")),
        ("cte=\"0\"", format!("cte=\"0\" {huge}=\"1\"")),
    ] {
        let e = err(&edit(from, &to));
        let msg = e.to_string();
        assert!(msg.len() < 1000, "{}: {}", msg.len(), &msg[..200]);
        assert!(msg.contains("... (10000000 bytes)"), "{msg}");
    }
}

#[test]
fn products_that_overflow_are_named() {
    // E A = inf: an overflow, not "a mechanism", and inf is shown as inf.
    let t = edit(
        "youngs_modulus=\"1e10\" area=\"1e-4\" cte=\"0\"",
        "youngs_modulus=\"1e300\" area=\"1e300\" cte=\"0\"",
    );
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::Structure(StructureError::NonPhysical {
            item,
            parameter,
            value,
            ..
        }) => {
            assert_eq!(item, "bar2");
            assert_eq!(*parameter, "axial rigidity E A");
            assert_eq!(*value, f64::INFINITY);
        }
        k => panic!("{k:?}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("= inf") && !msg.contains("NaN") && !msg.contains("mechanism"),
        "{msg}"
    );
    assert_eq!(at(&e), pos(&t, "<link name=\"bar2\"", 0, 0));
    // mu N = inf.
    let t = edit(
        "static_force=\"10\" kinetic_ratio=\"0.8\"",
        "mu_static=\"1e300\" normal_load=\"1e300\" kinetic_ratio=\"0.8\"",
    );
    let e = err(&t);
    match &e.kind {
        LoadErrorKind::NonPhysical {
            attribute, value, ..
        } => {
            assert_eq!(attribute, "mu_static");
            assert_eq!(*value, f64::INFINITY);
        }
        k => panic!("{k:?}"),
    }
    assert_eq!(at(&e), pos(&t, "1e300\" normal", 0, 0));
    // Coordinates that overflow: on the <origin> that placed the node.
    let t = edit("<origin xyz=\"1 0 0\"/>", "<origin xyz=\"1e308 0 0\"/>")
        .replace("<origin xyz=\"-1 0 0\"/>", "<origin xyz=\"1e308 0 0\"/>");
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::Structure(StructureError::NonPhysical { parameter: "position", value, .. }) if value.abs() > 1e6),
        "{e}"
    );
    assert!(!e.to_string().contains("NaN"), "{e}");
}

#[test]
fn a_far_node_does_not_switch_off_the_closure_check() {
    // A node 1e200 m away and a closure 1 mm off: the closure is refused (its tolerance
    // is 1e-6 (1 + r) m at its own distance r, not at the far node's).
    let far = "<link name=\"far_bar\"><creak:member group=\"g\" youngs_modulus=\"1e10\" area=\"1e-4\" cte=\"0\" density=\"100\"/></link>\n  <link name=\"far\"/>\n  <joint name=\"jf1\" type=\"fixed\"><parent link=\"ground\"/><child link=\"far_bar\"/></joint>\n  <joint name=\"jf2\" type=\"fixed\"><origin xyz=\"1e200 0 0\"/><parent link=\"far_bar\"/><child link=\"far\"/></joint>\n  <creak:closure id=\"c\"";
    let t = edit("<creak:closure id=\"c\"", far).replace(
        "a=\"bar2\" b=\"ground\"",
        "a=\"bar2\" b=\"ground\" at_b=\"0 0.001 0\"",
    );
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::ClosureMismatch { id, .. } if id == "c"),
        "{e}"
    );
    // Without the mismatch the far node itself is refused, on its origin.
    let t = edit("<creak:closure id=\"c\"", far);
    let e = err(&t);
    assert!(
        matches!(&e.kind, LoadErrorKind::Structure(StructureError::NonPhysical { item, parameter: "position", value, .. }) if item == "far" && *value == 1e200),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "1e200", 0, 0));
}

#[test]
fn inconsistent_boundaries_are_placed_on_the_support_or_the_boundary() {
    let t = edit(
        "<creak:structure t_ref=\"293.15\"/>",
        "<creak:structure t_ref=\"293.15\" boundary=\"free\"/>",
    );
    let e = err(&t);
    assert!(
        matches!(
            &e.kind,
            LoadErrorKind::Structure(StructureError::Boundary {
                boundary: "free",
                ..
            })
        ),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "xyz\"/>", 0, 0));
    let t = edit("  <creak:support ref=\"ground\" fix=\"xyz\"/>\n", "")
        .replace("  <creak:support ref=\"pin\" fix=\"yz\"/>\n", "")
        .replace(
            "t_ref=\"293.15\"/>",
            "t_ref=\"293.15\" boundary=\"supported\"/>",
        );
    let e = err(&t);
    assert!(
        matches!(
            &e.kind,
            LoadErrorKind::Structure(StructureError::Boundary {
                boundary: "supported",
                ..
            })
        ),
        "{e}"
    );
    assert_eq!(at(&e), pos(&t, "supported\"", 0, 0));
}

#[test]
fn large_generated_chains_load_with_their_counts() {
    use chain::{chain_urdf, Chain};
    let s = load_str(&chain_urdf(Chain::Line, 3000), "line.urdf").unwrap();
    assert_eq!(s.nodes().len(), 3001);
    assert_eq!(s.members().len(), 3000);
    assert_eq!(s.supports().len(), 3001);
    let s = load_str(&chain_urdf(Chain::Ladder, 1000), "ladder.urdf").unwrap();
    assert_eq!(s.nodes().len(), 2002);
    assert_eq!(s.members().len(), 4001);
    assert_eq!(s.closures().len(), 2000);
    // The last node of the ladder is 1000 m out along x.
    let last = s.node_by_name("a1000").unwrap();
    assert_eq!(s.node(last).position.x, 1000.0);
}

#[test]
fn many_sensors_resolve() {
    // Sensors are resolved through a name index: 3000 thermocouples on a 3000-bay line.
    use chain::{chain_urdf, Chain};
    let line = chain_urdf(Chain::Line, 3000);
    let mut t = String::new();
    for (i, piece) in line.split("<creak:member").enumerate() {
        if i > 0 {
            t.push_str(&format!(
                "<creak:thermocouple name=\"tc{}\"/><creak:member",
                i - 1
            ));
        }
        t.push_str(piece);
    }
    let s = load_str(&t, "line.urdf").unwrap();
    assert_eq!(s.sensors().len(), 3000);
    assert_eq!(s.sensors()[2999].name(), "tc2999");
}
