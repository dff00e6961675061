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
//! squares whitens each window with it. The covariance `s^2 (Phi'Phi)^-1` of the whitened
//! problem, with the residual variance `s^2`, is the uncertainty. With a known gain
//! `G` (force or torque per unit input), `inertia = G/A`, `viscous = G B/A`,
//! `coulomb = G mu/A`, `offset = G c/A` (uncertainties by the delta method).
//!
//! The direction `sign(theta')` comes from a short centred modulating-function velocity,
//! `-int w' theta / int w` over `direction_window` (again no differentiation). When the data
//! turns (almost) only one way, `int w sign(theta')` and `int w` are the same column: `mu` and
//! `c` cannot be separated, and only their combination is reported.
//!
//! ## Quadrature
//! Trapezoidal on the (possibly jittered) sample times for the position terms; the input term
//! is integrated exactly per sample interval for a held input (`w` has a polynomial
//! antiderivative), by trapezoid for a smooth one.

pub mod json;
pub mod linalg;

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
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            window: 0.5,
            order: 4,
            direction_window: 0.02,
            input_model: InputModel::ZeroOrderHold,
            max_gap: f64::INFINITY,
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

/// Why identification failed.
#[derive(Debug, thiserror::Error)]
pub enum IdentifyError {
    /// Too few windows.
    #[error("the log is too short for identification: {windows} windows of {window} s (at least {needed} are needed): a shorter window or a longer log")]
    TooShort {
        /// Windows available.
        windows: usize,
        /// Window length.
        window: f64,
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
    e
}

/// A least-squares fit: the parameters, their covariance, the residual RMS and the relative
/// residual ([`Identification::relative_residual`]).
type Fit = (Vec<f64>, Vec<Vec<f64>>, f64, f64);

/// Generalised least squares over windows of `k` correlated equations each: every window's
/// rows are whitened with the Cholesky factor of their noise covariance
/// `S_pq = sum_k (w_p'' - B w_p')(w_q'' - B w_q') dt^2` (white position noise), then ordinary
/// least squares; returns estimate, covariance, residual RMS and relative residual.
fn gls(eqs: &[Equation], k: usize, rows: impl Fn(&Equation) -> Vec<f64>, b: f64) -> Option<Fit> {
    let mut x = Vec::with_capacity(eqs.len());
    let mut y = Vec::with_capacity(eqs.len());
    for block in eqs.chunks(k) {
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
        let l = cholesky(&s)?;
        // Solve L z = v for the block's y and each regressor column.
        let raw: Vec<Vec<f64>> = block.iter().map(&rows).collect();
        let ys: Vec<f64> = block.iter().map(|e| e.y).collect();
        let cols = raw[0].len();
        let fw = |v: &[f64]| {
            let mut z = vec![0.0; v.len()];
            for i in 0..v.len() {
                z[i] = (v[i] - (0..i).map(|j| l[i][j] * z[j]).sum::<f64>()) / l[i][i];
            }
            z
        };
        let yw = fw(&ys);
        let xw: Vec<Vec<f64>> = (0..cols)
            .map(|c| fw(&raw.iter().map(|r| r[c]).collect::<Vec<_>>()))
            .collect();
        for i in 0..block.len() {
            y.push(yw[i]);
            x.push((0..cols).map(|c| xw[c][i]).collect());
        }
    }
    let y_rms = (y.iter().map(|v| v * v).sum::<f64>() / y.len() as f64).sqrt();
    least_squares(&x, &y).map(|(p, cov, rms)| (p, cov, rms, rms / y_rms))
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
    let windows = if per >= 8 {
        (log.len().saturating_sub(1)) / per
    } else {
        0
    };
    if windows < 8 {
        return Err(IdentifyError::TooShort {
            windows,
            window: opts.window,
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
            needed: 8,
        });
    }
    let windows = usable.len();
    let eqs: Vec<Equation> = usable
        .into_iter()
        .flat_map(|i| mods.iter().map(move |&md| (i, md)))
        .map(|(i, md)| equation(log, &dir, i * per, (i + 1) * per, md, opts.input_model))
        .collect();
    let separable = fwd.min(bwd) >= 0.02;
    // Two passes: B from unit-weight least squares sets the noise covariance of the second.
    let fit = |rows: &dyn Fn(&Equation) -> Vec<f64>| {
        let first = gls(&eqs, k, rows, 0.0)?;
        gls(&eqs, k, rows, first.0[1])
    };
    if separable {
        let (p, cov, rms, rel) = fit(&|e: &Equation| vec![e.f_v, e.f_w1, -e.f_sign, -e.f_one])
            .ok_or(IdentifyError::Singular)?;
        // y = A f_v - B+ f_vel+ - B- f_vel- - mu+ f_dir+ + mu- f_dir-.
        let pd_rows = |e: &Equation| vec![e.f_v, -e.f_vel[0], -e.f_vel[1], -e.f_dir[0], e.f_dir[1]];
        let per_direction = gls(&eqs, k, pd_rows, p[1]).map(|(q, c, _, _)| PerDirection {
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
        let (p, cov, rms, rel) =
            fit(&|e: &Equation| vec![e.f_v, e.f_w1, -e.f_one]).ok_or(IdentifyError::Singular)?;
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
#[error("--gain {0} must be a finite number > 0")]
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

    #[test]
    fn modulating_functions_vanish_with_their_slope_and_integrate_right() {
        for md in modulators(4).into_iter().chain([Modulator { a: 2, b: 2 }]) {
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
            assert!(
                (num1 - md.eval(u).1).abs() < 1e-6 && (num2 - md.eval(u).2).abs() < 1e-5,
                "{md:?}"
            );
        }
    }
}
