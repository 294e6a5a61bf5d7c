//! The state of a continuum of Jenkins elements: the stretch of each element as a
//! piecewise-affine function of its break displacement.

/// Pieces narrower than this fraction of `phi_max`, and steps between equal-slope
/// pieces smaller than it, are round-off (a turning point repeated to the last bit, a
/// loop closed one ulp short): they are merged into their neighbour, which moves the
/// force by less than `K_T phi_max` times this and keeps the memory bounded.
const SLIVER: f64 = 1e-12;

/// Merge round-off slivers and round-off steps into the previous piece.
fn prune(pieces: Vec<Piece>, tol: f64) -> Vec<Piece> {
    let mut out: Vec<Piece> = Vec::with_capacity(pieces.len());
    for (i, p) in pieces.iter().enumerate() {
        let next = pieces.get(i + 1).map(|q| q.p0);
        let sliver = next.is_some_and(|n| n - p.p0 < tol);
        match out.last() {
            Some(q) if sliver || (q.b == p.b && (q.a - p.a).abs() < tol) => {}
            _ if sliver && i == 0 => out.push(Piece {
                p0: 0.0,
                ..pieces[1]
            }),
            _ => out.push(*p),
        }
    }
    out
}

/// One piece `s(phi) = a + b phi` on `[p0, next p0)`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Piece {
    p0: f64,
    a: f64,
    b: f64,
}

/// Stretch `s(phi) = u - x(phi)` of the Jenkins element that breaks at `phi`, for
/// `phi` in `[0, end]`, with `|s(phi)| <= phi`. Moving the joint by `delta` maps it to
/// `clamp(s + delta, -phi, phi)`; starting from zero the function stays continuous and
/// piecewise affine, so it is stored exactly as its pieces (one more piece per
/// remembered reversal: the Masing memory).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Stretch {
    pieces: Vec<Piece>,
    end: f64,
}

impl Stretch {
    /// Every element unstretched.
    pub(crate) fn zero(end: f64) -> Self {
        Self::line(end, 0.0)
    }

    /// `s(phi) = slope * phi` (`slope = +-1`: every element at its limit).
    pub(crate) fn line(end: f64, slope: f64) -> Self {
        Self {
            pieces: vec![Piece {
                p0: 0.0,
                a: 0.0,
                b: slope,
            }],
            end,
        }
    }

    /// Number of affine pieces.
    pub(crate) fn len(&self) -> usize {
        self.pieces.len()
    }

    fn bounds(&self) -> impl Iterator<Item = (Piece, f64)> + '_ {
        self.pieces.iter().enumerate().map(|(i, p)| {
            let p1 = self.pieces.get(i + 1).map_or(self.end, |q| q.p0);
            (*p, p1)
        })
    }

    /// Stretch of the last element (`phi = end`).
    pub(crate) fn last(&self) -> f64 {
        let p = self.pieces[self.pieces.len() - 1];
        p.a + p.b * self.end
    }

    /// The stretch after moving the joint by `delta`.
    pub(crate) fn moved(&self, delta: f64) -> Self {
        if delta == 0.0 {
            return self.clone();
        }
        let mut out: Vec<Piece> = Vec::with_capacity(self.pieces.len() + 2);
        let mut push = |p: Piece| match out.last() {
            Some(q) if q.a == p.a && q.b == p.b => {}
            _ => out.push(p),
        };
        for (piece, p1) in self.bounds() {
            let (p0, a, b) = (piece.p0, piece.a + delta, piece.b);
            let mut cuts = [p0, p1, p1, p1];
            let mut n = 1;
            // Where a + b phi meets phi and -phi inside the piece.
            for x in [
                (b != 1.0).then(|| a / (1.0 - b)),
                (b != -1.0).then(|| -a / (1.0 + b)),
            ]
            .into_iter()
            .flatten()
            {
                if x > p0 && x < p1 {
                    cuts[n] = x;
                    n += 1;
                }
            }
            cuts[1..n].sort_by(f64::total_cmp);
            for w in cuts[..=n].windows(2) {
                let m = 0.5 * (w[0] + w[1]);
                let v = a + b * m;
                let (na, nb) = if v > m {
                    (0.0, 1.0)
                } else if v < -m {
                    (0.0, -1.0)
                } else {
                    (a, b)
                };
                push(Piece {
                    p0: w[0],
                    a: na,
                    b: nb,
                });
            }
        }
        Self {
            pieces: prune(out, SLIVER * self.end),
            end: self.end,
        }
    }

    /// `R int_0^end phi^chi s(phi) dphi + S s(end)`: the force of the density
    /// `R phi^chi` plus a point mass `S` at `end`.
    pub(crate) fn force(&self, chi: f64, r: f64, s: f64) -> f64 {
        let (e1, e2) = (chi + 1.0, chi + 2.0);
        let mut sum = 0.0;
        for (p, p1) in self.bounds() {
            let i1 = (p1.powf(e1) - p.p0.powf(e1)) / e1;
            let i2 = (p1.powf(e2) - p.p0.powf(e2)) / e2;
            sum += p.a * i1 + p.b * i2;
        }
        r * sum + s * self.last()
    }

    /// Tangent for a further move in direction `dir`: the stiffness of the elements not
    /// at their limit `dir * phi`.
    pub(crate) fn tangent(&self, chi: f64, r: f64, s: f64, dir: f64) -> f64 {
        let e1 = chi + 1.0;
        let at_limit = |p: &Piece| p.a == 0.0 && p.b == dir;
        let mut sum = 0.0;
        for (p, p1) in self.bounds() {
            if !at_limit(&p) {
                sum += (p1.powf(e1) - p.p0.powf(e1)) / e1;
            }
        }
        let last = self.pieces[self.pieces.len() - 1];
        r * sum + if at_limit(&last) { 0.0 } else { s }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loading_then_unloading_gives_the_masing_profile() {
        let s = Stretch::zero(1.0).moved(0.6);
        assert_eq!(s.len(), 2);
        assert_eq!(s.last(), 0.6);
        let s = s.moved(-0.4);
        // phi < 0.2: -phi; 0.2..0.6: phi - 0.4; beyond: 0.2.
        assert_eq!(s.len(), 3);
        assert!((s.last() - 0.2).abs() < 1e-15);
        // Back to the start: the loop closes onto the virgin-loaded profile.
        let s2 = s.moved(0.4);
        assert_eq!(s2.len(), 2);
        assert!((s2.last() - 0.6).abs() < 1e-15);
    }

    #[test]
    fn force_of_a_uniform_density_is_the_mean_stretch() {
        // chi = 0, R = 1, S = 0: F = int_0^1 s dphi; s = min(phi, u) -> u - u^2 / 2.
        let u = 0.3;
        let f = Stretch::zero(1.0).moved(u).force(0.0, 1.0, 0.0);
        assert!((f - (u - u * u / 2.0)).abs() < 1e-15);
    }
}
