//! CSV dialects and the rows a reader must refuse: `;` and tab delimiters (told from the header,
//! or `--delimiter`), `#` comments, column names in another case, a header of numbers, a row
//! longer than the header, text that is not UTF-8 and a last row cut short (the same words
//! through `estimate` and `stream`), and the `--plot` file's name.

mod common;
use common::*;

fn rows() -> Vec<[f64; 4]> {
    simulate(&uniform(1000.0, 0.5), 0.0)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: &Output) -> Vec<u8> {
    assert!(o.status.success(), "{}", stderr(o));
    o.stdout.clone()
}

fn fails(o: &Output) -> String {
    assert_eq!(o.status.code(), Some(1), "{}", stderr(o));
    stderr(o)
}

#[test]
fn semicolons_tabs_comments_and_case_read_as_commas() {
    let dir = tempfile::tempdir().unwrap();
    let plain = exact_csv(&rows());
    let want = ok(&estimate(&write(dir.path(), "plain.csv", &plain), &[]));
    let semicolon = plain.replace(',', ";");
    let tab = plain.replace(',', "\t");
    let commented = {
        let mut lines: Vec<&str> = plain.lines().collect();
        lines.insert(100, "# a note in the middle");
        lines.insert(0, "# exported by a rig");
        lines.insert(1, "");
        lines.join("\n") + "\n"
    };
    let cased = plain.replacen("t,position,input", "T,Position,INPUT", 1);
    for (name, text, extra) in [
        ("semicolon.csv", &semicolon, &[][..]),
        ("explicit.csv", &semicolon, &["--delimiter", ";"][..]),
        ("tab.tsv", &tab, &[][..]),
        ("tab2.tsv", &tab, &["--delimiter", "tab"][..]),
        ("commented.csv", &commented, &[][..]),
        ("cased.csv", &cased, &[][..]),
    ] {
        let p = write(dir.path(), name, text);
        assert_eq!(ok(&estimate(&p, extra)), want, "{name}");
        // stream reads the same dialect.
        let mut args = vec!["stream", "--a", "61.14", "--b", "15.14"];
        args.extend_from_slice(extra);
        assert_eq!(
            ok(&run_stdin(&args, text.as_bytes())),
            want,
            "stream {name}"
        );
    }
    let p = write(dir.path(), "ambiguous.csv", "t;position,input\n0;1,2\n");
    let e = fails(&estimate(&p, &[]));
    assert!(e.contains("ambiguous") && e.contains("--delimiter"), "{e}");
}

#[test]
fn a_misnamed_column_or_a_missing_header_says_what_is_meant() {
    let dir = tempfile::tempdir().unwrap();
    let plain = exact_csv(&rows());
    let p = write(dir.path(), "a.csv", &plain.replacen("t,", "Time_s,", 1));
    let e = fails(&estimate(&p, &[]));
    assert!(
        e.contains("did you mean 'Time_s'? --time-col Time_s"),
        "{e}"
    );
    let headerless = plain.lines().skip(1).collect::<Vec<_>>().join("\n") + "\n";
    let p = write(dir.path(), "b.csv", &headerless);
    let e = fails(&estimate(&p, &[]));
    assert!(e.contains("no header line"), "{e}");
}

/// The reason after `line N: ` (or `line N, `) in a message (up to the end of its line,
/// without `(skipped)`).
fn reason(text: &str, line: u64) -> String {
    let at = format!("line {line}");
    let rest = &text[text.find(&at).unwrap_or_else(|| panic!("{at} in {text}")) + at.len()..];
    let rest = rest.trim_start_matches([':', ',', ' ']);
    let end = rest.find('\n').unwrap_or(rest.len());
    rest[..end].trim_end_matches(" (skipped)").to_string()
}

#[test]
fn bad_rows_fail_naming_their_line_in_the_same_words_through_estimate_and_stream() {
    let dir = tempfile::tempdir().unwrap();
    let plain = exact_csv(&rows());
    let lines: Vec<&str> = plain.lines().collect();
    let with_line = |k: usize, bad: &[u8]| {
        let mut b = Vec::new();
        for (i, l) in lines.iter().enumerate() {
            if i == k {
                b.extend_from_slice(bad);
            } else {
                b.extend_from_slice(l.as_bytes());
            }
            b.push(b'\n');
        }
        b
    };
    let mut utf8 = b"0.1005,".to_vec();
    utf8.extend_from_slice(&[0xff, b'1']);
    utf8.extend_from_slice(b",0.5");
    let long_field = format!("0.1005,{},0.5", "9".repeat(100_000) + "x");
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        (
            "long row",
            with_line(100, b"0.1005,1,0.5,7"),
            "4 fields, the header has 3",
        ),
        ("invalid UTF-8", with_line(100, &utf8), "not valid UTF-8"),
        (
            "long field",
            with_line(100, long_field.as_bytes()),
            "is not a number",
        ),
    ];
    for (what, bytes, words) in cases {
        let p = dir.path().join("bad.csv");
        std::fs::write(&p, &bytes).unwrap();
        let e = fails(&estimate(&p, &[]));
        let r = reason(&e, 101);
        assert!(r.contains(words), "{what}: {e}");
        assert!(
            e.len() < 400,
            "{what}: the message is cut: {} bytes",
            e.len()
        );
        // stream: the same words, the line skipped, the others estimated.
        let o = run_stdin(&["stream", "--a", "61.14", "--b", "15.14"], &bytes);
        let s = String::from_utf8_lossy(&ok(&o)).into_owned();
        assert_eq!(s.lines().count(), lines.len() - 1, "{what}");
        assert_eq!(reason(&stderr(&o), 101), r, "{what}");
    }
    // A last row cut short: an error, not a zero.
    let cut = plain.trim_end().to_string() + "\n0.501,0.002,0.";
    let p = write(dir.path(), "cut.csv", &cut);
    let e = fails(&estimate(&p, &[]));
    let n = lines.len() as u64 + 1;
    assert!(reason(&e, n).contains("no line end"), "{e}");
    let o = run_stdin(&["stream", "--a", "61.14", "--b", "15.14"], cut.as_bytes());
    ok(&o);
    assert_eq!(reason(&stderr(&o), n), reason(&e, n));
    // The same file with its line end reads.
    ok(&estimate(
        &write(dir.path(), "whole.csv", &(cut + "\n")),
        &[],
    ));
}

#[test]
fn the_plot_format_comes_from_its_extension_and_differs_from_the_output() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "log.csv", &exact_csv(&rows()));
    let jpg = dir.path().join("x.jpg");
    let e = fails(&estimate(&p, &["--plot", jpg.to_str().unwrap()]));
    assert!(e.contains(".svg or .png"), "{e}");
    let same = dir.path().join("x.svg");
    let same = same.to_str().unwrap();
    let e = fails(&estimate(&p, &["--output", same, "--plot", same]));
    assert!(e.contains("different files"), "{e}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}
