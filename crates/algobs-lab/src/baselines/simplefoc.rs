//! SimpleFOC's sensor velocity and its low-pass filter; see [`crate::baselines`].
//!
//! Source: `simplefoc/Arduino-FOC` (read at commit 7f9c45fa, 2026-02-22):
//! `src/common/base_classes/Sensor.cpp`, `Sensor::getVelocity`: with `Ts` the time since the
//! angle last used for a velocity, nothing is updated when `Ts < min_elapsed_time` (100 us,
//! `Sensor.h`); otherwise, when the angle has changed (`|delta| > 1e-8`), `velocity = delta /
//! Ts` and the angle and its time become the new reference, and when it has not, the last
//! velocity is held and the reference kept (so at low speed the difference spans the time
//! between count changes). `src/common/lowpass_filter.cpp`, `LowPassFilter::operator()`: `y =
//! alpha y_prev + (1 - alpha) x`, `alpha = Tf / (Tf + dt)`, `dt` the time since the last call;
//! `FOCMotor` runs `LPF_velocity` on every loop with `Tf = DEF_VEL_FILTER_Tf = 5 ms`
//! (`defaults.h`). The velocity and the filter start at 0, the reference at the first angle
//! (`Sensor::init`). The firmware computes in `f32` from `micros()`; this is `f64` on the
//! samples' times.
//!
//! [`SimpleFocVelocity::every_sample`] instead differences every sample (`(theta_k -
//! theta_(k-1)) / (t_k - t_(k-1))`, held reference dropped): the textbook `delta theta / delta t`,
//! not the firmware. It reproduces the SimpleFOC row of the firmware scenario's reference
//! table (`tests/firmware.rs`, to 1 %); the firmware's held reference does not. At 8 kHz and
//! a few rad/s an 8192-count encoder changes by 0, 1 or 2 counts per sample, and the firmware's
//! `q / (time between count changes)`, held between changes, averages `1 / m` over the count
//! intervals `m`: it reads high by Jensen's inequality where the counts change every one or two
//! samples.

use algobs::{Estimate, Sample, StateEstimator};

/// SimpleFOC's velocity estimator; see the module documentation.
#[derive(Clone, Debug)]
pub struct SimpleFocVelocity {
    tf: f64,
    min_elapsed: f64,
    reference: Option<(f64, f64)>,
    raw: f64,
    filtered: f64,
    last_t: f64,
    every_sample: bool,
}

impl SimpleFocVelocity {
    /// SimpleFOC's default filter time constant (s), `DEF_VEL_FILTER_Tf`.
    pub const DEFAULT_TF: f64 = 0.005;

    /// The estimator with the low-pass time constant `tf` (s) and the default 100 us minimum
    /// elapsed time.
    pub fn new(tf: f64) -> Self {
        Self {
            tf,
            min_elapsed: 100e-6,
            reference: None,
            raw: 0.0,
            filtered: 0.0,
            last_t: 0.0,
            every_sample: false,
        }
    }

    /// The minimum time (s) between the angles of a velocity (`Sensor::min_elapsed_time`,
    /// default 100 us).
    pub fn with_min_elapsed(mut self, min_elapsed: f64) -> Self {
        self.min_elapsed = min_elapsed;
        self
    }

    /// Difference every sample instead of holding the reference until the angle changes.
    pub fn every_sample(mut self) -> Self {
        self.every_sample = true;
        self
    }
}

impl StateEstimator for SimpleFocVelocity {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() {
            return Estimate::NOT_READY;
        }
        let Some((t0, angle0)) = self.reference else {
            self.reference = Some((s.t, s.position));
            self.raw = 0.0;
            self.filtered = 0.0;
            self.last_t = s.t;
            return Estimate::ready(0.0, 0.0);
        };
        if s.t <= self.last_t {
            return Estimate::NOT_READY;
        }
        let ts = s.t - t0;
        if ts >= self.min_elapsed {
            let delta = s.position - angle0;
            if delta.abs() > 1e-8 || self.every_sample {
                self.raw = delta / ts;
                self.reference = Some((s.t, s.position));
            }
        }
        let dt = s.t - self.last_t;
        self.last_t = s.t;
        let alpha = self.tf / (self.tf + dt);
        self.filtered = alpha * self.filtered + (1.0 - alpha) * self.raw;
        // No acceleration estimate: 0 is reported (and not compared).
        Estimate::ready(self.filtered, 0.0)
    }

    fn reset(&mut self) {
        self.reference = None;
    }
}
