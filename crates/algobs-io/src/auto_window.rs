//! The window chosen from the log (`--window auto`): the finite-memory window whose own
//! predicted velocity error is least.
//!
//! ## The predicted error
//! For a window `T` the estimate at a row is a least-squares fit on the samples of its window
//! (causal: the span `T` before it; two-sided: `T/2` either side), unbiased where the model
//! holds, with the velocity's standard deviation `sigma f_i(T)` (`f_i` the Cramer-Rao factor of
//! that window on its own time stamps, [`algobs::finite_memory::TwoSidedEstimate::velocity_factor`]
//! and [`crate::pipeline::Output::velocity_factor`], `sigma` the position noise). Neither the
//! noise nor the model's error over the window is known; both show in the window's residual:
//! `r_i(T)^2 = RSS/(n - 3)` estimates `sigma^2` plus the mean square of what the model leaves
//! unexplained on that window (unmodelled input detail, parameter error, a disturbance that
//! changes, a reversal placed wrongly), which grows with `T` where the model fails. The
//! predicted error of a window is
//!
//! ```text
//! E(T)^2 = mean_i ( f_i(T) r_i(T) )^2        (over the rows with an estimate)
//! ```
//!
//! the mean square of the velocity's standard deviation that `--std` reports, with the
//! residual as the noise. Where the model holds, `r_i` stays at `sigma` and `E` falls with
//! `T` (as `T^-3/2` for short windows), so the longest window that keeps its residual at the
//! noise wins; where the model's error over longer windows lifts the residual faster than the
//! factor falls, a shorter one wins. For the causal estimate `f_i` is the causal window's
//! factor and `r_i` the two-sided window's residual at the same row and `T` (the same samples'
//! fit, centred: it describes how well the model explains a span `T` there).
//!
//! What this does not see: a misfit smaller than the noise that still moves the velocity
//! (its effect on the velocity can be up to `sqrt(n)` times its share in the residual): the
//! predicted error weighs the model's error as if it were noise, so it can prefer a window
//! longer than the truth's best where the model is slightly wrong.
//!
//! ## The candidates
//! Windows on a geometric grid, ratio `2^(1/4)`, from 20 nominal steps (at least 0.02 s
//! when the log allows it) up to the log's span (at most [`MAX_AUTO_WINDOW`]); each is a
//! full estimate of the log (the causal one twice: its factors, and the two-sided residuals),
//! so `auto` costs about 25 to 45 estimates of the log, fewer where the search stops early:
//! once four candidates in a row predict a larger error than the best so far (past a minimum
//! the longer windows are dearer, `O(N T)` each for the two-sided form, and rarely better).
//! One window serves the whole log (the window does not vary along it).

use crate::pipeline::{Pipeline, PipelineError, Prep};
use crate::read::Log;
use crate::run::{EstimateOptions, EstimatorKind};
use crate::two_sided;
use algobs::ParamError;

/// The longest window `auto` tries (s).
pub const MAX_AUTO_WINDOW: f64 = 10.0;

/// The grid's ratio between neighbouring windows.
const RATIO: f64 = 1.189_207_115_002_721; // 2^(1/4)

/// The window `auto` chose and what it weighed.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowChoice {
    /// The chosen window (s).
    pub window: f64,
    /// Its predicted velocity error `E(T)` (the position's unit per second).
    pub predicted: f64,
    /// Every candidate: its window (s) and predicted error (NaN: no estimate at all).
    pub candidates: Vec<(f64, f64)>,
}

/// Why no window could be chosen.
#[derive(Debug, thiserror::Error)]
pub enum AutoError {
    /// The log is too short for any candidate.
    #[error("the log ({span} s, {rows} rows) is too short to choose a window: it needs at least 20 steps")]
    TooShort {
        /// The log's span (s).
        span: f64,
        /// Its rows.
        rows: usize,
    },
    /// No candidate gave an estimate.
    #[error("no candidate window gave an estimate")]
    NoEstimate,
    /// A run failed.
    #[error(transparent)]
    Pipeline(#[from] PipelineError),
    /// The two-sided pass failed.
    #[error("{0}")]
    Params(#[from] ParamError),
}

/// The candidate windows for a log of `span` seconds and `rows` rows (see the module docs).
pub fn candidates(span: f64, rows: usize) -> Vec<f64> {
    if span.is_nan() || span <= 0.0 || rows < 21 {
        return Vec::new();
    }
    let step = span / (rows - 1) as f64;
    let top = span.min(MAX_AUTO_WINDOW);
    let mut w = (20.0 * step).max(0.02f64.min(top));
    let mut out = Vec::new();
    while w <= top * (1.0 + 1e-9) {
        out.push(w);
        w *= RATIO;
    }
    out
}

/// Choose the window for `options` (a finite-memory estimate; its window is replaced) on
/// `log`, causal or `two_sided` (see the module docs). `progress` is told each candidate
/// as it is done (its index and the count).
pub fn choose(
    log: &Log,
    prep: Prep,
    name: &str,
    options: &EstimateOptions,
    two_sided: bool,
    progress: &mut dyn FnMut(usize, usize),
) -> Result<WindowChoice, AutoError> {
    let rows = log.len();
    let span = if rows > 1 {
        log.stamp(rows - 1).since(&log.stamp(0)) * prep.time_scale.unwrap_or(1.0)
    } else {
        0.0
    };
    let grid = candidates(span, rows);
    if grid.is_empty() {
        return Err(AutoError::TooShort { span, rows });
    }
    let mut scored: Vec<(f64, f64)> = Vec::with_capacity(grid.len());
    for (i, &w) in grid.iter().enumerate() {
        if worse_since_best(&scored) >= GIVE_UP {
            break;
        }
        let mut opts = *options;
        opts.kind = EstimatorKind::FiniteMemory { window: w };
        opts.bounds = false;
        let (mut outputs, _) = Pipeline::new(opts, prep, name).run_log(log)?;
        let centred = two_sided::apply(&mut outputs, &opts)?;
        let factors: Vec<Option<f64>> = if two_sided {
            centred
                .iter()
                .map(|e| e.map(|e| e.velocity_factor))
                .collect()
        } else {
            opts.bounds = true;
            let (causal, _) = Pipeline::new(opts, prep, name).run_log(log)?;
            causal.iter().map(|o| o.velocity_factor).collect()
        };
        scored.push((w, predicted_error(&factors, &centred)));
        progress(i + 1, grid.len());
    }
    let best = scored
        .iter()
        .filter(|(_, e)| e.is_finite())
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .copied()
        .ok_or(AutoError::NoEstimate)?;
    Ok(WindowChoice {
        window: best.0,
        predicted: best.1,
        candidates: scored,
    })
}

/// The search stops once this many candidates in a row are worse than the best so far.
const GIVE_UP: usize = 4;

/// How many of the latest candidates came after the best one (with a finite error).
fn worse_since_best(scored: &[(f64, f64)]) -> usize {
    let best = scored
        .iter()
        .enumerate()
        .filter(|(_, (_, e))| e.is_finite())
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
        .map(|(i, _)| i);
    best.map_or(0, |i| scored.len() - 1 - i)
}

/// `E(T)` of the module docs: the root mean square of `factor_i residual_i` over the rows
/// that have both (NaN where none has).
pub fn predicted_error(
    factors: &[Option<f64>],
    centred: &[Option<algobs::finite_memory::TwoSidedEstimate>],
) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (f, e) in factors.iter().zip(centred) {
        if let (Some(f), Some(e)) = (f, e) {
            let s = f * e.residual;
            if s.is_finite() {
                sum += s * s;
                n += 1;
            }
        }
    }
    if n == 0 {
        f64::NAN
    } else {
        (sum / n as f64).sqrt()
    }
}

#[cfg(test)]
#[path = "auto_window_tests.rs"]
mod tests;
