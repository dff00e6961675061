//! Identification of `A`, `B`, Coulomb friction and offset with modulating functions.
//!
//! ## Mathematics
//! Multiply `theta'' + B theta' + mu sign(theta') + c = A V` by a smooth `w` on a window
//! `[a, a + T]` with `w` and `w'` zero at both ends, integrate, and move the derivatives onto
//! `w` by parts (design notes, section 2):
//!
//! ```text
//! int w'' theta = A int w V + B int w' theta - mu int w sign(theta') - c int w
//! ```
//!
//! Every term is an integral of measured signals; the initial conditions of the window do not
//! appear and the data is never differentiated. Here `w(s) = (u (1 - u))^m`, `u = (s - a)/T`
//! and two skewed members `u^(m-1) (1-u)^(m+2)`, `u^(m+2) (1-u)^(m-1)` (`m = 4`). Each window
//! gives three linear equations in `(A, B, mu, c)`. The windows do not overlap, so only the
//! three equations of one window share noise; their covariance under white position noise is
//! known up to its level (`sum (w_p'' - B w_p')(w_q'' - B w_q') dt^2`), and generalised least
//! squares whitens each window with it: this is the start. With a known gain
//! `G` (force or torque per unit input), `inertia = G/A`, `viscous = G B/A`,
//! `coulomb = G mu/A`, `offset = G c/A` (uncertainties by the delta method).
//!
//! The direction `sign(theta')` comes from a short centred modulating-function velocity,
//! `-int w' theta / int w` over `direction_window` (again no differentiation). When the data
//! turns (almost) only one way, `int w sign(theta')` and `int w` are the same column: `mu` and
//! `c` cannot be separated, and only their combination is reported.
//!
//! ## Noise: instrumental variables (issue 16)
//! Least squares on these equations is biased under position noise, and its intervals are
//! too narrow. Measured (60 seeds, the issue's scenario), the bias came almost all from the
//! friction column: the direction estimate's velocity has a noise of `sigma sqrt(17.1 h /
//! T^3)` (46 sigma for T = 0.02 s at 1 kHz: 2.3 rad/s at sigma = 5e-2), so `sign(theta')` is
//! wrong near every reversal and often elsewhere; its mean `erf(v / (sqrt 2 s_v))` is a
//! smoothed copy of the velocity that leaks into `B` and `A` (errors in variables: -3.5 % in
//! `A` at 5e-2). With the true direction given, least squares was already unbiased to 0.2 %
//! (the position noise in `int w' theta` matters far less). So the fix is in the direction
//! and in the instruments, in two passes after the least-squares start:
//!
//! 1. **Simulate** the current model `omega' = A V - B omega - mu sign(omega) - c` from the
//!    input alone (no measured position: [`iv::simulate`], exact per piece, Karnopp's stick).
//! 2. **Friction column**: `int w sigma` with `sigma` the simulation's direction (and, at
//!    rest, the fraction `(A V - c)/mu` of `mu` that holds the motor), integrated exactly
//!    between its switches ([`iv::Simulated::signed_integral`]), except where the data tells
//!    the direction reliably (the direction velocity more than 3 of its noise standard
//!    deviations from zero, the noise level from fourth differences, [`noise_level`]), the
//!    simulation is moving and not within 1.5 samples of a turn: there the data's sign
//!    overrules (a model that drifts from a real motor, as on EMPS, where the simulated
//!    turns are a few ms off and the simulation's direction alone gave Fv 193 instead of
//!    200).
//! 3. **Instruments** `Z`: the same rows built from the simulated trajectory (noise free, so
//!    uncorrelated with the equation errors, yet correlated with the regressors),
//!    whitened like the data's; the just-identified IV estimate `p = (Z'X)^-1 Z'y`
//!    ([`iv::iv_fit`]). The instruments from a simulated model are the refined IV of Young
//!    (Söderström and Stoica, *System Identification*, ch. 8): consistent for any instrument
//!    model, efficient when it is the true one.
//!
//! Covariance: the delete-one-window jackknife
//! `V = (G-1)/G sum_g (p_(g) - p_.)(p_(g) - p_.)'` ([`iv::iv_fit`]), a window-clustered
//! estimate: the windows share no noise (white position noise, disjoint windows), the three
//! equations of a window do, and the deterministic model errors (friction at reversals)
//! enter as scatter over windows. Least squares' `s^2 (X'X)^-1` ignores both. With 20
//! windows the jackknife is less optimistic than the clustered sandwich (measured over 300
//! seeds at noise 1e-2: sd over scatter 1.03, 1.03, 0.96 for A, B, coulomb against 1.00,
//! 0.95, 0.94).
//!
//! The Euler-Maclaurin end correction of the trapezoid (Quadrature below) removes the last
//! deterministic bias (a noise-free log gives the model to 1e-4; before, B was off by 0.05 %,
//! twice its standard deviation at noise 1e-3).
//!
//! [`Identification::plausible`] refuses a model that is physically impossible (`A <= 0`,
//! `B` or Coulomb significantly negative) or that the log does not support (a relative
//! residual above [`MAX_RELATIVE_RESIDUAL`], `A` within 3 standard deviations of zero).
//!
//! The per-direction model ([`PerDirection`]) is identified the same way (one IV pass from
//! the single-friction model's simulation, the jackknife covariance; least squares on the
//! data's directions gave B per direction -93 % and coulomb per direction +2200 % at noise
//! 5e-2, since the noisy direction selects the very increments `int w 1{+-} dtheta` it is
//! computed from).
//!
//! ## Quadrature
//! Trapezoidal on the (possibly jittered) sample times for the position terms, with the
//! Euler-Maclaurin end correction `-(h^2/12)[f'(t1) - f'(t0)]` for `int w'' theta`
//! (`f' = w''' (theta - mean)` at the ends, where `w''` vanishes; it matters for the skewed
//! members, whose exponent 3 leaves `w'''` non-zero there); the input term is integrated
//! exactly per sample interval for a held input (`w` has a polynomial antiderivative), by
//! trapezoid for a smooth one.

pub mod iv;
pub mod json;
pub mod linalg;
pub mod sysid;

use self::linalg::{cholesky, least_squares};
use crate::read::Log;
use algobs::InputModel;
use serde::Serialize;

/// Options of [`identify`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdentifyOptions {
    /// Length of each modulating window (s).
    pub window: f64,
    /// Exponent `m` of `w = (u(1-u))^m` (3 to 12; the skewed members use `m - 1` and `m + 2`).
    pub order: u32,
    /// Length of the centred window of the direction estimate (s).
    pub direction_window: f64,
    /// How the input acts between samples.
    pub input_model: InputModel,
    /// A step longer than this (s) is a gap: the windows that contain one are left out
    /// (infinite: none).
    pub max_gap: f64,
    /// The instrumental-variable passes after least squares (module docs, "Noise"); `false`
    /// stops at the least-squares start, the method before issue 16 (for comparison).
    pub instruments: bool,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            window: 0.5,
            order: 4,
            direction_window: 0.02,
            input_model: InputModel::ZeroOrderHold,
            max_gap: f64::INFINITY,
            instruments: true,
        }
    }
}

/// The identified model, with standard deviations.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identification {
    /// Input gain `A`.
    pub a: f64,
    /// Viscous coefficient `B`.
    pub b: f64,
    /// Coulomb coefficient `mu`; None when not separable from the offset.
    pub coulomb: Option<f64>,
    /// Constant offset `c` of the disturbance; None when not separable.
    pub offset: Option<f64>,
    /// `mu s + c` for the one direction `s` of the data, when `mu` and `c` are not separable.
    pub coulomb_plus_offset: Option<f64>,
    /// Standard deviations of the estimates.
    pub std: Std,
    /// Covariance of the estimated parameters (in the order above, 3x3 or 4x4).
    pub covariance: Vec<Vec<f64>>,
    /// Number of windows (equations).
    pub windows: usize,
    /// RMS of the equation residuals.
    pub residual_rms: f64,
    /// Fit quality: the RMS of the (whitened) equation residuals over the RMS of the
    /// equations' left-hand sides (0 for an exact fit; about 1 when the model explains
    /// nothing).
    pub relative_residual: f64,
    /// Fraction of the samples moving forward, backward.
    pub direction_fractions: [f64; 2],
    /// Why some parameters are missing.
    pub note: Option<String>,
    /// The model with viscous and Coulomb friction per direction, when the data turns both ways.
    pub per_direction: Option<PerDirection>,
}

/// `theta'' + B+- theta' + mu+- sign(theta') = A V` with separate forward (+) and backward (-)
/// friction (the offset is absorbed: `mu+ = mu + c`, `mu- = mu - c` for a symmetric model).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PerDirection {
    /// Input gain.
    pub a: f64,
    /// Viscous coefficient moving forward, backward.
    pub b: [f64; 2],
    /// Coulomb coefficient moving forward, backward (both positive for friction opposing motion).
    pub coulomb: [f64; 2],
    /// Standard deviations, same layout (forward, backward).
    pub std: PerDirectionStd,
}

/// Standard deviations of an [`Identification`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Std {
    /// Of `A`.
    pub a: f64,
    /// Of `B`.
    pub b: f64,
    /// Of the Coulomb coefficient (NaN when it is not separable from the offset).
    pub coulomb: f64,
    /// Of the offset, or of `coulomb_plus_offset` when the two are not separable.
    pub offset: f64,
}

impl Std {
    fn from_array([a, b, coulomb, offset]: [f64; 4]) -> Self {
        Self {
            a,
            b,
            coulomb,
            offset,
        }
    }
}

/// Standard deviations of a [`PerDirection`] model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PerDirectionStd {
    /// Of `A`.
    pub a: f64,
    /// Of `B` forward, backward.
    pub b: [f64; 2],
    /// Of the Coulomb coefficient forward, backward.
    pub coulomb: [f64; 2],
}

/// The modulating window for a log when none is given: the default 0.5 s, or a tenth of the
/// log's span where that is shorter (so that a log of 2 s still gives ten windows).
pub fn window_for(log: &Log) -> f64 {
    let span = match (log.t.first(), log.t.last()) {
        (Some(a), Some(b)) => b - a,
        _ => 0.0,
    };
    let default = IdentifyOptions::default().window;
    if span > 0.0 && span / 10.0 < default {
        span / 10.0
    } else {
        default
    }
}

/// The fewest samples a modulating window holds.
pub const MIN_WINDOW_SAMPLES: usize = 8;

/// Why identification failed.
#[derive(Debug, thiserror::Error)]
pub enum IdentifyError {
    /// Too few windows.
    #[error("the log is too short for identification: {windows} windows of {window} s, {samples} samples each (at least {needed} windows of at least {MIN_WINDOW_SAMPLES} samples are needed)")]
    TooShort {
        /// Windows available.
        windows: usize,
        /// Window length.
        window: f64,
        /// Samples in a window at the log's typical step.
        samples: usize,
        /// Windows needed.
        needed: usize,
    },
    /// The equations do not determine the parameters.
    #[error("the data does not determine the parameters (the input does not excite the motor enough: the regressors are dependent)")]
    Singular,
    /// Bad options.
    #[error("invalid identification option: {0}")]
    Options(String),
}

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

/// The direction of motion at each sample: the sign of `-int w' theta` over a centred window
/// of about `window` seconds (`w = (u(1-u))^2`), 0 where it is exactly zero or the window does
/// not fit.
pub fn directions(log: &Log, window: f64) -> Vec<f64> {
    directions_at(log, window, log.mean_step())
}

/// [`directions`] with the typical step `h` (s) that sizes the window in samples.
fn directions_at(log: &Log, window: f64, h: f64) -> Vec<f64> {
    let n = log.len();
    let half = ((window / h / 2.0).round() as usize).max(2);
    let md = Modulator { a: 2, b: 2 };
    let mut dir = vec![0.0; n];
    for (k, d) in dir.iter_mut().enumerate() {
        let (lo, hi) = (k.saturating_sub(half), (k + half).min(n - 1));
        if hi - lo < 4 {
            continue;
        }
        let (t0, t1) = (log.t[lo], log.t[hi]);
        let span = t1 - t0;
        let mut s = 0.0;
        let theta0 = log.position[k];
        for j in lo..hi {
            let f =
                |i: usize| md.eval((log.t[i] - t0) / span).1 / span * (log.position[i] - theta0);
            s += 0.5 * (f(j) + f(j + 1)) * (log.t[j + 1] - log.t[j]);
        }
        // Velocity ~ -int w' theta / int w: its sign is that of -s.
        *d = if s < 0.0 {
            1.0
        } else if s > 0.0 {
            -1.0
        } else {
            0.0
        };
    }
    dir
}

/// The direction estimate's velocity `v = -int w' theta / int w` (the same centred window as
/// [`directions`]) at each sample, and its standard deviation per unit of white position
/// noise, `sqrt(sum_i c_i^2) / int w` with `c_i` the trapezoid weights of `w'` (NaN where the
/// window does not fit).
fn direction_velocity(log: &Log, window: f64, h: f64) -> Vec<(f64, f64)> {
    let n = log.len();
    let half = ((window / h / 2.0).round() as usize).max(2);
    let md = Modulator { a: 2, b: 2 };
    (0..n)
        .map(|k| {
            let (lo, hi) = (k.saturating_sub(half), (k + half).min(n - 1));
            if hi - lo < 4 {
                return (f64::NAN, f64::NAN);
            }
            let (t0, t1) = (log.t[lo], log.t[hi]);
            let span = t1 - t0;
            let mut c = vec![0.0; hi - lo + 1];
            for j in lo..hi {
                let dt = log.t[j + 1] - log.t[j];
                c[j - lo] += 0.5 * md.eval((log.t[j] - t0) / span).1 / span * dt;
                c[j + 1 - lo] += 0.5 * md.eval((log.t[j + 1] - t0) / span).1 / span * dt;
            }
            let s: f64 = c
                .iter()
                .enumerate()
                .map(|(i, ci)| ci * (log.position[lo + i] - log.position[k]))
                .sum();
            let int_w = span * md.antiderivative(1.0);
            (
                -s / int_w,
                c.iter().map(|x| x * x).sum::<f64>().sqrt() / int_w,
            )
        })
        .collect()
}

/// The standard deviation of white position noise, from the fourth differences
/// `d_k = theta_(k-2) - 4 theta_(k-1) + 6 theta_k - 4 theta_(k+1) + theta_(k+2)` (variance
/// `70 sigma^2` for white noise; a smooth motion adds `h^4 theta''''`, nothing at these
/// rates): `sigma = 1.4826 median|d| / sqrt(70)` (the median ignores the few differences a
/// reversal or a stick disturbs). Non-finite differences are left out; 0 for fewer than 5
/// samples.
pub fn noise_level(position: &[f64]) -> f64 {
    let mut d: Vec<f64> = position
        .windows(5)
        .map(|p| (p[0] - 4.0 * p[1] + 6.0 * p[2] - 4.0 * p[3] + p[4]).abs())
        .filter(|v| v.is_finite())
        .collect();
    if d.is_empty() {
        return 0.0;
    }
    let mid = d.len() / 2;
    let (_, m, _) = d.select_nth_unstable_by(mid, f64::total_cmp);
    1.4826 * *m / 70f64.sqrt()
}

/// Where the data tells the direction: `sign(v)` where the direction estimate's velocity is
/// more than [`RELIABLE`] of its standard deviations from zero, NaN elsewhere.
fn reliable_directions(log: &Log, window: f64, h: f64) -> Vec<f64> {
    let sigma = noise_level(&log.position);
    direction_velocity(log, window, h)
        .into_iter()
        .map(|(v, g)| {
            if v.abs() > RELIABLE * sigma * g {
                v.signum()
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// How many standard deviations of its noise the direction estimate's velocity must be from
/// zero for its sign to be taken (a wrong sign then has probability 1.3e-3).
const RELIABLE: f64 = 3.0;

/// One equation: `y = A f_v + B f_w1 - mu f_sign - c f_one`, with the per-direction terms,
/// and the samples of `w''` and `w'` (for the noise covariance).
struct Equation {
    y: f64,
    f_v: f64,
    f_w1: f64,
    f_sign: f64,
    f_one: f64,
    /// `int w 1{forward} dtheta`, `int w 1{backward} dtheta` (Stieltjes sums of increments).
    f_vel: [f64; 2],
    /// `int w 1{forward}`, `int w 1{backward}`.
    f_dir: [f64; 2],
    /// Trapezoid weight times `w''` and `w'` at each sample of the window.
    noise_w2: Vec<f64>,
    noise_w1: Vec<f64>,
}

fn equation(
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

/// A least-squares fit: the parameters, their covariance, the residual RMS and the relative
/// residual ([`Identification::relative_residual`]).
type Fit = (Vec<f64>, Vec<Vec<f64>>, f64, f64);

/// The Cholesky factor of one window's noise covariance
/// `S_pq = sum_k (w_p'' - B w_p')(w_q'' - B w_q') dt^2` (white position noise: the noise of
/// `y - B f_w1`, the part of the residual that position noise puts there).
fn window_factor(block: &[Equation], b: f64) -> Option<Vec<Vec<f64>>> {
    let g: Vec<Vec<f64>> = block
        .iter()
        .map(|e| {
            e.noise_w2
                .iter()
                .zip(&e.noise_w1)
                .map(|(w2, w1)| w2 - b * w1)
                .collect()
        })
        .collect();
    let mut s = vec![vec![0.0; block.len()]; block.len()];
    for p in 0..block.len() {
        for q in 0..block.len() {
            s[p][q] = g[p].iter().zip(&g[q]).map(|(a, c)| a * c).sum();
        }
    }
    cholesky(&s)
}

/// Solve `L z = v` (forward substitution).
fn forward(l: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    let mut z = vec![0.0; v.len()];
    for i in 0..v.len() {
        z[i] = (v[i] - (0..i).map(|j| l[i][j] * z[j]).sum::<f64>()) / l[i][i];
    }
    z
}

/// The whitened rows `L^-1 M` of a window's matrix `M` (one row per equation).
fn whiten_rows(l: &[Vec<f64>], raw: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let cols = raw[0].len();
    let wc: Vec<Vec<f64>> = (0..cols)
        .map(|c| forward(l, &raw.iter().map(|r| r[c]).collect::<Vec<_>>()))
        .collect();
    (0..raw.len())
        .map(|i| (0..cols).map(|c| wc[c][i]).collect())
        .collect()
}

/// Generalised least squares over windows of `k` correlated equations each: every window's
/// rows are whitened with the Cholesky factor of their noise covariance ([`window_factor`]),
/// then ordinary least squares; returns estimate, covariance, residual RMS and relative
/// residual.
fn gls(eqs: &[Equation], k: usize, rows: impl Fn(&Equation) -> Vec<f64>, b: f64) -> Option<Fit> {
    let mut x = Vec::with_capacity(eqs.len());
    let mut y = Vec::with_capacity(eqs.len());
    for block in eqs.chunks(k) {
        let l = window_factor(block, b)?;
        let raw: Vec<Vec<f64>> = block.iter().map(&rows).collect();
        let ys: Vec<f64> = block.iter().map(|e| e.y).collect();
        y.extend(forward(&l, &ys));
        x.extend(whiten_rows(&l, &raw));
    }
    let y_rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
    least_squares(&x, &y).map(|(p, cov, rms)| (p, cov, rms, rms / y_rms))
}

/// Instrumental-variable passes after the least-squares start.
const IV_PASSES: usize = 2;

/// Within this many sample steps of a turn of the simulation, the simulation's direction is
/// taken over the data's (the sub-sample time of the turn; [`mixed_sign`]).
const TURN_STEPS: f64 = 1.5;

/// Sub-steps per sample interval of the instruments' simulation.
const IV_SUBSTEPS: usize = 8;

/// `int w sigma` over samples `lo..=hi` for the friction direction that takes the data's
/// sign where it is reliable ([`reliable_directions`]) and the simulation's `sigma`
/// elsewhere: the simulation's exact integral plus the trapezoid of `w (sign - sigma_sim)` at
/// the reliable samples (zero wherever the two agree, so exact there). Within `half`
/// ([`TURN_STEPS`] sample steps) of a turn of the simulation, and while the simulation is at
/// rest, the simulation decides: the data's sign cannot place a turn within a sample nor
/// tell the friction that holds a motor at rest, and its trapezoid would bring back the
/// quadrature error the exact integral removes. Elsewhere a reliable data sign overrules the
/// simulation (a model that drifts from the motor, as on a real rig: on EMPS the two disagree
/// on about 6 samples around each of the 32 simulated turns, all within 10 ms of one).
fn mixed_sign(
    sim: &iv::Simulated,
    md: Modulator,
    log: &Log,
    reliable: &[f64],
    (lo, hi): (usize, usize),
    half: f64,
) -> f64 {
    let (t0, t1) = (log.t[lo], log.t[hi]);
    let span = t1 - t0;
    let diff = |i: usize| {
        let (d, t) = (reliable[i], log.t[i]);
        let own = sim.sigma_at(t);
        if d.is_nan() || own.abs() < 1.0 || sim.turns_within(t - half, t + half) {
            0.0
        } else {
            md.eval(((t - t0) / span).clamp(0.0, 1.0)).0 * (d - own)
        }
    };
    let corr: f64 = (lo..hi)
        .map(|j| 0.5 * (diff(j) + diff(j + 1)) * (log.t[j + 1] - log.t[j]))
        .sum();
    sim.signed_integral(md, t0, t1) + corr
}

/// One window's instrumental-variable block: the data's rows `raw` and the instruments' rows
/// `inst` whitened by the window's factor `l`, and its equations' left-hand sides likewise.
fn iv_block(l: &[Vec<f64>], raw: &[Vec<f64>], inst: &[Vec<f64>], block: &[Equation]) -> iv::Block {
    let ys: Vec<f64> = block.iter().map(|e| e.y).collect();
    iv::Block {
        x: whiten_rows(l, raw),
        z: whiten_rows(l, inst),
        y: forward(l, &ys),
    }
}

/// The instrumental-variable fit of the blocks with its relative residual; `None` where it is
/// singular or not finite.
fn iv_solve(blocks: &[iv::Block]) -> Option<Fit> {
    let (q, cov, rms, y_rms) = iv::iv_fit(blocks)?;
    q.iter()
        .all(|v| v.is_finite())
        .then_some((q, cov, rms, rms / y_rms))
}

/// One instrumental-variable pass: simulate the model `p = [A, B, mu, c]` from the input
/// ([`iv::simulate`]), build each window's equations from the simulated position and
/// direction, and use their rows (whitened like the data's) as instruments; `None` when the
/// model cannot be simulated or `Z'X` is singular (the caller keeps its estimate).
fn iv_pass(
    log: &Log,
    (eqs, spans, mods): (&[Equation], &[(usize, usize)], &[Modulator]),
    rows: &dyn Fn(&Equation) -> Vec<f64>,
    p: [f64; 4],
    input_model: InputModel,
    (reliable, half): (&[f64], f64),
) -> Option<Fit> {
    let simulated = iv::simulate(&log.t, &log.input, p, input_model, IV_SUBSTEPS)?;
    let sim = Log::from_columns(log.t.clone(), simulated.theta.clone(), log.input.clone());
    let dir = simulated.directions();
    let k = mods.len();
    let mut blocks = Vec::with_capacity(spans.len());
    for (block, &(lo, hi)) in eqs.chunks(k).zip(spans) {
        let l = window_factor(block, p[1])?;
        // The data's equations with the simulated friction direction (exact integrals).
        let raw: Vec<Vec<f64>> = block
            .iter()
            .zip(mods)
            .map(|(e, &md)| {
                rows(&Equation {
                    f_sign: mixed_sign(&simulated, md, log, reliable, (lo, hi), half),
                    noise_w2: Vec::new(),
                    noise_w1: Vec::new(),
                    ..*e
                })
            })
            .collect();
        // The instruments: the same rows of the simulated trajectory.
        let inst: Vec<Vec<f64>> = mods
            .iter()
            .map(|&md| {
                let mut e = equation(&sim, &dir, lo, hi, md, input_model);
                e.f_sign = simulated.signed_integral(md, log.t[lo], log.t[hi]);
                rows(&e)
            })
            .collect();
        blocks.push(iv_block(&l, &raw, &inst, block));
    }
    iv_solve(&blocks)
}

/// The per-direction model by instrumental variables: one pass with the single-friction model
/// `p` as the instruments' simulation (any instrument model keeps IV consistent). The
/// direction of the data's rows is the simulation's, overruled by a reliable data sign as in
/// [`mixed_sign`] (per sample: the forward/backward shares of `int w 1{+-} dtheta` and
/// `int w 1{+-}` need one); the instruments' rows use the simulation's own direction and
/// trajectory. Without it the shares come from the noisy direction estimate, whose errors
/// correlate with the very increments they select (B per direction -93 % at noise 5e-2).
fn per_direction_iv(
    log: &Log,
    (eqs, spans, mods): (&[Equation], &[(usize, usize)], &[Modulator]),
    rows: &dyn Fn(&Equation) -> Vec<f64>,
    p: [f64; 4],
    input_model: InputModel,
    (reliable, half): (&[f64], f64),
) -> Option<Fit> {
    let simulated = iv::simulate(&log.t, &log.input, p, input_model, IV_SUBSTEPS)?;
    let own = simulated.directions();
    let mixed: Vec<f64> = (0..log.len())
        .map(|i| {
            let (d, t) = (reliable[i], log.t[i]);
            if d.is_nan() || own[i] == 0.0 || simulated.turns_within(t - half, t + half) {
                own[i]
            } else {
                d
            }
        })
        .collect();
    let sim = Log::from_columns(log.t.clone(), simulated.theta.clone(), log.input.clone());
    let k = mods.len();
    let mut blocks = Vec::with_capacity(spans.len());
    for (block, &(lo, hi)) in eqs.chunks(k).zip(spans) {
        let l = window_factor(block, p[1])?;
        let raw: Vec<Vec<f64>> = mods
            .iter()
            .map(|&md| rows(&equation(log, &mixed, lo, hi, md, input_model)))
            .collect();
        let inst: Vec<Vec<f64>> = mods
            .iter()
            .map(|&md| rows(&equation(&sim, &own, lo, hi, md, input_model)))
            .collect();
        blocks.push(iv_block(&l, &raw, &inst, block));
    }
    iv_solve(&blocks)
}

/// Identify the model from a log; see the module documentation.
pub fn identify(log: &Log, opts: &IdentifyOptions) -> Result<Identification, IdentifyError> {
    if !(opts.window.is_finite() && opts.window > 0.0)
        || opts.order < 3
        || opts.order > 12
        || !(opts.direction_window.is_finite() && opts.direction_window > 0.0)
    {
        return Err(IdentifyError::Options(format!(
            "window {} s and direction window {} s must be > 0 and the order {} between 3 and 12",
            opts.window, opts.direction_window, opts.order
        )));
    }
    // The typical step, gaps left out: it sizes the windows in samples.
    let h = log.mean_step_within(opts.max_gap);
    let per = (opts.window / h).round() as usize;
    let windows = if per >= MIN_WINDOW_SAMPLES {
        (log.len().saturating_sub(1)) / per
    } else {
        0
    };
    if windows < 8 {
        return Err(IdentifyError::TooShort {
            windows,
            window: opts.window,
            samples: per,
            needed: 8,
        });
    }
    let dir = directions_at(log, opts.direction_window, h);
    let fwd = dir.iter().filter(|&&d| d > 0.0).count() as f64 / dir.len() as f64;
    let bwd = dir.iter().filter(|&&d| d < 0.0).count() as f64 / dir.len() as f64;
    let mods = modulators(opts.order);
    let k = mods.len();
    // Windows with a bad sample or a gap inside are left out (BadSamples::Restart logs).
    let restarts = log.restarts(opts.max_gap);
    let clean = |i: usize| {
        (i * per..=(i + 1) * per).all(|j| !log.is_bad(j) && (j == i * per || !restarts[j]))
    };
    let usable: Vec<usize> = (0..windows).filter(|&i| clean(i)).collect();
    if usable.len() < 8 {
        return Err(IdentifyError::TooShort {
            windows: usable.len(),
            window: opts.window,
            samples: per,
            needed: 8,
        });
    }
    let windows = usable.len();
    let eqs_windows = usable.clone();
    let eqs: Vec<Equation> = usable
        .into_iter()
        .flat_map(|i| mods.iter().map(move |&md| (i, md)))
        .map(|(i, md)| equation(log, &dir, i * per, (i + 1) * per, md, opts.input_model))
        .collect();
    let separable = fwd.min(bwd) >= 0.02;
    // Two passes: B from unit-weight least squares sets the noise covariance of the second.
    let gls_fit = |rows: &dyn Fn(&Equation) -> Vec<f64>| {
        let first = gls(&eqs, k, rows, 0.0)?;
        gls(&eqs, k, rows, first.0[1])
    };
    // Then instrumental variables (module docs, "Noise"): the same rows of the simulated
    // model's noise-free trajectory are the instruments; twice, each from the last estimate.
    let reliable = reliable_directions(log, opts.direction_window, h);
    let spans: Vec<(usize, usize)> = eqs_windows
        .iter()
        .map(|&i| (i * per, (i + 1) * per))
        .collect();
    let fit = |rows: &dyn Fn(&Equation) -> Vec<f64>, friction: &dyn Fn(&[f64]) -> [f64; 2]| {
        let mut best = gls_fit(rows)?;
        for _ in 0..if opts.instruments { IV_PASSES } else { 0 } {
            let [mu, c] = friction(&best.0);
            let Some(next) = iv_pass(
                log,
                (&eqs, &spans, &mods),
                rows,
                [best.0[0], best.0[1], mu, c],
                opts.input_model,
                (&reliable, TURN_STEPS * h),
            ) else {
                break;
            };
            best = next;
        }
        Some(best)
    };
    if separable {
        let (p, cov, rms, rel) = fit(
            &|e: &Equation| vec![e.f_v, e.f_w1, -e.f_sign, -e.f_one],
            &|p: &[f64]| [p[2], p[3]],
        )
        .ok_or(IdentifyError::Singular)?;
        // y = A f_v - B+ f_vel+ - B- f_vel- - mu+ f_dir+ + mu- f_dir-.
        let pd_rows = |e: &Equation| vec![e.f_v, -e.f_vel[0], -e.f_vel[1], -e.f_dir[0], e.f_dir[1]];
        let iv_pd = opts
            .instruments
            .then(|| {
                per_direction_iv(
                    log,
                    (&eqs, &spans, &mods),
                    &pd_rows,
                    [p[0], p[1], p[2], p[3]],
                    opts.input_model,
                    (&reliable, TURN_STEPS * h),
                )
            })
            .flatten();
        let per_direction = iv_pd
            .or_else(|| gls(&eqs, k, pd_rows, p[1]))
            .map(|(q, c, _, _)| PerDirection {
                a: q[0],
                b: [q[1], q[2]],
                coulomb: [q[3], q[4]],
                std: {
                    let [a, b0, b1, c0, c1] = [0, 1, 2, 3, 4].map(|i| c[i][i].max(0.0).sqrt());
                    PerDirectionStd {
                        a,
                        b: [b0, b1],
                        coulomb: [c0, c1],
                    }
                },
            });
        Ok(Identification {
            per_direction,
            a: p[0],
            b: p[1],
            coulomb: Some(p[2]),
            offset: Some(p[3]),
            coulomb_plus_offset: None,
            std: Std::from_array([0, 1, 2, 3].map(|i| cov[i][i].max(0.0).sqrt())),
            covariance: cov,
            windows,
            residual_rms: rms,
            relative_residual: rel,
            direction_fractions: [fwd, bwd],
            note: None,
        })
    } else {
        // One direction only: the friction is one constant, mu s + c.
        let s = if fwd >= bwd { 1.0 } else { -1.0 };
        let (p, cov, rms, rel) = fit(
            &|e: &Equation| vec![e.f_v, e.f_w1, -e.f_one],
            &|p: &[f64]| [0.0, p[2]],
        )
        .ok_or(IdentifyError::Singular)?;
        let sd = |i: usize| cov[i][i].max(0.0).sqrt();
        Ok(Identification {
            a: p[0],
            b: p[1],
            coulomb: None,
            offset: None,
            coulomb_plus_offset: Some(p[2]),
            std: Std::from_array([sd(0), sd(1), f64::NAN, sd(2)]),
            covariance: cov,
            windows,
            residual_rms: rms,
            relative_residual: rel,
            direction_fractions: [fwd, bwd],
            note: Some(format!(
                "the motor turns forward in {:.1} % of the samples and backward in {:.1} %: Coulomb friction and offset act as one constant and cannot be separated; coulomb_plus_offset is mu sign(theta') + offset for the main direction ({})",
                100.0 * fwd,
                100.0 * bwd,
                if s > 0.0 { "forward" } else { "backward" }
            )),
            per_direction: None,
        })
    }
}

/// Why an identification is physically impossible or not supported by the data
/// ([`Identification::plausible`]). The messages say why and what data would help; the
/// commands add their own options.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Implausible {
    /// `A <= 0`.
    #[error("A = {a:.6} +- {sd:.3} <= 0, but a motor's input gain is positive: the log does not excite the motor enough for the input to explain its motion (a longer log, a larger input amplitude, or less position noise would help)")]
    NonPositiveGain {
        /// The estimate.
        a: f64,
        /// Its standard deviation.
        sd: f64,
    },
    /// The relative residual above [`MAX_RELATIVE_RESIDUAL`].
    #[error("the model explains too little of the log: relative residual {relative_residual:.3} > {MAX_RELATIVE_RESIDUAL} (the equations are mostly what the model leaves out: position noise, or windows too short for the sampling to resolve, and the estimates then carry a bias their standard deviations do not show; a longer log, a larger input amplitude, or less position noise would help)")]
    UnsupportedFit {
        /// [`Identification::relative_residual`].
        relative_residual: f64,
    },
    /// `A` within [`GAIN_SIGMAS`] standard deviations of zero.
    #[error("A = {a:.6} +- {sd:.3} is not determined by the data (less than {GAIN_SIGMAS} standard deviations from zero): the position noise swamps the motion the input causes (a longer log, a larger input amplitude, or less position noise would help)")]
    UndeterminedGain {
        /// The estimate.
        a: f64,
        /// Its standard deviation.
        sd: f64,
    },
    /// `B` below zero by more than [`SIGN_SIGMAS`] standard deviations.
    #[error("B = {b:.6} +- {sd:.3} < 0 (by more than {SIGN_SIGMAS} standard deviations): negative viscous friction, an unstable motor, is not physical (a longer log, a larger input amplitude, or less position noise would help)")]
    NegativeViscous {
        /// The estimate.
        b: f64,
        /// Its standard deviation.
        sd: f64,
    },
    /// The Coulomb coefficient below zero by more than [`SIGN_SIGMAS`] standard deviations.
    #[error("coulomb = {mu:.6} +- {sd:.3} < 0 (by more than {SIGN_SIGMAS} standard deviations): friction that drives the motion is not physical; the log does not resolve the direction of motion (more reversals, a longer log, a larger input amplitude or less position noise would help)")]
    NegativeCoulomb {
        /// The estimate.
        mu: f64,
        /// Its standard deviation.
        sd: f64,
    },
}

/// The largest relative residual ([`Identification::relative_residual`]) of a supported fit.
/// Measured on issue 16's scenario: at most 0.002, 0.019, 0.097 at position noise 1e-3,
/// 1e-2, 5e-2 (where the intervals hold), 0.83 at noise 1.0 (where A is 4.7 of its standard
/// deviations off); 0.3 lies between. The residual of the whitened equations is noise and
/// model error: when it is most of the equations, the least-squares start is far off
/// (errors in variables) and the simulated instruments built from it are weak.
pub const MAX_RELATIVE_RESIDUAL: f64 = 0.3;

/// `A` must be at least this many standard deviations above zero.
pub const GAIN_SIGMAS: f64 = 3.0;

/// `B` and the Coulomb coefficient may be below zero by at most this many standard deviations
/// (a motor without Coulomb friction gives estimates on both sides of 0).
pub const SIGN_SIGMAS: f64 = 2.0;

impl Identification {
    /// `Ok` when the model is physically possible and supported by the data: the relative
    /// residual at most [`MAX_RELATIVE_RESIDUAL`], `A > 0` and at
    /// least [`GAIN_SIGMAS`] standard deviations from zero, `B` and the Coulomb coefficient
    /// not below zero by more than [`SIGN_SIGMAS`] standard deviations (a small negative
    /// value within the noise of a motor without that friction passes; the estimators use
    /// `max(0, coulomb)`). The first failed rule is the error.
    pub fn plausible(&self) -> Result<(), Implausible> {
        let (a, sd) = (self.a, self.std.a);
        let r = self.relative_residual;
        if r.is_nan() || r > MAX_RELATIVE_RESIDUAL {
            return Err(Implausible::UnsupportedFit {
                relative_residual: self.relative_residual,
            });
        }
        if a.is_nan() || a <= 0.0 {
            return Err(Implausible::NonPositiveGain { a, sd });
        }
        if sd.is_nan() || a < GAIN_SIGMAS * sd {
            return Err(Implausible::UndeterminedGain { a, sd });
        }
        let (b, sd) = (self.b, self.std.b);
        if b + SIGN_SIGMAS * sd < 0.0 {
            return Err(Implausible::NegativeViscous { b, sd });
        }
        if let Some(mu) = self.coulomb {
            let sd = self.std.coulomb;
            if mu + SIGN_SIGMAS * sd < 0.0 {
                return Err(Implausible::NegativeCoulomb { mu, sd });
            }
        }
        Ok(())
    }
}

/// Physical parameters from a gain `G` (force or torque per unit input).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Physical {
    /// `G / A`.
    pub inertia: f64,
    /// `G B / A`.
    pub viscous: f64,
    /// `G mu / A`.
    pub coulomb: Option<f64>,
    /// `G c / A`.
    pub offset: Option<f64>,
    /// `G (mu s + c) / A`, when not separable.
    pub coulomb_plus_offset: Option<f64>,
}

/// A gain (force or torque per unit of input) that is not a finite number > 0.
#[derive(Debug, thiserror::Error)]
#[error("--gain {} must be a finite number > 0", algobs::params::Num(*_0))]
pub struct BadGain(pub f64);

/// Check a gain for [`Identification::physical`], when given.
pub fn check_gain(gain: Option<f64>) -> Result<(), BadGain> {
    match gain {
        Some(g) if !(g.is_finite() && g > 0.0) => Err(BadGain(g)),
        _ => Ok(()),
    }
}

/// The warning that bad samples and gaps left windows out (`None` when there is none).
pub fn left_out_warning(log: &Log, max_gap: f64, source_name: &str) -> Option<String> {
    let bad = (0..log.len()).filter(|&k| log.is_bad(k)).count();
    let gaps = log.gaps(max_gap).len();
    (bad + gaps > 0).then(|| {
        format!("{source_name}: {bad} bad sample(s) and {gaps} gap(s); the windows that contain one are left out")
    })
}

impl Identification {
    /// Physical values and their standard deviations (delta method on the covariance).
    pub fn physical(&self, gain: f64) -> (Physical, Physical) {
        let (a, b) = (self.a, self.b);
        let c = &self.covariance;
        // Gradients with respect to (A, B, third, [fourth]).
        let var = |grad: &[f64]| -> f64 {
            let mut v = 0.0;
            for (i, gi) in grad.iter().enumerate() {
                for (j, gj) in grad.iter().enumerate() {
                    v += gi * gj * c[i][j];
                }
            }
            v.max(0.0).sqrt()
        };
        let n = c.len();
        let grad_ratio = |idx: usize, val: f64| {
            // d(G x / A) = G/A dx - G x / A^2 dA.
            let mut g = vec![0.0; n];
            g[0] = -gain * val / (a * a);
            g[idx] += gain / a;
            g
        };
        let inertia_grad = {
            let mut g = vec![0.0; n];
            g[0] = -gain / (a * a);
            g
        };
        let value = Physical {
            inertia: gain / a,
            viscous: gain * b / a,
            coulomb: self.coulomb.map(|m| gain * m / a),
            offset: self.offset.map(|o| gain * o / a),
            coulomb_plus_offset: self.coulomb_plus_offset.map(|x| gain * x / a),
        };
        let std = Physical {
            inertia: var(&inertia_grad),
            viscous: var(&grad_ratio(1, b)),
            coulomb: self.coulomb.map(|m| var(&grad_ratio(2, m))),
            offset: self.offset.map(|o| var(&grad_ratio(3, o))),
            coulomb_plus_offset: self.coulomb_plus_offset.map(|x| var(&grad_ratio(2, x))),
        };
        (value, std)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The direction velocity's noise: `sqrt(17.1 h / T^3)` per unit of position noise for
    /// `w = (u(1-u))^2`, and the scatter of the estimate on a log of pure noise.
    #[test]
    fn the_direction_velocity_noise_is_what_the_weights_say() {
        let n = 20_000;
        let t: Vec<f64> = (0..n).map(|k| k as f64 * 1e-3).collect();
        let mut g = crate::sim::noise::GaussianNoise::new(1.0, 9);
        let y: Vec<f64> = (0..n).map(|_| g.sample()).collect();
        let log = Log::from_columns(t, y, vec![0.0; n]);
        let dv = direction_velocity(&log, 0.02, 1e-3);
        let (v, gain): (Vec<f64>, Vec<f64>) = dv[100..n - 100].iter().copied().unzip();
        let formula = (17.14 * 1e-3 / 0.02f64.powi(3)).sqrt();
        assert!(
            (gain[0] / formula - 1.0).abs() < 0.03,
            "{} {formula}",
            gain[0]
        );
        let sd = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        assert!((sd / gain[0] - 1.0).abs() < 0.05, "{sd} {}", gain[0]);
        assert!((noise_level(&log.position) - 1.0).abs() < 0.03);
    }

    #[test]
    fn implausible_models_are_named() {
        let id = |a: f64, b: f64, mu: f64, rel: f64| Identification {
            a,
            b,
            coulomb: Some(mu),
            offset: Some(0.0),
            coulomb_plus_offset: None,
            std: Std::from_array([1.0, 1.0, 1.0, 1.0]),
            covariance: vec![vec![0.0; 4]; 4],
            windows: 20,
            residual_rms: 0.0,
            relative_residual: rel,
            direction_fractions: [0.5, 0.5],
            note: None,
            per_direction: None,
        };
        assert_eq!(id(60.0, 15.0, 2.0, 0.01).plausible(), Ok(()));
        // Within the noise of zero friction: passes.
        assert_eq!(id(60.0, -1.9, -1.9, 0.01).plausible(), Ok(()));
        let err = |x: Identification| x.plausible().unwrap_err();
        assert!(matches!(
            err(id(-60.0, 15.0, 2.0, 0.01)),
            Implausible::NonPositiveGain { .. }
        ));
        assert!(matches!(
            err(id(0.0, 15.0, 2.0, 0.01)),
            Implausible::NonPositiveGain { .. }
        ));
        assert!(matches!(
            err(id(2.9, 15.0, 2.0, 0.01)),
            Implausible::UndeterminedGain { .. }
        ));
        assert_eq!(id(3.1, 15.0, 2.0, 0.01).plausible(), Ok(()));
        assert!(matches!(
            err(id(60.0, -2.1, 2.0, 0.01)),
            Implausible::NegativeViscous { .. }
        ));
        assert!(matches!(
            err(id(60.0, 15.0, -2.1, 0.01)),
            Implausible::NegativeCoulomb { .. }
        ));
        assert!(matches!(
            err(id(60.0, 15.0, 2.0, 0.31)),
            Implausible::UnsupportedFit { .. }
        ));
        assert!(matches!(
            err(id(60.0, 15.0, 2.0, f64::NAN)),
            Implausible::UnsupportedFit { .. }
        ));
        assert_eq!(id(60.0, 15.0, 2.0, 0.29).plausible(), Ok(()));
        let msg = err(id(-60.0, 15.0, 2.0, 0.01)).to_string();
        assert!(
            msg.contains("A = -60.") && msg.contains("<= 0") && msg.contains("longer log"),
            "{msg}"
        );
    }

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
