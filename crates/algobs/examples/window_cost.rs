//! The causal finite-memory observer's cost per sample against its window, baselines in the
//! same run: the paper's motor (`A = 61.14`, `B = 15.14`) at 10 kHz with windows 0.25 s (`B T
//! = 3.8`), 0.5, 1.0 and 2.0 s (`B T = 30`), the ratios to the 0.25 s window, and a fast motor
//! (`B = 46`) at the default 0.1 s window (`B T = 4.6`) against the paper's motor at that
//! window. Optionally (`--direct`) the window re-summed at every sample (`force_direct`) at
//! 1.0 s, for scale.
//!
//! `cargo run --release -p algobs --example window_cost [-- --direct]` prints ns per sample
//! of a pass over a 30 s log on a fresh observer (its first window, the start-up, not timed),
//! the fastest of nine rounds that each time every case in turn.
use algobs::{FiniteMemoryConfig, FiniteMemoryObserver, MotorParams, Sample, StateEstimator};
use std::hint::black_box;
use std::time::Instant;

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

/// ns per sample of `update` over `samples` after the first window, on a fresh observer.
fn pass(cfg: FiniteMemoryConfig, samples: &[Sample], direct: bool) -> f64 {
    let warm = (cfg.window() / cfg.step()) as usize + 2;
    let mut o = FiniteMemoryObserver::new(cfg).unwrap();
    if direct {
        o = o.force_direct();
    }
    for s in &samples[..warm] {
        black_box(o.update(*s));
    }
    let start = Instant::now();
    let mut ready = 0usize;
    for s in &samples[warm..] {
        ready += black_box(o.update(black_box(*s))).ready as usize;
    }
    let ns = start.elapsed().as_nanos() as f64 / (samples.len() - warm) as f64;
    assert_eq!(ready, samples.len() - warm);
    ns
}

fn main() {
    let direct = std::env::args().any(|a| a == "--direct");
    let h = 1e-4;
    let paper = MotorParams::PAPER;
    let fast = MotorParams::new(61.14, 46.0, 2.0).unwrap();
    let (slow_log, fast_log) = (log(paper, h, 30.0), log(fast, h, 30.0));
    // (motor, window, its log's name): timed in turn, each round over every case, so that
    // a busy machine slows them alike; the fastest round of each counts.
    let cases = [
        (paper, 0.25, false),
        (paper, 0.5, false),
        (paper, 1.0, false),
        (paper, 2.0, false),
        (paper, 0.1, false),
        (fast, 0.1, true),
    ];
    let mut best = [f64::INFINITY; 6];
    for _ in 0..ROUNDS {
        for (c, &(p, w, on_fast)) in cases.iter().enumerate() {
            let samples = if on_fast { &fast_log } else { &slow_log };
            best[c] = best[c].min(pass(FiniteMemoryConfig::new(p, w, h), samples, false));
        }
    }
    let sliding = |p: MotorParams, w: f64| {
        FiniteMemoryObserver::new(FiniteMemoryConfig::new(p, w, h))
            .unwrap()
            .is_sliding()
    };
    let mark = |p, w| if sliding(p, w) { "" } else { " (re-summed)" };
    println!(
        "10 kHz, paper's motor (B = {}), 30 s log, fastest of {ROUNDS} rounds:",
        paper.b()
    );
    for (c, &(p, w, _)) in cases.iter().enumerate().take(4) {
        println!(
            "  window {w:4} s (B T = {:5.2}): {:7.1} ns/sample, {:.2} x window 0.25 s{}",
            p.b() * w,
            best[c],
            best[c] / best[0],
            mark(p, w)
        );
    }
    println!("10 kHz, window 0.1 s:");
    println!("  B = 15.14 (B T = 1.51): {:7.1} ns/sample", best[4]);
    println!(
        "  B = 46    (B T = 4.60): {:7.1} ns/sample, {:.2} x B = 15.14{}",
        best[5],
        best[5] / best[4],
        mark(fast, 0.1)
    );
    if direct {
        let short = &slow_log[..(3.0 / h) as usize];
        let ns = pass(FiniteMemoryConfig::new(paper, 1.0, h), short, true);
        println!(
            "  window 1.0 s re-summed at every sample (force_direct): {ns:9.1} ns/sample, {:.0} x window 0.25 s",
            ns / best[0]
        );
    }
}

/// Rounds over every case.
const ROUNDS: usize = 9;
