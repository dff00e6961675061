//! Text from the input reaches the terminal quoted: no raw control byte (an escape that
//! retitles the window or clears the screen) and a bounded size, whatever the input.

mod common;
use common::*;

const MAX_STDERR: usize = 64 * 1024;

fn clean(name: &str, o: &Output) -> String {
    let err = &o.stderr;
    assert!(!err.contains(&0x1b), "{name}: a raw ESC on stderr");
    assert!(
        !err.iter().any(|&b| b < 0x20 && b != b'\n'),
        "{name}: a raw control byte on stderr"
    );
    assert!(
        err.len() <= MAX_STDERR,
        "{name}: {} bytes on stderr",
        err.len()
    );
    String::from_utf8_lossy(err).into_owned()
}

#[test]
fn escapes_in_the_header_and_the_fields_are_quoted() {
    let dir = tempfile::tempdir().unwrap();
    let title = "\u{1b}]0;owned\u{7}";
    let clear = "\u{1b}[2J";
    let header = write(
        dir.path(),
        "header.csv",
        &format!("t,{title}pos{clear},input\n0,0,0\n"),
    );
    let o = estimate(&header, &["--delimiter", ","]);
    let err = clean("header", &o);
    assert!(!o.status.success() && err.contains("\\u{1b}"), "{err}");
    let field = write(
        dir.path(),
        "field.csv",
        &format!("t,position,input\n0,0,0\n0.001,1{clear},0\n"),
    );
    let err = clean("field", &estimate(&field, &[]));
    assert!(err.contains("line 3"), "{err}");
    // stream reports the line and goes on.
    let o = run_stdin(
        &["stream", "--a", "61.14", "--b", "15.14"],
        &std::fs::read(&field).unwrap(),
    );
    let err = clean("stream field", &o);
    assert!(o.status.success() && err.contains("skipped"), "{err}");
    // identify reads the same way.
    clean(
        "identify",
        &run(&["identify", "--input", header.to_str().unwrap()]),
    );
    let o = run(&[
        "identify",
        "--input",
        header.to_str().unwrap(),
        "--delimiter",
        ",",
    ]);
    assert!(clean("identify", &o).contains("\\u{1b}]0;owned\\u{7}pos"));
}

#[test]
fn huge_names_and_many_bad_lines_give_a_bounded_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let long = "x".repeat(4 << 20);
    let p = write(dir.path(), "long.csv", &format!("t,{long},input\n0,0,0\n"));
    let o = estimate(&p, &[]);
    let err = clean("a 4 MB header name", &o);
    assert!(
        !o.status.success() && err.contains("no column named 'position'"),
        "{err}"
    );
    // Many columns, each a long name.
    let many: Vec<String> = (0..10_000)
        .map(|k| format!("column{k}_{}", "y".repeat(200)))
        .collect();
    let p = write(dir.path(), "wide.csv", &format!("{}\n", many.join(",")));
    clean("10000 columns", &estimate(&p, &[]));
    // 1e5 bad lines into stream.
    let mut text = String::from("t,position,input\n");
    for k in 0..100_000 {
        text += &format!("{k},oops\u{1b}[2J,0\n");
    }
    let o = run_stdin(&["stream", "--a", "61.14", "--b", "15.14"], text.as_bytes());
    let err = clean("1e5 bad lines", &o);
    assert!(err.contains("100000 bad line(s) skipped"), "{err}");
}

#[test]
fn a_decimal_comma_gets_a_hint() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "comma.csv",
        "t;position;input\n0;100,0011;0,5\n0,001;100,0012;0,5\n",
    );
    let err = clean("comma", &estimate(&p, &[]));
    assert!(
        err.contains("decimal comma") && err.contains("sed"),
        "{err}"
    );
}
