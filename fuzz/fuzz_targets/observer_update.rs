//! Every estimator's `update` on arbitrary sample streams: never a panic, never NaN or infinity
//! out, whatever comes in (non-finite samples included).
#![no_main]
use algobs::{
    AlgebraicConfig, AlgebraicObserver, BackwardDifference, FiniteMemoryConfig,
    FiniteMemoryObserver, GrowingWindowConfig, GrowingWindowObserver, InputModel, MotorParams,
    Sample, StateEstimator, WindowObserver, WindowSlot,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let (head, rest) = data.split_at(4);
    let a = 0.01 + head[0] as f64;
    let b = head[1] as f64 / 4.0;
    let n = 3 + (head[2] % 40) as usize;
    let model = if head[3] & 1 == 0 {
        InputModel::Smooth
    } else {
        InputModel::ZeroOrderHold
    };
    let p = MotorParams::new(a, b, 0.0).unwrap();
    let mut fm = FiniteMemoryConfig::new(p, n as f64 * 1e-3, 1e-3);
    fm = fm.with_input_model(model);
    fm = fm.with_coulomb((head[3] >> 1) as f64 / 16.0);
    fm = fm.with_lag((head[3] as usize >> 2) % n);
    let mut gw = GrowingWindowConfig::new(p);
    gw = gw.with_input_model(model);
    gw = gw.with_direction_threshold((head[2] >> 4) as f64 / 8.0);
    let mut causal = fm;
    causal = causal.with_lag(0);
    let ring = vec![WindowSlot::default(); 5 + (head[2] as usize >> 3)];
    let mut ests: Vec<Box<dyn StateEstimator>> = vec![
        Box::new(GrowingWindowObserver::new(gw).unwrap()),
        Box::new(WindowObserver::new(causal, ring).unwrap()),
        Box::new(AlgebraicObserver::new(
            AlgebraicConfig::new(p).with_input_model(model),
        ).unwrap()),
        Box::new(BackwardDifference::new()),
        Box::new(FiniteMemoryObserver::new(fm).unwrap()),
    ];
    let mut t = 0.0;
    for c in rest.chunks_exact(17) {
        let f = |i: usize| f64::from_le_bytes(c[i..i + 8].try_into().unwrap());
        // Mostly regular steps, sometimes the raw bytes as time.
        t = if c[16] & 1 == 0 {
            t + 1e-3
        } else {
            f64::from_le_bytes(c[0..8].try_into().unwrap())
        };
        let s = Sample::new(t, f(0) % 1e6, f(8));
        for e in ests.iter_mut() {
            let r = e.update(s);
            assert!(r.velocity.is_finite() && r.acceleration.is_finite());
            assert!(r.disturbance.is_none_or(f64::is_finite));
        }
    }
});
