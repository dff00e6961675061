//! The time base decides no number in silence: a first sample that came early, two samples at
//! once, a `--step` that is wrong, a time stamp glitched ahead under `--on-bad-sample restart`.
//! The logs come from the lab's Dormand-Prince integrator (independent of the estimators'
//! exact sampled model) with white position noise.

mod common;
use common::*;

/// `rows` with Gaussian position noise of `sigma` (Box-Muller on [`Rng`]).
fn noisy(rows: &[[f64; 4]], sigma: f64, seed: u64) -> Vec<[f64; 4]> {
    let mut rng = Rng(seed);
    rows.iter()
        .map(|r| {
            let (u1, u2) = (rng.next().max(1e-300), rng.next());
            let g = (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos();
            [r[0], r[1] + sigma * g, r[2], r[3]]
        })
        .collect()
}

/// Full-precision rows (`{:?}` prints the shortest round-trip digits).
fn text(rows: &[[f64; 4]]) -> String {
    csv(rows
        .iter()
        .map(|r| format!("{:?},{:?},{:?}", r[0], r[1], r[2])))
}

/// Velocity RMS against the truth over the rows at `t >= from` (every one estimated).
fn rms_from(out: &Output, truth: &[[f64; 4]], from: f64) -> f64 {
    assert_eq!(
        fields(&String::from_utf8_lossy(&out.stdout)).len(),
        truth.len()
    );
    velocity_rms(out, truth, 1.0, from)
}

fn log_1khz() -> Vec<[f64; 4]> {
    noisy(&simulate(&uniform(1000.0, 3.0), 0.0), 1e-3, 11)
}

#[test]
fn a_first_sample_that_came_early_changes_nothing_after_it() {
    let dir = tempfile::tempdir().unwrap();
    let rows = log_1khz();
    let plain = write(dir.path(), "plain.csv", &text(&rows));
    let mut early = rows.clone();
    early.insert(0, [-0.025, rows[0][1], rows[0][2], 0.0]);
    let early_p = write(dir.path(), "early.csv", &text(&early));
    let base = rms_from(&estimate(&plain, &[]), &rows, 0.3);
    let with = rms_from(&estimate(&early_p, &[]), &early, 0.3);
    stream_equals_estimate(&early_p, &[]);
    println!("velocity RMS after 0.3 s: {base:.4e} without the early row, {with:.4e} with it");
    assert!(with <= 1.15 * base, "{with} against {base}");
}

#[test]
fn two_samples_at_once_do_not_size_the_window() {
    let dir = tempfile::tempdir().unwrap();
    let rows = log_1khz();
    let mut twice = rows.clone();
    twice.insert(1, [rows[0][0] + 2e-8, rows[0][1], rows[0][2], rows[0][3]]);
    let p = write(dir.path(), "twice.csv", &text(&twice));
    let rms = rms_from(&estimate(&p, &[]), &twice, 0.3);
    println!("velocity RMS after 0.3 s with a first step of 20 ns: {rms:.4e}");
    assert!(rms <= 0.02, "{rms}");
    // The other estimators' default gap (50 first steps) does not come from the 20 ns either.
    let o = estimate(&p, &["--window", "inf"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_step_given_too_long_changes_no_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let rows = noisy(&simulate(&uniform(10_000.0, 2.0), 0.0), 1e-3, 5);
    let p = std::fs::read(write(dir.path(), "k10.csv", &text(&rows))).unwrap();
    let run = |extra: &[&str]| {
        let mut a = vec!["stream", "--a", "61.14", "--b", "15.14"];
        a.extend_from_slice(extra);
        run_stdin(&a, &p)
    };
    let (plain, given) = (run(&[]), run(&["--step", "0.002"]));
    let (r0, r1) = (rms_from(&plain, &rows, 0.3), rms_from(&given, &rows, 0.3));
    println!("stream at 10 kHz: velocity RMS {r0:.4e}, with --step 0.002 {r1:.4e}");
    assert!(r1 <= 1.15 * r0 && r0 <= 1.15 * r1, "{r1} against {r0}");
}

#[test]
fn a_stamp_glitched_ahead_is_one_bad_row_under_restart() {
    let dir = tempfile::tempdir().unwrap();
    let rows = log_1khz();
    assert_eq!(rows.len(), 3001);
    let mut glitched = rows.clone();
    // Row 1200 (1-based, line 1201 of the file) at t = 1e9.
    glitched[1199][0] = 1e9;
    let p = write(dir.path(), "glitch.csv", &text(&glitched));
    let restart = ["--on-bad-sample", "restart"];
    let out = stream_equals_estimate(&p, &restart);
    let lines: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(lines.len(), 3001);
    // Every row from 1.5 s on is estimated, as accurately as without the glitch.
    let (mut s, mut n) = (0.0, 0);
    for (l, r) in lines.iter().zip(&rows) {
        let f: Vec<&str> = l.split(',').collect();
        if r[0] >= 1.5 {
            assert_eq!(f[5], "1", "{l}");
            let e = f[3].parse::<f64>().unwrap() - r[3];
            s += e * e;
            n += 1;
        }
    }
    let rms = (s / n as f64).sqrt();
    println!("velocity RMS from 1.5 s with a stamp at 1e9: {rms:.4e}");
    assert!(rms <= 0.03, "{rms}");
    // The glitched row and the next are flagged (the estimators restart after the glitch).
    assert!(lines[1199].ends_with(",1") && lines[1200].ends_with(",1"));
    let o = estimate(&p, &restart);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("1 bad sample(s)"), "{err}");
    // Without the option, the log is refused at the row after the glitch.
    let o = estimate(&p, &[]);
    assert!(!o.status.success());
}

#[test]
fn a_time_that_does_not_increase_is_a_bad_row_under_restart() {
    let dir = tempfile::tempdir().unwrap();
    let rows = log_1khz();
    let mut back = rows.clone();
    back[999][0] = back[998][0]; // a repeated stamp
    back[1999][0] = 0.5; // a stamp from the past
    let p = write(dir.path(), "back.csv", &text(&back));
    let out = stream_equals_estimate(&p, &["--on-bad-sample", "restart"]);
    let lines: Vec<&str> = out.lines().skip(1).collect();
    assert_eq!(lines.len(), 3001);
    for k in [999, 1999] {
        let f: Vec<&str> = lines[k].split(',').collect();
        assert_eq!((f[5], f[7]), ("0", "1"), "{}", lines[k]);
    }
    let last: Vec<&str> = lines[3000].split(',').collect();
    assert_eq!(last[5], "1");
}
