//! The integral equations of each window (the parent module's equation, one per modulating
//! function), and the columns that the models fit to them ([`Columns`]).
//!
//! ## Quadrature
//! Trapezoidal on the (possibly jittered) sample times for the position terms, with the
//! Euler-Maclaurin end correction `-(h^2/12)[f'(t1) - f'(t0)]` for `int w'' theta`
//! (`f' = w''' (theta - mean)` at the ends, where `w''` vanishes; it matters for the skewed
//! members, whose exponent 3 leaves `w'''` non-zero there; without it a noise-free log gives
//! `B` off by 0.05 %, with it the model to 1e-4); the input term is integrated exactly per
//! sample interval for a held input (`w` has a polynomial antiderivative), by trapezoid for a
//! smooth one. The position is taken relative to its mean over the window (the integrals of
//! `w''` and `w'` vanish, so the constant changes nothing but rounding).

use super::modulator::Modulator;
use crate::read::Log;
use algobs::InputModel;

/// One equation: `y = A f_v + B f_w1 - mu f_sign - c f_one`, with the per-direction terms,
/// and the samples of `w''` and `w'` (for the noise covariance).
pub(super) struct Equation {
    /// `int w'' theta`.
    pub y: f64,
    /// `int w V`.
    pub f_v: f64,
    /// `int w' theta`.
    pub f_w1: f64,
    /// `int w sign(theta')`.
    pub f_sign: f64,
    /// `int w`.
    pub f_one: f64,
    /// `int w 1{forward} dtheta`, `int w 1{backward} dtheta` (Stieltjes sums of increments).
    pub f_vel: [f64; 2],
    /// `int w 1{forward}`, `int w 1{backward}`.
    pub f_dir: [f64; 2],
    /// Trapezoid weight times `w''` and `w'` at each sample of the window.
    pub noise_w2: Vec<f64>,
    /// (Same, `w'`.)
    pub noise_w1: Vec<f64>,
}

/// The equation of modulator `md` on the window of samples `lo..=hi`, with the direction of
/// motion `dir` at each sample.
pub(super) fn equation(
    log: &Log,
    dir: &[f64],
    lo: usize,
    hi: usize,
    md: Modulator,
    input_model: InputModel,
) -> Equation {
    let (t0, t1) = (log.t[lo], log.t[hi]);
    let span = t1 - t0;
    let mean = log.position[lo..=hi].iter().sum::<f64>() / (hi - lo + 1) as f64;
    let mut e = Equation {
        y: 0.0,
        f_v: 0.0,
        f_w1: 0.0,
        f_sign: 0.0,
        f_one: span * md.antiderivative(1.0),
        f_vel: [0.0; 2],
        f_dir: [0.0; 2],
        noise_w2: vec![0.0; hi - lo + 1],
        noise_w1: vec![0.0; hi - lo + 1],
    };
    let val = |i: usize| {
        let u = ((log.t[i] - t0) / span).clamp(0.0, 1.0);
        let (w, d1, d2) = md.eval(u);
        // w'(s) = dw/du / T, w''(s) = d2w/du2 / T^2.
        (d2 / (span * span), d1 / span, w)
    };
    let mut prev = val(lo);
    for j in lo..hi {
        let next = val(j + 1);
        let dt = log.t[j + 1] - log.t[j];
        let (pa, pb) = (log.position[j] - mean, log.position[j + 1] - mean);
        e.y += 0.5 * (prev.0 * pa + next.0 * pb) * dt;
        e.f_w1 += 0.5 * (prev.1 * pa + next.1 * pb) * dt;
        e.f_sign += 0.5 * (prev.2 * dir[j] + next.2 * dir[j + 1]) * dt;
        e.noise_w2[j - lo] += 0.5 * prev.0 * dt;
        e.noise_w2[j + 1 - lo] += 0.5 * next.0 * dt;
        e.noise_w1[j - lo] += 0.5 * prev.1 * dt;
        e.noise_w1[j + 1 - lo] += 0.5 * next.1 * dt;
        // Per direction: the interval's share moving forward / backward.
        let d = 0.5 * (dir[j] + dir[j + 1]);
        let share = [d.max(0.0), (-d).max(0.0)];
        let umid = ((0.5 * (log.t[j] + log.t[j + 1]) - t0) / span).clamp(0.0, 1.0);
        let wmid = md.eval(umid).0;
        for (i, sh) in share.iter().enumerate() {
            e.f_vel[i] += wmid * sh * (pb - pa);
            e.f_dir[i] += wmid * sh * dt;
        }
        e.f_v += match input_model {
            InputModel::Smooth => 0.5 * (prev.2 * log.input[j] + next.2 * log.input[j + 1]) * dt,
            InputModel::ZeroOrderHold => {
                let (ua, ub) = ((log.t[j] - t0) / span, (log.t[j + 1] - t0) / span);
                log.input[j] * span * (md.antiderivative(ub) - md.antiderivative(ua))
            }
        };
        prev = next;
    }
    // Euler-Maclaurin's end correction of the trapezoid for `int w'' theta`:
    // `- (h^2/12) [f'(t1) - f'(t0)]`, `f' = w''' (theta - mean)` at the ends, where `w''`
    // vanishes (exponents >= 3; with an exponent 2, w'' theta' is left out). Without it, a
    // modulator with an exponent 3 leaves an O(h^2) error of the order of 1e-3 of the
    // equation at 1 kHz (the skewed members at the default order 4).
    if hi > lo {
        let (h0, h1) = (log.t[lo + 1] - log.t[lo], log.t[hi] - log.t[hi - 1]);
        let d3 = |u: f64| md.third(u) / (span * span * span);
        let f0 = d3(0.0) * (log.position[lo] - mean);
        let f1 = d3(1.0) * (log.position[hi] - mean);
        e.y -= (h1 * h1 * f1 - h0 * h0 * f0) / 12.0;
    }
    e
}

/// The equations of the windows used, in window order, one per modulating function.
pub(super) struct System {
    /// The equations, `mods.len()` per window.
    pub eqs: Vec<Equation>,
    /// Each window's first and last sample.
    pub spans: Vec<(usize, usize)>,
    /// The modulating functions of every window.
    pub mods: [Modulator; 3],
}

impl System {
    /// The equations of the windows `spans` of `log`, with the direction `dir`.
    pub fn new(
        log: &Log,
        dir: &[f64],
        spans: Vec<(usize, usize)>,
        mods: [Modulator; 3],
        input_model: InputModel,
    ) -> Self {
        let eqs = spans
            .iter()
            .flat_map(|&(lo, hi)| {
                mods.iter()
                    .map(move |&md| equation(log, dir, lo, hi, md, input_model))
            })
            .collect();
        Self { eqs, spans, mods }
    }

    /// Each window's equations and its span.
    pub fn windows(&self) -> impl Iterator<Item = (&[Equation], (usize, usize))> {
        self.eqs
            .chunks(self.mods.len())
            .zip(self.spans.iter().copied())
    }
}

/// The parameters of the model with one friction, and the columns of an equation's row that
/// multiply them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Columns {
    /// `(A, B, mu, c)`: `y = A f_v + B f_w1 - mu f_sign - c f_one` (the data turns both ways).
    Separate,
    /// `(A, B, k)`, `k = mu s + c` for the one direction `s` of the data:
    /// `y = A f_v + B f_w1 - k f_one` (`f_sign = s f_one`, so `mu` and `c` are one column).
    Combined,
}

impl Columns {
    /// The row of equation `e`.
    pub fn row(self, e: &Equation) -> Vec<f64> {
        match self {
            Columns::Separate => vec![e.f_v, e.f_w1, -e.f_sign, -e.f_one],
            Columns::Combined => vec![e.f_v, e.f_w1, -e.f_one],
        }
    }

    /// The model `[A, B, mu, c]` of the estimate `p` (for the instruments' simulation; the
    /// combined friction is taken as an offset).
    pub fn model(self, p: &[f64]) -> [f64; 4] {
        match self {
            Columns::Separate => [p[0], p[1], p[2], p[3]],
            Columns::Combined => [p[0], p[1], 0.0, p[2]],
        }
    }
}

/// The row of equation `e` for the model with friction per direction, `(A, B+, B-, mu+, mu-)`:
/// `y = A f_v - B+ f_vel+ - B- f_vel- - mu+ f_dir+ + mu- f_dir-`.
pub(super) fn per_direction_row(e: &Equation) -> Vec<f64> {
    vec![e.f_v, -e.f_vel[0], -e.f_vel[1], -e.f_dir[0], e.f_dir[1]]
}
