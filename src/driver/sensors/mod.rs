//! Virtual instruments in a run: each sensor's raw value at every dynamic step, its
//! band-limiting filter, the analyser clock and the triggered analyser; the records are
//! written to `DIR/records/` at the end.
//!
//! Signal chain of one channel, per dynamic step `t_k` (uniform `dt`):
//!
//! 1. raw value: accelerometer `a . n` with `a = (v_k - v_{k-1}) / dt` the node (or the
//!    member point's) velocity change over the step; displacement gauge `u . n`; strain
//!    gauge `(l - l_rest(T)) / l_rest(T)` with `l_rest(T) = l_rest (1 + alpha (T - T_ref))`
//!    (a member's `l_rest` is its length, a cable's its unstretched length); thermocouple
//!    the member, cable or fitting temperature;
//! 2. the sensor's Butterworth band-limit, run sample by sample at the step rate `1/dt`
//!    (the analog front end before the analyser's converter: content above the band is
//!    removed before sampling, so a low analyser rate does not alias it);
//! 3. the analyser clock: linear interpolation of the band-limited signal at `k / rate`
//!    (`Resampler`). When the rate is above `1/dt` (256 kHz against a 100 kHz step)
//!    the extra samples are interpolated between steps: they carry nothing above the
//!    simulation's own Nyquist frequency `1/(2 dt)` (`index.json` says `interpolated`);
//! 4. the noise floor, one Gaussian sample per analyser sample;
//! 5. the `TriggeredAnalyser` (all channels captured together).
//!
//! Between the multi-rate driver's dynamic windows nothing is stepped. When a window
//! starts after a gap, the analyser is fed the quasi-static signal over the gap
//! (accelerations zero, the other channels linear between the last dynamic value and the
//! new window's quasi-static placement) at virtual steps of `dt` until a capture in
//! progress completes, so records are finished with the quasi-static value; then the
//! clock skips (`Resampler::skip_to`),
//! the filters are put in their steady state for the quasi-static ramp
//! (`ChannelProcessor::settle_ramp`, lag included), the analyser's pre-trigger history is
//! cleared (no record holds samples from both sides of a skip), and the last
//! pre-trigger length before the new window is fed again. `index.json` lists the
//! quasi-static (padded) and skipped intervals, and each record lists the padded
//! intervals it contains. The quasi-static continuation never triggers the analyser.
//!
//! The sampler is a recorder ([`super::recorder::Recorder`]): `probe` turns a sensor into
//! the raw value it reads from a state of the structure, `sampler` runs the chain and the
//! analyser, `records` writes what the analyser captured.

mod probe;
mod records;
mod sampler;

pub(crate) use sampler::SensorSampler;
