//! Tests of the two-sided estimate against an independent integrator and the causal window.

extern crate std;
use std::vec::Vec;

use super::*;
use crate::estimator::StateEstimator;
use crate::finite_memory::test_motor::sine_log;
use crate::finite_memory::FiniteMemoryObserver;
use crate::params::MotorParams;

const A: f64 = 61.14;
const B: f64 = 15.14;

/// The test motor's log (`test_motor::sine_log`) for this file's motor.
fn run(times: &[f64], v0: f64, mu: f64, gamma: f64, sigma: f64) -> (Vec<Sample>, Vec<f64>) {
    sine_log(A, B, times, v0, mu, gamma, sigma)
}

fn config(window: f64, mu: f64) -> FiniteMemoryConfig {
    FiniteMemoryConfig::new(MotorParams::new(A, B, 0.0).unwrap(), window, 1e-3).with_coulomb(mu)
}

fn uniform(n: usize, h: f64) -> Vec<f64> {
    (0..n).map(|k| k as f64 * h).collect()
}

#[test]
fn exact_on_a_model_trajectory_with_a_constant_disturbance() {
    // One way (v0 = 1: no reversal), gamma = 1.5, noiseless, 1 kHz: velocity, acceleration
    // and disturbance at every sample, the log's ends included.
    let (samples, truth) = run(&uniform(3000, 1e-3), 1.0, 0.0, 1.5, 0.0);
    let out = two_sided(&config(0.1, 0.0), &samples, &[0.0; 3000]).unwrap();
    assert!(
        out.iter().all(|e| e.is_some()),
        "an estimate at every sample"
    );
    let mut worst = [0.0f64; 2];
    for (k, e) in out.iter().enumerate() {
        let e = e.unwrap();
        worst[0] = worst[0].max((e.velocity - truth[k]).abs());
        // +gamma (a sign error would give -1.5).
        worst[1] = worst[1].max((e.disturbance - 1.5).abs());
    }
    assert!(worst[0] < 1e-6, "{worst:?}");
    assert!(worst[1] < 1e-3, "{worst:?}");
}

#[test]
fn exact_on_jittered_times() {
    let mut t = 0.0;
    let mut r: u64 = 0x9e37_79b9_7f4a_7c15;
    let times: Vec<f64> = (0..2500)
        .map(|_| {
            let now = t;
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            t += 1e-3 * (0.6 + 0.8 * (r >> 11) as f64 / (1u64 << 53) as f64);
            now
        })
        .collect();
    let (samples, truth) = run(&times, 1.0, 0.0, 0.0, 0.0);
    let out = two_sided(&config(0.1, 0.0), &samples, &[0.0; 2500]).unwrap();
    // Every sample, the ends included (where the samples of a half window span a little
    // less than T/2 on these times: the segment goes on beyond the other end).
    assert!(out.iter().all(|e| e.is_some()));
    // A segment shorter than half the window has none (0.04 s < 0.05 s).
    assert!(two_sided(&config(0.1, 0.0), &samples[..40], &[0.0; 40])
        .unwrap()
        .iter()
        .all(|e| e.is_none()));
    let worst = out
        .iter()
        .zip(&truth)
        .filter_map(|(e, v)| e.map(|e| (e.velocity - v).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn centring_halves_the_noise_and_the_factor_says_so() {
    // Noise 1e-3 at 1 kHz, window 0.2 s: the two-sided velocity error against the causal
    // one's at the same window, and the bound factor against the measured error.
    let sigma = 1e-3;
    let (samples, truth) = run(&uniform(6000, 1e-3), 1.0, 0.0, 0.0, sigma);
    let out = two_sided(&config(0.2, 0.0), &samples, &[0.0; 6000]).unwrap();
    let mut causal = FiniteMemoryObserver::new(config(0.2, 0.0)).unwrap();
    let (mut e2, mut e1, mut bound, mut resid, mut n) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (k, s) in samples.iter().enumerate() {
        let c = causal.update(*s);
        if (300..5700).contains(&k) {
            let e = out[k].unwrap();
            e2 += (e.velocity - truth[k]).powi(2);
            e1 += (c.velocity - truth[k]).powi(2);
            bound += e.velocity_std(sigma).powi(2);
            resid += e.residual;
            n += 1.0;
        }
    }
    let (two, one, bound) = ((e2 / n).sqrt(), (e1 / n).sqrt(), (bound / n).sqrt());
    std::eprintln!(
        "two-sided {two:.3e}, causal {one:.3e}, bound {bound:.3e}, residual {:.3e}",
        resid / n
    );
    // (B T = 3 here: measured 0.48; a quarter only for small B T.)
    assert!(two < 0.55 * one, "{two} vs {one}");
    assert!((two / bound - 1.0).abs() < 0.1, "{two} vs bound {bound}");
    assert!((resid / n / sigma - 1.0).abs() < 0.05, "{}", resid / n);
}

#[test]
fn reversals_with_the_switch_model_refined_from_rough_directions() {
    // mu = 2 with reversals every second; directions from nothing (all 0) refined twice: the
    // velocity is exact but at the samples next to a reversal.
    let (samples, truth) = run(&uniform(4000, 1e-3), 0.0, 2.0, 0.0, 0.0);
    let out = two_sided_refined(&config(0.1, 2.0), &samples, &[0.0; 4000], 2).unwrap();
    let mut errors: Vec<f64> = out
        .iter()
        .zip(&truth)
        .skip(100)
        .map(|(e, v)| (e.unwrap().velocity - v).abs())
        .collect();
    errors.sort_by(f64::total_cmp);
    let median = errors[errors.len() / 2];
    let p99 = errors[errors.len() * 99 / 100];
    std::eprintln!("median {median:.2e}, 99th percentile {p99:.2e}");
    assert!(median < 1e-6, "{median}");
    assert!(p99 < 1e-2, "{p99}");
    // Without the refinement (all directions 0) the switch is not modelled: the windows that
    // hold a reversal are biased.
    let rough = two_sided(&config(0.1, 2.0), &samples, &[0.0; 4000]).unwrap();
    let rms = |out: &[Option<TwoSidedEstimate>]| {
        let s: f64 = out
            .iter()
            .zip(&truth)
            .skip(100)
            .map(|(e, v)| (e.unwrap().velocity - v).powi(2))
            .sum();
        (s / 3900.0).sqrt()
    };
    let (refined, rough) = (rms(&out), rms(&rough));
    std::eprintln!("velocity RMS: refined {refined:.2e}, directions all 0 {rough:.2e}");
    assert!(rough > 10.0 * refined, "{rough} vs {refined}");
}

#[test]
fn a_reversal_between_samples_moves_the_friction_there() {
    // Noiseless, mu = 2, reversals every second, window 0.5 s (after the start at rest): the
    // refined passes place each reversal inside its step (from the previous pass's
    // velocities); switching the friction at a sample instead, even with every sample's true
    // direction, leaves an error of up to about mu h that decays as e^(-B t) after each
    // reversal (measured: 3.8e-5 against 1.0e-4 rad/s RMS).
    let n = 6000;
    let (samples, truth) = run(&uniform(n, 1e-3), 0.0, 2.0, 0.0, 0.0);
    let c = config(0.5, 2.0);
    let refined = two_sided_refined(&c, &samples, &std::vec![0.0; n], 3).unwrap();
    let true_directions: Vec<f64> = truth.iter().map(|&v| direction_of(v, 0.0)).collect();
    let at_samples = two_sided(&c, &samples, &true_directions).unwrap();
    let rms = |out: &[Option<TwoSidedEstimate>]| {
        let s: f64 = out
            .iter()
            .zip(&truth)
            .skip(200)
            .map(|(e, v)| (e.unwrap().velocity - v).powi(2))
            .sum();
        (s / (n - 200) as f64).sqrt()
    };
    let (inside, at) = (rms(&refined), rms(&at_samples));
    std::eprintln!("velocity RMS: reversal inside its step {inside:.2e}, at a sample {at:.2e}");
    assert!(inside < 0.5 * at, "{inside} vs {at}");
    // The crossing's fraction: where the line through the two velocities crosses zero.
    assert_eq!(crossing(Some(-1.0), Some(3.0)), Some(0.25));
    assert_eq!(crossing(Some(2.0), Some(-2.0)), Some(0.5));
    assert_eq!(crossing(Some(1.0), Some(2.0)), None);
    assert_eq!(crossing(None, Some(-2.0)), None);
}
