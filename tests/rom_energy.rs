//! Energy bookkeeping closes: work by the thermal load = change of kinetic and elastic
//! energy + friction + damping (+ the energy released by a massless element's jumps).

use std::io::Write;

use nalgebra::DMatrix;

use thermal_creak::load::{parse_spec, CycleProfile, LoadProfile};
use thermal_creak::rom::{
    closed_form, Coupling, CreakElement, CreakModel, Dimensionless, EnergyBalance, RunOptions,
    Structure,
};

fn check(e: &EnergyBalance, what: &str) {
    assert!(e.work_thermal.abs() > 1e-6, "{what}: no work {e:?}");
    assert!(e.relative_residual < 1e-6, "{what}: {e:?}");
    assert!(
        e.friction >= 0.0 && e.damping >= 0.0 && e.jump_release >= -1e-12,
        "{what}: {e:?}"
    );
}

#[test]
fn balance_closes_for_every_model_and_load() {
    let mut cyc = CycleProfile::new(6.0, 300.0, 40.0);
    cyc.cycles = 2;
    let mut table = tempfile::NamedTempFile::new().unwrap();
    writeln!(table, "t,x\n0,0\n100,3\n150,3.5\n300,-2\n400,4").unwrap();
    let loads = [
        LoadProfile::ramp(2e-2, 0.0),
        LoadProfile::exp(2.0, 1.78, 100.0),
        LoadProfile::Cycle(cyc),
        parse_spec(&format!("table:{}", table.path().display())).unwrap(),
    ];
    let models = [
        Dimensionless::static_element(1.0, 0.3, 0.8),
        Dimensionless::static_element(2.0, -0.2, 0.6)
            .structure(0.5, None)
            .zeta(0.05),
        Dimensionless::dynamic(1.0, 0.0, 0.8, 1.0),
        Dimensionless::dynamic(3.0, 0.2, 0.7, 0.5)
            .zeta(0.03)
            .gammas(2.0, 0.5),
        Dimensionless::dynamic(1.0, 0.0, 0.8, 1.0)
            .structure(1.0, Some(5.0))
            .zeta(0.02)
            .gammas(1.0, 1.0),
    ];
    for d in &models {
        for load in &loads {
            let run = d
                .model(load.clone())
                .unwrap()
                .run(400.0, RunOptions::default())
                .unwrap();
            assert!(!run.slips.is_empty(), "{d:?} {load:?}");
            check(&run.energy, &format!("{d:?} {load:?}"));
        }
    }
}

#[test]
fn static_jumps_release_the_closed_form_energy() {
    let (kappa, fk) = (1.5, 0.7);
    let model = Dimensionless::static_element(kappa, 0.0, fk)
        .model(LoadProfile::ramp(1e-2, 0.0))
        .unwrap();
    let run = model.run(1000.0, RunOptions::default()).unwrap();
    let n = run.slips.len() as f64;
    let k_eff = kappa / (1.0 + kappa);
    // Per slip: elastic (1 - fk^2)/(2 k_eff) released, fk A_c to friction, the rest jumps.
    let per_slip = (1.0 - fk) * (1.0 - fk) / (2.0 * k_eff);
    assert!((run.energy.jump_release - n * per_slip).abs() < 1e-9 * n);
    let fric = n * fk * closed_form::step(kappa, fk);
    assert!((run.energy.friction - fric).abs() < 1e-9 * n);
    check(&run.energy, "static");
}

#[test]
fn mdof_balance_closes() {
    let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1.0, 0.5, 2.0]));
    let k = DMatrix::from_row_slice(3, 3, &[5.0, -2.0, 0.0, -2.0, 3.5, -1.5, 0.0, -1.5, 1.5]);
    let c = &m * 0.02 + &k * 0.004;
    let el = CreakElement::dynamic(1.0, 1.5, 1.0, 0.7)
        .unwrap()
        .with_damping(0.01, 0.02)
        .unwrap();
    let model = CreakModel::builder(el)
        .coulomb(1.0, 0.7)
        .structure(
            Structure::modal_from_matrices(&m, &c, &k, 2, 3).unwrap(),
            Coupling::new(0.8, 0.05).unwrap(),
        )
        .x1t(LoadProfile::ramp(1e-2, 0.0))
        .x2t(LoadProfile::exp(-1.0, 0.0, 50.0))
        .build()
        .unwrap();
    let run = model.run(1000.0, RunOptions::default()).unwrap();
    assert!(run.slips.len() > 3);
    check(&run.energy, "mdof");
}
