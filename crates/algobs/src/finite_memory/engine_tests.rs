//! Tests of the engine: `psi`, and exactness on an uneven grid.
use super::*;

#[test]
fn psi_series_and_closed_form_agree() {
    let b = 3.0;
    let mut s = TimeWindow::new(
        1.0,
        b,
        0.001,
        InputModel::Smooth,
        0.0,
        [WindowSlot::default(); 8],
    );
    assert!(s.series);
    let mut c = TimeWindow::new(
        1.0,
        b,
        1.0,
        InputModel::Smooth,
        0.0,
        [WindowSlot::default(); 8],
    );
    assert!(!c.series);
    for &tau in &[0.01, 0.05, 0.1, 0.15] {
        let e = libm::exp(-b * tau);
        let (ps, pc) = (s.psi(tau, e), c.psi(tau, e));
        assert!((ps - pc).abs() < 1e-11 * pc, "{tau}: {ps} {pc}");
        let (qs, qc) = (s.psi_prime(tau, e), c.psi_prime(tau, e));
        assert!((qs - qc).abs() < 1e-12 * qc, "{tau}: {qs} {qc}");
        // psi'' = e^(-B tau): a central difference of psi'.
        let d = 1e-6;
        let num = (c.psi_prime(tau + d, libm::exp(-b * (tau + d)))
            - c.psi_prime(tau - d, libm::exp(-b * (tau - d))))
            / (2.0 * d);
        assert!((num - e).abs() < 1e-8, "{num} {e}");
        // psi'' + B psi' = 1 (r'' + B r' = 1 of the design notes).
        assert!((e + b * c.psi_prime(tau, e) - 1.0).abs() < 1e-14);
    }
    // B = 0: psi = tau^2/2, psi' = tau.
    s.b = 0.0;
    assert_eq!(s.psi(0.2, 1.0), 0.5 * 0.2 * 0.2);
    assert!((s.psi_prime(0.2, 1.0) - 0.2).abs() < 1e-16);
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
            0.05,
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
