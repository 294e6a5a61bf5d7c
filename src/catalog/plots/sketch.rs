//! `structure.png`: a sketch of the structure from its node positions, an oblique
//! (cabinet) projection ([`Projection`]): members and cables as lines, friction joints as
//! circles (the ones that slipped large, red and named with their slip count), sensors
//! as triangles.

use nalgebra::Vector3;

use crate::plot::{Sketch, SketchStyle};
use crate::structure::{SensorTarget, Structure};

use super::{CatalogError, Figures};

/// An oblique projection onto the page: the axis along which the structure extends most
/// is horizontal, the second vertical, the third recedes at 30° with half scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Structure axes (0 = x, 1 = y, 2 = z) drawn horizontal, vertical, receding.
    pub axes: [usize; 3],
}

impl Projection {
    /// The projection for these positions (axes ordered by extent, largest first; ties
    /// in x, y, z order).
    pub fn of(positions: &[Vector3<f64>]) -> Self {
        let extent = |k: usize| {
            let (lo, hi) = positions
                .iter()
                .map(|p| p[k])
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                    (lo.min(v), hi.max(v))
                });
            if hi >= lo {
                hi - lo
            } else {
                0.0
            }
        };
        let mut axes = [0, 1, 2];
        axes.sort_by(|&a, &b| extent(b).total_cmp(&extent(a)).then(a.cmp(&b)));
        Self { axes }
    }

    /// The page coordinates of `p` (m).
    pub fn project(&self, p: &Vector3<f64>) -> (f64, f64) {
        let [a, b, c] = self.axes;
        let (cos, sin) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        (p[a] + 0.5 * p[c] * cos, p[b] + 0.5 * p[c] * sin)
    }
}

/// Where a sensor reads, in the structure frame.
fn sensor_position(s: &Structure, target: &SensorTarget) -> Vector3<f64> {
    let pos = |n: crate::structure::NodeId| s.node(n).position;
    match *target {
        SensorTarget::Node(n) => pos(n),
        SensorTarget::Point { a, b, fraction } => pos(a) * (1.0 - fraction) + pos(b) * fraction,
        SensorTarget::Member(m) => (pos(s.member(m).a) + pos(s.member(m).b)) / 2.0,
        SensorTarget::Cable(c) => (pos(s.cable(c).a) + pos(s.cable(c).b)) / 2.0,
    }
}

impl Figures<'_> {
    /// `structure.png`.
    pub(super) fn sketch(&mut self, s: &Structure) -> Result<(), CatalogError> {
        let positions: Vec<Vector3<f64>> = s.nodes().iter().map(|n| n.position).collect();
        if positions.is_empty() {
            return Ok(());
        }
        let proj = Projection::of(&positions);
        let at = |n: crate::structure::NodeId| proj.project(&s.node(n).position);
        let members = s.members().iter().map(|m| [at(m.a), at(m.b)]).collect();
        let cables: Vec<[(f64, f64); 2]> = s.cables().iter().map(|c| [at(c.a), at(c.b)]).collect();
        let (mut slipped, mut slipped_names, mut stuck) = (Vec::new(), Vec::new(), Vec::new());
        for j in s.friction_joints() {
            let p = proj.project(&((s.node(j.pin).position + s.node(j.slider).position) / 2.0));
            let count = self
                .catalog
                .run
                .per_joint
                .iter()
                .find(|c| c.joint == j.name)
                .map_or(0, |c| c.total);
            if count > 0 {
                slipped.push(p);
                slipped_names.push(format!("{} ({count})", j.name));
            } else {
                stuck.push(p);
            }
        }
        let (sensors, sensor_names): (Vec<(f64, f64)>, Vec<String>) = s
            .sensors()
            .iter()
            .map(|x| {
                (
                    proj.project(&sensor_position(s, &x.target)),
                    x.spec.name.clone(),
                )
            })
            .unzip();
        let axis = |k: usize| ["x", "y", "z"][k];
        let [a, b, c] = proj.axes;
        let mut fig = Sketch::new(format!(
            "{}: structure ({} horizontal, {} vertical, {} receding at 30°; {} of {} joints slipped)",
            self.name(),
            axis(a),
            axis(b),
            axis(c),
            slipped.len(),
            s.friction_joints().len()
        ))
        .lines("members", SketchStyle::Member, members);
        if !cables.is_empty() {
            fig = fig.lines("cables", SketchStyle::Cable, cables);
        }
        if !stuck.is_empty() {
            fig = fig.points(
                "friction joints (no slip)",
                SketchStyle::Joint,
                stuck,
                vec![],
            );
        }
        if !slipped.is_empty() {
            // Names only while they stay readable.
            let names = if slipped.len() <= 12 {
                slipped_names
            } else {
                Vec::new()
            };
            fig = fig.points(
                "joints that slipped (slips)",
                SketchStyle::Highlight,
                slipped,
                names,
            );
        }
        if !sensors.is_empty() {
            fig = fig.points("sensors", SketchStyle::Sensor, sensors, sensor_names);
        }
        let p = self.out.join("structure.png");
        fig.save_png(&p)?;
        self.wrote(p);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_longest_axis_is_horizontal() {
        let pts = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.5, 10.0, 2.0)];
        let p = Projection::of(&pts);
        assert_eq!(p.axes, [1, 2, 0]);
        let (u, v) = p.project(&pts[1]);
        assert!((u - (10.0 + 0.25 * 30f64.to_radians().cos())).abs() < 1e-12);
        assert!((v - (2.0 + 0.25 * 0.5)).abs() < 1e-12);
    }
}
