//! `--window auto`: the window chosen from the log, said on stderr; the causal estimate from
//! the start-up on; `--two-sided` without `--window` chooses too; `stream` refuses it with the
//! way to get a window.

mod common;
use common::*;

/// A noisy 2 s log of the paper's motor (common::simulate) and its truth.
fn noisy(dir: &Path) -> (PathBuf, Vec<[f64; 4]>) {
    let truth = simulate(&uniform(1000.0, 2.0), 0.0);
    let mut rng = Rng(11);
    let text = csv(truth.iter().map(|r| {
        let g = (-2.0 * rng.next().max(1e-300).ln()).sqrt() * (2.0 * PI * rng.next()).cos();
        format!("{:?},{:?},{:?}", r[0], r[1] + 1e-3 * g, r[2])
    }));
    (write(dir, "noisy.csv", &text), truth)
}

/// The window `auto` said it chose.
fn chosen(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr);
    let line = err
        .lines()
        .find(|l| l.starts_with("window auto: "))
        .unwrap_or_else(|| panic!("no choice said: {err}"));
    assert!(!err.contains("warning:"), "{err}");
    line.split_whitespace().nth(2).unwrap().to_string()
}

#[test]
fn auto_chooses_a_window_that_beats_the_default_and_says_it() {
    let dir = tempfile::tempdir().unwrap();
    let (p, truth) = noisy(dir.path());
    for side in [&[][..], &["--two-sided"][..]] {
        let auto = estimate(&p, &[&["--window", "auto"][..], side].concat());
        let w = chosen(&auto);
        // Every row from the start-up (0.05 s) on has an estimate, causal too.
        let from = if side.is_empty() { 0.05 } else { 0.0 };
        let got = velocity_rms(&auto, &truth, 1.0, from + 1e-9);
        let default = velocity_rms(
            &estimate(&p, &[&["--window", "0.1"][..], side].concat()),
            &truth,
            1.0,
            0.3,
        );
        let at_03 = velocity_rms(&auto, &truth, 1.0, 0.3);
        eprintln!("{side:?}: window {w} s, RMS from 0.3 s {at_03:.3e} against {default:.3e} at the default 0.1 s");
        assert!(at_03 < 0.25 * default, "{at_03} vs {default}");
        assert!(got.is_finite());
        // The window said, given back, gives the same rows.
        let mut again = vec!["--window", &w];
        if side.is_empty() {
            again.extend(["--startup", "0.05"]);
        }
        again.extend_from_slice(side);
        let fixed = estimate(&p, &again);
        assert_eq!(fixed.stdout, auto.stdout, "{side:?}");
    }
}

#[test]
fn two_sided_without_a_window_chooses_one() {
    let dir = tempfile::tempdir().unwrap();
    let (p, _) = noisy(dir.path());
    let o = estimate(&p, &["--two-sided"]);
    assert!(o.status.success());
    assert!(chosen(&o).parse::<f64>().unwrap() > 0.1);
    // With a window given, none is chosen.
    let o = estimate(&p, &["--two-sided", "--window", "0.2"]);
    assert!(!String::from_utf8_lossy(&o.stderr).contains("window auto"));
}

#[test]
fn stream_refuses_auto_with_the_way_to_a_window() {
    let dir = tempfile::tempdir().unwrap();
    let (p, _) = noisy(dir.path());
    let o = run_stdin(
        &["stream", "--a", "61.14", "--b", "15.14", "--window", "auto"],
        &std::fs::read(&p).unwrap(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("algobs estimate --window auto") && err.contains("--window SECONDS"),
        "{err}"
    );
    // And a word that is neither a number nor auto is refused by name.
    let o = estimate(&p, &["--window", "automatic"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("inf or auto"));
}
