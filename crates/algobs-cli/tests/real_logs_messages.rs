//! Real logs end to end, the messages: warnings that name the option, the hints of every
//! message against each subcommand's `--help`, the window check, a rig without a time column,
//! a long first interval, and identify on the same preprocessing as estimate. The logs are
//! those of `real_logs.rs` (`common`).

mod common;

use common::*;

/// The count in "N of M rows have no estimate".
fn missing_count(stderr: &str) -> Option<(usize, usize)> {
    let at = stderr.find(" rows have no estimate")?;
    let head = &stderr[..at];
    let line = head.rsplit('\n').next()?;
    let words: Vec<&str> = line.split_whitespace().collect();
    let n = words.len();
    Some((words[n - 3].parse().ok()?, words[n - 1].parse().ok()?))
}

/// (e) Warnings: integer positions without a scale, time in milliseconds, rows without an
/// estimate counted.
#[test]
fn warnings_name_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let (truth, c) = counts(2.0, 0.0);
    let p = write(
        dir.path(),
        "counts.csv",
        &csv(truth
            .iter()
            .zip(&c)
            .map(|(r, n)| format!("{},{n},{}", r[0], r[2]))),
    );
    let o = estimate(&p, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    eprintln!(
        "(e) counts without a scale: {}",
        err.lines().next().unwrap_or("")
    );
    assert!(
        o.status.success() && err.contains("--position-scale"),
        "{err}"
    );
    let o = estimate(&p, &["--position-scale", COUNT]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("integers"));
    // Time in milliseconds.
    let ms = csv(truth
        .iter()
        .map(|r| format!("{},{},{}", r[0] * 1e3, r[1], r[2])));
    let p = write(dir.path(), "ms.csv", &ms);
    let o = estimate(&p, &["--estimator", "algebraic"]);
    let err = String::from_utf8_lossy(&o.stderr);
    eprintln!(
        "(e) milliseconds, --estimator algebraic: {}",
        err.lines().next().unwrap_or("")
    );
    assert!(
        err.contains("milliseconds") && err.contains("--time-scale 1e-3"),
        "{err}"
    );
    let o = estimate(&p, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    eprintln!("(e) milliseconds, finite memory: {}", err.trim());
    assert!(
        !o.status.success() && err.contains("--time-scale 1e-3"),
        "{err}"
    );
    let o = estimate(&p, &["--time-scale", "1e-3"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success() && !err.contains("milliseconds"), "{err}");
    // Rows without an estimate: counted, and the count is right.
    for (name, extra) in [
        ("plain", vec![]),
        (
            "restart",
            vec!["--on-bad-sample", "restart", "--max-gap", "0.004"],
        ),
    ] {
        let mut times = uniform(1000.0, 2.0);
        times.retain(|t| !(0.9..0.905).contains(t));
        let rows = simulate(&times, 0.0);
        let p = write(dir.path(), "g.csv", &exact_csv(&rows));
        let o = estimate(&p, &extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{err}");
        let empty = fields(&String::from_utf8_lossy(&o.stdout))
            .iter()
            .filter(|f| f[5] == "0")
            .count();
        let line = err
            .lines()
            .find(|l| l.contains("no estimate"))
            .unwrap_or("");
        eprintln!("(e) {name}: {line}");
        if name == "plain" {
            // (The start-up alone: expected, no word.)
            assert!(line.is_empty(), "{err}");
            assert!(empty > 0 && empty < 150);
        } else {
            assert_eq!(missing_count(&err), Some((empty, rows.len())), "{err}");
        }
    }
}

/// Every `--flag` in a text.
fn flags(text: &str) -> Vec<String> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i + 2 < b.len() {
        if b[i] == b'-'
            && b[i + 1] == b'-'
            && b[i + 2].is_ascii_lowercase()
            && (i == 0 || !b[i - 1].is_ascii_alphanumeric() && b[i - 1] != b'-')
        {
            let mut j = i + 2;
            while j < b.len()
                && (b[j].is_ascii_lowercase() || b[j].is_ascii_digit() || b[j] == b'-')
            {
                j += 1;
            }
            out.push(text[i..j].trim_end_matches('-').to_string());
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// (f) Every hint in an error or a warning names an option of the subcommand that printed it.
#[test]
fn hints_name_options_the_command_accepts() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let truth = simulate(&uniform(1000.0, 6.0), 0.0);
    let good = write(d, "good.csv", &exact_csv(&truth));
    let short = write(d, "short.csv", &exact_csv(&truth[..300]));
    let mut gap_rows = truth.clone();
    gap_rows.drain(3000..3100);
    let gap = write(d, "gap.csv", &exact_csv(&gap_rows));
    let mut nan = exact_csv(&truth);
    nan = nan.replacen(
        &format!("{},{},", truth[2000][0], truth[2000][1]),
        &format!("{},NaN,", truth[2000][0]),
        1,
    );
    let nan = write(d, "nan.csv", &nan);
    let (ct, c) = counts(6.0, 65000.0 * 2.0 * PI / 4096.0);
    let wrapped = write(
        d,
        "wrapped.csv",
        &csv(ct
            .iter()
            .zip(&c)
            .map(|(r, n)| format!("{},{},{}", r[0], n.rem_euclid(65536), r[2]))),
    );
    let integers = write(
        d,
        "integers.csv",
        &csv(ct
            .iter()
            .zip(&c)
            .map(|(r, n)| format!("{},{n},{}", r[0], r[2]))),
    );
    let ms = write(
        d,
        "ms.csv",
        &csv(truth
            .iter()
            .map(|r| format!("{},{},{}", r[0] * 1e3, r[1], r[2]))),
    );
    // Dialects: a delimiter that the header leaves open, a time column named otherwise.
    let ambiguous = write(d, "ambiguous.csv", "t;position,input\n0;1,2\n0.001;1,2\n");
    let misnamed = write(
        d,
        "misnamed.csv",
        &exact_csv(&truth).replacen("t,", "time_s,", 1),
    );
    let s = |p: &PathBuf| p.to_str().unwrap().to_string();
    let model = ["--a", "61.14", "--b", "15.14"].map(String::from).to_vec();
    let mut cases: Vec<(&str, Vec<String>, Option<PathBuf>)> = Vec::new();
    let logs = [
        &good, &short, &gap, &nan, &wrapped, &integers, &ms, &ambiguous, &misnamed,
    ];
    let variants: Vec<Vec<&str>> = vec![
        vec![],
        vec!["--on-bad-sample", "restart"],
        vec!["--estimator", "algebraic"],
        vec!["--window", "inf"],
        vec!["--window", "0.002"],
        vec!["--window", "100"],
        vec!["--time-scale", "0"],
        vec!["--position-scale", "0"],
        vec!["--input-scale", "nan"],
        vec!["--wrap", "-1"],
        vec!["--max-gap", "0"],
        vec!["--max-gap", "0.0015", "--on-bad-sample", "restart"],
        vec!["--startup", "-1", "--estimator", "algebraic"],
        vec!["--mu", "-1"],
    ];
    for log in logs {
        for v in &variants {
            let v: Vec<String> = v.iter().map(|x| x.to_string()).collect();
            let mut a = vec!["--input".to_string(), s(log)];
            a.extend(model.clone());
            a.extend(v.clone());
            cases.push(("estimate", a, None));
            let mut a = model.clone();
            a.extend(v.clone());
            cases.push(("stream", a, Some(log.to_path_buf())));
        }
        for v in [
            vec![],
            vec!["--on-bad-sample", "restart"],
            vec!["--mf-window", "100"],
            vec!["--max-gap", "0.0015"],
            vec!["--time-scale", "-1"],
        ] {
            let mut a = vec!["--input".to_string(), s(log)];
            a.extend(v.iter().map(|x| x.to_string()));
            cases.push(("identify", a, None));
        }
        let a = vec!["--input".to_string(), s(log), "--identify".into()];
        cases.push(("estimate", a, None));
    }
    let a = vec!["--input".to_string(), s(&good)];
    cases.push(("estimate", a, None));
    let mut help = std::collections::HashMap::new();
    let mut seen = std::collections::BTreeSet::new();
    for (cmd, args, stdin) in &cases {
        let text = help
            .entry(*cmd)
            .or_insert_with(|| String::from_utf8(run(&[cmd, "--help"]).stdout).unwrap());
        let mut full = vec![cmd.to_string()];
        full.extend(args.clone());
        let full: Vec<&str> = full.iter().map(String::as_str).collect();
        let o = match stdin {
            Some(p) => run_stdin(&full, &std::fs::read(p).unwrap()),
            None => run(&full),
        };
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{full:?}: {err}");
        for f in flags(&err) {
            // An option of the subcommand: a line of --help that starts with it.
            let listed = text.lines().any(|l| {
                let l = l.trim_start();
                l == f
                    || l.starts_with(&format!("{f} "))
                    || l.starts_with('-') && l.contains(&format!(", {f}"))
            });
            assert!(
                listed,
                "{cmd} prints {f}, which its --help does not list: {err}"
            );
            seen.insert(format!("{cmd} {f}"));
        }
    }
    eprintln!("(f) hints checked against --help: {seen:?}");
    for must in [
        "estimate --wrap",
        "estimate --max-gap",
        "estimate --on-bad-sample",
        "estimate --time-scale",
        "estimate --position-scale",
        "estimate --window",
        "identify --wrap",
        "identify --mf-window",
        "stream --wrap",
        "stream --max-gap",
        "stream --time-scale",
        "estimate --delimiter",
        "estimate --time-col",
        "identify --delimiter",
        "identify --time-col",
        "stream --delimiter",
        "stream --time-col",
    ] {
        assert!(seen.contains(must), "no message hinted {must}");
    }
}

/// The window check names the option, the value and what it needs.
#[test]
fn the_window_check_says_what_it_needs() {
    let dir = tempfile::tempdir().unwrap();
    let truth = simulate(&uniform(20.0, 5.0), 0.0);
    let p = write(dir.path(), "slow.csv", &exact_csv(&truth));
    let o = estimate(&p, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    eprintln!("window check: {}", err.trim());
    assert!(
        !o.status.success()
            && err.trim().ends_with(
                "--window 0.1 s holds 3 sample(s) at this log's step 0.05 s; it needs at least 4: use --window >= 0.15"
            ),
        "{err}"
    );
    assert!(estimate(&p, &["--window", "0.15"]).status.success());
}

/// `stream --step` for a rig that does not send time: row k is at k * step.
#[test]
fn stream_without_a_time_column_uses_the_step() {
    let dir = tempfile::tempdir().unwrap();
    let times: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-3).collect();
    let truth = simulate(&times, 0.0);
    let p = write(dir.path(), "timed.csv", &exact_csv(&truth));
    let untimed = {
        let mut s = String::from("position,input\n");
        for r in &truth {
            s += &format!("{},{}\n", r[1], r[2]);
        }
        s
    };
    let st = run_stdin(
        &["stream", "--a", "61.14", "--b", "15.14", "--step", "0.001"],
        untimed.as_bytes(),
    );
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let est = estimate(&p, &[]);
    let (a, b) = (
        fields(&String::from_utf8_lossy(&st.stdout)),
        fields(&String::from_utf8_lossy(&est.stdout)),
    );
    assert_eq!(a.len(), b.len());
    let mut worst = 0f64;
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x[0].parse::<f64>().unwrap(), y[0].parse::<f64>().unwrap());
        assert_eq!(x[5], y[5]);
        if x[5] == "1" {
            worst = worst.max((x[3].parse::<f64>().unwrap() - y[3].parse::<f64>().unwrap()).abs());
        }
    }
    eprintln!("stream --step without a time column: velocity within {worst:.1e} of estimate's");
    assert!(worst < 1e-9, "{worst}");
    // Without --step, the missing time column is an error.
    let o = run_stdin(
        &["stream", "--a", "61.14", "--b", "15.14"],
        untimed.as_bytes(),
    );
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("'t'"));
}

/// A first interval unlike the others (a logger's start-up delay, 3 steps long): the nominal
/// step it gives only sizes the buffers; the estimates stay exact, in estimate and stream.
#[test]
fn a_long_first_interval_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let mut times = vec![0.0];
    times.extend((0..3000).map(|k| 0.003 + k as f64 * 1e-3));
    let truth = simulate(&times, 0.0);
    let p = write(dir.path(), "first.csv", &exact_csv(&truth));
    let out = stream_equals_estimate(&p, &[]);
    let o = estimate(&p, &[]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), out);
    let (err, n) = max_velocity_error(&o, &truth, 0.11);
    eprintln!("first interval 3 steps long: max velocity error {err:.3e} rad/s over {n} rows");
    assert!(err <= 1e-5, "{err}");
}

/// `identify` runs the same preprocessing: a 16-bit counter in counts with the time in
/// milliseconds gives the model in rad and s, as the unwrapped log in rad and s does.
#[test]
fn identify_uses_the_same_preprocessing() {
    let dir = tempfile::tempdir().unwrap();
    let theta0 = 65000.0 * 2.0 * PI / 4096.0;
    let (truth, c) = counts(30.0, theta0);
    let raw = csv(truth
        .iter()
        .zip(&c)
        .map(|(r, n)| format!("{},{},{}", r[0] * 1e3, n.rem_euclid(65536), r[2])));
    let plain = csv(truth
        .iter()
        .zip(&c)
        .map(|(r, n)| format!("{},{},{}", r[0], *n as f64 * 2.0 * PI / 4096.0, r[2])));
    let raw = write(dir.path(), "raw.csv", &raw);
    let plain = write(dir.path(), "plain.csv", &plain);
    let json = |p: &Path, extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["identify", "--input", p.to_str().unwrap(), "--json"];
        args.extend_from_slice(extra);
        let o = run(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let a = json(
        &raw,
        &[
            "--wrap",
            "65536",
            "--position-scale",
            COUNT,
            "--time-scale",
            "1e-3",
        ],
    );
    let b = json(&plain, &[]);
    let (aa, ab) = (a["A"].as_f64().unwrap(), a["B"].as_f64().unwrap());
    let (ba, bb) = (b["A"].as_f64().unwrap(), b["B"].as_f64().unwrap());
    eprintln!("identify on a 16-bit counter in ms: A = {aa:.4}, B = {ab:.4}; on the same in rad and s: A = {ba:.4}, B = {bb:.4} (true 61.14, 15.14)");
    assert!((aa / ba - 1.0).abs() < 1e-6 && (ab / bb - 1.0).abs() < 1e-6);
    assert!((aa / A - 1.0).abs() < 0.02 && (ab / B - 1.0).abs() < 0.02);
}
