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
    let spec = RunSpec::new(1e-3, duration)
        .starting_at([100.0, 0.0])
        .with_noise(noise, seed);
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
                .bound(1e-3)
                .velocity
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
    let mut o =
        GrowingWindowObserver::new(GrowingWindowConfig::new(p).with_direction_threshold(0.05))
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

/// A noiseless run of the motor `params` sampled at `times`, integrated by `ode5` with `sub`
/// sub-steps per sample interval (the lab's integrator, independent of the observer's exact
/// step model): the samples and the true velocity at each.
fn simulate_at(
    params: algobs::MotorParams,
    input: &Signal,
    times: &[f64],
    initial: [f64; 2],
    sub: usize,
) -> (Vec<algobs::Sample>, Vec<f64>) {
    let plant = Plant::new(params);
    let mut f = |t: f64, x: &[f64; 2]| [x[1], plant.acceleration(x[1], input.value(t))];
    let mut x = initial;
    let mut samples = Vec::with_capacity(times.len());
    let mut omega = Vec::with_capacity(times.len());
    for (k, &t) in times.iter().enumerate() {
        samples.push(algobs::Sample::new(t, x[0], plant.saturate(input.value(t))));
        omega.push(x[1]);
        if let Some(&next) = times.get(k + 1) {
            let dt = (next - t) / sub as f64;
            for j in 0..sub {
                x = algobs_lab::ode::dormand_prince_step(&mut f, t + j as f64 * dt, &x, dt);
            }
        }
    }
    (samples, omega)
}

/// Uniform times `0, h, 2 h, ...` up to `duration`.
fn uniform_times(h: f64, duration: f64) -> Vec<f64> {
    (0..=(duration / h).round() as usize)
        .map(|k| k as f64 * h)
        .collect()
}

/// Times whose steps are `h` jittered uniformly by `+-jitter` (relative), from a fixed seed.
fn jittered_times(h: f64, duration: f64, jitter: f64, seed: u64) -> Vec<f64> {
    // splitmix64: a deterministic uniform source, no dependency.
    let mut state = seed;
    let mut uniform = move || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut t = vec![0.0];
    while *t.last().unwrap() < duration {
        let step = h * (1.0 + jitter * (2.0 * uniform() - 1.0));
        t.push(t.last().unwrap() + step);
    }
    t
}

/// Max velocity error and max |velocity| over the samples at `t >= from` (all must be ready).
fn max_velocity_error(
    cfg: GrowingWindowConfig,
    samples: &[algobs::Sample],
    omega: &[f64],
    from: f64,
) -> (f64, f64) {
    let mut o = GrowingWindowObserver::new(cfg).unwrap();
    let (mut err, mut vmax) = (0.0f64, 0.0f64);
    for (s, &w) in samples.iter().zip(omega) {
        let e = o.update(*s);
        if s.t >= from {
            assert!(e.ready, "no estimate at t = {}", s.t);
            err = err.max((e.velocity - w).abs());
            vmax = vmax.max(w.abs());
        }
    }
    (err, vmax)
}

fn one_way_input() -> Signal {
    Signal::Sine {
        offset: 0.5,
        amplitude: 0.3,
        frequency: 2.0,
        phase: 0.0,
    }
}

#[test]
fn fast_motor_b_900_is_exact_whatever_the_startup() {
    // A = 5e4, B = 900 1/s, mu = 2000: velocity about 20-45 rad/s, time constant 1.1 ms.
    let p = algobs::MotorParams::new(5e4, 900.0, 2000.0).unwrap();
    for &h in &[1e-4, 5e-5] {
        let (samples, omega) =
            simulate_at(p, &one_way_input(), &uniform_times(h, 0.6), [0.3, 10.0], 20);
        // The floor: a start-up with B T = 9 (well conditioned for any form), measured from
        // t = 0.4 s like the others.
        let mut floor = 0.0;
        for &startup in &[0.01, 0.05, 0.2, 0.39] {
            let cfg = GrowingWindowConfig::new(p).with_startup(startup);
            let (err, vmax) = max_velocity_error(cfg, &samples, &omega, 0.4);
            eprintln!(
                "B = 900, h = {h:e}: startup {startup} s (B T = {:.0}): max velocity error \
                 {err:.3e} rad/s, relative {:.3e} (max velocity {vmax:.1})",
                900.0 * startup,
                err / vmax
            );
            if startup == 0.01 {
                floor = err;
            }
            assert!(err / vmax <= 1e-6 && err <= 10.0 * floor.max(1e-9), "{err}");
        }
    }
}

#[test]
fn very_fast_motor_a_1e12_b_1e6_is_exact() {
    // A = 1e12, B = 1e6 1/s, mu = 1e11: velocity about 2-7e5 rad/s, time constant 1 us;
    // sampled at 1 MHz (B h = 1) and 4 MHz.
    let p = algobs::MotorParams::new(1e12, 1e6, 1e11).unwrap();
    for &h in &[1e-6, 2.5e-7] {
        let (samples, omega) = simulate_at(
            p,
            &one_way_input(),
            &uniform_times(h, 0.004),
            [0.0, 1e5],
            40,
        );
        let mut floor = 0.0;
        for &startup in &[1e-5, 5e-4, 2e-3] {
            let cfg = GrowingWindowConfig::new(p).with_startup(startup);
            let (err, vmax) = max_velocity_error(cfg, &samples, &omega, 0.0025);
            eprintln!(
                "A = 1e12, B = 1e6, h = {h:e}: startup {startup:e} s (B T = {:.0}): max velocity \
                 error {err:.3e} rad/s, relative {:.3e} (max velocity {vmax:.3e})",
                1e6 * startup,
                err / vmax
            );
            if startup == 1e-5 {
                floor = err;
            }
            assert!(err / vmax <= 1e-6 && err <= 10.0 * floor.max(1e-9), "{err}");
        }
    }
    // Sampled slowly (10 kHz, B h = 100: the velocity is at its quasi-steady state at every
    // sample) with the default start-up 0.05 s (B T = 5e4), as `--window inf` runs it.
    let h = 1e-4;
    let (samples, omega) = simulate_at(
        p,
        &one_way_input(),
        &uniform_times(h, 0.2),
        [0.0, 1e5],
        2000,
    );
    let cfg = GrowingWindowConfig::new(p);
    let (err, vmax) = max_velocity_error(cfg, &samples, &omega, cfg.startup());
    eprintln!(
        "A = 1e12, B = 1e6, h = {h:e} (B h = 100): default startup {} s (B T = {:.0e}): max \
         velocity error {err:.3e} rad/s, relative {:.3e} (max velocity {vmax:.3e})",
        cfg.startup(),
        1e6 * cfg.startup(),
        err / vmax
    );
    assert!(err / vmax <= 1e-6, "{err}");
}

#[test]
fn exact_on_jittered_steps() {
    // Noiseless, steps jittered uniformly by up to +-20 %. The error that remains is the smooth
    // input's linear interpolation between samples (it scales as h^2: the paper motor at 1 kHz
    // has 1.7e-5 on uniform steps, at 2 kHz 4.3e-6), so the 1e-5 bound is checked at 2 kHz and
    // 10 kHz, and at 1 kHz the jittered error is checked against the uniform one.
    let paper = PaperConfig::default().params().unwrap();
    let fast = algobs::MotorParams::new(5e4, 900.0, 2000.0).unwrap();
    for (name, p, h, duration, initial, bound) in [
        ("paper motor", paper, 1e-3, 2.0, [0.0, 0.0], None),
        ("paper motor", paper, 5e-4, 2.0, [0.0, 0.0], Some(1e-5)),
        ("B = 900", fast, 1e-4, 0.6, [0.3, 10.0], Some(1e-5)),
    ] {
        let mut uniform = 0.0;
        for &jitter in &[0.0, 0.005, 0.05, 0.2] {
            let times = jittered_times(h, duration, jitter, 7);
            let (samples, omega) = simulate_at(p, &one_way_input(), &times, initial, 20);
            let cfg = GrowingWindowConfig::new(p);
            let (err, vmax) = max_velocity_error(cfg, &samples, &omega, cfg.startup());
            eprintln!(
                "{name}, steps {h:e} s +-{:.1} %: max velocity error after start-up {err:.3e} \
                 rad/s (max velocity {vmax:.2})",
                jitter * 100.0
            );
            if jitter == 0.0 {
                uniform = err;
            }
            assert!(err <= 2.0 * uniform + 1e-7, "{err} vs uniform {uniform}");
            if let Some(bound) = bound {
                assert!(err < bound, "{err}");
            }
        }
    }
}

/// The Cramer-Rao bound of the velocity at each of `at` (sample indices) from all samples
/// `0..=k` of `times`, for white position noise `sigma`: the model anchored at the first sample,
/// `theta_i = H F(t_i - t_0) x_0 + (input)`, information `J = sum_i h_i' h_i` (`h_i` the first row
/// of `F(t_i - t_0)`), and `omega_k = g' x_0 + (input)` with `g` the second row of `F(t_k - t_0)`:
/// `sigma sqrt(g' J^-1 g)`.
fn velocity_bounds(p: algobs::MotorParams, times: &[f64], at: &[usize], sigma: f64) -> Vec<f64> {
    let f = |t: f64| algobs::StepModel::new(p.a(), p.b(), t).transition();
    let mut j = [[0.0f64; 3]; 3];
    let mut out = Vec::new();
    for (k, &t) in times.iter().enumerate() {
        let h = f(t - times[0])[0];
        for a in 0..3 {
            for b in 0..3 {
                j[a][b] += h[a] * h[b];
            }
        }
        if at.contains(&k) {
            // J^-1 g by the adjugate (J is 3x3 symmetric positive definite).
            let g = f(t - times[0])[1];
            let m = j;
            let cof = |r: usize, c: usize| {
                let (r1, r2) = ((r + 1) % 3, (r + 2) % 3);
                let (c1, c2) = ((c + 1) % 3, (c + 2) % 3);
                m[r1][c1] * m[r2][c2] - m[r1][c2] * m[r2][c1]
            };
            let det: f64 = (0..3).map(|c| m[0][c] * cof(0, c)).sum();
            let v: f64 = (0..3)
                .map(|a| (0..3).map(|b| g[a] * cof(b, a) * g[b]).sum::<f64>())
                .sum::<f64>()
                / det;
            out.push(sigma * v.sqrt());
        }
    }
    out
}

#[test]
fn fast_motor_b_900_noisy_attains_the_bound_of_all_data() {
    // The same least-squares estimate as before the fix, now where B T is large: the spread of
    // the velocity over seeds against the Cramer-Rao bound of all the samples so far.
    let p = algobs::MotorParams::new(5e4, 900.0, 2000.0).unwrap();
    let h = 1e-4;
    let times = uniform_times(h, 0.2);
    let (clean, omega) = simulate_at(p, &one_way_input(), &times, [0.3, 10.0], 20);
    let at: Vec<usize> = [0.05, 0.1, 0.2]
        .iter()
        .map(|&t| (t / h).round() as usize)
        .collect();
    let sigma = 1e-3;
    let bounds = velocity_bounds(p, &times, &at, sigma);
    let seeds = 100;
    let mut sum2 = vec![0.0; at.len()];
    for seed in 0..seeds {
        let mut noise = algobs_lab::noise::GaussianNoise::new(sigma, 5000 + seed);
        let mut o = GrowingWindowObserver::new(GrowingWindowConfig::new(p)).unwrap();
        let est: Vec<_> = clean
            .iter()
            .map(|s| {
                o.update(algobs::Sample::new(
                    s.t,
                    s.position + noise.sample(),
                    s.input,
                ))
            })
            .collect();
        for (i, &k) in at.iter().enumerate() {
            assert!(est[k].ready);
            sum2[i] += (est[k].velocity - omega[k]).powi(2);
        }
    }
    let mut pooled = 0.0;
    for (i, &k) in at.iter().enumerate() {
        let rms = (sum2[i] / seeds as f64).sqrt();
        eprintln!(
            "B = 900, noise {sigma:e}, t = {:.2}: spread {rms:.4e}, bound {:.4e}, ratio {:.3}",
            times[k],
            bounds[i],
            rms / bounds[i]
        );
        pooled += (rms / bounds[i]).powi(2) / at.len() as f64;
    }
    let pooled = pooled.sqrt();
    eprintln!("B = 900: pooled ratio {pooled:.3}");
    assert!((0.85..=1.15).contains(&pooled));
}
