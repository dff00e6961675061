//! Hostile options and outputs: absurd parameters refused with a message, the restart
//! treatment of bad samples (flagged, warned, NaN never spreading), outputs never replacing the
//! input.

mod common;
use common::*;

fn csv_log(n: usize) -> String {
    let mut s = String::from("t,position,input\n");
    for k in 0..n {
        let t = k as f64 * 1e-3;
        s += &format!("{t},{},{}\n", (2.0 * t).sin(), (3.0 * t).cos());
    }
    s
}

#[test]
fn absurd_parameters_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let inp = dir.path().join("log.csv");
    std::fs::write(&inp, csv_log(200)).unwrap();
    let p = inp.to_str().unwrap();
    for (extra, needle) in [
        (vec!["--a", "0", "--b", "1"], "A"),
        (vec!["--a", "-3", "--b", "1"], "A"),
        (vec!["--a", "NaN", "--b", "1"], "A"),
        (vec!["--a", "1", "--b", "-1"], "B"),
        (vec!["--a", "1", "--b", "inf"], "B"),
        (vec!["--a", "1", "--b", "1", "--window", "0"], "--window"),
        (vec!["--a", "1", "--b", "1", "--window", "-1"], "--window"),
        (
            vec!["--a", "1", "--b", "1", "--window", "5"],
            "longer than the log",
        ),
        (
            vec![
                "--a",
                "1",
                "--b",
                "1",
                "--estimator",
                "algebraic",
                "--startup",
                "-1",
            ],
            "--startup",
        ),
        (vec!["--a", "1", "--b", "1", "--mu", "-1"], "--mu"),
        (vec!["--a", "1"], "--b"),
    ] {
        let mut args = vec!["estimate", "--input", p];
        args.extend(&extra);
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(needle) && !err.contains("panicked"),
            "{extra:?}: {err}"
        );
    }
    for (extra, needle) in [
        (vec!["--gain", "0"], "--gain"),
        (vec!["--gain", "-2"], "--gain"),
        (vec!["--mf-window", "0"], "window"),
    ] {
        let mut args = vec!["identify", "--input", p];
        args.extend(&extra);
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(needle),
            "{extra:?}: {err}"
        );
    }
    let o = run(&["identify", "--input", p]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("too short"));
}

fn restart_log() -> String {
    // 6 s of a motor with reversals, a NaN at 2 s and a gap at 4 s.
    let mut s = String::from("t,position,input\n");
    let (a, b, mu) = (61.14, 15.14, 2.0);
    let mut x = [0.0f64, 0.0];
    let h = 1e-5;
    for k in 0..=600_000usize {
        let t = k as f64 * h;
        let v = 0.5 * (2.0 * std::f64::consts::PI * t).sin();
        if k % 100 == 0 {
            let ms = k / 100;
            if (4000..4020).contains(&ms) {
                // the gap: 20 ms missing
            } else if ms == 2000 {
                s += &format!("{t},NaN,{v}\n");
            } else {
                s += &format!("{t},{},{v}\n", x[0]);
            }
        }
        let f = if x[1] > 0.0 {
            mu
        } else if x[1] < 0.0 {
            -mu
        } else {
            0.0
        };
        let acc = a * v - b * x[1] - f;
        x = [x[0] + h * x[1] + 0.5 * h * h * acc, x[1] + h * acc];
    }
    s
}

#[test]
fn restart_treatment_flags_and_warns_and_never_spreads_nan() {
    let dir = tempfile::tempdir().unwrap();
    let inp = dir.path().join("log.csv");
    std::fs::write(&inp, restart_log()).unwrap();
    let p = inp.to_str().unwrap();
    // Default: an error naming the row.
    let o = run(&estimate_args(p, &[]));
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("line 2002"));
    for est in ["finite-memory", "algebraic", "backward-difference"] {
        let out = dir.path().join(format!("{est}.csv"));
        let mut args = estimate_args(
            p,
            &[
                "--estimator",
                est,
                "--on-bad-sample",
                "restart",
                "--max-gap",
                "0.01",
                "--output",
                out.to_str().unwrap(),
            ],
        );
        // (The friction switch is the finite-memory observer's.)
        if est == "finite-memory" {
            args.extend(["--mu", "2"]);
        }
        let o = run(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{est}: {err}");
        assert!(
            err.contains("1 bad sample(s) and 1 gap(s)") && err.contains("2 place(s)"),
            "{err}"
        );
        let text = std::fs::read_to_string(&out).unwrap();
        let mut lines = text.lines();
        assert!(lines.next().unwrap().ends_with(",restarted"));
        let mut flagged = 0;
        let mut ready_after = 0;
        for (i, l) in lines.enumerate() {
            let f: Vec<&str> = l.split(',').collect();
            if f[7] == "1" {
                flagged += 1;
            }
            // No NaN in any estimate, before or after the bad sample.
            assert!(
                !f[3].contains("NaN") && !f[4].contains("NaN") && !f[6].contains("NaN"),
                "{l}"
            );
            if i > 4500 && f[5] == "1" {
                ready_after += 1;
            }
        }
        assert_eq!(flagged, 3, "{est}: the bad row and the two restarts");
        assert!(ready_after > 1000, "{est}: estimates resume after the gap");
    }
    let o = run(&[
        "identify",
        "--input",
        p,
        "--on-bad-sample",
        "restart",
        "--max-gap",
        "0.01",
        "--json",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!((v["A"].as_f64().unwrap() / 61.14 - 1.0).abs() < 0.02, "{v}");
}

#[test]
fn outputs_never_replace_the_input() {
    let dir = tempfile::tempdir().unwrap();
    let inp = dir.path().join("log.csv");
    let content = csv_log(300);
    std::fs::write(&inp, &content).unwrap();
    let p = inp.to_str().unwrap();
    let alias: PathBuf = Path::new(dir.path()).join(".").join("log.csv");
    for out in [p, alias.to_str().unwrap()] {
        let o = run(&[
            "estimate", "--input", p, "--a", "1", "--b", "1", "--output", out,
        ]);
        assert!(
            !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("is the input file")
        );
        let o = run(&[
            "estimate", "--input", p, "--a", "1", "--b", "1", "--plot", out,
        ]);
        assert!(!o.status.success());
    }
    assert_eq!(std::fs::read_to_string(&inp).unwrap(), content);
    // An unwritable output: error, and nothing left behind.
    let o = run(&[
        "estimate",
        "--input",
        p,
        "--a",
        "1",
        "--b",
        "1",
        "--output",
        "/proc/algobs/out.csv",
    ]);
    assert!(!o.status.success() && !String::from_utf8_lossy(&o.stderr).contains("panicked"));
}

#[test]
fn bench_sizes_beyond_the_limit_are_refused_before_allocating() {
    // 2^32 samples would need hundreds of GB, usize::MAX overflows any size: a refusal
    // naming --samples and the limit, exit code 1, never a signal (an abort) or a panic.
    for n in ["10000001", "4294967296", "18446744073709551615"] {
        let start = std::time::Instant::now();
        let o = run(&["bench", "--samples", n]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{n}: {:?}: {err}", o.status);
        assert!(
            err.contains(&format!("--samples {n}"))
                && err.contains("at most 10000000")
                && err.contains("64 bytes a sample")
                && err.contains("640 MB at the limit")
                && !err.contains("panicked"),
            "{n}: {err}"
        );
        assert!(o.stdout.is_empty(), "{n}");
        assert!(start.elapsed().as_secs() < 10, "{n}: refused late");
    }
}
