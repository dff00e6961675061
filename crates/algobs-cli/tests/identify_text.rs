//! `identify`'s text output: units, the per-direction model, the fit quality; the JSON carries
//! the same (new keys beside the old ones).

mod common;
use common::*;

#[test]
fn text_and_json_carry_units_fit_quality_and_directions() {
    let dir = tempfile::tempdir().unwrap();
    let rows = simulate(&uniform(1000.0, 6.0), 0.0);
    let log = write(dir.path(), "log.csv", &exact_csv(&rows));
    let log = log.to_str().unwrap();
    let o = run(&["identify", "--input", log]);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for needle in ["rad/(V s^2)", "1/s", "relative residual", "Units:"] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    assert!(text.lines().all(|l| l == l.trim_end()), "{text}");
    let o = run(&["identify", "--input", log, "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rel = j["relative_residual"].as_f64().unwrap();
    assert!((0.0..0.1).contains(&rel), "noiseless fit: {rel}");
    assert_eq!(j["units"]["B"], "1/s");
    for old in [
        "A",
        "B",
        "std",
        "residual_rms",
        "windows",
        "direction_fractions",
    ] {
        assert!(j.get(old).is_some(), "{old}");
    }
}

#[test]
fn a_motor_that_turns_both_ways_prints_its_per_direction_model() {
    let Some(emps) = emps_or_skip("a_motor_that_turns_both_ways_prints_its_per_direction_model")
    else {
        return;
    };
    let args = [
        &["identify", "--input", emps.to_str().unwrap()][..],
        &EMPS_COLS,
    ]
    .concat();
    let o = run(&args);
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(
        text.contains("Per direction") && text.contains("coulomb-"),
        "{text}"
    );
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("B+"))
        .unwrap();
    assert!(line.ends_with("1/s"), "{line}");
}
