//! One per-sample path from a log's raw rows to `estimate`'s output rows, shared by `estimate`
//! (which reads the whole log first) and `stream` (line by line), so that the two agree byte
//! for byte by construction.
//!
//! Every decision uses only the rows seen so far:
//! - **time base**: the first stamp is subtracted before any arithmetic ([`Stamp::since`]: the
//!   digits of big stamps are kept), then the time is multiplied by `--time-scale`;
//! - **units**: position (after unwrapping) times `--position-scale`, input times
//!   `--input-scale`; the echoed columns stay the log's raw values;
//! - **counters**: `--wrap P` unwraps exactly (an integer turn count, `raw + turns P`), at any
//!   speed below `P/2` per step; without it, a jump far larger than the motion so far is an
//!   error suggesting `--wrap` with the likely period;
//! - **nominal step**: the first interval to 4 digits ([`nominal_step`]; or `--step`), which sizes the finite-memory
//!   observer's buffers and checks its window; the estimates use the rows' own times;
//! - **gaps**: a step over the maximum gap ([`Prep::max_gap`]) is an error, or with
//!   [`BadSamples::Restart`] a restart of the estimator, flagged in the `restarted` column;
//! - **held input**: with [`InputModel::ZeroOrderHold`] row `k`'s input acts over
//!   `[t_k, t_k+1)`, so the sample at `t_k` carries row `k-1`'s input (its own after a bad
//!   row);
//! - **heuristics**: warnings that name the option for integer positions without
//!   `--position-scale` and for time that looks like milliseconds.

use crate::log::ESTIMATE_HEADER;
use crate::log::{estimate_row, BadSamples, EstimateOptions, EstimatorKind, Log, Stamp};
use algobs::{Estimate, InputModel, Sample, StateEstimator};
use std::f64::consts::PI;

/// Preprocessing options (all `None`: the log's values as they are).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Prep {
    /// The log's time times this is in seconds (`--time-scale`).
    pub time_scale: Option<f64>,
    /// The log's position (after unwrapping) times this is in the model's unit
    /// (`--position-scale`).
    pub position_scale: Option<f64>,
    /// The log's input times this is in the model's unit (`--input-scale`).
    pub input_scale: Option<f64>,
    /// The position wraps modulo this, in the log's unit (`--wrap`).
    pub wrap: Option<f64>,
    /// A step longer than this (s, after the time scale) is a gap (`--max-gap`). Default: a
    /// quarter of a finite window, at least 2 nominal steps; otherwise (`--window inf`, the
    /// paper's observer, the backward difference, `identify`) 50 nominal steps. The default is
    /// known from the first interval on, which sets the nominal step and is never a gap by
    /// default.
    pub max_gap: Option<f64>,
    /// A nominal step (s, after the time scale) instead of the first interval (`--step`).
    pub step: Option<f64>,
    /// Bad samples and gaps: an error, or a restart.
    pub policy: BadSamples,
}

/// Rows of integer positions before the encoder-count warning.
pub const INTEGER_ROWS: u64 = 100;
/// Rows before the millisecond warning.
pub const MS_ROWS: u64 = 10;
/// A step at least this long (in the log's unit, with no time scale) looks like milliseconds.
pub const MS_STEP: f64 = 0.5;
/// Default maximum gap without a finite window, in nominal steps.
pub const GAP_STEPS: f64 = 50.0;
/// A wrap jump is larger than this many times the largest step so far...
pub const JUMP_FACTOR: f64 = 20.0;
/// ... and larger than this fraction of the period it suggests.
pub const JUMP_FRACTION: f64 = 0.4;

/// The periods a wrap jump is matched against (the log's unit), with their names.
pub const PERIODS: [(f64, &str); 10] = [
    (2.0 * PI, "2 pi"),
    (360.0, "360"),
    (1024.0, "2^10"),
    (2048.0, "2^11"),
    (4096.0, "2^12"),
    (8192.0, "2^13"),
    (16384.0, "2^14"),
    (65536.0, "2^16"),
    (16777216.0, "2^24"),
    (4294967296.0, "2^32"),
];

/// The nominal step from a measured interval: rounded to 4 significant digits (it only sizes
/// the finite-memory observer's buffers and checks the window, so a jittered or rounded first
/// interval gives the same value as the grid's step).
pub fn nominal_step(h: f64) -> f64 {
    round_digits(h, 4, f64::round)
}

/// `x` to `digits` significant digits with `rule` (round, ceil, floor); `x` when not finite
/// and positive.
fn round_digits(x: f64, digits: i32, rule: fn(f64) -> f64) -> f64 {
    if !(x.is_finite() && x > 0.0) {
        return x;
    }
    let e = x.log10().floor() as i32 - (digits - 1);
    let r = if e < 0 {
        let unit = 10f64.powi(-e);
        rule(x * unit) / unit
    } else {
        let unit = 10f64.powi(e);
        rule(x / unit) * unit
    };
    if r > 0.0 {
        r
    } else {
        x
    }
}

/// Why a row stops the run.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// A step over the maximum gap (with [`BadSamples::Error`]).
    #[error("{source_name}: line {line}: a gap in time: the step before this row is {step} s, more than --max-gap {max_gap} s; use --on-bad-sample restart to restart the estimators there, or a larger --max-gap to take it as an uneven step")]
    Gap {
        /// The log.
        source_name: String,
        /// The row after the gap.
        line: u64,
        /// The step (s).
        step: f64,
        /// The limit (s).
        max_gap: f64,
    },
    /// A jump of the position that looks like a wrapping counter.
    #[error("{source_name}: line {line}: the position jumps by {jump} in one step, where the largest step so far was {largest}: it looks like a counter that wraps; use --wrap {period} (period {name}) to unwrap it, or check the position column")]
    Wrap {
        /// The log.
        source_name: String,
        /// The row.
        line: u64,
        /// The jump (log's unit).
        jump: f64,
        /// The largest step before it.
        largest: f64,
        /// The likely period.
        period: f64,
        /// Its name.
        name: &'static str,
    },
    /// The window does not hold enough samples at the nominal step.
    #[error("{0}")]
    Window(String),
    /// The estimator could not be built.
    #[error("invalid parameters: {0}")]
    Params(#[from] algobs::ParamError),
}

/// One row after preprocessing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prepared {
    /// Seconds since the first row.
    pub t: f64,
    /// Position in the model's unit (unwrapped; NaN for a bad row).
    pub position: f64,
    /// Input in the model's unit (NaN for a bad row).
    pub input: f64,
    /// A bad row (NaN or infinite position or input), accepted under [`BadSamples::Restart`].
    pub bad: bool,
    /// The step before this row is a gap (under [`BadSamples::Restart`]).
    pub gap: bool,
    /// The estimator restarts here (a gap, or the first good row after a bad one).
    pub restart: bool,
}

/// The causal preprocessing: time base, scales, unwrapping, nominal step, gaps, heuristics.
#[derive(Clone, Debug)]
pub struct Preprocessor {
    prep: Prep,
    source_name: String,
    /// The window, when finite (sets the default maximum gap).
    window: Option<f64>,
    t0: Option<Stamp>,
    last_t: Option<f64>,
    step: Option<f64>,
    max_gap: Option<f64>,
    rows: u64,
    good_rows: u64,
    min_step: f64,
    prev_raw: Option<f64>,
    first_raw: Option<f64>,
    turns: f64,
    largest: f64,
    all_integer: bool,
    prev_bad: bool,
    warnings: Vec<String>,
    bad: u64,
    gaps: u64,
    restart_lines: Vec<u64>,
    restarts: u64,
}

impl Preprocessor {
    /// A preprocessor for a log named `source_name` (in messages); `window` is the finite
    /// window of the finite-memory observer, if any.
    pub fn new(prep: Prep, source_name: &str, window: Option<f64>) -> Self {
        Self {
            prep,
            source_name: source_name.to_string(),
            window: window.filter(|w| w.is_finite()),
            t0: None,
            last_t: None,
            step: prep.step,
            max_gap: prep.max_gap,
            rows: 0,
            good_rows: 0,
            min_step: f64::INFINITY,
            prev_raw: None,
            first_raw: None,
            turns: 0.0,
            largest: 0.0,
            all_integer: true,
            prev_bad: false,
            warnings: Vec::new(),
            bad: 0,
            gaps: 0,
            restart_lines: Vec::new(),
            restarts: 0,
        }
    }

    /// The nominal step (s), once known.
    pub fn step(&self) -> Option<f64> {
        self.step
    }

    /// The maximum gap (s), once known.
    pub fn max_gap(&self) -> Option<f64> {
        self.max_gap.or_else(|| {
            let h = self.step?;
            Some(match self.window {
                Some(w) => (w / 4.0).max(2.0 * h),
                None => GAP_STEPS * h,
            })
        })
    }

    /// Warnings raised since the last call (each once per run).
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    /// Rows seen.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// With [`BadSamples::Restart`]: the bad rows, gaps and restarts so far, as a warning (None
    /// when there were none).
    pub fn restart_summary(&self) -> Option<String> {
        if self.bad + self.gaps == 0 {
            return None;
        }
        let shown: Vec<String> = self.restart_lines.iter().map(|l| l.to_string()).collect();
        let more = if self.restarts > self.restart_lines.len() as u64 {
            ", ..."
        } else {
            ""
        };
        Some(format!(
            "{}: {} bad sample(s) and {} gap(s); the estimators restart at {} place(s) (lines {}{more})",
            self.source_name,
            self.bad,
            self.gaps,
            self.restarts,
            shown.join(", ")
        ))
    }

    /// Preprocess one raw row: its line, time stamp and the position and input as read.
    pub fn push(
        &mut self,
        line: u64,
        stamp: Stamp,
        position: f64,
        input: f64,
    ) -> Result<Prepared, PipelineError> {
        self.rows += 1;
        let t0 = *self.t0.get_or_insert(stamp);
        let t = stamp.since(&t0) * self.prep.time_scale.unwrap_or(1.0);
        let bad = !(position.is_finite() && input.is_finite());
        let mut gap = false;
        if let Some(prev) = self.last_t {
            let dt = t - prev;
            self.min_step = self.min_step.min(dt);
            if let Some(limit) = self.max_gap() {
                if dt > limit {
                    gap = true;
                }
            }
            if gap && self.prep.policy == BadSamples::Error {
                return Err(PipelineError::Gap {
                    source_name: self.source_name.clone(),
                    line,
                    step: dt,
                    max_gap: self.max_gap().unwrap_or(f64::INFINITY),
                });
            }
            if self.step.is_none() && !gap {
                self.step = Some(nominal_step(dt));
            }
        }
        self.last_t = Some(t);
        if self.prep.time_scale.is_none()
            && self.rows == MS_ROWS
            && self.min_step >= MS_STEP
            && self.min_step.is_finite()
        {
            self.warnings.push(format!(
                "{}: every step of the first {MS_ROWS} rows is at least {MS_STEP} (the smallest is {}): the time looks like milliseconds: use --time-scale 1e-3",
                self.source_name, self.min_step
            ));
        }
        let restart = gap || (self.prev_bad && !bad);
        if gap {
            self.gaps += 1;
        }
        if bad {
            self.bad += 1;
        }
        if restart {
            self.restarts += 1;
            if self.restart_lines.len() < 10 {
                self.restart_lines.push(line);
            }
        }
        self.prev_bad = bad;
        if bad {
            return Ok(Prepared {
                t,
                position: f64::NAN,
                input: f64::NAN,
                bad,
                gap,
                restart,
            });
        }
        // Unwrapping and the wrap-jump check, in the log's unit.
        let mut unwrapped = position;
        if let Some(prev) = self.prev_raw {
            let d = position - prev;
            if let Some(p) = self.prep.wrap {
                if d > p / 2.0 {
                    self.turns -= 1.0;
                } else if d < -p / 2.0 {
                    self.turns += 1.0;
                }
            } else if !restart {
                let jump = d.abs();
                let (period, name) = PERIODS
                    .iter()
                    .copied()
                    .min_by(|a, b| (jump / a.0).ln().abs().total_cmp(&(jump / b.0).ln().abs()))
                    .expect("periods");
                if jump > JUMP_FACTOR * self.largest && jump > JUMP_FRACTION * period {
                    return Err(PipelineError::Wrap {
                        source_name: self.source_name.clone(),
                        line,
                        jump: d,
                        largest: self.largest,
                        period,
                        name,
                    });
                }
                self.largest = self.largest.max(jump);
            }
        }
        if let Some(p) = self.prep.wrap {
            unwrapped = position + self.turns * p;
        }
        self.prev_raw = Some(position);
        // The encoder-count heuristic.
        self.good_rows += 1;
        let first = *self.first_raw.get_or_insert(position);
        self.all_integer &= position.fract() == 0.0;
        if self.prep.position_scale.is_none()
            && self.good_rows == INTEGER_ROWS
            && self.all_integer
            && position != first
        {
            self.warnings.push(format!(
                "{}: the first {INTEGER_ROWS} positions are all integers: if they are encoder counts, give --position-scale (the model's unit per count, e.g. 0.0015339807878856412 = 2 pi/4096 rad for a 4096-count encoder); the estimates are in the unit of the position times the scale",
                self.source_name
            ));
        }
        Ok(Prepared {
            t,
            position: unwrapped * self.prep.position_scale.unwrap_or(1.0),
            input: input * self.prep.input_scale.unwrap_or(1.0),
            bad,
            gap,
            restart,
        })
    }
}

/// The whole log preprocessed ([`Preprocessor`] on every row): times in seconds since the first
/// row, positions unwrapped and in the model's unit, inputs in the model's unit; with the
/// maximum gap that was used (for `identify`'s windows) and the warnings.
pub fn prepare(
    log: &Log,
    prep: Prep,
    source_name: &str,
    window: Option<f64>,
) -> Result<(Log, f64, Vec<String>), PipelineError> {
    let mut pre = Preprocessor::new(prep, source_name, window);
    let mut out = Log::default();
    for k in 0..log.len() {
        let p = pre.push(log.line[k], log.stamp(k), log.position[k], log.input[k])?;
        out.t.push(p.t);
        out.position.push(p.position);
        out.input.push(p.input);
        out.line.push(log.line[k]);
    }
    let max_gap = pre.max_gap().unwrap_or(f64::INFINITY);
    Ok((out, max_gap, pre.take_warnings()))
}

/// Why rows lack an estimate, counted as they go.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Missing {
    /// Rows.
    pub rows: u64,
    /// Rows without an estimate.
    pub missing: u64,
    /// Of those, in the start-up after the start or a restart.
    pub startup: u64,
    /// Of those, bad rows.
    pub bad: u64,
    /// Of those, the others (the estimator restarted by itself).
    pub other: u64,
    /// Restarts by the pipeline (gaps, bad rows).
    pub restarts: u64,
}

/// One output row's results (its text: [`Pipeline::line`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    /// The estimate (not ready for a bad row or during start-up).
    pub estimate: Estimate,
    /// The row is bad or the estimator restarted here.
    pub restarted: bool,
}

/// The per-sample path: [`Preprocessor`], held input, the estimator (built at the first row
/// whose nominal step is known), the output rows and the count of missing estimates.
pub struct Pipeline {
    pre: Preprocessor,
    options: EstimateOptions,
    estimator: Option<Box<dyn StateEstimator>>,
    pending: Option<Sample>,
    prev_input: Option<f64>,
    ready_since_start: bool,
    missing: Missing,
}

impl Pipeline {
    /// A pipeline for a log named `source_name` (in messages).
    pub fn new(options: EstimateOptions, prep: Prep, source_name: &str) -> Self {
        let window = match options.kind {
            EstimatorKind::FiniteMemory { window } => Some(window),
            _ => None,
        };
        Self {
            pre: Preprocessor::new(prep, source_name, window),
            options,
            estimator: None,
            pending: None,
            prev_input: None,
            ready_since_start: false,
            missing: Missing::default(),
        }
    }

    /// The output's header (with a `friction` column first when asked, and `restarted` under
    /// [`BadSamples::Restart`]).
    pub fn header(&self, friction: bool) -> String {
        let mut h = ESTIMATE_HEADER.to_string();
        if friction {
            h += ",friction";
        }
        if self.pre.prep.policy == BadSamples::Restart {
            h += ",restarted";
        }
        h
    }

    /// An output row's full text (no newline): the row's raw time, position and input echoed,
    /// its results, the friction column's text when given, and the `restarted` flag under
    /// [`BadSamples::Restart`].
    pub fn line(
        &self,
        t_raw: f64,
        position: f64,
        input: f64,
        out: &Output,
        friction: Option<&str>,
    ) -> String {
        let mut s = estimate_row(t_raw, position, input, &out.estimate);
        if let Some(f) = friction {
            s.push(',');
            s += f;
        }
        if self.pre.prep.policy == BadSamples::Restart {
            s += if out.restarted { ",1" } else { ",0" };
        }
        s
    }

    /// Warnings raised since the last call.
    pub fn take_warnings(&mut self) -> Vec<String> {
        self.pre.take_warnings()
    }

    /// The counts of missing estimates so far.
    pub fn missing(&self) -> Missing {
        self.missing
    }

    /// The preprocessing state.
    pub fn preprocessor(&self) -> &Preprocessor {
        &self.pre
    }

    /// When rows lack an estimate: how many and why (None when every row has one).
    pub fn missing_summary(&self) -> Option<String> {
        let m = self.missing;
        if m.missing == 0 {
            return None;
        }
        let what = match self.options.kind {
            EstimatorKind::FiniteMemory { window } if window.is_finite() => {
                format!("window {window} s")
            }
            EstimatorKind::FiniteMemory { .. } | EstimatorKind::Algebraic => {
                format!("start-up {} s", self.options.startup)
            }
            EstimatorKind::BackwardDifference => "the first two samples".into(),
        };
        Some(format!(
            "{} of {} rows have no estimate: {} in start-up after the start and {} restart(s) ({what}), {} bad sample(s), {} other (where the estimator restarted by itself)",
            m.missing, m.rows, m.startup, m.restarts, m.bad, m.other
        ))
    }

    fn build(&mut self, step: f64) -> Result<Box<dyn StateEstimator>, PipelineError> {
        let mut options = self.options;
        if let EstimatorKind::FiniteMemory { window } = options.kind {
            if window.is_finite() {
                let n = window / step;
                let ms = if self.pre.prep.time_scale.is_none() && step >= MS_STEP {
                    " (if the time is in milliseconds: --time-scale 1e-3)"
                } else {
                    ""
                };
                if n < 3.0 * (1.0 - 1e-9) {
                    let holds = (n + 1e-9).floor() as u64 + 1;
                    return Err(PipelineError::Window(format!(
                        "{}: --window {window} s holds {holds} sample(s) at this log's step {step} s; it needs at least 4: use --window >= {}{ms}",
                        self.pre.source_name,
                        round_digits(round_digits(3.0 * step, 12, f64::round), 6, f64::ceil)
                    )));
                }
                if n > 1e7 {
                    return Err(PipelineError::Window(format!(
                        "{}: --window {window} s holds more than 1e7 samples at this log's step {step} s: use --window <= {}",
                        self.pre.source_name,
                        round_digits(round_digits(1e7 * step, 12, f64::round), 6, f64::floor)
                    )));
                }
                // The core's own check on the ratio, without rounding trouble at n = 3.
                options.step = step.min(window / 3.0);
            } else {
                options.step = step;
            }
        } else {
            options.step = step;
        }
        Ok(options.build()?)
    }

    /// Feed one raw row (its line, time stamp, and position and input as read; NaN only under
    /// [`BadSamples::Restart`]); returns the row's results.
    pub fn push(
        &mut self,
        line: u64,
        stamp: Stamp,
        position: f64,
        input: f64,
    ) -> Result<Output, PipelineError> {
        let p = self.pre.push(line, stamp, position, input)?;
        self.missing.rows += 1;
        if p.restart {
            self.missing.restarts += 1;
        }
        let held = match self.options.input_model {
            InputModel::Smooth => p.input,
            InputModel::ZeroOrderHold => self.prev_input.unwrap_or(p.input),
        };
        self.prev_input = (!p.bad).then_some(p.input);
        let mut e = Estimate::NOT_READY;
        if !p.bad {
            let sample = Sample::new(p.t, p.position, held);
            let needs_step = matches!(self.options.kind, EstimatorKind::FiniteMemory { .. });
            if self.estimator.is_none() {
                match self.pre.step() {
                    Some(h) => self.estimator = Some(self.build(h)?),
                    None if !needs_step => self.estimator = Some(self.build(0.0)?),
                    None => {}
                }
                if let (Some(est), Some(first)) = (self.estimator.as_mut(), self.pending.take()) {
                    est.update(first);
                }
            }
            match self.estimator.as_mut() {
                Some(est) => {
                    if p.restart {
                        est.reset();
                        self.ready_since_start = false;
                    }
                    e = est.update(sample);
                }
                None => {
                    // Before the nominal step is known (the first good row, or the good rows
                    // before the first usable interval): only the newest one is kept.
                    self.pending = Some(sample);
                    if p.restart {
                        self.ready_since_start = false;
                    }
                }
            }
        } else {
            self.ready_since_start = false;
        }
        if e.ready {
            self.ready_since_start = true;
        } else {
            self.missing.missing += 1;
            if p.bad {
                self.missing.bad += 1;
            } else if !self.ready_since_start {
                self.missing.startup += 1;
            } else {
                self.missing.other += 1;
            }
        }
        Ok(Output {
            estimate: e,
            restarted: p.bad || p.restart,
        })
    }
}

/// Run the pipeline over a whole log: the output rows, and the pipeline (for its warnings and
/// counts).
pub fn run(
    log: &Log,
    options: EstimateOptions,
    prep: Prep,
    source_name: &str,
) -> Result<(Vec<Output>, Pipeline), PipelineError> {
    let mut p = Pipeline::new(options, prep, source_name);
    let mut out = Vec::with_capacity(log.len());
    for k in 0..log.len() {
        out.push(p.push(log.line[k], log.stamp(k), log.position[k], log.input[k])?);
    }
    Ok((out, p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamps_keep_the_digits_of_epoch_time() {
        let a = Stamp::parse("1700000000.000000001", 1700000000.000000001);
        let b = Stamp::parse("1700000000.000000003", 1700000000.000000003);
        assert!((b.since(&a) - 2e-9).abs() < 1e-18);
        let c = Stamp::parse("-1.25", -1.25);
        assert_eq!(c.since(&Stamp::from_f64(0.0)), -1.25);
        let d = Stamp::parse("1.5e3", 1.5e3);
        assert_eq!(d.since(&Stamp::from_f64(1000.0)), 500.0);
        let e = Stamp::parse(".5", 0.5);
        assert_eq!(e.since(&Stamp::from_f64(0.0)), 0.5);
    }

    #[test]
    fn unwraps_integer_counts_exactly() {
        let prep = Prep {
            wrap: Some(65536.0),
            ..Prep::default()
        };
        let mut pre = Preprocessor::new(prep, "log", Some(0.1));
        let mut truth = 0i64;
        for k in 0..20_000u64 {
            truth += 30_000;
            let raw = truth.rem_euclid(65536) as f64;
            let p = pre
                .push(k + 2, Stamp::from_f64(k as f64 * 1e-3), raw, 0.0)
                .unwrap();
            assert_eq!(p.position, truth as f64);
        }
    }

    #[test]
    fn a_wrap_jump_suggests_the_period() {
        let mut pre = Preprocessor::new(Prep::default(), "log", Some(0.1));
        let mut err = None;
        for k in 0..100u64 {
            let raw = ((k as f64) * 0.1).rem_euclid(2.0 * PI);
            if let Err(e) = pre.push(k + 2, Stamp::from_f64(k as f64 * 1e-3), raw, 0.0) {
                err = Some(e.to_string());
                break;
            }
        }
        let e = err.expect("a wrap error");
        assert!(
            e.contains("--wrap 6.28318530717958") && e.contains("line 65"),
            "{e}"
        );
    }
}
