//! The batch form of the finite-memory observer ([`algobs::FiniteMemoryObserver::batch`]) for
//! `algobs.estimate`, where the log allows it: a uniform grid at the nominal step, no
//! friction-switch model, every value finite, no gap, no wrap, no jump that could look like a
//! wrapping counter. It agrees with the per-sample path (the CLI's) to rounding (about
//! 1e-10; the tests hold it to the CLI's numbers to 1e-9) and is several times faster; any
//! other log takes the per-sample path.
//!
//! The log's first rows go through the real pipeline first, so the warnings, the checks of the
//! window against the step and the first estimates are the CLI's; the batch result must agree
//! with them there (readiness exactly, values to 1e-7 relative), else the per-sample path
//! serves the whole log.

use crate::{warnings_of, Out, ARRAYS, NAMES};
use algobs::{FiniteMemoryConfig, FiniteMemoryObserver, InputModel};
use algobs_io::pipeline::columns::run_columns;
use algobs_io::pipeline::file::FileError;
use algobs_io::pipeline::{Output, Prep};
use algobs_io::read::columns::stamp_as_read;
use algobs_io::run::{EstimateOptions, EstimatorKind, WindowTooLong};

/// The largest position step (log's unit) that can never look like a wrapping counter: the
/// wrap check needs a jump over 0.4 of the smallest likely period, 2 pi.
const NO_WRAP_STEP: f64 = 2.5;

/// `None` when the log needs the per-sample path; else its results (or the pipeline's error on
/// its first rows).
pub(crate) fn estimate(
    t: &[f64],
    x: &[f64],
    u: &[f64],
    options: &EstimateOptions,
    prep: Prep,
    r: &mut Out<'_>,
) -> Option<Result<Vec<String>, FileError>> {
    let n = t.len();
    let EstimatorKind::FiniteMemory { window } = options.kind else {
        return None;
    };
    if !window.is_finite() || options.coulomb != 0.0 || prep.wrap.is_some() || prep.step.is_some() {
        return None;
    }
    if n < 16 || x.len() != n || u.len() != n {
        return None;
    }
    // (The times and positions are checked by the grid's test below: NaN fails it.)
    if !u.iter().fold(true, |ok, v| ok & v.is_finite()) {
        return None;
    }
    let ts = prep.time_scale.unwrap_or(1.0);
    let span = stamp_as_read(t[n - 1]).since(&stamp_as_read(t[0])) * ts;
    if let Err(e) = WindowTooLong::check(window, span, false) {
        return Some(Err(e.into()));
    }
    // The first rows through the pipeline: warnings, the window's checks, the nominal step.
    let h0 = (t[1] - t[0]) * ts;
    if h0.is_nan() || h0 <= 0.0 {
        return None;
    }
    let head = n.min(((window / h0) as usize).saturating_add(64).max(256));
    let mut first: Vec<Output> = Vec::with_capacity(head);
    let mut each = |o: &Output| first.push(*o);
    let (th, xh, uh) = (&t[..head], &x[..head], &u[..head]);
    let mut pipe = match run_columns(
        th, xh, uh, NAMES, 0, *options, prep, None, ARRAYS, &mut each,
    ) {
        Ok(p) => p,
        Err(e) => return Some(Err(e)),
    };
    let h = pipe.preprocessor().step()?;
    // A uniform grid at the nominal step (to the stamps' rounding and 1e-9 of the step).
    let max_gap = prep.max_gap.unwrap_or(f64::INFINITY);
    if h > max_gap {
        return None;
    }
    // The stamps' rounding: a few ulps of the largest |t| (t is monotone: an end).
    let tol = 1e-9 * h + 8.0 * f64::EPSILON * t[0].abs().max(t[n - 1].abs()) * ts;
    let uniform = t.windows(2).zip(x.windows(2)).fold(true, |ok, (t, x)| {
        ok & (((t[1] - t[0]) * ts - h).abs() <= tol) & ((x[1] - x[0]).abs() <= NO_WRAP_STEP)
    });
    if !uniform {
        return None;
    }
    // The observer the pipeline builds (`Pipeline::build`), and its batch form.
    let step = h.min(window / 3.0);
    let config = FiniteMemoryConfig::new(options.params, window, step)
        .with_input_model(options.input_model)
        .with_coulomb(0.0)
        .with_direction_threshold(options.direction_threshold);
    let observer = FiniteMemoryObserver::new(config).ok()?;
    let ps = prep.position_scale.unwrap_or(1.0);
    let is = prep.input_scale.unwrap_or(1.0);
    let scaled;
    let y: &[f64] = if ps == 1.0 {
        x
    } else {
        scaled = x.iter().map(|v| v * ps).collect::<Vec<f64>>();
        &scaled
    };
    // A held input: the sample at t_k carries row k-1's input (the pipeline's convention).
    let shifted;
    let held: &[f64] = match options.input_model {
        InputModel::Smooth if is == 1.0 => u,
        InputModel::Smooth => {
            shifted = u.iter().map(|v| v * is).collect::<Vec<f64>>();
            &shifted
        }
        InputModel::ZeroOrderHold => {
            shifted = (0..n)
                .map(|k| u[k.saturating_sub(1)] * is)
                .collect::<Vec<f64>>();
            &shifted
        }
    };
    if r.velocity.len() != n {
        return None;
    }
    // The first estimate: the pipeline's on the first rows; the batch must agree.
    let start = first.iter().position(|o| o.estimate.ready)?;
    if batch_in_two(&observer, y, held, r, start)? != start {
        return None;
    }
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-7 * (1.0 + a.abs().max(b.abs()));
    for (k, o) in first.iter().enumerate().skip(start) {
        let e = o.estimate;
        let d = e.disturbance.unwrap_or(f64::NAN);
        if !e.ready
            || !close(e.velocity, r.velocity[k])
            || !close(e.acceleration, r.acceleration[k])
            || !close(d, r.disturbance[k])
        {
            return None;
        }
    }
    r.ready[..start].fill(false);
    r.ready[start..].fill(true);
    r.restarted.fill(false);
    for v in [&mut *r.velocity, &mut *r.acceleration, &mut *r.disturbance] {
        v[..start].fill(f64::NAN);
    }
    Some(Ok(warnings_of(&mut pipe)))
}

/// [`FiniteMemoryObserver::batch`] over the whole log, in two halves on two threads for a long
/// log: the second half starts `start` rows (its window) early, so its first estimate is the
/// first row after the first half; the rows its warm-up covers are estimated again from their
/// own windows. Every estimate is the window's FIR either way (to rounding). `start`: the
/// first index with an estimate (the pipeline's); returns the batch's own.
fn batch_in_two(
    observer: &FiniteMemoryObserver,
    y: &[f64],
    u: &[f64],
    r: &mut Out<'_>,
    start: usize,
) -> Option<usize> {
    let n = y.len();
    let (v, a, d) = (&mut *r.velocity, &mut *r.acceleration, &mut *r.disturbance);
    if n < 200_000 || 8 * start > n {
        return observer.batch(y, u, [v, a, d]);
    }
    let cut = n / 2;
    let (v1, v2) = v.split_at_mut(cut);
    let (a1, a2) = a.split_at_mut(cut);
    let (d1, d2) = d.split_at_mut(cut);
    let (first, second) = std::thread::scope(|s| {
        let h = s.spawn(|| observer.batch(&y[cut..], &u[cut..], [v2, a2, d2]));
        let first = observer.batch(&y[..cut], &u[..cut], [v1, a1, d1]);
        (first, h.join().ok().flatten())
    });
    if first != Some(start) || second != Some(start) {
        return None;
    }
    // Rows cut..cut+start: their windows reach into the first half.
    let lo = cut - start;
    let m = 2 * start;
    let mut tmp = [vec![0.0; m], vec![0.0; m], vec![0.0; m]];
    let [tv, ta, td] = &mut tmp;
    observer.batch(&y[lo..lo + m], &u[lo..lo + m], [tv, ta, td])?;
    v[cut..cut + start].copy_from_slice(&tmp[0][start..]);
    a[cut..cut + start].copy_from_slice(&tmp[1][start..]);
    d[cut..cut + start].copy_from_slice(&tmp[2][start..]);
    Some(start)
}
