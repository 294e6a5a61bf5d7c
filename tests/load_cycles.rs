//! `cycle:` load SPECs: values late in a long cycling history agree with the cycle-by-cycle
//! recurrence, and a million cycles settle on the periodic regime's start value.

use std::time::Instant;

use thermal_creak::load::parse_spec;

/// The cycle-by-cycle value (relative to the offset), as the recurrence defines it.
fn stepped(amp: f64, t_on: f64, t_off: f64, tc: f64, amp_cool: Option<f64>, t: f64) -> f64 {
    let period = t_on + t_off;
    let mut start = 0.0;
    let mut k = 0;
    loop {
        let t0 = k as f64 * period;
        if t < t0 + t_on {
            return amp + (start - amp) * (-(t - t0) / tc).exp();
        }
        let reached = amp + (start - amp) * (-t_on / tc).exp();
        let cool = if k == 0 {
            amp_cool.unwrap_or(reached)
        } else {
            reached
        };
        if t < t0 + period {
            return cool * (-(t - t0 - t_on) / tc).exp();
        }
        start = cool * (-t_off / tc).exp();
        k += 1;
    }
}

#[test]
fn late_cycles_follow_the_recurrence() {
    for (spec, cool) in [
        ("cycle:amp=10,t_on=600,t_off=900,tc=400,cycles=100000", None),
        (
            "cycle:amp=10,t_on=600,t_off=900,tc=400,amp_cool=7.5,cycles=100000",
            Some(7.5),
        ),
    ] {
        let p = parse_spec(spec).unwrap();
        for cycle in [0.0, 3.0, 63.0, 64.0, 65.0, 200.0, 5000.0] {
            for phase in [0.1, 400.0, 599.0, 601.0, 1400.0] {
                let t = cycle * 1500.0 + phase;
                let (a, b) = (p.value(t), stepped(10.0, 600.0, 900.0, 400.0, cool, t));
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                    "{spec} at {t}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn a_million_cycles_settle_on_the_periodic_start_value() {
    let p = parse_spec("cycle:amp=1,t_on=1,t_off=1,tc=0.5,cycles=1000000").unwrap();
    // Periodic regime: each heating starts from s* = q amp (1 - a) / (1 - q a).
    let (a, q) = ((-2.0f64).exp(), (-2.0f64).exp());
    let fixed = q * (1.0 - a) / (1.0 - q * a);
    let start = Instant::now();
    let late = p.value(1_999_998.0);
    let took = start.elapsed();
    assert!((late - fixed).abs() < 1e-12, "{late} vs {fixed}");
    // After the last cycle the value keeps decaying.
    assert!(p.value(2_000_003.0) < p.value(2_000_001.0));
    eprintln!("value at cycle 999 999: {took:?}");
}
