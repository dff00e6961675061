//! The preprocessing half of the pipeline: time base, units, unwrapping, the nominal step,
//! gaps and the heuristics' warnings ([`Preprocessor`]), row by row or over a whole log
//! ([`prepare`]).

// `!(x > y)` is meant: it is true for NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::read::{BadSamples, Log, Stamp};
use crate::words::{self, Opt};
use algobs::params::Num;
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
    /// known once the nominal step is, from the first [`STEP_INTERVALS`] intervals on, which
    /// are not judged as gaps by default (a long one among them is an uneven step).
    pub max_gap: Option<f64>,
    /// A nominal step (s, after the time scale) instead of the median of the first intervals
    /// (`--step`).
    pub step: Option<f64>,
    /// Bad samples and gaps: an error, or a restart.
    pub policy: BadSamples,
}

/// A preprocessing option out of range (the option, in the front end's words, and its value).
#[derive(Debug, thiserror::Error)]
pub enum PrepError {
    /// A scale, period or gap that must be positive.
    #[error("{}: must be a finite number > 0", words::value(*name, Num(*value)))]
    NotPositive {
        /// The option.
        name: Opt,
        /// Its value.
        value: f64,
    },
    /// A scale that must not be 0.
    #[error("{}: must be a finite number other than 0", words::value(*name, Num(*value)))]
    Zero {
        /// The option.
        name: Opt,
        /// Its value.
        value: f64,
    },
    /// A bad nominal step.
    #[error("{} must be a finite number of seconds > 0", words::value(Opt::Step, Num(*_0)))]
    Step(f64),
}

impl Prep {
    /// Check the options (the nominal step is checked by [`Prep::check_step`]).
    pub fn check(&self) -> Result<(), PrepError> {
        let positive = |name: Opt, v: Option<f64>| match v {
            Some(value) if !(value.is_finite() && value > 0.0) => {
                Err(PrepError::NotPositive { name, value })
            }
            _ => Ok(()),
        };
        let non_zero = |name: Opt, v: Option<f64>| match v {
            Some(value) if !(value.is_finite() && value != 0.0) => {
                Err(PrepError::Zero { name, value })
            }
            _ => Ok(()),
        };
        positive(Opt::TimeScale, self.time_scale)?;
        non_zero(Opt::PositionScale, self.position_scale)?;
        non_zero(Opt::InputScale, self.input_scale)?;
        positive(Opt::Wrap, self.wrap)?;
        positive(Opt::MaxGap, self.max_gap)
    }

    /// Check the nominal step, when given.
    pub fn check_step(&self) -> Result<(), PrepError> {
        match self.step {
            Some(h) if !(h.is_finite() && h > 0.0) => Err(PrepError::Step(h)),
            _ => Ok(()),
        }
    }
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
/// ... and larger than this fraction of the period it suggests, ...
pub const JUMP_FRACTION: f64 = 0.4;
/// ... and no larger than this many periods (a counter's jump is less than one).
pub const WRAP_SLACK: f64 = 1.05;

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

/// The unit a log's time seems to be in, from a step of `step` of it (at least [`MS_STEP`]),
/// and the time scale that makes it seconds: a motor's log steps by 10 us to 100 ms, so a
/// step under 100 reads as milliseconds, under 1e5 as microseconds, else as nanoseconds.
pub fn time_unit(step: f64) -> (&'static str, &'static str) {
    if step < 100.0 {
        ("milliseconds", "1e-3")
    } else if step < 1e5 {
        ("microseconds", "1e-6")
    } else {
        ("nanoseconds", "1e-9")
    }
}

/// The nominal step from measured intervals: the median of the first [`STEP_INTERVALS`],
/// rounded to 4 significant digits (it sizes the finite-memory observer's first buffers and
/// its uniform fast path, and checks the window, so a jittered or rounded interval gives the
/// same value as the grid's step, and one odd interval among them, a logger's first sample
/// early or two samples at once, does not count).
pub fn nominal_step(intervals: &[f64]) -> f64 {
    let mut v: Vec<f64> = intervals.to_vec();
    v.sort_by(f64::total_cmp);
    round_digits(v[v.len() / 2], 4, f64::round)
}

/// The intervals whose median is the nominal step ([`nominal_step`]).
pub const STEP_INTERVALS: usize = 3;

/// `x` to `digits` significant digits with `rule` (round, ceil, floor); `x` when not finite
/// and positive.
pub(super) fn round_digits(x: f64, digits: i32, rule: fn(f64) -> f64) -> f64 {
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
    #[error("{}: a gap in time: the step before this row is {} s, more than {} s; use {} to restart the estimators there, or a larger {} to take it as an uneven step", words::at(source_name, *line), Num(*step), words::value(Opt::MaxGap, Num(*max_gap)), words::choice(Opt::OnBadSample, "restart"), words::name(Opt::MaxGap))]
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
    /// A jump of the position far beyond the motion so far, larger than any counter's period
    /// (so no wrap).
    #[error("{}: the position jumps by {} in one step, where the largest step so far was {}: larger than the period of any counter (2^32 at most), so not a wrap: check the position column", words::at(source_name, *line), Num(*jump), Num(*largest))]
    Jump {
        /// The log.
        source_name: String,
        /// The row.
        line: u64,
        /// The jump (log's unit).
        jump: f64,
        /// The largest step before it.
        largest: f64,
    },
    /// A jump of the position that looks like a wrapping counter.
    #[error("{}: the position jumps by {} in one step, where the largest step so far was {}: it looks like a counter that wraps; use {} (period {name}) to unwrap it, or check the position column", words::at(source_name, *line), Num(*jump), Num(*largest), words::value(Opt::Wrap, period))]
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
    /// The row before was a time stamp glitched forward (taken as a gap when it came, it is
    /// followed by a row whose time is later than the one before it): it is a bad row after
    /// all ([`BadSamples::Restart`]).
    pub voids_previous: bool,
}

/// The causal preprocessing: time base, scales, unwrapping, nominal step, gaps, heuristics.
#[derive(Clone, Debug)]
pub struct Preprocessor {
    pub(super) prep: Prep,
    pub(super) source_name: String,
    /// The window, when finite (sets the default maximum gap).
    window: Option<f64>,
    t0: Option<Stamp>,
    last_t: Option<f64>,
    /// The time before the latest row when that row came after a gap (a glitch it may be).
    before_gap: Option<f64>,
    step: Option<f64>,
    /// The first intervals (no gap), until the nominal step is known.
    intervals: Vec<f64>,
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
            before_gap: None,
            step: prep.step,
            intervals: Vec::with_capacity(STEP_INTERVALS),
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

    /// The maximum gap (s), once known: given, or from the nominal step (the first
    /// [`STEP_INTERVALS`] intervals, which set it, are not gaps by default).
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
            "{}{} bad sample(s) and {} gap(s); the estimators restart at {} place(s) ({} {}{more})",
            words::of(&self.source_name),
            self.bad,
            self.gaps,
            self.restarts,
            words::rows(&self.source_name),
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
        let mut voids_previous = false;
        if let (Some(prev), BadSamples::Restart) = (self.last_t, self.prep.policy) {
            if !(t > prev) {
                match self.before_gap {
                    // The row before jumped ahead, and this one carries on from before it.
                    Some(before) if t > before => {
                        voids_previous = true;
                        self.last_t = Some(before);
                        self.gaps -= 1;
                        self.bad += 1;
                        self.before_gap = None;
                    }
                    // A time that does not increase: a bad row, skipped.
                    _ => return Ok(self.bad_row(prev)),
                }
            }
        }
        self.before_gap = None;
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
            if gap {
                self.before_gap = Some(prev);
            } else if self.step.is_none() {
                self.intervals.push(dt);
                if self.intervals.len() == STEP_INTERVALS {
                    self.step = Some(nominal_step(&self.intervals));
                }
            }
        }
        self.last_t = Some(t);
        if self.prep.time_scale.is_none()
            && self.rows == MS_ROWS
            && self.min_step >= MS_STEP
            && self.min_step.is_finite()
        {
            let (unit, scale) = time_unit(self.min_step);
            self.warnings.push(format!(
                "{}every step of the first {MS_ROWS} rows is at least {MS_STEP} (the smallest is {}): the time looks like {unit}: use {}",
                words::of(&self.source_name),
                Num(self.min_step),
                words::value(Opt::TimeScale, scale)
            ));
        }
        let restart = gap || voids_previous || (self.prev_bad && !bad);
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
                voids_previous,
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
                // The likely period (its logarithms) only for a jump far over the motion so far.
                let likely = || {
                    PERIODS
                        .iter()
                        .copied()
                        .min_by(|a, b| (jump / a.0).ln().abs().total_cmp(&(jump / b.0).ln().abs()))
                        .expect("periods")
                };
                if jump > JUMP_FACTOR * self.largest && jump > JUMP_FRACTION * likely().0 {
                    let (period, name) = likely();
                    // (A counter's jump is less than its period.)
                    if jump > WRAP_SLACK * period {
                        return Err(PipelineError::Jump {
                            source_name: self.source_name.clone(),
                            line,
                            jump: d,
                            largest: self.largest,
                        });
                    }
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
                "{}the first {INTEGER_ROWS} positions are all integers: if they are encoder counts, give {} (the model's unit per count, e.g. {} = 2 pi/4096 rad for a 4096-count encoder); the estimates are in the unit of the position times the scale",
                words::of(&self.source_name),
                words::name(Opt::PositionScale),
                words::value(Opt::PositionScale, "0.0015339807878856412")
            ));
        }
        Ok(Prepared {
            t,
            position: unwrapped * self.prep.position_scale.unwrap_or(1.0),
            input: input * self.prep.input_scale.unwrap_or(1.0),
            bad,
            gap,
            restart,
            voids_previous,
        })
    }

    /// A row whose time does not increase, under [`BadSamples::Restart`]: a bad row at the
    /// time of the row before (`prev`), which stays the latest time; the estimators restart at
    /// the next good row.
    fn bad_row(&mut self, prev: f64) -> Prepared {
        self.bad += 1;
        self.prev_bad = true;
        self.before_gap = None;
        Prepared {
            t: prev,
            position: f64::NAN,
            input: f64::NAN,
            bad: true,
            gap: false,
            restart: false,
            voids_previous: false,
        }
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
        if p.voids_previous {
            // (The row before is bad after all, at the time of the one before it.)
            let j = out.len() - 1;
            out.position[j] = f64::NAN;
            out.input[j] = f64::NAN;
            out.t[j] = if j > 0 { out.t[j - 1] } else { 0.0 };
        }
        out.t.push(p.t);
        out.position.push(p.position);
        out.input.push(p.input);
        out.line.push(log.line[k]);
    }
    let max_gap = pre.max_gap().unwrap_or(f64::INFINITY);
    Ok((out, max_gap, pre.take_warnings()))
}
