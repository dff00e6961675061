//! Simulated motor logs for the C example and the firmware, and the host's check of the
//! firmware's output.
//!
//! ```text
//! simulate_log csv [--rate HZ] [--seconds S] [--jitter J]         t,position,input CSV on stdout
//! simulate_log bin FILE [--rate HZ] [--seconds S] [--jitter J]    the same log as little-endian f64 triples
//! simulate_log check-firmware FILE OUTPUT [--window S]            the firmware's estimates against the host's
//! simulate_log bin32 FILE [--rate HZ] [--seconds S] [--jitter J] [--counts C]
//!                                                                 f32 triples (dt, dy, input), the position in encoder counts
//! simulate_log check-firmware32 FILE OUTPUT [--window S] [--capacity N]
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
//!
//! `bin32` is the log as a controller feeds the single-precision observer: each step
//! `dt = (t_k - t_(k-1))` rounded to f32 (0 for the first), the position quantised to `C`
//! counts per turn (default 8192) and `dy` the count difference times `2 pi / C` in f32, the
//! input in f32. `check-firmware32` runs the core's `FiniteMemoryF32` on it (ring `--capacity`,
//! default 411, as the firmware) and compares with the firmware's f32 bits: each number within
//! 1e-6 relative (of itself, or of a millionth of its column's largest; the M4F's FPU and
//! the host round every f32 operation the same way, IEEE 754 to nearest, and the same Rust
//! code runs on both, so the bits are expected equal). It also runs the f64 `WindowObserver` on
//! the same samples (times and positions summed from the steps in f64) and prints the RMS of
//! the f32-f64 velocity difference.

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
    counts: f64,
    capacity: usize,
}

fn parse(args: &[String]) -> Result<Opts, String> {
    let mut o = Opts {
        rate: 1000.0,
        seconds: 2.0,
        jitter: 0.2,
        window: 0.05,
        counts: 8192.0,
        capacity: 411,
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
            "--counts" => o.counts = v,
            "--capacity" => o.capacity = v as usize,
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
    let relative = |_: usize, a: f64, b: f64| (a - b).abs() / b.abs().max(a.abs()).max(1e-300);
    let (n, worst, equal_bits) = compare_lines(output, &host, relative, 1e-12)?;
    println!(
        "firmware = host on all {n} estimates of {} samples: max relative difference {worst:e}, {equal_bits} of {} numbers bit-identical",
        log.len(),
        3 * n
    );
    Ok(())
}

/// A number of the firmware's output: its bits in hex, and its value in f64 (exact).
trait Bits: Copy + PartialEq {
    fn from_hex(s: &str) -> Option<Self>;
    fn same_bits(self, other: Self) -> bool;
    fn wide(self) -> f64;
}

impl Bits for f64 {
    fn from_hex(s: &str) -> Option<Self> {
        u64::from_str_radix(s, 16).ok().map(f64::from_bits)
    }
    fn same_bits(self, other: Self) -> bool {
        self.to_bits() == other.to_bits()
    }
    fn wide(self) -> f64 {
        self
    }
}

impl Bits for f32 {
    fn from_hex(s: &str) -> Option<Self> {
        u32::from_str_radix(s, 16).ok().map(f32::from_bits)
    }
    fn same_bits(self, other: Self) -> bool {
        self.to_bits() == other.to_bits()
    }
    fn wide(self) -> f64 {
        self as f64
    }
}

/// The firmware's lines `E k velocity acceleration disturbance` in OUTPUT against the host's
/// estimates: each number within `bound` by `relative(output, firmware, host)` (0 where they
/// are equal), an estimate of the host's for every line and a line for every one. Returns the
/// lines, the largest relative difference and the bit-identical numbers.
fn compare_lines<T: Bits>(
    output: &str,
    host: &[Option<[T; 3]>],
    relative: impl Fn(usize, f64, f64) -> f64,
    bound: f64,
) -> Result<(usize, f64, usize), String> {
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
        let fw: Vec<T> = f[2..]
            .iter()
            .map(|x| T::from_hex(x))
            .collect::<Option<_>>()
            .ok_or_else(bad)?;
        let Some(Some(h)) = host.get(k) else {
            return Err(format!(
                "sample {k}: the firmware has an estimate, the host none"
            ));
        };
        seen[k] = true;
        n += 1;
        for j in 0..3 {
            let (a, b) = (fw[j].wide(), h[j].wide());
            let d = if fw[j] == h[j] {
                0.0
            } else {
                relative(j, a, b)
            };
            worst = worst.max(d);
            equal_bits += fw[j].same_bits(h[j]) as usize;
            if d.is_nan() || d > bound {
                return Err(format!(
                    "sample {k}, output {j}: firmware {a:e}, host {b:e} (relative difference {d:e})"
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
    Ok((n, worst, equal_bits))
}

/// The log as f32 steps, count increments and inputs.
fn single(log: &[[f64; 3]], counts: f64) -> Vec<[f32; 3]> {
    let q = 2.0 * std::f64::consts::PI / counts;
    let count = |y: f64| (y / q).round() as i64;
    (0..log.len())
        .map(|k| {
            let [t, y, u] = log[k];
            if k == 0 {
                return [0.0, 0.0, u as f32];
            }
            let [t0, y0, _] = log[k - 1];
            let dc = count(y) - count(y0);
            [(t - t0) as f32, dc as f32 * q as f32, u as f32]
        })
        .collect()
}

fn read_bin32(path: &str) -> Result<Vec<[f32; 3]>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{path}: {e}"))?;
    let f = |c: &[u8]| f32::from_le_bytes(c.try_into().expect("4 bytes"));
    Ok(bytes
        .chunks_exact(12)
        .map(|r| [f(&r[0..4]), f(&r[4..8]), f(&r[8..12])])
        .collect())
}

fn check_firmware32(bin: &str, output: &str, o: &Opts) -> Result<(), String> {
    use algobs::{FiniteMemoryF32, SlotF32};
    let log = read_bin32(bin)?;
    let step = (log[1][0] as f64 * 1e6).round() / 1e6;
    let params = MotorParams::new(61.14, 15.14, 0.0).expect("model");
    let config = FiniteMemoryConfig::new(params, o.window, step);
    let mut ring = vec![SlotF32::default(); o.capacity];
    let mut obs = FiniteMemoryF32::new(config, &mut ring[..]).map_err(|e| e.to_string())?;
    let host: Vec<Option<[f32; 3]>> = log
        .iter()
        .map(|&[dt, dy, u]| {
            obs.update(dt, dy, u)
                .map(|e| [e.velocity, e.acceleration, e.disturbance])
        })
        .collect();
    // The f64 observer on the same samples.
    let mut ring64 = vec![WindowSlot::default(); config.capacity()];
    let mut obs64 = WindowObserver::new(config, &mut ring64[..]).expect("config");
    let (mut t, mut y) = (0.0f64, 0.0f64);
    let double: Vec<Option<f64>> = log
        .iter()
        .map(|&[dt, dy, u]| {
            t += dt as f64;
            y += dy as f64;
            let e = obs64.update(Sample::new(t, y, u as f64));
            e.ready.then_some(e.velocity)
        })
        .collect();
    let mut scale = [0.0f32; 3];
    for h in host.iter().flatten() {
        for j in 0..3 {
            scale[j] = scale[j].max(h[j].abs());
        }
    }
    let relative = |j: usize, a: f64, b: f64| {
        (a - b).abs() / a.abs().max(b.abs()).max(1e-6 * scale[j] as f64).max(1e-30)
    };
    let (n, worst, equal_bits) = compare_lines(output, &host, relative, 1e-6)?;
    let (mut sq, mut sq64, mut m) = (0.0, 0.0, 0usize);
    for (h, d) in host.iter().zip(&double) {
        if let (Some(h), Some(d)) = (h, d) {
            sq += (h[0] as f64 - d).powi(2);
            sq64 += d * d;
            m += 1;
        }
    }
    println!(
        "firmware (f32) = host (f32) on all {n} estimates of {} samples: max relative difference {worst:e}, {equal_bits} of {} numbers bit-identical",
        log.len(),
        3 * n
    );
    println!(
        "f32 against f64 on the same samples: velocity RMS difference {:.3e} rad/s (RMS velocity {:.3}) over {m} estimates",
        (sq / m as f64).sqrt(),
        (sq64 / m as f64).sqrt()
    );
    Ok(())
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: simulate_log csv|bin FILE|bin32 FILE|check-firmware FILE OUTPUT|check-firmware32 FILE OUTPUT [options]";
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
        "bin32" => {
            let path = args.get(1).ok_or(usage)?;
            let o = parse(&args[2..])?;
            let bytes: Vec<u8> = single(&simulate(&o), o.counts)
                .iter()
                .flat_map(|r| r.iter().flat_map(|x| x.to_le_bytes()))
                .collect();
            std::fs::write(path, bytes).map_err(|e| format!("{path}: {e}"))
        }
        "check-firmware32" => {
            let (bin, output) = (args.get(1).ok_or(usage)?, args.get(2).ok_or(usage)?);
            check_firmware32(bin, output, &parse(&args[3..])?)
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
