//! `algobs compare` end to end: the table, its JSON and the figures, with every estimator.

mod common;
use common::*;

#[test]
fn compare_writes_the_table_and_figures() {
    let (_dir, out, _) = run_out(&["compare"], "compare");
    let rows = read_json(&out.join("compare.json"));
    let rows = rows.as_array().unwrap();
    for name in [
        "finite-memory",
        "growing window (inf)",
        "paper's algebraic",
        "Kalman filter",
        "Jacobi differentiator",
        "backward difference",
    ] {
        assert!(rows.iter().any(|r| r["estimator"] == name), "{name}");
    }
    for sc in [
        "paper open loop",
        "sine with reversals",
        "closed loop (own loop)",
        "10 minutes with reversals",
    ] {
        assert!(rows.iter().any(|r| r["scenario"] == sc), "{sc}");
    }
    // The finite-memory rows stay near their bound in the open-loop scenarios (T <= 0.1 s).
    for r in rows.iter().filter(|r| {
        r["estimator"] == "finite-memory"
            && r["scenario"] == "paper open loop"
            && r["window"].as_f64().unwrap() <= 0.1
    }) {
        let ratio = r["velocity_rms"].as_f64().unwrap() / r["bound"].as_f64().unwrap();
        assert!(ratio < 1.2, "{r}");
    }
    assert!(
        out.join("compare.md").is_file() && out.join("compare_sine_with_reversals.svg").is_file()
    );
}
