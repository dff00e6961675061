//! The finite-memory observer where its window is long against the motor's time constant
//! (`B T > 4.6`: the sums slide by the queue of crates/algobs/src/finite_memory/window.rs,
//! "The queue") against the window re-summed at every sample (`force_direct`, the reference):
//! minutes of jittered steps with reversals, the friction-switch model, gaps, a reset, a full
//! ring, an absurd input. Logs from the lab's `ode5` (independent of the observer's step
//! models).

use algobs::{
    Estimate, FiniteMemoryConfig, FiniteMemoryObserver, InputModel, MotorParams, Sample,
    StateEstimator,
};
use algobs_lab::plant::Plant;
use algobs_lab::signal::Signal;
use algobs_lab::simulate::{jittered_times, open_loop_at, Trajectory};

fn paper() -> MotorParams {
    MotorParams::PAPER
}

/// Reversals: `0.5 sin(2 pi 0.5 t)` from rest, noise 1e-3.
fn sine_log(p: MotorParams, times: &[f64], seed: u64) -> Trajectory {
    let input = Signal::Sine {
        offset: 0.0,
        amplitude: 0.5,
        frequency: 0.5,
        phase: 0.0,
    };
    open_loop_at(&Plant::new(p), &input, times, [0.0, 0.0], 4, 1e-3, seed)
}

/// Differences of velocity, acceleration and disturbance, each relative to the reference's
/// size (at least 1).
fn differences(a: &Estimate, b: &Estimate) -> [f64; 3] {
    let rel = |x: f64, y: f64| (x - y).abs() / y.abs().max(1.0);
    [
        rel(a.velocity, b.velocity),
        rel(a.acceleration, b.acceleration),
        rel(a.disturbance.unwrap(), b.disturbance.unwrap()),
    ]
}

/// Three minutes at 1 kHz, steps jittered by +-20 %, a 0.4 s gap and a 1.5 s gap (longer
/// than the window: it empties and fills afresh), a reset at 100 s, the switch model through
/// about 180 reversals, a 1e4 rad encoder offset, both input models, `B T` = 15, 46 and just
/// above 4.6: the queue answers exactly when the re-sum does, with the same estimates and
/// bounds to rounding (each relative to its size, at least 1), as much at the end as at the
/// start.
#[test]
fn the_queue_equals_the_resum_for_three_minutes() {
    let times = jittered_times(1e-3, 180.0, 0.2, 0.0, 11);
    // The motor runs on through the gaps (simulated on the whole grid); the observers do
    // not see them.
    let gap = |t: f64| (60.0..60.4).contains(&t) || (120.0..121.5).contains(&t);
    let fast_motor = MotorParams::new(61.14, 46.0, 2.0).unwrap();
    for (p, window, model) in [
        (paper(), 1.0, InputModel::Smooth),
        (fast_motor, 1.0, InputModel::ZeroOrderHold),
        (fast_motor, 0.1, InputModel::Smooth),
    ] {
        let traj = sine_log(p, &times, 3);
        let mut cfg = FiniteMemoryConfig::new(p, window, 1e-3).with_input_model(model);
        cfg = cfg.with_coulomb(p.mu()).with_direction_threshold(0.05);
        let mut queue = FiniteMemoryObserver::new(cfg).unwrap();
        assert!(queue.is_sliding());
        let mut direct = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
        assert!(!direct.is_sliding());
        let (mut worst, mut early, mut late) = ([0f64; 3], 0f64, 0f64);
        let (mut ready, mut bound, mut restarts) = (0usize, 0f64, 0usize);
        let mut was_ready = false;
        for (k, s) in traj.samples().into_iter().enumerate() {
            if gap(s.t) {
                continue;
            }
            if k > 0 && traj.t[k - 1] < 100.0 && s.t >= 100.0 {
                queue.reset();
                direct.reset();
            }
            let s = Sample::new(s.t, s.position + 1e4, s.input);
            let (a, b) = (queue.update(s), direct.update(s));
            assert_eq!(a.ready, b.ready, "B T = {}, sample {k}", p.b() * window);
            restarts += usize::from(was_ready && !a.ready);
            was_ready = a.ready;
            if !a.ready {
                continue;
            }
            ready += 1;
            let d = differences(&a, &b);
            for (w, d) in worst.iter_mut().zip(d) {
                *w = w.max(d);
            }
            let v = d[0];
            if s.t < 20.0 {
                early = early.max(v);
            }
            if s.t > 170.0 {
                late = late.max(v);
            }
            if k % 97 == 0 {
                let (fa, fb) = (
                    queue.bound_factors().unwrap(),
                    direct.bound_factors().unwrap(),
                );
                for (x, y) in [
                    (fa.velocity, fb.velocity),
                    (fa.acceleration, fb.acceleration),
                    (fa.disturbance, fb.disturbance),
                ] {
                    bound = bound.max((x - y).abs() / y);
                }
            }
        }
        println!(
            "B T = {:.1} ({model:?}), {ready} estimates: queue vs re-sum, relative differences of \
             velocity {:.1e}, acceleration {:.1e}, disturbance {:.1e} (velocity: first 20 s \
             {early:.1e}, last 10 s {late:.1e}); bound factors {bound:.1e}",
            p.b() * window,
            worst[0],
            worst[1],
            worst[2]
        );
        // The reset and the long gap are the only breaks; the 0.4 s gap only thins a 1 s
        // window (and empties a 0.1 s one).
        assert_eq!(restarts, if window > 0.4 { 2 } else { 3 });
        assert!(ready > 170_000, "{ready}");
        assert!(worst[0] < 1e-10, "velocity {}", worst[0]);
        assert!(worst[1] < 1e-10, "acceleration {}", worst[1]);
        assert!(worst[2] < 1e-8, "disturbance {}", worst[2]);
        assert!(bound < 1e-8, "bound {bound}");
        assert!(late < 10.0 * early.max(1e-13), "{early} {late}");
    }
}

/// A 2 s burst at four times the rate: the observer's own ring grows under the queue (its
/// slots, checkpoints included, move in order) and every window is reported as by the re-sum;
/// with the ring held to 1500 slots the windows that miss a sample are not reported, alike.
#[test]
fn a_burst_grows_the_ring_or_skips_short_windows_alike() {
    let mut times = vec![0.0];
    while *times.last().unwrap() < 20.0 {
        let t = *times.last().unwrap();
        let h = if (8.0..10.0).contains(&t) {
            2.5e-4
        } else {
            1e-3
        };
        times.push(t + h);
    }
    let traj = sine_log(paper(), &times, 4);
    for limit in [0, 1500] {
        let cfg = FiniteMemoryConfig::new(paper(), 1.0, 1e-3).with_max_samples(limit);
        let mut queue = FiniteMemoryObserver::new(cfg).unwrap();
        let mut direct = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
        let (mut worst, mut ready, mut burst) = (0f64, 0usize, 0usize);
        for s in traj.samples() {
            let (a, b) = (queue.update(s), direct.update(s));
            assert_eq!(a.ready, b.ready, "limit {limit}, t = {}", s.t);
            if a.ready {
                ready += 1;
                burst += usize::from((8.0..11.0).contains(&s.t));
                worst = worst.max(differences(&a, &b)[0]);
            }
        }
        assert_eq!(queue.shortened(), direct.shortened());
        println!(
            "burst, ring limit {limit}: {ready} estimates ({burst} in the burst and the second \
             after), {} samples left early; velocity {worst:.1e}",
            queue.shortened()
        );
        assert!(worst < 1e-10, "{worst}");
        if limit == 0 {
            assert_eq!(queue.shortened(), 0);
            assert!(burst > 8000, "{burst}");
        } else {
            assert!(queue.shortened() > 1000);
            assert!(burst < 1000, "{burst}");
        }
    }
}

/// Each response of the queue serves two spans: an input of 1e300 leaves with the responses
/// that saw it, the estimates three windows later are those of a clean run.
#[test]
fn an_input_outlier_is_forgotten_by_the_queue() {
    let times = jittered_times(1e-3, 20.0, 0.2, 0.0, 6);
    let traj = sine_log(paper(), &times, 5);
    let cfg = FiniteMemoryConfig::new(paper(), 1.0, 1e-3);
    let (mut clean, mut hit) = (
        FiniteMemoryObserver::new(cfg).unwrap(),
        FiniteMemoryObserver::new(cfg).unwrap(),
    );
    let mut worst = 0f64;
    for (k, s) in traj.samples().into_iter().enumerate() {
        let bad = if k == 5000 {
            Sample::new(s.t, s.position, 1e300)
        } else {
            s
        };
        let (a, b) = (clean.update(s), hit.update(bad));
        assert!(b.velocity.is_finite() && b.acceleration.is_finite());
        if s.t > traj.t[5000] + 3.0 {
            assert_eq!(a.ready, b.ready, "row {k}");
            worst = worst.max((a.velocity - b.velocity).abs());
        }
    }
    println!("input 1e300 at row 5000: largest velocity difference 3 s later {worst:.1e}");
    assert!(worst < 1e-9, "{worst}");
}

/// `force_direct` on an observer whose queue has run: the re-sum carries on from the same
/// window, with the estimates of an observer that re-summed from the start.
#[test]
fn force_direct_after_the_queue_carries_on() {
    let times = jittered_times(1e-3, 8.0, 0.2, 0.0, 7);
    let traj = sine_log(paper(), &times, 6);
    let cfg = FiniteMemoryConfig::new(paper(), 1.0, 1e-3)
        .with_coulomb(2.0)
        .with_direction_threshold(0.05);
    let samples = traj.samples();
    let mut reference = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
    let mut switched = FiniteMemoryObserver::new(cfg).unwrap();
    let half = samples.len() / 2;
    for s in &samples[..half] {
        reference.update(*s);
        switched.update(*s);
    }
    let mut switched = switched.force_direct();
    assert!(!switched.is_sliding());
    let mut worst = 0f64;
    for s in &samples[half..] {
        let (a, b) = (switched.update(*s), reference.update(*s));
        assert!(a.ready && b.ready);
        worst = worst.max(differences(&a, &b)[0]);
    }
    println!("queue, then re-summed: velocity {worst:.1e}");
    assert!(worst < 1e-10, "{worst}");
}

/// The queue's second column spans `e^(-B T)` to `e^(B T)`: up to `B T = 200` (here 150, 20 s,
/// jittered) it equals the re-sum; beyond, the window is re-summed at every sample.
#[test]
fn the_queue_up_to_b_t_200() {
    let times = jittered_times(1e-3, 20.0, 0.2, 0.0, 8);
    let steep = MotorParams::new(61.14, 150.0, 2.0).unwrap();
    let traj = sine_log(steep, &times, 7);
    let cfg = FiniteMemoryConfig::new(steep, 1.0, 1e-3);
    let mut queue = FiniteMemoryObserver::new(cfg).unwrap();
    assert!(queue.is_sliding());
    let mut direct = FiniteMemoryObserver::new(cfg).unwrap().force_direct();
    let (mut worst, mut error) = (0f64, 0f64);
    for (k, s) in traj.samples().into_iter().enumerate() {
        let (a, b) = (queue.update(s), direct.update(s));
        assert_eq!(a.ready, b.ready);
        if a.ready {
            worst = worst.max(differences(&a, &b)[0]);
            error = error.max((a.velocity - traj.omega[k]).abs());
        }
    }
    println!("B T = 150: queue vs re-sum, velocity {worst:.1e}; error {error:.1e}");
    assert!(worst < 1e-10, "{worst}");
    let beyond = MotorParams::new(61.14, 250.0, 2.0).unwrap();
    let o = FiniteMemoryObserver::new(FiniteMemoryConfig::new(beyond, 1.0, 1e-3)).unwrap();
    assert!(!o.is_sliding());
}
