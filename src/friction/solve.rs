//! A safeguarded scalar root finder for slip-driven equilibria.

/// What the root finder needs at a trial point: the residual, its derivative, and a
/// code of the law's regime there (the residual grows with `x` within a regime and may
/// jump between regimes, e.g. a force drop at breakaway).
pub(crate) type Probe = (f64, f64, f64);

/// The first root of `f` along the search direction from `x0` (the direction that
/// reduces the residual): bracketed by doubling steps from `first_step`, then refined by
/// Newton steps kept inside the bracket (bisection otherwise). When the regime changes
/// inside a bracket, the regime boundary is located first and the root is taken on the
/// first regime's side if the residual changes sign there, so a jump of the residual at
/// a regime change is never stepped over. Returns the root and the number of
/// evaluations; `None` when 80 doublings find no sign change or the bracket closes on a
/// jump instead of a root.
pub(crate) fn increasing_root(
    mut f: impl FnMut(f64) -> Probe,
    x0: f64,
    first_step: f64,
    tol: f64,
) -> Option<(f64, usize)> {
    let (r0, _, regime0) = f(x0);
    let mut evals = 1;
    if r0.abs() <= tol {
        return Some((x0, evals));
    }
    let dir = -r0.signum();
    let mut step = first_step.abs().max(1e-300);
    let (mut lo, mut lo_regime) = (x0, regime0);
    let mut hi = x0 + dir * step;
    loop {
        let (r, _, regime) = f(hi);
        evals += 1;
        if regime != lo_regime {
            // Last point of lo's regime, and the residual there.
            let (mut a, mut b) = (lo, hi);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                if m == a || m == b {
                    break;
                }
                evals += 1;
                if f(m).2 == lo_regime {
                    a = m;
                } else {
                    b = m;
                }
            }
            let (ra, _, _) = f(a);
            evals += 1;
            if ra.abs() <= tol {
                return Some((a, evals));
            }
            if ra.signum() != r0.signum() {
                hi = a;
                break;
            }
            lo = b;
            lo_regime = regime;
        }
        if r.abs() <= tol {
            return Some((hi, evals));
        }
        if r.signum() != r0.signum() {
            break;
        }
        if evals > 400 || step > 1e300 {
            return None;
        }
        if regime == lo_regime {
            lo = hi;
        }
        step *= 2.0;
        hi = x0 + dir * step;
    }
    refine(f, lo, hi, r0.signum(), tol, evals)
}

/// Newton steps inside `[lo, hi]` (`lo` keeps the residual's sign `s0`, `hi` the other),
/// bisection where Newton would leave the bracket.
fn refine(
    mut f: impl FnMut(f64) -> Probe,
    mut lo: f64,
    mut hi: f64,
    s0: f64,
    tol: f64,
    mut evals: usize,
) -> Option<(f64, usize)> {
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let (r, k, _) = f(x);
        evals += 1;
        if r.abs() <= tol {
            return Some((x, evals));
        }
        if r.signum() == s0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - r / k;
        let inside = (newton - lo) * (newton - hi) < 0.0;
        x = if k > 0.0 && k.is_finite() && inside {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (hi - lo).abs() <= 4.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE) {
            break;
        }
    }
    let (r, _, _) = f(x);
    (r.abs() <= tol).then_some((x, evals + 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_root_of_a_kinked_function_and_refuses_a_jump() {
        let kinked = |x: f64| {
            if x < 1.0 {
                (2.0 * x - 3.0, 2.0, 0.0)
            } else {
                (0.5 * x - 1.5, 0.5, 0.0)
            }
        };
        let (x, _) = increasing_root(kinked, 0.0, 1e-3, 1e-12).unwrap();
        assert!((x - 3.0).abs() < 1e-12);
        let jump = |x: f64| (if x < 1.0 { -1.0 } else { 1.0 }, 0.0, 0.0);
        assert!(increasing_root(jump, 0.0, 1e-3, 1e-12).is_none());
    }

    #[test]
    fn takes_the_first_root_before_a_downward_jump() {
        // Regime 0 up to x = 1 (root at 0.9), then a drop: another root at 1.6.
        let f = |x: f64| {
            if x < 1.0 {
                (x - 0.9, 1.0, 0.0)
            } else {
                (x - 1.6, 1.0, 1.0)
            }
        };
        for first in [1e-3, 0.5, 1.3, 10.0] {
            let (x, _) = increasing_root(f, 0.0, first, 1e-12).unwrap();
            assert!((x - 0.9).abs() < 1e-12, "first step {first}: {x}");
        }
        // Without a root before the drop, the one after it.
        let g = |x: f64| {
            if x < 1.0 {
                (x - 1.2, 1.0, 0.0)
            } else {
                (x - 1.6, 1.0, 1.0)
            }
        };
        let (x, _) = increasing_root(g, 0.0, 1e-3, 1e-12).unwrap();
        assert!((x - 1.6).abs() < 1e-12, "{x}");
    }
}
