//! The direction of motion, `sign(theta')`, that the friction column `int w sign(theta')`
//! needs: from a short centred modulating-function velocity `-int w' theta / int w` over the
//! direction window (`w = (u(1-u))^2`; no differentiation of the data), and where that
//! velocity is far enough from zero for its sign to be trusted ([`reliable_directions`]).
//!
//! Under white position noise `sigma` the velocity has the noise `sigma sqrt(17.1 h / T^3)`
//! ([`direction_velocity`]; 46 sigma for `T = 0.02 s` at 1 kHz: 2.3 rad/s at
//! `sigma = 5e-2`), so the sign is wrong near every reversal and often elsewhere: its mean
//! `erf(v / (sqrt 2 s_v))` is a smoothed copy of the velocity that leaks into `B` and `A`
//! (errors in variables). The instrumental-variable passes ([`super::iv`]) therefore take the
//! direction from a simulated model except where this module says the data is reliable.

use super::modulator::Modulator;
use crate::read::Log;

/// The direction of motion at each sample: the sign of `-int w' theta` over a centred window
/// of about `window` seconds (`w = (u(1-u))^2`), 0 where it is exactly zero or the window does
/// not fit.
pub fn directions(log: &Log, window: f64) -> Vec<f64> {
    directions_at(log, window, log.mean_step())
}

/// [`directions`] with the typical step `h` (s) that sizes the window in samples.
pub(super) fn directions_at(log: &Log, window: f64, h: f64) -> Vec<f64> {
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
pub(super) fn reliable_directions(log: &Log, window: f64, h: f64) -> Vec<f64> {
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

/// The fractions of the samples moving forward and backward (`dir` from [`directions`]).
pub(super) fn direction_fractions(dir: &[f64]) -> [f64; 2] {
    let share = |moving: fn(f64) -> bool| {
        dir.iter().filter(|&&d| moving(d)).count() as f64 / dir.len() as f64
    };
    [share(|d| d > 0.0), share(|d| d < 0.0)]
}

/// How many standard deviations of its noise the direction estimate's velocity must be from
/// zero for its sign to be taken (a wrong sign then has probability 1.3e-3).
const RELIABLE: f64 = 3.0;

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
}
