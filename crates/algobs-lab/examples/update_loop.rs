//! `update` in a loop, for instruction counts: `valgrind --tool=callgrind target/release/examples/update_loop N`.
use algobs::{FiniteMemoryConfig, FiniteMemoryObserver, MotorParams, StateEstimator};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100_000);
    let samples = algobs_lab::bench::synthetic_log(n);
    let mut o = FiniteMemoryObserver::new(FiniteMemoryConfig::new(MotorParams::PAPER, 0.1, 1e-3))
        .expect("valid");
    let mut acc = 0.0;
    for s in &samples {
        acc += o.update(*s).velocity;
    }
    println!("{acc}");
}
