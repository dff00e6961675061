//! The sample logs in `data/` are what `algobs simulate` writes with the commands of
//! `data/README.md`, byte for byte; every command of the README's first steps reads them
//! without a warning.

mod common;
use common::*;

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../data")
        .join(name)
}

#[test]
fn the_sample_logs_are_what_simulate_writes() {
    let dir = tempfile::tempdir().unwrap();
    let readme = std::fs::read_to_string(data("README.md")).unwrap();
    for (name, args) in [
        (
            "sample.csv",
            &["--signal", "multisine", "--duration", "10", "--theta0", "0"][..],
        ),
        (
            "encoder_counts.csv",
            &[
                "--signal",
                "sine",
                "--duration",
                "5",
                "--theta0",
                "0",
                "--counts",
                "4096",
            ][..],
        ),
    ] {
        let out = dir.path().join(name);
        let mut a = vec!["simulate"];
        a.extend_from_slice(args);
        a.extend(["--output", out.to_str().unwrap()]);
        let o = run(&a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(
            std::fs::read(&out).unwrap(),
            std::fs::read(data(name)).unwrap(),
            "{name}"
        );
        // The README gives that very command.
        let command = format!("algobs simulate {} --output data/{name}", args.join(" "));
        assert!(readme.contains(&command), "{command}");
    }
}

#[test]
fn simulate_s_default_log_reads_without_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("log.csv");
    let o = run(&["simulate", "--output", p.to_str().unwrap()]);
    assert!(o.status.success());
    let o = estimate(&p, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success() && err.lines().all(|l| !l.starts_with("warning")),
        "{err}"
    );
    let rows = fields(&String::from_utf8_lossy(&o.stdout));
    assert_eq!(rows.len(), 2001);
    assert!(rows[1999][5] == "1");
    let o = run(&["identify", "--input", p.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let a = v["A"].as_f64().unwrap();
    assert!((a / A - 1.0).abs() < 0.05, "{a}");
    // The sample logs too, with their options.
    for (name, extra) in [
        ("sample.csv", &["--mu", "2"][..]),
        (
            "encoder_counts.csv",
            &["--mu", "2", "--position-scale", COUNT][..],
        ),
    ] {
        let o = estimate(&data(name), extra);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success() && err.is_empty(), "{name}: {err}");
    }
}

#[test]
fn simulate_refuses_bad_settings_naming_the_option() {
    for (args, flag) in [
        (&["--rate", "0"][..], "--rate"),
        (&["--duration", "1e9"][..], "--duration"),
        (&["--noise", "-1"][..], "--noise"),
        (&["--a", "-1"][..], "--a"),
        (&["--counts", "0.5"][..], "--counts"),
    ] {
        let mut a = vec!["simulate"];
        a.extend_from_slice(args);
        let o = run(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && err.contains(flag) && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}
