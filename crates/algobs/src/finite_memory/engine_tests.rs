//! Tests of the engine: `psi`, and exactness on an uneven grid.
use super::*;

#[test]
fn psi_series_and_closed_form_agree() {
    let b = 3.0;
    let s = TimeWindow::new(
        1.0,
        b,
        (0.001, 0.001),
        InputModel::Smooth,
        0.0,
        [WindowSlot::default(); 8],
    );
    assert!(s.psi.series());
    let mut c = TimeWindow::new(
        1.0,
        b,
        (1.0, 1.0),
        InputModel::Smooth,
        0.0,
        [WindowSlot::default(); 8],
    );
    assert!(!c.psi.series());
    for &tau in &[0.01, 0.05, 0.1, 0.15] {
        let e = libm::exp(-b * tau);
        let (ps, pc) = (s.psi.value(tau, e), c.psi.value(tau, e));
        assert!((ps - pc).abs() < 1e-11 * pc, "{tau}: {ps} {pc}");
        let (qs, qc) = (s.psi.prime(tau, e), c.psi.prime(tau, e));
        assert!((qs - qc).abs() < 1e-12 * qc, "{tau}: {qs} {qc}");
        // psi'' = e^(-B tau): a central difference of psi'.
        let d = 1e-6;
        let num = (c.psi.prime(tau + d, libm::exp(-b * (tau + d)))
            - c.psi.prime(tau - d, libm::exp(-b * (tau - d))))
            / (2.0 * d);
        assert!((num - e).abs() < 1e-8, "{num} {e}");
        // psi'' + B psi' = 1 (r'' + B r' = 1 of the design notes).
        assert!((e + b * c.psi.prime(tau, e) - 1.0).abs() < 1e-14);
    }
    // B = 0: psi = tau^2/2, psi' = tau.
    let zero = crate::finite_memory::psi::Psi::new(0.0, 0.001);
    assert_eq!(zero.value(0.2, 1.0), 0.5 * 0.2 * 0.2);
    assert!((zero.prime(0.2, 1.0) - 0.2).abs() < 1e-16);
    c.reset();
}

/// Exact on a trajectory of the model on a jittered grid, with the exact sampled response
/// of a linear input (a second, independent evaluation: the closed-form solution).
#[test]
fn exact_on_an_uneven_grid_with_a_linear_input() {
    let (a, b, gamma) = (61.14, 15.14, 2.0);
    // u(t) = u0 + u1 t: theta = p0 + p1 (1 - e^-Bt)/B + particular, particular for
    // theta'' + B theta' = A u - Gamma: q(t) = c2 t^2 + c1 t with 2 c2 B = A u1,
    // 2 c2 + B c1 = A u0 - Gamma.
    let (u0, u1) = (0.7, 0.4);
    let c2 = a * u1 / (2.0 * b);
    let c1 = (a * u0 - gamma - 2.0 * c2) / b;
    let (p0, v0) = (3.0, -1.0);
    let k = v0 - c1; // homogeneous velocity part at 0
    let theta = |t: f64| p0 + k * (1.0 - libm::exp(-b * t)) / b + c2 * t * t + c1 * t;
    let omega = |t: f64| k * libm::exp(-b * t) + 2.0 * c2 * t + c1;
    for direct in [false, true] {
        let mut w = TimeWindow::new(
            a,
            b,
            (0.05, 0.05),
            InputModel::Smooth,
            0.0,
            [WindowSlot::default(); 200],
        );
        if direct {
            w.force_direct();
        }
        let mut t = 0.0;
        let mut worst: f64 = 0.0;
        let mut ready = 0;
        for i in 0..2000 {
            // Deterministic jitter of +-40 % around 1 ms.
            let h = 1e-3 * (1.0 + 0.4 * libm::sin(i as f64 * 1.7));
            if i > 0 {
                t += h;
            }
            if let Some([v, acc, g]) = w.push(t, theta(t), u0 + u1 * t, 0.0) {
                ready += 1;
                worst = worst.max((v - omega(t)).abs());
                let alpha = a * (u0 + u1 * t) - b * omega(t) - gamma;
                assert!((acc - alpha).abs() < 1e-6, "{acc} {alpha}");
                assert!((g - gamma).abs() < 1e-7, "{g}");
            }
        }
        assert!(ready > 1900, "{ready}");
        assert!(worst < 1e-9, "direct {direct}: {worst}");
    }
}

/// Long windows (`B T` = 15 and 46): the queue against the window re-summed at every sample
/// over a minute of +-30 % jittered steps with reversals, the friction-switch model on given
/// directions, a step longer than the window and a reset; estimates and bounds to rounding.
#[test]
fn the_queue_equals_the_resum() {
    use crate::finite_memory::test_motor::sine_log;
    let h = 1e-3;
    let times: std::vec::Vec<f64> = (0..60_000)
        .map(|k| k as f64 * h + 0.3 * h * libm::sin(k as f64 * 1.7))
        .collect();
    for (b, model) in [
        (15.14, InputModel::Smooth),
        (46.0, InputModel::ZeroOrderHold),
    ] {
        let (samples, truth) = sine_log(61.14, b, &times, 0.0, 2.0, 0.0, 1e-3);
        let mk = || {
            TimeWindow::new(
                61.14,
                b,
                (1.0, 1.0),
                model,
                2.0 / 61.14,
                std::vec![WindowSlot::default(); 2100],
            )
        };
        let (mut q, mut d) = (mk(), mk());
        d.force_direct();
        assert!(q.queue_on && !d.queue_on && !d.sliding);
        let (mut worst, mut bound, mut ready) = ([0f64; 3], 0f64, 0usize);
        for (k, s) in samples.iter().enumerate() {
            if (30.0..31.5).contains(&s.t) {
                // (A 1.5 s pause of the sampling; the motor runs on.)
                continue;
            }
            if k == 45_000 {
                q.reset();
                d.reset();
            }
            let dir = if truth[k].abs() > 0.05 {
                truth[k].signum()
            } else {
                0.0
            };
            let (a, c) = (
                q.push(s.t, s.position, s.input, dir),
                d.push(s.t, s.position, s.input, dir),
            );
            assert_eq!(a.is_some(), c.is_some(), "B = {b}, sample {k}");
            let (Some(a), Some(c)) = (a, c) else { continue };
            ready += 1;
            for j in 0..3 {
                worst[j] = worst[j].max((a[j] - c[j]).abs() / c[j].abs().max(1.0));
            }
            if k % 101 == 0 {
                let (fa, fc) = (q.bound_factors().unwrap(), d.bound_factors().unwrap());
                for j in 0..3 {
                    bound = bound.max((fa[j] - fc[j]).abs() / fc[j]);
                }
            }
        }
        std::println!(
            "B T = {b}: {ready} estimates, queue vs re-sum: velocity {:.1e}, acceleration \
             {:.1e}, disturbance {:.1e}, bounds {bound:.1e}",
            worst[0],
            worst[1],
            worst[2]
        );
        assert!(ready > 52_000, "{ready}");
        assert!(
            worst[0] < 1e-10 && worst[1] < 1e-10 && worst[2] < 1e-8,
            "{worst:?}"
        );
        assert!(bound < 1e-8, "{bound}");
    }
}

/// A first window that holds a reversal: the switch model's directions before its first
/// estimate come from the window's fit, on both sides of the reversal, so the first
/// estimates are as good as the later ones (one direction for the whole first window would
/// bias it until that window had left: 0.24 rad/s at 1.25 s here).
#[test]
fn a_reversal_in_the_first_window_is_placed_by_the_fit() {
    use crate::estimator::{Sample, StateEstimator};
    use crate::finite_memory::test_motor::sine_log;
    use crate::finite_memory::{FiniteMemoryConfig, FiniteMemoryObserver};
    use crate::params::MotorParams;
    extern crate std;
    let (a, b, mu) = (61.14, 15.14, 2.0);
    let times: std::vec::Vec<f64> = (0..4001).map(|k| k as f64 * 1e-3).collect();
    // From rest, V = 0.9 sin(pi t): the motor reverses near 1 s.
    let (samples, truth) = sine_log(a, b, &times, 0.0, mu, 0.0, 0.0);
    for window in [0.3, 1.2] {
        let config = FiniteMemoryConfig::new(MotorParams::new(a, b, 0.0).unwrap(), window, 1e-3)
            .with_coulomb(mu);
        let mut obs = FiniteMemoryObserver::new(config).unwrap();
        let mut worst: f64 = 0.0;
        for (s, v) in samples.iter().zip(&truth) {
            let e = obs.update(Sample::new(s.t, s.position, s.input));
            if e.ready {
                worst = worst.max((e.velocity - v).abs());
            }
        }
        assert!(worst < 5e-3, "window {window}: {worst}");
    }
}
