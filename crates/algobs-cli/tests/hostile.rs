//! Hostile input for every command that reads data: a clear message naming the row and the
//! column, a non-zero exit, no partial output, the input untouched, never a panic.

mod common;
use common::*;

/// A level-5 MAT-file with real (or complex) double matrices: `(name, rows, cols, data, complex)`.
fn mat_file(vars: &[(&str, usize, usize, Vec<f64>, bool)]) -> Vec<u8> {
    let mut out = Vec::new();
    let mut header = b"MATLAB 5.0 MAT-file, written by the algobs tests".to_vec();
    header.resize(116, b' ');
    out.extend(header);
    out.extend([0u8; 8]);
    out.extend([0x00, 0x01, b'I', b'M']);
    let pad = |v: &mut Vec<u8>| {
        while v.len() % 8 != 0 {
            v.push(0);
        }
    };
    for (name, rows, cols, data, complex) in vars {
        let mut body = Vec::new();
        let tag = |v: &mut Vec<u8>, ty: u32, len: usize| {
            v.extend(ty.to_le_bytes());
            v.extend((len as u32).to_le_bytes());
        };
        tag(&mut body, 6, 8);
        body.extend((6u32 | if *complex { 0x0800 } else { 0 }).to_le_bytes());
        body.extend(0u32.to_le_bytes());
        tag(&mut body, 5, 8);
        body.extend((*rows as i32).to_le_bytes());
        body.extend((*cols as i32).to_le_bytes());
        tag(&mut body, 1, name.len());
        body.extend(name.as_bytes());
        pad(&mut body);
        for _part in 0..if *complex { 2 } else { 1 } {
            tag(&mut body, 9, 8 * data.len());
            for x in data {
                body.extend(x.to_le_bytes());
            }
        }
        tag(&mut out, 14, body.len());
        out.extend(body);
    }
    out
}

struct Case {
    name: &'static str,
    file: &'static str,
    content: Vec<u8>,
    extra: Vec<&'static str>,
    needles: Vec<&'static str>,
}

fn case(name: &'static str, content: impl Into<Vec<u8>>, needles: &[&'static str]) -> Case {
    Case {
        name,
        file: "log.csv",
        content: content.into(),
        extra: vec![],
        needles: needles.to_vec(),
    }
}

fn cases() -> Vec<Case> {
    let t: Vec<f64> = (0..50).map(|k| k as f64 * 1e-3).collect();
    let good_mat = |extra: Vec<(&'static str, usize, usize, Vec<f64>, bool)>| {
        let mut v = vec![
            ("t", 50, 1, t.clone(), false),
            ("position", 50, 1, t.clone(), false),
            ("input", 50, 1, t.clone(), false),
        ];
        for e in extra {
            v.retain(|x| x.0 != e.0);
            v.push(e);
        }
        mat_file(&v)
    };
    let full = good_mat(vec![]);
    let mut m = vec![
        case("empty file", "", &["empty"]),
        case("header only", "t,position,input\n", &["no data rows"]),
        case(
            "misnamed column",
            "t,pos,input\n0,1,2\n",
            &["'position'", "t, pos, input"],
        ),
        case(
            "text in a number",
            "t,position,input\n0,1,2\n0.001,1.2.3,2\n",
            &["line 3", "'position'", "1.2.3"],
        ),
        case(
            "NaN",
            "t,position,input\n0,1,2\n0.001,1,NaN\n",
            &["line 3", "'input'", "not a finite number"],
        ),
        case(
            "infinity",
            "t,position,input\n0,1,2\n0.001,inf,1\n",
            &["line 3", "'position'", "not a finite number"],
        ),
        case(
            "overflow",
            "t,position,input\n0,1,2\n0.001,1e400,1\n",
            &["line 3", "'position'", "not a finite number"],
        ),
        case(
            "short row",
            "t,position,input\n0,1,2\n0.001,1\n",
            &["line 3", "'input'"],
        ),
        case(
            "unsorted time",
            "t,position,input\n0,1,2\n0.002,1,2\n0.001,1,2\n",
            &["line 4", "'t'", "does not increase"],
        ),
        case(
            "repeated time",
            "t,position,input\n0,1,2\n0.001,1,2\n0.001,1,2\n",
            &["line 4", "does not increase"],
        ),
        case(
            "NaN time",
            "t,position,input\n0,1,2\nNaN,1,2\n",
            &["line 3", "'t'", "not a finite number"],
        ),
        Case {
            extra: vec!["--max-gap", "0.005"],
            ..case(
                "gap",
                "t,position,input\n0,1,2\n0.001,1,2\n0.002,1,2\n0.010,1,2\n0.011,1,2\n",
                &["line 5", "gap", "--max-gap", "--on-bad-sample restart"],
            )
        },
        case(
            "not a MAT-file",
            "this is not a MAT-file",
            &["not a readable MATLAB"],
        ),
        case(
            "truncated MAT-file",
            full[..full.len() - 100].to_vec(),
            &["truncated"],
        ),
        case(
            "MAT without the variables",
            mat_file(&[("x", 50, 1, t.clone(), false)]),
            &["'t'", "the variables found are: x"],
        ),
        case(
            "MAT variable of the wrong shape",
            good_mat(vec![("position", 10, 5, t.clone(), false)]),
            &["'position'", "wrong shape", "10x5"],
        ),
        case(
            "MAT variable of the wrong length",
            good_mat(vec![("input", 40, 1, t[..40].to_vec(), false)]),
            &["'input'", "wrong shape"],
        ),
        case(
            "MAT variable of the wrong type",
            good_mat(vec![("input", 50, 1, t.clone(), true)]),
            &["'input'", "not a real numeric"],
        ),
        case(
            "MAT with NaN",
            good_mat(vec![(
                "position",
                50,
                1,
                t.iter()
                    .map(|&x| if x > 0.02 { f64::NAN } else { x })
                    .collect(),
                false,
            )]),
            &["line 22", "'position'", "not a finite"],
        ),
    ];
    for c in m.iter_mut().filter(|c| c.name.contains("MAT")) {
        c.file = "log.mat";
    }
    m
}

fn check(cmd: &str, c: &Case) {
    let dir = tempfile::tempdir().unwrap();
    let inp = dir.path().join(c.file);
    std::fs::write(&inp, &c.content).unwrap();
    let out = dir.path().join("out.csv");
    let p = inp.to_str().unwrap();
    let mut args: Vec<&str> = match cmd {
        "estimate" => estimate_args(p, &["--window", "0.01", "--output", out.to_str().unwrap()]),
        _ => vec!["identify", "--input", p],
    };
    args.extend(&c.extra);
    let o = run(&args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{cmd} {}: should fail", c.name);
    assert!(!err.contains("panicked"), "{cmd} {}: {err}", c.name);
    for n in &c.needles {
        assert!(
            err.contains(n),
            "{cmd} {}: expected '{n}' in: {err}",
            c.name
        );
    }
    assert!(!out.exists(), "{cmd} {}: partial output", c.name);
    assert_eq!(
        std::fs::read(&inp).unwrap(),
        c.content,
        "{cmd} {}: input modified",
        c.name
    );
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        1,
        "{cmd} {}: a temporary file was left",
        c.name
    );
}

#[test]
fn estimate_refuses_every_bad_log() {
    for c in cases() {
        check("estimate", &c);
    }
}

#[test]
fn identify_refuses_every_bad_log() {
    for c in cases() {
        check("identify", &c);
    }
}

#[test]
fn stream_reports_every_bad_line() {
    // The line-level cases: each bad line is named and skipped, the good ones come out.
    for (line, needle) in [
        ("0.003,abc,1", "not a number"),
        ("0.003,NaN,1", "not a finite"),
        ("0.003,1", "'input' is missing"),
        ("0.001,1,1", "does not increase"),
        ("0.003,1e400,1", "not a finite"),
    ] {
        let text = format!("t,position,input\n0,0,1\n0.001,0,1\n0.002,0,1\n{line}\n0.004,0,1\n");
        let o = run_stdin(&STREAM_BACKWARD, text.as_bytes());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            o.status.success()
                && err.contains("line 5")
                && err.contains(needle)
                && !err.contains("panicked"),
            "{line}: {err}"
        );
        assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 5);
        let o = run_stdin(
            &["stream", "--a", "1", "--b", "1", "--strict"],
            text.as_bytes(),
        );
        assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("line 5"));
    }
    // A header without the columns, and empty input.
    let o = run_stdin(&["stream", "--a", "1", "--b", "1"], b"time,x\n0,1\n");
    assert!(
        !o.status.success()
            && String::from_utf8_lossy(&o.stderr).contains("the columns found are: time, x")
    );
    let o = run_stdin(&["stream", "--a", "1", "--b", "1"], b"");
    assert!(o.status.success() && o.stdout.is_empty());
}
