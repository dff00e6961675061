//! The MAT-file reader on arbitrary bytes (after a valid header, so the fuzzer gets past it).
#![no_main]
use algobs_io::read::{parse_mat_with, BadSamples, Columns};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = b"MATLAB 5.0 MAT-file, fuzz".to_vec();
    bytes.resize(116, b' ');
    bytes.extend([0u8; 8]);
    bytes.extend([0x00, 0x01, b'I', b'M']);
    bytes.extend_from_slice(data);
    let cols = Columns {
        time: "t".into(),
        position: "qm".into(),
        input: "vir".into(),
        ..Columns::default()
    };
    for policy in [BadSamples::Error, BadSamples::Restart] {
        if let Ok(log) = parse_mat_with("fuzz.mat", &bytes, &cols, policy) {
            assert!(log.t.windows(2).all(|w| w[1] > w[0]));
        }
    }
    // And the raw bytes, header included.
    let _ = parse_mat_with("fuzz.mat", data, &cols, BadSamples::Error);
});
