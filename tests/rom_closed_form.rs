//! The integrated models reproduce the closed forms of spec section 3.

use std::f64::consts::PI;

use thermal_creak::load::LoadProfile;
use thermal_creak::rom::{closed_form, Dimensionless, RunOptions, SlipEnd};

#[test]
fn static_element_ramp_matches_every_closed_form() {
    for &(kappa, alpha_r, fk) in &[
        (1.0, 0.3, 0.96),
        (5.0, 0.3, 0.96),
        (1.0, 0.0, 0.8),
        (2.5, -0.4, 0.5),
    ] {
        let c_t = 1e-3;
        let model = Dimensionless::static_element(kappa, alpha_r, fk)
            .model(LoadProfile::ramp(c_t, 0.0))
            .unwrap();
        let cr = closed_form::xi1t_cr(kappa, alpha_r);
        let between = closed_form::load_between_slips(kappa, alpha_r, fk);
        let t_end = (cr + 10.5 * between) / c_t;
        let run = model.run(t_end, RunOptions::default()).unwrap();
        assert_eq!(run.slips.len(), 11, "kappa {kappa}");
        let first = &run.slips[0];
        assert!((first.x1t - cr).abs() < 1e-6 * cr, "{} vs {cr}", first.x1t);
        assert!(
            (first.x1t - cr).abs() < 1e-9 * cr,
            "breakaway located to 1e-9: {} vs {cr}",
            first.x1t
        );
        let a_c = closed_form::step(kappa, fk);
        for (k, s) in run.slips.iter().enumerate() {
            assert!(
                (s.step - a_c).abs() < 1e-6 * a_c,
                "slip {k}: step {} vs {a_c}",
                s.step
            );
            assert_eq!(s.direction, 1.0);
            assert_eq!(s.duration, 0.0);
            assert!((s.force_after - fk).abs() < 1e-9);
        }
        for w in run.slips.windows(2) {
            let d = w[1].x1t - w[0].x1t;
            assert!(
                (d - between).abs() < 1e-6 * between,
                "spacing {d} vs {between}"
            );
        }
        // Creak frequency from the mean slip period.
        let n = run.slips.len() - 1;
        let period = (run.slips[n].t - run.slips[0].t) / n as f64;
        let wc = closed_form::creak_frequency(1.0, c_t, kappa, alpha_r, fk);
        assert!((2.0 * PI / period - wc).abs() < 1e-6 * wc);
        // Energy: every slip releases (Fs^2 - Fk^2)/(2 k_eff) of elastic energy.
        assert!(run.energy.relative_residual < 1e-9, "{:?}", run.energy);
    }
}

#[test]
fn dynamic_element_with_kappa_equal_mu_doubles_the_step() {
    let (kappa, fk) = (1.0, 0.8);
    let model = Dimensionless::dynamic(kappa, 0.0, fk, kappa)
        .model(LoadProfile::ramp(1e-9, 1.999_999))
        .unwrap();
    let run = model.run(3000.0, RunOptions::default()).unwrap();
    assert_eq!(run.slips.len(), 1);
    let s = &run.slips[0];
    assert_eq!(s.end, SlipEnd::Stick);
    assert!((s.x1t - closed_form::xi1t_cr(kappa, 0.0)).abs() < 1e-6);
    assert!((s.duration - PI).abs() < 1e-6, "duration {}", s.duration);
    let step2 = closed_form::dynamic_matched_step(kappa, fk);
    assert!(
        (s.step - step2).abs() < 1e-6 * step2,
        "step {} vs {step2}",
        s.step
    );
    let jump = closed_form::dynamic_accel_jump(kappa, fk);
    assert!(
        (s.accel_jump_start - jump).abs() < 1e-6,
        "{} vs {jump}",
        s.accel_jump_start
    );
    // Just before re-sticking dx'' = -jump; it returns to zero: a second jump of the same size.
    assert!(
        (s.accel_jump_end - jump).abs() < 1e-6,
        "{}",
        s.accel_jump_end
    );
    assert!(
        (s.force_after - (1.0 - 2.0 * (1.0 - fk))).abs() < 1e-6,
        "{}",
        s.force_after
    );
    assert!(run.energy.relative_residual < 1e-6, "{:?}", run.energy);
}

#[test]
fn dynamic_element_creaks_at_half_the_static_frequency() {
    let (kappa, fk, c_t) = (1.0, 0.8, 1e-5);
    let load = LoadProfile::ramp(c_t, 0.0);
    let stat = Dimensionless::static_element(kappa, 0.0, fk)
        .model(load.clone())
        .unwrap();
    let dynm = Dimensionless::dynamic(kappa, 0.0, fk, kappa)
        .model(load)
        .unwrap();
    let t_end = (closed_form::xi1t_cr(kappa, 0.0)
        + 8.5 * closed_form::load_between_slips(kappa, 0.0, fk))
        / c_t;
    let rs = stat.run(t_end, RunOptions::default()).unwrap();
    let rd = dynm.run(t_end, RunOptions::default()).unwrap();
    assert_eq!(rs.slips.len(), 9);
    assert_eq!(
        rd.slips.len(),
        5,
        "{:?}",
        rd.slips.iter().map(|s| s.x1t).collect::<Vec<_>>()
    );
    let ps = (rs.slips[8].t - rs.slips[0].t) / 8.0;
    let pd = (rd.slips[4].t - rd.slips[0].t) / 4.0;
    assert!((pd / ps - 2.0).abs() < 1e-3, "{}", pd / ps);
    // Under a rising load the step is slightly above 2 A_c.
    for s in &rd.slips {
        assert!(s.step >= 2.0 * closed_form::step(kappa, fk) * (1.0 - 1e-9));
        assert!(s.step < 2.0 * closed_form::step(kappa, fk) * 1.01);
    }
    assert!(rd.energy.relative_residual < 1e-6, "{:?}", rd.energy);
}
