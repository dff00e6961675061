//! Identification under position noise: the paper's motor (A 61.14, B 15.14,
//! Coulomb mu 2, sign friction with Karnopp's stick band), 10 s at 1 kHz, input
//! `0.9 sin(2 pi 0.5 t) + 0.3 sin(2 pi 3.1 t)` (reversals every second), integrated by
//! Dormand-Prince with 20 sub-steps per sample (independent of identify's own quadrature),
//! position noise 1e-3, 1e-2, 5e-2; seeds 1..=N (60 unless `ALGOBS_IDENTIFY_SEEDS` says).

use algobs::{InputModel, MotorParams};
use algobs_io::identify::{identify, IdentifyOptions};
use algobs_io::read::Log;
use algobs_io::sim::noise::GaussianNoise;
use algobs_io::sim::ode::dormand_prince_step;
use algobs_io::sim::Plant;
use std::f64::consts::PI;

const A: f64 = 61.14;
const B: f64 = 15.14;
const MU: f64 = 2.0;

fn input(t: f64) -> f64 {
    0.9 * (2.0 * PI * 0.5 * t).sin() + 0.3 * (2.0 * PI * 3.1 * t).sin()
}

/// The noisy log of the scenario.
fn scenario(noise: f64, seed: u64) -> Log {
    scenario_truth(noise, seed).0
}

/// The log and the true velocity.
fn scenario_truth(noise: f64, seed: u64) -> (Log, Vec<f64>) {
    let plant = Plant::new(MotorParams::new(A, B, MU).unwrap());
    let (h, n, sub) = (1e-3, 10_001, 20);
    let mut g = GaussianNoise::new(noise, seed);
    let mut x = [0.0f64, 0.0];
    let mut f = |t: f64, x: &[f64; 2]| [x[1], plant.acceleration(x[1], input(t))];
    let (mut t, mut y, mut v, mut om) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for k in 0..n {
        let tk = k as f64 * h;
        t.push(tk);
        y.push(x[0] + g.sample());
        v.push(input(tk));
        om.push(x[1]);
        for j in 0..sub {
            let hs = h / sub as f64;
            x = dormand_prince_step(&mut f, tk + j as f64 * hs, &x, hs);
        }
    }
    (Log::from_columns(t, y, v), om)
}

/// The scenario with the input held over each sample interval (a controller's output, as
/// on EMPS): `V[k] = input(t_k)` acts on `[t_k, t_k+1)`.
fn held_scenario(noise: f64, seed: u64) -> Log {
    let plant = Plant::new(MotorParams::new(A, B, MU).unwrap());
    let (h, n, sub) = (1e-3, 10_001, 20);
    let mut g = GaussianNoise::new(noise, seed);
    let mut x = [0.0f64, 0.0];
    let (mut t, mut y, mut v) = (Vec::new(), Vec::new(), Vec::new());
    for k in 0..n {
        let tk = k as f64 * h;
        let u = input(tk);
        t.push(tk);
        y.push(x[0] + g.sample());
        v.push(u);
        let mut f = |_t: f64, x: &[f64; 2]| [x[1], plant.acceleration(x[1], u)];
        for j in 0..sub {
            let hs = h / sub as f64;
            x = dormand_prince_step(&mut f, tk + j as f64 * hs, &x, hs);
        }
    }
    Log::from_columns(t, y, v)
}

fn seeds() -> u64 {
    std::env::var("ALGOBS_IDENTIFY_SEEDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60)
}

fn opts() -> IdentifyOptions {
    // The input is a continuous signal sampled at the log's times: the smooth input model.
    IdentifyOptions {
        input_model: InputModel::Smooth,
        ..IdentifyOptions::default()
    }
}

/// Per noise level: coverage of A, B, coulomb within 2 sd; mean relative bias of A and B and
/// its standard error.
#[derive(Debug)]
struct Row {
    /// The largest relative residual over the seeds.
    rel_res: f64,
    noise: f64,
    cover: [f64; 3],
    bias: [f64; 2],
    se: [f64; 2],
    sd_ratio: [f64; 3],
}

fn measure(noise: f64, opts: &IdentifyOptions) -> Row {
    measure_on(noise, opts, seeds(), scenario)
}

fn measure_on(noise: f64, opts: &IdentifyOptions, n: u64, make: fn(f64, u64) -> Log) -> Row {
    let mut inside = [0usize; 3];
    let mut rel = [Vec::new(), Vec::new()];
    let mut est = [Vec::new(), Vec::new(), Vec::new()];
    let mut sds = [0.0f64; 3];
    let mut rel_res = 0.0f64;
    for seed in 1..=n {
        let log = make(noise, seed);
        let id = identify(&log, opts).unwrap();
        rel_res = rel_res.max(id.relative_residual);
        assert_eq!(id.plausible(), Ok(()), "noise {noise} seed {seed}: {id:?}");
        let c = id.coulomb.unwrap();
        let vals = [id.a, id.b, c];
        let sd = [id.std.a, id.std.b, id.std.coulomb];
        for (i, ((v, s), truth)) in vals.iter().zip(sd).zip([A, B, MU]).enumerate() {
            if (v - truth).abs() <= 2.0 * s {
                inside[i] += 1;
            }
            est[i].push(*v);
            sds[i] += s / n as f64;
        }
        rel[0].push(id.a / A - 1.0);
        rel[1].push(id.b / B - 1.0);
    }
    let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
    let sdev = |x: &[f64]| {
        let m = mean(x);
        (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
    };
    Row {
        rel_res,
        noise,
        cover: inside.map(|k| k as f64 / n as f64),
        bias: [mean(&rel[0]), mean(&rel[1])],
        se: [
            sdev(&rel[0]) / (n as f64).sqrt(),
            sdev(&rel[1]) / (n as f64).sqrt(),
        ],
        // Reported sd over the seeds' scatter (1: honest).
        sd_ratio: [0, 1, 2].map(|i| sds[i] / sdev(&est[i])),
    }
}

fn print(rows: &[Row]) {
    println!("| position noise | A within 2 sd | B within 2 sd | coulomb within 2 sd | mean bias A (se) | mean bias B (se) | reported sd / scatter (A, B, coulomb) |");
    println!("| --- | --- | --- | --- | --- | --- | --- |");
    for r in rows {
        println!(
            "| {:.0e} | {:.0} % | {:.0} % | {:.0} % | {:+.3} % ({:.3}) | {:+.3} % ({:.3}) | {:.2}, {:.2}, {:.2} |",
            r.noise,
            100.0 * r.cover[0],
            100.0 * r.cover[1],
            100.0 * r.cover[2],
            100.0 * r.bias[0],
            100.0 * r.se[0],
            100.0 * r.bias[1],
            100.0 * r.se[1],
            r.sd_ratio[0],
            r.sd_ratio[1],
            r.sd_ratio[2],
        );
        println!("  (largest relative residual {:.3})", r.rel_res);
    }
}

/// The intervals hold and the estimate is unbiased: A, B and coulomb each within 2 sd in at
/// least 85 % of the seeds, the mean bias of A and B within max(0.5 %, 2 standard errors of
/// the mean), every result plausible (least squares alone fails this:
/// [`least_squares_alone_fails_the_check`]).
#[test]
fn identification_is_unbiased_and_its_intervals_hold_under_noise() {
    let rows: Vec<Row> = [1e-3, 1e-2, 5e-2]
        .iter()
        .map(|&s| measure(s, &opts()))
        .collect();
    println!("{} seeds per noise level", seeds());
    print(&rows);
    for r in &rows {
        for (i, c) in r.cover.iter().enumerate() {
            assert!(*c >= 0.85, "noise {}: coverage {i} {c}: {r:?}", r.noise);
        }
        for i in 0..2 {
            assert!(
                r.bias[i].abs() <= (0.005f64).max(2.0 * r.se[i]),
                "noise {}: bias {i}: {r:?}",
                r.noise
            );
        }
    }
}

/// The check can fail: least squares alone (`instruments: false`) has B within 2 sd in 0 %
/// of the seeds at 1e-3 and A biased -3.5 % at 5e-2, and fails it.
#[test]
fn least_squares_alone_fails_the_check() {
    let o = IdentifyOptions {
        instruments: false,
        ..opts()
    };
    let rows: Vec<Row> = [1e-3, 1e-2, 5e-2]
        .iter()
        .map(|&s| measure_on(s, &o, 20, scenario))
        .collect();
    println!("least squares alone (20 seeds):");
    print(&rows);
    assert!(rows[0].cover[1] < 0.5, "{:?}", rows[0]);
    assert!(rows[2].bias[0] < -0.02, "{:?}", rows[2]);
}

/// The same with a held input and the held input model (the library's default, EMPS's):
/// 20 seeds at noise 1e-2.
#[test]
fn a_held_input_is_identified_as_honestly() {
    let r = measure_on(1e-2, &IdentifyOptions::default(), 20, held_scenario);
    print(std::slice::from_ref(&r));
    for (i, c) in r.cover.iter().enumerate() {
        assert!(*c >= 0.8, "coverage {i} {c}: {r:?}");
    }
    for i in 0..2 {
        assert!(
            r.bias[i].abs() <= (0.005f64).max(2.0 * r.se[i]),
            "bias {i}: {r:?}"
        );
    }
}

/// Without noise the identification is the model's own to 1e-4 (the method's bias: the
/// quadrature, the reversals, the stick near 4.1 s).
#[test]
fn a_noise_free_log_gives_the_model() {
    for (log, o) in [
        (scenario(0.0, 1), opts()),
        (held_scenario(0.0, 1), IdentifyOptions::default()),
    ] {
        let id = identify(&log, &o).unwrap();
        let c = id.coulomb.unwrap();
        assert!(
            (id.a / A - 1.0).abs() < 1e-4 && (id.b / B - 1.0).abs() < 1e-4 && (c - MU).abs() < 1e-3,
            "{id:?}"
        );
    }
}

/// The instruments' simulation (exact per piece, Karnopp's stick) against the log's
/// Dormand-Prince integration.
#[test]
fn the_instruments_simulation_matches_an_independent_integrator() {
    let (log, om) = scenario_truth(0.0, 1);
    let sim = algobs_io::identify::trajectory::simulate(
        &log.t,
        &log.input,
        [A, B, MU, 0.0],
        InputModel::Smooth,
        8,
    )
    .unwrap();
    let d = sim
        .omega
        .iter()
        .zip(&om)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(d < 1e-3, "max velocity difference {d}");
}

/// The position noise level from the fourth differences, within 5 % (a wrong 70 or 1.4826
/// would not be).
#[test]
fn the_noise_level_is_measured() {
    for s in [1e-3, 1e-2, 5e-2] {
        let got = algobs_io::identify::noise_level(&scenario(s, 3).position);
        assert!((got / s - 1.0).abs() < 0.05, "{s}: {got}");
    }
}

/// At noise 1.0 (twenty times the largest above) the data does not support a model: the
/// identification fails or is refused, with its reason.
#[test]
fn noise_one_is_refused() {
    for seed in 1..=5 {
        let log = scenario(1.0, seed);
        match identify(&log, &opts()) {
            Ok(id) => {
                let e = id.plausible().expect_err(&format!("{id:?}"));
                println!("seed {seed}: {e}");
            }
            Err(e) => println!("seed {seed}: {e}"),
        }
    }
}

/// The per-direction model (also by instrumental variables): A, B+-, coulomb+- within 2 sd in
/// at least 85 % of 20 seeds at each noise level, the mean bias of A and B+- within
/// max(0.5 %, 2 standard errors). (Least squares on the data's directions is off by -93 % in
/// B+- and +2200 % in coulomb+- at 5e-2.)
#[test]
fn the_per_direction_model_is_honest_too() {
    let n = 20u64;
    for noise in [1e-3, 1e-2, 5e-2] {
        let mut inside = [0u64; 5];
        let mut rel: [Vec<f64>; 3] = Default::default();
        for seed in 1..=n {
            let id = identify(&scenario(noise, seed), &opts()).unwrap();
            let pd = id.per_direction.unwrap();
            let v = [pd.a, pd.b[0], pd.b[1], pd.coulomb[0], pd.coulomb[1]];
            let s = [
                pd.std.a,
                pd.std.b[0],
                pd.std.b[1],
                pd.std.coulomb[0],
                pd.std.coulomb[1],
            ];
            let truth = [A, B, B, MU, MU];
            for i in 0..5 {
                if (v[i] - truth[i]).abs() <= 2.0 * s[i] {
                    inside[i] += 1;
                }
                if i < 3 {
                    rel[i].push(v[i] / truth[i] - 1.0);
                }
            }
        }
        let cover = inside.map(|k| k as f64 / n as f64);
        let stats = rel.each_ref().map(|x| {
            let m = x.iter().sum::<f64>() / x.len() as f64;
            let sd = (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt();
            (m, sd / (x.len() as f64).sqrt())
        });
        println!("per direction, noise {noise:.0e}: within 2 sd (A, B+, B-, coulomb+, coulomb-) {cover:?}; bias (se) of A, B+, B- {stats:?}");
        assert!(cover.iter().all(|&c| c >= 0.85), "{noise}: {cover:?}");
        for (m, se) in stats {
            assert!(m.abs() <= (0.005f64).max(2.0 * se), "{noise}: {stats:?}");
        }
    }
}
