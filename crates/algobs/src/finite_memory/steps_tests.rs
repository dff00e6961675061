//! Tests of the load-step observer against an independent integrator.

extern crate std;
use std::vec::Vec;

use super::*;
use crate::finite_memory::test_motor::{rk4, Gaussian};
use crate::params::MotorParams;

const A: f64 = 61.14;
const B: f64 = 15.14;

/// Samples `(t, theta, V)` and the true velocity of `theta'' + B theta' + gamma(t) = A V`
/// with `V = 0.5 + 0.3 sin(2 pi 1.3 t)` (one way: 0.8 to 3.1 rad/s), `gamma = 1` plus `d` from `tc` on, by RK4 (`test_motor.rs`) with 16
/// sub-steps per sample (independent of the observer's exact sampled model), from rest, with
/// white position noise `sigma` (a fixed xorshift generator, Box-Muller).
fn run(rate: f64, duration: f64, d: f64, tc: f64, sigma: f64) -> (Vec<Sample>, Vec<f64>) {
    let h = 1.0 / rate;
    let input = |t: f64| 0.5 + 0.3 * (2.0 * core::f64::consts::PI * 1.3 * t).sin();
    let n = (duration * rate) as usize;
    let mut x = [0.0f64, 0.0];
    let mut noise = Gaussian(0x9e37_79b9_7f4a_7c15);
    let (mut samples, mut truth) = (Vec::new(), Vec::new());
    for k in 0..n {
        let t = k as f64 * h;
        samples.push(Sample::new(t, x[0] + noise.sample(sigma), input(t)));
        truth.push(x[1]);
        // The load of the whole interval is that at its start (the step lies on the grid).
        let g = 1.0 + if t >= tc - 1e-12 { d } else { 0.0 };
        x = rk4(|s, x| [x[1], A * input(s) - B * x[1] - g], x, t, h, 16);
    }
    (samples, truth)
}

fn config(window: f64, h: f64) -> FiniteMemoryConfig {
    FiniteMemoryConfig::new(MotorParams::new(A, B, 0.0).unwrap(), window, h)
}

#[test]
fn without_a_step_it_is_the_plain_observer() {
    let (samples, _) = run(2000.0, 3.0, 0.0, 0.0, 1e-4);
    let mut plain = FiniteMemoryObserver::new(config(0.1, 5e-4)).unwrap();
    let mut obs = LoadStepObserver::new(config(0.1, 5e-4), DEFAULT_STEP_THRESHOLD, 0.0).unwrap();
    for s in &samples {
        assert_eq!(obs.update(*s), plain.update(*s));
    }
    assert_eq!(obs.detections(), 0);
}

#[test]
fn a_load_step_is_found_and_modelled_exactly() {
    // 2 kHz, a 0.1 s window, a 6 rad/s^2 step at 1.5 s, noise 1e-5 rad.
    let (tc, d) = (1.5, 6.0);
    let (samples, truth) = run(2000.0, 2.0, d, tc, 1e-5);
    let mut plain = FiniteMemoryObserver::new(config(0.1, 5e-4)).unwrap();
    let mut obs = LoadStepObserver::new(config(0.1, 5e-4), DEFAULT_STEP_THRESHOLD, 0.0).unwrap();
    let (mut found, mut worst_plain, mut worst_step, mut worst_dist) =
        (None, 0.0f64, 0.0f64, 0.0f64);
    for (s, v) in samples.iter().zip(&truth) {
        let p = plain.update(*s);
        let e = obs.update(*s);
        if found.is_none() && obs.detections() > 0 {
            found = Some((s.t, obs.modelled_step().unwrap()));
        }
        if s.t >= tc && s.t < tc + 0.1 {
            worst_plain = worst_plain.max((p.velocity - v).abs());
            if let Some((at, _)) = found {
                // (Right after the detection the step is learnt from a few samples: noisy, not
                // biased; 10 ms later the error is the window's noise.)
                if s.t > at + 0.01 {
                    worst_step = worst_step.max((e.velocity - v).abs());
                    // The disturbance after the step is gamma + d = 7 (a sign error: -5).
                    worst_dist = worst_dist.max((e.disturbance.unwrap() - (1.0 + d)).abs());
                }
            }
        }
    }
    let (at, modelled) = found.expect("the step is detected");
    std::eprintln!(
        "detected at {at} (step at {tc}, modelled at {modelled}); worst velocity error from 10 ms after the detection {worst_step:.2e} (plain window {worst_plain:.2e}); disturbance {worst_dist:.2e}"
    );
    // The delay: a fifth of the window (`min_after`) and the confirmation, 24 ms here.
    assert!(at > tc && at < tc + 0.03, "{at}");
    assert!((modelled - tc).abs() <= 1.5e-3, "{modelled}");
    assert!(worst_plain > 5e-2, "{worst_plain}");
    assert!(worst_step < 1e-3, "{worst_step}");
    assert!(worst_dist < 5e-2, "{worst_dist}");
    assert_eq!(obs.detections(), 1);
}
