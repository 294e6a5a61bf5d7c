//! Stuck seats in a frame model: the rotational tie between a seat's slider (the member
//! end that turns in the socket) and its pin node (the socket or clevis).
//!
//! A friction joint ties its two nodes in translation through the DOF numbering (the
//! slider follows its pin). A *seat* (`SlipKind::Pin`, `SlipKind::Ball`) also holds the
//! relative rotation while it sticks. That rotation is held by a stiff isotropic spring,
//! `M = k (theta_pin - theta_slider)` on the slider, with `k` [`SEAT_PENALTY`] times the
//! largest rotational stiffness of the frame ends at the slider: the moment through the
//! seat is then the moment the frame members deliver to it, to a relative error of about
//! `1 / SEAT_PENALTY`, and the relative rotation it lets through is that error in angle.
//!
//! A pin node with no rotation of its own gets the slider's rotations (the socket turns
//! with the ball unless something else holds it: then the seat carries nothing). A slider
//! with no moment-connected frame end has nothing to tie: the seat carries no moment.
//! While a seat slips ([`super::ElementMask::seats`] false) the tie is left out.

use nalgebra::{Matrix3, Vector3};

use super::skyline::SkylineMatrix;
use crate::structure::Structure;

/// Ratio of a stuck seat's tie stiffness to the largest rotational stiffness of the frame
/// ends at its slider.
pub const SEAT_PENALTY: f64 = 1e7;

/// The rotational tie of one seat.
#[derive(Clone, Debug)]
pub(crate) struct SeatTie {
    /// The friction joint.
    pub joint: usize,
    /// Slider and pin structure nodes.
    pub slider: usize,
    pub pin: usize,
    /// Tie stiffness, N m/rad.
    pub k: f64,
}

/// The seat ties of `s`, given the rotational stiffness each node's frame ends hold
/// (`held`, 3 x 3 per node). Adds the slider's held block to the pin node's so that the
/// socket gets rotation equations where the ball has them.
pub(crate) fn seat_ties(s: &Structure, held: &mut [Matrix3<f64>]) -> Vec<SeatTie> {
    let mut ties = Vec::new();
    for (ji, j) in s.friction_joints().iter().enumerate() {
        if !j.kind.is_rotation() {
            continue;
        }
        let (slider, pin) = (j.slider.0, j.pin.0);
        let block = held[slider];
        let scale = (0..3).map(|i| block[(i, i)]).fold(0.0_f64, f64::max);
        if scale <= 0.0 {
            continue;
        }
        held[pin] += block;
        ties.push(SeatTie {
            joint: ji,
            slider,
            pin,
            k: SEAT_PENALTY * scale,
        });
    }
    ties
}

impl SeatTie {
    /// The tie's columns: (equation, global rotation direction, sign) with the relative
    /// rotation `theta_slider - theta_pin = sum sign d x[eq]`.
    pub fn columns(
        &self,
        dirs: &[Vec<[f64; 3]>],
        eqs: &[Vec<usize>],
    ) -> Vec<(usize, Vector3<f64>)> {
        let mut cols = Vec::new();
        for (node, sign) in [(self.slider, 1.0), (self.pin, -1.0)] {
            for (d, &q) in dirs[node].iter().zip(&eqs[node]) {
                cols.push((q, Vector3::from(*d) * sign));
            }
        }
        cols
    }

    /// Scatter `k B^T B` (B: the columns' directions) into the stiffness' lower triangle.
    pub fn assemble(&self, dirs: &[Vec<[f64; 3]>], eqs: &[Vec<usize>], out: &mut SkylineMatrix) {
        let cols = self.columns(dirs, eqs);
        for (qi, di) in &cols {
            for (qj, dj) in &cols {
                if qi >= qj {
                    out.add(*qi, *qj, self.k * di.dot(dj));
                }
            }
        }
    }

    /// The moment the socket exerts on the slider (N m, structure frame) in solution `x`,
    /// the seat having slipped by `offset` (rad): `-k (theta_slider - theta_pin - offset)`.
    pub fn moment(
        &self,
        dirs: &[Vec<[f64; 3]>],
        eqs: &[Vec<usize>],
        x: &[f64],
        offset: &Vector3<f64>,
    ) -> Vector3<f64> {
        let rel = self
            .columns(dirs, eqs)
            .iter()
            .fold(Vector3::zeros(), |acc, (q, d)| acc + d * x[*q]);
        -(rel - offset) * self.k
    }

    /// Add the load of a slip rotation `offset`, `k B^T offset`, to a right-hand side.
    pub fn scatter_offset(
        &self,
        dirs: &[Vec<[f64; 3]>],
        eqs: &[Vec<usize>],
        offset: &Vector3<f64>,
        rhs: &mut [f64],
    ) {
        for (q, d) in self.columns(dirs, eqs) {
            rhs[q] += self.k * d.dot(offset);
        }
    }
}
