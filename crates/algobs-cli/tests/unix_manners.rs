//! Unix manners: a closed stdout is a quiet success for every command, `--output -` is stdout,
//! a FIFO output stays a FIFO and its reader gets the estimates, a full device is an error line
//! (not a panic), and SIGINT in the middle of a long `estimate --output` leaves no temporary
//! file.

mod common;
use common::*;
use std::time::{Duration, Instant};

fn small_log(dir: &Path) -> PathBuf {
    let rows = simulate(&uniform(1000.0, 6.0), 0.0);
    write(dir, "log.csv", &exact_csv(&rows))
}

/// Run with stdout a pipe whose read end is closed at once; stdin from `stdin` when given.
fn closed_stdout(args: &[&str], stdin: Option<&Path>) -> Output {
    let mut cmd = bin();
    cmd.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    if let Some(p) = stdin {
        cmd.stdin(std::fs::File::open(p).unwrap());
    }
    let mut child = cmd.spawn().expect("run algobs");
    drop(child.stdout.take());
    child.wait_with_output().unwrap()
}

fn assert_quiet_success(what: &str, out: &Output) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "{what}: {:?}\n{err}",
        out.status.code()
    );
    assert!(
        !err.contains("error") && !err.contains("panicked"),
        "{what}: {err}"
    );
}

#[test]
fn a_closed_stdout_is_a_quiet_success_for_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let log = small_log(dir.path());
    let log = log.to_str().unwrap();
    let out = dir.path().join("out");
    let out = out.to_str().unwrap();
    let model = ["--a", "61.14", "--b", "15.14"];
    let cases: Vec<(&str, Vec<&str>, bool)> = vec![
        ("identify", vec!["identify", "--input", log], false),
        (
            "identify --json",
            vec!["identify", "--input", log, "--json"],
            false,
        ),
        (
            "estimate",
            [&["estimate", "--input", log][..], &model].concat(),
            false,
        ),
        (
            "estimate --output -",
            [&["estimate", "--input", log, "--output", "-"][..], &model].concat(),
            false,
        ),
        ("stream", [&["stream"][..], &model].concat(), true),
        ("bench", vec!["bench", "--samples", "1000"], false),
        (
            "bench --json",
            vec!["bench", "--samples", "1000", "--json"],
            false,
        ),
        ("paper", vec!["paper", "--out", out], false),
        ("compare", vec!["compare", "--out", out], false),
        ("--help", vec!["--help"], false),
    ];
    for (what, args, stdin) in cases {
        let o = closed_stdout(&args, stdin.then(|| Path::new(log)));
        assert_quiet_success(what, &o);
    }
}

#[test]
fn a_full_stdout_is_an_error_line_not_a_panic() {
    if !Path::new("/dev/full").exists() {
        eprintln!("skipped: no /dev/full");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let log = small_log(dir.path());
    let log = log.to_str().unwrap();
    for args in [
        vec!["identify", "--input", log],
        vec!["identify", "--input", log, "--json"],
        vec!["estimate", "--input", log, "--a", "61.14", "--b", "15.14"],
        vec!["bench", "--samples", "1000"],
    ] {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = bin().args(&args).stdout(full).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains("error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn output_dash_is_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let log = small_log(dir.path());
    let to_stdout = estimate(&log, &[]);
    let dash = estimate(&log, &["--output", "-"]);
    assert!(
        dash.status.success(),
        "{}",
        String::from_utf8_lossy(&dash.stderr)
    );
    assert_eq!(dash.stdout, to_stdout.stdout);
    assert!(!dir.path().join("-").exists());
}

#[test]
fn a_fifo_output_stays_a_fifo_and_its_reader_gets_the_estimates() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let log = small_log(dir.path());
    let fifo = dir.path().join("fifo");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: no mkfifo");
        return;
    }
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    let o = estimate(&log, &["--output", fifo.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let got = reader.join().unwrap();
    assert_eq!(got, estimate(&log, &[]).stdout);
    let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo());
    // Nothing else in the folder: no temporary file, no regular file beside the FIFO.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    // A character device too: written in place, left a device.
    let o = estimate(&log, &["--output", "/dev/null"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
}

/// A 2e6-row log, written fast (plain `{}` rows of a sine input, the motor's response by
/// Euler steps: the values only need to be numbers).
fn long_log(path: &Path, rows: usize) {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    writeln!(w, "t,position,input").unwrap();
    let (h, mut x, mut v) = (1e-3, 0.0f64, 0.0f64);
    for k in 0..rows {
        let t = k as f64 * h;
        let u = input(t);
        writeln!(w, "{t},{x},{u}").unwrap();
        v += h * (A * u - B * v);
        x += h * v;
    }
    w.flush().unwrap();
}

#[test]
fn sigint_or_sigterm_during_a_long_estimate_leaves_no_temporary_file() {
    let dir = tempfile::tempdir().unwrap();
    let log = dir.path().join("log.csv");
    long_log(&log, 2_000_000);
    for signal in ["-INT", "-TERM"] {
        interrupt(dir.path(), &log, signal);
    }
}

fn interrupt(dir: &Path, log: &Path, signal: &str) {
    let out = dir.join("estimates.csv");
    let mut child = bin()
        .args([
            "estimate",
            "--input",
            log.to_str().unwrap(),
            "--a",
            "61.14",
            "--b",
            "15.14",
        ])
        .arg("--output")
        .arg(&out)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait for the temporary file (the write under way), then interrupt.
    let start = Instant::now();
    let tmp = |d: &Path| {
        std::fs::read_dir(d).unwrap().any(|e| {
            e.unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with(".algobs-")
        })
    };
    while !tmp(dir) {
        assert!(
            child.try_wait().unwrap().is_none(),
            "estimate ended before its write"
        );
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no temporary file seen"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let killed = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    assert!(!o.status.success(), "{signal}");
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, vec![std::ffi::OsString::from("log.csv")], "{signal}");
}
