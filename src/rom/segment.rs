//! Load profiles as exponential-polynomial segments `c0 + c1 s + c2 exp(-r s)` between
//! their breakpoints (every built-in [`LoadProfile`] is exactly of this form there).

use crate::load::LoadProfile;

use super::error::RomError;
use super::modal::InputSeg;

/// The exponential rate `1/T` of a profile's segments (0 for piecewise-linear ones).
fn rate_of(p: &LoadProfile) -> f64 {
    match p {
        LoadProfile::Ramp { .. } | LoadProfile::Table(_) => 0.0,
        LoadProfile::Exp { tau0, .. } => 1.0 / tau0,
        LoadProfile::Cycle(c) => 1.0 / c.tc,
    }
}

/// The segment of `p` on `[t0, t1]` (no breakpoint inside), scaled by `gain`.
pub(crate) fn segment(p: &LoadProfile, gain: f64, t0: f64, t1: f64) -> Result<InputSeg, RomError> {
    let len = t1 - t0;
    if !len.is_finite() || len <= 0.0 {
        return Err(RomError::Load {
            t: t0,
            message: format!("empty or infinite segment [{t0}, {t1}]"),
        });
    }
    let r = rate_of(p);
    // The value at the start (profiles are right-continuous at their breakpoints) and
    // the slope inside the segment, where it is smooth.
    let u0 = p.value(t0);
    let seg = if r > 0.0 {
        let sm = (0.5 * len).min(1.0 / r);
        let b = -p.rate(t0 + sm) * (r * sm).exp() / r;
        InputSeg {
            c0: (u0 - b) * gain,
            c1: 0.0,
            c2: b * gain,
            rate: r,
        }
    } else {
        InputSeg {
            c0: u0 * gain,
            c1: p.rate(t0 + 0.5 * len) * gain,
            c2: 0.0,
            rate: 0.0,
        }
    };
    // Verify the representation at the ends and the middle.
    for s in [0.0, 0.5 * len, 0.999 * len] {
        let expect = p.value(t0 + s) * gain;
        let got = seg.eval(0, s);
        let scale = seg.c0.abs() + (seg.c1 * s).abs() + seg.c2.abs() + expect.abs();
        if (got - expect).abs() > 1e-9 * scale.max(1e-300) {
            return Err(RomError::Load {
                t: t0,
                message: format!(
                    "profile is not exponential-polynomial on [{t0}, {t1}] (at t = {}: {expect} vs fit {got})",
                    t0 + s
                ),
            });
        }
    }
    Ok(seg)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::load::CycleProfile;

    #[test]
    fn segments_reproduce_every_profile() {
        let mut c = CycleProfile::new(2.0, 10.0, 3.0);
        c.cycles = 2;
        let profiles = [
            LoadProfile::ramp(1e-3, 0.5),
            LoadProfile::exp(2.0, 1.78, 100.0),
            LoadProfile::Cycle(c),
        ];
        for p in &profiles {
            let mut cuts = vec![0.0];
            cuts.extend(p.breakpoints(50.0));
            cuts.push(50.0);
            for w in cuts.windows(2) {
                let seg = segment(p, 2.0, w[0], w[1]).unwrap();
                for k in 0..=10 {
                    let s = (w[1] - w[0]) * k as f64 / 10.0;
                    let want = 2.0 * p.value(w[0] + s);
                    assert!(
                        (seg.eval(0, s) - want).abs() < 1e-12 * (1.0 + want.abs()),
                        "{p:?}"
                    );
                }
            }
        }
    }
}
