//! The causal finite-memory observer's cost per sample against its window, baselines in the
//! same run: the paper's motor (`A = 61.14`, `B = 15.14`) at 10 kHz with windows 0.25 s
//! (`B T = 3.8`: the two accumulators, or the uniform kernels' sliding form), 0.5, 1.0 and
//! 2.0 s (`B T = 30`: the queue), the ratios to the 0.25 s window, and a fast motor (`B = 46`)
//! at 0.1 s (`B T = 4.6`, just past the accumulators' limit) against the paper's motor there.
//!
//! `cargo run --release -p algobs --example window_cost [-- --direct]` prints ns per sample
//! of a pass of `update` over a 240 s log (a 30 s trajectory eight times over, times and
//! positions continued) on a fresh observer, the median of five rounds that each time every
//! case in turn; the time is the thread's own CPU time where Linux reports it
//! (`/proc/thread-self/schedstat`: other programs on the machine do not count), else the
//! wall clock. With `--direct`, also the 1.0 s window re-summed at every sample
//! (`force_direct`, over 2 s of the log).
use algobs::{FiniteMemoryConfig, FiniteMemoryObserver, MotorParams, Sample, StateEstimator};
use std::hint::black_box;
use std::time::Instant;

const STEP: f64 = 1e-4;
const ROUNDS: usize = 5;
const REPEATS: usize = 8;

/// A trajectory of `theta'' + B theta' + Gamma = A u` under a held sine input at step `h`
/// (exact sampled model), with a small deterministic position noise.
fn log(p: MotorParams, h: f64, duration: f64) -> Vec<Sample> {
    let (a, b, gamma) = (p.a(), p.b(), 0.5);
    let e = (-b * h).exp();
    let g1 = (1.0 - e) / b;
    let (mut theta, mut omega) = (0.0, 0.0);
    let mut noise = 0x9e37_79b9_7f4a_7c15u64;
    let n = (duration / h) as usize;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * h;
        let u = 2.0 * (3.0 * t).sin() + 0.3;
        noise ^= noise << 13;
        noise ^= noise >> 7;
        noise ^= noise << 17;
        let r = (noise >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
        out.push(Sample::new(t, theta + 1e-4 * r, u));
        let drive = a * u - gamma;
        theta += g1 * omega + drive * (h - g1) / b;
        omega = e * omega + g1 * drive;
    }
    out
}

/// This thread's CPU time (ns) where Linux reports it.
fn cpu_ns() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// A clock: the thread's CPU time, else the wall clock (ns since `start`).
fn now(start: Instant, cpu: bool) -> f64 {
    match cpu.then(cpu_ns).flatten() {
        Some(ns) => ns,
        None => start.elapsed().as_nanos() as f64,
    }
}

/// ns per sample of `update` over `repeats` copies of `samples` (times and positions
/// continued) on a fresh observer, after its first window.
fn pass(cfg: FiniteMemoryConfig, samples: &[Sample], repeats: usize, direct: bool) -> f64 {
    let cpu = cpu_ns().is_some();
    let warm = (cfg.window() / cfg.step()) as usize + 2;
    let (first, last) = (samples[0], samples[samples.len() - 1]);
    let span = last.t - first.t + STEP;
    let rise = last.position - first.position;
    let mut o = FiniteMemoryObserver::new(cfg).unwrap();
    if direct {
        o = o.force_direct();
    }
    for s in &samples[..warm] {
        black_box(o.update(*s));
    }
    let origin = Instant::now();
    let start = now(origin, cpu);
    let mut ready = 0usize;
    for r in 0..repeats {
        let (dt, dy) = (r as f64 * span, r as f64 * rise);
        let from = if r == 0 { warm } else { 0 };
        for s in &samples[from..] {
            let s = Sample {
                t: s.t + dt,
                position: s.position + dy,
                ..*s
            };
            ready += black_box(o.update(black_box(s))).ready as usize;
        }
    }
    let n = repeats * samples.len() - warm;
    assert_eq!(ready, n);
    (now(origin, cpu) - start) / n as f64
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let direct = std::env::args().any(|a| a == "--direct");
    let paper = MotorParams::PAPER;
    let fast = MotorParams::new(61.14, 46.0, 2.0).unwrap();
    let (slow_log, fast_log) = (log(paper, STEP, 30.0), log(fast, STEP, 30.0));
    // (motor, window, on the fast motor's log): every round times every case in turn, so
    // that a busy machine slows them alike.
    let cases = [
        (paper, 0.25, false),
        (paper, 0.5, false),
        (paper, 1.0, false),
        (paper, 2.0, false),
        (paper, 0.1, false),
        (fast, 0.1, true),
    ];
    let mut times = vec![Vec::new(); cases.len()];
    for _ in 0..ROUNDS {
        for (c, &(p, w, on_fast)) in cases.iter().enumerate() {
            let samples = if on_fast { &fast_log } else { &slow_log };
            let cfg = FiniteMemoryConfig::new(p, w, STEP);
            times[c].push(pass(cfg, samples, REPEATS, false));
        }
    }
    let ns: Vec<f64> = times.into_iter().map(median).collect();
    // Which computation serves each case (after 3 s of its log).
    let how = |p: MotorParams, w: f64| {
        let mut o = FiniteMemoryObserver::new(FiniteMemoryConfig::new(p, w, STEP)).unwrap();
        let samples = if p.b() == paper.b() {
            &slow_log
        } else {
            &fast_log
        };
        for s in &samples[..(3.0 / STEP) as usize] {
            o.update(*s);
        }
        if !o.is_sliding() {
            "re-summed at every sample"
        } else if o.serves_uniform_kernels() {
            "uniform kernels' sliding form"
        } else if p.b() * w <= 4.6 {
            "two accumulators"
        } else {
            "queue"
        }
    };
    let clock = if cpu_ns().is_some() {
        "thread CPU time"
    } else {
        "wall clock"
    };
    println!(
        "10 kHz, paper's motor (B = {}), {REPEATS} x 30 s log, median of {ROUNDS} rounds ({clock}):",
        paper.b()
    );
    for (c, &(p, w, _)) in cases.iter().enumerate().take(4) {
        println!(
            "  window {w:4} s (B T = {:5.2}): {:6.1} ns/sample, {:.2} x window 0.25 s ({})",
            p.b() * w,
            ns[c],
            ns[c] / ns[0],
            how(p, w)
        );
    }
    println!("10 kHz, window 0.1 s:");
    println!(
        "  B = 15.14 (B T = 1.51): {:6.1} ns/sample ({})",
        ns[4],
        how(paper, 0.1)
    );
    println!(
        "  B = 46    (B T = 4.60): {:6.1} ns/sample, {:.2} x B = 15.14 ({})",
        ns[5],
        ns[5] / ns[4],
        how(fast, 0.1)
    );
    if direct {
        let short = &slow_log[..(3.0 / STEP) as usize];
        let d = pass(FiniteMemoryConfig::new(paper, 1.0, STEP), short, 1, true);
        println!(
            "  window 1.0 s re-summed at every sample (force_direct): {d:8.1} ns/sample, {:.0} x window 0.25 s",
            d / ns[0]
        );
    }
}
