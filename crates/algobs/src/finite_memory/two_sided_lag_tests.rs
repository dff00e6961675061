//! Tests of the fixed-lag stream against the batch two-sided estimate.

extern crate std;
use std::vec;
use std::vec::Vec;

use super::*;
use crate::finite_memory::test_motor::sine_log;
use crate::finite_memory::{two_sided, two_sided_refined};
use crate::params::MotorParams;

const A: f64 = 61.14;
const B: f64 = 15.14;

fn config(window: f64, mu: f64) -> FiniteMemoryConfig {
    FiniteMemoryConfig::new(MotorParams::new(A, B, 0.0).unwrap(), window, 1e-3)
        .with_coulomb(mu)
        .with_direction_threshold(1e-3)
}

/// Times at 1 kHz with +-20 % jitter (a fixed sequence).
fn jittered(n: usize) -> Vec<f64> {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut t = 0.0;
    (0..n)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            let now = t;
            t += 1e-3 * (0.8 + 0.4 * u);
            now
        })
        .collect()
}

/// A rough first guess of the directions (what a causal estimate gives): the sign of the
/// position's change over the last 10 samples.
fn guess(samples: &[Sample]) -> Vec<f64> {
    (0..samples.len())
        .map(|k| {
            let d = samples[k].position - samples[k.saturating_sub(10)].position;
            if d.abs() < 1e-3 {
                0.0
            } else {
                d.signum()
            }
        })
        .collect()
}

/// Stream `samples` (one segment per slice of `cuts`), returning every estimate and the
/// largest number of pending samples seen.
fn stream(
    config: &FiniteMemoryConfig,
    segments: &[&[Sample]],
    dirs: &[&[f64]],
    passes: usize,
) -> (Vec<Option<TwoSidedEstimate>>, usize) {
    let mut lag = TwoSidedLag::new(config, passes).unwrap();
    let mut out = Vec::new();
    let (mut pushed, mut worst_pending, mut worst_ring) = (0usize, 0usize, 0usize);
    for (seg, dir) in segments.iter().zip(dirs) {
        for (s, d) in seg.iter().zip(dir.iter()) {
            lag.push(*s, *d, &mut |e| out.push(e)).unwrap();
            pushed += 1;
            worst_pending = worst_pending.max(pushed - out.len());
            worst_ring = worst_ring.max(lag.stages.iter().map(|s| s.ring.len()).max().unwrap());
        }
        lag.finish(&mut |e| out.push(e)).unwrap();
        assert_eq!(
            out.len(),
            pushed,
            "every sample has its estimate after finish"
        );
    }
    (out, worst_pending.max(worst_ring))
}

#[test]
fn equals_the_batch_form_bit_for_bit_through_reversals_jitter_and_a_restart() {
    // Reversals (v0 = 0), sign friction mu = 2 modelled, noise 1e-3, jittered times; two
    // segments (a restart after sample 2500); 2 refinement passes: a cascade of 3 stages.
    let times = jittered(5000);
    let (samples, _) = sine_log(A, B, &times, 0.0, 2.0, 0.0, 1e-3);
    let dirs = guess(&samples);
    let config = config(0.2, 2.0);
    let (a, b) = samples.split_at(2500);
    let (da, db) = dirs.split_at(2500);
    let (streamed, bound) = stream(&config, &[a, b], &[da, db], 2);
    let mut batch = two_sided_refined(&config, a, da, 2).unwrap();
    batch.extend(two_sided_refined(&config, b, db, 2).unwrap());
    assert_eq!(streamed.len(), batch.len());
    for (k, (s, t)) in streamed.iter().zip(&batch).enumerate() {
        assert_eq!(s, t, "sample {k}");
    }
    // The refinement changed directions (so the cascade's stages mattered) ...
    let first = two_sided(&config, a, da).unwrap();
    assert!(first.iter().zip(&batch).any(|(f, r)| f != r));
    // ... and memory is a few windows of samples (0.2 s at 0.8-1.2 ms: <= 250 each), not
    // the log: 3 stages of T/2 pending, each ring within two windows.
    assert!(bound <= 2 * 250 + 2, "pending or ring {bound}");
    assert!(bound >= 250, "the lag is three half windows: {bound}");
}

#[test]
fn without_friction_one_stage_half_a_window_behind() {
    let times: Vec<f64> = (0..3000).map(|k| k as f64 * 1e-3).collect();
    let (samples, truth) = sine_log(A, B, &times, 1.0, 0.0, 1.5, 0.0);
    let config = config(0.1, 0.0);
    let mut lag = TwoSidedLag::new(&config, 2).unwrap();
    assert_eq!(lag.stages(), 1);
    let mut out = Vec::new();
    for (k, s) in samples.iter().enumerate() {
        lag.push(*s, 0.0, &mut |e| out.push(e)).unwrap();
        // Sample j is given once a sample more than T/2 = 50 steps later has arrived.
        assert_eq!(out.len(), (k + 1).saturating_sub(51), "after sample {k}");
    }
    lag.finish(&mut |e| out.push(e)).unwrap();
    assert_eq!(out, two_sided(&config, &samples, &vec![0.0; 3000]).unwrap());
    // Exact on the model's trajectory (gamma = 1.5), as the batch form is.
    let worst = out
        .iter()
        .zip(&truth)
        .map(|(e, v)| (e.unwrap().velocity - v).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-5, "velocity error {worst}");
}

#[test]
fn a_time_that_does_not_increase_is_an_error_and_short_segments_get_none() {
    let config = config(0.1, 0.0);
    let mut lag = TwoSidedLag::new(&config, 0).unwrap();
    let mut out = Vec::new();
    lag.push(Sample::new(0.0, 0.0, 0.0), 0.0, &mut |e| out.push(e))
        .unwrap();
    assert!(lag
        .push(Sample::new(0.0, 0.0, 0.0), 0.0, &mut |e| out.push(e))
        .is_err());
    // Three samples cannot carry an estimate (four are needed): None for each, at finish.
    for k in 1..3 {
        lag.push(Sample::new(k as f64 * 1e-3, 0.0, 0.0), 0.0, &mut |e| {
            out.push(e)
        })
        .unwrap();
    }
    lag.finish(&mut |e| out.push(e)).unwrap();
    assert_eq!(out, vec![None; 3]);
    assert!(TwoSidedLag::new(&FiniteMemoryConfig::new(MotorParams::PAPER, -1.0, 1e-3), 0).is_err());
}
