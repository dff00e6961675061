//! `algobs compare --scenario firmware` end to end: the table on stdout and in its files, every
//! estimator in it, the figure, and the standard scenarios not run.

mod common;
use common::*;

#[test]
fn firmware_scenario_writes_its_table() {
    let (_dir, out, stdout) = run_out(&["compare", "--scenario", "firmware"], "fw");
    let rows = read_json(&out.join("compare_firmware.json"));
    let rows = rows.as_array().unwrap();
    let md = std::fs::read_to_string(out.join("compare_firmware.md")).unwrap();
    for name in [
        "algobs finite-memory (--mu 2, f64)",
        "ODrive PLL, default",
        "moteus PLL, default",
        "SimpleFOC, default",
        "ODrive PLL, truth-tuned (geometric mean of the phases)",
        "moteus PLL, truth-tuned (geometric mean of the phases)",
        "SimpleFOC, truth-tuned (geometric mean of the phases)",
    ] {
        assert!(rows.iter().any(|r| r["estimator"] == name), "{name}");
        assert!(
            md.contains(&format!("| {name} |")) && stdout.contains(name),
            "{name}"
        );
    }
    for r in rows {
        let rms = r["rms"].as_array().unwrap();
        assert_eq!(rms.len(), 3);
        assert!(rms.iter().all(|x| x.as_f64().unwrap() > 0.0), "{r}");
    }
    let svg = std::fs::read_to_string(out.join("compare_firmware.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("moteus PLL, default"));
    assert!(!out.join("compare.json").exists());
}
