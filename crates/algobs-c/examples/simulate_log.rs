//! Simulated motor logs for the C example and the firmware, and the host's check of the
//! firmware's output.
//!
//! ```text
//! simulate_log csv [--rate HZ] [--seconds S] [--jitter J]         t,position,input CSV on stdout
//! simulate_log bin FILE [--rate HZ] [--seconds S] [--jitter J]    the same log as little-endian f64 triples
//! simulate_log check-firmware FILE OUTPUT [--window S]            the firmware's estimates against the host's
//! ```
//!
//! The log: the paper's motor (A = 61.14, B = 15.14, Coulomb mu = 2) driven by
//! `V = 3 sin(2 pi 2 t)` (reversals every 0.25 s), position noise 1e-4 rad, sampled at `--rate`
//! (default 1000 Hz) with each step scaled by a uniform factor in `[1 - J, 1 + J]` (default
//! J = 0.2: the stamps are the truth, and the uniform fast path of `algobs estimate` stays
//! off, so the CLI and the C API compute the same sums).
//!
//! `check-firmware` runs the core's `WindowObserver` (f64, the firmware's configuration: the
//! model without friction, `--window` default 0.05 s, the nominal step the log's rate) on the
//! log FILE and compares every estimate with the firmware's lines `E k velocity acceleration
//! disturbance` (f64 bits in hex) in OUTPUT: exit 0 when each is within 1e-12 relative (the
//! Cortex-M4F's software double is IEEE-exact, and the same Rust code runs on both, so the
//! bits are expected equal; the maximum difference is printed).

use algobs::{FiniteMemoryConfig, MotorParams, Sample, StateEstimator, WindowObserver, WindowSlot};
use algobs_io::sim::simulate::{jittered_times, open_loop_at};
use algobs_io::sim::{Plant, Signal};
use std::io::Write;
use std::process::ExitCode;

struct Opts {
    rate: f64,
    seconds: f64,
    jitter: f64,
    window: f64,
}

fn parse(args: &[String]) -> Result<Opts, String> {
    let mut o = Opts {
        rate: 1000.0,
        seconds: 2.0,
        jitter: 0.2,
        window: 0.05,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let v: f64 = it
            .next()
            .ok_or(format!("{a} needs a value"))?
            .parse()
            .map_err(|e| format!("{a}: {e}"))?;
        match a.as_str() {
            "--rate" => o.rate = v,
            "--seconds" => o.seconds = v,
            "--jitter" => o.jitter = v,
            "--window" => o.window = v,
            _ => return Err(format!("unknown option {a}")),
        }
    }
    Ok(o)
}

fn simulate(o: &Opts) -> Vec<[f64; 3]> {
    let params = MotorParams::new(61.14, 15.14, 2.0).expect("the paper's motor");
    let input = Signal::Sine {
        offset: 0.0,
        amplitude: 3.0,
        frequency: 2.0,
        phase: 0.0,
    };
    let times = jittered_times(1.0 / o.rate, o.seconds, o.jitter, 0.0, 7);
    let traj = open_loop_at(&Plant::new(params), &input, &times, [0.0, 0.0], 4, 1e-4, 1);
    (0..traj.t.len())
        .map(|k| [traj.t[k], traj.measured[k], traj.input[k]])
        .collect()
}

fn read_bin(path: &str) -> Result<Vec<[f64; 3]>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{path}: {e}"))?;
    let f = |c: &[u8]| f64::from_le_bytes(c.try_into().expect("8 bytes"));
    Ok(bytes
        .chunks_exact(24)
        .map(|r| [f(&r[0..8]), f(&r[8..16]), f(&r[16..24])])
        .collect())
}

/// The host's estimates on the log, as the firmware computes them (None: not ready).
fn host_estimates(log: &[[f64; 3]], window: f64) -> Vec<Option<[f64; 3]>> {
    let step = log[1][0] - log[0][0];
    let step = (step * 1e6).round() / 1e6;
    let params = MotorParams::new(61.14, 15.14, 0.0).expect("model");
    let config = FiniteMemoryConfig::new(params, window, step);
    let mut ring = vec![WindowSlot::default(); config.capacity()];
    let mut obs = WindowObserver::new(config, &mut ring[..]).expect("config");
    log.iter()
        .map(|&[t, y, u]| {
            let e = obs.update(Sample::new(t, y, u));
            e.ready
                .then(|| [e.velocity, e.acceleration, e.disturbance.unwrap_or(0.0)])
        })
        .collect()
}

fn check_firmware(bin: &str, output: &str, o: &Opts) -> Result<(), String> {
    let log = read_bin(bin)?;
    let host = host_estimates(&log, o.window);
    let text = std::fs::read_to_string(output).map_err(|e| format!("{output}: {e}"))?;
    let mut seen = vec![false; host.len()];
    let (mut n, mut worst, mut equal_bits) = (0usize, 0.0f64, 0usize);
    for line in text.lines().filter(|l| l.starts_with("E ")) {
        let f: Vec<&str> = line.split_whitespace().collect();
        let bad = || format!("{output}: bad line {line:?}");
        if f.len() != 5 {
            return Err(bad());
        }
        let k: usize = f[1].parse().map_err(|_| bad())?;
        let mut fw = [0.0; 3];
        for (j, x) in fw.iter_mut().enumerate() {
            *x = f64::from_bits(u64::from_str_radix(f[2 + j], 16).map_err(|_| bad())?);
        }
        let Some(Some(h)) = host.get(k) else {
            return Err(format!(
                "sample {k}: the firmware has an estimate, the host none"
            ));
        };
        seen[k] = true;
        n += 1;
        for j in 0..3 {
            let d = (fw[j] - h[j]).abs() / h[j].abs().max(fw[j].abs()).max(1e-300);
            let d = if fw[j] == h[j] { 0.0 } else { d };
            worst = worst.max(d);
            equal_bits += (fw[j].to_bits() == h[j].to_bits()) as usize;
            if d.is_nan() || d > 1e-12 {
                return Err(format!(
                    "sample {k}, output {j}: firmware {:e}, host {:e} (relative difference {d:e})",
                    fw[j], h[j]
                ));
            }
        }
    }
    let missing = host
        .iter()
        .zip(&seen)
        .filter(|(h, s)| h.is_some() && !**s)
        .count();
    if missing > 0 || n == 0 {
        return Err(format!(
            "{missing} host estimates have no firmware line ({n} lines)"
        ));
    }
    println!(
        "firmware = host on all {n} estimates of {} samples: max relative difference {worst:e}, {equal_bits} of {} numbers bit-identical",
        log.len(),
        3 * n
    );
    Ok(())
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: simulate_log csv|bin FILE|check-firmware FILE OUTPUT [options]";
    let mode = args.first().ok_or(usage)?.as_str();
    let out = std::io::stdout();
    match mode {
        "csv" => {
            let o = parse(&args[1..])?;
            let mut w = std::io::BufWriter::new(out.lock());
            let io = |e: std::io::Error| e.to_string();
            writeln!(w, "t,position,input").map_err(io)?;
            for [t, y, u] in simulate(&o) {
                writeln!(w, "{t},{y},{u}").map_err(io)?;
            }
            w.flush().map_err(io)
        }
        "bin" => {
            let path = args.get(1).ok_or(usage)?;
            let o = parse(&args[2..])?;
            let bytes: Vec<u8> = simulate(&o)
                .iter()
                .flat_map(|r| r.iter().flat_map(|x| x.to_le_bytes()))
                .collect();
            std::fs::write(path, bytes).map_err(|e| format!("{path}: {e}"))
        }
        "check-firmware" => {
            let (bin, output) = (args.get(1).ok_or(usage)?, args.get(2).ok_or(usage)?);
            check_firmware(bin, output, &parse(&args[3..])?)
        }
        _ => Err(usage.into()),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("simulate_log: {e}");
            ExitCode::FAILURE
        }
    }
}
