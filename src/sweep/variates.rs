//! Seeds and random variates of a sweep: SHA-256 in counter mode.
//!
//! A case's seed is the first 8 bytes (little endian) of
//! `SHA-256("thermal-creak/sweep/case" 0x00 S_le case_le)`: it depends on the sweep seed
//! `S` and the case index only, never on the order in which cases are drawn or run.
//! Each drawn parameter has its own stream, keyed by the case seed, the spec's parameter
//! path (as written: `joints.*.static_force`) and the concrete parameter
//! (`joints.element.static_force`, or nothing for a `shared` draw):
//! `key = SHA-256("thermal-creak/sweep/variate" 0x00 seed_le path 0x00 item)`, the
//! `k`-th 64-bit word `SHA-256(key k_le)[..8]`. So adding a spec leaves the other specs'
//! draws unchanged, and changing only a spec's distribution (its `sigma`, its bounds)
//! keeps the same underlying variates (common random numbers across sweeps).

use sha2::{Digest, Sha256};

/// The seed of case `case` of a sweep with seed `sweep_seed`.
pub fn case_seed(sweep_seed: u64, case: u64) -> u64 {
    let mut h = Sha256::new();
    h.update(b"thermal-creak/sweep/case\0");
    h.update(sweep_seed.to_le_bytes());
    h.update(case.to_le_bytes());
    first_word(&h.finalize())
}

fn first_word(digest: &[u8]) -> u64 {
    let mut w = [0u8; 8];
    w.copy_from_slice(&digest[..8]);
    u64::from_le_bytes(w)
}

/// The variate stream of one parameter in one case.
pub(crate) struct Variates {
    key: [u8; 32],
    counter: u64,
}

impl Variates {
    /// The stream of `path` (the spec's pattern) and `item` (the concrete parameter, or
    /// empty for a shared draw) in the case with seed `case_seed`.
    pub(crate) fn new(case_seed: u64, path: &str, item: &str) -> Self {
        let mut h = Sha256::new();
        h.update(b"thermal-creak/sweep/variate\0");
        h.update(case_seed.to_le_bytes());
        h.update(path.as_bytes());
        h.update([0u8]);
        h.update(item.as_bytes());
        Self {
            key: h.finalize().into(),
            counter: 0,
        }
    }

    fn next_u64(&mut self) -> u64 {
        let mut h = Sha256::new();
        h.update(self.key);
        h.update(self.counter.to_le_bytes());
        self.counter += 1;
        first_word(&h.finalize())
    }

    /// Uniform on the open interval (0, 1) (53 random bits, midpoint rule).
    pub(crate) fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal (Box-Muller from two uniforms).
    pub(crate) fn normal(&mut self) -> f64 {
        let u1 = self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The SHA-256 digest of `bytes` as lowercase hex (the plan's record of its inputs).
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_depend_on_seed_and_index_only() {
        assert_eq!(case_seed(7, 3), case_seed(7, 3));
        assert_ne!(case_seed(7, 3), case_seed(7, 4));
        assert_ne!(case_seed(7, 3), case_seed(8, 3));
    }

    #[test]
    fn normal_has_unit_moments() {
        let mut v = Variates::new(1, "joints.*.static_force", "joints.a.static_force");
        let n = 20000;
        let z: Vec<f64> = (0..n).map(|_| v.normal()).collect();
        let mean = z.iter().sum::<f64>() / n as f64;
        let var = z.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
        // 4.5 standard errors: sd(mean) = 1/sqrt(n), sd(var) = sqrt(2/n).
        assert!(mean.abs() < 4.5 / (n as f64).sqrt(), "mean {mean}");
        assert!(
            (var - 1.0).abs() < 4.5 * (2.0 / n as f64).sqrt(),
            "var {var}"
        );
    }

    #[test]
    fn streams_are_independent_per_item() {
        let a = Variates::new(1, "p", "x").uniform();
        let b = Variates::new(1, "p", "y").uniform();
        assert_ne!(a, b);
        assert!(a > 0.0 && a < 1.0);
    }
}
