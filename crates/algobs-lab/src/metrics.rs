//! Error statistics over a time range, and the control engineer's measures of a voltage.

use serde::Serialize;

/// Statistics of `estimate - truth` over the samples with `t` in a closed range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ErrorStats {
    /// Largest absolute error.
    pub max_abs: f64,
    /// Root mean square error.
    pub rms: f64,
    /// Number of samples compared.
    pub count: usize,
    /// Samples in the range without an estimate (not counted in `max_abs` and `rms`).
    pub missing: usize,
}

/// Compare `estimate` (None where there is none) with `truth` at the samples whose time lies in
/// `[from, to]`.
pub fn error_stats(
    t: &[f64],
    estimate: &[Option<f64>],
    truth: &[f64],
    from: f64,
    to: f64,
) -> ErrorStats {
    let mut s = ErrorStats {
        max_abs: 0.0,
        rms: 0.0,
        count: 0,
        missing: 0,
    };
    let mut sum2 = 0.0;
    for ((&tk, e), &x) in t.iter().zip(estimate).zip(truth) {
        if tk < from - 1e-12 || tk > to + 1e-12 {
            continue;
        }
        match e {
            Some(e) => {
                let d = e - x;
                s.max_abs = s.max_abs.max(d.abs());
                sum2 += d * d;
                s.count += 1;
            }
            None => s.missing += 1,
        }
    }
    s.rms = if s.count > 0 {
        (sum2 / s.count as f64).sqrt()
    } else {
        f64::NAN
    };
    if s.count == 0 {
        s.max_abs = f64::NAN;
    }
    s
}

/// Root mean square of `x`.
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Largest absolute value of `x`.
pub fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// Total variation `sum |x[k+1] - x[k]|`: how rough a signal is.
pub fn total_variation(x: &[f64]) -> f64 {
    x.windows(2).map(|w| (w[1] - w[0]).abs()).sum()
}

/// Fraction of the samples with `|x| >= limit` (within 1e-12 relative).
pub fn saturated_fraction(x: &[f64], limit: f64) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    x.iter()
        .filter(|v| v.abs() >= limit * (1.0 - 1e-12))
        .count() as f64
        / x.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_are_right() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let e = [Some(1.0), None, Some(2.0), Some(5.0)];
        let x = [0.0, 0.0, 0.0, 1.0];
        let s = error_stats(&t, &e, &x, 1.0, 3.0);
        assert_eq!((s.count, s.missing, s.max_abs), (2, 1, 4.0));
        assert!((s.rms - 10f64.sqrt()).abs() < 1e-12);
        assert_eq!(total_variation(&[0.0, 1.0, -1.0]), 3.0);
        assert_eq!(saturated_fraction(&[10.0, -10.0, 0.0, 3.0], 10.0), 0.5);
        assert_eq!(rms(&[3.0, 4.0]), (12.5f64).sqrt());
        assert_eq!(max_abs(&[-3.0, 2.0]), 3.0);
    }
}
