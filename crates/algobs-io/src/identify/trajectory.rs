//! The noise-free trajectory of a model simulated from the log's input alone ([`simulate`]):
//! the instruments of the instrumental-variable passes ([`super::iv`]) are the equations of
//! this trajectory, and its direction of motion ([`Simulated::sigma_at`]) replaces the noisy
//! one of the data where the data does not tell it reliably.

use super::modulator::Modulator;
use algobs::InputModel;

/// A simulated trajectory ([`simulate`]).
pub struct Simulated {
    /// Position at the samples (from 0 at `t[0]`).
    pub theta: Vec<f64>,
    /// Velocity at the samples.
    pub omega: Vec<f64>,
    /// Where the friction's direction `sigma` changes: `(time, new sigma)`, with the
    /// Coulomb friction `mu sigma`: `sigma = sign(omega)` in motion, `(A V - c)/mu` at rest
    /// (Karnopp: the friction that holds the motor, `|sigma| <= 1`); 0 before the first
    /// entry.
    pub switches: Vec<(f64, f64)>,
    /// Where the motion changes between forward, at rest and backward (the times of the
    /// switches of `sign(omega)`; a change of `sigma` within a stick is not one).
    pub turns: Vec<f64>,
}

impl Simulated {
    /// The direction of motion at each sample, `sign(omega)` (0 at rest).
    pub fn directions(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|&w| if w == 0.0 { 0.0 } else { w.signum() })
            .collect()
    }

    /// Whether the motion turns (forward, at rest, backward) in `[t0, t1]`.
    pub fn turns_within(&self, t0: f64, t1: f64) -> bool {
        let i = self.turns.partition_point(|&s| s < t0);
        self.turns.get(i).is_some_and(|&s| s <= t1)
    }

    /// `sigma` at time `t` (the value of the last switch at or before `t`).
    pub fn sigma_at(&self, t: f64) -> f64 {
        match self.switches.partition_point(|&(s, _)| s <= t) {
            0 => 0.0,
            i => self.switches[i - 1].1,
        }
    }

    /// `int_t0^t1 w((s - t0)/(t1 - t0)) sigma(s) ds`, exactly: the sum over the pieces of
    /// constant `sigma` of `sigma (t1 - t0) (W(u_b) - W(u_a))`, `W` the
    /// antiderivative of `w` ([`Modulator::antiderivative`]).
    pub fn signed_integral(&self, md: Modulator, t0: f64, t1: f64) -> f64 {
        let span = t1 - t0;
        let first = self.switches.partition_point(|&(t, _)| t <= t0);
        let mut dir = if first == 0 {
            0.0
        } else {
            self.switches[first - 1].1
        };
        let mut ua = 0.0;
        let mut sum = 0.0;
        for &(t, d) in &self.switches[first..] {
            if t >= t1 {
                break;
            }
            let ub = (t - t0) / span;
            sum += dir * (md.antiderivative(ub) - md.antiderivative(ua));
            dir = d;
            ua = ub;
        }
        sum += dir * (md.antiderivative(1.0) - md.antiderivative(ua));
        span * sum
    }
}

/// The motor model's velocity and position, simulated from the log's input alone (no
/// measured position enters), from rest at `t[0]`:
/// `omega' = A V - B omega - mu sign(omega) - c`, with Karnopp's stick at zero velocity
/// (a motor at rest stays there while `|A V - c| <= mu`). Each sample interval is cut into
/// `substeps` pieces over which the input is constant (held: `V[j]`; smooth: the linear
/// interpolation at the piece's midpoint) and the linear equation is solved exactly,
/// `omega(tau) = omega_0 e^(-B tau) + u (1 - e^(-B tau)) / B` with `u = A V - c - mu s`; where
/// it reaches zero, at `tau = ln(1 - B omega_0 / u) / B`, the motor stops, and breaks away
/// again at once (the other way) if `|A V - c| > mu`. The position is the exact integral
/// `theta(tau) = theta_0 + u tau / B + (omega_0 - u / B)(1 - e^(-B tau)) / B`. A non-finite
/// input acts as 0. `None` unless `B > 0` and every value is finite (a model that is not
/// stable has no bounded trajectory to serve as instrument).
pub fn simulate(
    t: &[f64],
    input: &[f64],
    [a, b, mu, c]: [f64; 4],
    model: InputModel,
    substeps: usize,
) -> Option<Simulated> {
    if !(b > 0.0 && a.is_finite() && b.is_finite() && mu.is_finite() && c.is_finite()) {
        return None;
    }
    let n = t.len();
    let fin = |v: f64| if v.is_finite() { v } else { 0.0 };
    let m = substeps.max(1);
    let mut out = Simulated {
        theta: vec![0.0; n],
        omega: vec![0.0; n],
        switches: Vec::new(),
        turns: Vec::new(),
    };
    let mut moving = 0.0f64;
    let (mut w, mut th, mut dir) = (0.0f64, 0.0f64, 0.0f64);
    for j in 0..n.saturating_sub(1) {
        let dt = (t[j + 1] - t[j]) / m as f64;
        if !(dt > 0.0 && dt.is_finite()) {
            out.omega[j + 1] = w;
            out.theta[j + 1] = th;
            continue;
        }
        let (v0, v1) = (fin(input[j]), fin(input[j + 1]));
        for i in 0..m {
            let v = match model {
                InputModel::ZeroOrderHold => v0,
                InputModel::Smooth => v0 + (i as f64 + 0.5) / m as f64 * (v1 - v0),
            };
            let start = t[j] + i as f64 * dt;
            let mut left = dt;
            // At most: run to a stop, break away, run on.
            for _ in 0..3 {
                if left <= 0.0 {
                    break;
                }
                let net = a * v - c;
                let s = if w != 0.0 {
                    w.signum()
                } else if net.abs() <= mu {
                    0.0
                } else {
                    net.signum()
                };
                // At rest the friction balances the drive: mu sigma + c = A V.
                let sigma = if s != 0.0 {
                    s
                } else if mu > 0.0 {
                    net / mu
                } else {
                    0.0
                };
                if sigma != dir {
                    out.switches.push((start + dt - left, sigma));
                    dir = sigma;
                }
                if s != moving {
                    out.turns.push(start + dt - left);
                    moving = s;
                }
                if s == 0.0 {
                    break;
                }
                let u = a * v - c - mu * s;
                // Time to reach zero velocity, when the drive u opposes the motion.
                let stop = if u * s < 0.0 {
                    (1.0 - b * w / u).ln() / b
                } else {
                    f64::INFINITY
                };
                let tau = stop.min(left);
                let e = (-b * tau).exp();
                th += u * tau / b + (w - u / b) * (1.0 - e) / b;
                w = if stop <= left {
                    0.0
                } else {
                    w * e + u * (1.0 - e) / b
                };
                left -= tau;
            }
        }
        out.omega[j + 1] = w;
        out.theta[j + 1] = th;
    }
    out.theta
        .iter()
        .chain(&out.omega)
        .all(|v| v.is_finite())
        .then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simulation_follows_the_closed_forms() {
        let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-3).collect();
        // No friction, constant input: omega = (A V / B) (1 - e^(-B t)),
        // theta = (A V / B) (t - (1 - e^(-B t)) / B).
        let (a, b, v) = (60.0, 15.0, 0.5);
        let sim = simulate(
            &t,
            &vec![v; t.len()],
            [a, b, 0.0, 0.0],
            InputModel::Smooth,
            8,
        )
        .unwrap();
        let (th, om) = (&sim.theta, &sim.omega);
        for k in [10, 500, 2000] {
            let tk = t[k];
            let w = a * v / b * (1.0 - (-b * tk).exp());
            let x = a * v / b * (tk - (1.0 - (-b * tk).exp()) / b);
            assert!((om[k] - w).abs() < 1e-12 * (1.0 + w), "{k} {} {w}", om[k]);
            assert!((th[k] - x).abs() < 1e-12 * (1.0 + x), "{k} {} {x}", th[k]);
        }
        // Coulomb friction and an offset lower the steady state to (A V - mu - c) / B.
        let om = simulate(
            &t,
            &vec![v; t.len()],
            [a, b, 2.0, 1.0],
            InputModel::Smooth,
            8,
        )
        .unwrap()
        .omega;
        assert!((om[2000] - (a * v - 3.0) / b).abs() < 1e-9, "{}", om[2000]);
        // Backward drive: the friction opposes the motion, -(A V - mu) / B.
        let om = simulate(
            &t,
            &vec![-v; t.len()],
            [a, b, 2.0, 0.0],
            InputModel::Smooth,
            8,
        )
        .unwrap()
        .omega;
        assert!((om[2000] + (a * v - 2.0) / b).abs() < 1e-9, "{}", om[2000]);
        // A drive below the Coulomb level leaves the motor at rest (Karnopp).
        let om = simulate(
            &t,
            &vec![0.03; t.len()],
            [a, b, 2.0, 0.0],
            InputModel::Smooth,
            8,
        )
        .unwrap()
        .omega;
        assert!(om.iter().all(|&w| w == 0.0));
        // Held input: the interval [t_j, t_j+1) sees V[j]; a unit step at sample 1000 moves
        // the motor from t[1000] on, a smooth input half an interval earlier.
        let step: Vec<f64> = (0..t.len())
            .map(|k| if k >= 1000 { 1.0 } else { 0.0 })
            .collect();
        let zoh = simulate(&t, &step, [a, b, 0.0, 0.0], InputModel::ZeroOrderHold, 8)
            .unwrap()
            .omega;
        let smooth = simulate(&t, &step, [a, b, 0.0, 0.0], InputModel::Smooth, 8)
            .unwrap()
            .omega;
        assert_eq!(zoh[1000], 0.0);
        assert!(smooth[1000] > 0.0 && zoh[1001] > smooth[1000]);
        let w = a / b * (1.0 - (-b * 1e-3f64).exp());
        assert!((zoh[1001] - w).abs() < 1e-12, "{} {w}", zoh[1001]);
        // A reversal: forward under +V until t = 1, then -V: the motor stops where
        // omega(1) e^(-B tau) + u (1 - e^(-B tau)) / B = 0 with u = -A V - mu, and breaks away
        // backward at once.
        let rev: Vec<f64> = t.iter().map(|&x| if x < 1.0 { v } else { -v }).collect();
        let mu = 2.0;
        let sim = simulate(&t, &rev, [a, b, mu, 0.0], InputModel::ZeroOrderHold, 8).unwrap();
        let w1 = sim.omega[1000];
        let u = -a * v - mu;
        let stop = 1.0 + (1.0 - b * w1 / u).ln() / b;
        assert_eq!(sim.switches.len(), 2, "{:?}", sim.switches);
        assert_eq!(sim.switches[0], (0.0, 1.0));
        assert!(
            (sim.switches[1].0 - stop).abs() < 1e-12,
            "{:?} {stop}",
            sim.switches
        );
        assert_eq!(sim.switches[1].1, -1.0);
        assert_eq!(sim.turns, vec![sim.switches[0].0, sim.switches[1].0]);
        assert!(sim.turns_within(stop - 1e-9, stop + 1e-9) && !sim.turns_within(0.5, 0.9));
        let x = (-b * (stop - 1.0)).exp();
        assert!((w1 * x + u * (1.0 - x) / b).abs() < 1e-12);
        // The signed integral over a window around the reversal, against a fine midpoint sum.
        let md = Modulator { a: 3, b: 6 };
        let (t0, t1) = (0.7, 1.3);
        let fine = 200_000;
        let brute: f64 = (0..fine)
            .map(|i| {
                let u = (i as f64 + 0.5) / fine as f64;
                let s = if t0 + u * (t1 - t0) < stop { 1.0 } else { -1.0 };
                md.eval(u).0 * s
            })
            .sum::<f64>()
            * (t1 - t0)
            / fine as f64;
        let exact = sim.signed_integral(md, t0, t1);
        assert!((exact - brute).abs() < 1e-9, "{exact} {brute}");
        // An unstable model has no instrument.
        assert!(simulate(&t, &step, [a, -1.0, 0.0, 0.0], InputModel::Smooth, 8).is_none());
    }
}
