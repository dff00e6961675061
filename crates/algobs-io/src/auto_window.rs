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
//! factor falls, a shorter one wins.
//!
//! ## The causal window
//! The causal estimate has errors of its own that no residual shows: the friction switch's
//! direction comes from the previous estimate (a sample late at each reversal, an error that
//! stays in the window for `T`), and at a window's end the model's input detail weighs most.
//! So the causal window is chosen against the two-sided estimate at its own chosen window
//! `T_2`, `v2_i`, a reference several times more accurate (centred: a quarter of the standard
//! deviation for the same span, its directions refined, its reversals placed inside their
//! steps):
//!
//! ```text
//! E_c(T)^2 = mean_i (v_i(T) - v2_i)^2        (over the rows where both exist)
//! ```
//!
//! For errors `e_c` of the causal and `e_2` of the reference, `E[(e_c - e_2)^2] = E[e_c^2] +
//! E[e_2^2] - 2 E[e_c e_2]`, within `(1 +- sqrt(E[e_2^2]/E[e_c^2]))^2` of the causal mean
//! square error, noise and bias alike; only what both share (a wrong model over both spans)
//! is not seen, and that lifts the two-sided residual above.
//!
//! What this does not see: a misfit smaller than the noise that still moves the velocity
//! (its effect on the velocity can be up to `sqrt(n)` times its share in the residual): the
//! predicted error weighs the model's error as if it were noise, so it can prefer a window
//! longer than the truth's best where the model is slightly wrong.
//!
//! ## The candidates
//! Windows on a geometric grid, ratio `2^(1/4)`, from 20 nominal steps (at least 0.02 s
//! when the log allows it) up to the log's span (at most [`MAX_AUTO_WINDOW`] and
//! [`MAX_AUTO_STEPS`] steps, and at most [`BUDGET`] samples summed over a two-sided pass
//! over the whole log: the two-sided estimate re-sums each row's window, `O(N T)`, so a
//! longer log gets shorter candidates, 0.42 s at 1 kHz for 600000 rows; `--window` gives any
//! other); a log of more than [`EXCERPT_ROWS`] rows is judged on its middle ones (a minute at
//! 1 kHz; the whole log then runs once at the window chosen). Each is a
//! full estimate of the log
//! so `auto` costs about 25 to 45 estimates of the log (the causal choice: the two-sided
//! search, then one causal run per candidate), fewer where the search stops early:
//! once four candidates in a row predict a larger error than the best so far (past a minimum
//! the longer windows are dearer, `O(N T)` each for the two-sided form, and rarely better).
//! One window serves the whole log (the window does not vary along it).

use crate::pipeline::{Pipeline, PipelineError, Prep};
use crate::read::Log;
use crate::run::{EstimateOptions, EstimatorKind};
use crate::two_sided;
use algobs::ParamError;

/// The longest window `auto` tries (s), and in steps of the log.
pub const MAX_AUTO_WINDOW: f64 = 10.0;
/// See [`MAX_AUTO_WINDOW`].
pub const MAX_AUTO_STEPS: f64 = 8192.0;
/// The most rows the search runs on: a longer log is judged on its middle ones.
pub const EXCERPT_ROWS: usize = 60_000;
/// The most samples, summed over the rows' windows, that `auto` lets one two-sided pass over
/// the whole log re-sum (a pass costs about 20 ns a sample each way: some 10 s per pass).
pub const BUDGET: f64 = 2.5e8;

/// The grid's ratio between neighbouring windows.
const RATIO: f64 = 1.189_207_115_002_721; // 2^(1/4)

/// The window `auto` chose and what it weighed.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowChoice {
    /// The chosen window (s).
    pub window: f64,
    /// Its predicted velocity error, `E(T)` or `E_c(T)` (the position's unit per second).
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

/// The rows of a longer log that the search looks at: its middle [`EXCERPT_ROWS`].
pub fn excerpt(rows: usize) -> Option<std::ops::Range<usize>> {
    (rows > EXCERPT_ROWS).then(|| {
        let start = (rows - EXCERPT_ROWS) / 2;
        start..start + EXCERPT_ROWS
    })
}

/// The candidate windows for a log of `span` seconds and `rows` rows (see the module docs).
pub fn candidates(span: f64, rows: usize) -> Vec<f64> {
    candidates_within(span, rows, rows)
}

/// [`candidates`] for a search on `rows` rows of a log of `full_rows` rows: at most
/// [`BUDGET`]` / full_rows` steps (the two-sided pass over the whole log re-sums each row's
/// window).
pub fn candidates_within(span: f64, rows: usize, full_rows: usize) -> Vec<f64> {
    if span.is_nan() || span <= 0.0 || rows < 21 {
        return Vec::new();
    }
    let step = span / (rows - 1) as f64;
    let steps = MAX_AUTO_STEPS.min(BUDGET / full_rows.max(1) as f64);
    let top = span.min(MAX_AUTO_WINDOW).min(steps * step);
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
    // A long log is judged on its middle rows, with windows whose two-sided pass over all
    // of it stays within the budget.
    let full_rows = log.len();
    let part;
    let log = match excerpt(log.len()) {
        Some(r) => {
            part = log.slice(r);
            &part
        }
        None => log,
    };
    let rows = log.len();
    let span = if rows > 1 {
        log.stamp(rows - 1).since(&log.stamp(0)) * prep.time_scale.unwrap_or(1.0)
    } else {
        0.0
    };
    let grid = candidates_within(span, rows, full_rows);
    if grid.is_empty() {
        return Err(AutoError::TooShort { span, rows });
    }
    // The two-sided search, and its estimate at its choice (the causal search's reference).
    let mut reference: Vec<Option<f64>> = Vec::new();
    let two = search(
        &grid,
        progress,
        |w| {
            let opts = with_window(options, w);
            let (mut outputs, _) = Pipeline::new(opts, prep, name).run_log(log)?;
            let centred = two_sided::apply(&mut outputs, &opts)?;
            let factors: Vec<Option<f64>> = centred
                .iter()
                .map(|e| e.map(|e| e.velocity_factor))
                .collect();
            Ok((predicted_error(&factors, &centred), centred))
        },
        |centred| {
            reference = centred.iter().map(|e| e.map(|e| e.velocity)).collect();
        },
    )?;
    if two_sided {
        return Ok(two);
    }
    search(
        &grid,
        progress,
        |w| {
            let (outputs, _) = Pipeline::new(with_window(options, w), prep, name).run_log(log)?;
            let causal: Vec<Option<f64>> = outputs
                .iter()
                .map(|o| o.estimate.ready.then_some(o.estimate.velocity))
                .collect();
            Ok((rms_difference(&causal, &reference), ()))
        },
        |_| {},
    )
}

/// `options` with the finite-memory window `w`.
fn with_window(options: &EstimateOptions, w: f64) -> EstimateOptions {
    let mut opts = *options;
    opts.kind = EstimatorKind::FiniteMemory { window: w };
    opts.bounds = false;
    opts
}

/// Score the candidates in order (`score`: the predicted error and what the best one's run
/// left, given to `keep` for the chosen one), stopping [`GIVE_UP`] past the best.
fn search<T>(
    grid: &[f64],
    progress: &mut dyn FnMut(usize, usize),
    mut score: impl FnMut(f64) -> Result<(f64, T), AutoError>,
    keep: impl FnOnce(&T),
) -> Result<WindowChoice, AutoError> {
    let mut scored: Vec<(f64, f64)> = Vec::with_capacity(grid.len());
    let mut best: Option<(f64, f64, T)> = None;
    for (i, &w) in grid.iter().enumerate() {
        if worse_since_best(&scored) >= GIVE_UP {
            break;
        }
        let (e, run) = score(w)?;
        scored.push((w, e));
        if e.is_finite() && best.as_ref().is_none_or(|b| e < b.1) {
            best = Some((w, e, run));
        }
        progress(i + 1, grid.len());
    }
    let (window, predicted, run) = best.ok_or(AutoError::NoEstimate)?;
    keep(&run);
    Ok(WindowChoice {
        window,
        predicted,
        candidates: scored,
    })
}

/// The root mean square of `a_i - b_i` over the rows that have both (NaN where none has).
pub fn rms_difference(a: &[Option<f64>], b: &[Option<f64>]) -> f64 {
    rms(a.iter().zip(b).map(|(x, y)| Some((*x)? - (*y)?)))
}

/// The root mean square of the finite values among `xs` (NaN where there are none).
fn rms(xs: impl Iterator<Item = Option<f64>>) -> f64 {
    let (sum, n) = xs
        .flatten()
        .filter(|x| x.is_finite())
        .fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        (sum / n as f64).sqrt()
    }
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
    rms(factors
        .iter()
        .zip(centred)
        .map(|(f, e)| Some((*f)? * (*e)?.residual)))
}

#[cfg(test)]
#[path = "auto_window_tests.rs"]
mod tests;
