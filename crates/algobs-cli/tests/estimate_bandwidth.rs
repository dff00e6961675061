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

#[test]
fn bandwidth_is_the_window_it_names() {
    let dir = tempfile::tempdir().unwrap();
    let input = log(dir.path());
    let input = input.to_str().unwrap();
    let base = ["estimate", "--input", input, "--a", "61.14", "--b", "15.14"];
    let with = |extra: &[&str]| {
        let o = run(&[&base[..], extra].concat());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o
    };
    let o = with(&["--bandwidth", "10"]);
    let note = String::from_utf8(o.stderr).unwrap();
    let window: f64 = note
        .split("window ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("no note: {note}"))
        .parse()
        .unwrap();
    let expected = algobs_lab::response::window_for_bandwidth(15.14, 10.0).unwrap();
    assert!((window - expected).abs() < 1e-6, "{window} {expected}");
    // The note prints 6 decimals: the window rounds to the same samples at 1 kHz.
    let by_window = with(&["--window", &format!("{expected}")]);
    assert_eq!(o.stdout, by_window.stdout);
    // And differs from the default window's estimates.
    assert_ne!(o.stdout, with(&[]).stdout);
    // A higher bandwidth is a shorter window.
    let o20 = with(&["--bandwidth", "20"]);
    let w20: f64 = String::from_utf8(o20.stderr)
        .unwrap()
        .split("window ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap()
        .parse()
        .unwrap();
    assert!(w20 < 0.6 * window && w20 > 0.4 * window, "{w20} {window}");
}

#[test]
fn bandwidth_refusals() {
    let dir = tempfile::tempdir().unwrap();
    let input = log(dir.path());
    let input = input.to_str().unwrap();
    let o = run(&[
        "estimate",
        "--input",
        input,
        "--a",
        "61.14",
        "--b",
        "15.14",
        "--bandwidth",
        "10",
        "--window",
        "0.1",
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot be used with"));
    let o = run(&[
        "estimate",
        "--input",
        input,
        "--a",
        "61.14",
        "--bandwidth",
        "10",
    ]);
    assert!(!o.status.success());
    let o = run(&[
        "estimate",
        "--input",
        input,
        "--a",
        "61.14",
        "--b",
        "15.14",
        "--bandwidth",
        "0",
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--bandwidth 0"));
    let o = run(&[
        "estimate",
        "--input",
        input,
        "--a",
        "61.14",
        "--b",
        "15.14",
        "--bandwidth",
        "10",
        "--estimator",
        "algebraic",
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("finite-memory"));
}

#[test]
fn bandwidth_with_identify_uses_the_identified_b() {
    let dir = tempfile::tempdir().unwrap();
    // (Identification needs 8 windows of 0.5 s.)
    let input = log_of(dir.path(), 5000);
    let o = run(&[
        "estimate",
        "--input",
        input.to_str().unwrap(),
        "--identify",
        "--bandwidth",
        "10",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let note = String::from_utf8(o.stderr).unwrap();
    // The identified B of this exact log is 15.14 to many digits: the same window.
    let expected = algobs_lab::response::window_for_bandwidth(15.14, 10.0).unwrap();
    let window: f64 = note
        .split("window ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .unwrap_or_else(|| panic!("no note: {note}"))
        .parse()
        .unwrap();
    assert!((window - expected).abs() < 1e-4, "{note}");
}
