//! A pretensioned cable inserted into rapier sets the user owns
//! (`ThermalMemberBuilder::cable`, `CreakPipeline::insert_member`), stepped by the user's
//! own loop: a body held between an inert strut and a cable that is warmed until it goes
//! slack. Closed forms: the assembled tension `(P - k_c alpha L dT) k_s / (k_s + k_c)`, slack
//! at `dT = P / (k_c alpha L)`.

mod user_loop_support;

use rapier3d_f64::prelude::{
    ImpulseJointSet, IntegrationParameters, MultibodyJointSet, RigidBodyBuilder, RigidBodySet,
    Vector,
};
use thermal_creak::scene::{CreakPipeline, SceneError, ThermalMemberBuilder};
use user_loop_support::UserLoop;

const K_STRUT: f64 = 1e5; // N/m
const K_CABLE: f64 = 1e5; // N/m
const PRETENSION: f64 = 10.0; // N
const ALPHA_L: f64 = 1e-5; // m/K, the cable's free elongation per kelvin
const RATE: f64 = 1.0; // K/s after the settling time
const SETTLE: f64 = 0.05; // s at the reference temperature (critically damped)
const DT: f64 = 1e-4;

#[test]
fn a_warmed_cable_unloads_and_goes_slack_at_the_closed_form_temperature() {
    let mut bodies = RigidBodySet::new();
    let ground = bodies.insert(RigidBodyBuilder::fixed());
    let mass = bodies.insert(
        RigidBodyBuilder::dynamic()
            .translation(Vector::new(1.0, 0.0, 0.0))
            .additional_mass(1.0)
            .lock_rotations()
            .enabled_translations(true, false, false)
            // The pipeline's requirement: a sleeping body does not see its members'
            // rest lengths move.
            .can_sleep(false),
    );
    let (mut impulse_joints, mut multibody_joints) =
        (ImpulseJointSet::new(), MultibodyJointSet::new());
    let mut creak = CreakPipeline::new();
    // Critical damping of the 1 kg body on both springs, in the strut.
    let c = 2.0 * ((K_STRUT + K_CABLE) * 1.0_f64).sqrt();
    let strut = ThermalMemberBuilder::new(ground, mass, K_STRUT).damping(c);
    creak
        .insert_member(strut, &bodies, &mut impulse_joints)
        .unwrap();
    // A negative pretension is refused with its parameter.
    let bad = ThermalMemberBuilder::cable(ground, mass, K_CABLE, -1.0);
    match creak.insert_member(bad, &bodies, &mut impulse_joints) {
        Err(SceneError::OutOfRange { parameter, .. }) => {
            assert_eq!(parameter, "thermal_member.pretension")
        }
        other => panic!("{other:?}"),
    }
    let cable = ThermalMemberBuilder::cable(ground, mass, K_CABLE, PRETENSION).thermal(ALPHA_L, 1);
    let cable = creak
        .insert_member(cable, &bodies, &mut impulse_joints)
        .unwrap();

    // The pipeline's requirement: at least 4 internal PGS iterations, so that rows hold.
    let params = IntegrationParameters {
        dt: DT,
        num_internal_pgs_iterations: 4,
        ..IntegrationParameters::default()
    };
    let mut user = UserLoop::new(params);
    let mut slack_at = None;
    let mut tension_at_5k = None;
    let steps = ((SETTLE + 12.0 / RATE) / DT) as u64;
    for k in 1..=steps {
        let t = k as f64 * DT;
        let delta_t = [0.0, RATE * (t - SETTLE).max(0.0)];
        user.step(
            &mut creak,
            &delta_t,
            &mut bodies,
            &mut impulse_joints,
            &mut multibody_joints,
        );
        let m = creak.members().get(cable).unwrap();
        if tension_at_5k.is_none() && delta_t[1] >= 5.0 {
            let (e, _) = m.elongation(&bodies).unwrap();
            tension_at_5k = Some(m.elastic_force(e));
        }
        if slack_at.is_none() && !m.is_taut() {
            slack_at = Some(delta_t[1]);
        }
    }
    // Half-way to slack, the cable carries half its assembled pretension, less its share
    // of the strut's damper force (k_s / (k_s + k_c) c v = 2.2e-3 N at 1 K/s; measured
    // 2.49778 N against 2.5 N).
    let share = K_STRUT / (K_STRUT + K_CABLE);
    let expected = (PRETENSION - K_CABLE * ALPHA_L * 5.0) * share;
    let tension = tension_at_5k.unwrap();
    assert!(
        (tension - expected).abs() < 1e-3 * expected,
        "tension at 5 K {tension} N vs {expected} N"
    );
    // Slack where the free elongation has taken up the pretension, within the damper's lag
    // (c k_c rate / (k_s (k_s + k_c)) = 4.5e-3 K; measured 9.9955 K) and a step of the ramp.
    let slack = slack_at.expect("the cable never went slack");
    let closed = PRETENSION / (K_CABLE * ALPHA_L);
    eprintln!("tension at 5 K {tension} N (closed form {expected}); slack at {slack} K ({closed})");
    assert!(
        (slack - closed).abs() < 1e-3 * closed,
        "slack at {slack} K vs {closed} K"
    );
    // Slack, it carries nothing.
    let m = creak.members().get(cable).unwrap();
    let (e, _) = m.elongation(&bodies).unwrap();
    assert_eq!(m.elastic_force(e), 0.0);
}
