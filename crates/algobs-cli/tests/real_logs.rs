//! Real logs end to end: rounded and epoch time stamps, encoder counts, wrapping counters,
//! jitter, dropped samples and gaps (stream equals estimate), warnings, and the hints of every
//! message against each subcommand's `--help`.
//!
//! The logs come from an integrator independent of the observer: `ode5` (Dormand-Prince) with
//! 20 sub-steps per sample interval of the paper's motor `theta'' + B theta' = A V`
//! (A = 61.14, B = 15.14, no friction), input `0.5 + 0.3 sin(2 pi 2 t)` (one way), from rest.
//! Run with `--nocapture` to see the measured numbers.

mod common;

use common::*;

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
