//! `algobs response`: the printed gain of the disturbance estimate against the real observer
//! on a simulated motor with a sine load torque; `--bandwidth`; `--plot`.

// Small-matrix algebra reads best with indices.
#![allow(clippy::needless_range_loop)]

use algobs::{FiniteMemoryConfig, FiniteMemoryObserver, InputModel, MotorParams, StateEstimator};
use algobs_io::sim::load::{open_loop_loaded, Load};
use algobs_io::sim::{Plant, RunSpec};
use std::process::Command;

fn run(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_algobs"))
        .args(args)
        .output()
        .unwrap()
}

/// The printed table: frequency -> (gain, phase in degrees).
fn table(stdout: &str) -> Vec<(f64, f64, f64)> {
    stdout
        .lines()
        .skip_while(|l| !l.starts_with("frequency_hz"))
        .skip(1)
        .map(|l| {
            let c: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            (c[0], c[2], c[3])
        })
        .collect()
}

/// Gain and phase (degrees) of the observer's disturbance estimate for a sine load of
/// frequency `f` on the paper's motor turning one way (0.8 V, about 3 rad/s), at 1 kHz: the
/// least-squares sine of frequency `f` in the estimate over whole periods from 0.5 s on.
fn simulated(f: f64, window: f64) -> (f64, f64) {
    let amplitude = 3.0;
    let rate = 1000.0;
    let p = MotorParams::PAPER.with_mu(2.0).unwrap();
    let periods = (4.0 * f).ceil().max(4.0);
    let spec = RunSpec::new(1.0 / rate, 0.5 + periods / f);
    let load = Load::Sine {
        amplitude,
        frequency: f,
        phase: 0.0,
    };
    let traj = open_loop_loaded(&Plant::new(p), &|_| 0.8, &load, None, &spec);
    assert!(traj.omega[100..].iter().all(|&w| w > 0.5), "turns one way");
    let c = FiniteMemoryConfig::new(p, window, 1.0 / rate)
        .with_input_model(InputModel::Smooth)
        .with_coulomb(2.0);
    let mut obs = FiniteMemoryObserver::new(c).unwrap();
    // Normal equations of d = c0 + s sin(w t) + c cos(w t).
    let w = 2.0 * std::f64::consts::PI * f;
    let mut m = [[0.0; 3]; 3];
    let mut r = [0.0; 3];
    for s in traj.samples() {
        let e = obs.update(s);
        if s.t < 0.5 || s.t >= spec.duration - 0.5 / rate {
            continue;
        }
        let d = e.disturbance.expect("a disturbance estimate");
        let x = [1.0, (w * s.t).sin(), (w * s.t).cos()];
        for i in 0..3 {
            r[i] += x[i] * d;
            for j in 0..3 {
                m[i][j] += x[i] * x[j];
            }
        }
    }
    let sol = solve3(m, r);
    let (sn, cs) = (sol[1], sol[2]);
    // s sin + c cos = g A sin(w t + phi): g A = hypot, phi = atan2(c, s).
    (sn.hypot(cs) / amplitude, cs.atan2(sn).to_degrees())
}

fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> [f64; 3] {
    for i in 0..3 {
        let p = m[i][i];
        for j in i + 1..3 {
            let f = m[j][i] / p;
            for k in 0..3 {
                m[j][k] -= f * m[i][k];
            }
            r[j] -= f * r[i];
        }
    }
    let mut x = [0.0; 3];
    for i in (0..3).rev() {
        x[i] = (r[i] - (i + 1..3).map(|k| m[i][k] * x[k]).sum::<f64>()) / m[i][i];
    }
    x
}

#[test]
fn printed_gain_matches_a_simulated_sine_disturbance() {
    let o = run(&["response", "--window", "0.05"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8(o.stdout).unwrap();
    let rows = table(&out);
    for f in [2.0, 10.0, 20.0] {
        let &(_, gain, phase) = rows
            .iter()
            .find(|r| (r.0 - f).abs() < 1e-9)
            .unwrap_or_else(|| panic!("{f} Hz not printed:\n{out}"));
        let (g, ph) = simulated(f, 0.05);
        eprintln!("{f} Hz: printed gain {gain} phase {phase}, simulated {g} {ph}");
        assert!(
            (g / gain - 1.0).abs() < 0.1,
            "{f} Hz: printed {gain}, simulated {g}"
        );
        let dphi = (ph - phase + 540.0).rem_euclid(360.0) - 180.0;
        assert!(
            dphi.abs() < 5.0,
            "{f} Hz: printed {phase} deg, simulated {ph}"
        );
    }
    // The bandwidth line's -3 dB frequency lies between the printed 10 and 20 Hz gains.
    assert!(out.contains("-3 dB bandwidth 13.4"), "{out}");
}

#[test]
fn bandwidth_names_a_window_and_conflicts_with_window() {
    let o = run(&["response", "--bandwidth", "10"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8(o.stdout).unwrap();
    let bw: f64 = out
        .split("-3 dB bandwidth ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    // At 1 kHz the window is whole samples: within 3 % of the continuous-time 10 Hz.
    assert!((bw / 10.0 - 1.0).abs() < 0.03, "{out}");
    let o = run(&["response", "--bandwidth", "10", "--window", "0.1"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot be used with"));
    let o = run(&["response", "--bandwidth", "-1"]);
    assert!(!o.status.success());
}

#[test]
fn plot_writes_an_svg() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("r.svg");
    let o = run(&[
        "response",
        "--window",
        "0.05",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("frequency f (Hz)"));
    let o = run(&[
        "response",
        "--plot",
        dir.path().join("r.pdf").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
}
