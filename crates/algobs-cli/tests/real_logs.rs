//! Real logs end to end: rounded and epoch time stamps, encoder counts, wrapping counters,
//! jitter, dropped samples and gaps (stream equals estimate), warnings, and the hints of every
//! message against each subcommand's `--help`.
//!
//! The logs come from an integrator independent of the observer: `ode5` (Dormand-Prince) with
//! 20 sub-steps per sample interval of the paper's motor `theta'' + B theta' = A V`
//! (A = 61.14, B = 15.14, no friction), input `0.5 + 0.3 sin(2 pi 2 t)` (one way), from rest.
//! Run with `--nocapture` to see the measured numbers.

use algobs_lab::ode::dormand_prince_step;
use std::f64::consts::PI;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const A: f64 = 61.14;
const B: f64 = 15.14;
/// 2 pi / 4096: radians per count of a 4096-count encoder.
const COUNT: &str = "0.0015339807878856412";

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_algobs"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run algobs")
}

fn run_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run algobs");
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    out
}

fn input(t: f64) -> f64 {
    0.5 + 0.3 * (2.0 * PI * 2.0 * t).sin()
}

/// The motor at the given times (from rest at `times[0]`, position `theta0`): rows of
/// `(t, theta, input, velocity)`.
fn simulate(times: &[f64], theta0: f64) -> Vec<[f64; 4]> {
    let mut f = |t: f64, x: &[f64; 2]| [x[1], A * input(t) - B * x[1]];
    let mut x = [theta0, 0.0];
    let mut rows = Vec::with_capacity(times.len());
    for (k, &t) in times.iter().enumerate() {
        if k > 0 {
            let t0 = times[k - 1];
            let h = (t - t0) / 20.0;
            for j in 0..20 {
                x = dormand_prince_step(&mut f, t0 + j as f64 * h, &x, h);
            }
        }
        rows.push([t, x[0], input(t), x[1]]);
    }
    rows
}

fn uniform(rate: f64, duration: f64) -> Vec<f64> {
    let n = (duration * rate).round() as usize;
    (0..=n).map(|k| k as f64 / rate).collect()
}

/// A small deterministic generator (SplitMix64) for jitter and drops.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn csv(rows: impl IntoIterator<Item = String>) -> String {
    let mut s = String::from("t,position,input\n");
    for r in rows {
        s += &r;
        s.push('\n');
    }
    s
}

/// Plain `{}` rows.
fn exact_csv(rows: &[[f64; 4]]) -> String {
    csv(rows.iter().map(|r| format!("{},{},{}", r[0], r[1], r[2])))
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// One parsed output row: the fields as text.
fn fields(out: &str) -> Vec<Vec<String>> {
    out.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn estimate(p: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "estimate",
        "--input",
        p.to_str().unwrap(),
        "--a",
        "61.14",
        "--b",
        "15.14",
    ];
    args.extend_from_slice(extra);
    run(&args)
}

/// The max velocity error after `from` seconds (of the true time), and the number of rows
/// compared; every row from `from` on must have an estimate.
fn max_velocity_error(out: &Output, truth: &[[f64; 4]], from: f64) -> (f64, usize) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = fields(&String::from_utf8_lossy(&out.stdout));
    assert_eq!(rows.len(), truth.len());
    let mut worst = 0f64;
    let mut n = 0;
    let t0 = truth[0][0];
    for (f, r) in rows.iter().zip(truth) {
        if r[0] - t0 < from {
            continue;
        }
        assert_eq!(f[5], "1", "no estimate at t = {}", r[0]);
        worst = worst.max((f[3].parse::<f64>().unwrap() - r[3]).abs());
        n += 1;
    }
    (worst, n)
}

fn velocity_rms(out: &Output, truth: &[[f64; 4]], scale: f64, from: f64) -> f64 {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = fields(&String::from_utf8_lossy(&out.stdout));
    let (mut s, mut n) = (0.0, 0);
    for (f, r) in rows.iter().zip(truth) {
        if r[0] < from {
            continue;
        }
        assert_eq!(f[5], "1", "no estimate at t = {}", r[0]);
        let e = f[3].parse::<f64>().unwrap() - r[3] * scale;
        s += e * e;
        n += 1;
    }
    (s / n as f64).sqrt()
}

/// (a) Time printed to the microsecond at 3 kHz.
#[test]
fn time_rounded_to_the_microsecond() {
    let dir = tempfile::tempdir().unwrap();
    let truth = simulate(&uniform(3000.0, 2.0), 0.0);
    let exact = write(dir.path(), "exact.csv", &exact_csv(&truth));
    let rounded = write(
        dir.path(),
        "us.csv",
        &csv(truth
            .iter()
            .map(|r| format!("{:.6},{},{}", r[0], r[1], r[2]))),
    );
    let (reference, n) = max_velocity_error(&estimate(&exact, &[]), &truth, 0.11);
    let (err, _) = max_velocity_error(&estimate(&rounded, &[]), &truth, 0.11);
    let limit = f64::max(1e-4, 3.0 * reference);
    eprintln!("(a) 3 kHz, time to the microsecond: max velocity error {err:.3e} rad/s over {n} rows (exact times: {reference:.3e}; limit {limit:.1e})");
    assert!(err <= limit, "{err} > {limit}");
}

/// (b) Unix-epoch time stamps (t0 = 1.7e9 s) with nanosecond digits, at 1 kHz and 100 kHz.
#[test]
fn unix_epoch_time() {
    for (rate, duration) in [(1000.0, 2.0), (100_000.0, 0.5)] {
        let dir = tempfile::tempdir().unwrap();
        let step_ns = (1e9 / rate) as u64;
        let n = (duration * rate) as u64;
        let ns: Vec<u64> = (0..=n).map(|k| k * step_ns).collect();
        let times: Vec<f64> = ns.iter().map(|&x| x as f64 * 1e-9).collect();
        let truth = simulate(&times, 0.0);
        let exact = write(dir.path(), "exact.csv", &exact_csv(&truth));
        let epoch = csv(truth.iter().zip(&ns).map(|(r, &x)| {
            let total = 1_700_000_000u64 * 1_000_000_000 + x;
            format!(
                "{}.{:09},{},{}",
                total / 1_000_000_000,
                total % 1_000_000_000,
                r[1],
                r[2]
            )
        }));
        let epoch = write(dir.path(), "epoch.csv", &epoch);
        let (reference, rows) = max_velocity_error(&estimate(&exact, &[]), &truth, 0.11);
        let out = estimate(&epoch, &[]);
        let (err, _) = max_velocity_error(&out, &truth, 0.11);
        let limit = f64::max(1e-4, 3.0 * reference);
        eprintln!("(b) {rate} Hz, Unix-epoch time: max velocity error {err:.3e} rad/s over {rows} rows (exact times from 0: {reference:.3e}; limit {limit:.1e})");
        assert!(err <= limit, "{rate} Hz: {err} > {limit}");
        // The echoed time is the log's value (as an f64).
        let first = fields(&String::from_utf8_lossy(&out.stdout))[0][0].clone();
        assert_eq!(first.parse::<f64>().unwrap(), 1.7e9);
    }
}

/// Encoder counts of the motor from `theta0` over `duration` s at 1 kHz.
fn counts(duration: f64, theta0: f64) -> (Vec<[f64; 4]>, Vec<i64>) {
    let truth = simulate(&uniform(1000.0, duration), theta0);
    let c = truth
        .iter()
        .map(|r| (r[1] * 4096.0 / (2.0 * PI)).round() as i64)
        .collect();
    (truth, c)
}

/// (c) Integer counts of a 4096-count encoder, and the same through a 16-bit counter.
#[test]
fn encoder_counts_and_a_wrapping_counter() {
    let dir = tempfile::tempdir().unwrap();
    // From 65000 counts, so that the 16-bit counter wraps at 536 counts and again 65536 later.
    let theta0 = 65000.0 * 2.0 * PI / 4096.0;
    let (truth, c) = counts(60.0, theta0);
    let plain = csv(truth
        .iter()
        .zip(&c)
        .map(|(r, n)| format!("{},{n},{}", r[0], r[2])));
    let wrapped = csv(truth
        .iter()
        .zip(&c)
        .map(|(r, n)| format!("{},{},{}", r[0], n.rem_euclid(65536), r[2])));
    let wraps = c
        .windows(2)
        .filter(|w| w[0] / 65536 != w[1] / 65536)
        .count();
    assert!(wraps >= 2, "{wraps} wraps");
    let plain = write(dir.path(), "counts.csv", &plain);
    let wrapped = write(dir.path(), "wrapped.csv", &wrapped);
    let out_plain = estimate(&plain, &["--position-scale", COUNT]);
    let rms = velocity_rms(&out_plain, &truth, 1.0, 0.11);
    eprintln!("(c) 4096-count encoder with --position-scale: velocity RMS {rms:.3e} rad/s after start-up (limit 0.02)");
    assert!(rms <= 0.02, "{rms}");
    let out_wrapped = estimate(&wrapped, &["--position-scale", COUNT, "--wrap", "65536"]);
    assert!(out_wrapped.status.success());
    let est = |o: &Output| -> Vec<Vec<String>> {
        fields(&String::from_utf8_lossy(&o.stdout))
            .into_iter()
            .map(|f| f[3..].to_vec())
            .collect()
    };
    let (a, b) = (est(&out_plain), est(&out_wrapped));
    assert_eq!(a.len(), b.len());
    let same = a.iter().zip(&b).filter(|(x, y)| x == y).count();
    eprintln!("(c) 16-bit counter ({wraps} wraps) with --wrap 65536: {same} of {} rows identical to the unwrapped log's estimates", a.len());
    assert_eq!(a, b, "estimates through --wrap equal the unwrapped log's");
    // Without --wrap: an error that suggests it, with the period; identify too.
    for o in [
        estimate(&wrapped, &["--position-scale", COUNT]),
        run(&["identify", "--input", wrapped.to_str().unwrap()]),
        run_stdin(
            &["stream", "--a", "61.14", "--b", "15.14"],
            &std::fs::read(&wrapped).unwrap(),
        ),
    ] {
        let err = String::from_utf8_lossy(&o.stderr);
        eprintln!("(c) without --wrap: {}", err.trim());
        assert!(!o.status.success());
        assert!(err.contains("--wrap 65536"), "{err}");
    }
}

/// Run `stream` on the file's bytes with the same options as `estimate`; both must succeed
/// and give the same bytes. Returns estimate's stdout.
fn stream_equals_estimate(p: &Path, extra: &[&str]) -> String {
    let est = estimate(p, extra);
    assert!(
        est.status.success(),
        "{}",
        String::from_utf8_lossy(&est.stderr)
    );
    let mut args = vec!["stream", "--a", "61.14", "--b", "15.14"];
    args.extend_from_slice(extra);
    let st = run_stdin(&args, &std::fs::read(p).unwrap());
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert_eq!(
        String::from_utf8(st.stdout).unwrap(),
        String::from_utf8(est.stdout.clone()).unwrap(),
        "{extra:?}"
    );
    // The same warnings too.
    assert_eq!(
        String::from_utf8_lossy(&st.stderr).replace("stdin", "LOG"),
        String::from_utf8_lossy(&est.stderr).replace(p.to_str().unwrap(), "LOG"),
    );
    String::from_utf8(est.stdout).unwrap()
}

/// (d) stream equals estimate on a jittered log, a log with dropped samples and a log with a
/// gap under `--on-bad-sample restart`.
#[test]
fn stream_equals_estimate_on_real_logs() {
    let dir = tempfile::tempdir().unwrap();
    let h = 1e-3;
    // +-20 % uniform jitter of every step.
    let mut rng = Rng(7);
    let mut t = vec![0.0];
    while *t.last().unwrap() < 3.0 {
        let last = *t.last().unwrap();
        t.push(last + h * (1.0 + 0.4 * (rng.next() - 0.5)));
    }
    let truth = simulate(&t, 0.0);
    let p = write(dir.path(), "jitter.csv", &exact_csv(&truth));
    let out = stream_equals_estimate(&p, &[]);
    let (err, n) = max_velocity_error(
        &Output {
            status: estimate(&p, &[]).status,
            stdout: out.into_bytes(),
            stderr: vec![],
        },
        &truth,
        0.11,
    );
    eprintln!("(d) +-20 % jitter: stream = estimate byte for byte; max velocity error {err:.3e} rad/s over {n} rows");
    // 5 % of the samples dropped.
    let all = simulate(&uniform(1000.0, 3.0), 0.0);
    let mut rng = Rng(11);
    let kept: Vec<[f64; 4]> = all
        .iter()
        .enumerate()
        .filter(|(k, _)| *k == 0 || rng.next() >= 0.05)
        .map(|(_, r)| *r)
        .collect();
    let p = write(dir.path(), "dropped.csv", &exact_csv(&kept));
    let out = stream_equals_estimate(&p, &[]);
    let ready = fields(&out).iter().filter(|f| f[5] == "1").count();
    eprintln!(
        "(d) 5 % dropped ({} of {} rows kept): stream = estimate byte for byte; {ready} rows with an estimate",
        kept.len(),
        all.len()
    );
    // One gap of 50 ms (beyond the default --max-gap, window/4 = 25 ms) under restart.
    let gapped: Vec<[f64; 4]> = all
        .iter()
        .enumerate()
        .filter(|(k, _)| !(1500..1550).contains(k))
        .map(|(_, r)| *r)
        .collect();
    let p = write(dir.path(), "gap.csv", &exact_csv(&gapped));
    let o = estimate(&p, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("line 1502") && err.contains("--max-gap"),
        "{err}"
    );
    let out = stream_equals_estimate(&p, &["--on-bad-sample", "restart"]);
    assert!(out.starts_with("t,position,input,velocity,acceleration,ready,disturbance,restarted\n"));
    let flagged: Vec<usize> = fields(&out)
        .iter()
        .enumerate()
        .filter(|(_, f)| f[7] == "1")
        .map(|(k, _)| k)
        .collect();
    assert_eq!(flagged, vec![1500]);
    eprintln!("(d) gap of 50 ms under --on-bad-sample restart: stream = estimate byte for byte, the row after the gap flagged");
    // And a NaN under restart, in both.
    let mut text = exact_csv(&all[..2000]);
    text = text.replacen(
        &format!("{},{},", all[1000][0], all[1000][1]),
        &format!("{},NaN,", all[1000][0]),
        1,
    );
    let p = write(dir.path(), "nan.csv", &text);
    let out = stream_equals_estimate(&p, &["--on-bad-sample", "restart"]);
    let flagged = fields(&out).iter().filter(|f| f[7] == "1").count();
    assert_eq!(flagged, 2, "the NaN row and the restart after it");
}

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
        assert_eq!(missing_count(&err), Some((empty, rows.len())), "{err}");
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
    let s = |p: &PathBuf| p.to_str().unwrap().to_string();
    let model = ["--a", "61.14", "--b", "15.14"].map(String::from).to_vec();
    let mut cases: Vec<(&str, Vec<String>, Option<PathBuf>)> = Vec::new();
    let logs = [&good, &short, &gap, &nan, &wrapped, &integers, &ms];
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
