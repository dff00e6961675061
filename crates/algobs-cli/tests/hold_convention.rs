//! The held-input convention on a log as a digital position controller writes it (the EMPS
//! benchmark's kind: row k holds the time, the measured position and the command computed at
//! t_k, which the amplifier holds over [t_k, t_k+1)). With `--input-model hold` the estimates are
//! exact and the acceleration at row k is the one just before t_k (under row k-1's command);
//! read as a smooth input the same log is biased.

use algobs::{BackwardDifference, MotorParams, PdConfig, PdController};
use algobs_lab::plant::Plant;
use algobs_lab::signal::Signal;
use algobs_lab::simulate::{closed_loop, RunSpec};
use std::process::Command;

/// Largest velocity and acceleration errors over rows with estimates from 0.2 s on.
fn errors(csv: &str, truth_v: &[f64], truth_a: &[f64]) -> (f64, f64) {
    let (mut ev, mut ea) = (0f64, 0f64);
    for (k, line) in csv.lines().skip(1).enumerate() {
        let f: Vec<&str> = line.split(',').collect();
        let t: f64 = f[0].parse().unwrap();
        if f[5] == "1" && t >= 0.2 {
            let v: f64 = f[3].parse().unwrap();
            let a: f64 = f[4].parse().unwrap();
            ev = ev.max((v - truth_v[k]).abs());
            ea = ea.max((a - truth_a[k]).abs());
        }
    }
    (ev, ea)
}

#[test]
fn a_controller_log_is_exact_with_the_hold_model() {
    // The paper's motor without Coulomb friction (the loop reverses at the end of its move),
    // a PD loop at 1 kHz on the backward difference (any controller will do: only its log is
    // used), noiseless.
    let params = MotorParams::new(61.14, 15.14, 0.0).unwrap();
    let plant = Plant::new(params);
    let controller = PdController::new(PdConfig::new(params, 40.0)).unwrap();
    let reference = Signal::Bezier {
        offset: 0.0,
        amplitude: 1.0,
        t0: 0.0,
        tf: 1.0,
    };
    let spec = RunSpec::new(1e-3, 1.5);
    let run = closed_loop(
        &plant,
        &controller,
        &mut BackwardDifference::new(),
        &reference,
        &spec,
    );
    let tr = &run.trajectory;
    // The controller's log: row k = (t_k, y_k, command computed at t_k).
    let mut text = String::from("t,position,input\n");
    for k in 0..tr.t.len() {
        text += &format!("{},{},{}\n", tr.t[k], tr.measured[k], run.command[k]);
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("controller.csv");
    std::fs::write(&path, text).unwrap();
    let estimate = |model: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_algobs"))
            .args(["estimate", "--input", path.to_str().unwrap()])
            .args(["--a", "61.14", "--b", "15.14", "--window", "0.05"])
            .args(["--input-model", model])
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8(out.stdout).unwrap()
    };
    // `alpha[k]` is the acceleration just before t_k, under the command held since t_(k-1).
    let (hv, ha) = errors(&estimate("hold"), &tr.omega, &tr.alpha);
    let (sv, sa) = errors(&estimate("smooth"), &tr.omega, &tr.alpha);
    println!(
        "controller log: hold velocity {hv:.2e}, acceleration {ha:.2e}; smooth velocity {sv:.2e}, acceleration {sa:.2e}"
    );
    assert!(hv < 1e-7 && ha < 1e-4, "{hv} {ha}");
    assert!(sv > 100.0 * hv, "smooth {sv} vs hold {hv}");
    // The acceleration after t_k (under row k's command) differs from the one reported by
    // A (u_k - u_(k-1)): the report is the one before t_k, as documented.
    let jump = (1..tr.t.len())
        .map(|k| (61.14 * (run.command[k] - run.command[k - 1])).abs())
        .fold(0f64, f64::max);
    assert!(jump > 1e3 * ha, "{jump}");
}
