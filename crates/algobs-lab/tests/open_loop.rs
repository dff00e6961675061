//! Part 1 acceptance: the algebraic observer against simulated ground truth (paper Figs. 2-4).

use algobs::MotorParams;
use algobs_lab::paper::{open_loop_run, state_errors, PaperConfig};
use proptest::prelude::*;

fn errors(
    cfg: &PaperConfig,
    params: MotorParams,
    init: [f64; 2],
    noise: f64,
    from: f64,
) -> (f64, f64, f64, f64) {
    let r = open_loop_run(cfg, params, init, noise).unwrap();
    let (v, a) = state_errors(&r.trajectory, &r.algebraic, from, cfg.duration);
    (v.max_abs, a.max_abs, v.rms, a.rms)
}

#[test]
fn noiseless_paper_scenario_meets_the_limits_from_any_start() {
    let cfg = PaperConfig::default();
    let p = cfg.params().unwrap();
    for theta0 in [100.0, 0.0] {
        let (v, a, _, _) = errors(&cfg, p, [theta0, 0.0], 0.0, 0.05);
        assert!(v <= 2e-3 && a <= 0.1, "theta0 {theta0}: {v} {a}");
        let (v, a, _, _) = errors(&cfg, p, [theta0, 0.0], 0.0, 0.5);
        assert!(
            v <= 1e-4 && a <= 1e-3,
            "theta0 {theta0} after 0.5 s: {v} {a}"
        );
    }
}

#[test]
fn noisy_paper_scenario_beats_the_backward_difference() {
    let cfg = PaperConfig::default();
    let r = open_loop_run(&cfg, cfg.params().unwrap(), [100.0, 0.0], 1e-3).unwrap();
    let (va, aa) = state_errors(&r.trajectory, &r.algebraic, 0.1, 2.0);
    let (vb, ab) = state_errors(&r.trajectory, &r.backward, 0.1, 2.0);
    assert!(
        va.rms <= 0.03 && vb.rms / va.rms >= 30.0,
        "velocity {} vs {}",
        va.rms,
        vb.rms
    );
    assert!(
        aa.rms <= 0.3 && ab.rms / aa.rms >= 1000.0,
        "acceleration {} vs {}",
        aa.rms,
        ab.rms
    );
    assert_eq!(va.missing + aa.missing, 0);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]
    /// Independent of initial conditions and of the motor: random theta(0), theta'(0) >= 0, A,
    /// B and mu (well below A V, so the motor keeps turning forward).
    #[test]
    fn any_start_any_motor(theta0 in -1e3f64..1e3, omega0 in 0.0f64..20.0, a in 10.0f64..200.0, b in 0.0f64..40.0, mu_frac in 0.0f64..0.5) {
        let cfg = PaperConfig::default();
        let p = MotorParams::new(a, b, mu_frac * a * 0.8).unwrap();
        let (v, acc, _, _) = errors(&cfg, p, [theta0, omega0], 0.0, 0.05);
        prop_assert!(v <= 2e-3 && acc <= 0.1, "{v} {acc}");
        let (v, acc, _, _) = errors(&cfg, p, [theta0, omega0], 0.0, 0.5);
        prop_assert!(v <= 1e-4 && acc <= 1e-3, "after 0.5 s: {v} {acc}");
    }
}

/// ERRATA's corrected eq. (13), evaluated independently of the observer's integrator chain
/// (direct fine quadrature of I1 and I2 on an exact solution), and the printed eq. (13) with
/// `theta` in place of `V` in its last terms: the corrected form is exact, the printed one is
/// far off. The observer's own tests (and the ones above) would fail the same way if the chain
/// took `theta` for `V`.
#[test]
fn corrected_eq_13_is_exact_and_the_printed_one_is_not() {
    let (a, b, g, v, om0) = (61.14, 15.14, 2.0, 0.8, 1.5);
    let f = a * v - g;
    let w = f / b;
    // Exact solution for constant V, theta(0) = 0.
    let theta = |t: f64| w * t + (om0 - w) * (1.0 - (-b * t).exp()) / b;
    let omega = |t: f64| w + (om0 - w) * (-b * t).exp();
    let t = 0.7;
    let n = 200_000;
    let h = t / n as f64;
    // Simpson's rule for I1[f] = int_0^t f and I2[f] = int_0^t (t - r) f(r) dr.
    let simpson = |f: &dyn Fn(f64) -> f64| {
        let mut s = f(0.0) + f(t);
        for k in 1..n {
            s += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        s * h / 3.0
    };
    let i1 = |f: &dyn Fn(f64) -> f64| simpson(f);
    let i2 = |f: &dyn Fn(f64) -> f64| simpson(&|r| (t - r) * f(r));
    let th = theta(t);
    let common = 6.0 * t * t * th - 18.0 * i1(&|s| s * theta(s)) + 6.0 * i2(&theta)
        - b * t.powi(3) * th
        + 6.0 * b * i1(&|s| s * s * theta(s))
        - 6.0 * b * i2(&|s| s * theta(s));
    let corrected =
        (common + a * i1(&|s| s.powi(3) * v) - 3.0 * a * i2(&|s| s * s * v)) / t.powi(3);
    let printed =
        (common + a * i1(&|s| s.powi(3) * v) - 3.0 * a * i2(&|s| s * s * theta(s))) / t.powi(3);
    assert!(
        (corrected - omega(t)).abs() < 1e-8,
        "corrected {corrected} vs {}",
        omega(t)
    );
    assert!(
        (printed - omega(t)).abs() > 1.0,
        "printed {printed} vs {}",
        omega(t)
    );
}

/// The quadrature holds the part-1 accuracy at any rate from 200 Hz to 10 kHz (the plant is
/// integrated at 0.1 ms and sampled at the rate under test).
#[test]
fn any_rate_from_200_hz_to_10_khz() {
    use algobs::{AlgebraicConfig, AlgebraicObserver, StateEstimator};
    use algobs_lab::plant::Plant;
    use algobs_lab::signal::Signal;
    use algobs_lab::simulate::{open_loop, RunSpec};
    let cfg = PaperConfig::default();
    let p = cfg.params().unwrap();
    let fine = open_loop(
        &Plant::new(p),
        &Signal::paper_input(1.0),
        &RunSpec::new(1e-4, 2.0).starting_at([100.0, 0.0]),
    );
    for every in [50usize, 20, 5, 2, 1] {
        let rate = 1e4 / every as f64;
        let mut obs = AlgebraicObserver::new(AlgebraicConfig::new(p)).unwrap();
        let (mut worst, mut worst_late) = (0f64, 0f64);
        for k in (0..fine.t.len()).step_by(every) {
            let s = algobs::Sample::new(fine.t[k], fine.measured[k], fine.input[k]);
            let e = obs.update(s);
            if fine.t[k] >= 0.05 {
                assert!(e.ready);
                let err = (e.velocity - fine.omega[k]).abs();
                worst = worst.max(err);
                if fine.t[k] >= 0.5 {
                    worst_late = worst_late.max(err);
                }
            }
        }
        println!(
            "{rate} Hz: velocity error {worst:.2e} on [0.05, 2] s, {worst_late:.2e} after 0.5 s"
        );
        assert!(worst <= 2e-3 && worst_late <= 1e-4, "{rate} Hz");
    }
}
