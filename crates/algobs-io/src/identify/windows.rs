//! The windows of a log that give equations: consecutive, disjoint windows of the same number
//! of samples, those that hold a bad sample or a gap left out.

use super::result::{IdentifyError, IdentifyOptions};
use crate::read::Log;

/// The modulating window for a log when none is given: the default 0.5 s, or a tenth of the
/// log's span where that is shorter (so that a log of 2 s still gives ten windows).
pub fn window_for(log: &Log) -> f64 {
    let span = match (log.t.first(), log.t.last()) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };
    let default = IdentifyOptions::default().window;
    if span > 0.0 && span / 10.0 < default {
        span / 10.0
    } else {
        default
    }
}

/// The fewest samples a modulating window holds.
pub const MIN_WINDOW_SAMPLES: usize = 8;

/// The fewest windows an identification uses.
const MIN_WINDOWS: usize = 8;

/// The warning that bad samples and gaps left windows out (`None` when there is none).
pub fn left_out_warning(log: &Log, max_gap: f64, source_name: &str) -> Option<String> {
    let bad = (0..log.len()).filter(|&k| log.is_bad(k)).count();
    let gaps = log.gaps(max_gap).len();
    (bad + gaps > 0).then(|| {
        format!("{source_name}: {bad} bad sample(s) and {gaps} gap(s); the windows that contain one are left out")
    })
}

/// The windows an identification uses.
pub(super) struct Windows {
    /// The log's typical step (s), gaps left out: it sizes the windows in samples.
    pub step: f64,
    /// The first and last sample of each window used.
    pub spans: Vec<(usize, usize)>,
}

impl Windows {
    /// The windows of `opts.window` seconds of `log` without a bad sample or a gap
    /// ([`crate::read::BadSamples::Restart`] logs); too short when fewer than
    /// [`MIN_WINDOWS`] windows of at least [`MIN_WINDOW_SAMPLES`] samples remain.
    pub fn of(log: &Log, opts: &IdentifyOptions) -> Result<Self, IdentifyError> {
        let step = log.mean_step_within(opts.max_gap);
        let per = (opts.window / step).round() as usize;
        let too_short = |windows: usize| IdentifyError::TooShort {
            windows,
            window: opts.window,
            samples: per,
            needed: MIN_WINDOWS,
        };
        let windows = if per >= MIN_WINDOW_SAMPLES {
            (log.len().saturating_sub(1)) / per
        } else {
            0
        };
        if windows < MIN_WINDOWS {
            return Err(too_short(windows));
        }
        let restarts = log.restarts(opts.max_gap);
        let clean = |i: &usize| {
            (i * per..=(i + 1) * per).all(|j| !log.is_bad(j) && (j == i * per || !restarts[j]))
        };
        let spans: Vec<(usize, usize)> = (0..windows)
            .filter(clean)
            .map(|i| (i * per, (i + 1) * per))
            .collect();
        if spans.len() < MIN_WINDOWS {
            return Err(too_short(spans.len()));
        }
        Ok(Self { step, spans })
    }
}
