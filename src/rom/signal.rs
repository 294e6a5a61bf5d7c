//! Scalar exponential-polynomial signals and the guarded root finder used for event
//! location.
//!
//! Between two events every observable of a linear creak model under a piecewise
//! exponential-polynomial load is exactly
//!
//! ```text
//! y(s) = Re sum_j beta_j exp(lambda_j s) + c0 + c1 s + sum_k b_k exp(-r_k s)
//! ```
//!
//! (`s` = time since the start of the piece). Event functions are such signals, so their
//! first zero can be found without stepping: from any point `s` the signal is bounded
//! below by `y + y' h - L2 h^2 / 2`, with `L2` a bound on `|y''|` over the rest of the
//! piece (the modal terms never grow: `Re lambda <= 0`). Advancing by the first root of
//! that bound can never step over a zero of `y`, and near a simple root it converges
//! quadratically (it is a one-sided Newton iteration). A second, envelope bound
//! (`c0 + c1 s + ... - sum |beta_j|`) lets slowly loaded stuck phases jump straight to
//! the first instant where breakaway is possible.

use nalgebra::Complex;

/// An exponential-polynomial signal (see the module documentation).
#[derive(Clone, Debug, Default)]
pub(crate) struct ExpSignal {
    /// Modal terms `(beta, lambda)`; conjugate pairs are stored once with beta doubled.
    pub modes: Vec<(Complex<f64>, Complex<f64>)>,
    /// Constant part.
    pub c0: f64,
    /// Linear part.
    pub c1: f64,
    /// Load exponentials `(b, r)`: `b exp(-r s)`, `r > 0`.
    pub exps: Vec<(f64, f64)>,
}

/// Value, slope and bounds of a signal at one point.
#[derive(Clone, Copy, Debug)]
struct Local {
    g: f64,
    g1: f64,
    /// Bound on `|g''|` from here on.
    l2: f64,
    /// Non-oscillatory part and its slope and curvature bound.
    q: f64,
    q1: f64,
    q2: f64,
    /// Sum of the moduli of the modal terms (an upper bound on them from here on).
    amp: f64,
    /// Magnitude of the terms (for a rounding-aware tolerance).
    scale: f64,
}

impl ExpSignal {
    /// The value at `s`.
    pub fn value(&self, s: f64) -> f64 {
        let mut v = self.c0 + self.c1 * s;
        for &(b, r) in &self.exps {
            v += b * (-r * s).exp();
        }
        for &(beta, lambda) in &self.modes {
            v += (beta * (lambda * s).exp()).re;
        }
        v
    }

    /// The shortest time scale of the signal's terms (`1/|lambda|`, `1/r`), if any.
    fn time_scale(&self) -> Option<f64> {
        let rate = self
            .modes
            .iter()
            .map(|(_, l)| l.norm())
            .chain(self.exps.iter().map(|(_, r)| *r))
            .fold(0.0, f64::max);
        (rate > 0.0).then(|| 1.0 / rate)
    }

    fn local(&self, s: f64) -> Local {
        let mut q = self.c0 + self.c1 * s;
        let mut q1 = self.c1;
        let mut q2 = 0.0;
        let mut scale = self.c0.abs() + (self.c1 * s).abs();
        for &(b, r) in &self.exps {
            let e = b * (-r * s).exp();
            q += e;
            q1 -= r * e;
            q2 += (r * r * e).abs();
            scale += e.abs();
        }
        let (mut g, mut g1, mut l2, mut amp) = (q, q1, q2, 0.0);
        for &(beta, lambda) in &self.modes {
            let term = beta * (lambda * s).exp();
            let m = term.norm();
            g += term.re;
            g1 += (lambda * term).re;
            l2 += m * lambda.norm_sqr();
            amp += m;
        }
        scale += amp;
        Local {
            g,
            g1,
            l2: l2 * (1.0 + 1e-12),
            q,
            q1,
            q2: q2 * (1.0 + 1e-12),
            amp: amp * (1.0 + 1e-12),
            scale,
        }
    }
}

/// The largest `h >= 0` for which `g + g1 h - l2 h^2 / 2 > 0` (infinite if it never
/// reaches zero). `g` must be positive.
fn safe_step(g: f64, g1: f64, l2: f64) -> f64 {
    if g <= 0.0 {
        return 0.0;
    }
    if l2 <= 0.0 || !l2.is_finite() {
        return if g1 >= 0.0 { f64::INFINITY } else { g / -g1 };
    }
    let disc = (g1 * g1 + 2.0 * l2 * g).sqrt();
    if g1 >= 0.0 {
        (g1 + disc) / l2
    } else {
        2.0 * g / (disc - g1)
    }
}

/// Outcome of [`first_root`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Root {
    /// Signal `index` reaches zero at `s`.
    At {
        /// Time since the piece start.
        s: f64,
        /// Which signal.
        index: usize,
    },
    /// No root before the end of the piece.
    None,
}

/// Relative tolerance of the located zero (relative to the magnitude of the signal's terms).
pub(crate) const ROOT_TOL: f64 = 1e-13;

/// The first `s` in `(s0, s_end]` where one of `signals` reaches zero (from above).
///
/// A signal that starts at (or within tolerance of) zero — or anywhere, when `on_surface`
/// says the phase begins on its switching surface by construction — is *armed* only once
/// it has become positive, so a phase that begins on its own switching surface (a slip starting
/// with zero relative velocity) is not reported at its start, unless it cannot leave the
/// surface (non-positive slope and curvature), in which case `s0` is returned.
/// `max_iter` bounds the work; the iteration count is returned alongside.
pub(crate) fn first_root(
    signals: &[&ExpSignal],
    s0: f64,
    s_end: f64,
    max_iter: usize,
    on_surface: bool,
) -> Result<(Root, usize), f64> {
    let mut s = s0;
    let mut armed = [true; 4];
    debug_assert!(signals.len() <= armed.len());
    let mut iter = 0usize;
    let mut first = true;
    loop {
        let mut step = f64::INFINITY;
        for (i, sig) in signals.iter().enumerate() {
            let l = sig.local(s);
            let tol = ROOT_TOL * l.scale.max(f64::MIN_POSITIVE);
            if first && l.g < -tol && !on_surface {
                // Starts beyond its switching surface: an immediate event.
                return Ok((Root::At { s, index: i }, iter));
            }
            if first && (l.g <= tol || on_surface) {
                armed[i] = false;
            }
            if !armed[i] {
                if l.g > tol && !first {
                    armed[i] = true;
                } else if l.g1 > 0.0 {
                    // Leaving the surface: advance to where the lower bound has risen well
                    // above the tolerance (half the bound's apex).
                    let h = if l.l2 > 0.0 {
                        l.g1 / l.l2
                    } else {
                        (4.0 * tol - l.g) / l.g1
                    };
                    step = step.min(h.max(f64::EPSILON * (1.0 + s.abs())));
                    continue;
                } else {
                    // Flat start (e.g. a slip with no force drop, fk = 1): probe forward
                    // on a geometric grid for the side the signal leaves to.
                    let scale = sig.time_scale().unwrap_or(s_end - s0).min(s_end - s);
                    let mut found = None;
                    let mut h = 1e-9 * scale;
                    while h <= 0.1 * scale && found.is_none() {
                        let v = sig.value(s + h);
                        if v > tol {
                            found = Some(h);
                        } else if v < -tol {
                            break;
                        }
                        h *= 4.0;
                    }
                    match found {
                        Some(h) => {
                            armed[i] = true;
                            step = step.min(h);
                            continue;
                        }
                        // Cannot leave the switching surface.
                        None => return Ok((Root::At { s, index: i }, iter)),
                    }
                }
            }
            if l.g <= tol {
                return Ok((Root::At { s, index: i }, iter));
            }
            let h1 = safe_step(l.g, l.g1, l.l2);
            let h2 = if l.q - l.amp > 0.0 {
                safe_step(l.q - l.amp, l.q1, l.q2)
            } else {
                0.0
            };
            let h = h1.max(h2);
            // A vanishing step means we sit on a (numerical) tangency with the surface.
            if h <= 4.0 * f64::EPSILON * (1.0 + s.abs()) {
                return Ok((Root::At { s, index: i }, iter));
            }
            step = step.min(h);
        }
        first = false;
        if s >= s_end {
            return Ok((Root::None, iter));
        }
        s = (s + step).min(s_end);
        iter += 1;
        if iter > max_iter {
            return Err(s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn osc(amp: f64, omega: f64, c0: f64, c1: f64) -> ExpSignal {
        ExpSignal {
            modes: vec![(Complex::new(amp, 0.0), Complex::new(0.0, omega))],
            c0,
            c1,
            exps: vec![],
        }
    }

    #[test]
    fn finds_the_first_zero_of_a_cosine_exactly() {
        // 1 - 0.5 t + 0.3 cos(5 t): several grazing wiggles before the first zero.
        let sig = osc(0.3, 5.0, 1.0, -0.5);
        let (root, _) = first_root(&[&sig], 0.0, 100.0, 100_000, false).unwrap();
        let Root::At { s, .. } = root else {
            panic!("no root")
        };
        assert!(sig.value(s).abs() < 1e-12);
        // No earlier zero: dense scan.
        let n = 200_000;
        for k in 0..n {
            let t = s * k as f64 / n as f64;
            assert!(sig.value(t) > -1e-12, "missed a zero before {s} at {t}");
        }
    }

    #[test]
    fn does_not_report_the_starting_surface() {
        // g = sin(t): starts at zero with positive slope; next zero at pi.
        let sig = ExpSignal {
            modes: vec![(Complex::new(0.0, -1.0), Complex::new(0.0, 1.0))],
            ..Default::default()
        };
        let (root, _) = first_root(&[&sig], 0.0, 10.0, 10_000, true).unwrap();
        let Root::At { s, .. } = root else { panic!() };
        assert!((s - std::f64::consts::PI).abs() < 1e-12, "{s}");
    }

    #[test]
    fn reports_none_when_the_signal_stays_positive() {
        let sig = ExpSignal {
            c0: 1.0,
            exps: vec![(-0.5, 0.1)],
            ..Default::default()
        };
        let (root, iters) = first_root(&[&sig], 0.0, 1e6, 1000, false).unwrap();
        assert_eq!(root, Root::None);
        assert!(iters < 10);
    }
}
