//! Decimation for figures of long logs: the rows that keep, in each of a figure's pixel
//! columns, the smallest and the largest value of every series (min/max per column), so that a
//! line through them draws what a line through every row would, with a bounded number of
//! points.

use crate::read::Log;
use algobs::Estimate;

/// Pixel columns of a figure's decimation (wider than any figure algobs draws).
pub const COLUMNS: usize = 2000;

/// The rows of `len` to draw: all of them when there are at most `4 * columns` rows, else, per
/// column of equal rows, the first and last row and those of each series' minimum and maximum
/// (NaN skipped), in order.
pub fn indices(len: usize, columns: usize, series: &[&dyn Fn(usize) -> f64]) -> Vec<usize> {
    if len <= 4 * columns.max(1) {
        return (0..len).collect();
    }
    let mut out = Vec::with_capacity(columns * (2 + 2 * series.len()));
    for c in 0..columns {
        let (a, b) = (c * len / columns, ((c + 1) * len / columns).min(len));
        if a >= b {
            continue;
        }
        let mut keep = vec![a, b - 1];
        for y in series {
            let (mut lo, mut hi) = (None::<(f64, usize)>, None::<(f64, usize)>);
            for k in a..b {
                let v = y(k);
                if v.is_nan() {
                    continue;
                }
                if lo.is_none_or(|(m, _)| v < m) {
                    lo = Some((v, k));
                }
                if hi.is_none_or(|(m, _)| v > m) {
                    hi = Some((v, k));
                }
            }
            keep.extend(lo.map(|x| x.1));
            keep.extend(hi.map(|x| x.1));
        }
        keep.sort_unstable();
        keep.dedup();
        out.extend(keep);
    }
    out
}

/// A log, its estimates and its friction column decimated for a figure ([`indices`] over the
/// position and every estimate).
pub fn for_figure(
    log: &Log,
    est: &[Estimate],
    friction: Option<&[Option<f64>]>,
) -> (Log, Vec<Estimate>, Option<Vec<Option<f64>>>) {
    let ready = |k: usize, v: f64| if est[k].ready { v } else { f64::NAN };
    let pos = |k: usize| log.position[k];
    let vel = |k: usize| ready(k, est[k].velocity);
    let acc = |k: usize| ready(k, est[k].acceleration);
    let dist = |k: usize| ready(k, est[k].disturbance.unwrap_or(f64::NAN));
    let fric = |k: usize| friction.and_then(|f| f[k]).unwrap_or(f64::NAN);
    let idx = indices(log.len(), COLUMNS, &[&pos, &vel, &acc, &dist, &fric]);
    let pick = |v: &[f64]| idx.iter().map(|&k| v[k]).collect::<Vec<_>>();
    let mut small = Log::from_columns(pick(&log.t), pick(&log.position), pick(&log.input));
    small.line = idx.iter().map(|&k| log.line[k]).collect();
    small.stamp = idx.iter().map(|&k| log.stamp(k)).collect();
    let e = idx.iter().map(|&k| est[k]).collect();
    let f = friction.map(|f| idx.iter().map(|&k| f[k]).collect());
    (small, e, f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_every_columns_extremes_and_bounds_the_points() {
        let n = 1_000_000;
        let y = |k: usize| ((k as f64) * 0.001).sin() + if k == 123_457 { 5.0 } else { 0.0 };
        let idx = indices(n, 1000, &[&y]);
        assert!(idx.len() <= 4000, "{}", idx.len());
        assert!(idx.contains(&123_457) && idx.contains(&0) && idx.contains(&(n - 1)));
        assert!(idx.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(indices(10, 1000, &[&y]).len(), 10);
    }
}
