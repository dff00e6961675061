//! `algobs response`: the finite-memory observer's frequency response, from its kernels.
//!
//! ## Derivation
//! On a uniform grid `t_k = k h` the causal observer's estimate is the FIR of its kernels
//! ([`FiniteMemoryKernels`]; module docs of `algobs::finite_memory`, "Estimator"):
//!
//! ```text
//! q_k = sum_(j=0..n) k_j y_(k-n+j) + sum_(j=0..n) m_j u_(k-n+j)          (E1)
//! ```
//!
//! with `k` the position kernel of the output `q` (velocity or disturbance), oldest sample
//! first, `T = n h` the window. Its transfer function from the position at angular frequency
//! `w = 2 pi f` is
//!
//! ```text
//! K_q(w) = sum_(j=0..n) k_j exp(-i w (n - j) h)                          (E2)
//! ```
//!
//! (a position `y(t) = Re(Y e^(i w t))` gives `q_k = Re(K_q(w) Y e^(i w t_k))`).
//!
//! **Position noise to velocity**: `H_v(f) = K_vel(w)` (E2), in (rad/s)/rad: the gain of a
//! sinusoidal position error of frequency `f` into the velocity estimate (`|H_v| ~ w` at low
//! frequency, the derivative it must be). For white noise of standard deviation `sigma` the
//! velocity's standard deviation is `sigma (sum_j k_j^2)^(1/2)` ([`FiniteMemoryKernels::bound`]).
//!
//! **Disturbance estimate**: a disturbance `d(t)` that the model does not know enters the
//! plant like `Gamma` (`theta'' + B theta' + Gamma + d = A u`). The observer is linear and
//! exact for the model: the part of `y` from the input, the initial state and a constant
//! `Gamma` gives exactly the true constant `Gamma` (the annihilation). What remains is the
//! position response to `d`, `Y_d(w) = -D(w) / (i w (i w + B))` (the plant `1/(s (s + B))`
//! from `-d` to `theta`), through `K_dist` (E2). The disturbance estimate's response to
//! `d = Re(D e^(i w t))` is therefore
//!
//! ```text
//! H_d(f) = -K_dist(w) / (i w (i w + B))                                   (E3)
//! ```
//!
//! exactly, at every sample after the first full window, whatever the initial state (the
//! homogeneous response `c0 + c1 (1 - e^(-B t))/B` is in the model's span). `H_d(0) = 1`: a
//! constant disturbance is estimated exactly. (The input kernels `m` do not enter; neither
//! does `A`; the friction-switch model moves `mu sign(theta')` into the input and leaves (E3)
//! unchanged while the direction is right.)
//!
//! **Bandwidth**: the -3 dB frequency `f_3dB`, the lowest `f` with `|H_d(f)| = 2^(-1/2)`
//! (a scan of a log grid up to Nyquist, then bisection on `f`). **Delay**: the low-frequency
//! phase delay `-arg H_d(w) / w` as `w -> 0` (evaluated at `f_3dB / 1000`), which is the group
//! delay at 0 Hz: the centroid of the disturbance estimate's impulse response. Per frequency
//! the table gives the phase `arg H_d` and the group delay `-d arg H_d / dw` ([`group_delay`]);
//! on the paper's motor the disturbance estimate is linear-phase to 1e-5 (group delay `T/2`
//! at every frequency, the window's centre: it is the window's best constant).
//!
//! **`--bandwidth HZ`** names the window by its `f_3dB`: [`window_for_bandwidth`] inverts
//! `f_3dB(T)` (decreasing in `T`) by bisection on the window, on the continuous-time limit of
//! the kernels (the grid `h = T / 2000`), so the window a bandwidth gives does not depend on
//! the log's rate; [`Response::bandwidth_hz`] gives the actual -3 dB frequency at a rate. As
//! measured (`algobs response`): `f_3dB T = 0.685` at 8 kHz for `T` = 0.02, 0.05, 0.1 s (34.16,
//! 13.71, 6.85 Hz), nearly independent of `B` (13.490 Hz at `B = 0` against 13.483 Hz at
//! `B = 15.14`, `T = 0.05` s, 1 kHz); at 1 kHz a window of 69 whole samples puts
//! `--bandwidth 10` at 9.82 Hz, at 8 kHz at 9.99 Hz.

use crate::plot::{Figure, Panel, Role, Scale, Series};
use algobs::{FiniteMemoryConfig, FiniteMemoryKernels, MotorParams, ParamError};
use serde::Serialize;

/// Samples per window of the continuous-time limit of [`window_for_bandwidth`].
pub const CONTINUOUS_SAMPLES: f64 = 2000.0;

/// The frequency response at one frequency.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Point {
    /// Frequency (Hz).
    pub frequency: f64,
    /// `|H_v(f)|`: position to velocity ((rad/s)/rad).
    pub noise_gain: f64,
    /// `|H_d(f)|`: disturbance to its estimate.
    pub disturbance_gain: f64,
    /// `arg H_d(f)` (degrees, in `(-180, 180]`).
    pub disturbance_phase_deg: f64,
    /// Group delay `-d arg H_d / dw` (s).
    pub disturbance_delay: f64,
}

/// The response of one window at one rate.
#[derive(Clone, Debug, Serialize)]
pub struct Response {
    /// Window (s).
    pub window: f64,
    /// Sampling rate (Hz).
    pub rate: f64,
    /// Viscous coefficient `B` (1/s).
    pub b: f64,
    /// The -3 dB frequency of the disturbance estimate (Hz); `None` if `|H_d|` stays above
    /// `2^(-1/2)` up to Nyquist.
    pub bandwidth_hz: Option<f64>,
    /// The disturbance estimate's delay at low frequency (s).
    pub delay: f64,
    /// Velocity standard deviation per unit of white position noise ((rad/s)/rad).
    pub white_noise_factor: f64,
    /// The table's frequencies.
    pub points: Vec<Point>,
}

/// The kernels of `window` s at `rate` Hz for viscous coefficient `b` (`A` does not enter).
pub fn kernels(b: f64, window: f64, rate: f64) -> Result<FiniteMemoryKernels, ParamError> {
    let p = MotorParams::new(1.0, b, 0.0)?;
    FiniteMemoryKernels::new(FiniteMemoryConfig::new(p, window, 1.0 / rate))
}

/// `K(w)` of (E2) for the kernel `k` at step `h`, as `(re, im)`.
fn transfer(k: &[f64], h: f64, w: f64) -> (f64, f64) {
    let n = k.len() - 1;
    k.iter().enumerate().fold((0.0, 0.0), |(re, im), (j, &kj)| {
        let (s, c) = (w * (n - j) as f64 * h).sin_cos();
        (re + kj * c, im - kj * s)
    })
}

fn step(k: &FiniteMemoryKernels) -> f64 {
    k.config().step()
}

/// `H_v(f)` (E2), as `(re, im)`.
pub fn noise_response(k: &FiniteMemoryKernels, f: f64) -> (f64, f64) {
    transfer(
        k.position_kernels().velocity,
        step(k),
        2.0 * core::f64::consts::PI * f,
    )
}

/// `H_d(f)` (E3), as `(re, im)`; `(1, 0)` at `f = 0`.
pub fn disturbance_response(k: &FiniteMemoryKernels, f: f64) -> (f64, f64) {
    if f == 0.0 {
        return (1.0, 0.0);
    }
    let w = 2.0 * core::f64::consts::PI * f;
    let b = k.config().params().b();
    let (kr, ki) = transfer(k.position_kernels().disturbance, step(k), w);
    // -K / (i w (i w + B)) = -K / (-w^2 + i w B) = K / (w^2 - i w B).
    let (dr, di) = (w * w, -w * b);
    let den = dr * dr + di * di;
    ((kr * dr + ki * di) / den, (ki * dr - kr * di) / den)
}

fn gain(z: (f64, f64)) -> f64 {
    z.0.hypot(z.1)
}

/// The group delay `-d arg H_d / dw` (s) at `f` (a central difference over `1e-4 / T` Hz;
/// undefined at a zero of the gain, where `H_d` changes sign).
pub fn group_delay(k: &FiniteMemoryKernels, f: f64) -> f64 {
    use core::f64::consts::PI;
    let window = step(k) * (k.len() - 1) as f64;
    let df = 1e-4 / window;
    let (lo, hi) = ((f - df).max(0.0), f + df);
    let arg = |f: f64| {
        let z = disturbance_response(k, f);
        z.1.atan2(z.0)
    };
    let mut d = arg(hi) - arg(lo);
    d -= 2.0 * PI * (d / (2.0 * PI)).round();
    -d / (2.0 * PI * (hi - lo))
}

/// The -3 dB frequency of the disturbance estimate (Hz), or `None` below Nyquist.
pub fn bandwidth(k: &FiniteMemoryKernels) -> Option<f64> {
    let nyquist = 0.5 / step(k);
    let window = step(k) * (k.len() - 1) as f64;
    let half = core::f64::consts::FRAC_1_SQRT_2;
    let below = |f: f64| gain(disturbance_response(k, f)) < half;
    // A log scan from well inside the pass band, 40 points per decade.
    let mut lo = 1e-3 / window;
    let ratio = 10f64.powf(1.0 / 40.0);
    let mut hi = lo * ratio;
    while !below(hi) {
        if hi >= nyquist {
            return None;
        }
        lo = hi;
        hi = (hi * ratio).min(nyquist);
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if below(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The response of `window` s at `rate` Hz at the increasing frequencies `freqs` (Hz).
pub fn response(b: f64, window: f64, rate: f64, freqs: &[f64]) -> Result<Response, ParamError> {
    let k = kernels(b, window, rate)?;
    let bw = bandwidth(&k);
    let low = bw.unwrap_or(0.5 * rate) * 1e-3;
    let z = disturbance_response(&k, low);
    let delay = -z.1.atan2(z.0) / (2.0 * core::f64::consts::PI * low);
    let points = freqs
        .iter()
        .map(|&f| {
            let d = disturbance_response(&k, f);
            let phase = d.1.atan2(d.0);
            Point {
                frequency: f,
                noise_gain: gain(noise_response(&k, f)),
                disturbance_gain: gain(d),
                disturbance_phase_deg: phase.to_degrees(),
                disturbance_delay: group_delay(&k, f),
            }
        })
        .collect();
    Ok(Response {
        window,
        rate,
        b,
        bandwidth_hz: bw,
        delay,
        white_noise_factor: k.bound(1.0).velocity,
        points,
    })
}

/// The table's frequencies: 1, 2, 5 per decade from 0.1 Hz up to Nyquist (included when not
/// on the sequence).
pub fn default_frequencies(rate: f64) -> Vec<f64> {
    let nyquist = 0.5 * rate;
    let mut v = Vec::new();
    let mut decade = 0.1;
    'outer: loop {
        for m in [1.0, 2.0, 5.0] {
            let f: f64 = m * decade;
            if f > nyquist * (1.0 + 1e-12) {
                break 'outer;
            }
            // (Rounded to the printed digits, so the table reads back as the frequency used.)
            v.push(format!("{f:.3e}").parse().expect("a number"));
        }
        decade *= 10.0;
    }
    if v.last().is_some_and(|&f| f < nyquist) {
        v.push(nyquist);
    }
    v
}

/// The window (s) whose disturbance estimate has its -3 dB frequency at `hz` Hz, for viscous
/// coefficient `b`, in the continuous-time limit (see the module docs); `None` when `hz` is
/// not positive and finite.
pub fn window_for_bandwidth(b: f64, hz: f64) -> Option<f64> {
    if !(hz.is_finite() && hz > 0.0 && b.is_finite() && b >= 0.0) {
        return None;
    }
    let f3 = |t: f64| {
        kernels(b, t, CONTINUOUS_SAMPLES / t)
            .ok()
            .and_then(|k| bandwidth(&k))
    };
    // f_3dB T is about 0.69: start around it and bracket by halving and doubling.
    let (mut lo, mut hi) = (0.5 / hz, 2.0 / hz);
    for _ in 0..60 {
        match f3(lo) {
            Some(f) if f < hz => lo *= 0.5,
            _ => break,
        }
    }
    for _ in 0..60 {
        match f3(hi) {
            Some(f) if f > hz => hi *= 2.0,
            _ => break,
        }
    }
    // Bisection on the window (geometric midpoint): f3(lo) >= hz >= f3(hi).
    for _ in 0..50 {
        let mid = (lo * hi).sqrt();
        match f3(mid) {
            Some(f) if f > hz => lo = mid,
            _ => hi = mid,
        }
        if hi / lo < 1.0 + 1e-10 {
            break;
        }
    }
    Some((lo * hi).sqrt())
}

/// The response as a text table.
pub fn table(r: &Response) -> String {
    let mut s = format!(
        "finite-memory observer, window {} s, rate {} Hz, B {} 1/s\n",
        r.window, r.rate, r.b
    );
    s += &match r.bandwidth_hz {
        Some(f) => format!("disturbance estimate: -3 dB bandwidth {f:.6} Hz, "),
        None => "disturbance estimate: above -3 dB up to Nyquist, ".into(),
    };
    s += &format!(
        "delay {:.6} s (low-frequency phase delay)\nvelocity noise: {:.6e} (rad/s) per rad of white position noise\n\n",
        r.delay, r.white_noise_factor
    );
    s += "frequency_hz  noise_gain_rad_s_per_rad  disturbance_gain  disturbance_phase_deg  disturbance_delay_s\n";
    for p in &r.points {
        s += &format!(
            "{:<12.3e}  {:<24.6e}  {:<16.6}  {:<21.3}  {:.6e}\n",
            p.frequency,
            p.noise_gain,
            p.disturbance_gain,
            p.disturbance_phase_deg,
            p.disturbance_delay
        );
    }
    s
}

/// The figure: disturbance gain and phase delay, and the noise gain, over a uniform frequency
/// axis up to a few bandwidths (or Nyquist).
pub fn figure(r: &Response) -> Result<Figure, ParamError> {
    let top = r
        .bandwidth_hz
        .map_or(0.5 * r.rate, |f| (5.0 * f).min(0.5 * r.rate));
    let n = 400;
    let freqs: Vec<f64> = (1..=n).map(|i| top * i as f64 / n as f64).collect();
    let d = response(r.b, r.window, r.rate, &freqs)?;
    let x = freqs.clone();
    let col = |g: fn(&Point) -> f64| d.points.iter().map(g).collect::<Vec<f64>>();
    let mut gain = Panel::new(
        "(a) disturbance estimate: gain |H_d(f)|",
        "|H_d|",
        vec![
            Series::level(
                Role::Limit,
                "-3 dB",
                (0.0, top),
                core::f64::consts::FRAC_1_SQRT_2,
            ),
            Series::new(
                Role::FiniteMemory,
                "",
                x.clone(),
                col(|p| p.disturbance_gain),
            ),
        ],
    );
    let mut delay = Panel::new(
        "(b) disturbance estimate: group delay −d arg H_d / dω (undefined at the gain's zeros)",
        "delay (ms)",
        vec![Series::new(
            Role::FiniteMemory,
            "",
            x.clone(),
            col(|p| p.disturbance_delay * 1e3),
        )],
    );
    let mut noise = Panel::new(
        "(c) position noise to velocity: |H_v(f)|",
        "|H_v| ((rad/s)/rad)",
        vec![Series::new(
            Role::FiniteMemory,
            "",
            x,
            col(|p| p.noise_gain),
        )],
    )
    .scale(Scale::Log);
    for p in [&mut gain, &mut delay, &mut noise] {
        p.x_label = "frequency f (Hz)".into();
    }
    Ok(Figure::new(
        "response",
        format!(
            "finite-memory observer · window {} s · {} Hz · B = {} 1/s · -3 dB at {}",
            r.window,
            r.rate,
            r.b,
            r.bandwidth_hz
                .map_or("Nyquist or above".into(), |f| format!("{f:.3} Hz"))
        ),
        vec![gain, delay, noise],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_disturbance_response_is_one_at_low_frequency_and_falls() {
        let k = kernels(15.14, 0.05, 1000.0).unwrap();
        let low = disturbance_response(&k, 0.01);
        assert!((low.0 - 1.0).abs() < 1e-4 && low.1 < 0.0, "{low:?}");
        // Its delay lies inside the window.
        let r = response(15.14, 0.05, 1000.0, &[1.0]).unwrap();
        assert!(r.delay > 0.0 && r.delay < 0.05, "{}", r.delay);
        let f3 = bandwidth(&k).unwrap();
        assert!(f3 > 2.0 && f3 < 50.0, "{f3}");
        let g = gain(disturbance_response(&k, f3));
        assert!((g - core::f64::consts::FRAC_1_SQRT_2).abs() < 1e-9);
        // The velocity's gain from the position grows like w at low frequency.
        let v = gain(noise_response(&k, 0.1));
        assert!(
            (v / (2.0 * core::f64::consts::PI * 0.1) - 1.0).abs() < 1e-3,
            "{v}"
        );
    }

    #[test]
    fn window_for_bandwidth_inverts_the_bandwidth() {
        for (b, hz) in [(15.14, 10.0), (0.0, 3.0), (15.14, 100.0)] {
            let t = window_for_bandwidth(b, hz).unwrap();
            let k = kernels(b, t, CONTINUOUS_SAMPLES / t).unwrap();
            let f = bandwidth(&k).unwrap();
            assert!((f / hz - 1.0).abs() < 1e-6, "{b} {hz}: {t} -> {f}");
        }
        assert!(window_for_bandwidth(15.14, -1.0).is_none());
    }
}
