//! The two-sided finite-memory estimate of a recorded log: the same exact regression as the
//! causal window, on a window centred at the sample (feature `alloc`).
//!
//! ## Model and estimate
//! For the sample at `t_k` the window holds the samples with `|t_i - t_k| <= T/2` (the same
//! relative slack `1e-6` as `window.rs`; at a log's ends, the part of it that exists). As in
//! `window.rs`, `z` is the zero-state response of `z'' + B z' = A u` from the window's first
//! sample (the exact sampled model of each step), and `w_i = y_i - z(t_i)` is regressed on
//! `(1, tau_i, psi(tau_i))`, now with `tau` anchored at the sample itself (`tau_i = t_i - t_k`,
//! negative before it, positive after). Every trajectory with a constant disturbance is
//! exactly `w = b0 + b1 tau + b2 psi(tau)`, `b2 = -(B b1 + Gamma)`, and since
//! `psi(0) = psi'(0) = 0`:
//!
//! ```text
//! theta'(t_k)  = z'(t_k) + b1
//! Gamma        = -(b2 + B b1)
//! theta''(t_k) = A u_k - B theta'(t_k) - Gamma          (u_k after the switch model's shift)
//! ```
//!
//! Least squares is the Gauss-Markov estimate on the window: exact for every trajectory of the
//! model and of minimum variance among such estimators for white position noise; for Gaussian
//! noise its variance `sigma^2 g' V^-1 g` (`V` the centred Gram matrix of `(tau, psi)`,
//! `g = (1, 0)` for the velocity, so `V_pp / det V`) is the Cramer-Rao bound of the window on
//! its own time stamps, which [`TwoSidedEstimate::velocity_factor`] reports. Centring the
//! window is what pays: on a uniform grid with `B T` small the velocity is the slope of a
//! centred quadratic fit, whose variance is `12 sigma^2/(N T^2)` against `192 sigma^2/(N T^2)`
//! at the window's end (the causal estimate): a quarter of its standard deviation for the
//! same `T` (measured: 0.48 of it at `B T = 3`, where `psi` is far from a parabola).
//!
//! ## Friction switch
//! The switch model moves `mu s_i` into each sample's input (`s_i` the direction of motion at
//! sample `i`, as in the causal observer), which needs the directions over the whole window,
//! past and future: [`two_sided`] takes them from the caller (a first pass: the causal
//! estimate's), and [`two_sided_refined`] re-estimates with the directions of its own previous
//! pass, so that a reversal falls on the sample where the two-sided velocity changes sign.
//! A reversal lies between two samples: the refined passes also place it inside its step, at
//! the instant where the line through the previous pass's velocities crosses zero
//! ([`crossing`]), and move the friction there exactly (`Fitter::reversal_effect`: the
//! friction before the instant carried by the step's model to the step's end, plus the held
//! friction after it). Switched at a sample instead (held or interpolated over the step), the
//! friction would be off over part of a step, an error of up to about `mu h` in the velocity
//! that decays as `e^(-B t)` and that windows holding the reversal cannot absorb.
//!
//! ## Validity and cost
//! One call is one segment: the caller splits a log at its restarts (gaps, bad samples). Any
//! increasing times are exact. An estimate needs at least [`MIN_SAMPLES`] samples and half a
//! window of the segment: its samples span half the window, or the segment goes on beyond
//! the window's start or end (so a half of the window lies inside the segment). A log's first
//! and last samples get one, from a one-sided half window, with the larger factor that says
//! so, on uneven times too (where the samples after the first may span a little less than
//! `T/2`); a segment shorter than half the window gets none. (With a `--max-gap` of half a
//! window or more, a few samples beside a gap can carry an estimate of a half window that
//! holds little; its factor, large, says so.) Each estimate re-sums its window: `O(N)` per
//! sample with one `expm1` per sample of the window, offline.

// `!(x > y)` is meant: it is true for NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use alloc::vec::Vec;

use super::psi::psi_of;
use super::sums::{Sums, MIN_SAMPLES, SPAN_SLACK};
use super::window::direction_of;
use super::FiniteMemoryConfig;
use crate::estimator::Sample;
use crate::params::ParamError;
use crate::phi::StepModel;

/// The two-sided estimate at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoSidedEstimate {
    /// Velocity (rad/s).
    pub velocity: f64,
    /// Acceleration (rad/s^2).
    pub acceleration: f64,
    /// The total disturbance: the constant part plus the switch model's friction here.
    pub disturbance: f64,
    /// The velocity's standard deviation per unit of white position noise: the Cramer-Rao
    /// bound of the window on its time stamps, which the estimate attains.
    pub velocity_factor: f64,
    /// The window's residual standard deviation, `sqrt(RSS/(n - 3))`: an estimate of the
    /// position noise (with the model's errors in it).
    pub residual: f64,
    /// The direction of motion its switch model used at this sample.
    pub direction: f64,
}

impl TwoSidedEstimate {
    /// The velocity's standard deviation for position noise `sigma`.
    pub fn velocity_std(&self, sigma: f64) -> f64 {
        sigma * self.velocity_factor
    }
}

/// One sample as the two-sided fit uses it: the sample, the switch model's direction there,
/// the input with the switch model's friction moved into it, and the exact sampled model of
/// the step into it (`z_i = (zp + f01 zv + wp, f11 zv + wv)`; zeros at a segment's first).
/// Shared by [`two_sided`] and the fixed-lag form ([`super::TwoSidedLag`]), so that both
/// compute the same numbers.
#[derive(Clone, Copy, Debug)]
pub(super) struct Slot {
    pub(super) sample: Sample,
    pub(super) dir: f64,
    pub(super) u_eff: f64,
    pub(super) step: [f64; 4],
}

/// The constants of a two-sided fit and the step model last used: builds the [`Slot`]s of a
/// segment one sample at a time and fits a window of them.
#[derive(Clone, Debug)]
pub(super) struct Fitter {
    a: f64,
    b: f64,
    coulomb: f64,
    input_model: crate::estimator::InputModel,
    /// Half the window with the span slack, and the least half span an estimate needs.
    pub(super) half: f64,
    pub(super) need: f64,
    last_h: f64,
    model: StepModel,
    // Scratch for the residuals of one window.
    w: Vec<f64>,
    taus: Vec<f64>,
    psis: Vec<f64>,
}

impl Fitter {
    pub(super) fn new(config: &FiniteMemoryConfig) -> Result<Self, ParamError> {
        config.validate()?;
        let p = config.params();
        Ok(Self {
            a: p.a(),
            b: p.b(),
            coulomb: config.coulomb(),
            input_model: config.input_model(),
            half: 0.5 * config.window() * (1.0 + SPAN_SLACK),
            need: 0.5 * config.window() * (1.0 - SPAN_SLACK),
            last_h: f64::NAN,
            model: StepModel::new(p.a(), p.b(), config.step()),
            w: Vec::new(),
            taus: Vec::new(),
            psis: Vec::new(),
        })
    }

    /// The slot of `sample` with the switch model's `direction` (`+1`, `-1`, `0`; ignored
    /// without a Coulomb coefficient), after `prev` in its segment (`None`: the first).
    /// `crossing`: where in the step into `sample` the motion reverses, as a fraction of the
    /// step (see [`crossing`]); used where the direction flips from `prev`'s.
    pub(super) fn slot(
        &mut self,
        prev: Option<&Slot>,
        sample: Sample,
        direction: f64,
        crossing: Option<f64>,
    ) -> Result<Slot, ParamError> {
        let dir = if self.coulomb > 0.0 {
            direction.clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let u_eff = sample.input - self.coulomb / self.a * dir;
        let mut step = [0.0; 4];
        if let Some(prev) = prev {
            let h = sample.t - prev.sample.t;
            if !(h > 0.0) {
                return Err(ParamError::Singular {
                    what: "two-sided estimate: the times must increase (rows whose time stamps differ by less than f64 seconds can hold are the same time)",
                });
            }
            if h != self.last_h {
                self.model = StepModel::new(self.a, self.b, h);
                self.last_h = h;
            }
            let f = self.model.transition();
            let [wp, wv] = match crossing {
                Some(c) if prev.dir * dir < 0.0 => {
                    self.reversal_effect(h, c, prev.sample.input, sample.input, prev.dir, dir)
                }
                _ => {
                    let [wp, wv, _] = self.model.input_effect(self.input_model, prev.u_eff, u_eff);
                    [wp, wv]
                }
            };
            step = [f[0][1], f[1][1], wp, wv];
        }
        Ok(Slot {
            sample,
            dir,
            u_eff,
            step,
        })
    }

    /// The effect over a step `h` (the current model's) in which the motion reverses at the
    /// fraction `c` of the step: the input's own effect (the input model, between `u_prev` and
    /// `u`) plus the switch model's friction `-mu d_prev` held for the first `c h` and
    /// `-mu d` for the rest, each carried to the step's end by the exact model
    /// (`x(h) = F(h - c h) G0(c h) f_prev + G0(h - c h) f`, `G0` the held input's gain of
    /// [`StepModel`]), instead of the friction interpolated or held across the whole step.
    fn reversal_effect(
        &self,
        h: f64,
        c: f64,
        u_prev: f64,
        u: f64,
        d_prev: f64,
        d: f64,
    ) -> [f64; 2] {
        let [ip, iv, _] = self.model.input_effect(self.input_model, u_prev, u);
        let (f_prev, f_new) = (-self.coulomb / self.a * d_prev, -self.coulomb / self.a * d);
        let first = c.clamp(0.0, 1.0) * h;
        let (g_first, _) = StepModel::new(self.a, self.b, first).input_gains();
        let rest = StepModel::new(self.a, self.b, h - first);
        let (g_rest, _) = rest.input_gains();
        let f = rest.transition();
        let (p1, v1) = (g_first[0] * f_prev, g_first[1] * f_prev);
        [
            ip + p1 + f[0][1] * v1 + g_rest[0] * f_new,
            iv + f[1][1] * v1 + g_rest[1] * f_new,
        ]
    }

    /// The estimate at `window[k]` from the samples of `window` (its whole two-sided window:
    /// consecutive slots of one segment, those within `half` of it; `beyond`: the segment has
    /// samples before or after them); `None` where they are too few or cover too little (see
    /// the module docs).
    pub(super) fn fit(
        &mut self,
        window: &[Slot],
        k: usize,
        beyond: bool,
    ) -> Option<TwoSidedEstimate> {
        let (a, b) = (self.a, self.b);
        let count = window.len();
        let span = window[count - 1].sample.t - window[0].sample.t;
        if count < MIN_SAMPLES || !(span >= self.need || beyond) {
            return None;
        }
        let tk = window[k].sample.t;
        // The window's w (positions relative to its first), tau, psi, and z' at t_k.
        self.w.clear();
        self.taus.clear();
        self.psis.clear();
        let (mut zp, mut zv, mut zv_k) = (0.0, 0.0, 0.0);
        let y0 = window[0].sample.position;
        let mut sums = Sums::default();
        for (i, slot) in window.iter().enumerate() {
            if i > 0 {
                let [f01, f11, wp, wv] = slot.step;
                zp += f01 * zv + wp;
                zv = f11 * zv + wv;
            }
            if i == k {
                zv_k = zv;
            }
            let tau = slot.sample.t - tk;
            let psi = psi_of(b, tau);
            let wi = slot.sample.position - y0 - zp;
            sums.add(tau, psi, wi);
            self.w.push(wi);
            self.taus.push(tau);
            self.psis.push(psi);
        }
        let (b1, b2) = sums.solve()?;
        let ([_, _, vpp], det) = sums.gram();
        let b0 = (sums.sw - b1 * sums.st - b2 * sums.sp) / sums.n;
        let rss: f64 = (0..count)
            .map(|i| {
                let r = self.w[i] - b0 - b1 * self.taus[i] - b2 * self.psis[i];
                r * r
            })
            .sum();
        let velocity = zv_k + b1;
        let constant = -(b2 + b * b1);
        let acceleration = a * window[k].u_eff - b * velocity - constant;
        Some(TwoSidedEstimate {
            velocity,
            acceleration,
            disturbance: constant + self.coulomb * window[k].dir,
            velocity_factor: libm::sqrt(vpp / det),
            residual: if count > 3 {
                libm::sqrt(rss / (count - 3) as f64)
            } else {
                f64::NAN
            },
            direction: window[k].dir,
        })
    }
}

/// The two-sided estimates of one segment of samples (increasing times; the inputs in the
/// row convention of [`Sample`]) with the switch model's direction at each sample given by
/// `directions` (`+1`, `-1`, `0`; ignored without a Coulomb coefficient in `config`).
/// `None` where the window holds too little (see the module docs). `config`'s window is the
/// whole two-sided span `T`; its step and lag are not used.
pub fn two_sided(
    config: &FiniteMemoryConfig,
    samples: &[Sample],
    directions: &[f64],
) -> Result<Vec<Option<TwoSidedEstimate>>, ParamError> {
    assert_eq!(samples.len(), directions.len(), "one direction per sample");
    two_sided_with(config, samples, directions, &[])
}

/// [`two_sided`] with the previous pass's velocities (`velocities[i]`, or none), from which
/// each reversal's time within its step is interpolated ([`crossing`]).
fn two_sided_with(
    config: &FiniteMemoryConfig,
    samples: &[Sample],
    directions: &[f64],
    velocities: &[Option<f64>],
) -> Result<Vec<Option<TwoSidedEstimate>>, ParamError> {
    let mut fitter = Fitter::new(config)?;
    let mut slots: Vec<Slot> = Vec::with_capacity(samples.len());
    for (i, (s, d)) in samples.iter().zip(directions).enumerate() {
        let c = if i > 0 && !velocities.is_empty() {
            crossing(velocities[i - 1], velocities[i])
        } else {
            None
        };
        let slot = fitter.slot(slots.last(), *s, *d, c)?;
        slots.push(slot);
    }
    let n = slots.len();
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let tk = slots[k].sample.t;
        while slots[lo].sample.t < tk - fitter.half {
            lo += 1;
        }
        while hi + 1 < n && slots[hi + 1].sample.t <= tk + fitter.half {
            hi += 1;
        }
        out.push(fitter.fit(&slots[lo..=hi], k - lo, lo > 0 || hi + 1 < n));
    }
    Ok(out)
}

/// [`two_sided`] from the directions `initial` (e.g. the causal estimate's), then `passes`
/// more times with the directions of the previous pass's velocities (beyond the config's
/// direction threshold; a sample without an estimate keeps its direction). Without a Coulomb
/// coefficient the directions do not matter and one pass is made.
pub fn two_sided_refined(
    config: &FiniteMemoryConfig,
    samples: &[Sample],
    initial: &[f64],
    passes: usize,
) -> Result<Vec<Option<TwoSidedEstimate>>, ParamError> {
    let mut dir = initial.to_vec();
    let mut out = two_sided(config, samples, &dir)?;
    if config.coulomb() == 0.0 {
        return Ok(out);
    }
    for _ in 0..passes {
        for (d, e) in dir.iter_mut().zip(&out) {
            if let Some(e) = e {
                *d = direction_of(e.velocity, config.direction_threshold());
            }
        }
        let velocities: Vec<Option<f64>> = out.iter().map(|e| e.map(|e| e.velocity)).collect();
        out = two_sided_with(config, samples, &dir, &velocities)?;
    }
    Ok(out)
}

/// Where between two consecutive samples the motion reverses, from a pass's velocities there
/// (`v_prev`, `v`; of opposite signs): the fraction `v_prev/(v_prev - v)` of the step at which
/// the line through them crosses zero. `None` where either is missing or they do not change
/// sign. The switch model then moves its friction at that instant rather than at a sample:
/// a reversal placed half a step off would leave a velocity error of about `mu h` that
/// decays as `e^(-B t)` (a test).
pub(super) fn crossing(v_prev: Option<f64>, v: Option<f64>) -> Option<f64> {
    let (p, v) = (v_prev?, v?);
    (p * v < 0.0).then(|| p / (p - v))
}

#[cfg(test)]
#[path = "two_sided_tests.rs"]
mod tests;
