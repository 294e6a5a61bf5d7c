//! The scene's one linear assembly seen through its two consumers: the linear reference
//! model (`scene::LinearTruss`) and the multi-rate driver's quasi-static model
//! (`driver::QuasiStatic`). With the same penalty on the stuck joint and the restraint
//! they are the same linear statics, reached by two load paths (a per-member load vector
//! against the affine map of the channel temperatures) and two solvers (LU against
//! Cholesky with refinement), so they must agree to round-off; and the linear model's
//! member forces must balance the joint's holding force. Measured: displacements within
//! 4.4e-11, holding forces within 7.5e-11 and the pin's balance within 6.2e-11 (relative).

use thermal_creak::driver::QuasiStatic;
use thermal_creak::friction::Coulomb;
use thermal_creak::scene::{FrictionJointModel, LinearTruss, SceneMember, SceneModel};

/// Penalty of the quasi-static model's rigid anchors, relative to the stiffest member.
const PENALTY: f64 = 1e6;

/// Two free nodes, each held by three non-coplanar struts to the ground (two channels,
/// mixed expansion), a pretensioned cable between them, a roller on the slider's z and a
/// laterally locked friction joint from pin to slider along a skew axis.
fn model() -> SceneModel {
    let mut b = SceneModel::builder();
    let pin = b.add_node([0.0, 0.0, 0.0], 1.0);
    let slider = b.add_node([0.3, 0.1, 0.05], 2.0);
    let grounds = [
        [-1.0, 0.2, 0.1],
        [0.1, -1.0, 0.3],
        [0.2, 0.3, -1.0],
        [1.3, 0.0, 0.2],
        [0.4, 1.1, 0.0],
        [0.1, 0.2, 1.2],
    ];
    for (i, p) in grounds.iter().enumerate() {
        let g = b.add_fixed_node(*p);
        let node = if i < 3 { pin } else { slider };
        let k = 1e6 * (1.0 + 0.3 * i as f64);
        b.add_member(SceneMember::strut(g, node, k).thermal(1e-5 * (1.0 + i as f64), i % 2));
    }
    b.add_member(SceneMember::cable(pin, slider, 2e5, 50.0).thermal(3e-6, 1));
    b.add_restraint(slider, [false, false, true]);
    let law = Coulomb::new(1e3, 8e2).unwrap();
    b.add_friction_joint(FrictionJointModel::new(
        pin,
        slider,
        [1.0, 2.0, -0.5],
        Box::new(law),
    ));
    b.build().unwrap()
}

#[test]
fn linear_truss_and_quasi_static_statics_agree() {
    let model = model();
    let kmax = model
        .members()
        .iter()
        .map(|m| m.stiffness)
        .fold(0.0, f64::max);
    let lin = LinearTruss::new(&model, PENALTY * kmax);
    let qs = QuasiStatic::new(&model).unwrap();
    assert_eq!(lin.dofs.len(), qs.ndof());
    let mut f = Vec::new();
    for delta_t in [[1.0, 0.0], [0.0, 1.0], [20.0, -7.5]] {
        let u_lin = lin.solve_static(&model, &delta_t).unwrap().unwrap();
        let u_qs = qs.solve(&delta_t, &[0.0]);
        let scale = u_lin.amax();
        assert!(scale > 0.0);
        let diff = (&u_lin - &u_qs).amax() / scale;
        assert!(
            diff < 1e-9,
            "dT {delta_t:?}: displacements differ by {diff:e}"
        );
        // The joint's holding force: the quasi-static model's against the penalty spring's
        // force in the linear solution (pin minus slider along the axis).
        qs.joint_forces(&u_qs, &[0.0], &mut f);
        let axis = model.joints()[0].axis;
        let (p, s) = (lin.dof(0, 0).unwrap(), lin.dof(1, 0).unwrap());
        let rel: f64 = (0..3)
            .map(|c| (u_lin[p + c] - u_lin[s + c]) * axis[c])
            .sum();
        let hold = PENALTY * kmax * rel;
        assert!(
            (f[0] - hold).abs() <= 1e-9 * hold.abs(),
            "dT {delta_t:?}: holding force {} N against {hold} N",
            f[0]
        );
        // Equilibrium of the pin along the slip axis (the lateral locks act across it):
        // its three struts and the cable balance the joint force `-F s`.
        let mut along = -hold;
        for i in [0, 1, 2, 6] {
            let n = lin.member_force(&model, i, &u_lin, &delta_t).unwrap();
            let (_, e) = model.member_geometry(i).unwrap();
            // Tension pulls each end towards the other: `+N e` on end a, `-N e` on end b.
            let sign = if model.members()[i].a.index() == 0 {
                1.0
            } else {
                -1.0
            };
            along += sign * n * (0..3).map(|c| e[c] * axis[c]).sum::<f64>();
        }
        eprintln!(
            "dT {delta_t:?}: displacements {diff:.1e}, holding force {} N vs {hold} N, pin balance {along:.1e} N",
            f[0]
        );
        assert!(
            along.abs() < 1e-9 * hold.abs(),
            "dT {delta_t:?}: pin out of balance by {along} N along the axis"
        );
    }
}
