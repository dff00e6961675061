//! Small dense linear algebra for the few-unknown systems of the estimators and of
//! identification (a handful of unknowns: a dependency would be larger than the code), on
//! row-major `n x n` matrices in flat slices, with no allocation.

/// The Cholesky factor `L` of a symmetric positive definite `m` (`m = L L'`), in place: the
/// lower triangle of `m` (row-major, `n x n`) is read and becomes `L`, the strict upper
/// triangle is set to 0. `false` when a pivot is not positive beyond rounding (`1e-14` of its
/// diagonal: numerically singular) or is not a number; `m` is then unspecified.
///
/// ```
/// let mut m = [4.0, 2.0, 2.0, 3.0];
/// assert!(algobs::linalg::cholesky(&mut m, 2));
/// assert_eq!(m, [2.0, 0.0, 1.0, 2f64.sqrt()]);
/// ```
pub fn cholesky(m: &mut [f64], n: usize) -> bool {
    for i in 0..n {
        for j in 0..=i {
            let mut s = 0.0;
            for k in 0..j {
                s += m[i * n + k] * m[j * n + k];
            }
            if i == j {
                let d = m[i * n + i] - s;
                let tiny = 1e-14 * m[i * n + i].abs().max(f64::MIN_POSITIVE);
                if d.is_nan() || d <= tiny {
                    return false;
                }
                m[i * n + i] = libm::sqrt(d);
            } else {
                m[i * n + j] = (m[i * n + j] - s) / m[j * n + j];
            }
        }
        for j in i + 1..n {
            m[i * n + j] = 0.0;
        }
    }
    true
}

/// `v <- L^-1 v` for a lower triangular `L` (row-major `n x n`): forward substitution.
pub fn forward(l: &[f64], n: usize, v: &mut [f64]) {
    for i in 0..n {
        let mut s = 0.0;
        for j in 0..i {
            s += l[i * n + j] * v[j];
        }
        v[i] = (v[i] - s) / l[i * n + i];
    }
}

/// `v <- L'^-1 v` for a lower triangular `L` (row-major `n x n`): back substitution.
pub fn backward(l: &[f64], n: usize, v: &mut [f64]) {
    for i in (0..n).rev() {
        let mut s = 0.0;
        for k in i + 1..n {
            s += l[k * n + i] * v[k];
        }
        v[i] = (v[i] - s) / l[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_positive_definite_system_and_refuses_a_singular_one() {
        // m = L L' with L = [[2, 0, 0], [1, 3, 0], [-1, 2, 1]].
        let l0 = [2.0, 0.0, 0.0, 1.0, 3.0, 0.0, -1.0, 2.0, 1.0];
        let mut m = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                m[i * 3 + j] = (0..3).map(|k| l0[i * 3 + k] * l0[j * 3 + k]).sum();
            }
        }
        let a = m;
        assert!(cholesky(&mut m, 3));
        for (x, y) in m.iter().zip(&l0) {
            assert!((x - y).abs() < 1e-14, "{m:?}");
        }
        // m x = b by L (L' x) = b.
        let b = [1.0, -2.0, 0.5];
        let mut x = b;
        forward(&m, 3, &mut x);
        backward(&m, 3, &mut x);
        for i in 0..3 {
            let r: f64 = (0..3).map(|j| a[i * 3 + j] * x[j]).sum();
            assert!((r - b[i]).abs() < 1e-12, "{r} {}", b[i]);
        }
        let mut singular = [1.0, 2.0, 2.0, 4.0];
        assert!(!cholesky(&mut singular, 2));
        let mut nan = [f64::NAN, 0.0, 0.0, 1.0];
        assert!(!cholesky(&mut nan, 2));
    }
}
