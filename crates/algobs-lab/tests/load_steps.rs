//! `--detect-steps` ([`LoadStepObserver`]) on the firmware scenario of
//! `compare --scenario firmware` (8 kHz, 8192 counts per revolution, the paper's motor with
//! `mu = 2`, a 6 rad/s^2 load on [2.5, 3.2) s, a creep at ~0.1 rad/s): velocity RMS per phase
//! against the plain window, the detection delay of both load edges, and the detections
//! elsewhere (false alarms). Run with `--nocapture` to see the numbers.

use algobs::finite_memory::DEFAULT_STEP_THRESHOLD;
use algobs::{FiniteMemoryConfig, InputModel, LoadStepObserver, StateEstimator};
use algobs_lab::compare::firmware::{finite_memory, log, params, phase_rms, PHASES, RATE};

#[test]
fn load_edges_are_found_and_followed_on_the_firmware_scenario() {
    let traj = log();
    let samples = traj.samples();
    let window = 0.05;
    let c = FiniteMemoryConfig::new(params(), window, 1.0 / RATE)
        .with_input_model(InputModel::Smooth)
        .with_coulomb(2.0);
    let mut obs = LoadStepObserver::new(c, DEFAULT_STEP_THRESHOLD, 0.0).unwrap();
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
    // Both load edges: found within 25 ms, their time to 3 ms.
    for edge in [2.5, 3.2] {
        let (at, tc) = *detections
            .iter()
            .find(|(at, _)| *at > edge && *at < edge + 0.025)
            .unwrap_or_else(|| panic!("the edge at {edge} s is not found: {detections:?}"));
        eprintln!("edge at {edge} s: declared at {at:.6} s, step time {tc:.6} s");
        assert!((tc - edge).abs() <= 3e-3, "{tc}");
    }
    let others: Vec<_> = detections
        .iter()
        .filter(|(at, _)| !((2.5..2.525).contains(at) || (3.2..3.225).contains(at)))
        .collect();
    let in_reversals = others.iter().filter(|(at, _)| *at < 4.0).count();
    eprintln!(
        "other detections: {} ({in_reversals} in the reversal phase 0-4 s, {} in the creep 4-8 s: {:.1}/s there)",
        others.len(),
        others.len() - in_reversals,
        (others.len() - in_reversals) as f64 / 4.0
    );
    // The load step: at most 0.7 of the plain window's error (measured 0.65).
    assert!(r[1] <= 0.7 * rp[1], "{} vs {}", r[1], rp[1]);
    // What it costs elsewhere (why it is an option): the reversals about the same, the
    // quantized stick-slip creep worse (measured 1.17x and 1.85x).
    assert!(r[0] <= 1.3 * rp[0], "{} vs {}", r[0], rp[0]);
    assert!(r[2] <= 2.2 * rp[2], "{} vs {}", r[2], rp[2]);
}
