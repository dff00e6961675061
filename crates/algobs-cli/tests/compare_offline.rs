//! `algobs compare --scenario offline` end to end: the table on stdout and in its files, every
//! estimator on every log, the figure, and what it shows (run with `--nocapture` to see the
//! table): the two-sided estimate at the window it picks without the truth is the smoother's
//! equal where the friction is a constant (one direction), and far ahead of it at reversals,
//! where algobs has the switch model and the smoother's random-walk disturbance does not.

mod common;
use common::*;

#[test]
fn offline_scenario_writes_its_table() {
    let (_dir, out, stdout) = run_out(&["compare", "--scenario", "offline"], "off");
    eprintln!("{stdout}");
    let rows = read_json(&out.join("compare_offline.json"));
    let rows = rows.as_array().unwrap();
    let md = std::fs::read_to_string(out.join("compare_offline.md")).unwrap();
    assert_eq!(
        md.trim_end(),
        stdout.split("\nOutputs in").next().unwrap().trim_end()
    );
    let rms = |log: &str, estimator: &str| -> f64 {
        rows.iter()
            .find(|r| r["log"].as_str().unwrap().starts_with(log) && r["estimator"] == estimator)
            .unwrap_or_else(|| panic!("{log} {estimator}"))["velocity_rms"]
            .as_f64()
            .unwrap()
    };
    for log in ["(a)", "(b)", "(c)"] {
        let two = rms(log, "algobs --two-sided");
        let smoother = rms(log, "Kalman RTS smoother (true A, B; no Coulomb term)");
        let filter = rms(log, "Kalman filter (true A, B; no Coulomb term; causal)");
        let causal = rms(log, "algobs finite-memory (causal)");
        assert!(two > 0.0 && two.is_finite());
        // Offline beats causal, for the Kalman filter and for algobs.
        assert!(smoother < filter && two < 0.2 * causal, "{log}");
        if log == "(b)" {
            assert!(two < 0.05 * smoother, "{log}: {two} vs {smoother}");
        } else {
            assert!(
                (two / smoother - 1.0).abs() < 0.1,
                "{log}: {two} vs {smoother}"
            );
        }
    }
    let svg = std::fs::read_to_string(out.join("compare_offline.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Kalman RTS smoother"));
    assert!(out.join("compare_offline.png").exists());
    assert!(!out.join("compare.json").exists());
}
