//! moteus' position-source PLL; see [`crate::baselines`].
//!
//! Source: `mjbots/moteus`, `fw/motor_position.h` (read at commit db1a7623, 2026-06-25):
//! `MotorPosition::ISR_Update`, at every update of a source,
//!
//! ```text
//! error = measured - filtered
//! integral += dt ki error
//! velocity = integral + kp error
//! filtered += dt velocity
//! ```
//!
//! and reports the integral as the velocity (`MotorPosition::ISR_Update`:
//! `status_.velocity = (output_status.integral - hall_bias_est) * output_cpr_scale_`; the
//! hall bias is zero for an encoder),
//! with `kp = 2 zeta w_n`, `ki = w_n^2`, `zeta = 1`; the first update snaps `filtered` to the
//! measurement with zero velocity. The firmware before commit 21766344 (2025-07-21, "Fix the
//! encoder filter frequency to actually be the 3dB cutoff") took `w = 2 pi pll_filter_hz`
//! (`kp = 2 w`, `ki = w^2`), which is the parametrisation here (`frequency` = 100 Hz: `w =
//! 628 rad/s`); the current firmware takes `pll_filter_hz` as the -3 dB frequency, `w_n = 2 pi
//! pll_filter_hz / 2.48`, so this default is `pll_filter_hz = 248` there. Its velocity limit (one
//! revolution in 8 samples) never acts here. The firmware computes in `f32`; this is `f64`.

use algobs::{Estimate, Sample, StateEstimator};

/// moteus' PLL velocity estimator; see the module documentation.
#[derive(Clone, Debug)]
pub struct MoteusPll {
    kp: f64,
    ki: f64,
    filtered: f64,
    integral: f64,
    last_t: Option<f64>,
}

impl MoteusPll {
    /// The natural frequency of the comparison's default (Hz).
    pub const DEFAULT_FREQUENCY: f64 = 100.0;

    /// The PLL of natural frequency `frequency` Hz: `w = 2 pi frequency`, `kp = 2 w`, `ki = w^2`.
    pub fn new(frequency: f64) -> Self {
        let w = 2.0 * core::f64::consts::PI * frequency;
        Self {
            kp: 2.0 * w,
            ki: w * w,
            filtered: 0.0,
            integral: 0.0,
            last_t: None,
        }
    }
}

impl StateEstimator for MoteusPll {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() {
            return Estimate::NOT_READY;
        }
        let Some(last) = self.last_t.filter(|&l| s.t > l) else {
            if self.last_t.is_some() {
                return Estimate::NOT_READY;
            }
            // First update: snap to the position, at rest.
            self.last_t = Some(s.t);
            self.filtered = s.position;
            self.integral = 0.0;
            return Estimate::ready(0.0, 0.0);
        };
        let dt = s.t - last;
        self.last_t = Some(s.t);
        let error = s.position - self.filtered;
        self.integral += dt * self.ki * error;
        let velocity = self.integral + self.kp * error;
        self.filtered += dt * velocity;
        // The reported velocity is the integral; no acceleration estimate: 0 is reported (and
        // not compared).
        Estimate::ready(self.integral, 0.0)
    }

    fn reset(&mut self) {
        self.last_t = None;
    }
}
