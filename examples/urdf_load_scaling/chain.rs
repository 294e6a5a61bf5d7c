//! Generated chain trusses for load-time scaling (shared by the `urdf_load_scaling`
//! example and the loader's large-input tests).

use std::fmt::Write;

/// Which chain to generate.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(dead_code)]
pub enum Chain {
    /// A line of bars along x: per bay one node link, one member link, two fixed joints
    /// and a `fix="yz"` support (node 0 fixed in xyz).
    Line,
    /// A planar ladder with diagonals in the xy plane: per bay two nodes, two rails, a
    /// rung and a diagonal, two of them reached by `<creak:closure>`; every node fixed in
    /// z, the first two in the plane.
    Ladder,
}

const MEMBER: &str =
    r#"<creak:member group="g" youngs_modulus="7e10" area="1e-4" cte="2.3e-5" density="2700"/>"#;

/// The URDF text of a chain of `bays` bays.
pub fn chain_urdf(chain: Chain, bays: usize) -> String {
    let mut s = String::with_capacity(bays * 700 + 200);
    s.push_str("<?xml version=\"1.0\"?>\n<robot name=\"chain\" xmlns:creak=\"https://thermal-creak.dev/urdf/1\">\n  <creak:structure t_ref=\"293.15\"/>\n");
    match chain {
        Chain::Line => line(&mut s, bays),
        Chain::Ladder => ladder(&mut s, bays),
    }
    s.push_str("</robot>\n");
    s
}

fn link(s: &mut String, name: &str, body: &str) {
    let _ = writeln!(s, "  <link name=\"{name}\">{body}</link>");
}

fn joint(s: &mut String, parent: &str, child: &str, xyz: [f64; 3]) {
    let _ = writeln!(
        s,
        "  <joint name=\"{parent}_to_{child}\" type=\"fixed\"><origin xyz=\"{} {} {}\"/><parent link=\"{parent}\"/><child link=\"{child}\"/></joint>",
        xyz[0], xyz[1], xyz[2]
    );
}

fn support(s: &mut String, node: &str, fix: &str) {
    let _ = writeln!(s, "  <creak:support ref=\"{node}\" fix=\"{fix}\"/>");
}

fn line(s: &mut String, bays: usize) {
    let fitting = "<creak:fitting mass=\"0.1\"/>";
    for i in 0..=bays {
        link(s, &format!("n{i}"), fitting);
        support(s, &format!("n{i}"), if i == 0 { "xyz" } else { "yz" });
    }
    for i in 0..bays {
        let (a, m, b) = (format!("n{i}"), format!("bar{i}"), format!("n{}", i + 1));
        link(s, &m, MEMBER);
        joint(s, &a, &m, [0.0; 3]);
        joint(s, &m, &b, [1.0, 0.0, 0.0]);
    }
}

fn ladder(s: &mut String, bays: usize) {
    let fitting = "<creak:fitting mass=\"0.1\"/>";
    for i in 0..=bays {
        for side in ["a", "b"] {
            let n = format!("{side}{i}");
            link(s, &n, fitting);
            let fix = match (i, side) {
                (0, "a") => "xyz",
                (0, _) => "xz",
                _ => "z",
            };
            support(s, &n, fix);
        }
    }
    // Tree: a0 -> rung0 -> b0; a_i -> rail_a_i -> a_{i+1}; b_i -> rail_b_i -> b_{i+1};
    // rung_{i+1} hangs from a_{i+1} and diag_i from a_i, both closed on b_{i+1}.
    link(s, "rung0", MEMBER);
    joint(s, "a0", "rung0", [0.0; 3]);
    joint(s, "rung0", "b0", [0.0, 1.0, 0.0]);
    for i in 0..bays {
        let j = i + 1;
        for side in ["a", "b"] {
            let m = format!("rail_{side}{i}");
            link(s, &m, MEMBER);
            joint(s, &format!("{side}{i}"), &m, [0.0; 3]);
            joint(s, &m, &format!("{side}{j}"), [1.0, 0.0, 0.0]);
        }
        let (rung, diag) = (format!("rung{j}"), format!("diag{i}"));
        link(s, &rung, MEMBER);
        joint(s, &format!("a{j}"), &rung, [0.0; 3]);
        link(s, &diag, MEMBER);
        joint(s, &format!("a{i}"), &diag, [0.0; 3]);
        let _ = writeln!(
            s,
            "  <creak:closure id=\"close_{rung}\" a=\"{rung}\" b=\"b{j}\" at_a=\"0 1 0\"/>\n  <creak:closure id=\"close_{diag}\" a=\"{diag}\" b=\"b{j}\" at_a=\"1 1 0\"/>"
        );
    }
}
