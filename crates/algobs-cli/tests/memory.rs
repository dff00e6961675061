//! Memory follows the data, never a setting or a declared size: each run's peak resident set
//! (getrusage of this process's children: the largest since the start, so one test in this
//! binary, each case checked against the limit as it runs).

mod common;
use common::*;
use nix::sys::resource::{getrusage, UsageWho};

/// The largest resident set of any child so far (KB).
fn peak_kb() -> i64 {
    getrusage(UsageWho::RUSAGE_CHILDREN).unwrap().max_rss()
}

fn check(name: &str, out: &Output, limit_mb: i64) {
    let kb = peak_kb();
    println!(
        "{name}: exit {:?}, peak so far {:.1} MB",
        out.status.code(),
        kb as f64 / 1024.0
    );
    assert!(kb <= limit_mb * 1024, "{name}: {kb} KB");
    assert!(out.status.code().is_some(), "{name}: killed by a signal");
}

#[test]
fn memory_is_set_by_the_data() {
    let dir = tempfile::tempdir().unwrap();
    let rows = simulate(&uniform(1000.0, 3.0), 0.0);
    let p = write(dir.path(), "log.csv", &exact_csv(&rows));
    let bytes = std::fs::read(&p).unwrap();
    // Two samples 20 ns apart at the start.
    let mut twice = rows.clone();
    twice.insert(1, [rows[0][0] + 2e-8, rows[0][1], rows[0][2], rows[0][3]]);
    let q = write(dir.path(), "twice.csv", &exact_csv(&twice));
    let o = estimate(&q, &[]);
    assert!(o.status.success());
    check("a first step of 20 ns", &o, 64);
    // A window of 1e7 samples at the given step, on 3 s of log.
    let o = run_stdin(
        &[
            "stream", "--a", "61.14", "--b", "15.14", "--window", "10000", "--step", "0.001",
        ],
        &bytes,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    check("stream --window 10000 --step 0.001", &o, 64);
    // A window far longer than the log: refused, without the window's memory.
    let o = estimate(&p, &["--window", "1e4"]);
    assert!(!o.status.success());
    check("estimate --window 1e4", &o, 64);
    // A 2 MB MAT-file declaring 2 GB of zeros.
    let bomb = dir.path().join("bomb.mat");
    std::fs::write(&bomb, mat_declaring_zeros(1 << 28)).unwrap();
    let size = std::fs::metadata(&bomb).unwrap().len();
    assert!(size < 3 << 20, "{size}");
    let o = run(&[
        "estimate",
        "--input",
        bomb.to_str().unwrap(),
        "--a",
        "1",
        "--b",
        "1",
        "--time-col",
        "t",
        "--position-col",
        "t",
        "--input-col",
        "t",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        !o.status.success() && err.contains("too big to read"),
        "{err}"
    );
    check("a 2 MB MAT-file declaring 2 GB", &o, 256);
}

/// A level-5 MAT-file with one compressed double vector `t` of `n` zeros.
fn mat_declaring_zeros(n: usize) -> Vec<u8> {
    use flate2::write::ZlibEncoder;
    let u32s = |v: &[u32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let mut body = u32s(&[6, 8, 6, 0]); // array flags: double
    body.extend(u32s(&[5, 8, n as u32, 1])); // dimensions n x 1
    body.extend(u32s(&[1, 1]));
    body.extend(b"t\0\0\0\0\0\0\0"); // name, padded
    body.extend(u32s(&[9, (8 * n) as u32])); // the real part: doubles
    let mut z = ZlibEncoder::new(Vec::new(), flate2::Compression::best());
    z.write_all(&u32s(&[14, (body.len() + 8 * n) as u32]))
        .unwrap();
    z.write_all(&body).unwrap();
    let zeros = vec![0u8; 1 << 20];
    for _ in 0..(8 * n) >> 20 {
        z.write_all(&zeros).unwrap();
    }
    let data = z.finish().unwrap();
    let mut file = format!("{:<116}", "MATLAB 5.0 MAT-file, zeros").into_bytes();
    file.extend([0u8; 8]);
    file.extend(0x0100u16.to_le_bytes());
    file.extend(b"IM");
    file.extend(u32s(&[15, data.len() as u32]));
    file.extend(data);
    file
}
