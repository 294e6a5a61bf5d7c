//! Free-vibration measurement of a chain in rapier: excite chosen linear modes with a
//! one-step force pulse, project the rapier state onto each mode (mass-weighted, so the
//! other modes drop out) and time the zero crossings of every modal coordinate.

use nalgebra::DMatrix;

use super::linear::{ChainMode, ChainModeKind};
use super::world::BeamChainWorld;
use crate::scene::SceneError;

/// Indices (into `modes`, lowest first) of the first `count` distinct frequencies of
/// `kind` (a degenerate pair, e.g. bending about y and z of a round section, counts once).
pub fn select_modes(modes: &[ChainMode], kind: ChainModeKind, count: usize) -> Vec<usize> {
    let mut out: Vec<usize> = Vec::new();
    for (i, m) in modes.iter().enumerate() {
        if out.len() == count {
            break;
        }
        let distinct = out.last().is_none_or(|&p| {
            (m.frequency_hz - modes[p].frequency_hz).abs() > 1e-4 * m.frequency_hz
        });
        if m.kind == kind && distinct {
            out.push(i);
        }
    }
    out
}

/// The first `count` distinct modes of each `(kind, count)`, in that order (e.g. three
/// bending, one axial, one torsion).
pub fn pick_modes(modes: &[ChainMode], wanted: &[(ChainModeKind, usize)]) -> Vec<ChainMode> {
    wanted
        .iter()
        .flat_map(|&(kind, count)| select_modes(modes, kind, count))
        .map(|i| modes[i].clone())
        .collect()
}

/// The measured frequency of one mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RingdownMode {
    /// The linear model's frequency (Hz).
    pub linear_hz: f64,
    /// From the zero crossings of the rapier modal coordinate (Hz; NaN with fewer than
    /// three crossings).
    pub measured_hz: f64,
    /// Number of zero crossings timed.
    pub crossings: usize,
}

/// Excite `modes` of `world`'s chain (from [`super::BeamChain::linear_modes`]) at once with
/// a one-step pulse giving each a modal velocity of `amplitude omega` (its modal
/// displacement amplitude is `amplitude`, in mass-normalised units: `amplitude /
/// sqrt(total mass)` metres roughly), run `periods` periods of the slowest and time the
/// zero crossings of each modal coordinate `q = phi^T M x` from a quarter period to
/// `periods + 1/4` periods of that mode (a fast mode's ring decays under the numerical
/// damping; later crossings would time the leakage of the other modes).
pub fn ringdown(
    world: &mut BeamChainWorld,
    modes: &[&ChainMode],
    periods: f64,
    amplitude: f64,
) -> Result<Vec<RingdownMode>, SceneError> {
    let chain = world.chain().clone();
    let m = chain.linear().mass;
    let nb = chain.bodies().len();
    let dt = world.solver().dt;
    let flat = |s: &[[f64; 6]]| DMatrix::from_fn(6 * nb, 1, |i, _| s[i / 6][i % 6]);
    // M phi for every mode (the projection row and the pulse direction).
    let mphi: Vec<DMatrix<f64>> = modes.iter().map(|md| &m * flat(&md.shape)).collect();
    let mut pulse = vec![[0.0; 6]; nb];
    for (md, mp) in modes.iter().zip(&mphi) {
        let omega = md.eigenvalue.max(0.0).sqrt();
        for (i, p) in pulse.iter_mut().enumerate() {
            for a in 0..6 {
                p[a] += mp[6 * i + a] * amplitude * omega / dt;
            }
        }
    }
    let slowest = modes
        .iter()
        .map(|md| md.frequency_hz)
        .fold(f64::INFINITY, f64::min);
    let steps = (periods / (slowest * dt)).ceil() as u64;
    world.apply_forces(&pulse)?;
    let mut last: Vec<f64> = vec![0.0; modes.len()];
    let mut crossings: Vec<Vec<f64>> = vec![Vec::new(); modes.len()];
    let t0 = world.time();
    for step in 0..steps {
        world.step()?;
        if step == 0 {
            world.clear_forces();
        }
        let x = flat(&world.displacements());
        let t = world.time() - t0;
        for (k, mp) in mphi.iter().enumerate() {
            let q = mp.dot(&x);
            // Skip the start (the pulse leaves q = 0 moving): a quarter period.
            let phase = t * modes[k].frequency_hz;
            let window = phase > 0.25 && phase < periods + 0.25;
            if window && last[k] != 0.0 && (q > 0.0) != (last[k] > 0.0) {
                crossings[k].push(t - dt * q / (q - last[k]));
            }
            last[k] = q;
        }
    }
    Ok(modes
        .iter()
        .zip(&crossings)
        .map(|(md, c)| {
            let measured_hz = if c.len() >= 3 {
                (c.len() - 1) as f64 / (2.0 * (c[c.len() - 1] - c[0]))
            } else {
                f64::NAN
            };
            RingdownMode {
                linear_hz: md.frequency_hz,
                measured_hz,
                crossings: c.len(),
            }
        })
        .collect())
}
