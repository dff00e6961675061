//! `algobs estimate` end to end: accuracy on logs that algobs did not produce, and bad input.

use std::path::Path;
use std::process::{Command, Output};

fn algobs(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_algobs"))
        .args(args)
        .output()
        .expect("run algobs")
}

/// A motor different from the paper's, integrated by classical RK4 at 1e-5 s (not algobs'
/// ode5), with a sinusoidal input that keeps it turning forward.
struct Log {
    rows: Vec<[f64; 5]>, // t, position, input, true velocity, true acceleration
}

fn independent_log(rate: f64, jitter: f64) -> Log {
    let (a, b, mu) = (30.0, 5.0, 1.0);
    let v = |t: f64| 1.0 + 0.5 * (2.0 * std::f64::consts::PI * 1.3 * t).sin();
    let f = |t: f64, x: [f64; 2]| [x[1], a * v(t) - b * x[1] - mu];
    let h: f64 = 1e-5;
    let mut x = [-3.0, 2.0];
    let mut t = 0.0;
    let mut rows = Vec::new();
    let mut k = 0usize;
    let mut next = 0.0;
    while next <= 2.0 + 1e-12 {
        // Integrate exactly up to the next sample time (a last partial step if needed).
        while t < next - 1e-15 {
            let dt = h.min(next - t);
            let k1 = f(t, x);
            let k2 = f(
                t + dt / 2.0,
                [x[0] + dt / 2.0 * k1[0], x[1] + dt / 2.0 * k1[1]],
            );
            let k3 = f(
                t + dt / 2.0,
                [x[0] + dt / 2.0 * k2[0], x[1] + dt / 2.0 * k2[1]],
            );
            let k4 = f(t + dt, [x[0] + dt * k3[0], x[1] + dt * k3[1]]);
            for i in 0..2 {
                x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t += dt;
        }
        rows.push([next, x[0], v(next), x[1], a * v(next) - b * x[1] - mu]);
        k += 1;
        // A deterministic jitter pattern.
        let j = jitter * (((k * 7919) % 13) as f64 / 6.0 - 1.0);
        next = k as f64 / rate + j;
    }
    Log { rows }
}

fn write_log(path: &Path, log: &Log) {
    let mut s = String::from("time,angle,volts\n");
    for r in &log.rows {
        s += &format!("{},{},{}\n", r[0], r[1], r[2]);
    }
    std::fs::write(path, s).unwrap();
}

fn check_accuracy(rate: f64, jitter: f64, estimator: &str) {
    let dir = tempfile::tempdir().unwrap();
    let (inp, out) = (dir.path().join("log.csv"), dir.path().join("est.csv"));
    let log = independent_log(rate, jitter);
    write_log(&inp, &log);
    let o = algobs(&[
        "estimate",
        "--input",
        inp.to_str().unwrap(),
        "--a",
        "30",
        "--b",
        "5",
        "--estimator",
        estimator,
        "--time-col",
        "time",
        "--position-col",
        "angle",
        "--input-col",
        "volts",
        "--output",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t,position,input,velocity,acceleration,ready,disturbance")
    );
    let (mut ev, mut ea, mut ev5, mut ea5) = (0f64, 0f64, 0f64, 0f64);
    let ready_from = if estimator == "algebraic" {
        0.05
    } else {
        0.1 + 1e-9
    };
    let mut n = 0;
    for (line, truth) in lines.zip(&log.rows) {
        let f: Vec<&str> = line.split(',').collect();
        // Echoed values read back exactly.
        assert_eq!(f[0].parse::<f64>().unwrap(), truth[0]);
        assert_eq!(f[1].parse::<f64>().unwrap(), truth[1]);
        assert_eq!(f[2].parse::<f64>().unwrap(), truth[2]);
        let ready_from = if estimator == "algebraic" {
            0.05
        } else {
            0.1 + 1e-9
        };
        if truth[0] < ready_from {
            continue;
        }
        assert_eq!(f[5], "1", "ready at t = {}", truth[0]);
        let (v, a) = (
            f[3].parse::<f64>().unwrap() - truth[3],
            f[4].parse::<f64>().unwrap() - truth[4],
        );
        ev = ev.max(v.abs());
        ea = ea.max(a.abs());
        if truth[0] >= 0.5 {
            ev5 = ev5.max(v.abs());
            ea5 = ea5.max(a.abs());
        }
        n += 1;
    }
    assert_eq!(n, log.rows.iter().filter(|r| r[0] >= ready_from).count());
    println!("{estimator} at {rate} Hz: velocity {ev:.2e} ({ev5:.2e} after 0.5 s), acceleration {ea:.2e} ({ea5:.2e})");
    assert!(ev <= 2e-3 && ea <= 0.1, "{rate} Hz: {ev} {ea}");
    assert!(
        ev5 <= 1e-4 && ea5 <= 1e-3,
        "{rate} Hz after 0.5 s: {ev5} {ea5}"
    );
}

#[test]
fn accurate_on_an_independent_500_hz_log() {
    check_accuracy(500.0, 0.0, "algebraic");
    check_accuracy(500.0, 0.0, "finite-memory");
}

#[test]
fn accurate_on_an_independent_2_khz_log() {
    check_accuracy(2000.0, 0.0, "algebraic");
    check_accuracy(2000.0, 0.0, "finite-memory");
}

#[test]
fn accurate_on_a_jittered_1_khz_log() {
    check_accuracy(1000.0, 3e-8, "algebraic");
    check_accuracy(1000.0, 3e-8, "finite-memory");
}

#[test]
fn backward_difference_and_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let inp = dir.path().join("log.csv");
    std::fs::write(&inp, "t,position,input\n0,0,1\n0.5,1,1\n1,3,1\n1.5,6,1\n").unwrap();
    let o = algobs(&[
        "estimate",
        "--input",
        inp.to_str().unwrap(),
        "--a",
        "1",
        "--b",
        "0",
        "--estimator",
        "backward-difference",
    ]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    assert_eq!(out, "t,position,input,velocity,acceleration,ready,disturbance\n0,0,1,,,0,\n0.5,1,1,,,0,\n1,3,1,4,4,1,\n1.5,6,1,6,4,1,\n");
}

fn expect_failure(content: &str, extra: &[&str], needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let (inp, out) = (dir.path().join("bad.csv"), dir.path().join("out.csv"));
    std::fs::write(&inp, content).unwrap();
    let mut args = vec![
        "estimate",
        "--input",
        inp.to_str().unwrap(),
        "--a",
        "61.14",
        "--b",
        "15.14",
        "--output",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = algobs(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "should fail: {content:?}");
    assert!(!err.contains("panicked"), "{err}");
    for n in needles {
        assert!(err.contains(n), "expected '{n}' in: {err}");
    }
    assert!(!out.exists(), "no partial output");
    assert_eq!(
        std::fs::read_to_string(&inp).unwrap(),
        content,
        "input untouched"
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "no temporary file left"
    );
}

#[test]
fn bad_input_is_refused_with_row_and_column() {
    expect_failure("", &[], &["empty"]);
    expect_failure("t,position,input\n", &[], &["no data rows"]);
    expect_failure(
        "t,pos,input\n0,1,2\n",
        &[],
        &["'position'", "t, pos, input"],
    );
    expect_failure(
        "t,position,input\n0,1,2\n0.001,x1,2\n",
        &[],
        &["line 3", "'position'", "x1"],
    );
    expect_failure(
        "t,position,input\n0,1,2\n0.001,NaN,2\n",
        &[],
        &["line 3", "'position'", "finite"],
    );
    expect_failure(
        "t,position,input\n0,1,2\n0.002,1,2\n0.001,1,2\n",
        &[],
        &["line 4", "'t'", "does not increase"],
    );
    expect_failure(
        "t,position,input\n0,1,2\n0.001,1,2\n0.001,1,2\n",
        &[],
        &["line 4", "does not increase"],
    );
    expect_failure("t,position,input\n0,1,2\n", &["--a", "-1"], &["A"]);
}

#[test]
fn refuses_to_overwrite_its_input() {
    let dir = tempfile::tempdir().unwrap();
    let inp = dir.path().join("log.csv");
    let content = "t,position,input\n0,0,1\n0.1,1,1\n";
    std::fs::write(&inp, content).unwrap();
    let p = inp.to_str().unwrap();
    let o = algobs(&[
        "estimate", "--input", p, "--a", "1", "--b", "1", "--output", p,
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("is the input file"));
    assert_eq!(std::fs::read_to_string(&inp).unwrap(), content);
}
