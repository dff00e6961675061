//! The growing-window observer (window = infinity) against ground truth and its bound.

use algobs::{
    FiniteMemoryConfig, FiniteMemoryKernels, GrowingWindowConfig, GrowingWindowObserver,
    StateEstimator,
};
use algobs_lab::paper::{state_errors, PaperConfig};
use algobs_lab::plant::Plant;
use algobs_lab::signal::Signal;
use algobs_lab::simulate::{open_loop, RunSpec, Trajectory};

fn paper_traj(noise: f64, seed: u64, duration: f64, input: Signal) -> Trajectory {
    let c = PaperConfig::default();
    let plant = Plant::new(c.params().unwrap());
    let spec = RunSpec {
        step: 1e-3,
        duration,
        initial: [100.0, 0.0],
        noise,
        seed,
    };
    open_loop(&plant, &input, &spec)
}

fn run(cfg: GrowingWindowConfig, traj: &Trajectory) -> Vec<algobs::Estimate> {
    let mut o = GrowingWindowObserver::new(cfg).unwrap();
    traj.samples().into_iter().map(|s| o.update(s)).collect()
}

#[test]
fn noiseless_and_exact() {
    let p = PaperConfig::default().params().unwrap();
    let traj = paper_traj(0.0, 1, 2.0, Signal::paper_input(1.0));
    let est = run(GrowingWindowConfig::new(p), &traj);
    let (v, a) = state_errors(&traj, &est, 0.05, 2.0);
    println!(
        "growing window, no noise: velocity {:.3e}, acceleration {:.3e}",
        v.max_abs, a.max_abs
    );
    assert!(v.max_abs < 1e-5 && a.max_abs < 1e-3 && v.missing == 0);
}

#[test]
fn noisy_spread_attains_the_bound_of_all_data() {
    let p = PaperConfig::default().params().unwrap();
    let times = [0.5, 1.0, 2.0];
    let bounds: Vec<f64> = times
        .iter()
        .map(|&t| {
            FiniteMemoryKernels::new(FiniteMemoryConfig::new(p, t, 1e-3))
                .unwrap()
                .bound(1e-3)[0]
        })
        .collect();
    let seeds = 100;
    let mut sum2 = [0.0; 3];
    for seed in 0..seeds {
        let traj = paper_traj(1e-3, 1000 + seed, 2.0, Signal::paper_input(1.0));
        let est = run(GrowingWindowConfig::new(p), &traj);
        for (i, &t) in times.iter().enumerate() {
            let k = (t / 1e-3f64).round() as usize;
            sum2[i] += (est[k].velocity - traj.omega[k]).powi(2);
        }
    }
    let mut pooled = 0.0;
    for i in 0..3 {
        let rms = (sum2[i] / seeds as f64).sqrt();
        println!(
            "t = {}: spread {rms:.4e}, bound {:.4e}, ratio {:.3}",
            times[i],
            bounds[i],
            rms / bounds[i]
        );
        pooled += (rms / bounds[i]).powi(2) / 3.0;
    }
    let pooled = pooled.sqrt();
    println!("pooled ratio {pooled:.3}");
    assert!(pooled <= 1.15);
}

#[test]
fn sound_for_half_an_hour() {
    let p = PaperConfig::default().params().unwrap();
    let traj = paper_traj(0.0, 1, 1800.0, Signal::Constant(0.8));
    let est = run(GrowingWindowConfig::new(p), &traj);
    let early = state_errors(&traj, &est, 1.0, 2.0).0.max_abs;
    let end = state_errors(&traj, &est, 1790.0, 1800.0).0.max_abs;
    println!("growing window, 30 min one way: error {early:.3e} at 1-2 s, {end:.3e} at the end");
    assert!(end < 1e-6);
}

#[test]
fn reversals_restart_it() {
    let p = PaperConfig::default().params().unwrap();
    let input = Signal::Sine {
        offset: 0.0,
        amplitude: 0.5,
        frequency: 1.0,
        phase: 0.0,
    };
    let traj = paper_traj(1e-3, 4, 4.0, input);
    let mut o = GrowingWindowObserver::new(GrowingWindowConfig {
        direction_threshold: 0.05,
        ..GrowingWindowConfig::new(p)
    })
    .unwrap();
    let est: Vec<_> = traj.samples().into_iter().map(|s| o.update(s)).collect();
    let e = state_errors(&traj, &est, 0.1, 4.0).0;
    println!(
        "reversals: {} restarts, velocity RMS {:.3e} ({} samples not ready)",
        o.restarts(),
        e.rms,
        e.missing
    );
    assert!(o.restarts() >= 6 && e.rms < 0.025);
}
