//! Speed of the streaming update and of batch estimation, against baselines in the same run.
//!
//! `cargo bench -p algobs`: ns per sample for the finite-memory observer (window 0.1 s at
//! 1 kHz: velocity, acceleration and disturbance together) with its O(1) sliding update (with
//! and without the friction-switch model) and with the direct FIR (2 x 101 multiply-adds per
//! output) and on a +-20 % jittered grid, a 1 s window (`B T = 15`: the queue), the paper's
//! observer, the backward difference and the benchmark loop alone; and
//! samples per second over a 1e6-sample log.
#![allow(missing_docs)] // criterion's macros generate undocumented items

use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, Estimate, FiniteMemoryConfig,
    FiniteMemoryKernels, FiniteMemoryObserver, MotorParams, Sample, StateEstimator,
};
use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion, Throughput};

fn log(n: usize) -> Vec<Sample> {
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

fn kernels() -> FiniteMemoryKernels {
    FiniteMemoryKernels::new(FiniteMemoryConfig::new(MotorParams::PAPER, 0.1, 1e-3)).unwrap()
}

fn streaming(c: &mut Criterion) {
    let samples = log(10_000);
    let mut g = c.benchmark_group("update");
    g.throughput(Throughput::Elements(1));
    let fm = FiniteMemoryObserver::with_kernels(kernels());
    assert!(fm.is_sliding());
    run(&mut g, &samples, "finite_memory_sliding", fm);
    // With the friction-switch model each sample's input depends on the previous estimate's
    // direction, so consecutive updates overlap less.
    let mut switch = FiniteMemoryConfig::new(MotorParams::PAPER, 0.1, 1e-3);
    switch = switch.with_coulomb(2.0);
    switch = switch.with_direction_threshold(0.05);
    let fm_switch = FiniteMemoryObserver::new(switch).unwrap();
    assert!(fm_switch.is_sliding());
    run(
        &mut g,
        &samples,
        "finite_memory_sliding_switch_model",
        fm_switch,
    );
    // Time stamps jittered by +-20 %: every step gets its own step model.
    run_jittered(
        &mut g,
        &samples,
        "finite_memory_sliding_jittered_20pct",
        FiniteMemoryObserver::with_kernels(kernels()),
    );
    run(
        &mut g,
        &samples,
        "finite_memory_direct_fir",
        FiniteMemoryObserver::with_kernels(kernels()).force_direct(),
    );
    // A window long against the motor's time constant (1 s, B T = 15): the queue.
    let long =
        FiniteMemoryObserver::new(FiniteMemoryConfig::new(MotorParams::PAPER, 1.0, 1e-3)).unwrap();
    assert!(long.is_sliding());
    run(&mut g, &samples, "finite_memory_queue_window_1s", long);
    run(
        &mut g,
        &samples,
        "paper_algebraic",
        AlgebraicObserver::new(AlgebraicConfig::new(MotorParams::PAPER)).unwrap(),
    );
    run(
        &mut g,
        &samples,
        "backward_difference",
        BackwardDifference::new(),
    );
    run(&mut g, &samples, "harness_only", PassThrough);
    g.finish();
}

/// Time one update at a time, statically dispatched as in a user's loop, after warming the
/// estimator up past its window.
fn run<E: StateEstimator>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    samples: &[Sample],
    name: &str,
    est: E,
) {
    let mut est = Monotone::new(est);
    for s in &samples[..1000] {
        est.update(*s);
    }
    let mut k = 1000;
    g.bench_function(name, |b| {
        b.iter(|| {
            k = if k + 1 < samples.len() { k + 1 } else { 1000 };
            black_box(est.update(black_box(samples[k])))
        })
    });
}

/// [`run`] with steps of `1e-3 (1 + 0.2 r)`, `r` a fixed pseudo-random sequence in [-1, 1].
fn run_jittered<E: StateEstimator>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    samples: &[Sample],
    name: &str,
    est: E,
) {
    let steps: Vec<f64> = (0..samples.len())
        .map(|k| 1e-3 * (1.0 + 0.2 * (((k * 7919) % 2001) as f64 / 1000.0 - 1.0)))
        .collect();
    let mut est = est;
    let mut t = 0.0;
    for (s, h) in samples[..1000].iter().zip(&steps) {
        t += h;
        est.update(Sample { t, ..*s });
    }
    let mut k = 1000;
    g.bench_function(name, |b| {
        b.iter(|| {
            k = if k + 1 < samples.len() { k + 1 } else { 1000 };
            t += steps[k];
            black_box(est.update(black_box(Sample { t, ..samples[k] })))
        })
    });
}

/// The harness alone: an "estimator" that returns its sample, so that its time is what the
/// loop, the sample's load and the time stamp cost around every other estimator.
struct PassThrough;

impl StateEstimator for PassThrough {
    fn update(&mut self, s: Sample) -> Estimate {
        Estimate::ready(s.position, s.input)
    }
    fn reset(&mut self) {}
}

/// Gives an estimator strictly increasing times whatever the sample's own.
struct Monotone<E> {
    inner: E,
    t: f64,
}

impl<E> Monotone<E> {
    fn new(inner: E) -> Self {
        Self { inner, t: 0.0 }
    }
}

impl<E: StateEstimator> StateEstimator for Monotone<E> {
    fn update(&mut self, s: Sample) -> Estimate {
        self.t += 1e-3;
        self.inner.update(Sample { t: self.t, ..s })
    }
    fn reset(&mut self) {
        self.inner.reset();
    }
}

fn batch(c: &mut Criterion) {
    let samples = log(1_000_000);
    let mut out = vec![Estimate::NOT_READY; samples.len()];
    let mut g = c.benchmark_group("batch_1e6");
    g.throughput(Throughput::Elements(samples.len() as u64));
    g.sample_size(10);
    let (y, u): (Vec<f64>, Vec<f64>) = samples.iter().map(|s| (s.position, s.input)).unzip();
    let (mut o0, mut o1, mut o2) = (vec![0.0; y.len()], vec![0.0; y.len()], vec![0.0; y.len()]);
    let fm = FiniteMemoryObserver::with_kernels(kernels());
    g.bench_function("finite_memory_batch_arrays", |b| {
        b.iter(|| fm.batch(black_box(&y), black_box(&u), [&mut o0, &mut o1, &mut o2]))
    });
    g.bench_function("finite_memory_sliding", |b| {
        b.iter_batched(
            || FiniteMemoryObserver::with_kernels(kernels()),
            |mut o| o.block(&samples, &mut out),
            BatchSize::LargeInput,
        )
    });
    g.bench_function("finite_memory_direct_fir", |b| {
        b.iter_batched(
            || FiniteMemoryObserver::with_kernels(kernels()).force_direct(),
            |mut o| o.block(&samples, &mut out),
            BatchSize::LargeInput,
        )
    });
    g.finish();
}

criterion_group!(benches, streaming, batch);
criterion_main!(benches);
