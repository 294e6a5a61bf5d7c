//! Seats in the rapier scene: a ball in a socket and a pin in a clevis, with friction
//! moments proportional to the normal load (`mu N r`), moments applied directly to a node
//! body whose rotations are free. (The member-driven normal load, `NormalSource::Members`,
//! is not tested here yet: see docs/seats.md, "Still short".)

use rapier3d_f64::prelude::*;
use thermal_creak::friction::{Coulomb, NormalLoad, StickSlip};
use thermal_creak::scene::{CreakPipeline, SeatJointBuilder, SeatKind};

const DT: f64 = 1e-4;
const INERTIA: f64 = 1e-2;

/// A rapier world with a fixed socket at the origin, a ball node (1 kg, rotations free)
/// at the origin, and the creak pipeline.
struct Rig {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    ccd: CCDSolver,
    physics: PhysicsPipeline,
    params: IntegrationParameters,
    creak: CreakPipeline,
    socket: RigidBodyHandle,
    ball: RigidBodyHandle,
}

impl Rig {
    fn new() -> Self {
        let mut bodies = RigidBodySet::new();
        let socket = bodies.insert(RigidBodyBuilder::fixed());
        let ball = bodies.insert(Self::node([0.0, 0.0, 0.0], 1.0, true));
        Self {
            bodies,
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            ccd: CCDSolver::new(),
            physics: PhysicsPipeline::new(),
            params: IntegrationParameters {
                dt: DT,
                num_solver_iterations: 4,
                num_internal_pgs_iterations: 4,
                ..IntegrationParameters::default()
            },
            creak: CreakPipeline::new(),
            socket,
            ball,
        }
    }

    fn node(p: [f64; 3], mass: f64, rotates: bool) -> RigidBody {
        let b = RigidBodyBuilder::dynamic()
            .translation(Vector::new(p[0], p[1], p[2]))
            .additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                mass,
                Vector::splat(INERTIA),
            ))
            .can_sleep(false);
        if rotates {
            b.build()
        } else {
            b.lock_rotations().build()
        }
    }

    /// One step with torque `torque` on the ball and temperatures `temps`.
    fn step(&mut self, torque: [f64; 3], temps: &[f64]) {
        let b = self.bodies.get_mut(self.ball).unwrap();
        b.reset_torques(false);
        b.add_torque(Vector::new(torque[0], torque[1], torque[2]), true);
        self.creak
            .before_step(
                temps,
                &self.bodies,
                &mut self.impulse_joints,
                &mut self.multibody_joints,
            )
            .unwrap();
        self.physics.step(
            Vector::ZERO,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
        self.creak
            .after_step(&self.params, &self.bodies, &self.impulse_joints)
            .unwrap();
    }

    fn seat(&self) -> &thermal_creak::scene::SeatJoint {
        self.creak.seats().iter().next().unwrap().1
    }
}

fn unit(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

fn scale(v: [f64; 3], s: f64) -> [f64; 3] {
    [v[0] * s, v[1] * s, v[2] * s]
}

fn cos_angle(a: [f64; 3], b: [f64; 3]) -> f64 {
    let (a, b) = (unit(a), unit(b));
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// mu_s 0.2, mu_k 0.16, ball radius 5 mm, N = 1780 N: Ms = 1.78 N m.
fn ball_law(normal: f64) -> Coulomb {
    Coulomb::load_dependent(NormalLoad::new(0.2, 0.16, 0.005, 0.0).unwrap(), normal)
}

#[test]
fn ball_breaks_away_at_mu_n_r_along_the_moment_and_resticks() {
    let mut rig = Rig::new();
    let law = ball_law(1780.0);
    let ms = 0.2 * 1780.0 * 0.005;
    let mk = 0.16 * 1780.0 * 0.005;
    let seat = SeatJointBuilder::new(rig.socket, rig.ball, SeatKind::Ball, Box::new(law));
    rig.creak
        .insert_seat(seat, &rig.bodies, &mut rig.impulse_joints)
        .unwrap();
    // Phase A: a moment growing at 1 N m/s along a direction off every joint axis (a box
    // limit per axis would hold it to |M| = 1.6 Ms).
    let u1 = unit([1.0, 0.9, -0.4]);
    let rate = 1.0;
    let mut broke = None;
    for k in 1..=30_000u64 {
        let t = k as f64 * DT;
        rig.step(scale(u1, rate * t), &[]);
        if rig.seat().state().is_slipping() {
            broke = Some(rig.seat().pending_event().unwrap().clone());
            break;
        }
    }
    let ev = broke.expect("the ball never broke away");
    let m_break = rate * ev.breakaway_time;
    assert!(
        (m_break / ms - 1.0).abs() < 5e-3,
        "breakaway at {m_break} N m, mu_s N r = {ms}"
    );
    assert!(
        (ev.force_before / ms - 1.0).abs() < 5e-3,
        "{}",
        ev.force_before
    );
    // Slip under the applied moment for 20 ms, then drop the moment to half the kinetic
    // limit: the ball decelerates and sticks again.
    let a0 = rig.seat().angles();
    let mut stuck_at = None;
    for k in 0..40_000u64 {
        let m = if k < 200 { ms * 1.05 } else { 0.5 * mk };
        rig.step(scale(u1, m), &[]);
        if k >= 200 && !rig.seat().state().is_slipping() {
            stuck_at = Some(k);
            break;
        }
    }
    assert!(stuck_at.is_some(), "the ball never stuck again");
    let a1 = rig.seat().angles();
    let turned = [a1[0] - a0[0], a1[1] - a0[1], a1[2] - a0[2]];
    // It slid along the moment: the ball turned along +u1, so the socket's rotation
    // relative to the ball (the joint angles) is along -u1.
    assert!(cos_angle(turned, u1) < -0.9999, "slid along {turned:?}");
    let ev = rig.seat().events()[0].clone();
    assert_eq!(ev.direction, StickSlip::SlipPositive);
    assert!(ev.step > 0.0);
    // Phase B: the moment now turns to a new direction and grows again: a fresh breakaway
    // at Ms (the anchor holds the new angles), sliding along the new moment.
    let u2 = unit([-0.3, 0.5, 1.0]);
    let t0 = rig.creak.time();
    let a2 = rig.seat().angles();
    let mut second = None;
    for k in 1..=30_000u64 {
        let m = rate * k as f64 * DT;
        rig.step(scale(u2, m), &[]);
        if rig.seat().state().is_slipping() {
            second = Some(rig.creak.time() - t0);
            break;
        }
    }
    let t2 = second.expect("no second breakaway");
    assert!(
        (rate * t2 / ms - 1.0).abs() < 5e-3,
        "second breakaway at {}",
        rate * t2
    );
    for _ in 0..200 {
        rig.step(scale(u2, ms * 1.05), &[]);
    }
    let a3 = rig.seat().angles();
    let turned = [a3[0] - a2[0], a3[1] - a2[1], a3[2] - a2[2]];
    assert!(cos_angle(turned, u2) < -0.9999, "slid along {turned:?}");
}

#[test]
fn stuck_ball_does_not_creep() {
    let mut rig = Rig::new();
    let law = ball_law(1780.0);
    let seat = SeatJointBuilder::new(rig.socket, rig.ball, SeatKind::Ball, Box::new(law));
    rig.creak
        .insert_seat(seat, &rig.bodies, &mut rig.impulse_joints)
        .unwrap();
    // Load to 90 % of the limit, settle, then hold for 10 s (1e5 steps).
    let ms = 0.2 * 1780.0 * 0.005;
    let u = unit([0.2, -1.0, 0.7]);
    for _ in 0..100 {
        rig.step(scale(u, 0.9 * ms), &[]);
    }
    let a0 = rig.seat().angles();
    let steps = 100_000u64;
    for _ in 0..steps {
        rig.step(scale(u, 0.9 * ms), &[]);
    }
    assert_eq!(rig.seat().state(), StickSlip::Stick);
    let a1 = rig.seat().angles();
    let drift =
        ((a1[0] - a0[0]).powi(2) + (a1[1] - a0[1]).powi(2) + (a1[2] - a0[2]).powi(2)).sqrt();
    let per_hour = drift * 3600.0 / (steps as f64 * DT);
    assert!(per_hour < 1e-12, "creep {per_hour} rad per hour");
    println!("ball seat stuck at 0.9 Ms: drift {drift:e} rad in 10 s ({per_hour:e} rad/h)");
}

#[test]
fn pin_breaks_away_about_its_axis_only() {
    let mut rig = Rig::new();
    let law = Coulomb::new(2.0, 1.6).unwrap();
    let axis = unit([0.0, 1.0, 1.0]);
    let seat = SeatJointBuilder::new(rig.socket, rig.ball, SeatKind::Pin { axis }, Box::new(law));
    rig.creak
        .insert_seat(seat, &rig.bodies, &mut rig.impulse_joints)
        .unwrap();
    // A large moment normal to the pin is carried by the clevis; the moment about the pin
    // grows at 1 N m/s and breaks the pin away at its static moment.
    let normal = unit([0.0, 1.0, -1.0]);
    let mut broke = None;
    for k in 1..=30_000u64 {
        let t = k as f64 * DT;
        let m = [
            normal[0] * 50.0 + axis[0] * t,
            normal[1] * 50.0 + axis[1] * t,
            normal[2] * 50.0 + axis[2] * t,
        ];
        rig.step(m, &[]);
        if rig.seat().state().is_slipping() {
            broke = Some(t);
            break;
        }
    }
    let t = broke.expect("the pin never slipped");
    assert!((t / 2.0 - 1.0).abs() < 5e-3, "pin slipped at {t} N m");
}
