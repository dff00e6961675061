//! The single-precision finite-memory observer on a log: what a controller computes.
//!
//! [`algobs::FiniteMemoryF32`] takes what a controller has (the step since the previous
//! sample, the position's change, the input, all `f32`), never an absolute `f32` time. On a
//! log the pipeline has absolute `f64` times and positions; [`F32OnSamples`] turns each sample
//! into the controller's numbers (`dt = (t_k - t_(k-1)) as f32`, `dy = (y_k - y_(k-1)) as f32`,
//! the input as `f32`: the rounding a controller's own arithmetic would do with a timer's and
//! an encoder's increments) and the estimates back into `f64`, so `estimate --precision f32`
//! shows on a user's own log what the firmware will compute.

use algobs::{
    Estimate, FiniteMemoryConfig, FiniteMemoryF32, ParamError, Sample, SlotF32, StateEstimator,
};

/// [`FiniteMemoryF32`] behind the streaming trait (see the module docs), on a ring of
/// [`FiniteMemoryConfig::capacity`] slots (any steps down to half the nominal one).
#[derive(Clone, Debug)]
pub struct F32OnSamples {
    observer: FiniteMemoryF32<Vec<SlotF32>>,
    /// Time and position of the previous accepted sample.
    prev: Option<(f64, f64)>,
}

impl F32OnSamples {
    /// The observer for `config` (causal, `B T <= 3`).
    pub fn new(config: FiniteMemoryConfig) -> Result<Self, ParamError> {
        let ring = vec![SlotF32::default(); config.capacity()];
        Ok(Self {
            observer: FiniteMemoryF32::new(config, ring)?,
            prev: None,
        })
    }
}

impl StateEstimator for F32OnSamples {
    fn update(&mut self, s: Sample) -> Estimate {
        if !s.is_finite() {
            return Estimate::NOT_READY;
        }
        let (dt, dy) = match self.prev {
            Some((t, y)) => ((s.t - t) as f32, (s.position - y) as f32),
            None => (0.0, 0.0),
        };
        // The observer rejects a step that is not positive in f32 (and changes nothing; both
        // numbers are finite here).
        if self.prev.is_some() && dt <= 0.0 {
            return Estimate::NOT_READY;
        }
        self.prev = Some((s.t, s.position));
        match self.observer.update(dt, dy, s.input as f32) {
            Some(o) => Estimate::ready(o.velocity as f64, o.acceleration as f64)
                .with_disturbance(o.disturbance as f64),
            None => Estimate::NOT_READY,
        }
    }

    fn reset(&mut self) {
        self.observer.reset();
        self.prev = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use algobs::{FiniteMemoryObserver, MotorParams};

    #[test]
    fn follows_the_f64_observer_and_resets() {
        let config = FiniteMemoryConfig::new(MotorParams::PAPER, 0.05, 1e-3);
        let mut single = F32OnSamples::new(config).unwrap();
        let mut double = FiniteMemoryObserver::new(config).unwrap();
        let sample = |k: usize| {
            let t = 1e3 + k as f64 * 1e-3;
            Sample::new(t, 50.0 + (3.0 * t).sin(), 0.5 * (2.0 * t).cos())
        };
        for round in 0..2 {
            let mut ready = 0;
            for k in 0..300 {
                let (a, b) = (single.update(sample(k)), double.update(sample(k)));
                assert_eq!(a.ready, b.ready, "round {round}, sample {k}");
                if a.ready {
                    ready += 1;
                    assert!((a.velocity - b.velocity).abs() < 1e-4, "{a:?} {b:?}");
                }
            }
            assert_eq!(ready, 250);
            // A repeated time is rejected, as by the f64 observer.
            assert!(!single.update(sample(299)).ready);
            single.reset();
            double.reset();
        }
    }
}
