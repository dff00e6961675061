//! Tests of the automatic window on simulated logs (the lab's integrator, independent of the
//! estimators' exact sampled model).

use super::*;
use crate::sim::log::{Drive, LogSpec};
use algobs::MotorParams;

/// A 2 s log of the paper's motor at 1 kHz, noise 1e-3 rad, and its true velocities.
fn log(drive: Drive) -> (Log, Vec<f64>) {
    let spec = LogSpec::new(drive);
    let traj = spec.run().unwrap();
    let log = Log::from_columns(traj.t.clone(), traj.measured.clone(), traj.input.clone());
    (log, traj.omega)
}

fn options(a: f64, b: f64) -> EstimateOptions {
    EstimateOptions::new(
        EstimatorKind::FiniteMemory { window: 0.1 },
        MotorParams::new(a, b, 0.0).unwrap(),
    )
}

/// The two-sided velocity RMS against the truth for one window (rows from 0.3 s on).
fn rms(log: &Log, truth: &[f64], opts: &EstimateOptions, window: f64) -> f64 {
    rms_from(log, truth, opts, window, 300)
}

fn rms_from(log: &Log, truth: &[f64], opts: &EstimateOptions, window: f64, from: usize) -> f64 {
    let mut o = *opts;
    o.kind = EstimatorKind::FiniteMemory { window };
    let (mut out, _) = Pipeline::new(o, Prep::default(), "test")
        .run_log(log)
        .unwrap();
    let est = two_sided::apply(&mut out, &o).unwrap();
    let e: Vec<f64> = est
        .iter()
        .zip(truth)
        .skip(from)
        .map(|(e, v)| e.unwrap().velocity - v)
        .collect();
    (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
}

#[test]
fn the_grid_spans_twenty_steps_to_the_log() {
    let g = candidates(2.0, 2001);
    assert!((g[0] - 0.02).abs() < 1e-12, "{}", g[0]);
    assert!(*g.last().unwrap() <= 2.0 && *g.last().unwrap() > 2.0 / RATIO);
    assert!(g.windows(2).all(|w| (w[1] / w[0] - RATIO).abs() < 1e-12));
    // 20 steps at 100 Hz; nothing for a log of 20 rows or fewer.
    assert!((candidates(10.0, 1001)[0] - 0.2).abs() < 1e-12);
    assert!(candidates(1.0, 20).is_empty());
    assert!(candidates(100.0, 100_001).last().unwrap() <= &MAX_AUTO_WINDOW);
    // At 10 kHz at most 8192 steps.
    assert!(*candidates(100.0, 1_000_001).last().unwrap() <= 0.8192 + 1e-12);
    // A long log: windows within the budget of its whole two-sided pass, and its middle rows.
    let top = *candidates_within(600.0, 60_000, 600_001).last().unwrap();
    assert!(
        top <= BUDGET / 600_001.0 * 0.01 && top > 0.8 * BUDGET / 600_001.0 * 0.01,
        "{top}"
    );
    assert_eq!(excerpt(EXCERPT_ROWS), None);
    assert_eq!(excerpt(EXCERPT_ROWS + 10), Some(5..EXCERPT_ROWS + 5));
}

/// With the right model the residual stays at the noise and the longest windows win; the
/// choice is within 1.2 times the truth's best window on the grid.
#[test]
fn the_right_model_takes_a_long_window_near_the_truths_best() {
    let (log, truth) = log(Drive::Paper);
    let opts = options(61.14, 15.14);
    let choice = choose(&log, Prep::default(), "test", &opts, true, &mut |_, _| {}).unwrap();
    let best = candidates(2.0, 2001)
        .into_iter()
        .map(|w| rms(&log, &truth, &opts, w))
        .fold(f64::INFINITY, f64::min);
    let got = rms(&log, &truth, &opts, choice.window);
    eprintln!(
        "chosen {} s: {got:.3e}, best on the grid {best:.3e}, predicted {:.3e}",
        choice.window, choice.predicted
    );
    assert!(got <= 1.2 * best, "{got} vs {best}");
    assert!(choice.window > 1.0, "{}", choice.window);
    // The predicted error is of the size of the real one on the same rows (all of them).
    let all = rms_from(&log, &truth, &opts, choice.window, 0);
    eprintln!("predicted {:.3e}, on every row {all:.3e}", choice.predicted);
    assert!(choice.predicted > 0.3 * all && choice.predicted < 3.0 * all);
}

/// With A and B 20 % off the model fails over long windows: the residual grows and a shorter
/// window is chosen, better than the longest.
#[test]
fn a_wrong_model_takes_a_shorter_window() {
    let (log, truth) = log(Drive::Sine);
    let opts = options(61.14 * 1.2, 15.14 * 1.2);
    let choice = choose(&log, Prep::default(), "test", &opts, true, &mut |_, _| {}).unwrap();
    let longest = *candidates(2.0, 2001).last().unwrap();
    let (got, long) = (
        rms(&log, &truth, &opts, choice.window),
        rms(&log, &truth, &opts, longest),
    );
    eprintln!(
        "chosen {} s: {got:.3e}; longest {longest} s: {long:.3e}",
        choice.window
    );
    assert!(choice.window < 0.5 * longest, "{}", choice.window);
    assert!(got < long, "{got} vs {long}");
}

#[test]
fn the_search_stops_four_candidates_past_the_best() {
    assert_eq!(worse_since_best(&[]), 0);
    assert_eq!(worse_since_best(&[(1.0, 3.0), (2.0, 2.0), (3.0, 1.0)]), 0);
    assert_eq!(
        worse_since_best(&[(1.0, 1.0), (2.0, 2.0), (3.0, f64::NAN)]),
        2
    );
    assert_eq!(worse_since_best(&[(1.0, f64::NAN), (2.0, f64::NAN)]), 0);
    // A wrong model's choice (a minimum inside the grid) stops early.
    let (log, _) = log(Drive::Sine);
    let opts = options(61.14 * 1.2, 15.14 * 1.2);
    let choice = choose(&log, Prep::default(), "test", &opts, true, &mut |_, _| {}).unwrap();
    let i = choice
        .candidates
        .iter()
        .position(|c| c.0 == choice.window)
        .unwrap();
    assert_eq!(
        choice.candidates.len(),
        (i + 1 + GIVE_UP).min(candidates(2.0, 2001).len())
    );
}

/// The causal choice (against the two-sided reference), on the reversals of a sine input
/// with the friction switch: within 1.2 times the truth's best causal window on the grid,
/// growing from the same start-up, every row from 0.3 s estimated.
#[test]
fn the_causal_window_is_near_the_truths_best() {
    let (log, truth) = log(Drive::Sine);
    let mut opts = options(61.14, 15.14);
    opts.coulomb = 2.0;
    opts.grow_from = Some(0.05);
    let causal_rms = |w: f64| {
        let (out, _) = Pipeline::new(with_window(&opts, w), Prep::default(), "test")
            .run_log(&log)
            .unwrap();
        let e: Vec<f64> = out
            .iter()
            .zip(&truth)
            .skip(300)
            .map(|(o, v)| {
                assert!(o.estimate.ready);
                o.estimate.velocity - v
            })
            .collect();
        (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
    };
    let choice = choose(&log, Prep::default(), "test", &opts, false, &mut |_, _| {}).unwrap();
    let best = candidates(2.0, 2001)
        .into_iter()
        .map(causal_rms)
        .fold(f64::INFINITY, f64::min);
    let got = causal_rms(choice.window);
    eprintln!(
        "causal: chosen {} s: {got:.3e}, best on the grid {best:.3e}",
        choice.window
    );
    assert!(got <= 1.2 * best, "{got} vs {best}");
}
