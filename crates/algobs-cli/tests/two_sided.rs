//! `estimate --two-sided` and `--std` end to end: the centred estimate on a noisy simulated
//! log (ode5 with 20 sub-steps, independent of the estimate's sampled model) against the
//! causal one, an estimate at every row, the `velocity_std` column against the measured error,
//! and the errors that name the missing option. Run with `--nocapture` to see the numbers.

mod common;

use common::*;

/// The motor of `common` at 1 kHz for 3 s with white position noise `sigma` (Box-Muller on
/// SplitMix64): the truth and the CSV.
fn noisy(sigma: f64) -> (Vec<[f64; 4]>, String) {
    let truth = simulate(&uniform(1000.0, 3.0), 0.0);
    let mut rng = Rng(7);
    let text = csv(truth.iter().map(|r| {
        let n = sigma
            * (-2.0 * (1.0 - rng.next()).ln()).sqrt()
            * (2.0 * std::f64::consts::PI * rng.next()).cos();
        format!("{},{},{}", r[0], r[1] + n, r[2])
    }));
    (truth, text)
}

fn column(out: &std::process::Output, name: &str) -> Vec<String> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let i = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("{name}"));
    fields(&text).iter().map(|f| f[i].clone()).collect()
}

#[test]
fn two_sided_beats_causal_and_its_std_is_honest() {
    let sigma = 1e-3;
    let (truth, text) = noisy(sigma);
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "noisy.csv", &text);
    let causal = velocity_rms(&estimate(&path, &["--window", "0.1"]), &truth, 1.0, 0.3);
    let out = estimate(&path, &["--window", "0.1", "--two-sided", "--std"]);
    let two = velocity_rms(&out, &truth, 1.0, 0.3);
    // Every row has an estimate, the first and the last included.
    assert!(column(&out, "ready").iter().all(|r| r == "1"));
    let std: Vec<f64> = column(&out, "velocity_std")
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    let mean_var = std.iter().skip(300).map(|s| s * s).sum::<f64>() / (std.len() - 300) as f64;
    eprintln!(
        "noise {sigma}, window 0.1 s: velocity RMS two-sided {two:.3e}, causal {causal:.3e}; the std column's RMS {:.3e}",
        mean_var.sqrt()
    );
    assert!(two < 0.55 * causal, "{two} vs {causal}");
    assert!(
        (mean_var.sqrt() / two - 1.0).abs() < 0.15,
        "{} vs {two}",
        mean_var.sqrt()
    );
    // With --noise the column is the bound for that noise (the residual-based one is close).
    let given = estimate(
        &path,
        &["--window", "0.1", "--two-sided", "--std", "--noise", "1e-3"],
    );
    let g: Vec<f64> = column(&given, "velocity_std")
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    assert!(
        (g[1500] / std[1500] - 1.0).abs() < 0.1,
        "{} {}",
        g[1500],
        std[1500]
    );
}

#[test]
fn causal_std_needs_the_noise_and_two_sided_what_it_runs_on() {
    let (truth, text) = noisy(1e-3);
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "noisy.csv", &text);
    let out = estimate(&path, &["--window", "0.1", "--std"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--noise SIGMA") && err.contains("--two-sided"),
        "{err}"
    );
    // The causal column with --noise: the causal window's bound, about its measured error.
    let out = estimate(&path, &["--window", "0.1", "--std", "--noise", "1e-3"]);
    let causal = velocity_rms(&out, &truth, 1.0, 0.3);
    let std: Vec<f64> = column(&out, "velocity_std")
        .iter()
        .skip(300)
        .map(|s| s.parse().unwrap())
        .collect();
    let rms = (std.iter().map(|s| s * s).sum::<f64>() / std.len() as f64).sqrt();
    eprintln!("causal: velocity RMS {causal:.3e}, the std column's RMS {rms:.3e}");
    assert!((rms / causal - 1.0).abs() < 0.15, "{rms} vs {causal}");
    for extra in [
        &["--two-sided", "--window", "inf"][..],
        &["--two-sided", "--estimator", "algebraic"][..],
        &["--two-sided", "--precision", "f32"][..],
        &["--two-sided", "--detect-steps"][..],
    ] {
        let out = estimate(&path, extra);
        assert!(!out.status.success(), "{extra:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("--two-sided runs") || err.contains("runs only"),
            "{extra:?}: {err}"
        );
        assert!(!err.contains("singular"), "{extra:?}: {err}");
    }
}

#[test]
fn stream_two_sided_is_estimate_two_sided_byte_for_byte() {
    // A noisy log with +-20 % jitter; with and without the switch model (--mu: a cascade of
    // three passes), --std from the residuals and from --noise; then a gap and a NaN under
    // --on-bad-sample restart (each ends a segment in both commands).
    let mut rng = Rng(3);
    let mut t = vec![0.0];
    while *t.last().unwrap() < 3.0 {
        let last = *t.last().unwrap();
        t.push(last + 1e-3 * (1.0 + 0.4 * (rng.next() - 0.5)));
    }
    let truth = simulate(&t, 0.0);
    let noisy = |rows: &[[f64; 4]]| {
        let mut rng = Rng(5);
        csv(rows.iter().map(|r| {
            let n = 1e-3 * (rng.next() - 0.5) * 3.4;
            format!("{},{},{}", r[0], r[1] + n, r[2])
        }))
    };
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "jitter.csv", &noisy(&truth));
    for extra in [
        &["--window", "0.2", "--two-sided"][..],
        &["--window", "0.2", "--two-sided", "--std"][..],
        &["--window", "0.2", "--two-sided", "--mu", "2", "--std"][..],
        &["--window", "0.2", "--two-sided", "--std", "--noise", "1e-3"][..],
        &["--window", "0.1", "--std", "--noise", "1e-3"][..],
    ] {
        let out = stream_equals_estimate(&p, extra);
        if extra.contains(&"--two-sided") {
            let not: Vec<usize> = fields(&out)
                .iter()
                .enumerate()
                .filter(|(_, f)| f[5] != "1")
                .map(|(k, _)| k)
                .collect();
            assert!(not.is_empty(), "{extra:?}: {not:?}");
        }
    }
    // Under restart: a bad first row; a 0.1 s gap (beyond the default --max-gap, a quarter
    // window); a NaN; and two NaNs 3 rows apart (a segment of 2 rows, too short for any
    // estimate). Each ends a segment in both commands.
    let mut text = noisy(
        &truth
            .iter()
            .enumerate()
            .filter(|(k, _)| !(1500..1600).contains(k))
            .map(|(_, r)| *r)
            .collect::<Vec<_>>(),
    );
    for k in [0, 800, 1200, 1203] {
        let row = &truth[k];
        let at = text.find(&format!("\n{},", row[0])).unwrap() + 1;
        let end = at + text[at..].find('\n').unwrap();
        text.replace_range(at..end, &format!("{},NaN,{}", row[0], row[2]));
    }
    let p = write(dir.path(), "gap_nan.csv", &text);
    let args = [
        "--window",
        "0.2",
        "--two-sided",
        "--mu",
        "2",
        "--std",
        "--on-bad-sample",
        "restart",
    ];
    let out = stream_equals_estimate(&p, &args);
    let rows = fields(&out);
    let missing: Vec<usize> = (0..rows.len()).filter(|&k| rows[k][5] != "1").collect();
    assert_eq!(
        missing,
        vec![0, 800, 1200, 1201, 1202, 1203],
        "the NaN rows and the two rows between two of them"
    );
    let restarted: Vec<usize> = (0..rows.len()).filter(|&k| rows[k][7] == "1").collect();
    assert!(
        restarted.contains(&1500),
        "the row after the gap: {restarted:?}"
    );
    // A window between the log's span and twice it (3 s of log, 4 s).
    let p = write(dir.path(), "jitter.csv", &noisy(&truth));
    stream_equals_estimate(&p, &["--window", "4", "--two-sided", "--mu", "2"]);
    eprintln!("stream --two-sided = estimate --two-sided byte for byte (jitter, --mu, --std; under restart a bad first row, a gap, NaNs, a 2-row segment; a 4 s window on 3 s)");
}

#[test]
fn a_two_sided_window_may_be_up_to_twice_the_log() {
    // 3 s of log: a centred window of 6 s still has half of it inside the log at every row
    // (each row's window then covers the whole log); the causal window may not pass 3 s.
    let (_, text) = noisy(1e-3);
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "noisy.csv", &text);
    let out = estimate(&path, &["--window", "6", "--two-sided"]);
    assert!(column(&out, "ready").iter().all(|r| r == "1"));
    let out = estimate(&path, &["--window", "6.5", "--two-sided"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("twice the log") && err.contains("--window <= 6"),
        "{err}"
    );
    let out = estimate(&path, &["--window", "4"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("longer than the log"),
        "{err}"
    );
}
