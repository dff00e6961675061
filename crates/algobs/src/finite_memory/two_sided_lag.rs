//! The two-sided estimate as a stream: [`two_sided_refined`]'s numbers, sample by sample, in
//! memory bounded by the window, a fixed lag behind (feature `alloc`).
//!
//! ## What it needs
//! The estimate at `t_k` uses the samples with `|t_i - t_k| <= T/2` (`two_sided.rs`), so it
//! can be given as soon as a sample later than `t_k + T/2` arrives: a lag of `T/2` and a ring
//! of the samples of one window. With a Coulomb coefficient the switch model needs the
//! direction of motion at every sample of the window, future ones too. [`two_sided_refined`]
//! takes them from a first guess (the caller's: the causal estimate's, available at each
//! sample) and re-estimates `passes` times with the directions of the previous pass. Pass
//! `j + 1` at `t_k` needs pass `j`'s directions up to `t_k + T/2`, which pass `j` gives at
//! `t_k + T`: so the passes are stages of a cascade, each `T/2` behind the one before, and
//! the stream's lag is `(passes + 1) T/2` with a window of samples (up to two, see Cost) per
//! stage. Without a Coulomb coefficient there is one stage.
//!
//! ## Equality with the batch form
//! Each stage builds its slots and fits its windows with the same code as [`two_sided`]
//! (`two_sided::Fitter`), on the same samples with the same directions (a sample without an
//! estimate keeps the direction it came with, as in [`two_sided_refined`]); so the stream's
//! estimates equal the batch form's bit for bit (tested). A segment (consecutive samples
//! without a restart) ends with [`TwoSidedLag::finish`], which gives the last samples their
//! estimates from the half windows that exist, as the batch form does at a log's end.
//!
//! ## Cost
//! Each estimate re-sums its window, `O(N)` per sample and stage, like the batch form. The
//! ring holds the samples from the oldest pending one's window on (dropped in halves, so up
//! to two windows of samples): its size follows the samples' rate, not the log's length.
//!
//! ```
//! use algobs::finite_memory::{two_sided_refined, TwoSidedLag};
//! use algobs::{FiniteMemoryConfig, MotorParams, Sample};
//!
//! let config = FiniteMemoryConfig::new(MotorParams::PAPER, 0.05, 1e-3);
//! let samples: Vec<Sample> = (0..400)
//!     .map(|k| {
//!         let t = k as f64 * 1e-3;
//!         Sample::new(t, 0.3 * t * t, 0.5)
//!     })
//!     .collect();
//! let mut lag = TwoSidedLag::new(&config, 2).unwrap();
//! let mut streamed = Vec::new();
//! for s in &samples {
//!     lag.push(*s, 0.0, &mut |e| streamed.push(e)).unwrap();
//! }
//! assert!(streamed.len() < samples.len()); // the last T/2 is still pending
//! lag.finish(&mut |e| streamed.push(e)).unwrap();
//! let batch = two_sided_refined(&config, &samples, &vec![0.0; 400], 2).unwrap();
//! assert_eq!(streamed, batch);
//! ```

use alloc::vec::Vec;

use super::two_sided::{crossing, Fitter, Slot};
use super::window::direction_of;
#[cfg(doc)]
use super::{two_sided, two_sided_refined};
use super::{FiniteMemoryConfig, TwoSidedEstimate};
use crate::estimator::Sample;
use crate::params::ParamError;

/// One pass of the two-sided estimate over a stream: a ring of slots, the oldest sample
/// still without an estimate, and the fitter.
#[derive(Clone, Debug)]
struct Stage {
    fitter: Fitter,
    /// The slots from the first the pending sample's window may need.
    ring: Vec<Slot>,
    /// `ring[0]`'s position among the segment's samples; the next sample to estimate.
    base: usize,
    next: usize,
    /// The previous pass's velocity at the newest sample (for [`super::two_sided::crossing`]).
    last_velocity: Option<f64>,
}

impl Stage {
    fn new(config: &FiniteMemoryConfig) -> Result<Self, ParamError> {
        Ok(Self {
            fitter: Fitter::new(config)?,
            ring: Vec::new(),
            base: 0,
            next: 0,
            last_velocity: None,
        })
    }

    /// Add a sample; every sample whose window is now complete is estimated, in order, into
    /// `out` as (the sample, the direction it came with, its estimate).
    /// `velocity`: the previous pass's velocity there (none for the first pass).
    fn push(
        &mut self,
        sample: Sample,
        direction: f64,
        velocity: Option<f64>,
        out: &mut Vec<(Sample, f64, Option<TwoSidedEstimate>)>,
    ) -> Result<(), ParamError> {
        let c = match self.ring.last() {
            Some(_) => crossing(self.last_velocity, velocity),
            None => None,
        };
        self.last_velocity = velocity;
        let slot = self.fitter.slot(self.ring.last(), sample, direction, c)?;
        self.ring.push(slot);
        let newest = self.base + self.ring.len() - 1;
        while self.next < newest
            && self.ring[newest - self.base].sample.t
                > self.ring[self.next - self.base].sample.t + self.fitter.half
        {
            self.emit(newest, out);
        }
        Ok(())
    }

    /// Estimate every pending sample from the samples that exist, and start a new segment.
    fn finish(&mut self, out: &mut Vec<(Sample, f64, Option<TwoSidedEstimate>)>) {
        if !self.ring.is_empty() {
            let newest = self.base + self.ring.len() - 1;
            while self.next <= newest {
                self.emit(newest, out);
            }
        }
        self.ring.clear();
        self.base = 0;
        self.next = 0;
        self.last_velocity = None;
    }

    /// Estimate sample `next` (`last`: the newest sample), then drop the slots no later sample
    /// needs.
    fn emit(&mut self, last: usize, out: &mut Vec<(Sample, f64, Option<TwoSidedEstimate>)>) {
        let half = self.fitter.half;
        let k = self.next - self.base;
        let tk = self.ring[k].sample.t;
        let mut hi = last - self.base;
        while self.ring[hi].sample.t > tk + half {
            hi -= 1;
        }
        let lo = self.ring[..=k].partition_point(|s| s.sample.t < tk - half);
        let beyond = self.base + lo > 0 || hi < last - self.base;
        let estimate = self.fitter.fit(&self.ring[lo..=hi], k - lo, beyond);
        let slot = self.ring[k];
        out.push((slot.sample, slot.dir, estimate));
        self.next += 1;
        // The next sample's window starts at or after `lo`: drop what lies before it (in
        // halves, so that the ring is moved O(1) times per sample).
        if lo > 0 && 2 * lo >= self.ring.len() {
            self.ring.drain(..lo);
            self.base += lo;
        }
    }
}

/// The two-sided finite-memory estimate of a stream of samples, `(passes + 1) T/2` behind it
/// (see the module docs): the numbers of [`two_sided_refined`] with the same `passes`, one
/// segment at a time.
#[derive(Clone, Debug)]
pub struct TwoSidedLag {
    stages: Vec<Stage>,
    direction_threshold: f64,
    /// Each stage's output before the next stage takes it.
    buffers: Vec<Vec<(Sample, f64, Option<TwoSidedEstimate>)>>,
}

impl TwoSidedLag {
    /// A stream for `config` (its window is the whole two-sided span `T`) refining the switch
    /// model's directions `passes` times (one stage without a Coulomb coefficient).
    pub fn new(config: &FiniteMemoryConfig, passes: usize) -> Result<Self, ParamError> {
        let count = if config.coulomb() > 0.0 {
            passes + 1
        } else {
            1
        };
        let stages = (0..count)
            .map(|_| Stage::new(config))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self {
            stages,
            direction_threshold: config.direction_threshold(),
            buffers: (0..count).map(|_| Vec::new()).collect(),
        })
    }

    /// The lag in stages of `T/2`: a sample's estimate is given once a sample more than this
    /// many half windows later has arrived (or at [`TwoSidedLag::finish`]).
    pub fn stages(&self) -> usize {
        self.stages.len()
    }

    /// Add the next sample of the segment with the first guess of the direction of motion
    /// there (`+1`, `-1`, `0`; the causal estimate's, for instance). Each sample whose
    /// estimate is complete is given to `out`, in the samples' order (`None`: its window holds
    /// too little). Times must increase within a segment.
    pub fn push(
        &mut self,
        sample: Sample,
        direction: f64,
        out: &mut impl FnMut(Option<TwoSidedEstimate>),
    ) -> Result<(), ParamError> {
        self.buffers[0].clear();
        self.stages[0].push(sample, direction, None, &mut self.buffers[0])?;
        self.cascade(false, out)
    }

    /// End the segment: every pending sample gets its estimate (from the half windows that
    /// exist at the segment's end), given to `out` in order; the next sample starts a new
    /// segment.
    pub fn finish(
        &mut self,
        out: &mut impl FnMut(Option<TwoSidedEstimate>),
    ) -> Result<(), ParamError> {
        self.buffers[0].clear();
        self.stages[0].finish(&mut self.buffers[0]);
        self.cascade(true, out)
    }

    /// Feed each stage's fresh output to the next stage (finishing it too at a segment's end)
    /// and the last stage's to `out`.
    fn cascade(
        &mut self,
        finish: bool,
        out: &mut impl FnMut(Option<TwoSidedEstimate>),
    ) -> Result<(), ParamError> {
        for j in 1..self.stages.len() {
            let (done, rest) = self.buffers.split_at_mut(j);
            let (input, output) = (&done[j - 1], &mut rest[0]);
            output.clear();
            for &(sample, dir, estimate) in input {
                // As in two_sided_refined: the previous pass's direction where it has an
                // estimate, the direction the sample came with where it has none.
                let d =
                    estimate.map_or(dir, |e| direction_of(e.velocity, self.direction_threshold));
                self.stages[j].push(sample, d, estimate.map(|e| e.velocity), output)?;
            }
            if finish {
                self.stages[j].finish(output);
            }
        }
        for &(_, _, estimate) in self.buffers.last().expect("one stage at least") {
            out(estimate);
        }
        Ok(())
    }
}

#[cfg(test)]
#[path = "two_sided_lag_tests.rs"]
mod tests;
