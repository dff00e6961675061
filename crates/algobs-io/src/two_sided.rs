//! `estimate --two-sided`: the centred finite-memory estimate ([`algobs::finite_memory::two_sided`])
//! over a log that the causal pipeline has already read and preprocessed.
//!
//! The causal pass ([`crate::pipeline::run`]) does everything a log needs (time base, units,
//! unwrapping, gaps, bad rows, the held-input shift) and records each row's sample
//! ([`Output::sample`]); this second pass splits the rows into segments at the causal pass's
//! restarts (a gap, a bad row), gives each segment's samples to the two-sided estimate with the
//! causal estimates' directions as the friction-switch model's first guess, refines them twice
//! ([`algobs::finite_memory::two_sided_refined`]), and replaces each row's estimate. So the
//! reliability rules are the causal path's, and a window never reaches across a restart.
//! It needs the whole log in memory (a fixed-lag form would need `T/2` of look-ahead and the
//! same window: not built).

use crate::pipeline::Output;
use crate::run::{EstimateOptions, EstimatorKind, Precision};
use algobs::finite_memory::{direction_of, two_sided_refined, TwoSidedEstimate};
use algobs::{Estimate, FiniteMemoryConfig, ParamError};

/// Passes that refine the switch model's directions after the first.
pub const REFINE_PASSES: usize = 2;

/// The window of the two-sided estimate these options describe, or why they cannot have one
/// (the message names the options).
pub fn check(options: &EstimateOptions) -> Result<f64, &'static str> {
    match options.kind {
        EstimatorKind::FiniteMemory { window }
            if window.is_finite()
                && options.precision == Precision::F64
                && options.detect_steps.is_none() =>
        {
            Ok(window)
        }
        _ => Err("--two-sided runs the finite-memory observer with a finite --window in f64 (without --detect-steps)"),
    }
}

/// Replace the causal estimates in `outputs` by the two-sided ones (see the module docs);
/// returns each row's two-sided estimate (`None`: no estimate at that row).
pub fn apply(
    outputs: &mut [Output],
    options: &EstimateOptions,
) -> Result<Vec<Option<TwoSidedEstimate>>, ParamError> {
    let window = check(options).map_err(|what| ParamError::Singular { what })?;
    // (The step is only the causal observer's buffer size: any valid one.)
    let config = FiniteMemoryConfig::new(options.params, window, window / 4.0)
        .with_input_model(options.input_model)
        .with_coulomb(options.coulomb)
        .with_direction_threshold(options.direction_threshold);
    let mut result = vec![None; outputs.len()];
    let mut start = 0;
    while start < outputs.len() {
        // A segment: from a good row to the row before the next restart or bad row.
        if outputs[start].sample.is_none() {
            start += 1;
            continue;
        }
        let mut end = start + 1;
        while end < outputs.len() && outputs[end].sample.is_some() && !outputs[end].restarted {
            end += 1;
        }
        let segment = &outputs[start..end];
        let samples: Vec<_> = segment
            .iter()
            .map(|o| o.sample.expect("good rows"))
            .collect();
        let directions: Vec<f64> = segment
            .iter()
            .map(|o| {
                if o.estimate.ready {
                    direction_of(o.estimate.velocity, options.direction_threshold)
                } else {
                    0.0
                }
            })
            .collect();
        let est = two_sided_refined(&config, &samples, &directions, REFINE_PASSES)?;
        for (k, e) in est.into_iter().enumerate() {
            outputs[start + k].estimate = match e {
                Some(e) => {
                    Estimate::ready(e.velocity, e.acceleration).with_disturbance(e.disturbance)
                }
                None => Estimate::NOT_READY,
            };
            result[start + k] = e;
        }
        start = end;
    }
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::{self, Prep};
    use crate::read::{BadSamples, Log};
    use algobs::MotorParams;

    fn log(n: usize, gap_at: Option<usize>) -> Log {
        let mut log = Log::default();
        for k in 0..n {
            let t = k as f64 * 1e-3
                + if gap_at.is_some_and(|g| k >= g) {
                    1.0
                } else {
                    0.0
                };
            log.t.push(t);
            log.position.push(2.0 * t + 0.1 * (3.0 * t).sin());
            log.input.push(0.5);
            log.line.push(k as u64 + 2);
        }
        log
    }

    #[test]
    fn segments_at_restarts_and_estimates_everywhere_else() {
        let options = EstimateOptions::new(
            EstimatorKind::FiniteMemory { window: 0.05 },
            MotorParams::PAPER,
        );
        let prep = Prep {
            policy: BadSamples::Restart,
            ..Prep::default()
        };
        let data = log(600, Some(300));
        let (mut outputs, _) = pipeline::run(&data, options, prep, "test").unwrap();
        assert!(outputs[300].restarted);
        let causal_missing = outputs.iter().filter(|o| !o.estimate.ready).count();
        let est = apply(&mut outputs, &options).unwrap();
        let missing = outputs.iter().filter(|o| !o.estimate.ready).count();
        // The causal pass waits a window after each start; the two-sided one answers at every
        // row (half windows at the segments' ends).
        assert_eq!(causal_missing, 2 * 50);
        assert_eq!(missing, 0);
        assert!(est.iter().all(|e| e.is_some()));
        // No window reaches across the gap: the last row before it sees only its own segment
        // (a half window, twice the factor of a full one, roughly).
        let (before, inside) = (est[299].unwrap(), est[150].unwrap());
        assert!(before.velocity_factor > 2.0 * inside.velocity_factor);
    }

    #[test]
    fn refuses_what_it_cannot_do() {
        let mut options = EstimateOptions::new(EstimatorKind::Algebraic, MotorParams::PAPER);
        assert!(apply(&mut [], &options).is_err());
        options.kind = EstimatorKind::FiniteMemory {
            window: f64::INFINITY,
        };
        assert!(apply(&mut [], &options).is_err());
    }
}
