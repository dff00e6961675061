//! Does the log contradict the model it was given? An identification on the log's first
//! seconds ([`crate::identify`], the modulating functions: independent of the estimator and of
//! any initial state) set against the given `A` and `B`.
//!
//! The model `theta'' + B theta' + Gamma = A V` ties the log's units to the model's: a
//! position logged in degrees where `A` is per radian multiplies the identified `A` by
//! `180/pi` (and leaves `B`, a rate, alone); an input logged with the other sign flips `A`'s
//! sign; an input on another scale (a current for a voltage, counts for volts) scales `A`. So
//! the identified `A` over the given one says which it is, where the identification is sure
//! of itself: `A` more than 3 standard deviations from 0 and a fit that explains most of the
//! log (relative residual under 0.5). Where the log carries too little (a constant input, a
//! motor at rest, a log under [`MIN_SPAN`]) nothing is said. Each verdict is a
//! [`Mismatch`]; the front ends word it with their options.

// `!(x > y)` is meant: it is true for NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::identify::{identify, IdentifyOptions};
use crate::read::Log;
use algobs::InputModel;
use std::cmp::Ordering::{Greater, Less};

/// The seconds of log the check identifies on (the same in a stream and a file).
pub const CHECK_SPAN: f64 = 10.0;
/// At most this many rows of them.
pub const CHECK_ROWS: usize = 200_000;
/// A log shorter than this is not checked.
pub const MIN_SPAN: f64 = 1.5;
/// A ratio of the identified `A` (or `B`) to the given one outside `[1/FACTOR, FACTOR]` is a
/// mismatch.
pub const FACTOR: f64 = 2.0;

/// How the log contradicts the model (the identified values and the given ones).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mismatch {
    /// The identified `A` has the other sign: the input acts the other way.
    InputSign {
        /// Identified `A`.
        a: f64,
        /// The given `A`.
        given: f64,
    },
    /// The identified `A` is the given one times `180/pi` (`degrees`: the position is in
    /// degrees, the model per radian) or over it (the other way round).
    Degrees {
        /// Identified `A`.
        a: f64,
        /// The given `A`.
        given: f64,
        /// Whether the position looks like degrees (else the model like degrees).
        degrees: bool,
    },
    /// The identified `A` is off by more than [`FACTOR`]: a scale of the position or the
    /// input, or another motor.
    Scale {
        /// Identified `A`.
        a: f64,
        /// The given `A`.
        given: f64,
    },
    /// The identified `B` is off by more than [`FACTOR`] (`A` agrees): another motor.
    Viscous {
        /// Identified `B`.
        b: f64,
        /// The given `B`.
        given: f64,
    },
}

/// The check's state: the first seconds of the prepared log, then its verdict.
#[derive(Clone, Debug)]
pub struct ModelCheck {
    a: f64,
    b: f64,
    opts: IdentifyOptions,
    log: Log,
    done: bool,
    /// The span the verdict came from (s).
    span: f64,
    /// Whether the verdict's work is left to the caller ([`ModelCheck::defer`]), and that work.
    defer: bool,
    deferred: Option<Judgement>,
}

/// The work of a verdict, an identification on the log's first seconds, to do apart
/// ([`ModelCheck::defer`]): [`Judgement::verdict`] is what [`ModelCheck::push`] or
/// [`ModelCheck::finish`] would have returned.
#[derive(Clone, Debug)]
pub struct Judgement {
    a: f64,
    b: f64,
    opts: IdentifyOptions,
    log: Log,
}

impl ModelCheck {
    /// A check of the model `(a, b)`, the input acting as `input_model`, gaps over `max_gap`.
    pub fn new(a: f64, b: f64, input_model: InputModel) -> Self {
        Self {
            a,
            b,
            opts: IdentifyOptions {
                input_model,
                ..IdentifyOptions::default()
            },
            log: Log::default(),
            done: false,
            span: 0.0,
            defer: false,
            deferred: None,
        }
    }

    /// Leave the verdict's work to the caller: [`ModelCheck::push`] and [`ModelCheck::finish`]
    /// then return `None` where they would judge, and [`ModelCheck::take_deferred`] gives the
    /// work (to run on another thread beside the rows that follow).
    pub fn defer(&mut self) {
        self.defer = true;
    }

    /// The verdict's work left by [`ModelCheck::defer`], once.
    pub fn take_deferred(&mut self) -> Option<Judgement> {
        self.deferred.take()
    }

    /// The seconds of log the verdict came from.
    pub fn span(&self) -> f64 {
        self.span
    }

    /// Take a prepared row (seconds since the first row, position and input in the model's
    /// units, NaN for a bad row); at [`CHECK_SPAN`] (or [`CHECK_ROWS`]) the verdict, once.
    pub fn push(&mut self, t: f64, position: f64, input: f64, max_gap: f64) -> Option<Mismatch> {
        if self.done {
            return None;
        }
        if self
            .log
            .t
            .last()
            .is_some_and(|&last| t.partial_cmp(&last) != Some(Greater))
        {
            // (A bad row at the time of the one before: left out.)
            return None;
        }
        self.log.t.push(t);
        self.log.position.push(position);
        self.log.input.push(input);
        self.log.line.push(self.log.line.len() as u64);
        self.opts.max_gap = max_gap;
        if t - self.log.t[0] >= CHECK_SPAN || self.log.len() >= CHECK_ROWS {
            return self.finish();
        }
        None
    }

    /// The row before was bad after all ([`super::Prepared::voids_previous`]): leave it out.
    pub fn void_last(&mut self) {
        if !self.done && !self.log.is_empty() {
            let last = self.log.len() - 1;
            self.log.t.truncate(last);
            self.log.position.truncate(last);
            self.log.input.truncate(last);
            self.log.line.truncate(last);
        }
    }

    /// The verdict on what was seen (at the end of a log shorter than [`CHECK_SPAN`]), once.
    pub fn finish(&mut self) -> Option<Mismatch> {
        if self.done {
            return None;
        }
        self.done = true;
        let log = std::mem::take(&mut self.log);
        let span = match (log.t.first(), log.t.last()) {
            (Some(a), Some(b)) => b - a,
            _ => return None,
        };
        self.span = span;
        if span < MIN_SPAN {
            return None;
        }
        // Windows for at least 10 equations.
        self.opts.window = (span / 10.0).min(IdentifyOptions::default().window);
        let judgement = Judgement {
            a: self.a,
            b: self.b,
            opts: self.opts,
            log,
        };
        if self.defer {
            self.deferred = Some(judgement);
            return None;
        }
        judgement.verdict()
    }
}

impl Judgement {
    /// The verdict: how the log contradicts the model, if it does.
    pub fn verdict(self) -> Option<Mismatch> {
        let Judgement { a, b, opts, log } = self;
        let id = identify(&log, &opts).ok()?;
        let sure = |x: f64, s: f64| x.is_finite() && s.is_finite() && x.abs() > 3.0 * s;
        if !sure(id.a, id.std.a) || id.relative_residual.partial_cmp(&0.5) != Some(Less) {
            return None;
        }
        let r = id.a / a;
        let near = |x: f64, y: f64| (x / y - 1.0).abs() < 0.05;
        let deg = 180.0 / std::f64::consts::PI;
        let (a, given) = (id.a, a);
        if r < 0.0 {
            return Some(Mismatch::InputSign { a, given });
        }
        if near(r, deg) || near(r, 1.0 / deg) {
            let degrees = r > 1.0;
            return Some(Mismatch::Degrees { a, given, degrees });
        }
        if !(1.0 / FACTOR..=FACTOR).contains(&r) {
            return Some(Mismatch::Scale { a, given });
        }
        let rb = id.b / b;
        if b > 0.0 && sure(id.b, id.std.b) && !(1.0 / FACTOR..=FACTOR).contains(&rb) {
            return Some(Mismatch::Viscous { b: id.b, given: b });
        }
        None
    }
}
