//! Shared helpers of the command-line tests: the independent integrator's logs, CSV writing,
//! running the binary (on arguments, on stdin, on an output folder) and reading its results.
#![allow(dead_code, unused_imports)]

pub use algobs_lab::ode::dormand_prince_step;
pub use std::f64::consts::PI;
pub use std::io::Write;
pub use std::path::{Path, PathBuf};
pub use std::process::{Command, Output, Stdio};

pub const A: f64 = 61.14;
pub const B: f64 = 15.14;
/// 2 pi / 4096: radians per count of a 4096-count encoder.
pub const COUNT: &str = "0.0015339807878856412";

pub fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_algobs"))
}

pub fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run algobs")
}

/// `algobs ARGS --out DIR` into a new temporary folder, which must succeed: the folder (it
/// lives as long as the value), DIR (`name` in it) and stdout.
pub fn run_out(args: &[&str], name: &str) -> (tempfile::TempDir, PathBuf, String) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join(name);
    let o = run(&[args, &["--out", out.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (dir, out, String::from_utf8(o.stdout).unwrap())
}

/// A JSON file.
pub fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

pub fn run_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = bin()
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run algobs");
    let mut stdin = child.stdin.take().unwrap();
    let input = input.to_vec();
    let writer = std::thread::spawn(move || {
        let _ = stdin.write_all(&input);
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    out
}

pub fn input(t: f64) -> f64 {
    0.5 + 0.3 * (2.0 * PI * 2.0 * t).sin()
}

/// The motor at the given times (from rest at `times[0]`, position `theta0`): rows of
/// `(t, theta, input, velocity)`.
pub fn simulate(times: &[f64], theta0: f64) -> Vec<[f64; 4]> {
    let mut f = |t: f64, x: &[f64; 2]| [x[1], A * input(t) - B * x[1]];
    let mut x = [theta0, 0.0];
    let mut rows = Vec::with_capacity(times.len());
    for (k, &t) in times.iter().enumerate() {
        if k > 0 {
            let t0 = times[k - 1];
            let h = (t - t0) / 20.0;
            for j in 0..20 {
                x = dormand_prince_step(&mut f, t0 + j as f64 * h, &x, h);
            }
        }
        rows.push([t, x[0], input(t), x[1]]);
    }
    rows
}

pub fn uniform(rate: f64, duration: f64) -> Vec<f64> {
    let n = (duration * rate).round() as usize;
    (0..=n).map(|k| k as f64 / rate).collect()
}

/// A small deterministic generator (SplitMix64) for jitter and drops.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

pub fn csv(rows: impl IntoIterator<Item = String>) -> String {
    let mut s = String::from("t,position,input\n");
    for r in rows {
        s += &r;
        s.push('\n');
    }
    s
}

/// Plain `{}` rows.
pub fn exact_csv(rows: &[[f64; 4]]) -> String {
    csv(rows.iter().map(|r| format!("{},{},{}", r[0], r[1], r[2])))
}

pub fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The EMPS benchmark's data set, `../shared` beside the checkout.
pub fn emps() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/emps/DATA_EMPS.mat")
}

/// The EMPS file, or `None` (with a message) when `../shared` is not beside the checkout.
pub fn emps_or_skip(test: &str) -> Option<PathBuf> {
    let p = emps();
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "skipped {test}: the EMPS data set {} was not found",
            p.display()
        );
        None
    }
}

/// The EMPS file's columns and input model.
pub const EMPS_COLS: [&str; 8] = [
    "--time-col",
    "t",
    "--position-col",
    "qm",
    "--input-col",
    "vir",
    "--input-model",
    "hold",
];

/// One parsed output row: the fields as text.
pub fn fields(out: &str) -> Vec<Vec<String>> {
    out.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// `estimate --input INPUT` on the paper's motor (`--a 61.14 --b 15.14`), then `extra`.
pub fn estimate_args<'a>(input: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut args = vec!["estimate", "--input", input, "--a", "61.14", "--b", "15.14"];
    args.extend_from_slice(extra);
    args
}

pub fn estimate(p: &Path, extra: &[&str]) -> Output {
    run(&estimate_args(p.to_str().unwrap(), extra))
}

/// `stream` with A = B = 1 and the backward difference (an estimate from the second row on).
pub const STREAM_BACKWARD: [&str; 7] = [
    "stream",
    "--a",
    "1",
    "--b",
    "1",
    "--estimator",
    "backward-difference",
];

/// The max velocity error after `from` seconds (of the true time), and the number of rows
/// compared; every row from `from` on must have an estimate.
pub fn max_velocity_error(out: &Output, truth: &[[f64; 4]], from: f64) -> (f64, usize) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = fields(&String::from_utf8_lossy(&out.stdout));
    assert_eq!(rows.len(), truth.len());
    let mut worst = 0f64;
    let mut n = 0;
    let t0 = truth[0][0];
    for (f, r) in rows.iter().zip(truth) {
        if r[0] - t0 < from {
            continue;
        }
        assert_eq!(f[5], "1", "no estimate at t = {}", r[0]);
        worst = worst.max((f[3].parse::<f64>().unwrap() - r[3]).abs());
        n += 1;
    }
    (worst, n)
}

pub fn velocity_rms(out: &Output, truth: &[[f64; 4]], scale: f64, from: f64) -> f64 {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = fields(&String::from_utf8_lossy(&out.stdout));
    let (mut s, mut n) = (0.0, 0);
    for (f, r) in rows.iter().zip(truth) {
        if r[0] < from {
            continue;
        }
        assert_eq!(f[5], "1", "no estimate at t = {}", r[0]);
        let e = f[3].parse::<f64>().unwrap() - r[3] * scale;
        s += e * e;
        n += 1;
    }
    (s / n as f64).sqrt()
}

/// Encoder counts of the motor from `theta0` over `duration` s at 1 kHz.
pub fn counts(duration: f64, theta0: f64) -> (Vec<[f64; 4]>, Vec<i64>) {
    let truth = simulate(&uniform(1000.0, duration), theta0);
    let c = truth
        .iter()
        .map(|r| (r[1] * 4096.0 / (2.0 * PI)).round() as i64)
        .collect();
    (truth, c)
}

/// Run `stream` on the file's bytes with the same options as `estimate`; both must succeed
/// and give the same bytes. Returns estimate's stdout.
pub fn stream_equals_estimate(p: &Path, extra: &[&str]) -> String {
    let est = estimate(p, extra);
    assert!(
        est.status.success(),
        "{}",
        String::from_utf8_lossy(&est.stderr)
    );
    let mut args = vec!["stream", "--a", "61.14", "--b", "15.14"];
    args.extend_from_slice(extra);
    let st = run_stdin(&args, &std::fs::read(p).unwrap());
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert_eq!(
        String::from_utf8(st.stdout).unwrap(),
        String::from_utf8(est.stdout.clone()).unwrap(),
        "{extra:?}"
    );
    // The same warnings too.
    assert_eq!(
        String::from_utf8_lossy(&st.stderr).replace("stdin", "LOG"),
        String::from_utf8_lossy(&est.stderr).replace(p.to_str().unwrap(), "LOG"),
    );
    String::from_utf8(est.stdout).unwrap()
}
