//! `algobs paper` end to end: every output is written and summary.json has the agreed keys.

use std::process::Command;

#[test]
fn paper_writes_every_output_with_the_agreed_keys() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let o = Command::new(env!("CARGO_BIN_EXE_algobs"))
        .args(["paper", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "summary.json",
        "report.md",
        "report.html",
        "open_loop_noiseless.csv",
        "open_loop_noisy.csv",
        "closed_loop_noisy.csv",
        "fig03_noiseless_estimates.svg",
        "fig03_noiseless_estimates.png",
        "fig14_voltage_noisy.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let num = |path: &str| {
        let mut v = &s;
        for k in path.split('.') {
            v = &v[k];
        }
        v.as_f64().unwrap_or_else(|| panic!("{path} missing"))
    };
    for k in [
        "open_loop.noiseless.velocity_max_abs_error",
        "open_loop.noiseless.velocity_max_abs_error_after_0_5s",
        "open_loop.noiseless.acceleration_max_abs_error",
        "open_loop.noiseless.acceleration_max_abs_error_after_0_5s",
    ] {
        num(k);
    }
    for e in ["algebraic", "backward_difference"] {
        for k in [
            "open_loop.noisy.velocity_rms_error",
            "open_loop.noisy.acceleration_rms_error",
            "friction.noiseless.mu_max_abs_error_after_0_5s",
            "friction.noisy.mu_rms_error",
            "control.noiseless.tracking_rms_error",
            "control.noisy.tracking_rms_error",
            "control.noisy.voltage_total_variation",
            "control.noisy.saturated_fraction",
        ] {
            num(&format!("{k}.{e}"));
        }
    }
    assert!(num("open_loop.noiseless.velocity_max_abs_error") <= 2e-3);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("<svg") && !html.contains("src=\""),
        "self-contained"
    );
}

#[test]
fn paper_runs_on_another_motor_and_records_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let o = Command::new(env!("CARGO_BIN_EXE_algobs"))
        .args(["paper", "--out", out.to_str().unwrap()])
        .args([
            "--a", "30", "--b", "5", "--mu", "1", "--noise", "1e-2", "--seed", "3",
        ])
        .args(["--rate", "2000", "--pole", "60"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let c = &s["config"];
    for (k, v) in [
        ("a", 30.0),
        ("b", 5.0),
        ("mu", 1.0),
        ("noise", 1e-2),
        ("pole", 60.0),
    ] {
        assert_eq!(c[k].as_f64(), Some(v), "{k}");
    }
    assert_eq!(c["seed"], 3);
    assert_eq!(s["rate"], 2000.0);
    assert_eq!(c["step"], 5e-4);
    assert_eq!(s["paper_configuration"], false);
    let note = "not evaluated (thresholds set for the paper's motor)";
    assert_eq!(s["claims_status"], note);
    for claim in s["claims"].as_array().unwrap() {
        assert_eq!(claim["status"], "not_evaluated", "{claim}");
        assert!(claim["checks"][0]["value"].is_number(), "{claim}");
    }
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains(note) && !html.contains("FAIL"),
        "report marks the claims"
    );
    let bad = Command::new(env!("CARGO_BIN_EXE_algobs"))
        .args(["paper", "--out", out.to_str().unwrap(), "--rate", "10"])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--rate"));
}
