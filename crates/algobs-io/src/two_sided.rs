//! `estimate --two-sided`: the centred finite-memory estimate ([`algobs::finite_memory::two_sided`])
//! over a log that the causal pipeline has already read and preprocessed.
//!
//! The causal pass ([`crate::pipeline::run`]) does everything a log needs (time base, units,
//! unwrapping, gaps, bad rows, the held-input shift) and records each row's sample
//! ([`Output::sample`]); this second pass splits the rows into segments at the causal pass's
//! restarts (a gap, a bad row), gives each segment's samples to the two-sided estimate with the
//! causal estimates' directions as the friction-switch model's first guess, refines them three times
//! ([`algobs::finite_memory::two_sided_refined`]), and replaces each row's estimate. So the
//! reliability rules are the causal path's, and a window never reaches across a restart.
//!
//! [`Lagged`] is the same for a stream (`algobs stream --two-sided`): the rows wait in a queue
//! while [`algobs::finite_memory::TwoSidedLag`] (the same numbers, bit for bit) is a fixed lag
//! behind them, `T/2` per pass (four passes with a Coulomb coefficient: `2 T`, one without),
//! and leave it in order with their estimates; a restart or a bad row ends the segment, as in
//! [`apply`]. Memory: the rows of `(passes + 1) T/2` and up to two windows of samples per
//! pass.

use std::collections::VecDeque;

use crate::pipeline::Output;
use crate::run::{EstimateOptions, EstimatorKind, Precision};
use crate::words::{self, Opt};
use crate::write::number;
use algobs::finite_memory::{direction_of, two_sided_refined, TwoSidedEstimate, TwoSidedLag};
use algobs::{Estimate, FiniteMemoryConfig, ParamError};

/// Passes that refine the switch model's directions after the first.
pub const REFINE_PASSES: usize = 3;

/// The window of the two-sided estimate these options describe, or why they cannot have one
/// (the message names the options).
pub fn check(options: &EstimateOptions) -> Result<f64, String> {
    match options.kind {
        EstimatorKind::FiniteMemory { window }
            if window.is_finite()
                && options.precision == Precision::F64
                && options.detect_steps.is_none() =>
        {
            Ok(window)
        }
        _ => Err(format!(
            "{} runs the finite-memory observer with a finite {} in f64 (without {})",
            words::name(Opt::TwoSided),
            words::name(Opt::Window),
            words::name(Opt::DetectSteps)
        )),
    }
}

/// Replace the causal estimates in `outputs` by the two-sided ones (see the module docs);
/// returns each row's two-sided estimate (`None`: no estimate at that row).
pub fn apply(
    outputs: &mut [Output],
    options: &EstimateOptions,
) -> Result<Vec<Option<TwoSidedEstimate>>, ParamError> {
    let config = config(options)?;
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
            .map(|o| first_direction(o, options))
            .collect();
        let est = two_sided_refined(&config, &samples, &directions, REFINE_PASSES)?;
        for (k, e) in est.into_iter().enumerate() {
            replace(&mut outputs[start + k], e);
            result[start + k] = e;
        }
        start = end;
    }
    Ok(result)
}

/// The two-sided estimate's configuration for these options (see [`check`]).
fn config(options: &EstimateOptions) -> Result<FiniteMemoryConfig, ParamError> {
    let window = check(options).map_err(|_| ParamError::Singular {
        what: "the two-sided estimate runs the finite-memory observer with a finite window in f64, without load-step detection",
    })?;
    // (The step is only the causal observer's buffer size: any valid one.)
    Ok(
        FiniteMemoryConfig::new(options.params, window, window / 4.0)
            .with_input_model(options.input_model)
            .with_coulomb(options.coulomb)
            .with_direction_threshold(options.direction_threshold),
    )
}

/// The switch model's first guess at a row: the causal estimate's direction (0 before it is
/// ready).
fn first_direction(o: &Output, options: &EstimateOptions) -> f64 {
    if o.estimate.ready {
        direction_of(o.estimate.velocity, options.direction_threshold)
    } else {
        0.0
    }
}

/// A row's causal estimate replaced by its two-sided one.
fn replace(o: &mut Output, e: Option<TwoSidedEstimate>) {
    o.estimate = match e {
        Some(e) => Estimate::ready(e.velocity, e.acceleration).with_disturbance(e.disturbance),
        None => Estimate::NOT_READY,
    };
}

/// The text of a row's `velocity_std` (`--std`): the velocity's bound factor times the
/// position noise `noise`, or for a two-sided estimate (`two_sided` given) without `noise`
/// its window's residual; empty where there is no estimate or no factor.
pub fn velocity_std_text(
    o: &Output,
    two_sided: Option<Option<&TwoSidedEstimate>>,
    noise: Option<f64>,
) -> String {
    let std = match two_sided {
        Some(e) => e.map(|e| e.velocity_std(noise.unwrap_or(e.residual))),
        None => noise.and_then(|sigma| o.velocity_factor.map(|f| f * sigma)),
    };
    std.map(number).unwrap_or_default()
}

/// Whether `--std` can be given with this `--noise`: a number `>= 0`, and required for the
/// causal estimate (the two-sided one takes the noise from each window's residuals).
pub fn check_std(noise: Option<f64>, two_sided: bool) -> Result<(), String> {
    match noise {
        Some(sigma) if !(sigma.is_finite() && sigma >= 0.0) => Err(format!(
            "{} must be a number of the position's unit >= 0",
            words::value(Opt::Noise, algobs::params::Num(sigma))
        )),
        None if !two_sided => Err(format!(
            "{} needs the position noise for the causal estimate: {} (or {}, which takes it from each window's residuals)",
            words::name(Opt::Std),
            words::value(Opt::Noise, "SIGMA"),
            words::name(Opt::TwoSided)
        )),
        _ => Ok(()),
    }
}

/// The warning for the rows without a two-sided estimate.
pub fn missing_warning(missing: usize, rows: usize) -> Option<String> {
    (missing > 0).then(|| {
        format!(
            "{missing} of {rows} rows have no two-sided estimate (bad rows, or a segment shorter than half the window)"
        )
    })
}

/// A row of a stream waiting for its two-sided estimate: its echoed values and its output.
#[derive(Clone, Debug)]
pub struct Row {
    /// The row's time, position and input as read (echoed in the output).
    pub echo: [f64; 3],
    /// The pipeline's output for it; [`Lagged`] replaces its estimate.
    pub output: Output,
}

/// The two-sided estimate of a stream of rows, a fixed lag behind it (see the module docs).
pub struct Lagged {
    lag: TwoSidedLag,
    options: EstimateOptions,
    /// Rows given to the lag whose estimates have not come back, oldest first.
    waiting: VecDeque<Row>,
}

impl Lagged {
    /// The stream for these options, or why they cannot have a two-sided estimate.
    pub fn new(options: &EstimateOptions) -> Result<Self, ParamError> {
        Ok(Self {
            lag: TwoSidedLag::new(&config(options)?, REFINE_PASSES)?,
            options: *options,
            waiting: VecDeque::new(),
        })
    }

    /// The lag in half windows (3 with a Coulomb coefficient, 1 without).
    pub fn stages(&self) -> usize {
        self.lag.stages()
    }

    /// Rows waiting for their estimates.
    pub fn waiting(&self) -> usize {
        self.waiting.len()
    }

    /// The next row from the pipeline. Every row whose estimate is complete is given to
    /// `done` in order, with its estimate replaced and its two-sided estimate (`None` for a
    /// bad row or a window with too little in it).
    pub fn push(
        &mut self,
        row: Row,
        done: &mut impl FnMut(Row, Option<TwoSidedEstimate>),
    ) -> Result<(), ParamError> {
        let Some(sample) = row.output.sample else {
            // A bad row ends the segment and passes through.
            self.finish(done)?;
            done(row, None);
            return Ok(());
        };
        if row.output.restarted {
            self.finish(done)?;
        }
        let direction = first_direction(&row.output, &self.options);
        self.waiting.push_back(row);
        let waiting = &mut self.waiting;
        let pushed = self
            .lag
            .push(sample, direction, &mut |e| Self::give(waiting, e, done));
        if pushed.is_err() {
            // The lag refused the sample (it gives no estimate for it, and none of its own
            // newest sample on any push): the row is not waiting.
            self.waiting.pop_back();
        }
        pushed
    }

    /// The end of the stream (or of a segment): every waiting row, in order.
    pub fn finish(
        &mut self,
        done: &mut impl FnMut(Row, Option<TwoSidedEstimate>),
    ) -> Result<(), ParamError> {
        let waiting = &mut self.waiting;
        self.lag.finish(&mut |e| Self::give(waiting, e, done))
    }

    fn give(
        waiting: &mut VecDeque<Row>,
        e: Option<TwoSidedEstimate>,
        done: &mut impl FnMut(Row, Option<TwoSidedEstimate>),
    ) {
        let mut row = waiting.pop_front().expect("one estimate per waiting row");
        replace(&mut row.output, e);
        done(row, e);
    }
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
    fn a_stream_gives_its_rows_a_fixed_lag_behind_in_bounded_memory() {
        use crate::read::Columns;
        use crate::stream::Stream;
        // 1 kHz, window 0.1 s, the switch model on (four passes): each pass gives a sample
        // when the one 51 steps after it (more than T/2 = 50 steps) arrives, so 4 x 51 rows
        // wait, however long the log.
        let mut options = EstimateOptions::new(
            EstimatorKind::FiniteMemory { window: 0.1 },
            MotorParams::PAPER,
        );
        options.coulomb = 2.0;
        let mut stream = Stream::new(Columns::default(), options, Prep::default());
        stream.set_two_sided().unwrap();
        assert_eq!(stream.push("t,position,input").unwrap(), None);
        let (mut rows, mut worst) = (0usize, 0usize);
        for k in 0..20_000 {
            let t = k as f64 * 1e-3;
            let line = format!("{t},{},0.5", (3.0 * t).sin());
            if let Some(text) = stream.push(&line).unwrap() {
                rows += text.lines().count();
            }
            worst = worst.max(k + 1 - rows);
        }
        assert_eq!(worst, 4 * 51, "rows waiting");
        rows += stream.finish().unwrap().unwrap().lines().count();
        assert_eq!(rows, 20_000);
        assert_eq!(stream.missing_summary(), None);
    }

    #[test]
    fn a_sample_the_lag_refuses_leaves_no_row_waiting() {
        // Times equal in f64 reach the lag only if the stamps differ beyond f64's precision;
        // the refused row must not wait, or every later row would get its successor's estimate.
        let options = EstimateOptions::new(
            EstimatorKind::FiniteMemory { window: 0.05 },
            MotorParams::PAPER,
        );
        let row = |t: f64| Row {
            echo: [t, 0.0, 0.0],
            output: Output {
                estimate: Estimate::NOT_READY,
                restarted: false,
                sample: Some(algobs::Sample::new(t, (3.0 * t).sin(), 0.5)),
                velocity_factor: None,
            },
        };
        let mut lag = Lagged::new(&options).unwrap();
        let mut out: Vec<(f64, Option<TwoSidedEstimate>)> = Vec::new();
        let mut done = |r: Row, e| out.push((r.echo[0], e));
        for k in 0..400 {
            lag.push(row(k as f64 * 1e-3), &mut done).unwrap();
            if k == 199 {
                assert!(lag.push(row(k as f64 * 1e-3), &mut done).is_err());
            }
        }
        lag.finish(&mut done).unwrap();
        let samples: Vec<_> = (0..400)
            .map(|k| row(k as f64 * 1e-3).output.sample.unwrap())
            .collect();
        let config = config(&options).unwrap();
        let batch = algobs::finite_memory::two_sided(&config, &samples, &[0.0; 400]).unwrap();
        assert_eq!(out.len(), 400);
        for (k, (t, e)) in out.iter().enumerate() {
            assert_eq!((*t, *e), (k as f64 * 1e-3, batch[k]), "row {k}");
        }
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
