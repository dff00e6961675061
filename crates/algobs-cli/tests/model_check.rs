//! A model that the log contradicts is said, in `estimate` and `stream`: the position in
//! degrees against a model per radian, a flipped input, an input on another scale; a log that
//! the model fits gives no word.

mod common;
use common::*;

fn log_with(dir: &Path, name: &str, f: impl Fn([f64; 4]) -> [f64; 4]) -> PathBuf {
    let mut rng = Rng(3);
    let rows: Vec<[f64; 4]> = simulate(&uniform(1000.0, 5.0), 0.0)
        .into_iter()
        .map(|r| {
            let g = (-2.0 * rng.next().max(1e-300).ln()).sqrt() * (2.0 * PI * rng.next()).cos();
            f([r[0], r[1] + 1e-3 * g, r[2], r[3]])
        })
        .collect();
    let text = csv(rows
        .iter()
        .map(|r| format!("{:?},{:?},{:?}", r[0], r[1], r[2])));
    write(dir, name, &text)
}

/// estimate's and stream's warnings about the model (the same for both).
fn model_words(p: &Path) -> String {
    let e = estimate(p, &[]);
    assert!(e.status.success());
    let s = run_stdin(
        &["stream", "--a", "61.14", "--b", "15.14"],
        &std::fs::read(p).unwrap(),
    );
    assert!(s.status.success());
    let pick = |o: &Output| -> Vec<String> {
        String::from_utf8_lossy(&o.stderr)
            .lines()
            .filter(|l| l.contains("does not fit the model"))
            .map(|l| l.split(": the ").next().unwrap_or(l).to_string())
            .collect()
    };
    assert_eq!(pick(&e), pick(&s));
    String::from_utf8_lossy(&e.stderr).into_owned()
}

#[test]
fn a_log_that_contradicts_the_model_is_said() {
    let dir = tempfile::tempdir().unwrap();
    let deg = 180.0 / PI;
    let words = model_words(&log_with(dir.path(), "deg.csv", |r| {
        [r[0], r[1] * deg, r[2], r[3]]
    }));
    assert!(
        words.contains("degrees") && words.contains("--position-scale 0.017453292519943295"),
        "{words}"
    );
    let words = model_words(&log_with(dir.path(), "flip.csv", |r| {
        [r[0], r[1], -r[2], r[3]]
    }));
    assert!(words.contains("--input-scale -1"), "{words}");
    let words = model_words(&log_with(dir.path(), "amps.csv", |r| {
        [r[0], r[1], 0.2 * r[2], r[3]]
    }));
    assert!(
        words.contains("--input-scale") && words.contains("--identify"),
        "{words}"
    );
}

#[test]
fn a_log_the_model_fits_gives_no_word() {
    let dir = tempfile::tempdir().unwrap();
    let p = log_with(dir.path(), "fits.csv", |r| r);
    let words = model_words(&p);
    assert!(!words.contains("does not fit"), "{words}");
    // Nor with the friction switch, the held input, a two-sided estimate.
    for extra in [
        &["--mu", "0.5"][..],
        &["--input-model", "hold"][..],
        &["--two-sided"][..],
    ] {
        let o = estimate(&p, extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            o.status.success() && !err.contains("does not fit"),
            "{extra:?}: {err}"
        );
    }
}
