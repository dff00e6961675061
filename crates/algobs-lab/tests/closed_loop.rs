//! Part 2 acceptance: Coulomb estimation and PD control (paper Figs. 6-14).

use algobs_lab::paper::{self, LoopEstimator, PaperConfig, Summary};

#[test]
fn paper_claims_on_friction_and_control() {
    let cfg = PaperConfig::default();
    let r = paper::run(&cfg, |_| {}).unwrap();
    let s = Summary::of(&r);
    let f = &s.friction;
    assert!(
        f.noiseless.mu_max_abs_error_after_0_5s.algebraic <= 1e-3,
        "{:?}",
        f.noiseless
    );
    assert!(f.noisy.mu_rms_error.algebraic <= 0.3);
    assert!(f.noisy.mu_rms_error.backward_difference / f.noisy.mu_rms_error.algebraic >= 1000.0);
    let c = &s.control;
    let ratio = c.noiseless.tracking_rms_error.algebraic
        / c.noiseless.tracking_rms_error.backward_difference;
    assert!(
        (ratio - 1.0).abs() <= 0.1,
        "noiseless tracking ratio {ratio}"
    );
    let ratio =
        c.noisy.tracking_rms_error.algebraic / c.noisy.tracking_rms_error.backward_difference;
    assert!(ratio <= 1.5, "noisy tracking ratio {ratio}");
    assert!(
        c.noisy.voltage_total_variation.backward_difference
            >= 10.0 * c.noisy.voltage_total_variation.algebraic
    );
    assert_eq!(c.noisy.saturated_fraction.algebraic, 0.0);
    assert!(
        c.noisy.saturated_fraction.backward_difference > 0.0,
        "Fig. 14(a) saturates"
    );
}

#[test]
fn coulomb_compensation_reduces_the_tracking_error() {
    // A sign error in eqs. (26)-(27) would double the friction's effect instead.
    let cfg = PaperConfig::default();
    let p = cfg.params().unwrap();
    for e in [LoopEstimator::Algebraic, LoopEstimator::BackwardDifference] {
        let with = paper::control_run(&cfg, p, e, 0.0, p.mu())
            .unwrap()
            .metrics
            .tracking_rms_error;
        let without = paper::control_run(&cfg, p, e, 0.0, 0.0)
            .unwrap()
            .metrics
            .tracking_rms_error;
        assert!(with < without, "{e:?}: with {with}, without {without}");
        // And a friction twice as large shows the effect clearly.
        let p2 = p.with_mu(10.0).unwrap();
        let with = paper::control_run(&cfg, p2, e, 0.0, 10.0)
            .unwrap()
            .metrics
            .tracking_rms_error;
        let without = paper::control_run(&cfg, p2, e, 0.0, 0.0)
            .unwrap()
            .metrics
            .tracking_rms_error;
        assert!(
            with < 0.9 * without,
            "{e:?} mu = 10: with {with}, without {without}"
        );
    }
}

#[test]
fn closed_loop_observer_tracks_the_true_velocity() {
    // The observer in the loop gets the held voltage that acted up to each sample.
    let cfg = PaperConfig::default();
    let p = cfg.params().unwrap();
    let run = paper::control_run(&cfg, p, LoopEstimator::Algebraic, 0.0, p.mu())
        .unwrap()
        .run;
    let t = &run.trajectory;
    let mut worst: f64 = 0.0;
    for k in 0..t.t.len() {
        // Before the motor stops (t < 1 s), the constant-friction assumption holds.
        if t.t[k] >= 0.05 && t.t[k] <= 0.9 && run.estimates[k].ready {
            worst = worst.max((run.estimates[k].velocity - t.omega[k]).abs());
        }
    }
    assert!(worst < 1e-3, "closed-loop velocity error {worst}");
}
