//! A log read from wherever it comes: `--input -` (stdin), `/dev/stdin`, a pipe, a FIFO, a
//! gzip-compressed file: the same bytes out as from the file itself, in `estimate`,
//! `identify` and `stream`.

mod common;
use common::*;

fn log(dir: &Path) -> PathBuf {
    let rows = simulate(&uniform(1000.0, 2.0), 3.0);
    write(dir, "log.csv", &exact_csv(&rows))
}

fn gzip(p: &Path) -> PathBuf {
    let gz = p.with_extension("csv.gz");
    let status = Command::new("gzip")
        .arg("-kf")
        .arg(p)
        .status()
        .expect("gzip");
    assert!(status.success());
    gz
}

fn ok(o: &Output) -> Vec<u8> {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o.stdout.clone()
}

#[test]
fn stdin_and_gzip_give_the_file_s_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let p = log(dir.path());
    let bytes = std::fs::read(&p).unwrap();
    let model = ["--a", "61.14", "--b", "15.14"];
    let est = |input: &str, stdin: Option<&[u8]>, extra: &[&str]| {
        let mut a = vec!["estimate", "--input", input];
        a.extend_from_slice(&model);
        a.extend_from_slice(extra);
        match stdin {
            Some(b) => run_stdin(&a, b),
            None => run(&a),
        }
    };
    for extra in [
        &[][..],
        &["--two-sided"][..],
        &["--std", "--noise", "1e-3"][..],
    ] {
        let want = ok(&est(p.to_str().unwrap(), None, extra));
        assert_eq!(ok(&est("-", Some(&bytes), extra)), want, "- {extra:?}");
        assert_eq!(
            ok(&est("/dev/stdin", Some(&bytes), extra)),
            want,
            "{extra:?}"
        );
        let gz = gzip(&p);
        assert_eq!(
            ok(&est(gz.to_str().unwrap(), None, extra)),
            want,
            "{extra:?}"
        );
        // A gzip-compressed log on stdin too.
        let zipped = std::fs::read(&gz).unwrap();
        assert_eq!(
            ok(&est("-", Some(&zipped), extra)),
            want,
            "gz on stdin {extra:?}"
        );
    }
    // stream decompresses its stdin as well.
    let want = ok(&est(p.to_str().unwrap(), None, &[]));
    let zipped = std::fs::read(gzip(&p)).unwrap();
    let mut a = vec!["stream"];
    a.extend_from_slice(&model);
    assert_eq!(ok(&run_stdin(&a, &zipped)), want);
}

#[test]
fn a_fifo_is_read_once_from_its_start() {
    let dir = tempfile::tempdir().unwrap();
    let p = log(dir.path());
    let want = ok(&estimate(&p, &[]));
    let fifo = dir.path().join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let (f2, p2) = (fifo.clone(), p.clone());
    let writer = std::thread::spawn(move || {
        std::fs::write(&f2, std::fs::read(&p2).unwrap()).unwrap();
    });
    assert_eq!(ok(&estimate(&fifo, &[])), want);
    writer.join().unwrap();
}

#[test]
fn identify_reads_stdin_and_gzip() {
    let dir = tempfile::tempdir().unwrap();
    let rows = simulate(&uniform(1000.0, 10.0), 0.0);
    let p = write(dir.path(), "long.csv", &exact_csv(&rows));
    let want = ok(&run(&[
        "identify",
        "--input",
        p.to_str().unwrap(),
        "--json",
    ]));
    let gz = gzip(&p);
    let got = ok(&run(&[
        "identify",
        "--input",
        gz.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(got, want);
    let got = ok(&run_stdin(
        &["identify", "--input", "-", "--json"],
        &std::fs::read(&p).unwrap(),
    ));
    assert_eq!(got, want);
}

#[test]
fn a_mat_file_on_stream_s_stdin_says_what_to_do() {
    let o = run_stdin(
        &["stream", "--a", "1", "--b", "1"],
        b"MATLAB 5.0 MAT-file, Platform: GLNXA64\x00\x00\x00",
    );
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("MAT-file") && err.contains("estimate --input"),
        "{err}"
    );
}
