//! The window that the log itself asks for (`--window auto`): each candidate window's
//! predicted velocity error, from the log alone, and the least of them.
//!
//! ## The predicted error
//! The window's estimate is linear in the positions, `v = k' y + m' u` ([`algobs`]'s
//! finite-memory docs), exact for every trajectory of the model. On a log it errs by two
//! shares:
//! - **noise**: white position noise of standard deviation `sigma` gives `sigma |k|`, where
//!   `|k|` is the window's Cramer-Rao factor on its own time stamps (`velocity_factor`);
//! - **mismatch**: what the model leaves out (the input's detail between samples, an error in
//!   `A` or `B`, a disturbance that changes inside the window, a friction switch the model
//!   misplaces) is a signal `m` in the positions that the estimate passes as `k' m`. Its size
//!   shows in the window's residual: `RSS/(n - 3) = sigma^2 + rho^2`, with `rho^2` the
//!   mismatch's power per sample after the fit. By Cauchy-Schwarz `|k' m| <= |k| |m|`, and
//!   `|m|^2 = n rho^2` for a mismatch that the fit does not absorb: so the mismatch's share
//!   is at most `|k| sqrt(n) rho`. (A mismatch is smooth over the window, so it is not
//!   averaged down by `1/sqrt(n)` as the noise is.)
//!
//! So the predicted mean square error of window `T` over the log is
//!
//! ```text
//! E(T) = mean_t |k_T(t)|^2 (sigma^2 + c n_T rho_T^2),      rho_T^2 = (mean_t r_T(t)^2 - sigma^2)+
//! ```
//!
//! with `r_T(t)` each window's residual standard deviation, `n_T` its samples, `sigma^2` the
//! least residual power over the windows (the shortest windows' residual is the noise: a
//! mismatch grows with the window), and `c` the share of the bound that a mismatch reaches
//! ([`MISMATCH_SHARE`]). The chosen window is the candidate of least `E`.

use crate::pipeline::Output;
use crate::run::EstimateOptions;
use algobs::finite_memory::{direction_of, window_fits};
use algobs::{FiniteMemoryConfig, ParamError, Sample};

/// The share of the Cauchy-Schwarz bound of the mismatch's error taken as its size.
pub const MISMATCH_SHARE: f64 = 1.0;
/// The samples at which each candidate window is fitted.
pub const EVAL_SAMPLES: usize = 300;

/// One candidate window and what the log predicts for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// The window (s).
    pub window: f64,
    /// The predicted velocity RMS error ([`window`](self) docs).
    pub predicted: f64,
    /// The noise's share of it (`sigma` times the RMS factor).
    pub noise: f64,
    /// The mean residual standard deviation of its windows.
    pub residual: f64,
    /// Its fits that had an estimate.
    pub fits: usize,
}

/// The candidates: `min` to `max` (s) by factors of `2^(1/4)`.
pub fn candidates(min: f64, max: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut w = min;
    while w <= max * (1.0 + 1e-9) {
        out.push(w);
        w *= 2f64.powf(0.25);
    }
    out
}

/// Each candidate window's prediction on the rows of a causal pass (`outputs`, the samples and
/// restarts of [`crate::pipeline::run`]), causal or centred; the noise estimate `sigma` with
/// them.
pub fn predict(
    outputs: &[Output],
    options: &EstimateOptions,
    windows: &[f64],
    centred: bool,
) -> Result<(Vec<Candidate>, f64), ParamError> {
    let segments = segments(outputs, options);
    // Each candidate's (factor^2, residual^2, samples) at its fits.
    let mut stats = Vec::with_capacity(windows.len());
    for &w in windows {
        let config = FiniteMemoryConfig::new(options.params, w, w / 4.0)
            .with_input_model(options.input_model)
            .with_coulomb(options.coulomb)
            .with_direction_threshold(options.direction_threshold);
        let (mut k2, mut r2, mut n, mut fits) = (0.0, 0.0, 0.0, 0usize);
        for (samples, directions, at) in &segments {
            for e in window_fits(&config, samples, directions, at, centred)?
                .into_iter()
                .flatten()
            {
                if e.velocity_factor.is_finite() && e.residual.is_finite() {
                    k2 += e.velocity_factor * e.velocity_factor;
                    r2 += e.residual * e.residual;
                    fits += 1;
                }
            }
            // (The samples a window of w holds, from the segment's mean step.)
            if samples.len() > 1 {
                let h = (samples[samples.len() - 1].t - samples[0].t) / (samples.len() - 1) as f64;
                n = w / h + 1.0;
            }
        }
        stats.push((w, k2, r2, n, fits));
    }
    let sigma2 = stats
        .iter()
        .filter(|s| s.4 > 0)
        .map(|s| s.2 / s.4 as f64)
        .fold(f64::INFINITY, f64::min);
    let out = stats
        .iter()
        .map(|&(window, k2, r2, n, fits)| {
            if fits == 0 {
                return Candidate {
                    window,
                    predicted: f64::INFINITY,
                    noise: f64::INFINITY,
                    residual: f64::NAN,
                    fits,
                };
            }
            let (k2, r2) = (k2 / fits as f64, r2 / fits as f64);
            let rho2 = (r2 - sigma2).max(0.0);
            Candidate {
                window,
                predicted: (k2 * (sigma2 + MISMATCH_SHARE * n * rho2)).sqrt(),
                noise: (k2 * sigma2).sqrt(),
                residual: r2.sqrt(),
                fits,
            }
        })
        .collect();
    Ok((out, sigma2.sqrt()))
}

/// The candidate of least predicted error (`None` when none has an estimate).
pub fn choose(candidates: &[Candidate]) -> Option<Candidate> {
    candidates
        .iter()
        .filter(|c| c.predicted.is_finite())
        .min_by(|a, b| a.predicted.total_cmp(&b.predicted))
        .copied()
}

type Segment = (Vec<Sample>, Vec<f64>, Vec<usize>);

/// The segments of the rows (split at restarts and bad rows, as the two-sided estimate's),
/// each with its samples, the causal pass's directions, and the samples to fit at (about
/// [`EVAL_SAMPLES`] over the log, spread evenly).
fn segments(outputs: &[Output], options: &EstimateOptions) -> Vec<Segment> {
    let good = outputs.iter().filter(|o| o.sample.is_some()).count().max(1);
    let every = good.div_ceil(EVAL_SAMPLES).max(1);
    let mut out = Vec::new();
    let mut start = 0;
    let mut count = 0usize;
    while start < outputs.len() {
        if outputs[start].sample.is_none() {
            start += 1;
            continue;
        }
        let mut end = start + 1;
        while end < outputs.len() && outputs[end].sample.is_some() && !outputs[end].restarted {
            end += 1;
        }
        let seg = &outputs[start..end];
        let samples: Vec<Sample> = seg.iter().map(|o| o.sample.expect("good rows")).collect();
        let directions = seg
            .iter()
            .map(|o| {
                if o.estimate.ready {
                    direction_of(o.estimate.velocity, options.direction_threshold)
                } else {
                    0.0
                }
            })
            .collect();
        let mut at = Vec::new();
        for k in 0..samples.len() {
            if count % every == 0 {
                at.push(k);
            }
            count += 1;
        }
        out.push((samples, directions, at));
        start = end;
    }
    out
}
