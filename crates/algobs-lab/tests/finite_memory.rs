//! The finite-memory observer against simulated ground truth.

use algobs::{
    FiniteMemoryConfig, FiniteMemoryKernels, FiniteMemoryObserver, MotorParams, StateEstimator,
};
use algobs_lab::paper::{state_errors, PaperConfig};
use algobs_lab::plant::Plant;
use algobs_lab::signal::Signal;
use algobs_lab::simulate::{open_loop, RunSpec, Trajectory};

fn run(cfg: FiniteMemoryConfig, traj: &Trajectory) -> Vec<algobs::Estimate> {
    let mut obs = FiniteMemoryObserver::new(cfg).unwrap();
    traj.samples().into_iter().map(|s| obs.update(s)).collect()
}

/// Squared velocity errors of `obs` over `traj` (ready estimates only), added to `sum2` and
/// counted in `count`: for RMS errors pooled over seeds.
fn pool_velocity_errors(
    obs: &mut FiniteMemoryObserver,
    traj: &Trajectory,
    sum2: &mut f64,
    count: &mut usize,
) {
    for (k, s) in traj.samples().into_iter().enumerate() {
        let e = obs.update(s);
        if e.ready {
            *sum2 += (e.velocity - traj.omega[k]).powi(2);
            *count += 1;
        }
    }
}

/// Differences of velocity, acceleration and disturbance between two ready estimates.
fn differences(a: &algobs::Estimate, b: &algobs::Estimate) -> [f64; 3] {
    [
        (a.velocity - b.velocity).abs(),
        (a.acceleration - b.acceleration).abs(),
        (a.disturbance.unwrap() - b.disturbance.unwrap()).abs(),
    ]
}

/// One number for [`differences`]: accelerations are about ten times the velocities here.
fn scaled(d: [f64; 3]) -> f64 {
    d[0].max(d[1] / 10.0).max(d[2] / 10.0)
}

fn paper_traj(noise: f64, seed: u64) -> Trajectory {
    let c = PaperConfig::default();
    let plant = Plant::new(c.params().unwrap());
    let spec = RunSpec::new(1e-3, 2.0)
        .starting_at([100.0, 0.0])
        .with_noise(noise, seed);
    open_loop(&plant, &Signal::paper_input(1.0), &spec)
}

#[test]
fn noiseless_paper_scenario_is_exact_after_one_window() {
    let p = PaperConfig::default().params().unwrap();
    let traj = paper_traj(0.0, 1);
    for window in [0.02, 0.05, 0.1, 0.2] {
        let est = run(FiniteMemoryConfig::new(p, window, 1e-3), &traj);
        let (v, a) = state_errors(&traj, &est, window, 2.0);
        let d: f64 = est
            .iter()
            .zip(&traj.t)
            .filter(|(_, &t)| t >= window)
            .map(|(e, _)| (e.disturbance.unwrap() - p.mu()).abs())
            .fold(0.0, f64::max);
        println!(
            "T = {window}: velocity {:.3e}, acceleration {:.3e}, disturbance {d:.3e}",
            v.max_abs, a.max_abs
        );
        assert!(v.max_abs <= 1e-5, "T = {window}: {}", v.max_abs);
        // Acceleration and disturbance against the simulation's truth too (a sign or factor
        // in `theta'' = A u - B theta' - Gamma` would be off by far more).
        assert!(
            a.max_abs <= 1e-3 && d <= 1e-3,
            "T = {window}: {} {d}",
            a.max_abs
        );
        assert_eq!(v.missing, 0);
    }
}

#[test]
fn noisy_error_attains_the_bound() {
    let p = PaperConfig::default().params().unwrap();
    for window in [0.05, 0.1, 0.2] {
        let kern = FiniteMemoryKernels::new(FiniteMemoryConfig::new(p, window, 1e-3)).unwrap();
        let bound = kern.bound(1e-3);
        let (mut sum2, mut count) = (0.0, 0usize);
        for seed in 0..20 {
            let traj = paper_traj(1e-3, seed);
            let mut obs = FiniteMemoryObserver::with_kernels(kern.clone());
            pool_velocity_errors(&mut obs, &traj, &mut sum2, &mut count);
        }
        let rms = (sum2 / count as f64).sqrt();
        println!(
            "T = {window}: RMS {rms:.4e}, bound {:.4e}, ratio {:.3}",
            bound.velocity,
            rms / bound.velocity
        );
        assert!(
            rms <= 1.15 * bound.velocity,
            "T = {window}: {rms} vs {}",
            bound.velocity
        );
    }
}

fn sine_traj(duration: f64, noise: f64, seed: u64) -> (MotorParams, Trajectory) {
    let p = PaperConfig::default().params().unwrap();
    (p, sine_traj_for(p, duration, noise, seed))
}

fn sine_traj_for(p: MotorParams, duration: f64, noise: f64, seed: u64) -> Trajectory {
    let plant = Plant::new(p);
    let input = Signal::Sine {
        offset: 0.0,
        amplitude: 0.5,
        frequency: 1.0,
        phase: 0.0,
    };
    let spec = RunSpec::new(1e-3, duration).with_noise(noise, seed);
    open_loop(&plant, &input, &spec)
}

fn reversals(traj: &Trajectory) -> usize {
    traj.omega.windows(2).filter(|w| w[0] * w[1] < 0.0).count()
}

#[test]
fn direction_reversals_with_the_friction_switch_model() {
    let (p, traj) = sine_traj(4.0, 1e-3, 3);
    assert!(reversals(&traj) >= 6, "{}", reversals(&traj));
    let mut cfg = FiniteMemoryConfig::new(p, 0.1, 1e-3);
    let plain = state_errors(&traj, &run(cfg, &traj), 0.1, 4.0).0;
    cfg = cfg.with_coulomb(p.mu());
    cfg = cfg.with_direction_threshold(0.05);
    let switched = state_errors(&traj, &run(cfg, &traj), 0.1, 4.0).0;
    let paper = {
        let mut obs = algobs::AlgebraicObserver::new(algobs::AlgebraicConfig::new(p)).unwrap();
        let est: Vec<_> = traj.samples().into_iter().map(|s| obs.update(s)).collect();
        state_errors(&traj, &est, 0.1, 4.0).0
    };
    println!(
        "velocity RMS: switch model {:.4e}, constant Gamma {:.4e}, paper's observer {:.4e}",
        switched.rms, plain.rms, paper.rms
    );
    assert!(switched.rms <= 0.025, "{}", switched.rms);
    assert!(switched.rms < plain.rms);
}

#[test]
fn ten_minutes_with_reversals_do_not_drift() {
    let (p, traj) = sine_traj(600.0, 1e-3, 5);
    let mut cfg = FiniteMemoryConfig::new(p, 0.1, 1e-3);
    cfg = cfg.with_coulomb(p.mu());
    cfg = cfg.with_direction_threshold(0.05);
    let est = run(cfg, &traj);
    let first = state_errors(&traj, &est, 0.1, 10.1).0.rms;
    let last = state_errors(&traj, &est, 590.0, 600.0).0.rms;
    println!(
        "first 10 s {first:.4e}, last 10 s {last:.4e}, ratio {:.3}",
        last / first
    );
    assert!(last / first <= 1.3 && first / last <= 1.3);
}

#[test]
fn centred_smoother_is_exact_and_less_noisy() {
    let p = PaperConfig::default().params().unwrap();
    for (noise, seed) in [(0.0, 1), (1e-3, 2)] {
        let traj = paper_traj(noise, seed);
        let mut cfg = FiniteMemoryConfig::new(p, 0.1, 1e-3);
        cfg = cfg.with_lag(50);
        let kern = FiniteMemoryKernels::new(cfg).unwrap();
        let mut obs = FiniteMemoryObserver::with_kernels(kern.clone());
        let mut est = vec![algobs::Estimate::NOT_READY; traj.t.len()];
        for (k, s) in traj.samples().into_iter().enumerate() {
            let e = obs.update(s);
            if e.ready {
                est[k - 50] = e;
            }
        }
        let (v, a) = state_errors(&traj, &est, 0.05, 1.95);
        let causal = FiniteMemoryKernels::new(FiniteMemoryConfig::new(p, 0.1, 1e-3))
            .unwrap()
            .bound(1e-3)
            .velocity;
        println!("noise {noise}: centred velocity max {:.3e} rms {:.3e} (bound {:.3e}, causal bound {causal:.3e}), acceleration max {:.3e}", v.max_abs, v.rms, kern.bound(1e-3).velocity, a.max_abs);
        if noise == 0.0 {
            assert!(v.max_abs < 1e-5 && a.max_abs < 1e-3);
        } else {
            assert!(v.rms < 1.3 * kern.bound(noise).velocity && kern.bound(1e-3).velocity < causal);
        }
    }
}

#[test]
fn another_motor_at_2_khz_attains_the_bound() {
    let p = MotorParams::new(30.0, 5.0, 1.0).unwrap();
    let plant = Plant::new(p);
    let input = Signal::Sine {
        offset: 1.0,
        amplitude: 0.5,
        frequency: 1.3,
        phase: 0.0,
    };
    let kern = FiniteMemoryKernels::new(FiniteMemoryConfig::new(p, 0.1, 5e-4)).unwrap();
    let bound = kern.bound(1e-3).velocity;
    let (mut sum2, mut count) = (0.0, 0usize);
    for seed in 0..20 {
        let spec = RunSpec::new(5e-4, 1.0)
            .starting_at([-3.0, 2.0])
            .with_noise(1e-3, seed);
        let traj = open_loop(&plant, &input, &spec);
        let mut obs = FiniteMemoryObserver::with_kernels(kern.clone());
        pool_velocity_errors(&mut obs, &traj, &mut sum2, &mut count);
    }
    let rms = (sum2 / count as f64).sqrt();
    println!(
        "2 kHz motor: RMS {rms:.4e}, bound {bound:.4e}, ratio {:.3}",
        rms / bound
    );
    assert!(rms <= 1.15 * bound);
}

/// The three shortcomings of the paper's observer that the finite-memory observer fixes,
/// each shown on the paper's observer itself.
#[test]
fn the_papers_observer_loses_reversals_precision_and_accuracy() {
    let p = PaperConfig::default().params().unwrap();
    // 1. After a reversal its estimates are wrong for good.
    let (_, traj) = sine_traj(4.0, 0.0, 1);
    let mut obs = algobs::AlgebraicObserver::new(algobs::AlgebraicConfig::new(p)).unwrap();
    let est: Vec<_> = traj.samples().into_iter().map(|s| obs.update(s)).collect();
    let late = state_errors(&traj, &est, 3.0, 4.0).0;
    println!(
        "paper's observer after reversals, no noise: velocity RMS {:.3e}",
        late.rms
    );
    assert!(late.rms > 0.1);
    // 2. Over a long run its t^3-weighted integrals lose precision (one-way motion, no noise).
    let plant = Plant::new(p);
    let spec = RunSpec::new(1e-3, 1800.0);
    let long = open_loop(&plant, &Signal::Constant(0.8), &spec);
    let mut obs = algobs::AlgebraicObserver::new(algobs::AlgebraicConfig::new(p)).unwrap();
    let est: Vec<_> = long.samples().into_iter().map(|s| obs.update(s)).collect();
    let early = state_errors(&long, &est, 1.0, 2.0).0.max_abs;
    let end = state_errors(&long, &est, 1790.0, 1800.0).0.max_abs;
    let fm = run(FiniteMemoryConfig::new(p, 0.1, 1e-3), &long);
    let fm_end = state_errors(&long, &fm, 1790.0, 1800.0).0.max_abs;
    println!("30 min: paper's observer error {early:.3e} at 1-2 s, {end:.3e} at the end; finite memory {fm_end:.3e}");
    assert!(end > 100.0 * early && end > 100.0 * fm_end);
    // 3. Its instantaneous terms pass the noise through: far above the bound of its own data.
    let c = PaperConfig::default();
    let noisy = paper_traj(1e-3, 3);
    let mut obs =
        algobs::AlgebraicObserver::new(algobs::AlgebraicConfig::new(c.params().unwrap())).unwrap();
    let est: Vec<_> = noisy.samples().into_iter().map(|s| obs.update(s)).collect();
    for t in [1.0, 2.0] {
        let err = state_errors(&noisy, &est, t - 0.05, t + 0.0).0.rms;
        let mut cfg = FiniteMemoryConfig::new(p, t, 1e-3);
        cfg = cfg.with_input_model(algobs::InputModel::Smooth);
        let bound = FiniteMemoryKernels::new(cfg).unwrap().bound(1e-3).velocity;
        println!("t = {t}: paper's observer RMS {err:.3e}, bound of all data since 0: {bound:.3e} ({:.0}x)", err / bound);
        assert!(err > 30.0 * bound);
    }
}

#[test]
fn sliding_update_equals_the_direct_fir_for_ten_minutes() {
    let (p, traj) = sine_traj(600.0, 1e-3, 9);
    for (window, hold, mu) in [
        (0.1, false, 2.0),
        (0.05, true, 0.0),
        (0.2, false, 0.0),
        (0.02, false, 2.0),
    ] {
        let mut cfg = FiniteMemoryConfig::new(p, window, 1e-3);
        cfg = cfg.with_coulomb(mu);
        cfg = cfg.with_direction_threshold(0.05);
        if hold {
            cfg = cfg.with_input_model(algobs::InputModel::ZeroOrderHold);
        }
        let kern = FiniteMemoryKernels::new(cfg).unwrap();
        let mut fast = FiniteMemoryObserver::with_kernels(kern.clone());
        assert!(fast.is_sliding(), "T = {window}");
        let mut slow = FiniteMemoryObserver::with_kernels(kern).force_direct();
        let (mut worst, mut worst_early, mut worst_late) = (0f64, 0f64, 0f64);
        // Largest differences of velocity, acceleration and disturbance.
        let mut each = [0f64; 3];
        // An encoder offset far from zero must not matter either.
        for (k, mut s) in traj.samples().into_iter().enumerate() {
            s.position += 1e4;
            let (a, b) = (fast.update(s), slow.update(s));
            assert_eq!(a.ready, b.ready, "sample {k}");
            if a.ready {
                let diff = differences(&a, &b);
                for (e, d) in each.iter_mut().zip(diff) {
                    *e = e.max(d);
                }
                let d = scaled(diff);
                worst = worst.max(d);
                if traj.t[k] > 590.0 {
                    worst_late = worst_late.max(d);
                }
                if traj.t[k] < 10.0 {
                    worst_early = worst_early.max(d);
                }
            }
        }
        println!(
            "T = {window}: sliding vs direct, max difference of velocity {:.1e}, acceleration {:.1e}, disturbance {:.1e}; scaled {worst:.2e} (first 10 s {worst_early:.2e}, last 10 s {worst_late:.2e})",
            each[0], each[1], each[2]
        );
        assert!(worst < 1e-9, "T = {window}: {worst}");
    }
}

/// Gaps in time (shorter than the window, and one longer that empties it), directions given
/// by the caller, and the switch model's start-up backfill: the sliding sums answer exactly
/// when and what the window re-summed at every sample does.
#[test]
fn sliding_update_equals_the_direct_fir_through_gaps_and_given_directions() {
    let (p, traj) = sine_traj(20.0, 1e-3, 5);
    let gap = |k: usize| {
        (3000..3040).contains(&k)
            || (3090..3100).contains(&k)
            || (9000..9500).contains(&k)
            || k == 15000
    };
    let kept: Vec<usize> = (0..traj.t.len()).filter(|&k| !gap(k)).collect();
    let samples = traj.samples();
    for (window, hold, mu, given) in [
        (0.1, false, 0.0, false),
        (0.1, false, 2.0, false),
        (0.1, false, 2.0, true),
        (0.05, true, 2.0, false),
    ] {
        let mut cfg = FiniteMemoryConfig::new(p, window, 1e-3);
        cfg = cfg.with_coulomb(mu);
        cfg = cfg.with_direction_threshold(0.05);
        if hold {
            cfg = cfg.with_input_model(algobs::InputModel::ZeroOrderHold);
        }
        let mut fast = FiniteMemoryObserver::new(cfg).unwrap();
        assert!(fast.is_sliding());
        let mut slow = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
        let (mut worst, mut ready) = (0f64, 0usize);
        for &k in &kept {
            let (a, b) = if given {
                let d = if traj.omega[k].abs() > 0.05 {
                    traj.omega[k].signum()
                } else {
                    0.0
                };
                (
                    fast.update_with_direction(samples[k], d),
                    slow.update_with_direction(samples[k], d),
                )
            } else {
                (fast.update(samples[k]), slow.update(samples[k]))
            };
            assert_eq!(a.ready, b.ready, "T = {window}, sample {k}");
            if a.ready {
                ready += 1;
                worst = worst.max(scaled(differences(&a, &b)));
            }
        }
        // Gaps are uneven steps: no restart.
        assert_eq!((fast.restarts(), slow.restarts()), (0, 0));
        println!(
            "T = {window}, mu = {mu}, given directions {given}: {ready} estimates, sliding vs direct {worst:.2e}"
        );
        assert!(worst < 1e-9, "T = {window}: {worst}");
        // The gaps shorter than the window only thin it out; the 0.5 s gap empties it, and
        // it fills afresh: the start and that refill are the only samples without estimates.
        let n = cfg.samples();
        assert_eq!(ready, kept.len() - 2 * (n - 1), "T = {window}");
    }
}

/// The switch model's start in motion: the first window, stored with direction 0, is given the
/// first estimate's direction and estimated again, so the estimates equal those of an observer
/// told that direction from the start; without it, the windows that mix the first window's
/// samples with later ones would be biased (shown by an observer told 0, then +1).
#[test]
fn a_start_in_motion_is_estimated_again_with_its_direction() {
    let p = PaperConfig::default().params().unwrap();
    let traj = paper_traj(0.0, 1);
    let mut cfg = FiniteMemoryConfig::new(p, 0.1, 1e-3);
    cfg = cfg.with_coulomb(2.0);
    cfg = cfg.with_direction_threshold(0.05);
    let n = cfg.samples();
    let run_with = |told: &dyn Fn(usize) -> Option<f64>| -> Vec<algobs::Estimate> {
        let mut o = FiniteMemoryObserver::new(cfg).unwrap();
        traj.samples()
            .into_iter()
            .take(400)
            .enumerate()
            .map(|(k, s)| match told(k) {
                Some(d) => o.update_with_direction(s, d),
                None => o.update(s),
            })
            .filter(|e| e.ready)
            .collect()
    };
    let own = run_with(&|_| None);
    let told_plus = run_with(&|_| Some(1.0));
    let late = run_with(&|k| Some(if k < n { 0.0 } else { 1.0 }));
    assert!(
        own[0].velocity > 0.05,
        "the motor moves forward in the first window"
    );
    for (a, b) in own.iter().zip(&told_plus) {
        assert!((a.velocity - b.velocity).abs() < 1e-9);
        assert!((a.disturbance.unwrap() - b.disturbance.unwrap()).abs() < 1e-8);
    }
    let bias = late
        .iter()
        .zip(&told_plus)
        .map(|(a, b)| (a.velocity - b.velocity).abs())
        .fold(0.0, f64::max);
    println!("direction 0 for the first window, then +1: velocity off by up to {bias:.2e} rad/s");
    assert!(bias > 1e-2);
}

/// `force_direct` on an observer that has run: the direct FIR carries on from the same window.
#[test]
fn force_direct_mid_run_carries_on() {
    let (p, traj) = sine_traj(5.0, 1e-3, 3);
    let mut cfg = FiniteMemoryConfig::new(p, 0.1, 1e-3);
    cfg = cfg.with_coulomb(2.0);
    cfg = cfg.with_direction_threshold(0.05);
    let samples = traj.samples();
    let mut switched = FiniteMemoryObserver::new(cfg).unwrap();
    let mut direct = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
    for s in &samples[..1234] {
        switched.update(*s);
        direct.update(*s);
    }
    let mut switched = switched.force_direct();
    assert!(!switched.is_sliding());
    for s in &samples[1234..] {
        let (a, b) = (switched.update(*s), direct.update(*s));
        assert!(a.ready && b.ready);
        assert!((a.velocity - b.velocity).abs() < 1e-9);
        assert!((a.disturbance.unwrap() - b.disturbance.unwrap()).abs() < 1e-8);
    }
}

/// A start in motion with the friction-switch model: the first window's samples are given the
/// first estimate's direction, so the estimate is as good as without the switch model (the
/// motor never reverses here) instead of biased for two windows.
#[test]
fn switch_model_starting_in_motion_is_not_biased() {
    let p = PaperConfig::default().params().unwrap();
    let traj = paper_traj(1e-4, 7);
    let mut rms = Vec::new();
    for (mu, direct) in [(0.0, false), (2.0, false), (2.0, true)] {
        let mut cfg = FiniteMemoryConfig::new(p, 0.2, 1e-3);
        cfg = cfg.with_coulomb(mu);
        cfg = cfg.with_direction_threshold(0.05);
        let mut o = FiniteMemoryObserver::new(cfg).unwrap();
        if direct {
            o = o.force_direct();
        }
        let est: Vec<_> = traj.samples().into_iter().map(|s| o.update(s)).collect();
        rms.push(state_errors(&traj, &est, 0.2, 2.0).0.rms);
    }
    println!(
        "T = 0.2, noise 1e-4: RMS without switch model {:.3e}, with {:.3e} (direct FIR {:.3e})",
        rms[0], rms[1], rms[2]
    );
    assert!(rms[1] < 1.1 * rms[0] && rms[2] < 1.1 * rms[0]);
}

/// The batch path against the direct FIR: the paper's motor with both input models, and a slow
/// motor on a long window (B T = 0.5, where E1's growth alone would let the sums run ten
/// windows between rebuilds: the polynomial sums' rounding must not pile up meanwhile).
#[test]
fn batch_path_equals_the_streaming_fir() {
    let (paper, paper_traj) = sine_traj(120.0, 1e-3, 11);
    let slow = MotorParams::new(10.0, 0.5, 0.0).unwrap();
    let slow_traj = sine_traj_for(slow, 60.0, 1e-3, 12);
    for (p, traj, window, hold) in [
        (paper, &paper_traj, 0.1, false),
        (paper, &paper_traj, 0.1, true),
        (slow, &slow_traj, 1.0, false),
    ] {
        let mut cfg = FiniteMemoryConfig::new(p, window, 1e-3);
        if hold {
            cfg = cfg.with_input_model(algobs::InputModel::ZeroOrderHold);
        }
        let obs = FiniteMemoryObserver::new(cfg).unwrap();
        let y: Vec<f64> = traj.measured.iter().map(|v| v + 1e3).collect();
        let len = y.len();
        let (mut v, mut a, mut d) = (vec![0.0; len], vec![0.0; len], vec![0.0; len]);
        let first = obs
            .batch(&y, &traj.input, [&mut v, &mut a, &mut d])
            .unwrap();
        let mut direct = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
        let mut worst: f64 = 0.0;
        for (k, s) in traj.samples().into_iter().enumerate() {
            let e = direct.update(algobs::Sample {
                position: s.position + 1e3,
                ..s
            });
            assert_eq!(e.ready, k >= first);
            if e.ready {
                worst = worst
                    .max((e.velocity - v[k]).abs())
                    .max((e.acceleration - a[k]).abs() / 10.0)
                    .max((e.disturbance.unwrap() - d[k]).abs() / 10.0);
            }
        }
        println!(
            "batch vs streaming FIR (B = {}, T = {window}, hold {hold}): max difference {worst:.3e}",
            p.b()
        );
        assert!(worst < 1e-9, "B = {}, T = {window}: {worst}", p.b());
    }
}
