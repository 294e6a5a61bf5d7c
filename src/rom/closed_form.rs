//! Closed-form characterisation of the creak element (spec section 3), dimensionless.
//!
//! Lengths in `x* = Fs / k1`, forces in `Fs`, time in `tau = omega t`.

use std::f64::consts::PI;

/// Critical thermal displacement of the first slip of an initially unstressed static
/// element: `xi1t_cr = (kappa + 1) / (kappa |1 - alpha_r|)` (infinite for `alpha_r = 1`).
pub fn xi1t_cr(kappa: f64, alpha_r: f64) -> f64 {
    (kappa + 1.0) / (kappa * (1.0 - alpha_r).abs())
}

/// Slip step in `dxi` of the static element: `A_c = (1 + 1/kappa)(1 - fk)`.
pub fn step(kappa: f64, fk: f64) -> f64 {
    (1.0 + 1.0 / kappa) * (1.0 - fk)
}

/// Thermal displacement between slips: `(1 - fk)(kappa + 1) / (kappa |1 - alpha_r|)`.
pub fn load_between_slips(kappa: f64, alpha_r: f64, fk: f64) -> f64 {
    (1.0 - fk) * (kappa + 1.0) / (kappa * (1.0 - alpha_r).abs())
}

/// Creak frequency (rad per unit time) for a ramp `xi1t = c_t tau` with `tau = omega t`:
/// `omega_c = 2 pi omega c_t |1 - alpha_r| kappa / ((kappa + 1)(1 - fk))`.
pub fn creak_frequency(omega: f64, c_t: f64, kappa: f64, alpha_r: f64, fk: f64) -> f64 {
    2.0 * PI * omega * c_t.abs() * (1.0 - alpha_r).abs() * kappa / ((kappa + 1.0) * (1.0 - fk))
}

/// Ramp rate `c_t` that gives creak frequency ratio `omega_c / omega = ratio`.
pub fn ramp_rate_for_ratio(ratio: f64, kappa: f64, alpha_r: f64, fk: f64) -> f64 {
    ratio * (kappa + 1.0) * (1.0 - fk) / (2.0 * PI * (1.0 - alpha_r).abs() * kappa)
}

/// Stuck interface force `f = kappa/(kappa+1) ((1 - alpha_r) xi1t - dxi)`.
pub fn stuck_force(kappa: f64, alpha_r: f64, xi1t: f64, dxi: f64) -> f64 {
    kappa / (kappa + 1.0) * ((1.0 - alpha_r) * xi1t - dxi)
}

/// Jump of the relative acceleration of the dynamic element at breakaway (and again at
/// re-stick), in `x* omega^2`: `(1 - fk)(1 + 1/mu)`.
pub fn dynamic_accel_jump(mu: f64, fk: f64) -> f64 {
    (1.0 - fk) * (1.0 + 1.0 / mu)
}

/// Dynamic element with `kappa = mu`, constant load: slip duration `pi / omega`
/// (dimensionless `pi`), step `2 A_c`, force after re-stick `1 - 2 (1 - fk)`.
pub fn dynamic_matched_step(kappa: f64, fk: f64) -> f64 {
    2.0 * step(kappa, fk)
}

/// Steady-state transmissibility of a weakly coupled element stepping periodically into
/// an SDOF structure (natural frequency 1, damping ratio `zeta`): the maximum structural
/// acceleration over one creak period divided by the step `(1 - fk)` (spec section 3).
///
/// Each step of size `A` adds `A omega^2 e^{-zeta t}(cos wd t - zeta/sqrt(1-zeta^2) sin wd t)`
/// to the acceleration; the periodic sum over past steps is a geometric series. The
/// maximum is taken on a fine grid of the period (`points_per_period` samples, refined by
/// golden-section search around the best one).
pub fn transmissibility_periodic(ratio: f64, zeta: f64) -> f64 {
    if ratio.is_nan() || ratio <= 0.0 || zeta.is_nan() || zeta <= 0.0 || zeta >= 1.0 {
        return f64::NAN;
    }
    let period = 2.0 * PI / ratio;
    let wd = (1.0 - zeta * zeta).sqrt();
    // a(t) = Re[c e^{lambda t} / (1 - e^{lambda T})], c = 1 + i zeta / wd.
    let lam = nalgebra::Complex::new(-zeta, wd);
    let c = nalgebra::Complex::new(1.0, zeta / wd);
    let den = nalgebra::Complex::new(1.0, 0.0) - (lam * period).exp();
    let acc = |t: f64| (c * (lam * t).exp() / den).re.abs();
    let n = ((period / (2.0 * PI)) * 256.0).ceil().clamp(256.0, 1e6) as usize;
    let mut best = (0.0, acc(0.0));
    for k in 0..n {
        let t = period * k as f64 / n as f64;
        let v = acc(t);
        if v > best.1 {
            best = (t, v);
        }
    }
    // Golden-section refinement around the best grid point.
    let h = period / n as f64;
    let (mut a, mut b) = ((best.0 - h).max(0.0), (best.0 + h).min(period));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..60 {
        let x1 = b - g * (b - a);
        let x2 = a + g * (b - a);
        if acc(x1) > acc(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    best.1.max(acc(0.5 * (a + b)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms_are_consistent() {
        let (kappa, alpha, fk) = (2.0, 0.3, 0.9);
        // Between-slip load = A_c / ((1 - alpha) ) in xi1t units ...
        let between = load_between_slips(kappa, alpha, fk);
        let f_drop = stuck_force(kappa, alpha, between, 0.0);
        assert!((f_drop - (1.0 - fk)).abs() < 1e-14);
        assert!((stuck_force(kappa, alpha, xi1t_cr(kappa, alpha), 0.0) - 1.0).abs() < 1e-14);
        let c_t = ramp_rate_for_ratio(0.5, kappa, alpha, fk);
        assert!((creak_frequency(1.0, c_t, kappa, alpha, fk) - 0.5).abs() < 1e-14);
        // Creak period in tau = load between slips / rate.
        assert!(
            (2.0 * PI / creak_frequency(1.0, c_t, kappa, alpha, fk) - between / c_t).abs() < 1e-9
        );
    }

    #[test]
    fn periodic_transmissibility_peaks_at_subharmonics() {
        let z = 0.02;
        let h1 = transmissibility_periodic(1.0, z);
        let h2 = transmissibility_periodic(0.5, z);
        let h3 = transmissibility_periodic(1.0 / 3.0, z);
        let off = transmissibility_periodic(0.75, z);
        assert!(h1 > h2 && h2 > h3 && h3 > off, "{h1} {h2} {h3} {off}");
        assert!((h1 - 1.0 / (1.0 - (-2.0 * PI * z).exp())).abs() / h1 < 0.05);
    }
}
