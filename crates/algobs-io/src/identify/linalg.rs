//! Small dense linear algebra for identification (a handful of unknowns): Cholesky, forward
//! substitution, least squares and the inverse, written here because the systems are at most
//! 5x5 and a linear-algebra dependency would be larger than the code.

/// The Cholesky factor `L` (`m = L L'`) of a symmetric positive definite matrix; `None` when
/// a pivot is not positive beyond rounding (numerically singular) or not a number
/// ([`algobs::linalg::cholesky`], on rows).
pub fn cholesky(m: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = m.len();
    let mut flat: Vec<f64> = m.iter().flat_map(|r| r.iter().copied()).collect();
    algobs::linalg::cholesky(&mut flat, n).then(|| flat.chunks(n).map(<[f64]>::to_vec).collect())
}

/// Solve `L z = v` for a lower triangular `L` (forward substitution).
pub fn forward(l: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    let n = v.len();
    let flat: Vec<f64> = l.iter().flat_map(|r| r.iter().copied()).collect();
    let mut z = v.to_vec();
    algobs::linalg::forward(&flat, n, &mut z);
    z
}

/// Solve the symmetric positive definite system `m x = b` by Cholesky; `None` when `m` is not
/// positive definite (numerically singular).
pub fn cholesky_solve(m: &[Vec<f64>], b: &[f64]) -> Option<Vec<f64>> {
    let n = b.len();
    let mut l: Vec<f64> = m.iter().flat_map(|r| r.iter().copied()).collect();
    if !algobs::linalg::cholesky(&mut l, n) {
        return None;
    }
    let mut x = b.to_vec();
    algobs::linalg::forward(&l, n, &mut x);
    algobs::linalg::backward(&l, n, &mut x);
    Some(x)
}

/// Ordinary least squares `min |y - X p|`, with the columns scaled to unit norm for
/// conditioning. Returns the estimate, its covariance `s^2 (X'X)^-1` with
/// `s^2 = RSS / (rows - cols)`, and the residual RMS; `None` when `X` has dependent columns.
pub fn least_squares(x: &[Vec<f64>], y: &[f64]) -> Option<(Vec<f64>, Vec<Vec<f64>>, f64)> {
    let (rows, cols) = (y.len(), x.first()?.len());
    if rows <= cols {
        return None;
    }
    let scale: Vec<f64> = (0..cols)
        .map(|c| x.iter().map(|r| r[c] * r[c]).sum::<f64>().sqrt())
        .map(|s| if s > 0.0 { s } else { 1.0 })
        .collect();
    let mut xtx = vec![vec![0.0; cols]; cols];
    let mut xty = vec![0.0; cols];
    for (r, &yr) in x.iter().zip(y) {
        for i in 0..cols {
            let xi = r[i] / scale[i];
            xty[i] += xi * yr;
            for j in 0..cols {
                xtx[i][j] += xi * r[j] / scale[j];
            }
        }
    }
    let ps = cholesky_solve(&xtx, &xty)?;
    let p: Vec<f64> = ps.iter().zip(&scale).map(|(p, s)| p / s).collect();
    let rss: f64 = x
        .iter()
        .zip(y)
        .map(|(r, &yr)| (yr - r.iter().zip(&p).map(|(a, b)| a * b).sum::<f64>()).powi(2))
        .sum();
    let s2 = rss / (rows - cols) as f64;
    let mut cov = vec![vec![0.0; cols]; cols];
    for j in 0..cols {
        let mut e = vec![0.0; cols];
        e[j] = 1.0;
        let col = cholesky_solve(&xtx, &e)?;
        for i in 0..cols {
            cov[i][j] = s2 * col[i] / (scale[i] * scale[j]);
        }
    }
    Some((p, cov, (rss / rows as f64).sqrt()))
}

/// The inverse of a square matrix by Gauss-Jordan elimination with partial pivoting; `None`
/// when a pivot is below `1e-13` times the largest entry of its column (numerically
/// singular) or not a number. For the unsymmetric `Z'X` of instrumental variables.
pub fn inverse(m: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = m.len();
    let mut a: Vec<Vec<f64>> = m.to_vec();
    let mut inv: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| if i == j { 1.0 } else { 0.0 }).collect())
        .collect();
    for c in 0..n {
        let scale = (c..n).map(|r| a[r][c].abs()).fold(0.0, f64::max);
        let piv = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        let big = m.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
        if scale.is_nan() || scale <= 1e-13 * big || scale == 0.0 {
            return None;
        }
        a.swap(c, piv);
        inv.swap(c, piv);
        let d = a[c][c];
        for j in 0..n {
            a[c][j] /= d;
            inv[c][j] /= d;
        }
        for r in 0..n {
            if r != c {
                let f = a[r][c];
                if f != 0.0 {
                    for j in 0..n {
                        a[r][j] -= f * a[c][j];
                        inv[r][j] -= f * inv[c][j];
                    }
                }
            }
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    #[test]
    #[allow(clippy::needless_range_loop)]
    fn inverts_an_unsymmetric_matrix_and_detects_singularity() {
        let m = vec![
            vec![0.0, 2.0, 1.0],
            vec![1.0, 0.0, 3.0],
            vec![4.0, -1.0, 0.5],
        ];
        let inv = inverse(&m).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let p: f64 = (0..3).map(|k| m[i][k] * inv[k][j]).sum();
                assert!(
                    (p - if i == j { 1.0 } else { 0.0 }).abs() < 1e-13,
                    "{i} {j} {p}"
                );
            }
        }
        let s = vec![vec![1.0, 2.0], vec![2.0, 4.0]];
        assert!(inverse(&s).is_none());
    }

    use super::*;

    #[test]
    fn fits_a_line_and_detects_dependence() {
        let x: Vec<Vec<f64>> = (0..10).map(|i| vec![1.0, i as f64]).collect();
        let y: Vec<f64> = (0..10).map(|i| 2.0 + 3.0 * i as f64).collect();
        let (p, cov, rms) = least_squares(&x, &y).unwrap();
        assert!(
            (p[0] - 2.0).abs() < 1e-12
                && (p[1] - 3.0).abs() < 1e-12
                && rms < 1e-12
                && cov[0][0] < 1e-20
        );
        let x: Vec<Vec<f64>> = (0..10).map(|i| vec![1.0, 2.0, i as f64]).collect();
        assert!(least_squares(&x, &y).is_none());
    }
}
