//! `algobs estimate --bandwidth HZ`: the window it names (the same estimates as that
//! --window), its note, and its refusals.

mod common;
use common::*;

fn log(dir: &Path) -> PathBuf {
    log_of(dir, 1500)
}

fn log_of(dir: &Path, rows: usize) -> PathBuf {
    let times: Vec<f64> = (0..rows).map(|k| k as f64 * 1e-3).collect();
    let rows = simulate(&times, 0.0);
    write(dir, "log.csv", &exact_csv(&rows))
}

/// The window the note on stderr names (`... window W s ...`).
fn noted_window(note: &str) -> f64 {
    note.split("window ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("no note: {note}"))
        .parse()
        .unwrap()
}

#[test]
fn bandwidth_is_the_window_it_names() {
    let dir = tempfile::tempdir().unwrap();
    let input = log(dir.path());
    let with = |extra: &[&str]| {
        let o = estimate(&input, extra);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o
    };
    let o = with(&["--bandwidth", "10"]);
    let window = noted_window(&String::from_utf8(o.stderr).unwrap());
    let expected = algobs_lab::response::window_for_bandwidth(15.14, 10.0).unwrap();
    assert!((window - expected).abs() < 1e-6, "{window} {expected}");
    // The note prints 6 decimals: the window rounds to the same samples at 1 kHz.
    let by_window = with(&["--window", &format!("{expected}")]);
    assert_eq!(o.stdout, by_window.stdout);
    // And differs from the default window's estimates.
    assert_ne!(o.stdout, with(&[]).stdout);
    // A higher bandwidth is a shorter window.
    let w20 = noted_window(&String::from_utf8(with(&["--bandwidth", "20"]).stderr).unwrap());
    assert!(w20 < 0.6 * window && w20 > 0.4 * window, "{w20} {window}");
}

#[test]
fn bandwidth_refusals() {
    let dir = tempfile::tempdir().unwrap();
    let input = log(dir.path());
    let input = input.to_str().unwrap();
    // `estimate` with A and `extra` fails, `needle` in its message.
    let refused = |extra: &[&str], needle: &str| {
        let o = run(&[&["estimate", "--input", input, "--a", "61.14"][..], extra].concat());
        assert!(!o.status.success(), "{extra:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(needle), "{extra:?}: {err}");
    };
    let b = ["--b", "15.14"];
    refused(
        &[&b[..], &["--bandwidth", "10", "--window", "0.1"]].concat(),
        "cannot be used with",
    );
    // Without B.
    refused(&["--bandwidth", "10"], "");
    refused(&[&b[..], &["--bandwidth", "0"]].concat(), "--bandwidth 0");
    refused(
        &[&b[..], &["--bandwidth", "10", "--estimator", "algebraic"]].concat(),
        "finite-memory",
    );
}

#[test]
fn bandwidth_with_identify_uses_the_identified_b() {
    let dir = tempfile::tempdir().unwrap();
    // (Identification needs 8 windows of 0.5 s.)
    let input = log_of(dir.path(), 5000);
    let input = input.to_str().unwrap();
    let o = run(&[
        "estimate",
        "--input",
        input,
        "--identify",
        "--bandwidth",
        "10",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let note = String::from_utf8(o.stderr).unwrap();
    // The identified B of this exact log is 15.14 to many digits: the same window.
    let expected = algobs_lab::response::window_for_bandwidth(15.14, 10.0).unwrap();
    let window = noted_window(&note);
    assert!((window - expected).abs() < 1e-4, "{note}");
}
