// The exported functions are `unsafe` (raw pointers from C); every pointer given here is
// NULL, or an aligned buffer of the size asked for, or a deliberately bad one the function
// must refuse without touching it.
#![allow(unsafe_code)]
//! The C API through its Rust symbols: the same numbers as the core's `WindowObserver`, and
//! every error code.

use algobs::{FiniteMemoryConfig, MotorParams, Sample, StateEstimator, WindowObserver, WindowSlot};
use algobs_c::*;
use std::ffi::{c_void, CStr};

fn config() -> AlgobsFmConfig {
    AlgobsFmConfig {
        a: 61.14,
        b: 15.14,
        mu: 0.0,
        window: 0.05,
        step: 1e-3,
        direction_threshold: 0.0,
        input_model: ALGOBS_INPUT_SMOOTH,
    }
}

/// A buffer of `bytes` bytes, aligned to 8.
fn buffer(bytes: usize) -> Vec<u64> {
    vec![0u64; bytes.div_ceil(8)]
}

#[test]
fn matches_the_core_observer_and_resets() {
    let c = config();
    let n = algobs_fm_size(c.window, c.step);
    assert_eq!(
        n,
        ALGOBS_FM_HEADER_BYTES + ALGOBS_FM_SLOT_BYTES * (2 * 51 + 8)
    );
    let mut buf = buffer(n);
    let state = buf.as_mut_ptr() as *mut c_void;
    assert_eq!(unsafe { algobs_fm_init(state, n, &c) }, ALGOBS_OK);
    let core = FiniteMemoryConfig::new(MotorParams::new(61.14, 15.14, 0.0).unwrap(), 0.05, 1e-3);
    let mut ring = vec![WindowSlot::default(); core.capacity()];
    let mut reference = WindowObserver::new(core, &mut ring[..]).unwrap();
    let mut ready = 0;
    for round in 0..2 {
        for k in 0..300 {
            // Jittered stamps, a reversal.
            let t = k as f64 * 1e-3 + 2e-4 * ((k * 7 % 5) as f64 - 2.0) / 2.0;
            let s = Sample::new(t, (3.0 * t).sin() + 0.2 * t, 0.1 * (5.0 * t).cos());
            let mut e = AlgobsEstimate::default();
            assert_eq!(
                unsafe { algobs_fm_update(state, s.t, s.position, s.input, &mut e) },
                ALGOBS_OK
            );
            let r = reference.update(s);
            assert_eq!(e.ready != 0, r.ready);
            assert_eq!(e.velocity.to_bits(), r.velocity.to_bits());
            assert_eq!(e.acceleration.to_bits(), r.acceleration.to_bits());
            assert_eq!(e.disturbance_ready != 0, r.disturbance.is_some());
            assert_eq!(e.disturbance, r.disturbance.unwrap_or(0.0));
            ready += e.ready;
        }
        assert_eq!(unsafe { algobs_fm_reset(state) }, ALGOBS_OK);
        reference.reset();
        assert!(round < 2);
    }
    assert!(ready > 400, "{ready}");
}

#[test]
fn error_codes() {
    let c = config();
    let n = algobs_fm_size(c.window, c.step);
    let mut buf = buffer(n + 8);
    let state = buf.as_mut_ptr() as *mut c_void;
    let mut e = AlgobsEstimate::default();
    assert_eq!(
        unsafe { algobs_fm_update(state, 0.0, 0.0, 0.0, &mut e) },
        ALGOBS_ERR_NOT_INITIALISED
    );
    assert_eq!(
        unsafe { algobs_fm_reset(std::ptr::null_mut()) },
        ALGOBS_ERR_NULL
    );
    assert_eq!(
        unsafe { algobs_fm_init(state, n - 1, &c) },
        ALGOBS_ERR_BUFFER_TOO_SMALL
    );
    let odd = (buf.as_mut_ptr() as *mut u8).wrapping_add(4) as *mut c_void;
    assert_eq!(unsafe { algobs_fm_init(odd, n, &c) }, ALGOBS_ERR_MISALIGNED);
    assert_eq!(
        unsafe { algobs_fm_init(state, n, std::ptr::null()) },
        ALGOBS_ERR_NULL
    );
    let bad = AlgobsFmConfig { window: 1e-3, ..c };
    assert_eq!(unsafe { algobs_fm_init(state, n, &bad) }, ALGOBS_ERR_CONFIG);
    let mut msg = [0u8; 200];
    assert_eq!(
        unsafe { algobs_fm_check(&bad, msg.as_mut_ptr().cast(), msg.len()) },
        ALGOBS_ERR_CONFIG
    );
    let text = CStr::from_bytes_until_nul(&msg).unwrap().to_str().unwrap();
    assert!(text.contains("window/step"), "{text}");
    let mut short = [0u8; 8];
    unsafe { algobs_fm_check(&bad, short.as_mut_ptr().cast(), short.len()) };
    assert_eq!(short[7], 0);
    assert_eq!(
        unsafe { algobs_fm_check(&c, std::ptr::null_mut(), 0) },
        ALGOBS_OK
    );
    let hold = AlgobsFmConfig {
        input_model: 7,
        ..c
    };
    assert_eq!(
        unsafe { algobs_fm_check(&hold, std::ptr::null_mut(), 0) },
        ALGOBS_ERR_CONFIG
    );
    assert_eq!(algobs_fm_size(0.05, 0.05), 0);
    assert_eq!(algobs_fm_size(f64::NAN, 1e-3), 0);

    assert_eq!(unsafe { algobs_fm_init(state, n, &c) }, ALGOBS_OK);
    assert_eq!(
        unsafe { algobs_fm_update(state, 0.0, 0.0, 0.0, std::ptr::null_mut()) },
        ALGOBS_ERR_NULL
    );
    assert_eq!(
        unsafe { algobs_fm_update(state, 0.0, f64::NAN, 0.0, &mut e) },
        ALGOBS_ERR_NOT_FINITE
    );
    assert_eq!(
        unsafe { algobs_fm_update(state, 0.0, 0.0, 0.0, &mut e) },
        ALGOBS_OK
    );
    assert_eq!(
        unsafe { algobs_fm_update(state, 0.0, 0.0, 0.0, &mut e) },
        ALGOBS_ERR_TIME_NOT_INCREASING
    );
    assert_eq!(e.ready, 0);
    // A copied state is refused, the original still works.
    let mut copy = buf.clone();
    let moved = copy.as_mut_ptr() as *mut c_void;
    assert_eq!(
        unsafe { algobs_fm_update(moved, 1e-3, 0.0, 0.0, &mut e) },
        ALGOBS_ERR_MOVED
    );
    assert_eq!(
        unsafe { algobs_fm_update(state, 1e-3, 0.0, 0.0, &mut e) },
        ALGOBS_OK
    );
    for code in [0, -1, -2, -3, -4, -5, -6, -7, -8, -9, 42] {
        // SAFETY: a static NUL-terminated string.
        let m = unsafe { CStr::from_ptr(algobs_error_message(code)) };
        assert!(!m.to_bytes().is_empty());
    }
    // SAFETY: a static NUL-terminated string.
    let v = unsafe { CStr::from_ptr(algobs_version()) };
    assert_eq!(v.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
}

#[test]
fn single_precision_matches_the_core_and_refuses_bad_samples() {
    use algobs::{FiniteMemoryF32, SlotF32};
    let c = AlgobsFmConfig {
        step: 1.25e-4,
        ..config()
    };
    let n = algobs_fm32_size(c.window, c.step);
    assert_eq!(
        n,
        ALGOBS_FM32_HEADER_BYTES + ALGOBS_FM32_SLOT_BYTES * (2 * 401 + 8)
    );
    // A tight buffer: 411 slots (the window at 8 kHz with 2 % jitter, and one more).
    let tight = ALGOBS_FM32_HEADER_BYTES + ALGOBS_FM32_SLOT_BYTES * 411;
    let mut buf = buffer(tight);
    let state = buf.as_mut_ptr() as *mut c_void;
    assert_eq!(unsafe { algobs_fm32_init(state, tight, &c) }, ALGOBS_OK);
    let core = FiniteMemoryConfig::new(MotorParams::new(61.14, 15.14, 0.0).unwrap(), 0.05, 1.25e-4);
    let mut ring = vec![SlotF32::default(); 411];
    let mut reference = FiniteMemoryF32::new(core, &mut ring[..]).unwrap();
    let mut e = AlgobsEstimateF32::default();
    let mut ready = 0;
    for k in 0..1200 {
        let dt = 1.25e-4 * (1.0 + 0.02 * ((k * 7 % 5) as f32 - 2.0) / 2.0);
        let t = k as f32 * 1.25e-4;
        let dy = 3.0 * (2.0 * t).cos() * dt;
        let u = 0.5 * (3.0 * t).sin();
        assert_eq!(
            unsafe { algobs_fm32_update(state, dt, dy, u, &mut e) },
            ALGOBS_OK
        );
        let r = reference.update(dt, dy, u);
        assert_eq!(e.ready != 0, r.is_some());
        if let Some(r) = r {
            assert_eq!(e.velocity.to_bits(), r.velocity.to_bits());
            assert_eq!(e.acceleration.to_bits(), r.acceleration.to_bits());
            assert_eq!(e.disturbance.to_bits(), r.disturbance.to_bits());
            ready += 1;
        }
    }
    assert!(ready > 700, "{ready}");
    assert_eq!(
        unsafe { algobs_fm32_update(state, 0.0, 0.0, 0.0, &mut e) },
        ALGOBS_ERR_TIME_NOT_INCREASING
    );
    assert_eq!(
        unsafe { algobs_fm32_update(state, 1e-4, f32::NAN, 0.0, &mut e) },
        ALGOBS_ERR_NOT_FINITE
    );
    assert_eq!(e.ready, 0);
    // The f64 functions refuse an f32 state and the other way round.
    let mut e64 = AlgobsEstimate::default();
    assert_eq!(
        unsafe { algobs_fm_update(state, 1.0, 0.0, 0.0, &mut e64) },
        ALGOBS_ERR_NOT_INITIALISED
    );
    assert_eq!(unsafe { algobs_fm32_reset(state) }, ALGOBS_OK);
    // After a reset the first dt is ignored (0 is fine).
    assert_eq!(
        unsafe { algobs_fm32_update(state, 0.0, 0.0, 0.0, &mut e) },
        ALGOBS_OK
    );
    assert_eq!(
        unsafe { algobs_fm32_init(state, ALGOBS_FM32_HEADER_BYTES + 4 * 24, &c) },
        ALGOBS_ERR_BUFFER_TOO_SMALL
    );
    // B T above 3 is refused in single precision.
    let long = AlgobsFmConfig { window: 0.25, ..c };
    assert_eq!(
        unsafe { algobs_fm32_init(state, tight, &long) },
        ALGOBS_ERR_CONFIG
    );
}

#[test]
fn single_precision_is_never_ready_with_a_non_finite_estimate() {
    // One finite sample too large for f32 (an input of 1e37: A u overflows; an increment of
    // 3e35: the regression's coefficients do): `ready` only with finite numbers, and ready
    // again within two windows (0.05 s at 1 ms: 51 samples).
    let c = AlgobsFmConfig {
        step: 1e-3,
        ..config()
    };
    let n = algobs_fm32_size(c.window, c.step);
    let mut buf = buffer(n);
    let state = buf.as_mut_ptr() as *mut c_void;
    for (dy, u) in [(0.0, 1e37), (0.0, -f32::MAX), (3e35, 0.0), (-f32::MAX, 0.0)] {
        assert_eq!(unsafe { algobs_fm32_init(state, n, &c) }, ALGOBS_OK);
        let mut e = AlgobsEstimateF32::default();
        let (mut ready_before, mut not_ready_after) = (0, 0);
        for k in 0..400 {
            let t = k as f32 * 1e-3;
            let (dy, u) = if k == 150 {
                (dy, u)
            } else {
                (3.0 * (2.0 * t).cos() * 1e-3, 0.5 * (3.0 * t).sin())
            };
            assert_eq!(
                unsafe { algobs_fm32_update(state, 1e-3, dy, u, &mut e) },
                ALGOBS_OK
            );
            if e.ready != 0 {
                assert!(
                    e.velocity.is_finite()
                        && e.acceleration.is_finite()
                        && e.disturbance.is_finite(),
                    "({dy}, {u}): sample {k}: {e:?}"
                );
            } else {
                assert_eq!(e, AlgobsEstimateF32::default());
            }
            if k < 150 {
                ready_before += e.ready;
            } else if k > 150 + 2 * 51 + 2 && e.ready == 0 {
                not_ready_after += 1;
            }
        }
        assert!(ready_before > 90, "{ready_before}");
        assert_eq!(not_ready_after, 0, "({dy}, {u})");
    }
}

#[test]
fn each_check_accepts_exactly_the_configurations_its_init_takes() {
    // A sweep across each bound: B T on both sides of the f32 limit (3) and far beyond (7.6),
    // window / step at and beyond [3, 1e7], bad parameters and input models.
    let mut configs = Vec::new();
    for b in [0.0, 1.0, 15.14, 15.2, 60.0, -1.0, f64::NAN] {
        for window in [0.01, 0.05, 0.19, 0.198, 0.2, 0.5, 1.0, 0.0, f64::INFINITY] {
            for per in [2.9, 3.0, 50.0, 1e5] {
                for (mu, input_model) in [(0.0, ALGOBS_INPUT_SMOOTH), (2.0, ALGOBS_INPUT_HOLD)] {
                    configs.push(AlgobsFmConfig {
                        b,
                        window,
                        step: window / per,
                        mu,
                        input_model,
                        ..config()
                    });
                }
            }
        }
    }
    configs.push(AlgobsFmConfig { a: 0.0, ..config() });
    configs.push(AlgobsFmConfig {
        mu: -1.0,
        ..config()
    });
    configs.push(AlgobsFmConfig {
        input_model: 2,
        ..config()
    });
    let (mut ok32, mut ok64, mut refused32) = (0, 0, 0);
    for c in &configs {
        let mut msg = [0u8; 300];
        let check32 = unsafe { algobs_fm32_check(c, msg.as_mut_ptr().cast(), msg.len()) };
        let n = algobs_fm32_size(c.window, c.step).max(ALGOBS_FM32_HEADER_BYTES + 24 * 8);
        let mut buf = buffer(n);
        let init32 = unsafe { algobs_fm32_init(buf.as_mut_ptr().cast(), n, c) };
        assert_eq!(check32, init32, "{c:?}");
        if check32 == ALGOBS_OK {
            ok32 += 1;
        } else {
            refused32 += 1;
            let text = CStr::from_bytes_until_nul(&msg).unwrap().to_str().unwrap();
            assert!(!text.is_empty(), "{c:?}");
        }
        let check64 = unsafe { algobs_fm_check(c, std::ptr::null_mut(), 0) };
        let n = algobs_fm_size(c.window, c.step).max(ALGOBS_FM_HEADER_BYTES + 72 * 8);
        let mut buf = buffer(n);
        let init64 = unsafe { algobs_fm_init(buf.as_mut_ptr().cast(), n, c) };
        assert_eq!(check64, init64, "{c:?}");
        ok64 += (check64 == ALGOBS_OK) as usize;
    }
    assert!(
        ok32 > 50 && refused32 > 50 && ok64 > ok32,
        "{ok32} {refused32} {ok64}"
    );
    // B T = 15.14 * 0.5 = 7.6: the f64 observer takes it, the f32 one refuses it and says why.
    let long = AlgobsFmConfig {
        window: 0.5,
        ..config()
    };
    assert_eq!(
        unsafe { algobs_fm_check(&long, std::ptr::null_mut(), 0) },
        ALGOBS_OK
    );
    let mut msg = [0u8; 300];
    assert_eq!(
        unsafe { algobs_fm32_check(&long, msg.as_mut_ptr().cast(), msg.len()) },
        ALGOBS_ERR_CONFIG
    );
    let text = CStr::from_bytes_until_nul(&msg).unwrap().to_str().unwrap();
    assert!(text.contains("B T") && text.contains("7.5"), "{text}");
    assert_eq!(
        unsafe { algobs_fm32_check(std::ptr::null(), std::ptr::null_mut(), 0) },
        ALGOBS_ERR_NULL
    );
}
