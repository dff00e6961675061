//! Decimation for figures of long logs: the rows that keep, in each of a figure's pixel
//! columns, the smallest and the largest value of every series (min/max per column), so that a
//! line through them draws what a line through every row would, with a bounded number of
//! points: [`for_figure`] on a whole log, [`Decimator`] as the rows stream by.

use crate::read::{Log, LogRow};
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

/// One row kept for a figure.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// The row's index in the log.
    pub index: u64,
    /// The row as read.
    pub row: LogRow,
    /// Its estimate.
    pub estimate: Estimate,
}

impl Point {
    /// The values drawn: position, velocity, acceleration, disturbance (NaN where none).
    fn values(&self) -> [f64; 4] {
        let e = &self.estimate;
        let r = |v: f64| if e.ready { v } else { f64::NAN };
        [
            self.row.position,
            r(e.velocity),
            r(e.acceleration),
            r(e.disturbance.unwrap_or(f64::NAN)),
        ]
    }
}

/// A pixel column's rows: its first and last, and each series' minimum and maximum.
#[derive(Clone, Copy, Debug)]
struct Bucket {
    first: Point,
    last: Point,
    lo: [Option<(f64, Point)>; 4],
    hi: [Option<(f64, Point)>; 4],
    rows: usize,
}

impl Bucket {
    fn new(p: Point) -> Self {
        let mut b = Self {
            first: p,
            last: p,
            lo: [None; 4],
            hi: [None; 4],
            rows: 0,
        };
        b.push(p);
        b
    }

    fn push(&mut self, p: Point) {
        self.last = p;
        self.rows += 1;
        for (s, v) in p.values().into_iter().enumerate() {
            if v.is_nan() {
                continue;
            }
            if self.lo[s].is_none_or(|(m, _)| v < m) {
                self.lo[s] = Some((v, p));
            }
            if self.hi[s].is_none_or(|(m, _)| v > m) {
                self.hi[s] = Some((v, p));
            }
        }
    }

    fn merge(self, b: Bucket) -> Bucket {
        let pick = |x: Option<(f64, Point)>, y: Option<(f64, Point)>, less: bool| match (x, y) {
            (Some(a), Some(c)) => Some(if (c.0 < a.0) == less && c.0 != a.0 {
                c
            } else {
                a
            }),
            (a, c) => a.or(c),
        };
        let mut m = self;
        m.last = b.last;
        m.rows += b.rows;
        for s in 0..4 {
            m.lo[s] = pick(self.lo[s], b.lo[s], true);
            m.hi[s] = pick(self.hi[s], b.hi[s], false);
        }
        m
    }

    fn points(&self) -> impl Iterator<Item = Point> + '_ {
        [Some(self.first), Some(self.last)]
            .into_iter()
            .chain(self.lo.iter().chain(&self.hi).map(|x| x.map(|x| x.1)))
            .flatten()
    }
}

/// Min/max decimation of a log as it streams by, in bounded memory: rows go into buckets of
/// `size` rows; when there are `2 * columns` buckets, pairs merge and `size` doubles, so that
/// between `columns` and `2 * columns` buckets hold each series' extremes over equal spans.
#[derive(Clone, Debug)]
pub struct Decimator {
    columns: usize,
    size: usize,
    full: Vec<Bucket>,
    open: Option<Bucket>,
    rows: u64,
}

impl Decimator {
    /// A decimator for a figure of about `columns` pixel columns.
    pub fn new(columns: usize) -> Self {
        Self {
            columns: columns.max(1),
            size: 1,
            full: Vec::new(),
            open: None,
            rows: 0,
        }
    }

    /// Add the next row and its estimate.
    pub fn push(&mut self, row: &LogRow, estimate: &Estimate) {
        let p = Point {
            index: self.rows,
            row: *row,
            estimate: *estimate,
        };
        self.rows += 1;
        match self.open.as_mut() {
            Some(b) => b.push(p),
            None => self.open = Some(Bucket::new(p)),
        }
        if self.open.is_some_and(|b| b.rows >= self.size) {
            self.full.extend(self.open.take());
            if self.full.len() >= 2 * self.columns {
                self.full = self
                    .full
                    .chunks(2)
                    .map(|c| if c.len() == 2 { c[0].merge(c[1]) } else { c[0] })
                    .collect();
                self.size *= 2;
            }
        }
    }

    /// The rows kept, in order, as a log and its estimates (every row when there were few).
    pub fn finish(self) -> (Log, Vec<Estimate>) {
        let mut points: Vec<Point> = self
            .full
            .iter()
            .chain(&self.open)
            .flat_map(|b| b.points().collect::<Vec<_>>())
            .collect();
        points.sort_by_key(|p| p.index);
        points.dedup_by_key(|p| p.index);
        let col = |f: &dyn Fn(&Point) -> f64| points.iter().map(f).collect::<Vec<_>>();
        let mut log = Log::from_columns(
            col(&|p| p.row.t),
            col(&|p| p.row.position),
            col(&|p| p.row.input),
        );
        log.line = points.iter().map(|p| p.row.line).collect();
        log.stamp = points.iter().map(|p| p.row.stamp).collect();
        (log, points.iter().map(|p| p.estimate).collect())
    }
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

    #[test]
    fn the_streaming_decimator_keeps_the_extremes_in_bounded_memory() {
        use crate::read::Stamp;
        let mut d = Decimator::new(100);
        let n = 1_000_000u64;
        for k in 0..n {
            let x = (k as f64 * 1e-4).sin() + if k == 777_777 { 9.0 } else { 0.0 };
            let row = LogRow {
                line: k + 2,
                stamp: Stamp::from_f64(k as f64),
                t: k as f64,
                position: x,
                input: 0.0,
            };
            d.push(&row, &Estimate::NOT_READY);
            assert!(d.full.len() < 200);
        }
        let (log, est) = d.finish();
        assert_eq!(log.len(), est.len());
        assert!(
            log.len() <= 2 * 100 * 10 && log.len() > 100,
            "{}",
            log.len()
        );
        assert!(log.position.contains(&((777_777f64 * 1e-4).sin() + 9.0)));
        assert_eq!((log.t[0], *log.t.last().unwrap()), (0.0, (n - 1) as f64));
        assert!(log.t.windows(2).all(|w| w[0] < w[1]));
    }
}
