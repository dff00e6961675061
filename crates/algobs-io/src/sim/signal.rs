//! Inputs and references as functions of time, with their exact derivatives.

/// The rest-to-rest Bezier polynomial of ERRATA, on `p` clamped to `[0, 1]`:
///
/// ```text
/// phi(p) = p^5 (252 - 1050 p + 1800 p^2 - 1575 p^3 + 700 p^4 - 126 p^5)
/// phi'(p) = 1260 p^4 (1 - p)^5,   phi''(p) = 1260 p^3 (1 - p)^4 (4 - 9 p)
/// ```
///
/// `phi(0) = 0`, `phi(1) = 1`, flat at both ends, steepest at `p = 4/9` (deliberately not
/// symmetric). Returns `(phi, dphi/dp, d2phi/dp2)`.
pub fn bezier(p: f64) -> (f64, f64, f64) {
    if p <= 0.0 {
        return (0.0, 0.0, 0.0);
    }
    if p >= 1.0 {
        return (1.0, 0.0, 0.0);
    }
    let q = 1.0 - p;
    let phi = p.powi(5)
        * (252.0 + p * (-1050.0 + p * (1800.0 + p * (-1575.0 + p * (700.0 - 126.0 * p)))));
    let d1 = 1260.0 * p.powi(4) * q.powi(5);
    let d2 = 1260.0 * p.powi(3) * q.powi(4) * (4.0 - 9.0 * p);
    (phi, d1, d2)
}

/// A signal of time: an open-loop input or a position reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Signal {
    /// A constant.
    Constant(f64),
    /// `offset + amplitude phi((t - t0)/(tf - t0))`, the rest-to-rest move of ERRATA.
    Bezier {
        /// Value before `t0`.
        offset: f64,
        /// Change from `t0` to `tf`.
        amplitude: f64,
        /// Start of the move (s).
        t0: f64,
        /// End of the move (s), after `t0`.
        tf: f64,
    },
    /// `offset + amplitude sin(2 pi frequency t + phase)`.
    Sine {
        /// Mean value.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency (Hz).
        frequency: f64,
        /// Phase (rad).
        phase: f64,
    },
}

impl Signal {
    /// The paper's open-loop input with amplitude `amplitude`: `0.8 + amplitude phi(t)` over `[0, 1] s`.
    pub fn paper_input(amplitude: f64) -> Self {
        Signal::Bezier {
            offset: 0.8,
            amplitude,
            t0: 0.0,
            tf: 1.0,
        }
    }

    /// Value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        self.eval(t).0
    }

    /// First derivative at `t`.
    pub fn derivative(&self, t: f64) -> f64 {
        self.eval(t).1
    }

    /// `(value, first derivative, second derivative)` at `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        match *self {
            Signal::Constant(c) => (c, 0.0, 0.0),
            Signal::Bezier {
                offset,
                amplitude,
                t0,
                tf,
            } => {
                let d = tf - t0;
                let (p, dp, ddp) = bezier((t - t0) / d);
                (
                    offset + amplitude * p,
                    amplitude * dp / d,
                    amplitude * ddp / (d * d),
                )
            }
            Signal::Sine {
                offset,
                amplitude,
                frequency,
                phase,
            } => {
                let w = 2.0 * core::f64::consts::PI * frequency;
                let (s, c) = libm::sincos(w * t + phase);
                (
                    offset + amplitude * s,
                    amplitude * w * c,
                    -amplitude * w * w * s,
                )
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bezier_is_rest_to_rest_and_its_derivatives_are_right() {
        assert_eq!(bezier(0.0), (0.0, 0.0, 0.0));
        let (p1, d1, dd1) = bezier(1.0 - 1e-12);
        assert!((p1 - 1.0).abs() < 1e-9 && d1.abs() < 1e-9 && dd1.abs() < 1e-9);
        // Steepest at 4/9.
        let (_, d, dd) = bezier(4.0 / 9.0);
        assert!(dd.abs() < 1e-9 && d > bezier(0.4).1 && d > bezier(0.5).1);
        for &p in &[0.1, 0.3, 0.5, 0.77] {
            let h = 1e-6;
            let num = (bezier(p + h).0 - bezier(p - h).0) / (2.0 * h);
            assert!((num - bezier(p).1).abs() < 1e-6, "{p}");
            let num2 = (bezier(p + h).1 - bezier(p - h).1) / (2.0 * h);
            assert!((num2 - bezier(p).2).abs() < 1e-5, "{p}");
        }
    }

    #[test]
    fn signals_scale_time_and_amplitude() {
        let s = Signal::Bezier {
            offset: 1.0,
            amplitude: 2.0,
            t0: 1.0,
            tf: 3.0,
        };
        assert_eq!(s.value(0.0), 1.0);
        assert_eq!(s.value(5.0), 3.0);
        assert!((s.derivative(2.0) - 2.0 * bezier(0.5).1 / 2.0).abs() < 1e-12);
        let w = Signal::Sine {
            offset: 0.0,
            amplitude: 2.0,
            frequency: 0.5,
            phase: 0.0,
        };
        assert!((w.derivative(0.0) - 2.0 * core::f64::consts::PI).abs() < 1e-12);
    }
}
