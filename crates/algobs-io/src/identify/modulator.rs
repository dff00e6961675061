//! The modulating functions `w(u) = u^a (1 - u)^b` on a window `[a, a + T]`, `u = (s - a)/T`:
//! `w` and `w'` vanish at both ends (`a, b >= 2`), so that integrating the model against `w`
//! and moving the derivatives onto it by parts leaves no initial condition (the parent
//! module's equation). Each window uses the symmetric member `(u (1 - u))^m` and two skewed
//! ones, `u^(m-1) (1-u)^(m+2)` and `u^(m+2) (1-u)^(m-1)` ([`modulators`]), so that it gives
//! three equations. The derivatives in `s` are those in `u` over powers of `T`
//! (`w'(s) = dw/du / T`, `w''(s) = d2w/du2 / T^2`).

fn binomial(n: u32, k: u32) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

/// A modulating function `w(u) = u^a (1 - u)^b` on `[0, 1]` (`a, b >= 2`, so that `w` and
/// `w'` vanish at both ends).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Modulator {
    /// Exponent of `u`.
    pub a: u32,
    /// Exponent of `1 - u`.
    pub b: u32,
}

impl Modulator {
    /// `(w, dw/du, d2w/du2)` at `u`.
    pub fn eval(&self, u: f64) -> (f64, f64, f64) {
        let (a, b) = (self.a as i32, self.b as i32);
        let (af, bf) = (a as f64, b as f64);
        let v = 1.0 - u;
        let pw = |x: f64, e: i32| if e < 0 { 0.0 } else { x.powi(e) };
        let w = pw(u, a) * pw(v, b);
        let d1 = af * pw(u, a - 1) * pw(v, b) - bf * pw(u, a) * pw(v, b - 1);
        let d2 = af * (af - 1.0) * pw(u, a - 2) * pw(v, b)
            - 2.0 * af * bf * pw(u, a - 1) * pw(v, b - 1)
            + bf * (bf - 1.0) * pw(u, a) * pw(v, b - 2);
        (w, d1, d2)
    }

    /// `d3w/du3` at `u`: `sum_i C(3,i) (u^a)^(i) ((1-u)^b)^(3-i)` (Leibniz), with
    /// `(u^a)^(i) = a!/(a-i)! u^(a-i)` and `((1-u)^b)^(k) = (-1)^k b!/(b-k)! (1-u)^(b-k)`.
    pub fn third(&self, u: f64) -> f64 {
        let falling = |n: u32, k: u32| (0..k).fold(1.0, |acc, i| acc * (n as f64 - i as f64));
        let pw = |x: f64, n: u32, k: u32| if k > n { 0.0 } else { x.powi((n - k) as i32) };
        (0..=3u32)
            .map(|i| {
                let k = 3 - i;
                binomial(3, i)
                    * falling(self.a, i)
                    * pw(u, self.a, i)
                    * if k % 2 == 0 { 1.0 } else { -1.0 }
                    * falling(self.b, k)
                    * pw(1.0 - u, self.b, k)
            })
            .sum()
    }

    /// `int_0^u w`: `sum_i C(b,i) (-1)^i u^(a+i+1)/(a+i+1)`.
    pub fn antiderivative(&self, u: f64) -> f64 {
        (0..=self.b)
            .map(|i| {
                binomial(self.b, i)
                    * if i % 2 == 0 { 1.0 } else { -1.0 }
                    * u.powi((self.a + i + 1) as i32)
                    / (self.a + i + 1) as f64
            })
            .sum()
    }
}

/// The modulating functions of each window: one symmetric, two skewed, so that a window gives
/// three independent equations even when the data in it is symmetric (a periodic input whose
/// period matches the windows would otherwise make every window the mirror of the next).
pub fn modulators(order: u32) -> [Modulator; 3] {
    [
        Modulator { a: order, b: order },
        Modulator {
            a: order - 1,
            b: order + 2,
        },
        Modulator {
            a: order + 2,
            b: order - 1,
        },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn modulating_functions_vanish_with_their_slope_and_integrate_right() {
        for md in modulators(4)
            .into_iter()
            .chain([Modulator { a: 2, b: 2 }, Modulator { a: 3, b: 5 }])
        {
            let (w0, d0, _) = md.eval(0.0);
            let (w1, d1, _) = md.eval(1.0);
            assert_eq!((w0, d0, w1, d1), (0.0, 0.0, 0.0, 0.0));
            let n = 100_000;
            let s: f64 = (0..n)
                .map(|i| md.eval((i as f64 + 0.5) / n as f64).0)
                .sum::<f64>()
                / n as f64;
            assert!((md.antiderivative(1.0) - s).abs() < 1e-10, "{md:?}");
            let (u, e) = (0.3, 1e-6);
            let num1 = (md.eval(u + e).0 - md.eval(u - e).0) / (2.0 * e);
            let num2 = (md.eval(u + e).1 - md.eval(u - e).1) / (2.0 * e);
            let num3 = (md.eval(u + e).2 - md.eval(u - e).2) / (2.0 * e);
            assert!(
                (num3 - md.third(u)).abs() < 1e-4 * (1.0 + num3.abs()),
                "{md:?}"
            );
            assert!(
                (num1 - md.eval(u).1).abs() < 1e-6 && (num2 - md.eval(u).2).abs() < 1e-5,
                "{md:?}"
            );
        }
    }
}
