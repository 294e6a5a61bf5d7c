//! `creak sweep plan`: the drawn values, how they land in the case inputs, and bad specs
//! refused with exit status 2 before anything is written or run.

mod sweep_support;

use std::path::Path;

use sweep_support::{creak, plan, plan_args, root};
use thermal_creak::sweep::{CaseTexts, PlanBuilder, PreparedSweep, SweepError, SweepPlan};

const ELEMENT: &str = "urdf/creak_element.urdf";
const RAMP: &str = "scenarios/creak_element_ramp.toml";

/// Case `k`'s inputs of `plan`, written and opened again as `creak sweep run` does.
fn case_texts(plan: &SweepPlan, k: usize) -> CaseTexts {
    let dir = tempfile::tempdir().unwrap();
    plan.write(dir.path()).unwrap();
    PreparedSweep::open(dir.path())
        .unwrap()
        .case_texts(k)
        .unwrap()
}

fn builder(load: &str) -> PlanBuilder {
    PlanBuilder::new(root().join(ELEMENT), root().join(load))
}

#[test]
fn cases_depend_on_the_seed_and_index_only_and_the_plan_reads_back() {
    let build = |n: usize, seed: u64| {
        builder(RAMP)
            .samples(n)
            .seed(seed)
            .vary("joints.*.static_force=lognormal(sigma=0.2)")
            .vary("joints.element.kinetic_ratio=uniform(0.85,0.98)")
            .build()
            .unwrap()
    };
    let (a, b, c) = (build(3, 11), build(5, 11), build(3, 12));
    assert_eq!(
        a.cases[..],
        b.cases[..3],
        "case k is the same in a larger sweep"
    );
    assert_ne!(
        a.cases[0].values, c.cases[0].values,
        "another seed draws other values"
    );
    for case in &b.cases {
        let fs = case.values["joints.element.static_force"];
        let fk = case.values["joints.element.kinetic_ratio"];
        assert!(fs > 0.0 && (0.85..0.98).contains(&fk), "{case:?}");
    }
    let dir = tempfile::tempdir().unwrap();
    b.write(dir.path()).unwrap();
    let back = SweepPlan::read(dir.path()).unwrap();
    assert_eq!(back, b, "the plan reads back bit for bit");
    assert_eq!(
        build(5, 11).to_toml(),
        b.to_toml(),
        "planning is deterministic"
    );
    let prepared = PreparedSweep::open(dir.path()).unwrap();
    let texts = prepared.case_texts(2).unwrap();
    let fs = b.cases[2].values["joints.element.static_force"];
    assert!(
        texts
            .structure
            .contains(&format!("static_force=\"{fs:?}\"")),
        "case 2's structure states its static friction"
    );
}

#[test]
fn selectors_groups_shared_draws_and_inserted_attributes() {
    let p = builder(RAMP)
        .samples(4)
        .seed(3)
        .vary("members.*.density=lognormal(sigma=0.1, shared)")
        .vary("members.group:pin_path.cte=normal(rel=0.05)")
        .vary("joints.element.tangential_stiffness=loguniform(1e6, 1e8)")
        .build()
        .unwrap();
    let names: Vec<&str> = p.parameters.iter().map(|q| q.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "members.k1_bar.density",
            "members.k2_bar.density",
            "members.k1_bar.cte",
            "joints.element.tangential_stiffness"
        ]
    );
    for c in &p.cases {
        let v = &c.values;
        assert_eq!(
            v["members.k1_bar.density"], v["members.k2_bar.density"],
            "shared: one factor"
        );
        assert!((1e6..1e8).contains(&v["joints.element.tangential_stiffness"]));
    }
    assert_ne!(p.cases[0].values["members.k1_bar.cte"], 1e-5);
    let texts = case_texts(&p, 0);
    let k = p.cases[0].values["joints.element.tangential_stiffness"];
    assert!(
        texts.structure.contains(&format!(
            "<creak:friction tangential_stiffness=\"{k:?}\" static_force=\"10\""
        )),
        "an absent attribute is added: {}",
        texts.structure
    );
    let base = std::fs::read_to_string(root().join(ELEMENT)).unwrap();
    assert_eq!(
        texts.structure.lines().count(),
        base.lines().count(),
        "line numbers are kept"
    );
}

#[test]
fn environment_and_load_parameters() {
    // IPEX sunrise: the sun's elevation (45 deg in the file) and the Earth IR flux.
    let p = PlanBuilder::new(
        root().join("urdf/ipex.urdf"),
        root().join("scenarios/ipex_sunrise.toml"),
    )
    .samples(3)
    .seed(9)
    .vary("environment.sun_angle=uniform(40,50)")
    .vary("environment.earth.ir_flux=normal(rel=0.1)")
    .build()
    .unwrap();
    assert_eq!(p.parameters[0].unit, "deg");
    assert!((p.parameters[0].base.unwrap() - 45.0).abs() < 1e-6);
    let texts = case_texts(&p, 1);
    let env =
        thermal_creak::thermal::Environment::from_toml_str(&texts.load, Path::new("case.toml"))
            .unwrap();
    let d = env.solar.as_ref().unwrap().direction;
    let elevation = d.z.asin().to_degrees();
    assert!((elevation - p.cases[1].values["environment.sun_angle"]).abs() < 1e-9);
    assert!(d.y.abs() < 1e-12 && d.x < 0.0, "azimuth kept: {d:?}");
    // An instrumented load naming its environment: the case gets its own copy.
    let p = PlanBuilder::new(
        root().join("urdf/mode.urdf"),
        root().join("scenarios/mode_convection_instrumented.toml"),
    )
    .samples(2)
    .vary("environment.convection.h=uniform(50,150)")
    .vary("run.damping_ratio=uniform(0.01,0.02)")
    .build()
    .unwrap();
    let texts = case_texts(&p, 0);
    assert!(texts.load.contains("environment = \"environment.toml\""));
    let h = p.cases[0].values["environment.convection.h"];
    assert!(texts.environment.unwrap().contains(&format!("h = {h:?}")));
    // A prescribed load SPEC key.
    let p = builder(RAMP)
        .samples(2)
        .vary("temperature.uniform.rate=uniform(5,20)")
        .build()
        .unwrap();
    assert_eq!(p.parameters[0].unit, "K/s");
    assert_eq!(p.parameters[0].base, Some(10.0));
}

/// `creak sweep plan ...` must exit 2 with a message holding every `needles`, and write
/// nothing.
fn refused(structure: &str, load: &str, samples: usize, vary: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    let a = plan_args(structure, load, samples, 1, vary, &out);
    let o = creak().args(&a).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{vary:?}: {err}");
    for n in needles {
        assert!(err.contains(n), "{vary:?}: `{n}` not in: {err}");
    }
    assert!(!out.exists(), "nothing is written");
}

#[test]
fn bad_specs_exit_2_naming_the_spec() {
    refused(
        ELEMENT,
        RAMP,
        4,
        &["joints.nope.static_force=lognormal(sigma=0.2)"],
        &[
            "joints.nope.static_force=lognormal(sigma=0.2)",
            "no friction joint `nope`",
            "element",
        ],
    );
    refused(
        ELEMENT,
        RAMP,
        4,
        &["joints.*.static_foce=lognormal(sigma=0.2)"],
        &["static_foce", "not a variable attribute", "static_force"],
    );
    refused(
        ELEMENT,
        RAMP,
        4,
        &["joints.*.static_force=lognormal(sigma=-0.2)"],
        &[
            "joints.*.static_force=lognormal(sigma=-0.2)",
            "`sigma` = -0.2",
            "(0, inf)",
        ],
    );
    refused(
        ELEMENT,
        RAMP,
        0,
        &["joints.*.static_force=lognormal(sigma=0.2)"],
        &["--samples", "0", "1 to"],
    );
    refused(
        "urdf/nope.urdf",
        RAMP,
        4,
        &["joints.*.static_force=lognormal(sigma=0.2)"],
        &["urdf/nope.urdf", "cannot read"],
    );
    refused(
        ELEMENT,
        RAMP,
        4,
        &["environment.sun_angle=uniform(40,50)"],
        &["prescribes temperatures", "environment.sun_angle"],
    );
    refused(
        ELEMENT,
        RAMP,
        4,
        &["run.damping_ratio=uniform(0.01,0.02)"],
        &["no `run.damping_ratio`", "write it there"],
    );
    refused(
        ELEMENT,
        RAMP,
        4,
        &[
            "joints.*.static_force=lognormal(sigma=0.2)",
            "joints.element.static_force=uniform(5,6)",
        ],
        &["drawn by `joints.*.static_force=lognormal(sigma=0.2)` too"],
    );
}

#[test]
fn a_distribution_giving_fk_above_fs_is_refused_with_its_spec() {
    // The creak element with its kinetic friction as a force: Fk = 8 N, Fs drawn below it.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join(ELEMENT))
        .unwrap()
        .replace("kinetic_ratio=\"0.8\"", "kinetic_force=\"8\"");
    let urdf = dir.path().join("element_fk.urdf");
    std::fs::write(&urdf, text).unwrap();
    let spec = "joints.element.static_force=uniform(5,9)";
    refused(
        urdf.to_str().unwrap(),
        RAMP,
        20,
        &[spec],
        &[
            spec,
            "kinetic friction 8 N exceeds static friction",
            "joints.element.static_force` =",
        ],
    );
    // A kinetic ratio above 1 (Fk > Fs) on the shipped element.
    let spec = "joints.element.kinetic_ratio=uniform(0.9,1.2)";
    refused(ELEMENT, RAMP, 20, &[spec], &[spec, "kinetic_ratio"]);
    // The library error names the case.
    let e = PlanBuilder::new(&urdf, root().join(RAMP))
        .samples(20)
        .vary("joints.element.static_force=uniform(5,9)")
        .build()
        .unwrap_err();
    assert!(
        matches!(e, SweepError::Case { .. }) && e.is_bad_input(),
        "{e}"
    );
}

#[test]
fn plan_refuses_an_existing_plan() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sweep");
    plan(
        ELEMENT,
        RAMP,
        2,
        1,
        &["joints.*.static_force=lognormal(sigma=0.2)"],
        &out,
    );
    let a = plan_args(
        ELEMENT,
        RAMP,
        2,
        1,
        &["joints.*.static_force=lognormal(sigma=0.2)"],
        &out,
    );
    let o = creak().args(&a).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("plan.toml exists"));
}
