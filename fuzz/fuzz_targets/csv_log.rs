//! The CSV log reader on arbitrary bytes: an error or a valid log, never a panic.
#![no_main]
use algobs_io::read::{parse_csv_with, BadSamples, Columns};
use algobs_io::pipeline::{prepare, Prep};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for policy in [BadSamples::Error, BadSamples::Restart] {
        if let Ok(log) = parse_csv_with("fuzz.csv", data, &Columns::default(), policy) {
            assert!(!log.is_empty());
            assert!(
                (1..log.len()).all(|k| log.stamp(k).since(&log.stamp(k - 1)) > 0.0),
                "time increases"
            );
            assert!(log.t.iter().all(|t| t.is_finite()));
            let _ = log.restarts(1e-3);
            let prep = Prep {
                policy,
                ..Prep::default()
            };
            if let Ok((prepared, _, _)) = prepare(&log, prep, "fuzz.csv", Some(0.1)) {
                assert_eq!(prepared.len(), log.len());
            }
        }
    }
});
