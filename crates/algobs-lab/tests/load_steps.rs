//! `--detect-steps` ([`LoadStepObserver`]) on the firmware scenario of
//! `compare --scenario firmware` (8 kHz, 8192 counts per revolution, the paper's motor with
//! `mu = 2`, a 6 rad/s^2 load on [2.5, 3.2) s, a creep at ~0.1 rad/s): velocity RMS per phase
//! against the plain window and the firmware estimators at their defaults (the target:
//! with one setting for the whole log, a third of the best firmware default in the reversals
//! and the creep, half after the load step), the detection delay of both load edges, and the
//! detections elsewhere (false alarms). Run with `--nocapture` to see the numbers.

use algobs::finite_memory::DEFAULT_STEP_THRESHOLD;
use algobs::{FiniteMemoryConfig, InputModel, LoadStepObserver, StateEstimator};
use algobs_lab::compare::firmware::{
    finite_memory, firmware, log, params, phase_rms, run_estimator, DEFAULTS, PHASES, RATE,
};

/// The observer with step detection at `window`, as `estimate --mu 2 --detect-steps` builds it.
fn detecting(window: f64) -> LoadStepObserver {
    let c = FiniteMemoryConfig::new(params(), window, 1.0 / RATE)
        .with_input_model(InputModel::Smooth)
        .with_coulomb(2.0);
    LoadStepObserver::new(c, DEFAULT_STEP_THRESHOLD, 0.0).unwrap()
}

#[test]
fn one_setting_beats_the_firmware_defaults_in_every_phase() {
    let traj = log();
    let best_default: [f64; 3] = {
        let rms: Vec<[f64; 3]> = (0..3)
            .map(|w| {
                phase_rms(
                    &traj,
                    &run_estimator(firmware(w, DEFAULTS[w]).as_mut(), &traj),
                )
            })
            .collect();
        core::array::from_fn(|p| rms.iter().map(|r| r[p]).fold(f64::INFINITY, f64::min))
    };
    let window = 0.08;
    let r = phase_rms(&traj, &run_estimator(&mut detecting(window), &traj));
    let plain = phase_rms(&traj, &run_estimator(&mut finite_memory(window), &traj));
    let share = [1.0 / 3.0, 0.5, 1.0 / 3.0];
    for (k, ph) in PHASES.iter().enumerate() {
        eprintln!(
            "{}: {:.3e} rad/s with --window {window} --detect-steps ({:.3e} plain), best firmware default {:.3e}: ratio {:.3} (target {:.3})",
            ph.name,
            r[k],
            plain[k],
            best_default[k],
            r[k] / best_default[k],
            share[k]
        );
        assert!(r[k] <= share[k] * best_default[k], "{}", ph.name);
    }
    // Where there is no load step it changes nothing here: the reversals and the creep are
    // the plain window's to 1 %.
    assert!((r[0] / plain[0] - 1.0).abs() < 0.01 && (r[2] / plain[2] - 1.0).abs() < 0.01);
}

#[test]
fn load_edges_are_found_and_few_false_alarms() {
    let traj = log();
    let samples = traj.samples();
    let window = 0.05;
    let mut obs = detecting(window);
    let mut plain = finite_memory(window);
    let mut detections = Vec::new();
    let (mut v, mut vp) = (Vec::new(), Vec::new());
    for s in &samples {
        let before = obs.detections();
        let e = obs.update(*s);
        if obs.detections() > before {
            detections.push((s.t, obs.modelled_step().unwrap()));
        }
        v.push(e.ready.then_some(e.velocity));
        let p = plain.update(*s);
        vp.push(p.ready.then_some(p.velocity));
    }
    let (r, rp) = (phase_rms(&traj, &v), phase_rms(&traj, &vp));
    for (k, ph) in PHASES.iter().enumerate() {
        eprintln!(
            "{}: {:.3e} rad/s with --detect-steps, {:.3e} plain (window {window} s)",
            ph.name, r[k], rp[k]
        );
    }
    // Both load edges: found within 20 ms, their time to 3 ms.
    for edge in [2.5, 3.2] {
        let (at, tc) = *detections
            .iter()
            .find(|(at, _)| *at > edge && *at < edge + 0.02)
            .unwrap_or_else(|| panic!("the edge at {edge} s is not found: {detections:?}"));
        eprintln!("edge at {edge} s: declared at {at:.6} s, step time {tc:.6} s");
        assert!((tc - edge).abs() <= 3e-3, "{tc}");
    }
    let others: Vec<_> = detections
        .iter()
        .filter(|(at, _)| !((2.5..2.52).contains(at) || (3.2..3.22).contains(at)))
        .collect();
    eprintln!("other detections: {others:?}");
    assert!(others.len() <= 3, "{others:?}");
    // After the load step: at most 0.7 of the plain window's error (measured 0.65); the
    // reversals at most 1.3 times (a false alarm there: measured 1.22), the creep unchanged.
    assert!(r[1] <= 0.7 * rp[1], "{} vs {}", r[1], rp[1]);
    assert!(r[0] <= 1.3 * rp[0], "{} vs {}", r[0], rp[0]);
    assert!((r[2] / rp[2] - 1.0).abs() < 0.01, "{} vs {}", r[2], rp[2]);
}
