//! `algobs compare --scenario firmware`: algobs' finite-memory observer against the velocity
//! estimators of motor-controller firmware (ODrive, moteus, SimpleFOC; [`crate::baselines`]),
//! on their own ground: a quantized encoder at a drive's loop rate, slow creep, direction
//! reversals, and a load torque the model does not know.
//!
//! The log ([`log`]): the paper's motor (`A = 61.14`, `B = 15.14`, Coulomb `mu = 2`, Karnopp
//! stick-slip), sampled at 8 kHz for 8 s from rest at 0, by an encoder of 8192 counts per
//! revolution (`floor(theta / q) q`, `q = 2 pi / 8192`; no other noise), driven by
//! `0.9 sin(2 pi 0.5 t)` for `t < 4` s and `0.045 + 0.03 sin(2 pi 0.25 t)` from 4 s on (a
//! creep at about 0.1 rad/s with stops), with a load torque of 6 rad/s^2 on `[2.5, 3.2)` s.
//!
//! Phases ([`PHASES`], half-open intervals of the sample times, the last one closed at 8 s):
//! reversals `[0.3, 4)` minus the two load-step transients `[2.5, 2.7)` and `[3.2, 3.4)`; the
//! 0.2 s after the load step `[2.5, 2.7)`; creep `[4.3, 8]`. The score is the RMS of the velocity
//! error over each phase's samples.
//!
//! The firmware rows follow each firmware's source (see [`crate::baselines`]); for ODrive and
//! SimpleFOC a row "not the firmware" also gives the textbook variant at the default (a
//! continuous phase detector; a difference every sample), which reproduces the reference
//! table (`tests/firmware.rs`, to 2 %) where the firmware's own logic does not.
//!
//! Rows: algobs' causal finite-memory observer as `algobs estimate --mu 2 --window W` runs it
//! (smooth input, direction threshold 0, f64) for `W` = 0.02, 0.05, 0.1 s, and the same in
//! `f32` as a controller computes it (`--precision f32`, [`algobs_io::single::F32OnSamples`]); each firmware
//! estimator at its default and at its most favourable setting on a grid ([`GRIDS`]) tuned on
//! the truth. The tuning criterion is the geometric mean of the three phases' RMS errors (one
//! setting for the whole log, each phase weighted alike whatever its scale); the "best per
//! phase" row gives each phase's own best setting of the grid (a different setting per column,
//! which no single run achieves: a lower bound for the estimator). Levant's second-order
//! differentiator (explicit and implicit Euler, [`crate::baselines::LevantDifferentiator`])
//! has its `L` tuned the same way, on `L = 10^(k/4)` from 1 to 1e10.

use crate::baselines::{
    Discretization, LevantDifferentiator, MoteusPll, OdrivePll, SimpleFocVelocity,
};
use crate::plant::Plant;
use crate::plot::{Figure, Panel, Role, Series};
use crate::simulate::{RunSpec, Trajectory};
use algobs::{FiniteMemoryConfig, FiniteMemoryObserver, InputModel, MotorParams, StateEstimator};
use algobs_io::sim::load::{open_loop_loaded, Load};
use serde::Serialize;

/// Sampling rate (Hz).
pub const RATE: f64 = 8000.0;
/// Encoder counts per revolution.
pub const COUNTS: f64 = 8192.0;
/// Duration (s).
pub const DURATION: f64 = 8.0;
/// The load torque (rad/s^2) and its window (s).
pub const LOAD: Load = Load::Window {
    start: 2.5,
    end: 3.2,
    value: 6.0,
};
/// The windows of the rows with `--detect-steps` (s): 0.08 s is the one setting that meets
/// the target in every phase (`tests/load_steps.rs`).
pub const DETECT_WINDOWS: [f64; 3] = [0.05, 0.08, 0.1];
/// The finite-memory windows compared (s).
pub const WINDOWS: [f64; 3] = [0.02, 0.05, 0.1];

/// A phase: its name and its half-open time intervals `[from, to)` (the last sample, at
/// [`DURATION`], counts in an interval ending there).
pub struct Phase {
    /// Name.
    pub name: &'static str,
    /// Intervals.
    pub intervals: &'static [(f64, f64)],
}

/// The three phases of the table.
pub const PHASES: [Phase; 3] = [
    Phase {
        name: "reversals (0.3-4 s, load step aside)",
        intervals: &[(0.3, 2.5), (2.7, 3.2), (3.4, 4.0)],
    },
    Phase {
        name: "0.2 s after a 6 rad/s^2 load step at 2.5 s",
        intervals: &[(2.5, 2.7)],
    },
    Phase {
        name: "creep at ~0.1 rad/s (4.3-8 s)",
        intervals: &[(4.3, DURATION)],
    },
];

/// The grids of the truth tuning: ODrive's bandwidth (rad/s), moteus' natural frequency (Hz),
/// SimpleFOC's `Tf` (s), each log-spaced (`points` values from `lo` to `hi`); SimpleFOC's
/// grid is crossed with [`MIN_ELAPSED`].
pub const GRIDS: [(&str, f64, f64, usize); 3] = [
    // ODrive flags kp dt >= 1 as unstable: bandwidth < 1 / (2 dt) = 4000 rad/s at 8 kHz.
    ("ODrive PLL", 5.0, 3900.0, 40),
    // moteus' loop is stable for w dt below about 1: up to ~1200 Hz at 8 kHz.
    ("moteus PLL", 1.0, 1000.0, 40),
    ("SimpleFOC", 1e-4, 0.2, 40),
];

/// SimpleFOC's `Sensor::min_elapsed_time` values of its grid (s): its other public knob,
/// which spans the difference over several samples (default 100 us).
pub const MIN_ELAPSED: [f64; 7] = [100e-6, 250e-6, 500e-6, 1e-3, 2e-3, 5e-3, 10e-3];

/// The input: `0.9 sin(2 pi 0.5 t)` before 4 s, `0.045 + 0.03 sin(2 pi 0.25 t)` after.
pub fn input(t: f64) -> f64 {
    use core::f64::consts::PI;
    if t < 4.0 {
        0.9 * (2.0 * PI * 0.5 * t).sin()
    } else {
        0.045 + 0.03 * (2.0 * PI * 0.25 * t).sin()
    }
}

/// The paper's motor with `mu = 2`.
pub fn params() -> MotorParams {
    MotorParams::PAPER.with_mu(2.0).expect("mu = 2 is valid")
}

/// The scenario's log: truth and quantized samples.
pub fn log() -> Trajectory {
    open_loop_loaded(
        &Plant::new(params()),
        &input,
        &LOAD,
        Some(COUNTS),
        &RunSpec {
            step: 1.0 / RATE,
            duration: DURATION,
            initial: [0.0, 0.0],
            noise: 0.0,
            seed: 0,
        },
    )
}

/// Velocity RMS error per phase ([`PHASES`]) of `velocity` (`None`: no estimate, counted as
/// missing: a phase with a missing estimate scores NaN).
pub fn phase_rms(traj: &Trajectory, velocity: &[Option<f64>]) -> [f64; 3] {
    PHASES.each_ref().map(|ph| {
        let (mut sum, mut n, mut missing) = (0.0, 0usize, false);
        for ((&t, v), &w) in traj.t.iter().zip(velocity).zip(&traj.omega) {
            let inside = ph
                .intervals
                .iter()
                .any(|&(a, b)| t >= a - 1e-9 && (t < b - 1e-9 || (b == DURATION && t <= b)));
            if inside {
                match v {
                    Some(v) => {
                        sum += (v - w).powi(2);
                        n += 1;
                    }
                    None => missing = true,
                }
            }
        }
        if missing || n == 0 {
            f64::NAN
        } else {
            (sum / n as f64).sqrt()
        }
    })
}

/// Run `e` over the log's samples: the velocity per sample (`None` where not ready).
pub fn run_estimator(e: &mut dyn StateEstimator, traj: &Trajectory) -> Vec<Option<f64>> {
    traj.samples()
        .into_iter()
        .map(|s| {
            let est = e.update(s);
            est.ready.then_some(est.velocity)
        })
        .collect()
}

/// One row of the firmware table.
#[derive(Clone, Debug, Serialize)]
pub struct FirmwareRow {
    /// Estimator.
    pub estimator: String,
    /// Its setting, as text with the unit (per phase for the "best per phase" rows).
    pub setting: String,
    /// Velocity RMS error per phase (rad/s), in the order of [`PHASES`].
    pub rms: [f64; 3],
}

/// The finite-memory observer as `algobs estimate --mu 2 --window W` builds it on this log.
pub fn finite_memory(window: f64) -> FiniteMemoryObserver {
    let c = FiniteMemoryConfig::new(params(), window, 1.0 / RATE)
        .with_input_model(InputModel::Smooth)
        .with_coulomb(2.0)
        .with_direction_threshold(0.0);
    FiniteMemoryObserver::new(c).expect("a valid configuration")
}

/// A firmware estimator (index into [`GRIDS`]) at setting `(x, y)`: `x` in the unit of
/// [`GRIDS`], `y` SimpleFOC's minimum elapsed time (s; ignored by the others).
pub fn firmware(which: usize, (x, y): (f64, f64)) -> Box<dyn StateEstimator> {
    match which {
        0 => Box::new(OdrivePll::new(x, 1.0 / RATE, COUNTS)),
        1 => Box::new(MoteusPll::new(x)),
        _ => Box::new(SimpleFocVelocity::new(x).with_min_elapsed(y)),
    }
}

/// The textbook variant the reference table was measured with, at the default: ODrive's
/// PLL with a continuous phase detector, SimpleFOC differencing every sample (moteus: none).
fn textbook(which: usize) -> Option<(&'static str, Box<dyn StateEstimator>)> {
    match which {
        0 => Some((
            "continuous phase detector (not the firmware)",
            Box::new(OdrivePll::new(DEFAULTS[0].0, 1.0 / RATE, COUNTS).with_continuous_detector()),
        )),
        2 => Some((
            "difference every sample (not the firmware)",
            Box::new(SimpleFocVelocity::new(DEFAULTS[2].0).every_sample()),
        )),
        _ => None,
    }
}

fn setting(which: usize, (x, y): (f64, f64)) -> String {
    match which {
        0 => format!("bw {} rad/s", sig(x)),
        1 => format!("{} Hz", sig(x)),
        _ => format!("Tf {} ms, min {} us", sig(x * 1e3), sig(y * 1e6)),
    }
}

/// `x` to 3 significant digits (no exponent; whole numbers from 100 on).
fn sig(x: f64) -> String {
    let decimals = (2 - (x.abs().log10() + 1e-9).floor() as i32).max(0) as usize;
    format!("{x:.decimals$}")
}

/// The grid of firmware estimator `which`.
pub fn grid(which: usize) -> Vec<(f64, f64)> {
    let (_, lo, hi, n) = GRIDS[which];
    let xs = (0..n).map(move |i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64));
    let ys: &[f64] = if which == 2 { &MIN_ELAPSED } else { &[0.0] };
    xs.flat_map(|x| ys.iter().map(move |&y| (x, y))).collect()
}

/// The defaults: ODrive 1000 rad/s, moteus 100 Hz, SimpleFOC 5 ms (and 100 us).
pub const DEFAULTS: [(f64, f64); 3] = [
    (OdrivePll::DEFAULT_BANDWIDTH, 0.0),
    (MoteusPll::DEFAULT_FREQUENCY, 0.0),
    (SimpleFocVelocity::DEFAULT_TF, 100e-6),
];

/// Every row: algobs at [`WINDOWS`], then for each firmware estimator its default, its
/// truth-tuned single setting and its best per phase.
pub fn run(mut progress: impl FnMut(&str)) -> Vec<FirmwareRow> {
    progress("firmware: simulating");
    let traj = log();
    let mut rows = Vec::new();
    for w in WINDOWS {
        progress("firmware: algobs");
        let v = run_estimator(&mut finite_memory(w), &traj);
        rows.push(FirmwareRow {
            estimator: "algobs finite-memory (--mu 2, f64)".into(),
            setting: format!("window {w} s"),
            rms: phase_rms(&traj, &v),
        });
    }
    for w in WINDOWS {
        progress("firmware: algobs f32");
        let mut e = algobs_io::single::F32OnSamples::new(*finite_memory(w).config())
            .expect("a valid configuration");
        let v = run_estimator(&mut e, &traj);
        rows.push(FirmwareRow {
            estimator: "algobs finite-memory (--mu 2, f32)".into(),
            setting: format!("window {w} s"),
            rms: phase_rms(&traj, &v),
        });
    }
    for w in DETECT_WINDOWS {
        progress("firmware: algobs --detect-steps");
        let c = *finite_memory(w).config();
        let mut e =
            algobs::LoadStepObserver::new(c, algobs::finite_memory::DEFAULT_STEP_THRESHOLD, 0.0)
                .expect("a valid configuration");
        let v = run_estimator(&mut e, &traj);
        rows.push(FirmwareRow {
            estimator: "algobs finite-memory --detect-steps (--mu 2, f64)".into(),
            setting: format!("window {w} s"),
            rms: phase_rms(&traj, &v),
        });
    }
    for disc in [Discretization::Explicit, Discretization::Implicit] {
        progress("firmware: Levant");
        rows.push(levant_row(&traj, disc));
    }
    for which in 0..3 {
        let name = GRIDS[which].0;
        progress(name);
        let d = DEFAULTS[which];
        rows.push(FirmwareRow {
            estimator: format!("{name}, default"),
            setting: setting(which, d),
            rms: phase_rms(&traj, &run_estimator(firmware(which, d).as_mut(), &traj)),
        });
        let scored: Vec<((f64, f64), [f64; 3])> = grid(which)
            .into_iter()
            .map(|x| {
                (
                    x,
                    phase_rms(&traj, &run_estimator(firmware(which, x).as_mut(), &traj)),
                )
            })
            .collect();
        let geo = |r: &[f64; 3]| r.iter().map(|x| x.ln()).sum::<f64>();
        let best = scored
            .iter()
            .filter(|(_, r)| r.iter().all(|x| x.is_finite()))
            .min_by(|a, b| geo(&a.1).total_cmp(&geo(&b.1)))
            .expect("a finite setting on the grid");
        if let Some((label, mut e)) = textbook(which) {
            rows.push(FirmwareRow {
                estimator: format!("{name}, {label}, default"),
                setting: setting(which, d),
                rms: phase_rms(&traj, &run_estimator(e.as_mut(), &traj)),
            });
        }
        rows.push(FirmwareRow {
            estimator: format!("{name}, truth-tuned (geometric mean of the phases)"),
            setting: setting(which, best.0),
            rms: best.1,
        });
        let per: [((f64, f64), f64); 3] = core::array::from_fn(|p| {
            scored
                .iter()
                .filter(|(_, r)| r[p].is_finite())
                .map(|(x, r)| (*x, r[p]))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("a finite setting on the grid")
        });
        rows.push(FirmwareRow {
            estimator: format!("{name}, best per phase (a setting per column)"),
            setting: per
                .iter()
                .map(|(x, _)| setting(which, *x))
                .collect::<Vec<_>>()
                .join(" / "),
            rms: per.map(|(_, r)| r),
        });
    }
    rows
}

/// Levant's second-order differentiator with `discretization`, its `L` tuned on the truth
/// as the firmware estimators are (the least geometric mean of the phases' RMS over
/// `L = 10^(k/4)`, 1 to 1e10).
fn levant_row(traj: &Trajectory, discretization: Discretization) -> FirmwareRow {
    let geo = |r: &[f64; 3]| r.iter().map(|x| x.ln()).sum::<f64>();
    let (l, rms) = (0..=40)
        .map(|k| {
            let l = 10f64.powf(k as f64 / 4.0);
            let mut d = LevantDifferentiator::new(2, l, discretization);
            (l, phase_rms(traj, &run_estimator(&mut d, traj)))
        })
        .filter(|(_, r)| r.iter().all(|x| x.is_finite()))
        .min_by(|a, b| geo(&a.1).total_cmp(&geo(&b.1)))
        .expect("a finite L on the grid");
    let label = match discretization {
        Discretization::Explicit => "explicit",
        Discretization::Implicit => "implicit",
    };
    FirmwareRow {
        estimator: format!("Levant differentiator (2nd order, {label}), truth-tuned (geometric mean of the phases)"),
        setting: format!("L {l:.3e}"),
        rms,
    }
}

/// The table as markdown.
pub fn markdown(rows: &[FirmwareRow]) -> String {
    let mut md = format!(
        "| estimator | setting | {} | {} | {} |\n| --- | --- | --- | --- | --- |\n",
        PHASES[0].name, PHASES[1].name, PHASES[2].name
    );
    for r in rows {
        md += &format!(
            "| {} | {} | {:.2e} | {:.2e} | {:.2e} |\n",
            r.estimator, r.setting, r.rms[0], r.rms[1], r.rms[2]
        );
    }
    md
}

/// The figure's errors start here (s): the table's first phase, past every start-up.
pub const FIGURE_FROM: f64 = 0.3;

/// The figure `compare_firmware`: the true velocity, then the velocity error over time (from
/// [`FIGURE_FROM`]) of
/// algobs (0.05 and 0.1 s windows) and of each firmware estimator at its default, one scale
/// for the error panels (firmware estimators in the colours of the Kalman filter, the Jacobi
/// differentiator and the backward difference, named in each panel's title).
pub fn figure() -> Figure {
    let traj = log();
    let error = |v: Vec<Option<f64>>| -> Vec<f64> {
        v.iter()
            .zip(&traj.omega)
            .zip(&traj.t)
            .map(|((e, w), &t)| match e {
                Some(e) if t >= FIGURE_FROM => e - w,
                _ => f64::NAN,
            })
            .collect()
    };
    let mut runs: Vec<(String, Role, Vec<f64>)> = Vec::new();
    for w in [0.05, 0.1] {
        runs.push((
            format!("algobs finite-memory, window {w} s"),
            Role::FiniteMemory,
            error(run_estimator(&mut finite_memory(w), &traj)),
        ));
    }
    for (which, role) in [
        (0, Role::Kalman),
        (1, Role::Jacobi),
        (2, Role::BackwardDifference),
    ] {
        runs.push((
            format!(
                "{}, default ({})",
                GRIDS[which].0,
                setting(which, DEFAULTS[which])
            ),
            role,
            error(run_estimator(
                firmware(which, DEFAULTS[which]).as_mut(),
                &traj,
            )),
        ));
    }
    let mut panels = vec![Panel::new(
        "(a) true velocity (load torque 6 rad/s² on [2.5, 3.2) s)",
        "θ̇ (rad/s)",
        vec![Series::new(
            Role::Truth,
            "",
            traj.t.clone(),
            traj.omega.clone(),
        )],
    )];
    let mut errors: Vec<Panel> = runs
        .into_iter()
        .enumerate()
        .map(|(i, (name, role, e))| {
            Panel::new(
                format!("({}) {name}", (b'b' + i as u8) as char),
                "velocity error θ̇ₑ − θ̇ (rad/s)",
                vec![Series::new(role, "", traj.t.clone(), e)],
            )
        })
        .collect();
    let range = errors
        .iter()
        .flat_map(|p| p.series[0].y.iter().copied().filter(|y| y.is_finite()))
        .fold(None, |r: Option<(f64, f64)>, y| {
            Some(r.map_or((y, y), |(lo, hi)| (lo.min(y), hi.max(y))))
        });
    for p in &mut errors {
        p.y_range = range;
    }
    panels.extend(errors);
    Figure::new(
        "compare_firmware",
        format!(
            "firmware scenario · the paper's motor (A = 61.14, B = 15.14, μ = 2) · {RATE} Hz · {COUNTS} counts/rev · from rest · errors from {FIGURE_FROM} s, one scale"
        ),
        panels,
    )
    .columns(2)
}
