//! The finite-memory observer with its own storage (feature `alloc`).

use alloc::vec;
use alloc::vec::Vec;

use super::engine::Uniform;
use super::sliding::SlidingKernels;
use super::window::{direction_of, WindowObserver};
use super::WindowSlot;
use super::{FiniteMemoryConfig, FiniteMemoryKernels};
use crate::estimator::{Estimate, PerOutput, Sample, StateEstimator};
use crate::params::{in_range, ParamError};

/// The sliding-window observer; see the module documentation.
#[derive(Clone, Debug)]
pub struct FiniteMemoryObserver {
    config: FiniteMemoryConfig,
    /// The uniform kernels at the nominal step, for windows of at most [`KERNEL_SAMPLES`].
    kernels: Option<FiniteMemoryKernels>,
    engine: Engine,
    /// The most slots the causal observer's ring may grow to.
    ring_limit: usize,
    /// The uniform-grid sliding form of the kernels, for [`FiniteMemoryObserver::batch`].
    batch: Option<SlidingKernels>,
    restarts: u64,
}

/// How the observer computes: on the samples' own times (causal), or the precomputed kernels
/// of a uniform grid (the centred smoother, `lag > 0`).
// (One per observer, read at every sample: a box would only add an indirection.)
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug)]
enum Engine {
    Time(WindowObserver<Vec<WindowSlot>>),
    Lagged(Lagged),
}

/// The direct FIR of the precomputed kernels, for `lag > 0` (uniform grid only).
#[derive(Clone, Debug)]
struct Lagged {
    /// Positions, effective inputs and directions, each a ring of `N` stored twice (at `i` and
    /// `i + N`), so that the window is one contiguous slice.
    y: Vec<f64>,
    u: Vec<f64>,
    dir: Vec<f64>,
    /// Next write index in `0..N`.
    head: usize,
    /// Samples since the last (re)start.
    filled: usize,
    last_t: f64,
    /// Direction of the latest estimate (for the friction-switch model).
    direction: f64,
}

/// The most samples in a window for which the observer precomputes the uniform grid's
/// kernels (the uniform fast path, [`FiniteMemoryObserver::batch`], the centred smoother):
/// they take about 150 bytes per sample. Longer windows run on the samples' own times alone.
pub const KERNEL_SAMPLES: usize = 1 << 16;
/// The causal observer's first ring, at most this many slots (72 bytes each): a longer
/// window's ring grows as its samples arrive, so memory follows the data, not a setting.
pub const INITIAL_SLOTS: usize = 4096;
/// The most slots the causal observer's ring grows to when
/// [`FiniteMemoryConfig::max_samples`] is 0 (1.2 GB); beyond, a window that would need more
/// gives no estimate.
pub const MAX_SLOTS: usize = 1 << 24;

impl FiniteMemoryObserver {
    /// An observer for `config`, with the uniform kernels when its window holds at most
    /// [`KERNEL_SAMPLES`] samples at the nominal step (the centred smoother, `lag > 0`, needs
    /// them).
    pub fn new(config: FiniteMemoryConfig) -> Result<Self, ParamError> {
        config.validate()?;
        if config.samples() <= KERNEL_SAMPLES {
            return Ok(Self::with_kernels(FiniteMemoryKernels::new(config)?));
        }
        in_range(
            "lag (the centred smoother needs the uniform kernels: windows of at most 65536 samples at the step)",
            config.lag() as f64,
            0.0,
            0.0,
        )?;
        Ok(Self::causal(config, None))
    }

    /// An observer on precomputed kernels.
    pub fn with_kernels(kernels: FiniteMemoryKernels) -> Self {
        let c = *kernels.config();
        if c.lag() == 0 {
            return Self::causal(c, Some(kernels));
        }
        let n = kernels.len();
        let batch = SlidingKernels::fit(&kernels);
        Self {
            config: c,
            engine: Engine::Lagged(Lagged {
                y: vec![0.0; 2 * n],
                u: vec![0.0; 2 * n],
                dir: vec![0.0; 2 * n],
                head: 0,
                filled: 0,
                last_t: 0.0,
                direction: 0.0,
            }),
            kernels: Some(kernels),
            batch,
            ring_limit: 0,
            restarts: 0,
        }
    }

    /// The causal observer: a ring of [`FiniteMemoryConfig::capacity`] slots (at most
    /// [`INITIAL_SLOTS`], or the configuration's `max_samples`) that grows when samples arrive
    /// denser than it was sized for, up to `max_samples` (or [`MAX_SLOTS`]).
    fn causal(c: FiniteMemoryConfig, kernels: Option<FiniteMemoryKernels>) -> Self {
        let ring_limit = if c.max_samples() > 0 {
            c.max_samples()
        } else {
            MAX_SLOTS
        };
        let slots = c.capacity().min(INITIAL_SLOTS).min(ring_limit);
        let w = WindowObserver::new(c, vec![WindowSlot::default(); slots]).expect(
            "a validated configuration: its capacity holds at least MIN_SAMPLES + 1 samples",
        );
        let batch = kernels.as_ref().and_then(SlidingKernels::fit);
        let engine = Engine::Time(match (&batch, &kernels) {
            (Some(k), Some(kernels)) => {
                w.with_uniform(Uniform::new(k.clone(), c.step(), kernels.len()))
            }
            _ => w,
        });
        Self {
            config: c,
            kernels,
            engine,
            batch,
            ring_limit,
            restarts: 0,
        }
    }

    /// The kernels of the uniform grid at the configuration's step (the bound, the batch
    /// path and the centred smoother use them); `None` for a window of more than
    /// [`KERNEL_SAMPLES`] samples.
    pub fn kernels(&self) -> Option<&FiniteMemoryKernels> {
        self.kernels.as_ref()
    }

    /// The configuration.
    pub fn config(&self) -> &FiniteMemoryConfig {
        &self.config
    }

    /// The causal observer's ring: the most samples its window holds now (it grows as the
    /// samples demand; 0 for the smoother).
    pub fn capacity(&self) -> usize {
        match &self.engine {
            Engine::Time(w) => w.capacity(),
            Engine::Lagged(_) => 0,
        }
    }

    /// How many times the centred smoother (`lag > 0`) restarted at a step off its kernels'
    /// step (the causal observer never restarts by itself).
    pub fn restarts(&self) -> u64 {
        self.restarts
    }

    /// Samples that left the causal observer's window early because its ring could not grow
    /// (at [`MAX_SLOTS`] or the configuration's `max_samples`, or out of memory): the windows
    /// that miss one are not reported. 0 for the smoother.
    pub fn shortened(&self) -> u64 {
        match &self.engine {
            Engine::Time(w) => w.shortened(),
            Engine::Lagged(_) => 0,
        }
    }

    /// Samples in the current window (causal observer; the smoother's full window otherwise).
    pub fn window_samples(&self) -> usize {
        match &self.engine {
            Engine::Time(w) => w.window_samples(),
            Engine::Lagged(l) => l.filled.min(self.config.samples()),
        }
    }

    /// For the latest estimate, the standard deviations of velocity, acceleration and
    /// disturbance per unit of white position noise: the Cramer-Rao bound of the window on its
    /// own time stamps, which the causal observer attains (multiply by the noise's standard
    /// deviation). `None` before the first estimate, and for the smoother (see
    /// [`FiniteMemoryKernels::bound`]).
    pub fn bound_factors(&self) -> Option<PerOutput<f64>> {
        match &self.engine {
            Engine::Time(w) => w.bound_factors(),
            Engine::Lagged(_) => None,
        }
    }

    #[cold]
    fn restart(&mut self) {
        match &mut self.engine {
            Engine::Time(w) => w.reset(),
            Engine::Lagged(l) => {
                l.head = 0;
                l.filled = 0;
                l.direction = 0.0;
            }
        }
    }

    /// Whether the latest estimate came from the uniform kernels' sliding form (the window was
    /// a uniform grid at the nominal step) rather than the general sums; the two agree to
    /// rounding.
    pub fn serves_uniform_kernels(&self) -> bool {
        matches!(&self.engine, Engine::Time(w) if w.serves_uniform_kernels())
    }

    /// Whether the observer runs the O(1) sliding update (else it re-sums the window, or runs
    /// the smoother's direct FIR, at every sample).
    pub fn is_sliding(&self) -> bool {
        matches!(&self.engine, Engine::Time(w) if w.is_sliding())
    }

    /// Batch estimation of a uniformly sampled log at the kernels' step (structure of arrays,
    /// no friction-switch model, no restarts): see `SlidingKernels::batch` in `sliding.rs`. It is not the
    /// per-sample path (it agrees with it to rounding, about `1e-10`, on a uniform grid): the
    /// command line does not use it. `None` when the kernels have no sliding form.
    pub fn batch(&self, positions: &[f64], inputs: &[f64], out: [&mut [f64]; 3]) -> Option<usize> {
        self.batch.as_ref().map(|k| k.batch(positions, inputs, out))
    }

    /// Re-sum the window at every sample instead of sliding the sums (the reference for
    /// comparisons). An observer that has already run carries on without a break.
    pub fn force_direct(mut self) -> Self {
        if let Engine::Time(w) = &mut self.engine {
            w.force_direct();
        }
        self
    }
}

impl StateEstimator for FiniteMemoryObserver {
    fn update(&mut self, s: Sample) -> Estimate {
        self.update_with(s, None)
    }

    fn reset(&mut self) {
        self.restart();
    }

    fn bound_factors(&self) -> Option<PerOutput<f64>> {
        FiniteMemoryObserver::bound_factors(self)
    }
}

impl FiniteMemoryObserver {
    /// [`update`](StateEstimator::update) with the direction of motion at the new sample given
    /// by the caller (`+1`, `-1` or `0`) instead of taken from the latest estimate: for a
    /// smoother (`lag > 0`), whose own latest estimate is `lag` samples old, or when a better
    /// direction is known (from an encoder's count direction, or a first pass over a log).
    pub fn update_with_direction(&mut self, s: Sample, direction: f64) -> Estimate {
        self.update_with(s, Some(direction.clamp(-1.0, 1.0)))
    }

    #[inline(always)] // (into `update` and `update_with_direction`: no call in between)
    fn update_with(&mut self, s: Sample, given_direction: Option<f64>) -> Estimate {
        match &mut self.engine {
            Engine::Time(w) => {
                w.make_room(s.t, self.ring_limit);
                match given_direction {
                    Some(d) => w.update_with_direction(s, d),
                    None => w.update(s),
                }
            }
            Engine::Lagged(_) => self.update_lagged(s, given_direction),
        }
    }

    /// The centred smoother's update: the direct FIR of the uniform kernels, restarting at a
    /// step more than 10 % off the kernels' step.
    fn update_lagged(&mut self, s: Sample, given_direction: Option<f64>) -> Estimate {
        let cfg = self.config;
        let (Engine::Lagged(l), Some(kernels)) = (&mut self.engine, &self.kernels) else {
            return Estimate::NOT_READY;
        };
        let n = kernels.len();
        if !s.is_finite() {
            return Estimate::NOT_READY;
        }
        let direction = given_direction.unwrap_or(l.direction);
        if l.filled > 0 {
            let dt = s.t - l.last_t;
            if dt <= 0.0 {
                return Estimate::NOT_READY;
            }
            if (dt - cfg.step()).abs() > 0.1 * cfg.step() {
                l.head = 0;
                l.filled = 0;
                l.direction = 0.0;
                self.restarts += 1;
            }
        }
        l.last_t = s.t;
        let u = s.input - cfg.coulomb() / cfg.params().a() * direction;
        let head = l.head;
        let next = if head + 1 == n { 0 } else { head + 1 };
        for (ring, v) in [
            (&mut l.y, s.position),
            (&mut l.u, u),
            (&mut l.dir, direction),
        ] {
            ring[head] = v;
            ring[head + n] = v;
        }
        l.head = next;
        l.filled = l.filled.saturating_add(1);
        if l.filled < n {
            return Estimate::NOT_READY;
        }
        let mut out = direct_fir(kernels, &l.y[next..next + n], &l.u[next..next + n]);
        if l.filled == n && cfg.coulomb() > 0.0 && given_direction.is_none() {
            // As for the causal observer: backfill the first window's unknown directions.
            let d1 = direction_of(out[0], cfg.direction_threshold());
            if d1 != 0.0 {
                let shift = -cfg.coulomb() / cfg.params().a() * d1;
                for i in 0..2 * n {
                    if l.dir[i] == 0.0 {
                        l.dir[i] = d1;
                        l.u[i] += shift;
                    }
                }
                out = direct_fir(kernels, &l.y[next..next + n], &l.u[next..next + n]);
            }
        }
        let [velocity, acceleration, constant] = out;
        l.direction = direction_of(velocity, cfg.direction_threshold());
        // The switch model's friction at the estimate's sample plus the constant part.
        let friction = if cfg.coulomb() == 0.0 {
            0.0
        } else {
            let at = l.head + n - 1 - cfg.lag();
            cfg.coulomb() * l.dir[if at < n { at } else { at - n }]
        };
        Estimate::ready(velocity, acceleration).with_disturbance(constant + friction)
    }
}

/// The direct FIR over a full window (oldest first): positions relative to the newest, so that
/// a constant added to them changes nothing. (With a lag, the estimate is for the sample `lag`
/// steps before the newest.)
fn direct_fir(kernels: &FiniteMemoryKernels, ys: &[f64], us: &[f64]) -> [f64; 3] {
    let reference = ys[ys.len() - 1];
    core::array::from_fn(|q| {
        let (kp, ki) = (&kernels.raw().0[q], &kernels.raw().1[q]);
        kp.iter()
            .zip(ys)
            .zip(ki.iter().zip(us))
            .map(|((k, y), (m, u))| k * (y - reference) + m * u)
            .sum()
    })
}

#[cfg(test)]
#[path = "ring_tests.rs"]
mod tests;

#[cfg(test)]
#[path = "startup_tests.rs"]
mod startup_tests;
