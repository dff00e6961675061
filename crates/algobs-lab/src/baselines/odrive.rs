//! ODrive v3's encoder PLL; see [`crate::baselines`].
//!
//! Source: `odriverobotics/ODrive`, `Firmware/MotorControl/encoder.cpp` (read at commit
//! f9b5419c, 2024-10-02): `Encoder::update_pll_gains` sets `pll_kp = 2 bandwidth`,
//! `pll_ki = 0.25 pll_kp^2` (critically damped), default `bandwidth = 1000` rad/s
//! (`encoder.hpp`); `Encoder::update` runs, every `current_meas_period` `dt`, in encoder counts:
//!
//! ```text
//! pos += dt vel                          (predict)
//! delta = count - floor(pos)             (discrete phase detector, "encoder model")
//! pos += dt kp delta
//! vel += dt ki delta
//! if |vel| < 0.5 dt ki { vel = 0 }       (snap to zero: "align delta-sigma on zero")
//! ```
//!
//! and reports `vel / cpr` (turns/s; here `vel q` in rad/s with `q = 2 pi / cpr`). The firmware
//! computes in `f32`; this is `f64` (the same arithmetic otherwise).
//!
//! [`OdrivePll::with_continuous_detector`] replaces `floor(pos)` by `pos` in the phase detector:
//! the textbook PLL, not the firmware. It reproduces the ODrive row of the firmware scenario's
//! reference table (`tests/firmware.rs`, to 2 %); the firmware's detector does not.

use algobs::{Estimate, Sample, StateEstimator};

/// ODrive v3's PLL velocity estimator; see the module documentation.
#[derive(Clone, Debug)]
pub struct OdrivePll {
    kp: f64,
    ki: f64,
    dt: f64,
    /// Radians per count.
    q: f64,
    pos: f64,
    vel: f64,
    started: bool,
    continuous: bool,
}

impl OdrivePll {
    /// ODrive's default bandwidth (rad/s), `encoder.hpp`.
    pub const DEFAULT_BANDWIDTH: f64 = 1000.0;

    /// The PLL with `bandwidth` (rad/s) run every `dt` s on an encoder of `cpr` counts per
    /// revolution (the sample's position, in rad, is read as the count `round(position / q)`).
    pub fn new(bandwidth: f64, dt: f64, cpr: f64) -> Self {
        let kp = 2.0 * bandwidth;
        Self {
            kp,
            ki: 0.25 * kp * kp,
            dt,
            q: 2.0 * core::f64::consts::PI / cpr,
            pos: 0.0,
            vel: 0.0,
            started: false,
            continuous: false,
        }
    }

    /// The phase detector `count - pos` instead of the firmware's `count - floor(pos)`.
    pub fn with_continuous_detector(mut self) -> Self {
        self.continuous = true;
        self
    }
}

impl StateEstimator for OdrivePll {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() {
            return Estimate::NOT_READY;
        }
        let count = (s.position / self.q).round();
        if !self.started {
            // As `Encoder::set_linear_count`: the estimate starts at the count, at rest.
            self.started = true;
            self.pos = count;
            self.vel = 0.0;
        }
        let dt = self.dt;
        self.pos += dt * self.vel;
        let delta = count
            - if self.continuous {
                self.pos
            } else {
                self.pos.floor()
            };
        self.pos += dt * self.kp * delta;
        self.vel += dt * self.ki * delta;
        if self.vel.abs() < 0.5 * dt * self.ki {
            self.vel = 0.0;
        }
        // No acceleration estimate: 0 is reported (and not compared).
        Estimate::ready(self.vel * self.q, 0.0)
    }

    fn reset(&mut self) {
        self.started = false;
    }
}
