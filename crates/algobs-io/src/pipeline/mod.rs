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
//! - **nominal step**: the median of the first three intervals to 4 digits ([`nominal_step`];
//!   or `--step`), which sizes the finite-memory observer's first buffers and its uniform fast
//!   path and checks its window; the estimates use the rows' own times, and the observer's
//!   ring grows if the rows come denser; the good rows before it is known wait for it;
//! - **gaps**: a step over the maximum gap ([`Prep::max_gap`]) is an error, or with
//!   [`BadSamples::Restart`] a restart of the estimator, flagged in the `restarted` column;
//! - **held input**: with [`InputModel::ZeroOrderHold`] row `k`'s input acts over
//!   `[t_k, t_k+1)`, so the sample at `t_k` carries row `k-1`'s input (its own after a bad
//!   row);
//! - **heuristics**: warnings that name the option for integer positions without
//!   `--position-scale` and for time that looks like milliseconds.

pub mod check;
pub mod columns;
pub mod file;
mod prep;
mod switching;
mod text;

pub use self::prep::*;

use crate::read::{BadSamples, Log, Stamp};
use crate::run::{push_estimates, EstimateOptions, EstimatorKind, ESTIMATE_HEADER};
use crate::words::{self, Opt};
use crate::write::push_number;
use algobs::params::Num;
use algobs::{Estimate, InputModel, Sample, StateEstimator};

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
    /// The sample the estimator got for this row (time, position and input after the
    /// preprocessing and the held-input shift; `None` for a bad row): what a second,
    /// non-causal pass over the log needs ([`crate::two_sided`]).
    pub sample: Option<Sample>,
    /// With [`EstimateOptions::bounds`]: the velocity's standard deviation per unit of white
    /// position noise, where the estimator knows it.
    pub velocity_factor: Option<f64>,
}

/// The per-sample path: [`Preprocessor`], held input, the estimator (built at the first row
/// whose nominal step is known), the output rows and the count of missing estimates.
pub struct Pipeline {
    pre: Preprocessor,
    options: EstimateOptions,
    estimator: Option<Box<dyn StateEstimator + Send>>,
    /// The good samples since the (re)start, before the nominal step is known.
    pending: Vec<Sample>,
    prev_input: Option<f64>,
    ready_since_start: bool,
    missing: Missing,
    /// The check of the given model against the log's first seconds, and its verdict.
    check: Option<check::ModelCheck>,
    mismatch: Option<check::Mismatch>,
    /// The switching-input heuristic (smooth input model only) and its warning.
    switching: Option<switching::SwitchingInput>,
    switching_warning: Option<String>,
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
            pending: Vec::new(),
            prev_input: None,
            ready_since_start: false,
            missing: Missing::default(),
            check: None,
            mismatch: None,
            switching: (options.input_model == InputModel::Smooth)
                .then(switching::SwitchingInput::default),
            switching_warning: None,
        }
    }

    /// Check the model of the options against the log's first seconds
    /// ([`check::ModelCheck`]): for a model the user gave (not one identified on this log).
    pub fn check_model(&mut self) {
        let p = self.options.params;
        self.check = Some(check::ModelCheck::new(
            p.a(),
            p.b(),
            self.options.input_model,
        ));
    }

    /// Leave the model check's identification to the caller ([`check::ModelCheck::defer`]):
    /// [`Pipeline::take_model_check`] gives it when it is due, [`Pipeline::add_mismatch`]
    /// takes its verdict.
    pub fn defer_model_check(&mut self) {
        if let Some(c) = self.check.as_mut() {
            c.defer();
        }
    }

    /// The model check's work when it is due ([`Pipeline::defer_model_check`]), once.
    pub fn take_model_check(&mut self) -> Option<check::Judgement> {
        self.check.as_mut()?.take_deferred()
    }

    /// The verdict of the work of [`Pipeline::take_model_check`].
    pub fn add_mismatch(&mut self, mismatch: Option<check::Mismatch>) {
        self.mismatch = self.mismatch.or(mismatch);
    }

    /// The model check's verdict, once it is known ([`Pipeline::finish`] at the end of a log
    /// shorter than [`check::CHECK_SPAN`]); `None` when the log agrees with the model or
    /// carries too little to say. Taken once.
    pub fn take_mismatch(&mut self) -> Option<(check::Mismatch, f64)> {
        let span = self.check.as_ref().map_or(0.0, |c| c.span());
        self.mismatch.take().map(|m| (m, span))
    }

    /// The end of the log: the model check's verdict on a log shorter than its span.
    pub fn finish(&mut self) {
        if let Some(c) = self.check.as_mut() {
            self.mismatch = self.mismatch.or(c.finish());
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

    /// The estimator's options.
    pub fn options(&self) -> &EstimateOptions {
        &self.options
    }

    /// The preprocessing options.
    pub fn prep(&self) -> &Prep {
        &self.pre.prep
    }

    /// Run over a whole log: the output rows, and the pipeline (for its warnings, counts and
    /// the model check's verdict, [`Pipeline::finish`] done).
    pub fn run_log(mut self, log: &Log) -> Result<(Vec<Output>, Self), PipelineError> {
        let mut out = Vec::with_capacity(log.len());
        for k in 0..log.len() {
            out.push(self.push(log.line[k], log.stamp(k), log.position[k], log.input[k])?);
        }
        self.finish();
        Ok((out, self))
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
        let mut s = String::with_capacity(112);
        self.push_line(&mut s, t_raw, position, input, out, friction);
        s
    }

    /// [`Pipeline::line`] appended to `s`.
    pub fn push_line(
        &self,
        s: &mut String,
        t_raw: f64,
        position: f64,
        input: f64,
        out: &Output,
        friction: Option<&str>,
    ) {
        for (k, x) in [t_raw, position, input].into_iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            push_number(s, x);
        }
        self.push_tail(s, out, friction);
    }

    /// The columns of [`Pipeline::line`] after the echoed input (from its comma on), for a
    /// caller that wrote the echoed columns itself.
    pub fn push_tail(&self, s: &mut String, out: &Output, friction: Option<&str>) {
        push_estimates(s, &out.estimate);
        if let Some(f) = friction {
            s.push(',');
            s.push_str(f);
        }
        if self.pre.prep.policy == BadSamples::Restart {
            s.push_str(if out.restarted { ",1" } else { ",0" });
        }
    }

    /// Warnings raised since the last call.
    pub fn take_warnings(&mut self) -> Vec<String> {
        let mut w = self.pre.take_warnings();
        w.extend(self.switching_warning.take());
        w
    }

    /// The counts of missing estimates so far.
    pub fn missing(&self) -> Missing {
        self.missing
    }

    /// The preprocessing state.
    pub fn preprocessor(&self) -> &Preprocessor {
        &self.pre
    }

    /// When rows lack an estimate for another reason than the start-up (which every log has:
    /// the output's `ready` column says which rows): how many and why; `None` when only the
    /// start-up lacks them. Also when no row at all has one.
    pub fn missing_summary(&self) -> Option<String> {
        let m = self.missing;
        let expected = m.restarts == 0 && m.bad == 0 && m.other == 0;
        if m.missing == 0 || (expected && m.missing < m.rows) {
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

    fn build(&mut self, step: f64) -> Result<Box<dyn StateEstimator + Send>, PipelineError> {
        let mut options = self.options;
        if let EstimatorKind::FiniteMemory { window } = options.kind {
            if window.is_finite() {
                let n = window / step;
                let ms = if self.pre.prep.time_scale.is_none() && step >= MS_STEP {
                    let (unit, scale) = time_unit(step);
                    format!(
                        " (if the time is in {unit}: {})",
                        words::value(Opt::TimeScale, scale)
                    )
                } else {
                    String::new()
                };
                if n < 3.0 * (1.0 - 1e-9) {
                    let holds = (n + 1e-9).floor() as u64 + 1;
                    return Err(PipelineError::Window(format!(
                        "{}{} s holds {holds} sample(s) at this log's step {} s; it needs at least 4: use {} >= {}{ms}",
                        words::of(&self.pre.source_name),
                        words::value(Opt::Window, Num(window)),
                        Num(step),
                        words::name(Opt::Window),
                        round_digits(round_digits(3.0 * step, 12, f64::round), 6, f64::ceil)
                    )));
                }
                if n > 1e7 {
                    return Err(PipelineError::Window(format!(
                        "{}{} s holds more than 1e7 samples at this log's step {} s: use {} <= {}",
                        words::of(&self.pre.source_name),
                        words::value(Opt::Window, Num(window)),
                        Num(step),
                        words::name(Opt::Window),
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
        if let Some(c) = self.check.as_mut() {
            if p.voids_previous {
                c.void_last();
            }
            let max_gap = self.pre.max_gap().unwrap_or(f64::INFINITY);
            self.mismatch = self.mismatch.or(c.push(p.t, p.position, p.input, max_gap));
        }
        self.missing.rows += 1;
        if p.restart {
            self.missing.restarts += 1;
        }
        let held = match self.options.input_model {
            InputModel::Smooth => p.input,
            InputModel::ZeroOrderHold => self.prev_input.unwrap_or(p.input),
        };
        self.prev_input = (!p.bad).then_some(p.input);
        if let (Some(sw), false) = (self.switching.as_mut(), p.bad) {
            if let Some(w) = sw.push(p.input, &self.pre.source_name) {
                self.switching_warning = Some(w);
            }
        }
        let mut e = Estimate::NOT_READY;
        let mut given = None;
        let mut velocity_factor = None;
        if !p.bad {
            let sample = Sample::new(p.t, p.position, held);
            given = Some(sample);
            let needs_step = matches!(self.options.kind, EstimatorKind::FiniteMemory { window } if window.is_finite());
            if p.restart {
                self.pending.clear();
                self.ready_since_start = false;
            }
            if self.estimator.is_none() {
                match self.pre.step() {
                    Some(h) => self.estimator = Some(self.build(h)?),
                    None if !needs_step => self.estimator = Some(self.build(0.0)?),
                    None => {}
                }
                if let Some(est) = self.estimator.as_mut() {
                    // (What came before the nominal step was known, since the last restart.)
                    for s in self.pending.drain(..) {
                        est.update(s);
                    }
                }
            }
            match self.estimator.as_mut() {
                Some(est) => {
                    if p.restart {
                        est.reset();
                    }
                    e = est.update(sample);
                    if self.options.bounds && e.ready {
                        velocity_factor = est.bound_factors().map(|b| b.velocity);
                    }
                }
                // Before the nominal step is known: the good samples wait (a few rows).
                None => self.pending.push(sample),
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
            sample: given,
            velocity_factor,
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
    Pipeline::new(options, prep, source_name).run_log(log)
}

/// Write `estimate`'s output for a log run through `pipe` ([`run`]): the header, then one line
/// per row, with the `friction` column when given (one text per row).
pub fn write_rows(
    w: &mut dyn std::io::Write,
    pipe: &Pipeline,
    log: &Log,
    outputs: &[Output],
    friction: Option<&[String]>,
) -> std::io::Result<()> {
    write_rows_with(w, pipe, log, outputs, friction, None)
}

/// [`write_rows`] with one more column at the end of each line: its header and one text per
/// row (`velocity_std`, say).
pub fn write_rows_with(
    w: &mut dyn std::io::Write,
    pipe: &Pipeline,
    log: &Log,
    outputs: &[Output],
    friction: Option<&[String]>,
    extra: Option<(&str, &[String])>,
) -> std::io::Result<()> {
    let mut header = pipe.header(friction.is_some());
    if let Some((name, _)) = extra {
        header.push(',');
        header.push_str(name);
    }
    writeln!(w, "{header}")?;
    let mut line = String::with_capacity(128);
    for (k, o) in outputs.iter().enumerate() {
        let f = friction.map(|f| f[k].as_str());
        let (t, x, u) = (log.t[k], log.position[k], log.input[k]);
        line.clear();
        pipe.push_line(&mut line, t, x, u, o, f);
        if let Some((_, column)) = extra {
            line.push(',');
            line.push_str(&column[k]);
        }
        writeln!(w, "{line}")?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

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
            e.contains("wrap 6.28318530717958") && e.contains("line 65"),
            "{e}"
        );
    }
}
