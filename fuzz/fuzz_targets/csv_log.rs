//! The CSV log reader on arbitrary bytes: an error or a valid log, never a panic.
#![no_main]
use algobs_lab::log::{parse_csv_with, BadSamples, Columns};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for policy in [BadSamples::Error, BadSamples::Restart] {
        if let Ok(log) = parse_csv_with("fuzz.csv", data, &Columns::default(), policy) {
            assert!(!log.is_empty());
            assert!(log.t.windows(2).all(|w| w[1] > w[0]), "time increases");
            assert!(log.t.iter().all(|t| t.is_finite()));
            let _ = log.check("fuzz.csv", policy);
            let _ = log.restarts();
        }
    }
});
