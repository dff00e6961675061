//! `estimate` streams a CSV file (without --identify, with or without --plot): the same bytes
//! as the whole-log path of the library, and an error late in the file leaves no output file.

mod common;
use common::*;

#[test]
fn the_streamed_and_the_whole_log_paths_write_the_same_bytes() {
    use algobs_io::pipeline::{self, Prep};
    use algobs_io::read::{read_log_with, BadSamples, Columns};
    use algobs_io::run::{EstimateOptions, EstimatorKind};
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng(7);
    let mut t = 0.0;
    let times: Vec<f64> = (0..3000)
        .map(|_| {
            t += 1e-3 * (0.8 + 0.4 * rng.next());
            t
        })
        .collect();
    let p = write(dir.path(), "log.csv", &exact_csv(&simulate(&times, 3.0)));
    let model = algobs::MotorParams::new(A, B, 0.0).unwrap();
    let fm = EstimatorKind::FiniteMemory { window: 0.1 };
    for (extra, kind, policy) in [
        (&[][..], fm, BadSamples::Error),
        (&["--on-bad-sample", "restart"][..], fm, BadSamples::Restart),
        (
            &["--estimator", "algebraic"][..],
            EstimatorKind::Algebraic,
            BadSamples::Error,
        ),
    ] {
        let out = dir.path().join("streamed.csv");
        let svg = dir.path().join("fig.svg");
        let mut a = vec![
            "--output",
            out.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
        ];
        a.extend_from_slice(extra);
        let o = estimate(&p, &a);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(std::fs::metadata(&svg).unwrap().len() > 1000);
        // The whole log through the library's path.
        let log = read_log_with(&p, &Columns::default(), policy).unwrap();
        let prep = Prep {
            policy,
            ..Prep::default()
        };
        let (rows, pipe) =
            pipeline::run(&log, EstimateOptions::new(kind, model), prep, "x").unwrap();
        let mut whole = Vec::new();
        pipeline::write_rows(&mut whole, &pipe, &log, &rows, None).unwrap();
        assert_eq!(std::fs::read(&out).unwrap(), whole, "{extra:?}");
    }
}

#[test]
fn an_error_late_in_the_file_leaves_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let mut text = exact_csv(&simulate(&uniform(1000.0, 20.0), 0.0));
    text += "20.5,1,abc\n";
    let p = write(dir.path(), "log.csv", &text);
    let out = dir.path().join("out.csv");
    let o = estimate(&p, &["--output", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("line 20003") && err.contains("abc"), "{err}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}
