//! Causal fourth-order quadrature on non-uniform samples.
//!
//! The algebraic observer integrates products of polynomials in time with the sampled position
//! and input. On a sampled signal the integral over the latest interval `[a, b]` is approximated
//! by integrating the cubic that interpolates the last four samples (Lagrange interpolation on
//! arbitrary, strictly increasing nodes). On uniform nodes this is the three-step Adams-Moulton
//! rule `h/24 (f[k-3] - 5 f[k-2] + 19 f[k-1] + 9 f[k])`; the local error is `O(h^5)`, the
//! global error of a running integral `O(h^4)`, so at 200 Hz (`h = 5 ms`) a smooth integrand is
//! integrated to a relative accuracy of about `1e-9`. The rule is exact for cubics on any nodes,
//! which is what the tests check, and it uses no future sample, so it adds no delay.
//!
//! Besides `int_a^b f(r) dr` the same interpolant gives `int_a^b (b - r) f(r) dr`, which is what
//! a second integrator in a chain needs over one step: if `z' = f` then
//! `int_a^b z(s) ds = (b - a) z(a) + int_a^b (b - r) f(r) dr`.

/// Weights of the four nodes for `int_a^b f` (`w`) and `int_a^b (b - r) f(r) dr` (`u`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicWeights {
    /// `int_a^b f(r) dr ~ sum_j w[j] f(nodes[j])`.
    pub w: [f64; 4],
    /// `int_a^b (b - r) f(r) dr ~ sum_j u[j] f(nodes[j])`.
    pub u: [f64; 4],
}

impl CubicWeights {
    /// Weights over `[a, b]` of the cubic through `nodes` (distinct; they need not contain `a`
    /// or `b`, but accuracy is best when `[a, b]` lies within or next to them).
    ///
    /// The computation is done in the local variable `x = r - b`, so the result is as accurate
    /// for nodes near `t = 10^4 s` as near `t = 0`.
    pub fn new(nodes: [f64; 4], a: f64, b: f64) -> Self {
        let x = [nodes[0] - b, nodes[1] - b, nodes[2] - b, nodes[3] - b];
        let alpha = a - b;
        // P[n] = int_alpha^0 x^n dx = -alpha^(n+1)/(n+1), for n = 0..=4.
        let mut pw = [0.0; 5];
        let mut ap = alpha;
        for (n, p) in pw.iter_mut().enumerate() {
            *p = -ap / (n as f64 + 1.0);
            ap *= alpha;
        }
        let mut w = [0.0; 4];
        let mut u = [0.0; 4];
        for j in 0..4 {
            // Roots of the j-th Lagrange basis polynomial: the other three nodes.
            let mut r = [0.0; 3];
            let mut i = 0;
            let mut den = 1.0;
            for (m, &xm) in x.iter().enumerate() {
                if m != j {
                    r[i] = xm;
                    i += 1;
                    den *= x[j] - xm;
                }
            }
            let s1 = r[0] + r[1] + r[2];
            let s2 = r[0] * r[1] + r[0] * r[2] + r[1] * r[2];
            let s3 = r[0] * r[1] * r[2];
            // l_j(x) den = x^3 - s1 x^2 + s2 x - s3.
            w[j] = (pw[3] - s1 * pw[2] + s2 * pw[1] - s3 * pw[0]) / den;
            // (b - r) = -x.
            u[j] = -(pw[4] - s1 * pw[3] + s2 * pw[2] - s3 * pw[1]) / den;
        }
        CubicWeights { w, u }
    }

    /// `sum_j w[j] f[j]`.
    #[inline]
    pub fn integral(&self, f: &[f64; 4]) -> f64 {
        self.w[0] * f[0] + self.w[1] * f[1] + self.w[2] * f[2] + self.w[3] * f[3]
    }

    /// `sum_j u[j] f[j]`.
    #[inline]
    pub fn lever_integral(&self, f: &[f64; 4]) -> f64 {
        self.u[0] * f[0] + self.u[1] * f[1] + self.u[2] * f[2] + self.u[3] * f[3]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn poly(c: &[f64; 4], r: f64) -> f64 {
        c[0] + r * (c[1] + r * (c[2] + r * c[3]))
    }

    #[test]
    fn uniform_nodes_give_adams_moulton() {
        let h = 1e-3;
        let q = CubicWeights::new(
            [7.0, 7.0 + h, 7.0 + 2.0 * h, 7.0 + 3.0 * h],
            7.0 + 2.0 * h,
            7.0 + 3.0 * h,
        );
        let am = [1.0, -5.0, 19.0, 9.0];
        for (w, am) in q.w.iter().zip(am) {
            assert!((w - am * h / 24.0).abs() < 1e-15, "{:?}", q.w);
        }
    }

    #[test]
    fn exact_for_cubics_on_nonuniform_nodes() {
        let nodes = [0.3, 0.31, 0.327, 0.3301];
        let c = [0.7, -2.0, 5.0, 11.0];
        let f = nodes.map(|r| poly(&c, r));
        for (a, b) in [
            (nodes[2], nodes[3]),
            (nodes[0], nodes[1]),
            (nodes[1], nodes[2]),
        ] {
            let q = CubicWeights::new(nodes, a, b);
            // int_a^b f and int_a^b (b - r) f(r) dr, exactly, from the antiderivatives.
            let big_f = |r: f64| {
                c[0] * r + c[1] * r * r / 2.0 + c[2] * r.powi(3) / 3.0 + c[3] * r.powi(4) / 4.0
            };
            // int (b - r) f = b F(r) - int r f.
            let rf = |r: f64| {
                c[0] * r * r / 2.0
                    + c[1] * r.powi(3) / 3.0
                    + c[2] * r.powi(4) / 4.0
                    + c[3] * r.powi(5) / 5.0
            };
            let exact_w = big_f(b) - big_f(a);
            let exact_u = b * exact_w - (rf(b) - rf(a));
            assert!(
                (q.integral(&f) - exact_w).abs() < 1e-13 * exact_w.abs().max(1e-3),
                "{} {}",
                q.integral(&f),
                exact_w
            );
            assert!(
                (q.lever_integral(&f) - exact_u).abs() < 1e-12 * exact_u.abs().max(1e-6),
                "{} {}",
                q.lever_integral(&f),
                exact_u
            );
        }
    }

    #[test]
    fn fourth_order_on_a_smooth_function() {
        // Running integral of cos over [0, 1]: error falls ~16x when h halves.
        let err = |n: usize| {
            let h = 1.0 / n as f64;
            let t: [f64; 4] = [0.0, h, 2.0 * h, 3.0 * h];
            let mut total = 0.0;
            for i in 1..=3 {
                let q = CubicWeights::new(t, t[i - 1], t[i]);
                total += q.integral(&t.map(libm::cos));
            }
            for k in 4..=n {
                let nodes = [
                    (k - 3) as f64 * h,
                    (k - 2) as f64 * h,
                    (k - 1) as f64 * h,
                    k as f64 * h,
                ];
                let q = CubicWeights::new(nodes, nodes[2], nodes[3]);
                total += q.integral(&nodes.map(libm::cos));
            }
            (total - libm::sin(1.0)).abs()
        };
        let (e1, e2) = (err(50), err(100));
        assert!(e1 / e2 > 12.0 && e1 / e2 < 20.0, "ratio {}", e1 / e2);
        assert!(e2 < 1e-9);
    }
}
