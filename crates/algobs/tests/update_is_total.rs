//! Property tests: for any finite input, `update` never panics and never returns NaN or
//! infinity, whatever the magnitudes, time steps or parameters.

use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, Estimate, FiniteMemoryConfig,
    FiniteMemoryObserver, GrowingWindowConfig, GrowingWindowObserver, InputModel, MotorParams,
    Sample, StateEstimator, WindowObserver, WindowSlot,
};
use proptest::prelude::*;

fn finite(e: &Estimate) -> bool {
    e.velocity.is_finite()
        && e.acceleration.is_finite()
        && e.disturbance.is_none_or(f64::is_finite)
        && (e.ready || (e.velocity == 0.0 && e.acceleration == 0.0))
}

fn magnitude() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e3f64..1e3,
        -1e300f64..1e300,
        -1e-300f64..1e-300,
        Just(0.0)
    ]
}

fn samples() -> impl Strategy<Value = Vec<(f64, f64, f64)>> {
    // (time step, position, input): steps from tiny to large, some zero or negative (rejected).
    prop::collection::vec(
        (
            prop_oneof![
                1e-6f64..1e-2,
                1e-3f64..1.0001e-3,
                -1e-3f64..0.0,
                1e-300f64..1e-290
            ],
            magnitude(),
            magnitude(),
        ),
        1..300,
    )
}

fn run(est: &mut dyn StateEstimator, data: &[(f64, f64, f64)]) -> Result<(), TestCaseError> {
    let mut t = 0.0;
    for &(dt, y, u) in data {
        t += dt;
        let e = est.update(Sample::new(t, y, u));
        prop_assert!(finite(&e), "{e:?} at t = {t}, y = {y}, u = {u}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn algebraic_observer_is_total(data in samples(), a in 1e-3f64..1e4, b in 0.0f64..1e3, startup in 0.0f64..0.1, hold in any::<bool>()) {
        let p = MotorParams::new(a, b, 0.0).unwrap();
        let model = if hold { InputModel::ZeroOrderHold } else { InputModel::Smooth };
        let mut o = AlgebraicObserver::new(AlgebraicConfig::new(p).with_startup(startup).with_input_model(model)).unwrap();
        run(&mut o, &data)?;
    }

    #[test]
    fn backward_difference_is_total(data in samples()) {
        run(&mut BackwardDifference::new(), &data)?;
    }

    #[test]
    fn finite_memory_observer_is_total(data in samples(), a in 1e-3f64..1e4, b in 0.0f64..1e3, n in 3usize..40, mu in 0.0f64..10.0, lag_frac in 0.0f64..1.0, hold in any::<bool>()) {
        let p = MotorParams::new(a, b, 0.0).unwrap();
        let mut c = FiniteMemoryConfig::new(p, n as f64 * 1e-3, 1e-3);
        c = c.with_coulomb(mu);
        c = c.with_lag(((n as f64) * lag_frac) as usize);
        c = c.with_input_model(if hold { InputModel::ZeroOrderHold } else { InputModel::Smooth });
        let mut o = FiniteMemoryObserver::new(c).unwrap();
        run(&mut o, &data)?;
    }

    #[test]
    fn growing_window_observer_is_total(data in samples(), a in 1e-3f64..1e4, b in 0.0f64..1e3, startup in 0.0f64..0.1, threshold in 0.0f64..1.0, hold in any::<bool>()) {
        let p = MotorParams::new(a, b, 0.0).unwrap();
        let mut c = GrowingWindowConfig::new(p);
        c = c.with_startup(startup);
        c = c.with_direction_threshold(threshold);
        c = c.with_input_model(if hold { InputModel::ZeroOrderHold } else { InputModel::Smooth });
        let mut o = GrowingWindowObserver::new(c).unwrap();
        run(&mut o, &data)?;
    }

    #[test]
    fn window_observer_on_a_small_static_ring_is_total(data in samples(), a in 1e-3f64..1e4, b in 0.0f64..1e3, n in 3usize..40, mu in 0.0f64..10.0, ring_len in 5usize..64) {
        let p = MotorParams::new(a, b, 0.0).unwrap();
        let mut c = FiniteMemoryConfig::new(p, n as f64 * 1e-3, 1e-3);
        c = c.with_coulomb(mu);
        let mut ring = [WindowSlot::default(); 64];
        let mut o = WindowObserver::new(c, &mut ring[..ring_len]).unwrap();
        run(&mut o, &data)?;
    }

    #[test]
    fn non_finite_samples_are_rejected_and_change_nothing(pos in prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)]) {
        let p = MotorParams::PAPER;
        let mut a = AlgebraicObserver::new(AlgebraicConfig::new(p)).unwrap();
        let mut f = FiniteMemoryObserver::new(FiniteMemoryConfig::new(p, 0.02, 1e-3)).unwrap();
        let mut b = BackwardDifference::new();
        let ests: [&mut dyn StateEstimator; 3] = [&mut a, &mut f, &mut b];
        for e in ests {
            let mut last = Estimate::NOT_READY;
            for k in 0..100 {
                let t = k as f64 * 1e-3;
                if k == 60 {
                    prop_assert!(!e.update(Sample::new(t - 0.5e-3, pos, 0.0)).ready);
                }
                last = e.update(Sample::new(t, (t * 3.0).sin(), 1.0));
                prop_assert!(finite(&last));
            }
            prop_assert!(last.ready);
        }
    }
}
