//! The fast path against `str::parse`, [`Stamp::parse`] and the general reader, on random
//! texts.

use super::*;
use crate::read::csv::general_rows;
use crate::read::decimal::{checked, divided};
use crate::read::{BadSamples, Columns, CsvRows, LogError, LogRow};

/// A small random generator (xorshift).
struct Rng(u64);

impl Rng {
    fn below(&mut self, n: u64) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0 % n
    }

    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.below(xs.len() as u64) as usize]
    }

    fn digits(&mut self, n: u64) -> String {
        (0..n)
            .map(|_| char::from(b'0' + self.below(10) as u8))
            .collect()
    }

    /// A number's text: short, full precision, exponents, signs, odd forms.
    fn number(&mut self) -> String {
        match self.below(10) {
            0 => format!("{}", self.below(1000) as f64 / 1000.0),
            1 => format!("{}", f64::from_bits(self.0 >> 2) * 1e-300),
            2 => {
                let x = (self.below(1 << 53) as f64) / (1u64 << self.below(60)) as f64;
                format!("{x}")
            }
            3 => format!("{:e}", self.below(1 << 40) as f64 * 1e-9),
            _ => {
                let sign = self.pick(&["", "", "-", "+"]);
                let int = {
                    let n = self.below(22);
                    self.digits(n)
                };
                let frac = match self.below(4) {
                    0 => String::new(),
                    _ => {
                        let n = self.below(25);
                        format!(".{}", self.digits(n))
                    }
                };
                let exp = match self.below(8) {
                    0 => format!("e{}", self.below(40) as i64 - 20),
                    _ => String::new(),
                };
                format!("{sign}{int}{frac}{exp}")
            }
        }
    }
}

#[test]
fn numbers_are_str_parse_and_stamps_are_stamp_parse() {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let mut plain = 0;
    for k in 0..400_000 {
        let mut text = rng.number();
        if k % 7 == 0 {
            text = format!(" {text}\t");
        }
        let end = if k % 3 == 0 { "\r\n" } else { "\n" };
        // (More bytes after the line end, or not: digits are read eight bytes at a time.)
        let line = format!("{text}{end}{}", &"0123456789"[..k % 11]);
        let b = line.as_bytes();
        let len = text.len() + end.len();
        let want = text.trim().parse::<f64>().ok().filter(|v| v.is_finite());
        let mut row = Parsed::default();
        let got = number(b, 0, b',', 0, &mut row);
        match (want, got) {
            (None, None) => {}
            (Some(v), Some(end)) => {
                assert!(matches!(end, Stop::Line(e, _) if e == len - 1), "{text:?}");
                assert_eq!(row.values[0].to_bits(), v.to_bits(), "{text:?}");
                let t = text.trim();
                assert_eq!(&line[row.texts[0].0..row.texts[0].1], t, "{text:?}");
                // (The fast path also takes the texts of 16 and 17 digits that are.)
                if crate::write::is_shortest(t) {
                    assert!(row.shortest, "{text:?}");
                }
                if row.shortest {
                    assert_eq!(crate::write::number(v), t, "{text:?}");
                }
                let s = Stamp::parse(t, v);
                assert_eq!(row.stamp.int, s.int, "{text:?}");
                assert_eq!(row.stamp.frac.to_bits(), s.frac.to_bits(), "{text:?}");
                plain += usize::from(!t.contains(['e', 'E']));
            }
            (w, _) => panic!("{text:?}: {w:?} {:?}", row.values[0]),
        }
    }
    assert!(plain > 200_000, "{plain}");
}

#[test]
fn big_mantissas_divide_as_str_parse() {
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    for n in 0..2_000_000u64 {
        // Mantissas over 2^53 of up to 19 digits, near ties and powers too.
        let mut m = (1 << 53) + 1 + rng.below(u64::MAX - (1 << 53) - 1);
        if n % 4 == 0 {
            m = (1 << 53) + rng.below(1 << 20) * (1 + rng.below(1 << 30));
        }
        if m >= 10_000_000_000_000_000_000 {
            m /= 10;
        }
        let k = rng.below(23) as usize;
        let text = format!("{m}e-{k}");
        let want: f64 = text.parse().unwrap();
        assert_eq!(exact(m, k).to_bits(), want.to_bits(), "{text}");
        assert_eq!(divided(m, k).to_bits(), want.to_bits(), "{text}");
        assert_eq!(checked(m, k).0.to_bits(), want.to_bits(), "{text}");
        assert_eq!(corrected(m, k), checked(m, k), "{text}");
        let small = m >> (11 + rng.below(50));
        let text = format!("{small}e-{k}");
        assert_eq!(
            exact(small, k).to_bits(),
            text.parse::<f64>().unwrap().to_bits()
        );
        assert_eq!(
            checked(small.max(1), k).0,
            format!("{}e-{k}", small.max(1)).parse().unwrap()
        );
        assert_eq!(corrected(small.max(1), k), checked(small.max(1), k));
    }
    // Exact ties and their neighbours: odd multiples of 5^k just over 2^53 and 2^54.
    for k in 0..4u32 {
        for j in 0..4000u64 {
            for t in [(1u64 << 53) + j, (1 << 54) + j] {
                let m = t * 5u64.pow(k);
                let text = format!("{m}e-{k}");
                let want: f64 = text.parse().unwrap();
                assert_eq!(divided(m, k as usize).to_bits(), want.to_bits(), "{text}");
                assert_eq!(corrected(m, k as usize), checked(m, k as usize), "{text}");
            }
        }
    }
}

#[test]
fn echoed_texts_are_what_number_prints() {
    // Texts of 16 and 17 digits: ryu's (the shortest, to echo) and others near them (a digit
    // off, one more, one less), read as the fast path does: taken as echoed only where
    // `write::number` prints them.
    let mut rng = Rng(0x5851_F42D_4C95_7F2D);
    let significant = |t: &str| t.replace('.', "").trim_start_matches('0').len();
    let (mut long, mut long_echoed, mut near) = (0, 0, 0);
    for n in 0..300_000u64 {
        let e = rng.below(21) as i32 - 5;
        let x = (1.0 + rng.below(1 << 52) as f64 / (1u64 << 52) as f64) * 10f64.powi(e);
        let x = if n % 3 == 0 {
            f64::from_bits(x.to_bits() + 1)
        } else {
            x
        };
        let ryu = crate::write::number(x);
        if significant(&ryu) < 16 || ryu.contains('e') {
            continue;
        }
        let last = *ryu.as_bytes().last().unwrap();
        let cut = &ryu[..ryu.len() - 1];
        let mut texts = vec![ryu.clone(), cut.to_string()];
        for d in [1u8, 2, 5, 9] {
            texts.push(format!(
                "{cut}{}",
                char::from(b'0' + (last - b'0' + d) % 10)
            ));
        }
        texts.push(format!("{ryu}{}", 1 + rng.below(9)));
        for (j, text) in texts.iter().enumerate() {
            let line = format!("{text}\n");
            let mut row = Parsed::default();
            if number(line.as_bytes(), 0, b',', 1, &mut row).is_none() {
                continue;
            }
            let v: f64 = text.parse().unwrap();
            assert_eq!(row.values[1].to_bits(), v.to_bits(), "{text}");
            if row.shortest {
                assert_eq!(&crate::write::number(v), text, "{text} ({ryu})");
            }
            if j == 0 {
                (long, long_echoed) = (long + 1, long_echoed + usize::from(row.shortest));
            } else if significant(text) >= 16 && &crate::write::number(v) != text {
                near += 1;
                assert!(!row.shortest);
            }
        }
    }
    // Nearly all of ryu's are taken, and many others were refused.
    assert!(
        long > 150_000 && long_echoed as f64 > 0.97 * long as f64,
        "{long_echoed} of {long}"
    );
    assert!(near > 500_000, "{near}");
}

/// Reads at most a few bytes at a time.
struct Trickle<'a> {
    data: &'a [u8],
    rng: Rng,
}

impl std::io::Read for Trickle<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = (1 + self.rng.below(40) as usize)
            .min(buf.len())
            .min(self.data.len());
        buf[..n].copy_from_slice(&self.data[..n]);
        self.data = &self.data[n..];
        Ok(n)
    }
}

type Read = Result<Vec<(LogRow, Vec<u8>)>, String>;

/// Every row (bit for bit, with its echo) or the error's words.
fn all<R: std::io::Read>(rows: Result<CsvRows<R>, LogError>) -> Read {
    let mut rows = rows.map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    loop {
        let mut echo = Vec::new();
        match rows.next_row_echo(Some(&mut echo)) {
            Ok(Some(r)) => out.push((r, echo)),
            Ok(None) => return Ok(out),
            Err(e) => return Err(format!("{e} after {} rows", out.len())),
        }
    }
}

/// [`all`] by [`CsvRows::next_rows`], `max` rows at a time.
fn chunked<R: std::io::Read>(rows: Result<CsvRows<R>, LogError>, max: usize) -> Read {
    let mut rows = rows.map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    loop {
        let (mut got, mut echo, mut ends) = (Vec::new(), Vec::new(), Vec::new());
        let end = rows.next_rows(max, &mut got, &mut echo, &mut ends);
        assert_eq!(got.len(), ends.len());
        let mut start = 0;
        for (r, &e) in got.iter().zip(&ends) {
            out.push((*r, echo[start..e].to_vec()));
            start = e;
        }
        match end {
            Ok(true) => return Ok(out),
            Ok(false) => assert_eq!(got.len(), max),
            Err(e) => return Err(format!("{e} after {} rows", out.len())),
        }
    }
}

fn same(a: &Read, b: &Read, text: &str) {
    match (a, b) {
        (Ok(a), Ok(b)) => {
            assert_eq!(a.len(), b.len(), "{text:?}");
            for ((x, ex), (y, ey)) in a.iter().zip(b) {
                let bits = |r: &LogRow| {
                    (
                        r.line,
                        r.stamp.int,
                        r.stamp.frac.to_bits(),
                        [r.t, r.position, r.input].map(f64::to_bits),
                    )
                };
                assert_eq!(bits(x), bits(y), "{text:?}");
                if ex != ey {
                    // One echoes what the other formats (the same text).
                    let printed = [x.t, x.position, x.input]
                        .map(crate::write::number)
                        .join(",");
                    let echoed = if ex.is_empty() { ey } else { ex };
                    assert!(ex.is_empty() || ey.is_empty(), "{text:?}");
                    assert_eq!(echoed, printed.as_bytes(), "{text:?}");
                }
            }
        }
        _ => assert_eq!(a, b, "{text:?}"),
    }
}

/// A random log: mostly plain rows, with the odd line (quotes, comments, blank lines, CRLF, a
/// lone `\r`, a BOM, not UTF-8, bad numbers, times that do not increase, long and short rows,
/// a last line cut short).
fn log(rng: &mut Rng, benign: bool) -> Vec<u8> {
    let d = rng.pick(&[",", ",", ",", ";", "\t"]);
    let mut s: Vec<u8> = Vec::new();
    if rng.below(8) == 0 {
        s.extend_from_slice("\u{feff}".as_bytes());
    }
    if rng.below(6) == 0 {
        s.extend_from_slice(b"# a comment\n\n");
    }
    let cols = match rng.below(6) {
        0 => format!("input{d}t{d}position"),
        1 => format!("t{d}position{d}input{d}extra"),
        2 => format!("\"t\"{d}position{d}input"),
        3 => format!(" t {d}position{d}input"),
        _ => format!("t{d}position{d}input"),
    };
    let crlf = rng.below(4) == 0;
    let end = |rng: &mut Rng| -> &'static str {
        if crlf || rng.below(50) == 0 {
            "\r\n"
        } else {
            "\n"
        }
    };
    s.extend_from_slice(cols.as_bytes());
    s.extend_from_slice(end(rng).as_bytes());
    let swapped = cols.starts_with("input");
    let extra = cols.contains("extra");
    let mut t = rng.below(1000) as f64 * 1e-3;
    let rows = 1 + rng.below(60);
    for _ in 0..rows {
        t += 1e-3 * (1 + rng.below(3)) as f64;
        let mut odd = rng.below(25);
        if benign && ![0, 1, 2, 3, 11].contains(&odd) {
            odd = 99;
        }
        let x = if benign {
            format!(
                "{}",
                rng.below(1 << 50) as f64 / (1u64 << rng.below(50)) as f64
            )
        } else {
            rng.number()
        };
        let (ts, x, u) = (format!("{}", (t * 1e3).round() / 1e3), x, {
            let n = rng.below(4);
            format!("0.{}", rng.digits(n + 1))
        });
        let line = match odd {
            0 => format!("\"{ts}\"{d}{x}{d}{u}"),
            1 => "# note".to_string(),
            2 => String::new(),
            3 => "   ".to_string(),
            4 => format!("{ts}{d}{x}\r{d}{u}"),
            5 => format!("\u{feff}{ts}{d}{x}{d}{u}"),
            6 => format!("{ts}{d}{x}{d}{u}{d}9{d}9"),
            7 => format!("{ts}{d}{x}"),
            8 => format!("{ts}{d}abc{d}{u}"),
            9 => format!("0{d}{x}{d}{u}"),
            10 => format!("{ts}{d}nan{d}{u}"),
            11 => format!(" {ts} {d} {x}{d}{u} "),
            _ if swapped => format!("{u}{d}{ts}{d}{x}"),
            _ if extra => format!("{ts}{d}{x}{d}{u}{d}e{}", rng.below(9)),
            _ => format!("{ts}{d}{x}{d}{u}"),
        };
        s.extend_from_slice(line.as_bytes());
        if odd == 12 {
            s.push(0xff);
        }
        s.extend_from_slice(end(rng).as_bytes());
    }
    if rng.below(10) == 0 && !benign {
        s.extend_from_slice(format!("{}{d}1{d}2", t + 1.0).as_bytes());
    }
    s
}

#[test]
fn the_fast_path_reads_as_the_general_reader() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let columns = Columns::default();
    let mut fast_rows = 0;
    for k in 0..6000 {
        let text = log(&mut rng, k % 2 == 0);
        let shown = String::from_utf8_lossy(&text).into_owned();
        for policy in [BadSamples::Error, BadSamples::Restart] {
            let want = all(general_rows("x", &text[..], &columns, policy));
            let got = all(CsvRows::new("x", &text[..], &columns, policy));
            same(&got, &want, &shown);
            let trickle = Trickle {
                data: &text,
                rng: Rng(rng.below(1 << 40) + 1),
            };
            same(
                &all(CsvRows::new("x", trickle, &columns, policy)),
                &want,
                &shown,
            );
            let max = 1 + rng.below(20) as usize;
            let got = chunked(CsvRows::new("x", &text[..], &columns, policy), max);
            same(&got, &want, &shown);
            fast_rows += want.as_ref().map_or(0, |r| r.len());
        }
    }
    assert!(fast_rows > 50_000, "{fast_rows}");
}

#[test]
fn long_logs_cross_the_blocks() {
    let mut text = String::from("t,position,input\r\n");
    let mut k = 0u64;
    while text.len() < 3 * BLOCK {
        text += &format!("{},{},0.5\r\n", k as f64 * 1e-3, (k as f64).sin());
        k += 1;
    }
    text += "# the end\n1e9,1,1\n";
    let want = all(general_rows(
        "x",
        text.as_bytes(),
        &Columns::default(),
        BadSamples::Error,
    ));
    assert_eq!(want.as_ref().unwrap().len() as u64, k + 1);
    let got = all(CsvRows::new(
        "x",
        text.as_bytes(),
        &Columns::default(),
        BadSamples::Error,
    ));
    same(&got, &want, "long");
}
