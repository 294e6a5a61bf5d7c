//! Placing a scene whose bodies rotate (frame members, seats) in a quasi-static state: the
//! point bodies by their displacement and velocity, every rotating body (node bodies,
//! rotors, chain segments) by the displacement of its origin and a small rotation vector
//! (world axes) and their rates, as the multi-rate driver's quasi-static model gives them.

use rapier3d_f64::prelude::{Pose, RigidBodyHandle, Rotation, Vector};

use super::frame_assembly::chain_rotation;
use super::linear::BodyKey;
use super::pipeline::CreakPipeline;
use super::seat_joint::PLACEMENT_HOLD_STEPS;
use super::solver::AssemblyMode;
use super::world::CreakWorld;
use super::SceneError;

/// A rotating body's placed state: its block, the reference position of its origin (m),
/// and `[u, theta]`, `[v, omega]` (m, rad; m/s, rad/s; world axes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PlacedBody {
    pub key: BodyKey,
    pub origin: [f64; 3],
    pub displacement: [f64; 6],
    pub velocity: [f64; 6],
}

fn v3(a: &[f64]) -> Vector {
    Vector::new(a[0], a[1], a[2])
}

impl CreakWorld {
    fn body_of(&self, key: BodyKey) -> Option<(RigidBodyHandle, Rotation)> {
        match key {
            BodyKey::Node(i) => Some((
                self.node_body(crate::structure::NodeId(i))?,
                Rotation::IDENTITY,
            )),
            BodyKey::Rotor(i) => Some((self.rotors.get(i).copied().flatten()?, Rotation::IDENTITY)),
            BodyKey::Chain { frame, body } => {
                let (_, f) = self.creak.frames().iter().nth(frame)?;
                Some((*f.bodies().get(body)?, chain_rotation(f.chain())))
            }
        }
    }

    /// Place the scene (at `time`, members and chains at the rest values of `delta_t` and
    /// the chains' gradients as set) with the point nodes at `displacements` moving at
    /// `velocities` (per node; the rotating node bodies' entries are ignored), every
    /// rotating body as `bodies` says, friction joints stuck at their anchors holding
    /// `holding_forces` and seats stuck at theirs. For [`AssemblyMode::ImpulseOnly`] scenes.
    pub(crate) fn place_rotating(
        &mut self,
        time: f64,
        delta_t: &[f64],
        (displacements, velocities): (&[[f64; 3]], &[[f64; 3]]),
        bodies: &[PlacedBody],
        holding_forces: &[f64],
    ) -> Result<(), SceneError> {
        if self.model().solver().assembly != AssemblyMode::ImpulseOnly {
            return Err(SceneError::BadTopology {
                element: "scene".into(),
                message: "quasi-static placement needs the impulse-only assembly".into(),
            });
        }
        let slipping = self.joints().iter().any(|(_, j)| j.state().is_slipping())
            || self
                .creak
                .seats()
                .iter()
                .any(|(_, s)| s.state().is_slipping());
        if slipping {
            return Err(SceneError::BadTopology {
                element: "scene".into(),
                message: "quasi-static placement while a friction joint or seat is slipping".into(),
            });
        }
        let dropped = CreakPipeline::kinetic_energy(&self.bodies);
        let n = self.model().nodes().len();
        for i in 0..n.min(displacements.len()).min(velocities.len()) {
            let Some(h) = self.node_body(crate::structure::NodeId(i)) else {
                continue;
            };
            let (u, v) = (displacements[i], velocities[i]);
            if !u.iter().chain(&v).all(|x| x.is_finite()) {
                return Err(SceneError::Diverged { step: self.steps() });
            }
            let p = self.model().nodes()[i].position;
            let b = self.bodies.get_mut(h).ok_or(SceneError::StaleHandle {
                what: "node rigid body",
            })?;
            b.set_translation(Vector::new(p[0] + u[0], p[1] + u[1], p[2] + u[2]), true);
            b.set_linvel(v3(&v), true);
        }
        for pb in bodies {
            let (u, v) = (pb.displacement, pb.velocity);
            if !u.iter().chain(&v).all(|x| x.is_finite()) {
                return Err(SceneError::Diverged { step: self.steps() });
            }
            let (h, r0) = self.body_of(pb.key).ok_or(SceneError::StaleHandle {
                what: "rotating rigid body",
            })?;
            let b = self.bodies.get_mut(h).ok_or(SceneError::StaleHandle {
                what: "rotating rigid body",
            })?;
            let rot = Rotation::from_scaled_axis(v3(&u[3..])) * r0;
            let origin = v3(&pb.origin) + v3(&u[..3]);
            b.set_position(Pose::from_parts(origin, rot), true);
            // rapier's linear velocity is the centre of mass's.
            let w = v3(&v[3..]);
            let arm = rot * b.local_center_of_mass();
            b.set_linvel(v3(&v[..3]) + w.cross(arm), true);
            b.set_angvel(w, true);
        }
        for seat in self.creak.seats_mut().as_mut_slice() {
            seat.settle_after_placement(PLACEMENT_HOLD_STEPS);
        }
        self.finish_placement(time, delta_t, holding_forces, dropped)
    }
}
