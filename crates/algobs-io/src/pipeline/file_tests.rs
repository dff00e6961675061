//! The streamed path against the whole-log path on random logs: the fast reader, the echoed
//! texts, the threads and the byte formatting of [`estimate_csv`] against the general reader
//! (the `csv` crate and `str::parse`), [`super::super::run`] and [`super::super::write_rows`]
//! (`String`s by `write::push_number`), byte for byte.

use super::*;
use crate::pipeline::{write_rows, Prep};
use crate::read::csv::general_rows;
use crate::read::{source, Log};
use crate::run::{EstimateOptions, EstimatorKind};

struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % n
    }
}

/// A number's text in one of the forms a log may hold: short, full precision (ryu's), too
/// many digits, an exponent, a sign, zeros before or after.
fn text(rng: &mut Rng, x: f64) -> String {
    match rng.below(12) {
        0..=3 => format!("{}", (x * 1e4).round() / 1e4),
        4..=6 => crate::write::number(x),
        7 => format!("{x:.17}"),
        8 => format!("{x:e}"),
        9 if x >= 0.0 => format!("+{x}"),
        10 => format!("{x:.3}0"),
        _ => format!("{:.19}", x / 7.0),
    }
}

fn log(rng: &mut Rng, rows: usize) -> String {
    let mut s = String::from(if rng.below(2) == 0 {
        "t,position,input\n"
    } else {
        "t,position,input\r\n"
    });
    let (mut t, mut x, mut v) = (rng.below(1000) as f64 * 1e-3, 0.0, 0.0);
    for _ in 0..rows {
        t += 1e-3;
        let u = (rng.below(2000) as f64 - 1000.0) * 1e-3;
        v += 1e-3 * (61.14 * u - 15.14 * v);
        x += 1e-3 * v;
        let t_text = if rng.below(3) == 0 {
            crate::write::number(t)
        } else {
            format!("{}", (t * 1e3).round() / 1e3)
        };
        let end = if s.ends_with("\r\n") { "\r\n" } else { "\n" };
        s += &format!("{t_text},{},{}{end}", text(rng, x), text(rng, u));
    }
    s
}

fn streamed(text: &str, options: EstimateOptions) -> Result<Vec<u8>, String> {
    let src = source::Source {
        name: "log".into(),
        format: source::Format::Csv,
        gzip: false,
        reader: Box::new(std::io::Cursor::new(text.as_bytes().to_vec())),
        size: None,
    };
    let pipe = Pipeline::new(options, Prep::default(), "log");
    let mut out = Vec::new();
    let (mut each, mut progress) = (|_: &LogRow, _: &Output| {}, |_: Progress| {});
    let columns = Columns::default();
    estimate_csv(
        src,
        &columns,
        BadSamples::Error,
        pipe,
        None,
        &mut out,
        &mut each,
        &mut progress,
    )
    .map_err(|e| e.to_string())?;
    Ok(out)
}

fn whole(text: &str, options: EstimateOptions) -> Result<Vec<u8>, String> {
    let columns = Columns::default();
    let mut rows = general_rows("log", text.as_bytes(), &columns, BadSamples::Error)
        .map_err(|e| e.to_string())?;
    let mut log = Log::default();
    while let Some(r) = rows.next_row().map_err(|e| e.to_string())? {
        log.t.push(r.t);
        log.stamp.push(r.stamp);
        log.position.push(r.position);
        log.input.push(r.input);
        log.line.push(r.line);
    }
    let (outputs, pipe) =
        super::super::run(&log, options, Prep::default(), "log").map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    write_rows(&mut out, &pipe, &log, &outputs, None).map_err(|e| e.to_string())?;
    Ok(out)
}

#[test]
fn streamed_bytes_are_the_whole_log_paths() {
    let mut rng = Rng(0x0123_4567_89AB_CDEF);
    let model = algobs::MotorParams::new(61.14, 15.14, 0.0).unwrap();
    let options = EstimateOptions::new(EstimatorKind::FiniteMemory { window: 0.05 }, model);
    for k in 0..40 {
        // Some over a chunk, most shorter.
        let rows = if k % 8 == 0 {
            20_000
        } else {
            50 + rng.below(3000) as usize
        };
        let text = log(&mut rng, rows);
        let want = whole(&text, options);
        let ready = want
            .as_ref()
            .map(|w| w.windows(3).filter(|w| w == b",1,").count());
        assert!(ready.is_ok_and(|n| n > rows / 2), "{ready:?}");
        assert_eq!(streamed(&text, options), want, "log {k}");
    }
}
