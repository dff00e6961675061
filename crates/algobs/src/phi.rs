//! The functions of exponential integrators, `phi_k(-x) = sum_j (-x)^j / (j + k)!`, that give
//! the exact sampled responses of `theta'' + B theta' = A u` for any `B >= 0` (`B = 0` included).

/// `phi_k(-x) = sum_j (-x)^j / (j + k)!`, the functions of exponential integrators at `-x`.
pub fn phi(k: u32, x: f64) -> f64 {
    if x.abs() < 0.5 {
        let mut fact = 1.0;
        for i in 1..=k {
            fact *= i as f64;
        }
        let mut term = 1.0 / fact;
        let mut sum = term;
        for j in 1..18 {
            term *= -x / (j + k) as f64;
            sum += term;
        }
        sum
    } else {
        // phi_0(-x) = e^-x, phi_(k+1)(-x) = (1/k! - phi_k(-x)) / x.
        let mut p = libm::exp(-x);
        let mut fact = 1.0;
        for i in 0..k {
            if i > 0 {
                fact *= i as f64;
            }
            p = (1.0 / fact - p) / x;
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_forms_and_series_agree() {
        for &x in &[1e-8, 0.1, 0.49, 0.51, 1.0, 3.0, 20.0] {
            let e = libm::exp(-x);
            assert!((phi(0, x) - e).abs() < 1e-15);
            assert!(
                (phi(1, x) + libm::expm1(-x) / x).abs() < 1e-12 * phi(1, x),
                "{x}"
            );
            if x >= 0.1 {
                // (The closed form itself cancels below that.)
                assert!(
                    (phi(2, x) - (x - 1.0 + e) / (x * x)).abs() < 1e-9 * phi(2, x),
                    "{x}"
                );
            } else {
                assert!((phi(2, x) - (0.5 - x / 6.0 + x * x / 24.0)).abs() < 1e-6 * x * x * x);
            }
        }
        // Continuity across the switch from series to closed form at x = 0.5.
        for k in 1..4 {
            assert!((phi(k, 0.5 - 1e-12) - phi(k, 0.5 + 1e-12)).abs() < 1e-12);
        }
    }
}
