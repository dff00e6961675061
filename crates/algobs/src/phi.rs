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

/// The exact sampled model over one step `h`, for the state `(theta, theta', Gamma)` with a
/// constant `Gamma`:
///
/// ```text
/// x[k+1] = F x[k] + w,   F = [[1, h phi1, -h^2 phi2], [0, e^(-B h), -h phi1], [0, 0, 1]]
/// w = G0 u[k+1]                          (input held over the step, carried by sample k+1)
/// w = (G0 - G1) u[k] + G1 u[k+1]         (input linear over the step)
/// G0 = A h (h phi2, phi1, 0),   G1 = A h (h phi3, phi2, 0)
/// ```
///
/// with `phi_k = phi_k(B h)` as above: one source for the finite-memory kernels, the
/// growing-window observer and the Kalman baseline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepModel {
    /// `F`.
    pub(crate) f: [[f64; 3]; 3],
    /// `F^-1` (upper triangular, in closed form).
    pub(crate) f_inv: [[f64; 3]; 3],
    /// `G0` (position and velocity parts).
    pub(crate) g0: [f64; 2],
    /// `G1` (position and velocity parts).
    pub(crate) g1: [f64; 2],
}

impl StepModel {
    /// The model of `theta'' + B theta' + Gamma = A u` over a step `h`.
    pub fn new(a: f64, b: f64, h: f64) -> Self {
        let [e, p1, p2, p3] = phi_0123(b * h);
        let (fa, fb, fc) = (h * p1, -h * h * p2, -h * p1);
        Self {
            f: [[1.0, fa, fb], [0.0, e, fc], [0.0, 0.0, 1.0]],
            f_inv: [
                [1.0, -fa / e, fa * fc / e - fb],
                [0.0, 1.0 / e, -fc / e],
                [0.0, 0.0, 1.0],
            ],
            g0: [a * h * h * p2, a * h * p1],
            g1: [a * h * h * p3, a * h * p2],
        }
    }

    /// The transition matrix `F` of the state `(theta, theta', Gamma)` over the step.
    pub fn transition(&self) -> [[f64; 3]; 3] {
        self.f
    }

    /// `F^-1` (upper triangular, in closed form).
    pub fn inverse(&self) -> [[f64; 3]; 3] {
        self.f_inv
    }

    /// The input gains `(G0, G1)` (position and velocity parts) of the docs above.
    pub fn input_gains(&self) -> ([f64; 2], [f64; 2]) {
        (self.g0, self.g1)
    }

    /// The input's effect `w` over the step from the sample with input `u_prev` to the one with
    /// input `u`.
    pub fn input_effect(&self, model: crate::InputModel, u_prev: f64, u: f64) -> [f64; 3] {
        match model {
            crate::InputModel::ZeroOrderHold => [self.g0[0] * u, self.g0[1] * u, 0.0],
            crate::InputModel::Smooth => [
                (self.g0[0] - self.g1[0]) * u_prev + self.g1[0] * u,
                (self.g0[1] - self.g1[1]) * u_prev + self.g1[1] * u,
                0.0,
            ],
        }
    }
}

/// `1/(j + 3)!` for `j = 0..14`: the series of `phi_3(-x)`.
const PHI3_SERIES: [f64; 14] = {
    let mut c = [0.0; 14];
    let mut fact = 6.0;
    let mut j = 0;
    while j < 14 {
        c[j] = 1.0 / fact;
        fact *= (j + 4) as f64;
        j += 1;
    }
    c
};

/// `(phi_0, phi_1, phi_2, phi_3)` at `-x`, `x >= 0`, without divisions for `x < 0.5`: the series
/// of `phi_3` (14 terms: the first left out, `0.5^14/17!`, is below `1e-19`), then the
/// recurrence `phi_k(-x) = 1/k! - x phi_(k+1)(-x)` downwards (stable: each step multiplies the
/// error by `x`). From `x = 0.5` on, [`phi`].
pub fn phi_0123(x: f64) -> [f64; 4] {
    if x < 0.5 {
        let mut p3 = PHI3_SERIES[13];
        for c in PHI3_SERIES[..13].iter().rev() {
            p3 = c - x * p3;
        }
        let p2 = 0.5 - x * p3;
        let p1 = 1.0 - x * p2;
        [1.0 - x * p1, p1, p2, p3]
    } else {
        [libm::exp(-x), phi(1, x), phi(2, x), phi(3, x)]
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
        // F^-1 F = I, and the step model matches a fine integration of a constant input.
        let m = StepModel::new(61.14, 15.14, 1e-3);
        for i in 0..3 {
            for j in 0..3 {
                let v: f64 = (0..3).map(|k| m.f_inv[i][k] * m.f[k][j]).sum();
                assert!((v - if i == j { 1.0 } else { 0.0 }).abs() < 1e-12);
            }
        }
        let (mut th, mut om, n) = (0.0f64, 0.0f64, 100_000);
        let dt = 1e-3 / n as f64;
        for _ in 0..n {
            let acc = 61.14 * 1.0 - 15.14 * om - 2.0;
            th += om * dt + 0.5 * acc * dt * dt;
            om += acc * dt;
        }
        let w = m.input_effect(crate::InputModel::ZeroOrderHold, 0.0, 1.0);
        // From rest with Gamma = 2: x = F (0, 0, 2) + w.
        let x = [m.f[0][2] * 2.0 + w[0], m.f[1][2] * 2.0 + w[1]];
        assert!(
            (x[0] - th).abs() < 1e-9 && (x[1] - om).abs() < 1e-6,
            "{x:?} vs {th} {om}"
        );
        // The division-free phi_0..3 against the series/closed forms of `phi`.
        for &x in &[0.0, 1e-9, 1e-3, 0.015, 0.1, 0.3, 0.4999, 0.5, 2.0] {
            let q = phi_0123(x);
            assert!((q[0] - libm::exp(-x)).abs() < 2e-16, "{x}");
            for k in 1..4 {
                let p = phi(k, x);
                assert!(
                    (q[k as usize] - p).abs() < 4e-16 * p,
                    "{x} {k}: {} {p}",
                    q[k as usize]
                );
            }
        }
        // Continuity across the switch from series to closed form at x = 0.5.
        for k in 1..4 {
            assert!((phi(k, 0.5 - 1e-12) - phi(k, 0.5 + 1e-12)).abs() < 1e-12);
        }
    }
}
