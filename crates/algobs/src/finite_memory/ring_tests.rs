//! Tests of the ring's size: the window never loses a sample for room in silence, and the
//! observer's memory follows the samples, not the nominal step it was given.
extern crate std;
use std::vec;
use std::vec::Vec;

use crate::estimator::{Estimate, Sample, StateEstimator};
use crate::finite_memory::test_motor::sine_log;
use crate::finite_memory::{FiniteMemoryConfig, FiniteMemoryObserver, WindowObserver, WindowSlot};
use crate::finite_memory::{INITIAL_SLOTS, KERNEL_SAMPLES};
use crate::params::MotorParams;

const A: f64 = 61.14;
const B: f64 = 15.14;

fn params() -> MotorParams {
    MotorParams::new(A, B, 0.0).unwrap()
}

fn log(step: f64, seconds: f64, sigma: f64) -> (Vec<Sample>, Vec<f64>) {
    let n = (seconds / step).round() as usize + 1;
    let times: Vec<f64> = (0..n).map(|k| k as f64 * step).collect();
    sine_log(A, B, &times, 0.3, 0.0, 0.0, sigma)
}

fn run(obs: &mut impl StateEstimator, samples: &[Sample]) -> Vec<Estimate> {
    samples.iter().map(|s| obs.update(*s)).collect()
}

/// A nominal step ten times the real one (a first interval that came late, or a wrong
/// setting) sizes a ring that holds a tenth of the window: the observer grows it and gives
/// the estimates of an observer told the right step.
#[test]
fn a_nominal_step_too_long_changes_no_estimate() {
    let (samples, truth) = log(1e-3, 3.0, 1e-3);
    let right = FiniteMemoryConfig::new(params(), 0.1, 1e-3);
    let wrong = FiniteMemoryConfig::new(params(), 0.1, 1e-2);
    let mut reference = FiniteMemoryObserver::new(right).unwrap();
    let mut grown = FiniteMemoryObserver::new(wrong).unwrap();
    assert_eq!(grown.capacity(), wrong.capacity());
    let (r, g) = (run(&mut reference, &samples), run(&mut grown, &samples));
    assert!(grown.capacity() >= 101, "{}", grown.capacity());
    assert_eq!(grown.shortened(), 0);
    let mut worst: f64 = 0.0;
    for k in 0..samples.len() {
        assert_eq!(r[k].ready, g[k].ready, "row {k}");
        if r[k].ready {
            worst = worst.max((r[k].velocity - g[k].velocity).abs());
        }
    }
    // (The reference runs the uniform kernels, the grown one the sums: equal to rounding.)
    assert!(worst < 1e-9, "{worst}");
    let k = samples.len() - 1;
    assert!((g[k].velocity - truth[k]).abs() < 0.05);
}

/// A ring of the caller's that is too small for the samples gives no estimate for the
/// windows it cannot hold, and estimates again once the samples fit.
#[test]
fn a_fixed_ring_too_small_reports_nothing_rather_than_a_shorter_window() {
    // 1 kHz for 1 s, then 4 kHz for 0.5 s, then 1 kHz: a ring of 2 x 101 + 8 holds the first
    // and last parts, not the dense one (a 0.1 s window of 401 samples).
    let mut times = Vec::new();
    let mut t = 0.0;
    while t < 2.5 {
        times.push(t);
        t += if (1.0..1.5).contains(&t) {
            2.5e-4
        } else {
            1e-3
        };
    }
    let (samples, _) = sine_log(A, B, &times, 0.3, 0.0, 0.0, 0.0);
    let config = FiniteMemoryConfig::new(params(), 0.1, 1e-3);
    let mut ring = vec![WindowSlot::default(); config.capacity()];
    let mut fixed = WindowObserver::new(config, &mut ring[..]).unwrap();
    let mut own = FiniteMemoryObserver::new(config).unwrap();
    let mut silent_gaps = 0;
    for s in &samples {
        let (f, o) = (fixed.update(*s), own.update(*s));
        assert!(
            o.ready || s.t < 0.1 + 1e-9,
            "the growing ring estimates at {}",
            s.t
        );
        if f.ready {
            // Whenever the fixed ring reports, it is the full window's estimate.
            assert!(
                (f.velocity - o.velocity).abs() < 1e-8,
                "{}: {} {}",
                s.t,
                f.velocity,
                o.velocity
            );
        } else if s.t >= 0.1 + 1e-9 {
            silent_gaps += 1;
            // Nothing is reported from the first dense window until the dense part has left.
            assert!(s.t > 1.0 && s.t <= 1.6 + 1e-6, "{}", s.t);
        }
    }
    assert!(fixed.shortened() > 0);
    assert!(silent_gaps > 100, "{silent_gaps}");
    assert_eq!(own.shortened(), 0);
}

/// A window of more samples than the kernels are made for runs on the samples' own times
/// with a ring that starts small: memory follows the samples, not the window asked for.
#[test]
fn a_long_window_allocates_for_the_samples_seen() {
    let step = 1e-3;
    let config = FiniteMemoryConfig::new(params(), 1e3, step);
    assert!(config.samples() > KERNEL_SAMPLES);
    let mut obs = FiniteMemoryObserver::new(config).unwrap();
    assert!(obs.kernels().is_none());
    assert_eq!(obs.capacity(), INITIAL_SLOTS);
    let (samples, _) = log(step, 3.0, 0.0);
    let out = run(&mut obs, &samples);
    assert!(out.iter().all(|e| !e.ready));
    assert_eq!(obs.capacity(), INITIAL_SLOTS);
    // The centred smoother needs the kernels: refused, not allocated.
    assert!(FiniteMemoryObserver::new(config.with_lag(10)).is_err());
}
