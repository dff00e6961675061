//! One row parser for `estimate` and `stream`: a CSV with a quoted header, a UTF-8
//! byte-order mark, CRLF line ends, quoted and padded fields and extra columns (one holding
//! a quoted comma) gives the same output through both commands, and the same as the plain CSV.

mod common;
use common::*;

/// `estimate` on a file and `stream` on its bytes: both outputs (both must succeed).
fn both(path: &Path) -> (Vec<u8>, Vec<u8>) {
    let est = estimate(path, &[]);
    let bytes = std::fs::read(path).unwrap();
    let st = run_stdin(&["stream", "--a", "61.14", "--b", "15.14"], &bytes);
    for (o, cmd) in [(&est, "estimate"), (&st, "stream")] {
        assert!(
            o.status.success(),
            "algobs {cmd}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    (est.stdout, st.stdout)
}

#[test]
fn quoted_header_bom_crlf_and_extra_columns_read_alike_in_estimate_and_stream() {
    let rows: Vec<(f64, f64, f64)> = (0..400)
        .map(|k| {
            let t = k as f64 * 1e-3;
            (
                t,
                0.3 * t * t + (7.0 * t).sin(),
                0.5 + 0.2 * (5.0 * t).cos(),
            )
        })
        .collect();
    let mut plain = String::from("t,position,input\n");
    let mut odd = String::from("\u{feff}\"note\",\"input\",\"t\", position ,\"more\"\r\n");
    for (k, (t, x, u)) in rows.iter().enumerate() {
        plain += &format!("{t},{x},{u}\n");
        odd += &format!("\"a, {k}\",\"{u}\", {t} ,\"{x}\",extra {k}\r\n");
    }
    let dir = tempfile::tempdir().unwrap();
    let (p, o) = (dir.path().join("plain.csv"), dir.path().join("odd.csv"));
    std::fs::write(&p, plain).unwrap();
    std::fs::write(&o, odd).unwrap();
    let (plain_estimate, plain_stream) = both(&p);
    let (odd_estimate, odd_stream) = both(&o);
    let text = String::from_utf8(plain_estimate.clone()).unwrap();
    assert_eq!(text.lines().count(), rows.len() + 1, "{text}");
    assert!(
        text.lines().last().unwrap().contains(",1,"),
        "ready at the end"
    );
    assert_eq!(plain_stream, plain_estimate, "plain: stream = estimate");
    assert_eq!(odd_estimate, plain_estimate, "odd file: estimate = plain");
    assert_eq!(odd_stream, plain_estimate, "odd file: stream = plain");
}
