//! WPILib SysId's feedforward gains, `V = kS sgn(v) + kV v + kA a + kOffset`: the model
//! `theta'' + B theta' + mu sgn(theta') + c = A V` divided by `A`, so `kA = 1/A`,
//! `kV = B/A`, `kS = mu/A`, `kOffset = c/A` (volts per unit of the position, per second, per
//! second squared).
//!
//! Two ways to them:
//! - [`from_model`]: an identified model (the modulating functions of the parent module)
//!   converted, with the delta method's standard deviations `sqrt(g' C g)` for the gradient
//!   `g` of each gain in `(A, B, mu, c)` and the model's covariance `C`.
//! - [`fit_tests`]: a SysId routine's tests (each from rest; a quasistatic ramp or a dynamic
//!   step, at a robot's 20 ms loop, from a quantized encoder), fitted by output error: the
//!   gains minimise `sum (theta_k - theta0_i - sim_k(gains))^2` over every test `i` and
//!   sample `k`, where `sim` is the exact solution of the model for the held voltage from
//!   rest ([`super::trajectory::simulate`]; the voltage a loop logs acts until the next loop) and
//!   each test's starting position `theta0_i` is its mean residual (a separable least-squares
//!   problem: Golub and Pereyra's variable projection, so the gains' Jacobian is the one of
//!   the projected residual). The position is never differentiated: the encoder's counts
//!   enter as they are, their rounding a noise of a count's width that the fit averages
//!   (a central difference of counts at 50 Hz is the acceleration noise SysId suffers).
//!   Gauss-Newton from a least-squares start on the data's differences (SysId's own
//!   regression), each step halved until the sum of squares falls; the covariance is
//!   `s^2 (J'J)^-1` of the last Jacobian (`s^2` the residual variance, as if the rounding
//!   were white, which at low speeds it is not: read the deviations as a scale).

use super::linalg::least_squares;
use super::trajectory::simulate;
use super::IdentifyError;
use crate::read::Log;
use algobs::InputModel;
use serde::Serialize;

/// SysId's gains (in the log's units: volts and the position's unit).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Gains {
    /// Static friction voltage.
    #[serde(rename = "kS")]
    pub ks: f64,
    /// Voltage per unit of velocity.
    #[serde(rename = "kV")]
    pub kv: f64,
    /// Voltage per unit of acceleration.
    #[serde(rename = "kA")]
    pub ka: f64,
    /// A constant voltage (gravity, a bias); absent where it is not separable or not fitted.
    #[serde(rename = "kOffset", skip_serializing_if = "Option::is_none")]
    pub koffset: Option<f64>,
}

/// The gains with their standard deviations and how they were found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SysId {
    /// The gains.
    #[serde(flatten)]
    pub gains: Gains,
    /// Their standard deviations.
    pub std: Gains,
    /// How: "output error" or "model".
    pub method: &'static str,
    /// The samples fitted.
    pub samples: usize,
    /// RMS of the position residual (output error), in the position's unit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residual_rms: Option<f64>,
}

/// The gains of the model `(A, B, mu, c)` with covariance `cov` (4x4; or 3x3 for
/// `(A, B, mu s + c)` where friction and offset are one constant, then `kS` is that constant's
/// and `kOffset` absent).
pub fn from_model(p: &[f64], cov: &[Vec<f64>]) -> SysId {
    let a = p[0];
    let n = p.len().min(cov.len());
    // Gradients of kA = 1/A, kV = B/A, kS = mu/A, kOffset = c/A in (A, B, mu, c).
    let grad = |j: usize| -> Vec<f64> {
        let mut g = vec![0.0; n];
        if j == 0 {
            g[0] = -1.0 / (a * a);
        } else {
            g[0] = -p[j] / (a * a);
            g[j] = 1.0 / a;
        }
        g
    };
    let sd = |j: usize| {
        let g = grad(j);
        let v: f64 = (0..n)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .map(|(r, c)| g[r] * cov[r][c] * g[c])
            .sum();
        v.max(0.0).sqrt()
    };
    let offset = n == 4;
    SysId {
        gains: Gains {
            ks: p[2] / a,
            kv: p[1] / a,
            ka: 1.0 / a,
            koffset: offset.then(|| p[3] / a),
        },
        std: Gains {
            ks: sd(2),
            kv: sd(1),
            ka: sd(0),
            koffset: offset.then(|| sd(3)),
        },
        method: "model",
        samples: 0,
        residual_rms: None,
    }
}

/// The model's `(A, B, mu, c)` of gains `q = (kS, kV, kA, kOffset)`.
fn model(q: &[f64]) -> [f64; 4] {
    let a = 1.0 / q[2];
    [a, q[1] * a, q[0] * a, q.get(3).copied().unwrap_or(0.0) * a]
}

/// The projected residual of every test (module docs) for gains `q`; `None` where the model
/// cannot be simulated (`kA` or `kV` not positive).
fn residual(tests: &[Log], q: &[f64]) -> Option<Vec<f64>> {
    if !(q[2] > 0.0 && q[1] > 0.0) {
        return None;
    }
    let mut r = Vec::new();
    for test in tests {
        let sim = simulate(&test.t, &test.input, model(q), InputModel::ZeroOrderHold, 1)?;
        let d: Vec<f64> = test
            .position
            .iter()
            .zip(&sim.theta)
            .map(|(x, s)| x - s)
            .collect();
        let mean = d.iter().sum::<f64>() / d.len() as f64;
        r.extend(d.iter().map(|v| v - mean));
    }
    r.iter().all(|v| v.is_finite()).then_some(r)
}

fn sum_sq(r: &[f64]) -> f64 {
    r.iter().map(|v| v * v).sum()
}

/// SysId's regression as the start: `V = kS sgn(v) + kV v + kA a (+ kOffset)` on each test's
/// central differences `v = (x_(k+1) - x_(k-1))/(t_(k+1) - t_(k-1))`,
/// `a = 2 ((x_(k+1) - x_k)/h_k - (x_k - x_(k-1))/h_(k-1)) / (t_(k+1) - t_(k-1))` at the
/// samples that move, with the voltage's mean over the two intervals.
fn start(tests: &[Log], offset: bool) -> Option<Vec<f64>> {
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for test in tests {
        let (t, p, u) = (&test.t, &test.position, &test.input);
        for k in 1..test.len().saturating_sub(1) {
            let (h0, h1) = (t[k] - t[k - 1], t[k + 1] - t[k]);
            let v = (p[k + 1] - p[k - 1]) / (h0 + h1);
            let a = 2.0 * ((p[k + 1] - p[k]) / h1 - (p[k] - p[k - 1]) / h0) / (h0 + h1);
            if v == 0.0 || p[k + 1] == p[k] || p[k] == p[k - 1] {
                continue;
            }
            let mut row = vec![v.signum(), v, a];
            if offset {
                row.push(1.0);
            }
            x.push(row);
            y.push(0.5 * (u[k - 1] + u[k]));
        }
    }
    least_squares(&x, &y).map(|(q, _, _)| q)
}

/// Gauss-Newton steps at most.
const MAX_STEPS: usize = 60;

/// The relative step of the central differences of the Jacobian.
const JACOBIAN_STEP: f64 = 1e-6;

/// Fit the gains to a SysId routine's tests by output error (module docs); each test a log of
/// its own (time from its start, the voltage held between samples), from rest. `offset`: fit
/// `kOffset` too (the tests must go both ways).
pub fn fit_tests(tests: &[Log], offset: bool) -> Result<SysId, IdentifyError> {
    let samples: usize = tests.iter().map(Log::len).sum();
    if tests.is_empty() || samples < 20 {
        return Err(IdentifyError::Options(format!(
            "a SysId routine needs tests with samples: found {} tests, {samples} samples",
            tests.len()
        )));
    }
    let mut q = start(tests, offset).ok_or(IdentifyError::Singular)?;
    // A start that cannot be simulated (SysId's regression on noisy differences can give a
    // kA or kV of the wrong sign): their magnitudes.
    q[1] = q[1].abs().max(1e-9);
    q[2] = q[2].abs().max(1e-9);
    q[0] = q[0].abs();
    let mut r = residual(tests, &q).ok_or(IdentifyError::Singular)?;
    let mut cost = sum_sq(&r);
    let jacobian = |q: &[f64]| -> Option<Vec<Vec<f64>>> {
        let mut cols = Vec::with_capacity(q.len());
        for j in 0..q.len() {
            let h = JACOBIAN_STEP * q[j].abs().max(1e-3 * q[1].abs().max(q[2].abs()));
            let (mut up, mut down) = (q.to_vec(), q.to_vec());
            up[j] += h;
            down[j] -= h;
            let (ru, rd) = (residual(tests, &up)?, residual(tests, &down)?);
            cols.push(
                ru.iter()
                    .zip(&rd)
                    .map(|(a, b)| (a - b) / (2.0 * h))
                    .collect::<Vec<_>>(),
            );
        }
        Some(
            (0..cols[0].len())
                .map(|i| cols.iter().map(|c| c[i]).collect())
                .collect(),
        )
    };
    for _ in 0..MAX_STEPS {
        let jac = jacobian(&q).ok_or(IdentifyError::Singular)?;
        let neg: Vec<f64> = r.iter().map(|v| -v).collect();
        let (step, _, _) = least_squares(&jac, &neg).ok_or(IdentifyError::Singular)?;
        let mut scale = 1.0;
        let mut moved = false;
        for _ in 0..30 {
            let trial: Vec<f64> = q.iter().zip(&step).map(|(a, d)| a + scale * d).collect();
            if let Some(rt) = residual(tests, &trial) {
                let c = sum_sq(&rt);
                if c < cost {
                    let small = step
                        .iter()
                        .zip(&q)
                        .all(|(d, a)| (scale * d).abs() <= 1e-10 * a.abs().max(1e-12));
                    q = trial;
                    r = rt;
                    cost = c;
                    moved = !small;
                    break;
                }
            }
            scale *= 0.5;
        }
        if !moved {
            break;
        }
    }
    let jac = jacobian(&q).ok_or(IdentifyError::Singular)?;
    let (_, cov, rms) = least_squares(&jac, &r).ok_or(IdentifyError::Singular)?;
    let sd = |j: usize| cov[j][j].max(0.0).sqrt();
    Ok(SysId {
        gains: Gains {
            ks: q[0],
            kv: q[1],
            ka: q[2],
            koffset: offset.then(|| q[3]),
        },
        std: Gains {
            ks: sd(0),
            kv: sd(1),
            ka: sd(2),
            koffset: offset.then(|| sd(3)),
        },
        method: "output error",
        samples,
        residual_rms: Some(rms),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A routine of the model: ramps and steps each way from rest, 50 Hz, 2048 counts a turn.
    fn routine(g: [f64; 3]) -> Vec<Log> {
        let h = 0.02;
        let mut tests = Vec::new();
        for (ramp, sign, n) in [
            (true, 1.0, 400),
            (true, -1.0, 400),
            (false, 1.0, 100),
            (false, -1.0, 100),
        ] {
            let t: Vec<f64> = (0..n).map(|k| k as f64 * h).collect();
            let u: Vec<f64> = t
                .iter()
                .map(|&s| sign * if ramp { 0.5 * s } else { 6.0 })
                .collect();
            let sim = simulate(
                &t,
                &u,
                model(&[g[0], g[1], g[2], 0.0]),
                InputModel::ZeroOrderHold,
                1,
            )
            .unwrap();
            let x = sim
                .theta
                .iter()
                .map(|th| (th * 2048.0).floor() / 2048.0)
                .collect();
            tests.push(Log::from_columns(t, x, u));
        }
        tests
    }

    #[test]
    fn the_gains_of_a_quantized_routine_come_back() {
        let truth = [0.25, 0.9425, 0.12566];
        let id = fit_tests(&routine(truth), true).unwrap();
        let g = id.gains;
        for (got, want) in [(g.ks, truth[0]), (g.kv, truth[1]), (g.ka, truth[2])] {
            assert!((got / want - 1.0).abs() < 2e-3, "{g:?}");
        }
    }

    #[test]
    fn a_model_converts_with_its_deviations() {
        let cov = vec![
            vec![4.0, 0.0, 0.0, 0.0],
            vec![0.0; 4],
            vec![0.0; 4],
            vec![0.0; 4],
        ];
        let s = from_model(&[50.0, 7.5, 12.5, 0.0], &cov);
        assert!((s.gains.ka - 0.02).abs() < 1e-15 && (s.gains.kv - 0.15).abs() < 1e-15);
        // sd(kA) = sd(A)/A^2.
        assert!((s.std.ka - 2.0 / 2500.0).abs() < 1e-15);
    }
}
