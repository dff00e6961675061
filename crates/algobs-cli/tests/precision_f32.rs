//! `estimate --precision f32`: the single-precision core on a log, as a controller computes
//! it, against `--precision f64` on the firmware scenario of `compare --scenario firmware`
//! (8 kHz, 8192 counts per revolution, the paper's motor with `mu = 2`, reversals, a 6 rad/s^2
//! load step on [2.5, 3.2) s that the model leaves out, a creep at ~0.1 rad/s), per phase,
//! windows 0.02, 0.05 and 0.1 s; and `--detect-steps` on the same log. Run with `--nocapture`
//! to see the numbers.

mod common;

use algobs_lab::compare::firmware::{log, phase_rms, PHASES, WINDOWS};
use algobs_lab::simulate::Trajectory;
use common::*;

/// The velocity column of `estimate`'s output (None where not ready).
fn velocities(out: &std::process::Output) -> Vec<Option<f64>> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    fields(&String::from_utf8_lossy(&out.stdout))
        .iter()
        .map(|f| (f[5] == "1").then(|| f[3].parse().unwrap()))
        .collect()
}

/// The firmware scenario's log as CSV in `dir`.
fn write_log(dir: &Path, traj: &Trajectory) -> PathBuf {
    let text =
        csv((0..traj.t.len())
            .map(|k| format!("{},{},{}", traj.t[k], traj.measured[k], traj.input[k])));
    write(dir, "firmware.csv", &text)
}

#[test]
fn f32_is_within_1_5x_of_f64_in_every_phase() {
    let traj = log();
    let dir = tempfile::tempdir().unwrap();
    let path = write_log(dir.path(), &traj);
    for window in WINDOWS {
        let w = window.to_string();
        let base = ["--mu", "2", "--window", w.as_str()];
        let rms = |precision: &str| {
            let mut args = base.to_vec();
            args.extend(["--precision", precision]);
            phase_rms(&traj, &velocities(&estimate(&path, &args)))
        };
        let (single, double) = (rms("f32"), rms("f64"));
        for (k, phase) in PHASES.iter().enumerate() {
            let ratio = single[k] / double[k];
            eprintln!(
                "window {window} s, {}: f32 {:.3e}, f64 {:.3e} rad/s (ratio {ratio:.3})",
                phase.name, single[k], double[k]
            );
            // The issue asks for 1.5x; measured 1.000 (f32's rounding is far below the
            // quantization's 2.2e-4 rad), so anything above 1.02 is a defect.
            assert!(ratio <= 1.02, "window {window}, {}: {ratio}", phase.name);
        }
    }
}

#[test]
fn f32_needs_a_finite_window_and_the_finite_memory_observer() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(
        dir.path(),
        "x.csv",
        &exact_csv(&simulate(&uniform(1000.0, 0.5), 0.0)),
    );
    for extra in [
        &["--window", "inf", "--precision", "f32"][..],
        &["--estimator", "algebraic", "--precision", "f32"][..],
    ] {
        let out = estimate(&path, extra);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--precision f32 runs only the finite-memory observer"),
            "{err}"
        );
    }
    // B T > 3 in f32: refused with the reason.
    let out = estimate(&path, &["--window", "0.25", "--precision", "f32"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("B T"), "{err}");
}

#[test]
fn detect_steps_follows_the_load_step_and_refuses_what_it_cannot_do() {
    let traj = log();
    let dir = tempfile::tempdir().unwrap();
    let path = write_log(dir.path(), &traj);
    let base = ["--mu", "2", "--window", "0.05"];
    let plain = phase_rms(&traj, &velocities(&estimate(&path, &base)));
    let mut args = base.to_vec();
    args.push("--detect-steps");
    let stepped = phase_rms(&traj, &velocities(&estimate(&path, &args)));
    eprintln!(
        "0.2 s after the load step: {:.3e} with --detect-steps, {:.3e} without",
        stepped[1], plain[1]
    );
    // The lab's load_steps test measures the same observer: 1.13e-2 against 1.74e-2.
    assert!(stepped[1] < 0.7 * plain[1], "{stepped:?} {plain:?}");
    for (extra, says) in [
        (
            &["--detect-steps", "--precision", "f32"][..],
            "--detect-steps runs only",
        ),
        (
            &["--detect-steps", "--window", "inf"][..],
            "--detect-steps runs only",
        ),
        (
            &["--detect-steps", "--step-threshold", "0.5"][..],
            "--step-threshold 0.5",
        ),
        (&["--detect-steps", "--min-step", "-1"][..], "--min-step -1"),
        (&["--step-threshold", "30"][..], "--detect-steps"),
    ] {
        let out = estimate(&path, extra);
        assert!(!out.status.success(), "{extra:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{extra:?}: {err}");
    }
}
