//! The finite-memory observer on real time stamps: jittered steps, dropped samples, long runs.
//! Logs from the lab's `ode5` with 20 sub-steps per interval (independent of the observer's
//! exact step models); the Cramer-Rao bound is computed here from the time stamps alone.
//! (The derivation is in crates/algobs/src/finite_memory/window.rs.)

use algobs::{FiniteMemoryConfig, FiniteMemoryObserver, MotorParams, Sample, StateEstimator};
use algobs_lab::paper::PaperConfig;
use algobs_lab::plant::Plant;
use algobs_lab::signal::Signal;
use algobs_lab::simulate::{jittered_times, open_loop_at, Trajectory};

const WINDOW: f64 = 0.1;

fn paper() -> MotorParams {
    PaperConfig::default().params().unwrap()
}

/// One way, no reversal: `0.5 + 0.3 sin(2 pi 2 t)`, from 1 rad/s (the Coulomb friction is
/// the constant `mu` throughout).
fn one_way(times: &[f64], noise: f64, seed: u64) -> Trajectory {
    let input = Signal::Sine {
        offset: 0.5,
        amplitude: 0.3,
        frequency: 2.0,
        phase: 0.0,
    };
    open_loop_at(
        &Plant::new(paper()),
        &input,
        times,
        [0.0, 1.0],
        20,
        noise,
        seed,
    )
}

fn observer(window: f64) -> FiniteMemoryObserver {
    FiniteMemoryObserver::new(FiniteMemoryConfig::new(paper(), window, 1e-3)).unwrap()
}

/// `sqrt(g'(X'X)^-1 g)` of the velocity for the window `[t_k - T, t_k]` of every sample (`None`
/// in the start-up): the regression of the module docs of `time_window.rs`, columns
/// `(1, tau, psi(tau))` computed afresh from the times with `exp`, a 3 x 3 solve.
fn velocity_bound_on_times(times: &[f64], b: f64, window: f64) -> Vec<Option<f64>> {
    let mut start = 0;
    times
        .iter()
        .enumerate()
        .map(|(k, &tk)| {
            while times[start] < tk - window * (1.0 + 1e-6) {
                start += 1;
            }
            if tk - times[0] < window * (1.0 - 1e-6) {
                return None;
            }
            let a = times[start];
            // Columns scaled by (1, 1/T, 1/T^2) for conditioning (g scales alike: the bound
            // does not change).
            let col = |t: f64| {
                let tau = t - a;
                vec![
                    1.0,
                    tau / window,
                    ((-b * tau).exp() - 1.0 + b * tau) / (b * b * window * window),
                ]
            };
            let mut m = vec![vec![0.0; 3]; 3];
            for &t in &times[start..=k] {
                let x = col(t);
                for r in 0..3 {
                    for c in 0..3 {
                        m[r][c] += x[r] * x[c];
                    }
                }
            }
            let tau = tk - a;
            let g = [
                0.0,
                1.0 / window,
                (1.0 - (-b * tau).exp()) / (b * window * window),
            ];
            let x = algobs_lab::linalg::cholesky_solve(&m, &g)?;
            Some((g[0] * x[0] + g[1] * x[1] + g[2] * x[2]).sqrt())
        })
        .collect()
}

struct Errors {
    velocity: f64,
    acceleration: f64,
    disturbance: f64,
    ready: usize,
}

/// Largest errors after `from` seconds.
fn max_errors(traj: &Trajectory, obs: &mut FiniteMemoryObserver, from: f64) -> Errors {
    let mut e = Errors {
        velocity: 0.0,
        acceleration: 0.0,
        disturbance: 0.0,
        ready: 0,
    };
    for (k, s) in traj.samples().into_iter().enumerate() {
        let est = obs.update(s);
        if est.ready && traj.t[k] >= from {
            e.ready += 1;
            e.velocity = e.velocity.max((est.velocity - traj.omega[k]).abs());
            e.acceleration = e.acceleration.max((est.acceleration - traj.alpha[k]).abs());
            e.disturbance = e.disturbance.max((est.disturbance.unwrap() - 2.0).abs());
        }
    }
    e
}

#[test]
fn noiseless_jittered_logs_are_exact() {
    let uniform = one_way(&jittered_times(1e-3, 3.0, 0.0, 0.0, 1), 0.0, 1);
    let base = max_errors(&uniform, &mut observer(WINDOW), 2.0 * WINDOW);
    println!(
        "uniform: velocity {:.2e}, acceleration {:.2e}, disturbance {:.2e}",
        base.velocity, base.acceleration, base.disturbance
    );
    for jitter in [0.005, 0.05, 0.2] {
        let times = jittered_times(1e-3, 3.0, jitter, 0.0, 7);
        let traj = one_way(&times, 0.0, 1);
        let e = max_errors(&traj, &mut observer(WINDOW), 2.0 * WINDOW);
        println!(
            "jitter +-{:.1} %: max error velocity {:.2e}, acceleration {:.2e} ({:.1}x uniform), disturbance {:.2e} ({:.1}x)",
            jitter * 100.0,
            e.velocity,
            e.acceleration,
            e.acceleration / base.acceleration,
            e.disturbance,
            e.disturbance / base.disturbance
        );
        assert!(e.ready > 2500, "{}", e.ready);
        assert!(e.velocity <= 1e-5, "jitter {jitter}: {}", e.velocity);
        assert!(e.acceleration <= 10.0 * base.acceleration);
        assert!(e.disturbance <= 10.0 * base.disturbance);
    }
}

#[test]
fn noisy_jittered_and_thinned_logs_attain_the_bound_on_their_own_times() {
    let sigma = 1e-3;
    let b = paper().b();
    for (jitter, drop) in [(0.005, 0.0), (0.05, 0.0), (0.2, 0.0), (0.0, 0.05)] {
        let times = jittered_times(1e-3, 20.0, jitter, drop, 11);
        let traj = one_way(&times, sigma, 5);
        let bound = velocity_bound_on_times(&times, b, WINDOW);
        let mut obs = observer(WINDOW);
        let (mut sum2, mut bound2, mut count, mut missing, mut worst_factor) =
            (0.0, 0.0, 0usize, 0usize, 0f64);
        for (k, s) in traj.samples().into_iter().enumerate() {
            let est = obs.update(s);
            let Some(bk) = bound[k] else {
                assert!(!est.ready, "an estimate in the start-up at {k}");
                continue;
            };
            if !est.ready {
                missing += 1;
                continue;
            }
            // The observer's own bound is the same number.
            let own = obs.bound_factors().unwrap().velocity;
            worst_factor = worst_factor.max((own - bk).abs() / bk);
            sum2 += (est.velocity - traj.omega[k]).powi(2);
            bound2 += (sigma * bk).powi(2);
            count += 1;
        }
        let (rms, rms_bound) = ((sum2 / count as f64).sqrt(), (bound2 / count as f64).sqrt());
        println!(
            "jitter +-{:.1} %, {:.0} % dropped: velocity RMS {rms:.4e}, bound on these times {rms_bound:.4e}, ratio {:.3}; {missing} of {} rows after start-up without an estimate; own bound within {worst_factor:.1e}",
            jitter * 100.0,
            drop * 100.0,
            rms / rms_bound,
            count + missing
        );
        assert!(
            rms <= 1.15 * rms_bound,
            "{jitter} {drop}: {rms} {rms_bound}"
        );
        assert!((missing as f64) < 0.01 * (count + missing) as f64);
        assert!(worst_factor < 1e-6, "{worst_factor}");
    }
}

/// Ten minutes on a +-20 % jittered grid, reversals, the switch model, a 1e4 rad offset: the
/// sliding sums equal the window re-summed at every sample, as much at the end as at the start.
#[test]
fn sliding_equals_the_direct_sums_on_a_jittered_grid_for_ten_minutes() {
    let p = paper();
    let times = jittered_times(1e-3, 600.0, 0.2, 0.0, 3);
    let input = Signal::Sine {
        offset: 0.0,
        amplitude: 0.5,
        frequency: 1.0,
        phase: 0.0,
    };
    let traj = open_loop_at(&Plant::new(p), &input, &times, [0.0, 0.0], 4, 1e-3, 9);
    for (window, mu) in [(0.1, 2.0), (0.05, 0.0)] {
        let mut cfg = FiniteMemoryConfig::new(p, window, 1e-3);
        cfg = cfg.with_coulomb(mu);
        cfg = cfg.with_direction_threshold(0.05);
        let mut fast = FiniteMemoryObserver::new(cfg).unwrap();
        assert!(fast.is_sliding());
        let mut slow = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
        let (mut early, mut late, mut worst) = (0f64, 0f64, 0f64);
        for (k, s) in traj.samples().into_iter().enumerate() {
            let s = Sample::new(s.t, s.position + 1e4, s.input);
            let (a, b) = (fast.update(s), slow.update(s));
            assert_eq!(a.ready, b.ready, "sample {k}");
            if a.ready {
                let d = (a.velocity - b.velocity)
                    .abs()
                    .max((a.acceleration - b.acceleration).abs() / 10.0)
                    .max((a.disturbance.unwrap() - b.disturbance.unwrap()).abs() / 10.0);
                worst = worst.max(d);
                if s.t < 10.0 {
                    early = early.max(d);
                }
                if s.t > 590.0 {
                    late = late.max(d);
                }
            }
        }
        println!(
            "T = {window}, mu = {mu}, +-20 % jitter, 10 min: sliding vs direct {worst:.2e} (first 10 s {early:.2e}, last 10 s {late:.2e})"
        );
        assert!(worst < 1e-9, "{worst}");
        assert!(late < 10.0 * early.max(1e-12), "{early} {late}");
    }
}

/// Uniform stretches (served by the uniform kernels' sliding form) and jittered ones (the
/// general sums, rebuilt from the ring at each switch) alternate; the estimates equal the
/// window re-summed at every sample throughout.
#[test]
fn the_uniform_fast_path_and_the_general_sums_agree_across_switches() {
    let p = paper();
    let mut times = vec![0.0];
    for k in 1..20_000 {
        let jittered = (k / 700) % 2 == 1;
        let r = ((k * 7919) % 2001) as f64 / 1000.0 - 1.0;
        let h = if jittered {
            1e-3 * (1.0 + 0.2 * r)
        } else {
            1e-3
        };
        times.push(times[k - 1] + h);
    }
    let input = Signal::Sine {
        offset: 0.0,
        amplitude: 0.5,
        frequency: 1.0,
        phase: 0.0,
    };
    let traj = open_loop_at(&Plant::new(p), &input, &times, [0.0, 0.0], 4, 1e-3, 2);
    let mut cfg = FiniteMemoryConfig::new(p, WINDOW, 1e-3);
    cfg = cfg.with_coulomb(2.0);
    cfg = cfg.with_direction_threshold(0.05);
    let mut auto = FiniteMemoryObserver::new(cfg).unwrap();
    let mut reference = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
    let (mut worst, mut fast) = (0f64, 0usize);
    for s in traj.samples() {
        let (a, b) = (auto.update(s), reference.update(s));
        assert_eq!(a.ready, b.ready);
        if a.ready {
            fast += usize::from(auto.serves_uniform_kernels());
            worst = worst
                .max((a.velocity - b.velocity).abs())
                .max((a.disturbance.unwrap() - b.disturbance.unwrap()).abs() / 10.0);
        }
    }
    println!(
        "fast path on {fast} of {} rows; largest difference {worst:.2e}",
        traj.t.len()
    );
    assert!(fast > 8000 && fast < 12000, "{fast}");
    assert!(worst < 1e-9, "{worst}");
}

/// Each accumulator keeps its own zero-state response, started with it: one absurd input (or a
/// B = 0 motor coasting for hours) leaves with the accumulator, two spans later.
#[test]
fn an_input_outlier_is_forgotten_two_windows_later() {
    let times = jittered_times(1e-3, 20.0, 0.2, 0.0, 4);
    let traj = one_way(&times, 0.0, 1);
    let mut clean = observer(WINDOW);
    let mut hit = observer(WINDOW);
    let mut worst_late = 0f64;
    for (k, s) in traj.samples().into_iter().enumerate() {
        let bad = if k == 1000 {
            Sample::new(s.t, s.position, 1e300)
        } else {
            s
        };
        let (a, b) = (clean.update(s), hit.update(bad));
        assert!(b.velocity.is_finite() && b.acceleration.is_finite());
        if s.t > traj.t[1000] + 3.0 * WINDOW {
            assert_eq!(a.ready, b.ready, "row {k}");
            worst_late = worst_late.max((a.velocity - b.velocity).abs());
        }
    }
    println!("input outlier 1e300 at row 1000: largest difference 0.3 s later {worst_late:.1e}");
    assert!(worst_late < 1e-9, "{worst_late}");
}

/// The friction-switch model's start-up backfill also on a jittered grid (where the first
/// estimate comes after the first sample has left the window): the same estimates as an
/// observer told the direction from the start; and a reset observer equals a fresh one.
#[test]
fn the_switch_model_backfill_works_on_a_jittered_grid_and_reset_forgets_everything() {
    let p = paper();
    let times = jittered_times(1e-3, 2.0, 0.2, 0.0, 8);
    let traj = one_way(&times, 0.0, 1);
    let cfg = FiniteMemoryConfig::new(p, WINDOW, 1e-3)
        .with_friction_switch(true)
        .with_direction_threshold(0.05);
    let mut own = FiniteMemoryObserver::new(cfg).unwrap();
    let mut told = FiniteMemoryObserver::new(cfg).unwrap();
    let mut worst = 0f64;
    for s in traj.samples() {
        let (a, b) = (own.update(s), told.update_with_direction(s, 1.0));
        assert_eq!(a.ready, b.ready);
        if a.ready {
            worst = worst
                .max((a.velocity - b.velocity).abs())
                .max((a.disturbance.unwrap() - b.disturbance.unwrap()).abs() / 10.0);
        }
    }
    println!("backfill on a +-20 % grid vs told the direction: {worst:.1e}");
    assert!(worst < 1e-9, "{worst}");
    // Reset mid-run, then the second half: equal to a fresh observer on the second half.
    let half = traj.t.len() / 2;
    let samples = traj.samples();
    let mut fresh = FiniteMemoryObserver::new(cfg).unwrap();
    own.reset();
    for s in &samples[half..] {
        assert_eq!(own.update(*s), fresh.update(*s));
    }
}

/// A clock that runs 8e-8 fast (every step `1e-3 (1 + 8e-8)`), at 100 rad/s: within the
/// tolerance of a shared step model, which is corrected to first order, and not a uniform
/// window for the kernels (its span is off by more than 5e-8), so no error of 8e-8 of the
/// velocity (8e-6 rad/s) creeps in; and time summed in f64 (`t += 1e-3` from 3e5 s, a clock
/// running 4e-9 fast by rounding) still takes the fast path.
#[test]
fn a_clock_off_by_a_constant_fraction_is_still_exact() {
    let p = MotorParams::new(61.14, 15.14, 0.0).unwrap();
    let v = 100.0;
    let volts = 15.14 * v / 61.14;
    let mut obs = FiniteMemoryObserver::new(FiniteMemoryConfig::new(p, WINDOW, 1e-3)).unwrap();
    let (mut t, mut worst) = (0.0, 0f64);
    for k in 0..3000 {
        if k > 0 {
            t += 1e-3 * (1.0 + 8e-8);
        }
        let e = obs.update(Sample::new(t, 3.0 + v * t, volts));
        if e.ready {
            worst = worst.max((e.velocity - v).abs());
        }
    }
    println!("clock 8e-8 fast at 100 rad/s: max velocity error {worst:.1e}");
    assert!(worst < 1e-8, "{worst}");
    let mut obs = observer(WINDOW);
    let (mut t, mut served) = (3e5, 0);
    for _ in 0..20_000 {
        t += 1e-3;
        let _ = obs.update(Sample::new(t, (2.0 * t).sin(), (3.0 * t).cos()));
        served += usize::from(obs.serves_uniform_kernels());
    }
    assert!(served > 19_800, "{served}");
}
