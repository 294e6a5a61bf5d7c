//! Exact integrals of products of exponential-polynomial signals, for the energy
//! bookkeeping: every power in a linear creak model is a sum of products of two such
//! signals, so the work and dissipation over a piece are closed-form sums of
//! `int_0^L s^p exp(mu s) ds` — independent of how many oscillations the piece spans.

use nalgebra::Complex;

use super::signal::ExpSignal;

type C64 = Complex<f64>;

/// A signal as `sum c s^p exp(mu s)` with complex `c, mu` (conjugates included, so the
/// sum is real).
#[derive(Clone, Debug, Default)]
pub(crate) struct Terms(Vec<(C64, C64, u8)>);

impl Terms {
    /// Expand a signal.
    pub fn from_signal(sig: &ExpSignal) -> Self {
        let mut t = Vec::with_capacity(2 * sig.modes.len() + 2 + sig.exps.len());
        for &(beta, lambda) in &sig.modes {
            // Re(beta e^{lambda s}) = (beta e^{lambda s} + conj(beta) e^{conj(lambda) s}) / 2.
            t.push((beta * 0.5, lambda, 0));
            t.push((beta.conj() * 0.5, lambda.conj(), 0));
        }
        if sig.c0 != 0.0 {
            t.push((C64::new(sig.c0, 0.0), C64::new(0.0, 0.0), 0));
        }
        if sig.c1 != 0.0 {
            t.push((C64::new(sig.c1, 0.0), C64::new(0.0, 0.0), 1));
        }
        for &(b, r) in &sig.exps {
            t.push((C64::new(b, 0.0), C64::new(-r, 0.0), 0));
        }
        Self(t)
    }
}

/// `int_0^len s^p exp(mu s) ds` for `p` in 0..=2.
fn ipow(p: u8, mu: C64, len: f64) -> C64 {
    let x = mu * len;
    let lp1 = len.powi(i32::from(p) + 1);
    if x.norm() < 1.0 {
        // Series: sum_k mu^k L^{p+k+1} / (k! (p+k+1)).
        let mut sum = C64::new(0.0, 0.0);
        let mut term = C64::new(1.0, 0.0); // x^k / k!
        for k in 0..30u32 {
            sum += term / f64::from(u32::from(p) + k + 1);
            term = term * x / f64::from(k + 1);
        }
        return sum * lp1;
    }
    let e = x.exp();
    let i0 = (e - 1.0) / mu;
    if p == 0 {
        return i0;
    }
    let i1 = (e * len - i0) / mu;
    if p == 1 {
        return i1;
    }
    (e * len * len - i1 * 2.0) / mu
}

/// `int_0^len a(s) b(s) ds`.
pub(crate) fn integral_of_product(a: &Terms, b: &Terms, len: f64) -> f64 {
    let mut sum = C64::new(0.0, 0.0);
    for &(ca, ma, pa) in &a.0 {
        for &(cb, mb, pb) in &b.0 {
            sum += ca * cb * ipow(pa + pb, ma + mb, len);
        }
    }
    sum.re
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_integrate_exactly() {
        // a = 2 cos(3 s) + 1 + 0.5 s, b = exp(-0.2 s) - 0.3 s
        let a = ExpSignal {
            modes: vec![(C64::new(2.0, 0.0), C64::new(0.0, 3.0))],
            c0: 1.0,
            c1: 0.5,
            exps: vec![],
        };
        let b = ExpSignal {
            modes: vec![],
            c0: 0.0,
            c1: -0.3,
            exps: vec![(1.0, 0.2)],
        };
        let len = 7.3;
        let exact = integral_of_product(&Terms::from_signal(&a), &Terms::from_signal(&b), len);
        // Composite Simpson with many panels.
        let n = 200_000;
        let h = len / n as f64;
        let f = |s: f64| a.value(s) * b.value(s);
        let mut num = f(0.0) + f(len);
        for k in 1..n {
            num += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        num *= h / 3.0;
        assert!(
            (exact - num).abs() < 1e-10 * num.abs().max(1.0),
            "{exact} vs {num}"
        );
        // Small and large mu L both handled.
        for &mu in &[1e-9, 0.5, -3.0, 40.0] {
            for p in 0..=2u8 {
                let m = C64::new(mu, 0.0);
                let v = ipow(p, m, 1.0);
                let (mut num, n) = (0.0, 100_000);
                for k in 0..n {
                    let s = (k as f64 + 0.5) / n as f64;
                    num += s.powi(i32::from(p)) * (mu * s).exp() / n as f64;
                }
                assert!(
                    (v.re - num).abs() < 1e-8 * num.abs().max(1.0),
                    "p {p} mu {mu}: {v} vs {num}"
                );
            }
        }
    }
}
