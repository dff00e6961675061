//! Tests of the single-precision observer against closed-form truth and the `f64` observer.

extern crate std;
use std::vec;
use std::vec::Vec;

use super::*;
use crate::estimator::{Sample, StateEstimator};
use crate::finite_memory::test_motor::rk4;
use crate::finite_memory::{WindowObserver, WindowSlot};
use crate::params::MotorParams;
use crate::WrappingCounter;

const A: f64 = 61.14;
const B: f64 = 15.14;

/// A closed-form trajectory of `theta'' + B theta' + gamma = A V` with
/// `V = v0 + a1 sin(w t)`, started on its periodic solution (no transient): position,
/// velocity, acceleration at `t`.
struct Sine {
    v0: f64,
    a1: f64,
    w: f64,
    gamma: f64,
    offset: f64,
}

impl Sine {
    fn input(&self, t: f64) -> f64 {
        self.v0 + self.a1 * (self.w * t).sin()
    }
    fn state(&self, t: f64) -> (f64, f64, f64) {
        let (s, c) = (self.w * t).sin_cos();
        let k = A * self.a1 / (B * B + self.w * self.w);
        let drift = (A * self.v0 - self.gamma) / B;
        let p = self.offset + drift * t + k * (-B * c / self.w - s);
        let v = drift + k * (B * s - self.w * c);
        let acc = k * (B * self.w * c + self.w * self.w * s);
        (p, v, acc)
    }
}

fn config(window: f64, h: f64) -> FiniteMemoryConfig {
    FiniteMemoryConfig::new(MotorParams::new(A, B, 0.0).unwrap(), window, h)
}

/// Runs the f32 observer on the samples `(t, theta, u)` as a controller would feed them (steps
/// and increments in f32); the estimates per sample.
fn run_f32(
    config: FiniteMemoryConfig,
    cap: usize,
    samples: &[(f64, f64, f64)],
) -> Vec<Option<PerOutput<f32>>> {
    let mut ring = vec![SlotF32::default(); cap];
    let mut obs = FiniteMemoryF32::new(config, &mut ring[..]).unwrap();
    let mut prev = samples[0];
    samples
        .iter()
        .map(|&s| {
            let out = obs.update((s.0 - prev.0) as f32, (s.1 - prev.1) as f32, s.2 as f32);
            prev = s;
            out
        })
        .collect()
}

fn uniform(sine: &Sine, h: f64, n: usize) -> Vec<(f64, f64, f64)> {
    (0..n)
        .map(|k| {
            let t = k as f64 * h;
            (t, sine.state(t).0, sine.input(t))
        })
        .collect()
}

const PAPERISH: Sine = Sine {
    v0: 0.3,
    a1: 0.9,
    w: 2.0 * core::f64::consts::PI * 2.0,
    gamma: 2.0,
    offset: 0.0,
};

#[test]
fn exact_on_a_model_trajectory_velocity_acceleration_and_disturbance() {
    // 8 kHz, windows 0.02 / 0.05 / 0.1 s: the regression is exact for the model; what is left
    // is f32 rounding and the linear interpolation of a 2 Hz sine between samples.
    let h = 1.25e-4;
    let samples = uniform(&PAPERISH, h, 16_000);
    for window in [0.02, 0.05, 0.1] {
        let out = run_f32(config(window, h), 900, &samples);
        let mut worst = [0.0f64; 3];
        let mut seen = 0;
        for (k, o) in out.iter().enumerate() {
            let Some(o) = o else { continue };
            seen += 1;
            let (_, v, a) = PAPERISH.state(samples[k].0);
            worst[0] = worst[0].max((o.velocity as f64 - v).abs());
            worst[1] = worst[1].max((o.acceleration as f64 - a).abs());
            // The disturbance is +gamma: a sign error would give -2.
            worst[2] = worst[2].max((o.disturbance as f64 - PAPERISH.gamma).abs());
        }
        assert!(
            seen > 16_000 - (window / h) as usize - 2,
            "{window}: {seen}"
        );
        // Velocities up to 4 rad/s, accelerations up to 50 rad/s^2.
        assert!(worst[0] < 2e-4, "{window}: velocity {worst:?}");
        assert!(worst[1] < 1.5e-2, "{window}: acceleration {worst:?}");
        assert!(worst[2] < 1.5e-2, "{window}: disturbance {worst:?}");
    }
}

#[test]
fn agrees_with_the_f64_observer() {
    // The same regression as the f64 window observer: on a noiseless model trajectory the two
    // agree to f32 rounding, far below any noise's effect.
    let h = 1e-3;
    let samples = uniform(&PAPERISH, h, 3_000);
    let cfg = config(0.1, h);
    let single = run_f32(cfg, 220, &samples);
    let mut ring = vec![WindowSlot::default(); 220];
    let mut double = WindowObserver::new(cfg, &mut ring[..]).unwrap();
    let mut worst = 0.0f64;
    for (s, o) in samples.iter().zip(&single) {
        let d = double.update(Sample::new(s.0, s.1, s.2));
        assert_eq!(d.ready, o.is_some(), "ready at the same samples");
        if let Some(o) = o {
            worst = worst.max((o.velocity as f64 - d.velocity).abs());
        }
    }
    assert!(worst < 5e-5, "{worst}");
}

#[test]
fn exact_on_jittered_steps() {
    // Steps h (1 + 0.4 (r - 0.5)): +-20 % jitter, every step's own model.
    let h = 1.25e-4;
    let mut t = 0.0;
    let mut r: u64 = 0x2545_f491_4f6c_dd1d;
    let samples: Vec<_> = (0..12_000)
        .map(|_| {
            let s = (t, PAPERISH.state(t).0, PAPERISH.input(t));
            r ^= r << 13;
            r ^= r >> 7;
            r ^= r << 17;
            t += h * (1.0 + 0.4 * ((r >> 11) as f64 / (1u64 << 53) as f64 - 0.5));
            s
        })
        .collect();
    let out = run_f32(config(0.05, h), 600, &samples);
    let worst = out
        .iter()
        .zip(&samples)
        .filter_map(|(o, s)| o.map(|o| (o.velocity as f64 - PAPERISH.state(s.0).1).abs()))
        .fold(0.0, f64::max);
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn an_hour_at_8_khz_with_a_1e4_turn_offset_loses_nothing() {
    // Encoder counts at 8192 per revolution from a 32-bit register, 1e4 turns in, the motor
    // turning one way (about 570 turns in the hour): the RMS error of the last 10 s is that
    // of the first 10 s.
    let h = 1.25e-4;
    let cpr = 8192.0;
    let scale = (2.0 * core::f64::consts::PI / cpr) as f32;
    let sine = Sine {
        offset: 1e4 * 2.0 * core::f64::consts::PI,
        ..PAPERISH
    };
    let mut ring = vec![SlotF32::default(); 410];
    let mut obs = FiniteMemoryF32::new(config(0.05, h), &mut ring[..]).unwrap();
    let mut counter = WrappingCounter::new(32);
    let n: u64 = 3600 * 8000;
    let tenth = 10 * 8000;
    let (mut first, mut last) = ((0.0, 0u64), (0.0, 0u64));
    for k in 0..n {
        let t = k as f64 * h;
        let (p, _, _) = sine.state(t);
        let counts = (p / (2.0 * core::f64::consts::PI) * cpr).floor() as i64;
        let dy = counter.delta(counts as u32) as f32 * scale;
        let out = obs.update(h as f32, dy, sine.input(t) as f32);
        if k < tenth || k >= n - tenth {
            if let Some(o) = out {
                let e = o.velocity as f64 - sine.state(t).1;
                let acc = if k < tenth { &mut first } else { &mut last };
                acc.0 += e * e;
                acc.1 += 1;
            }
        }
    }
    let rms = |a: (f64, u64)| (a.0 / a.1 as f64).sqrt();
    let (r0, r1) = (rms(first), rms(last));
    assert!(r0 > 0.0 && r0 < 2e-2, "{r0}");
    assert!(r1 <= 1.3 * r0, "first 10 s {r0}, last 10 s {r1}");
}

#[test]
fn rejected_samples_change_nothing() {
    let h = 1e-3;
    let samples = uniform(&PAPERISH, h, 400);
    let clean = run_f32(config(0.05, h), 110, &samples);
    let mut ring = vec![SlotF32::default(); 110];
    let mut obs = FiniteMemoryF32::new(config(0.05, h), &mut ring[..]).unwrap();
    let mut prev = samples[0];
    for (k, s) in samples.iter().enumerate() {
        if k == 200 {
            assert!(obs.update(f32::NAN, 0.0, 0.0).is_none());
            assert!(obs.update(0.0, 0.0, 0.0).is_none());
            assert!(obs.update(-1e-3, 0.0, 0.0).is_none());
            assert!(obs.update(h as f32, f32::INFINITY, 0.0).is_none());
        }
        let out = obs.update((s.0 - prev.0) as f32, (s.1 - prev.1) as f32, s.2 as f32);
        prev = *s;
        assert_eq!(out, clean[k], "sample {k}");
    }
}

#[test]
fn a_full_ring_reports_nothing_and_a_long_gap_restarts() {
    let h = 1e-3;
    let samples = uniform(&PAPERISH, h, 600);
    // 0.05 s holds 51 samples; a ring of 30 cannot hold a window: no estimate, ever (never
    // a shorter window in silence).
    let mut ring = vec![SlotF32::default(); 30];
    let mut obs = FiniteMemoryF32::new(config(0.05, h), &mut ring[..]).unwrap();
    let mut prev = samples[0];
    for s in &samples {
        let o = obs.update((s.0 - prev.0) as f32, (s.1 - prev.1) as f32, s.2 as f32);
        assert!(o.is_none(), "at {}", s.0);
        prev = *s;
    }
    assert!(obs.shortened() > 500, "{}", obs.shortened());
    // Samples twice as dense for 0.1 s in a ring for the nominal step: nothing while a window
    // misses a sample, then the estimates of a ring large enough.
    let mut times: Vec<f64> = (0..300).map(|k| k as f64 * h).collect();
    times.extend((1..=200).map(|k| 0.299 + k as f64 * h / 2.0));
    times.extend((1..300).map(|k| 0.399 + k as f64 * h));
    let (mut small, mut large) = (vec![SlotF32::default(); 60], vec![SlotF32::default(); 200]);
    let mut a = FiniteMemoryF32::new(config(0.05, h), &mut small[..]).unwrap();
    let mut b = FiniteMemoryF32::new(config(0.05, h), &mut large[..]).unwrap();
    let (mut prev, mut gaps) = (0.0f64, 0);
    for &t in &times {
        let (y, u) = (PAPERISH.state(t).0, PAPERISH.input(t));
        let (dt, dy) = ((t - prev) as f32, (y - PAPERISH.state(prev).0) as f32);
        let (oa, ob) = (a.update(dt, dy, u as f32), b.update(dt, dy, u as f32));
        match (oa, ob) {
            (Some(x), Some(y)) => {
                let d = (x.velocity - y.velocity).abs();
                assert!(d <= 1e-4 * y.velocity.abs().max(1.0), "at {t}: {x:?} {y:?}");
            }
            (None, Some(_)) => {
                gaps += 1;
                assert!(t > 0.3 && t < 0.46, "at {t}");
            }
            (o, _) => assert!(o.is_none() && t < 0.06, "at {t}"),
        }
        prev = t;
    }
    assert!(gaps > 50, "{gaps}");
    // A step longer than the window: nothing until the new samples span it again.
    let mut ring = vec![SlotF32::default(); 110];
    let mut obs = FiniteMemoryF32::new(config(0.05, h), &mut ring[..]).unwrap();
    let mut prev = samples[0];
    let mut after_gap = Vec::new();
    for (k, s) in samples.iter().enumerate() {
        let dt = if k == 300 { 0.2 } else { (s.0 - prev.0) as f32 };
        let out = obs.update(dt, (s.1 - prev.1) as f32, s.2 as f32);
        if k >= 300 {
            after_gap.push(out.is_some());
        }
        prev = *s;
    }
    let first_ready = after_gap.iter().position(|&r| r).unwrap();
    assert_eq!(first_ready, 50, "ready again once 51 samples span 0.05 s");
}

#[test]
fn long_windows_against_the_time_constant_are_refused() {
    let mut ring = vec![SlotF32::default(); 400];
    // B T = 15.14 * 0.25 = 3.8 > 3.
    let err = FiniteMemoryF32::new(config(0.25, 1e-3), &mut ring[..]).unwrap_err();
    assert!(matches!(err, ParamError::OutOfRange { .. }), "{err}");
    assert!(FiniteMemoryF32::new(config(0.19, 1e-3), &mut ring[..]).is_ok());
    // The check alone says the same, whatever the ring.
    assert_eq!(check_config_f32(&config(0.25, 1e-3)), Err(err));
    assert!(check_config_f32(&config(0.19, 1e-3)).is_ok());
    let lagged = config(0.1, 1e-3).with_lag(10);
    assert!(check_config_f32(&lagged).is_err());
    assert!(FiniteMemoryF32::new(lagged, &mut ring[..]).is_err());
}

#[test]
fn friction_switch_through_reversals_matches_the_f64_observer() {
    // Sign friction (mu = 2) simulated by a fine RK4 of the discontinuous model, reversals
    // every half period; the switch model in both observers.
    let mu = 2.0;
    let h = 1.25e-4;
    let input = |t: f64| 0.9 * (2.0 * core::f64::consts::PI * 0.5 * t).sin();
    let f = |t: f64, x: [f64; 2]| [x[1], A * input(t) - B * x[1] - mu * x[1].signum()];
    let mut x = [0.0, 0.0];
    let mut samples = Vec::new();
    let mut truth = Vec::new();
    for k in 0..24_000 {
        let t = k as f64 * h;
        samples.push((t, x[0], input(t)));
        truth.push(x[1]);
        x = rk4(f, x, t, h, 8);
    }
    let cfg = config(0.05, h).with_coulomb(mu);
    let single = run_f32(cfg, 410, &samples);
    let mut ring = vec![WindowSlot::default(); 410];
    let mut double = WindowObserver::new(cfg, &mut ring[..]).unwrap();
    let (mut e32, mut e64, mut n) = (0.0, 0.0, 0);
    for ((s, o), v) in samples.iter().zip(&single).zip(&truth) {
        let d = double.update(Sample::new(s.0, s.1, s.2));
        if let (Some(o), true) = (o, d.ready) {
            if s.0 >= 0.3 {
                e32 += (o.velocity as f64 - v).powi(2);
                e64 += (d.velocity - v).powi(2);
                n += 1;
            }
        }
    }
    let (r32, r64) = ((e32 / n as f64).sqrt(), (e64 / n as f64).sqrt());
    // Both are exact between reversals; at a reversal both carry the integrator's and the
    // switch's own error: f32 adds nothing visible.
    assert!(r64 < 2e-4, "{r64}");
    assert!(r32 < 1.1 * r64 + 1e-5, "f32 {r32} vs f64 {r64}");
}

#[test]
fn a_sample_too_large_for_f32_is_never_ready_non_finite_and_the_observer_recovers() {
    // One finite sample whose input or increment overflows the products and sums in f32 (the
    // input times A, the response, `w`'s squares and cross terms): no estimate is reported
    // while a non-finite number is in play, and once both accumulators have restarted after
    // it (at most two windows) the estimates are those of a clean run again.
    let h = 1e-3;
    let samples = uniform(&PAPERISH, h, 500);
    let n = 51; // 0.05 s at 1 ms
    let clean = run_f32(config(0.05, h), 110, &samples);
    let huge = [
        (0.0, 1e37),
        (0.0, f32::MAX),
        (0.0, -f32::MAX),
        (3e35, 0.0),
        (-3e35, 0.0),
        (f32::MAX, 0.0),
        (1e36, 1e36),
        (1e20, 1e20),
    ];
    for (dy, u) in huge {
        // Before, at and after an accumulator's hand-over.
        for at in (120..190).step_by(7) {
            let mut ring = vec![SlotF32::default(); 110];
            let mut obs = FiniteMemoryF32::new(config(0.05, h), &mut ring[..]).unwrap();
            let mut prev = samples[0];
            let mut last_none = 0;
            for (k, s) in samples.iter().enumerate() {
                let (step, inc, input) = if k == at {
                    (h as f32, dy, u)
                } else {
                    ((s.0 - prev.0) as f32, (s.1 - prev.1) as f32, s.2 as f32)
                };
                prev = *s;
                let out = obs.update(step, inc, input);
                match out {
                    None => last_none = k,
                    Some(o) => assert!(
                        o.velocity.is_finite()
                            && o.acceleration.is_finite()
                            && o.disturbance.is_finite(),
                        "({dy}, {u}) at {at}: sample {k}: {o:?}"
                    ),
                }
                if k > at + 2 * n + 2 {
                    assert!(out.is_some(), "({dy}, {u}) at {at}: {k} not ready");
                    assert_eq!(out, clean[k], "({dy}, {u}) at {at}: sample {k}");
                }
            }
            assert!(
                last_none <= at + 2 * n + 2,
                "({dy}, {u}) at {at}: {last_none}"
            );
        }
    }
}
