//! The model-free Jacobi differentiator; see [`crate::baselines`].

// Small-matrix algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use algobs::{Estimate, Sample, StateEstimator};

/// Jacobi-weighted polynomial differentiator; see [`crate::baselines`].
#[derive(Clone, Debug)]
pub struct JacobiDifferentiator {
    /// Kernels for the first and second derivative at the window's end, oldest sample first.
    kernels: [Vec<f64>; 2],
    ring: Vec<f64>,
    head: usize,
    filled: usize,
    last_t: f64,
}

impl JacobiDifferentiator {
    /// Window `window` s at step `step` s, polynomial degree `degree` (>= 2), weight exponents
    /// `kappa`, `mu` (>= 0).
    pub fn new(window: f64, step: f64, degree: usize, kappa: f64, mu: f64) -> Self {
        let n = ((window / step).round() as usize).max(degree + 1);
        let m = degree + 1;
        // Weighted least squares in x = (tau - T)/T in [-1, 0]: value of d/dt and d2/dt2 at x = 0.
        let t_end = n as f64 * step;
        let mut ata = vec![vec![0.0; m]; m];
        let xs: Vec<f64> = (0..=n).map(|j| j as f64 / n as f64 - 1.0).collect();
        let ws: Vec<f64> = (0..=n)
            .map(|j| {
                let u = j as f64 / n as f64;
                // Strictly positive weights (the ends get a small one) keep the fit defined.
                (u.powf(kappa) * (1.0 - u).powf(mu)).max(1e-6)
            })
            .collect();
        for (x, w) in xs.iter().zip(&ws) {
            for r in 0..m {
                for c in 0..m {
                    ata[r][c] += w * x.powi(r as i32) * x.powi(c as i32);
                }
            }
        }
        let mut kernels = [vec![0.0; n + 1], vec![0.0; n + 1]];
        for (d, g) in [
            (0usize, {
                let mut g = vec![0.0; m];
                g[1] = 1.0 / t_end;
                g
            }),
            (1, {
                let mut g = vec![0.0; m];
                g[2] = 2.0 / (t_end * t_end);
                g
            }),
        ] {
            let coef = crate::linalg::cholesky_solve(&ata, &g).unwrap_or_else(|| vec![0.0; m]);
            for j in 0..=n {
                kernels[d][j] = ws[j] * (0..m).map(|r| coef[r] * xs[j].powi(r as i32)).sum::<f64>();
            }
        }
        Self {
            kernels,
            ring: vec![0.0; 2 * (n + 1)],
            head: 0,
            filled: 0,
            last_t: f64::NEG_INFINITY,
        }
    }
}

impl StateEstimator for JacobiDifferentiator {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() || s.t <= self.last_t {
            return Estimate::NOT_READY;
        }
        self.last_t = s.t;
        let n1 = self.kernels[0].len();
        self.ring[self.head] = s.position;
        self.ring[self.head + n1] = s.position;
        self.head = (self.head + 1) % n1;
        self.filled += 1;
        if self.filled < n1 {
            return Estimate::NOT_READY;
        }
        let w = &self.ring[self.head..self.head + n1];
        let r = w[n1 - 1];
        let d = |k: &[f64]| k.iter().zip(w).map(|(k, y)| k * (y - r)).sum::<f64>();
        Estimate::ready(d(&self.kernels[0]), d(&self.kernels[1]))
    }

    fn reset(&mut self) {
        self.filled = 0;
        self.head = 0;
        self.last_t = f64::NEG_INFINITY;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_differentiates_a_quadratic_exactly() {
        let mut j = JacobiDifferentiator::new(0.05, 1e-3, 2, 1.0, 1.0);
        for k in 0..200 {
            let t = k as f64 * 1e-3;
            let e = j.update(Sample::new(t, 3.0 + 2.0 * t + 5.0 * t * t, 0.0));
            if e.ready {
                assert!(
                    (e.velocity - (2.0 + 10.0 * t)).abs() < 1e-8,
                    "{t}: {}",
                    e.velocity
                );
                assert!((e.acceleration - 10.0).abs() < 1e-5);
            }
        }
    }
}
