//! Tests of the start-up span: until the samples span the window the causal observer reports
//! the estimate of the window that exists, which is the full window's own regression on fewer
//! samples.
extern crate std;
use std::vec::Vec;

use crate::estimator::{Estimate, Sample, StateEstimator};
use crate::finite_memory::test_motor::sine_log;
use crate::finite_memory::{FiniteMemoryConfig, FiniteMemoryObserver};
use crate::params::MotorParams;

fn log(a: f64, b: f64, mu: f64, sigma: f64) -> (Vec<Sample>, Vec<f64>) {
    let times: Vec<f64> = (0..3001).map(|k| k as f64 * 1e-3).collect();
    sine_log(a, b, &times, 0.3, mu, 0.0, sigma)
}

fn run(config: FiniteMemoryConfig, samples: &[Sample]) -> Vec<Estimate> {
    let mut obs = FiniteMemoryObserver::new(config).unwrap();
    samples.iter().map(|s| obs.update(*s)).collect()
}

/// A 1 s window reporting from 0.05 s: at each time `t < 1` its estimate is that of the window
/// `[0, t]`, so at t = 0.3 s it equals a 0.3 s window's first estimate; from 1 s on it is the
/// 1 s window's. On the accumulators (`B T = 1`) and on the queue (`B T = 15`).
#[test]
fn the_window_grows_from_the_start_up_span() {
    for b in [1.0, 15.14] {
        let params = MotorParams::new(61.14, b, 0.0).unwrap();
        let (samples, truth) = log(61.14, b, 0.0, 1e-3);
        let long = FiniteMemoryConfig::new(params, 1.0, 1e-3);
        let grown = run(long.with_startup(0.05), &samples);
        let fixed = run(long, &samples);
        let short = run(FiniteMemoryConfig::new(params, 0.3, 1e-3), &samples);
        // Nothing before 0.05 s, every sample from it on.
        assert!(grown[..50].iter().all(|e| e.state().is_none()), "b {b}");
        assert!(grown[50..].iter().all(|e| e.state().is_some()), "b {b}");
        let v = |e: &Estimate| e.state().unwrap().0;
        let at = 300;
        assert!(
            (v(&grown[at]) - v(&short[at])).abs() < 1e-9,
            "b {b}: {} vs {}",
            v(&grown[at]),
            v(&short[at])
        );
        assert!(short[at - 1].state().is_none());
        for k in 1000..3001 {
            assert!((v(&grown[k]) - v(&fixed[k])).abs() < 1e-9, "b {b} k {k}");
        }
        // And it is right: the error over [0.05, 1) s is that of windows of that span.
        let rms = |r: core::ops::Range<usize>| {
            let s: f64 = r.clone().map(|k| (v(&grown[k]) - truth[k]).powi(2)).sum();
            (s / r.len() as f64).sqrt()
        };
        assert!(rms(300..1000) < 5e-3, "b {b}: {}", rms(300..1000));
        assert!(rms(50..300) < 0.2, "b {b}: {}", rms(50..300));
    }
}

/// With the friction-switch model the grown window learns its directions from its first
/// estimate as the full window does: through reversals it stays on the truth.
#[test]
fn the_grown_window_follows_reversals() {
    let params = MotorParams::new(61.14, 15.14, 0.0).unwrap();
    let (samples, truth) = log(61.14, 15.14, 2.0, 1e-3);
    let config = FiniteMemoryConfig::new(params, 0.5, 1e-3)
        .with_coulomb(2.0)
        .with_startup(0.05);
    let out = run(config, &samples);
    let s: f64 = (300..3001)
        .map(|k| (out[k].state().unwrap().0 - truth[k]).powi(2))
        .sum();
    let rms = (s / 2701.0).sqrt();
    assert!(rms < 3e-3, "{rms}");
}
