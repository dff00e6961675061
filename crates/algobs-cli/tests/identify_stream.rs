//! `algobs identify`, `estimate --identify` and `stream` end to end.

mod common;
use common::*;

#[test]
fn identify_json_on_emps_has_the_agreed_keys_and_values() {
    let Some(emps) = emps_or_skip("identify_json_on_emps_has_the_agreed_keys_and_values") else {
        return;
    };
    let o = bin()
        .args([
            "identify",
            "--input",
            emps.to_str().unwrap(),
            "--gain",
            "35.15065188248547",
            "--json",
        ])
        .args(EMPS_COLS)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["A", "B", "coulomb", "offset"] {
        assert!(v[k].is_f64() && v["std"][k].is_f64(), "{k}");
    }
    for k in ["inertia", "viscous", "coulomb", "offset"] {
        assert!(
            v["physical"][k].is_f64() && v["physical_std"][k].is_f64(),
            "{k}"
        );
    }
    let m = v["physical"]["inertia"].as_f64().unwrap();
    assert!((m / 95.1089 - 1.0).abs() < 0.05, "{m}");
}

fn write_log(rows: impl Iterator<Item = (f64, f64, f64)>) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("log.csv");
    let mut s = String::from("t,position,input\n");
    for (t, x, u) in rows {
        s += &format!("{t},{x},{u}\n");
    }
    std::fs::write(&p, s).unwrap();
    (dir, p)
}

/// A motor turning one way (theta'' + 2 theta' + 0.5 = 10 V, V = 1 + 0.2 sin t), exact enough
/// from a fine Euler-free closed form: constant-drive pieces are not needed, the test only
/// checks the note.
fn one_way_log() -> (tempfile::TempDir, PathBuf) {
    let (a, b, g) = (10.0, 2.0, 0.5);
    let mut x = [0.0f64, 1.0];
    let h = 1e-5;
    let mut rows = Vec::new();
    for k in 0..=1_000_000usize {
        let t = k as f64 * h;
        let v = 1.0 + 0.2 * (3.0 * t).sin();
        if k % 100 == 0 {
            rows.push((t, x[0], v));
        }
        let acc = a * v - b * x[1] - g;
        x = [x[0] + h * x[1] + 0.5 * h * h * acc, x[1] + h * acc];
    }
    write_log(rows.into_iter())
}

#[test]
fn identify_says_when_coulomb_and_offset_cannot_be_separated() {
    let (_d, p) = one_way_log();
    let o = bin()
        .args([
            "identify",
            "--input",
            p.to_str().unwrap(),
            "--json",
            "--gain",
            "2",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(v["coulomb"].is_null() && v["offset"].is_null() && v["physical"]["coulomb"].is_null());
    assert!(v["note"].as_str().unwrap().contains("cannot be separated"));
    let k = v["coulomb_plus_offset"].as_f64().unwrap();
    assert!((k - 0.5).abs() < 0.02, "{k}");
    assert!((v["A"].as_f64().unwrap() / 10.0 - 1.0).abs() < 0.01);
}

#[test]
fn estimate_identify_on_emps_adds_friction_and_plots() {
    let Some(emps) = emps_or_skip("estimate_identify_on_emps_adds_friction_and_plots") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let (out, fig) = (dir.path().join("e.csv"), dir.path().join("e.svg"));
    let o = bin()
        .args([
            "estimate",
            "--input",
            emps.to_str().unwrap(),
            "--identify",
            "--output",
            out.to_str().unwrap(),
            "--plot",
            fig.to_str().unwrap(),
        ])
        .args(EMPS_COLS)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t,position,input,velocity,acceleration,ready,disturbance,friction")
    );
    assert_eq!(lines.count(), 24841);
    let svg = std::fs::read_to_string(&fig).unwrap();
    assert!(svg.contains("<svg"));
    // The axes name the log's units: the position column's, per second.
    assert!(
        svg.contains("(qm/s)") && svg.contains("(qm/s²)") && !svg.contains("(unit"),
        "the figure's units"
    );
}

/// `stream` on a log of 3 s at 1 kHz gives what `estimate` gives on it.
fn stream_equals_estimate_on_a_log(extra: &[&str]) {
    let rows = (0..3000).map(|k| {
        let t = k as f64 * 1e-3;
        (t, (3.0 * t).sin() + 0.2 * t, (5.0 * t).cos())
    });
    let (_d, p) = write_log(rows);
    stream_equals_estimate(&p, extra);
}

#[test]
fn stream_gives_exactly_what_estimate_gives() {
    stream_equals_estimate_on_a_log(&[]);
    stream_equals_estimate_on_a_log(&[
        "--input-model",
        "hold",
        "--mu",
        "0.5",
        "--direction-threshold",
        "0.01",
    ]);
    stream_equals_estimate_on_a_log(&["--estimator", "algebraic"]);
    stream_equals_estimate_on_a_log(&["--estimator", "backward-difference"]);
}

#[test]
fn stream_reports_and_skips_bad_lines_or_stops() {
    let text = "t,position,input\n0,0,1\n0.001,abc,1\n0.002,0.1,1\n0.002,0.1,1\n0.003,0.2,1\n";
    let run = |strict: bool| {
        let mut args = STREAM_BACKWARD.to_vec();
        if strict {
            args.push("--strict");
        }
        run_stdin(&args, text.as_bytes())
    };
    let o = run(false);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("line 3")
            && err.contains("'position'")
            && err.contains("line 5")
            && !err.contains("panicked"),
        "{err}"
    );
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).lines().count(),
        4,
        "header and three good rows"
    );
    let o = run(true);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("line 3"));
}
