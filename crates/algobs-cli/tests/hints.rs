//! Each hint points the right way and names an option that exists; no option is taken and
//! then ignored; numbers in messages are short; an OS error is said once; a failed write
//! leaves no directory behind.

mod common;
use common::*;

fn err_of(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn log(dir: &Path) -> PathBuf {
    write(
        dir,
        "log.csv",
        &exact_csv(&simulate(&uniform(1000.0, 2.0), 0.0)),
    )
}

#[test]
fn the_time_unit_is_guessed_from_the_step() {
    let dir = tempfile::tempdir().unwrap();
    let rows = simulate(&uniform(1000.0, 1.0), 0.0);
    for (scale, unit, flag) in [(1e3, "milliseconds", "1e-3"), (1e6, "microseconds", "1e-6")] {
        let text = csv(rows
            .iter()
            .map(|r| format!("{},{},{}", r[0] * scale, r[1], r[2])));
        let p = write(dir.path(), "t.csv", &text);
        let err = err_of(&estimate(&p, &["--estimator", "algebraic"]));
        assert!(
            err.contains(unit) && err.contains(&format!("--time-scale {flag}")),
            "{err}"
        );
    }
}

#[test]
fn a_jump_no_counter_makes_is_not_called_a_wrap() {
    let dir = tempfile::tempdir().unwrap();
    let mut rows = simulate(&uniform(1000.0, 1.0), 0.0);
    rows[500][1] = 1e36;
    let p = write(dir.path(), "jump.csv", &exact_csv(&rows));
    let err = err_of(&estimate(&p, &[]));
    assert!(
        err.contains("not a wrap") && !err.contains("--wrap"),
        "{err}"
    );
}

#[test]
fn identify_s_hints_go_the_right_way() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "long.csv",
        &exact_csv(&simulate(&uniform(1000.0, 6.0), 0.0)),
    );
    let err = err_of(&run(&[
        "identify",
        "--input",
        p.to_str().unwrap(),
        "--mf-window",
        "0.001",
    ]));
    assert!(
        err.contains("a longer --mf-window") && !err.contains("shorter"),
        "{err}"
    );
    let o = run(&[
        "identify",
        "--input",
        p.to_str().unwrap(),
        "--mf-window",
        "0.01",
    ]);
    let err = err_of(&o);
    // (A noiseless log: whatever is refused, it is not called noise alone.)
    assert!(!err.contains("mostly position noise"), "{err}");
}

#[test]
fn options_an_estimator_does_not_use_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = log(dir.path());
    for (extra, flag) in [
        (
            &["--estimator", "algebraic", "--window", "0.2"][..],
            "--window",
        ),
        (&["--estimator", "algebraic", "--mu", "2"][..], "--mu"),
        (
            &["--direction-threshold", "0.1"][..],
            "--direction-threshold",
        ),
        (
            &["--estimator", "backward-difference", "--startup", "0.1"][..],
            "--startup",
        ),
        (&["--precision", "f32", "--startup", "0.1"][..], "--startup"),
    ] {
        let o = estimate(&p, extra);
        let err = err_of(&o);
        assert!(
            !o.status.success() && err.contains(flag),
            "{extra:?}: {err}"
        );
    }
    // Where they apply, they are taken.
    for extra in [
        &["--estimator", "algebraic", "--startup", "0.1"][..],
        &["--window", "inf", "--startup", "0.1"][..],
        &["--window", "0.2", "--startup", "0.05"][..],
        &["--mu", "2", "--direction-threshold", "0.1"][..],
    ] {
        let o = estimate(&p, extra);
        assert!(o.status.success(), "{extra:?}: {}", err_of(&o));
    }
}

#[test]
fn numbers_in_messages_are_short() {
    let dir = tempfile::tempdir().unwrap();
    let p = log(dir.path());
    for extra in [&["--window", "1e300"][..], &["--max-gap", "-1e300"][..]] {
        let err = err_of(&estimate(&p, extra));
        assert!(!err.contains("0000000000"), "{extra:?}: {err}");
    }
    // A model beyond any motor is refused, not run to rows without an estimate.
    let o = run(&[
        "estimate",
        "--input",
        p.to_str().unwrap(),
        "--a",
        "1e308",
        "--b",
        "15",
    ]);
    let err = err_of(&o);
    assert!(
        !o.status.success() && err.contains("1e308") && !err.contains("0000000000"),
        "{err}"
    );
}

#[test]
fn an_os_error_is_said_once_and_a_failed_write_leaves_no_directory() {
    let dir = tempfile::tempdir().unwrap();
    let p = log(dir.path());
    let o = estimate(&p, &["--output", "/proc/algobs-no/x.csv"]);
    let err = err_of(&o);
    assert!(!o.status.success());
    assert_eq!(err.matches("os error").count(), 1, "{err}");
    // A log that fails at its last row: the output's directory is not left behind.
    let mut text = exact_csv(&simulate(&uniform(1000.0, 1.0), 0.0));
    text += "2,abc,0\n";
    let bad = write(dir.path(), "bad.csv", &text);
    let out = dir.path().join("made/for/it/x.csv");
    let o = estimate(&bad, &["--output", out.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(!dir.path().join("made").exists(), "{}", err_of(&o));
}

#[test]
fn stream_without_a_model_points_to_what_it_has() {
    let o = run_stdin(&["stream"], b"t,position,input\n0,0,0\n");
    let err = err_of(&o);
    assert!(
        !o.status.success() && err.contains("--a and --b") && !err.contains("--identify"),
        "{err}"
    );
    assert!(err.contains("algobs identify"), "{err}");
}

#[test]
fn a_switching_input_read_as_smooth_names_the_held_model() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("steps.csv");
    let o = run(&[
        "simulate",
        "--signal",
        "steps",
        "--duration",
        "5",
        "--output",
        p.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    let log = std::fs::read(&p).unwrap();
    let args = ["--a", "61.14", "--b", "15.14"];
    for (extra, says) in [(&[][..], true), (&["--input-model", "hold"][..], false)] {
        let e = estimate(&p, extra);
        let s = run_stdin(&[&["stream"][..], &args, extra].concat(), &log);
        for o in [&e, &s] {
            let err = err_of(o);
            assert!(o.status.success(), "{err}");
            assert_eq!(
                err.contains("--input-model hold models it exactly"),
                says,
                "{extra:?}: {err}"
            );
        }
    }
}
