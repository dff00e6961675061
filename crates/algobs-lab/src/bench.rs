//! `algobs bench`: batch throughput of every estimator on the same synthetic 1 kHz log, best of
//! several runs, in one process, so the ratios between them hold on any machine. The criterion
//! benchmarks (`cargo bench -p algobs`) are the reference numbers; this command exists so that
//! a script can time another tool (`scripts/bench_vs_scipy.sh`) in the same run.

use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, Estimate, FiniteMemoryConfig,
    FiniteMemoryKernels, FiniteMemoryObserver, MotorParams, Sample, StateEstimator,
};
use serde::Serialize;
use std::time::Instant;

/// One estimator's speed.
#[derive(Clone, Debug, Serialize)]
pub struct BenchRow {
    /// Estimator.
    pub name: String,
    /// Samples per second (one core, f64).
    pub samples_per_second: f64,
    /// Nanoseconds per sample.
    pub ns_per_sample: f64,
}

/// A synthetic 1 kHz log of `n` samples.
pub fn synthetic_log(n: usize) -> Vec<Sample> {
    (0..n)
        .map(|k| {
            let t = k as f64 * 1e-3;
            Sample::new(
                t,
                (2.0 * t).sin() + 1e-3 * ((k * 7919) % 1000) as f64 / 1000.0,
                (3.0 * t).cos(),
            )
        })
        .collect()
}

fn time(
    samples: &[Sample],
    repeats: usize,
    mut make: impl FnMut() -> Box<dyn StateEstimator>,
) -> f64 {
    let mut out = vec![Estimate::NOT_READY; samples.len()];
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let mut e = make();
        let start = Instant::now();
        e.block(samples, &mut out);
        best = best.min(start.elapsed().as_secs_f64());
        std::hint::black_box(&out);
    }
    best
}

/// Time every estimator over `n` samples (window 0.1 s for the finite-memory observer).
pub fn run(n: usize, repeats: usize) -> Vec<BenchRow> {
    let samples = synthetic_log(n);
    let kern = FiniteMemoryKernels::new(FiniteMemoryConfig::new(MotorParams::PAPER, 0.1, 1e-3))
        .expect("valid window");
    // The batch path on structure-of-arrays slices.
    let (y, u): (Vec<f64>, Vec<f64>) = samples.iter().map(|s| (s.position, s.input)).unzip();
    let fm = FiniteMemoryObserver::with_kernels(kern.clone());
    let (mut o0, mut o1, mut o2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let start = Instant::now();
        fm.batch(&y, &u, [&mut o0, &mut o1, &mut o2])
            .expect("the 0.1 s kernels have a sliding form");
        best = best.min(start.elapsed().as_secs_f64());
        std::hint::black_box((&o0, &o1, &o2));
    }
    let rows: Vec<(&str, f64)> = vec![
        ("finite-memory, batch (arrays, 8 lanes)", best),
        (
            "finite-memory, sliding O(1) update",
            time(&samples, repeats, || {
                Box::new(FiniteMemoryObserver::with_kernels(kern.clone()))
            }),
        ),
        (
            "finite-memory, window re-summed at every sample (O(N))",
            time(&samples, repeats, || {
                Box::new(FiniteMemoryObserver::with_kernels(kern.clone()).force_direct())
            }),
        ),
        (
            "paper's algebraic observer",
            time(&samples, repeats, || {
                Box::new(
                    AlgebraicObserver::new(AlgebraicConfig::new(MotorParams::PAPER))
                        .expect("valid configuration"),
                )
            }),
        ),
        (
            "backward difference",
            time(&samples, repeats, || Box::new(BackwardDifference::new())),
        ),
    ];
    rows.into_iter()
        .map(|(name, secs)| BenchRow {
            name: name.to_string(),
            samples_per_second: n as f64 / secs,
            ns_per_sample: secs * 1e9 / n as f64,
        })
        .collect()
}
