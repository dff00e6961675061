//! Axis ticks and their labels, and the thinning of long series for drawing.

/// Superscript digits and minus for exponents (`10⁻³`).
fn superscript(n: i32) -> String {
    let digits = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    let mut s = String::new();
    if n < 0 {
        s.push('⁻');
    }
    for c in n.unsigned_abs().to_string().chars() {
        s.push(digits[c.to_digit(10).expect("digit") as usize]);
    }
    s
}

/// `10ⁿ`.
pub fn power_of_ten(n: i32) -> String {
    format!("10{}", superscript(n))
}

/// Ticks at 1, 2 or 5 times a power of ten covering `[lo, hi]`, about `target` of them.
pub fn nice_ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let span = (hi - lo).abs().max(f64::MIN_POSITIVE);
    let raw = span / target.max(1) as f64;
    let p = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let ticks = (first..=last).map(|k| k as f64 * step).collect();
    (ticks, step)
}

/// The ticks of a linear axis over `[lo, hi]` (about `target` of them) for data spanning
/// `data`: when the data reach beyond zero by more than 5 % of their span on each side, ticks
/// show both signs, with a finer step (up to `target + 4` ticks) or, failing that, the range
/// extended to the next tick (a shallower excursion, within a few pixels of the zero line,
/// leaves the axis as it is). Returns the ticks, their step and the (possibly extended) range.
pub fn signed_ticks(
    (lo, hi): (f64, f64),
    (data_lo, data_hi): (f64, f64),
    target: usize,
) -> (Vec<f64>, f64, (f64, f64)) {
    let margin = 0.05 * (data_hi - data_lo).abs();
    let below = data_lo < -margin;
    let above = data_hi > margin;
    let shows = |t: &[f64]| {
        (!below || t.iter().any(|v| *v < 0.0)) && (!above || t.iter().any(|v| *v > 0.0))
    };
    let (ticks, step) = nice_ticks(lo, hi, target);
    if shows(&ticks) {
        return (ticks, step, (lo, hi));
    }
    for more in 1..=4 {
        let (t, s) = nice_ticks(lo, hi, target + more);
        if shows(&t) {
            return (t, s, (lo, hi));
        }
    }
    let (_, step) = nice_ticks(lo, hi, target + 4);
    let mut first = (lo / step).ceil() as i64;
    let mut last = (hi / step).floor() as i64;
    if below && first >= 0 {
        first = -1;
    }
    if above && last <= 0 {
        last = 1;
    }
    let ticks: Vec<f64> = (first..=last).map(|k| k as f64 * step).collect();
    let (lo, hi) = (lo.min(ticks[0]), hi.max(ticks[ticks.len() - 1]));
    (ticks, step, (lo, hi))
}

/// A tick label: as many decimals as the step needs, never `-0`, scientific with a
/// superscript exponent when the numbers are very small or large.
pub fn tick_label(v: f64, step: f64) -> String {
    if v.abs() < step * 1e-6 {
        return "0".into();
    }
    let e = step.abs().log10().floor() as i32;
    let top = v.abs().log10().floor() as i32;
    if e < -3 || top >= 5 {
        let m = v / 10f64.powi(e);
        let m = format!("{m:.0}");
        if m == "1" {
            return power_of_ten(e);
        }
        if m == "-1" {
            return format!("−{}", power_of_ten(e));
        }
        return format!("{}×{}", m.replace('-', "−"), power_of_ten(e));
    }
    let decimals = (-e).max(0) as usize;
    format!("{v:.decimals$}").replace('-', "−")
}

/// The points of a line, split at non-finite values, thinned to at most two points (the
/// lowest and highest, in order) per one of `columns` buckets of the x range when longer than
/// three points per bucket: the drawn envelope is unchanged.
pub fn segments(x: &[f64], y: &[f64], range: (f64, f64), columns: usize) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur = Vec::new();
    for (&a, &b) in x.iter().zip(y) {
        if a.is_finite() && b.is_finite() {
            cur.push((a, b));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    let width = (range.1 - range.0).max(f64::MIN_POSITIVE);
    out.into_iter()
        .map(|seg| {
            if seg.len() <= 3 * columns {
                return seg;
            }
            let bucket = |x: f64| ((x - range.0) / width * columns as f64).floor() as i64;
            let mut thin = Vec::with_capacity(2 * columns + 2);
            let mut i = 0;
            while i < seg.len() {
                let b = bucket(seg[i].0);
                let mut j = i;
                let (mut lo, mut hi) = (i, i);
                while j < seg.len() && bucket(seg[j].0) == b {
                    if seg[j].1 < seg[lo].1 {
                        lo = j;
                    }
                    if seg[j].1 > seg[hi].1 {
                        hi = j;
                    }
                    j += 1;
                }
                let (a, c) = if lo <= hi { (lo, hi) } else { (hi, lo) };
                thin.push(seg[a]);
                if c != a {
                    thin.push(seg[c]);
                }
                i = j;
            }
            thin
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_have_no_negative_zero_and_use_superscripts() {
        assert_eq!(tick_label(-1e-17, 0.5), "0");
        assert_eq!(tick_label(-0.5, 0.5), "−0.5");
        assert_eq!(tick_label(2e-4, 1e-4), "2×10⁻⁴");
        assert_eq!(tick_label(1e-5, 1e-5), "10⁻⁵");
        assert_eq!(tick_label(20.0, 10.0), "20");
        assert_eq!(power_of_ten(-12), "10⁻¹²");
        let (t, s) = nice_ticks(-0.03, 2.1, 5);
        assert_eq!(s, 0.5);
        assert_eq!(t, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
    }

    #[test]
    fn data_below_zero_get_a_tick_below_zero() {
        // A tracking error from -0.0042 to 0.0107 rad, padded by 5 %: the step of 6 ticks,
        // 0.005, puts none below 0; a finer one does.
        let (t, s, r) = signed_ticks((-0.00497, 0.01145), (-0.00422, 0.0107), 6);
        assert_eq!(r, (-0.00497, 0.01145));
        assert!((s - 0.002).abs() < 1e-12, "{s}");
        assert!(
            t.iter().any(|v| *v < 0.0) && t.iter().all(|v| *v >= r.0),
            "{t:?}"
        );
        // A dip too shallow for any step's first tick: the range reaches the next tick.
        let (t, _, r) = signed_ticks((-0.00185, 0.0109), (-0.00127, 0.0103), 6);
        assert!(
            r.0 <= -0.002 + 1e-12 && t[0] < 0.0 && t[0] >= r.0 - 1e-12,
            "{t:?} {r:?}"
        );
        // The same above zero, and nothing changes for data of one sign or a dip under 5 %.
        let (t, _, _) = signed_ticks((-0.0109, 0.00185), (-0.0103, 0.00127), 6);
        assert!(t.iter().any(|v| *v > 0.0), "{t:?}");
        assert_eq!(
            signed_ticks((0.5, 2.1), (0.6, 2.0), 5).0,
            nice_ticks(0.5, 2.1, 5).0
        );
        assert_eq!(signed_ticks((-0.3, 2.1), (-0.09, 2.0), 5).2, (-0.3, 2.1));
    }

    #[test]
    fn thinning_keeps_the_envelope() {
        let x: Vec<f64> = (0..10_000).map(|k| k as f64 * 1e-4).collect();
        let y: Vec<f64> = (0..10_000)
            .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
            .collect();
        let s = segments(&x, &y, (0.0, 1.0), 100);
        assert_eq!(s.len(), 1);
        assert!(s[0].len() <= 202);
        assert!(s[0].iter().any(|p| p.1 == 1.0) && s[0].iter().any(|p| p.1 == -1.0));
        let gap = segments(&[0.0, 1.0, 2.0], &[0.0, f64::NAN, 1.0], (0.0, 2.0), 10);
        assert_eq!(gap.len(), 2);
    }
}
