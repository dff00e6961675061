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

/// The most samples [`run`] takes: at [`BYTES_PER_SAMPLE`], 640 MB, and about a minute on a
/// busy core.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Bytes [`run`] holds per sample at once: the log (24) and either the batch path's arrays
/// (two inputs, three outputs: 40) or a streaming estimator's outputs (40).
pub const BYTES_PER_SAMPLE: usize = 64;

const _: () = {
    let (log, stream) = (size_of::<Sample>(), size_of::<Estimate>());
    let batch = 5 * size_of::<f64>();
    assert!(BYTES_PER_SAMPLE == log + if batch > stream { batch } else { stream });
};

/// Why [`run`] did not run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BenchError {
    /// More than [`MAX_SAMPLES`] samples (refused before allocating anything).
    #[error("{samples} samples: at most {max} ({} bytes for this many)", bytes(*.samples))]
    TooMany {
        /// The samples asked for.
        samples: usize,
        /// [`MAX_SAMPLES`].
        max: usize,
    },
    /// The memory for the log and its outputs could not be had.
    #[error("{samples} samples: out of memory ({} bytes)", bytes(*.samples))]
    OutOfMemory {
        /// The samples asked for.
        samples: usize,
    },
}

/// Bytes [`run`] needs for `samples` samples (in `u128`: no overflow for any `usize`).
pub fn bytes(samples: usize) -> u128 {
    samples as u128 * BYTES_PER_SAMPLE as u128
}

/// `n` copies of `v`, or [`BenchError::OutOfMemory`] instead of an abort.
fn filled<T: Clone>(n: usize, v: T) -> Result<Vec<T>, BenchError> {
    let mut out = Vec::new();
    out.try_reserve_exact(n)
        .map_err(|_| BenchError::OutOfMemory { samples: n })?;
    out.resize(n, v);
    Ok(out)
}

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
    synthetic_rows().take(n).collect()
}

/// The rows of [`synthetic_log`], one after the other.
fn synthetic_rows() -> impl Iterator<Item = Sample> {
    (0..).map(|k: usize| {
        let t = k as f64 * 1e-3;
        Sample::new(
            t,
            (2.0 * t).sin() + 1e-3 * ((k * 7919) % 1000) as f64 / 1000.0,
            (3.0 * t).cos(),
        )
    })
}

fn time(
    samples: &[Sample],
    repeats: usize,
    mut make: impl FnMut() -> Box<dyn StateEstimator>,
) -> Result<f64, BenchError> {
    let mut out = filled(samples.len(), Estimate::NOT_READY)?;
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let mut e = make();
        let start = Instant::now();
        e.block(samples, &mut out);
        best = best.min(start.elapsed().as_secs_f64());
        std::hint::black_box(&out);
    }
    Ok(best)
}

/// The batch path on structure-of-arrays slices: its best time (its arrays freed on return).
fn time_batch(
    samples: &[Sample],
    repeats: usize,
    kern: &FiniteMemoryKernels,
) -> Result<f64, BenchError> {
    let n = samples.len();
    let (mut y, mut u) = (filled(n, 0.0)?, filled(n, 0.0)?);
    for (k, s) in samples.iter().enumerate() {
        (y[k], u[k]) = (s.position, s.input);
    }
    let fm = FiniteMemoryObserver::with_kernels(kern.clone());
    let (mut o0, mut o1, mut o2) = (filled(n, 0.0)?, filled(n, 0.0)?, filled(n, 0.0)?);
    let mut best = f64::INFINITY;
    for _ in 0..repeats {
        let start = Instant::now();
        fm.batch(&y, &u, [&mut o0, &mut o1, &mut o2])
            .expect("the 0.1 s kernels have a sliding form");
        best = best.min(start.elapsed().as_secs_f64());
        std::hint::black_box((&o0, &o1, &o2));
    }
    Ok(best)
}

/// Time every estimator over `n` samples (window 0.1 s for the finite-memory observer); more
/// than [`MAX_SAMPLES`] are refused before anything is allocated, and memory that cannot be
/// had is an error, not an abort.
pub fn run(n: usize, repeats: usize) -> Result<Vec<BenchRow>, BenchError> {
    if n > MAX_SAMPLES {
        return Err(BenchError::TooMany {
            samples: n,
            max: MAX_SAMPLES,
        });
    }
    let mut samples = filled(n, Sample::new(0.0, 0.0, 0.0))?;
    for (s, k) in samples.iter_mut().zip(synthetic_rows()) {
        *s = k;
    }
    let kern = FiniteMemoryKernels::new(FiniteMemoryConfig::new(MotorParams::PAPER, 0.1, 1e-3))
        .expect("valid window");
    let rows: Vec<(&str, f64)> = vec![
        (
            "finite-memory, batch (arrays, 8 lanes)",
            time_batch(&samples, repeats, &kern)?,
        ),
        (
            "finite-memory, sliding O(1) update",
            time(&samples, repeats, || {
                Box::new(FiniteMemoryObserver::with_kernels(kern.clone()))
            })?,
        ),
        (
            "finite-memory, window re-summed at every sample (O(N))",
            time(&samples, repeats, || {
                Box::new(FiniteMemoryObserver::with_kernels(kern.clone()).force_direct())
            })?,
        ),
        (
            "paper's algebraic observer",
            time(&samples, repeats, || {
                Box::new(
                    AlgebraicObserver::new(AlgebraicConfig::new(MotorParams::PAPER))
                        .expect("valid configuration"),
                )
            })?,
        ),
        (
            "backward difference",
            time(&samples, repeats, || Box::new(BackwardDifference::new()))?,
        ),
    ];
    Ok(rows
        .into_iter()
        .map(|(name, secs)| BenchRow {
            name: name.to_string(),
            samples_per_second: n as f64 / secs,
            ns_per_sample: secs * 1e9 / n as f64,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_beyond_the_limit_are_refused_and_a_small_one_runs() {
        for n in [MAX_SAMPLES + 1, 1 << 32, usize::MAX] {
            let e = run(n, 1).unwrap_err();
            assert_eq!(
                e,
                BenchError::TooMany {
                    samples: n,
                    max: MAX_SAMPLES
                }
            );
        }
        assert_eq!(bytes(usize::MAX), usize::MAX as u128 * 64);
        let rows = run(2000, 1).unwrap();
        assert_eq!(rows.len(), 5);
        assert!(rows.iter().all(|r| r.ns_per_sample > 0.0));
        assert_eq!(synthetic_log(3)[2], synthetic_rows().nth(2).unwrap());
    }
}
