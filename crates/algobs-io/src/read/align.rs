//! Position and input as separate timestamped streams (an MCAP file's topics, a DataLog's
//! entries), each at its own rate, made one [`Log`]: a row at each position stamp, with the
//! input aligned to it by the input model.
//!
//! - [`InputModel::ZeroOrderHold`] (`hold`): the last input at or before the stamp (a digital
//!   controller's output, which holds until its next one: exact for it). Position samples
//!   before the first input have no input and are left out.
//! - [`InputModel::Smooth`]: the input interpolated linearly between the two input samples
//!   around the stamp (`u_j + (u_(j+1) - u_j) (t - t_j)/(t_(j+1) - t_j)`, the input's own
//!   stamps exact: at a stamp it has, the input is that sample's value bit for bit). Position
//!   samples before the first or after the last input are left out.
//!
//! Stamps are integers (nanoseconds, microseconds: `ticks` a second) and stay so until the
//! rows' times are made: `t = (stamp - stamp_0) / ticks` from the first row's stamp, each
//! [`Stamp`] the exact whole seconds and fraction of that difference, so that epoch stamps
//! (1.7e18 ns) lose nothing (an `f64` of epoch seconds resolves only 0.24 us).

use super::{BadSamples, Log, LogError, Stamp};
use algobs::InputModel;

/// One stream of numbers with integer stamps: a topic's field, a DataLog entry.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Series {
    /// Its name, as the column options give it.
    pub name: String,
    /// The stamps (in ticks, see [`align`]).
    pub t: Vec<i64>,
    /// The values.
    pub v: Vec<f64>,
}

impl Series {
    /// An empty series named `name`.
    pub fn named(name: &str) -> Self {
        Self {
            name: name.to_string(),
            ..Self::default()
        }
    }
}

/// The input at stamp `t` by `model` from the input series (stamps non-decreasing), from
/// index `*j` on (advanced, so that a pass over increasing stamps is linear); `None` where
/// the model gives none (before the first input; for `Smooth` also after the last).
fn input_at(u: &Series, t: i64, model: InputModel, j: &mut usize) -> Option<f64> {
    while *j + 1 < u.t.len() && u.t[*j + 1] <= t {
        *j += 1;
    }
    if u.t.is_empty() || u.t[*j] > t {
        return None;
    }
    let k = *j;
    if u.t[k] == t || model == InputModel::ZeroOrderHold {
        return Some(u.v[k]);
    }
    if k + 1 >= u.t.len() {
        return None;
    }
    // Linear interpolation between (t_k, u_k) and (t_(k+1), u_(k+1)), t_k < t < t_(k+1).
    let w = (t - u.t[k]) as f64 / (u.t[k + 1] - u.t[k]) as f64;
    Some(u.v[k] + (u.v[k + 1] - u.v[k]) * w)
}

/// The log of `position`'s stamps with `input` aligned by `model` (module docs); stamps in
/// `ticks` a second. Errors name `source_name` and the series; a position stamp that does not
/// increase, an input stamp that decreases, or a NaN or infinite value are refused (the values
/// kept for [`BadSamples::Restart`], as in a CSV file). A row's line is its position sample's
/// number in its stream (from 1).
pub fn align(
    source_name: &str,
    position: &Series,
    input: &Series,
    ticks: i64,
    model: InputModel,
    policy: BadSamples,
) -> Result<Log, LogError> {
    let name = || source_name.to_string();
    if let Some(k) = (1..input.t.len()).find(|&k| input.t[k] < input.t[k - 1]) {
        return Err(LogError::TimeNotIncreasing {
            source_name: name(),
            line: k as u64 + 1,
            column: input.name.clone(),
            value: input.t[k] as f64 / ticks as f64,
            previous: input.t[k - 1] as f64 / ticks as f64,
        });
    }
    let mut log = Log::default();
    let mut j = 0usize;
    let mut t0: Option<i64> = None;
    let mut prev: Option<i64> = None;
    for (k, (&t, &x)) in position.t.iter().zip(&position.v).enumerate() {
        let Some(u) = input_at(input, t, model, &mut j) else {
            continue;
        };
        let line = k as u64 + 1;
        if let (Some(p), BadSamples::Error) = (prev, policy) {
            if t <= p {
                return Err(LogError::TimeNotIncreasing {
                    source_name: name(),
                    line,
                    column: position.name.clone(),
                    value: t as f64 / ticks as f64,
                    previous: p as f64 / ticks as f64,
                });
            }
        }
        for (v, col) in [(x, &position.name), (u, &input.name)] {
            if !v.is_finite() && policy == BadSamples::Error {
                return Err(LogError::NotFinite {
                    source_name: name(),
                    line,
                    column: col.clone(),
                    text: v.to_string(),
                });
            }
        }
        prev = Some(t);
        let base = *t0.get_or_insert(t);
        let d = t - base;
        let (int, rem) = (d.div_euclid(ticks), d.rem_euclid(ticks));
        let stamp = Stamp {
            int,
            frac: rem as f64 / ticks as f64,
        };
        log.t.push(int as f64 + stamp.frac);
        log.stamp.push(stamp);
        log.position.push(x);
        log.input.push(u);
        log.line.push(line);
    }
    if log.is_empty() {
        return Err(LogError::NoOverlap {
            source_name: name(),
            position: position.name.clone(),
            input: input.name.clone(),
            counts: [position.t.len(), input.t.len()],
        });
    }
    Ok(log)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(name: &str, t: &[i64], v: &[f64]) -> Series {
        Series {
            name: name.into(),
            t: t.to_vec(),
            v: v.to_vec(),
        }
    }

    #[test]
    fn hold_takes_the_last_input_and_smooth_interpolates() {
        let x = series("x", &[0, 1, 2, 3, 4, 5], &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let u = series("u", &[1, 3], &[10.0, 30.0]);
        let hold = align("f", &x, &u, 1, InputModel::ZeroOrderHold, BadSamples::Error).unwrap();
        assert_eq!(hold.input, vec![10.0, 10.0, 30.0, 30.0, 30.0]);
        assert_eq!(hold.t, vec![0.0, 1.0, 2.0, 3.0, 4.0]);
        assert_eq!(hold.line, vec![2, 3, 4, 5, 6]);
        let smooth = align("f", &x, &u, 1, InputModel::Smooth, BadSamples::Error).unwrap();
        assert_eq!(smooth.input, vec![10.0, 20.0, 30.0]);
        assert_eq!(smooth.position, vec![1.0, 2.0, 3.0]);
    }

    #[test]
    fn epoch_nanoseconds_keep_their_digits() {
        let t0 = 1_700_000_000_123_456_789i64;
        let x = series("x", &[t0, t0 + 1, t0 + 1_000_000_001], &[0.0; 3]);
        let log = align(
            "f",
            &x,
            &x,
            1_000_000_000,
            InputModel::Smooth,
            BadSamples::Error,
        )
        .unwrap();
        assert_eq!(log.stamp(1).since(&log.stamp(0)), 1e-9);
        assert_eq!(log.stamp(2).since(&log.stamp(1)), 1.0);
    }

    #[test]
    fn bad_streams_are_named() {
        let x = series("x", &[0, 2, 1], &[0.0; 3]);
        let e = align("f", &x, &x, 1, InputModel::Smooth, BadSamples::Error).unwrap_err();
        assert!(e.to_string().contains("does not increase"), "{e}");
        let late = series("u", &[10], &[0.0]);
        let x = series("x", &[0, 1], &[0.0; 2]);
        let e = align("f", &x, &late, 1, InputModel::Smooth, BadSamples::Error).unwrap_err();
        assert!(e.to_string().contains("'u'"), "{e}");
    }
}
