//! The fast path of [`super::CsvRows`] for the common log: after a header line without quotes,
//! lines of unquoted fields ended by `\n` or `\r\n`, found with `memchr` in large blocks and
//! their numbers read in one pass over their digits (a plain decimal of at most 19 significant
//! digits that fits the `f64` mantissa is one exact division; any other number is
//! `str::parse`'s, so the values are always those of `str::parse`).
//!
//! A line the fast path does not take (a quote, a comment, a blank line, a lone `\r`, text
//! that is not UTF-8, a field that is not a finite number, a row of the wrong length, the data
//! cut inside a line, a line over [`LONGEST`]) hands it and the rest of the data to the
//! general `csv` reader, which reads them as it would have from the start and words its errors
//! ([`Body::rest`]); so every log reads alike through either path.

use super::Stamp;
use crate::write;
use std::io::{self, Read};

/// Bytes read from the source at a time.
const BLOCK: usize = 1 << 18;
/// The longest line the fast path reads; a longer one goes to the general reader.
const LONGEST: usize = 1 << 20;
/// `2^53`: integers up to it are exact in an `f64`.
const EXACT: u64 = 1 << 53;
/// The powers of ten that are exact in an `f64`.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Whether the lines up to and including the header line (`head`) let the fast path read
/// the rows after them: they end with a line end, hold no quote and no `\r` but before a
/// `\n`, and the delimiter is ASCII. (The caller also checks that the header is their only
/// record.)
pub(super) fn simple_head(head: &[u8], delimiter: u8) -> bool {
    delimiter.is_ascii()
        && delimiter != b'"'
        && head.ends_with(b"\n")
        && !head.contains(&b'"')
        && head
            .iter()
            .enumerate()
            .all(|(i, &b)| b != b'\r' || head.get(i + 1) == Some(&b'\n'))
}

/// The rows of a log after its header, read by the fast path from large blocks.
pub(super) struct Body<R> {
    reader: R,
    buf: Vec<u8>,
    /// The start of the next line in `buf`.
    pos: usize,
    /// The bytes of `buf` read.
    len: usize,
    eof: bool,
    /// The next line's number (from 1).
    line: u64,
    /// Whether the line before the next one ended with `\r\n`: the `csv` reader then counts
    /// its `\n` with the next row, whose line it gives as one less.
    after_crlf: bool,
    /// Bytes of the data before `buf[0]`.
    base: u64,
    delimiter: u8,
}

/// A row as the fast path read it.
pub(super) struct FastRow<'a> {
    /// Its line, as the `csv` reader numbers it.
    pub line: u64,
    /// Time, position, input.
    pub values: [f64; 3],
    /// The time as read.
    pub stamp: Stamp,
    /// The three fields' texts, trimmed.
    pub texts: [&'a [u8]; 3],
    /// Whether each text is what [`write::number`] prints for its value
    /// ([`write::is_shortest`]).
    pub shortest: bool,
}

/// What the fast path read next.
pub(super) enum Next<'a> {
    /// A row.
    Row(FastRow<'a>),
    /// The end of the data, after a line end.
    End,
    /// A line the fast path does not take: the general reader reads the rest.
    Other,
}

impl<R: Read> Body<R> {
    /// The rows of `reader`, the data after `head` (the lines up to the header's, which end
    /// with a line end).
    pub fn new(reader: R, delimiter: u8, head: &[u8]) -> Self {
        Self {
            reader,
            buf: vec![0; BLOCK],
            pos: 0,
            len: 0,
            eof: false,
            line: 1 + memchr::memchr_iter(b'\n', head).count() as u64,
            after_crlf: head.ends_with(b"\r\n"),
            base: head.len() as u64,
            delimiter,
        }
    }

    /// The bytes of the data read into rows so far.
    pub fn bytes_read(&self) -> u64 {
        self.base + self.pos as u64
    }

    /// The next row: `width` is the header's, `idx` the fields of time, position and input.
    pub fn next(&mut self, width: usize, idx: [usize; 3]) -> io::Result<Next<'_>> {
        let Some(end) = self.line_end()? else {
            return Ok(if self.pos == self.len {
                Next::End
            } else {
                Next::Other
            });
        };
        let (start, delimiter) = (self.pos, self.delimiter);
        let mut text = &self.buf[start..end];
        let crlf = text.last() == Some(&b'\r');
        if crlf {
            text = &text[..text.len() - 1];
        }
        let Some(row) = parse_line(text, delimiter, width, idx) else {
            return Ok(Next::Other);
        };
        let line = self.line - u64::from(self.after_crlf);
        self.pos = end + 1;
        self.line += 1;
        self.after_crlf = crlf;
        Ok(Next::Row(FastRow { line, ..row }))
    }

    /// Where the next line's `\n` is in `buf`, reading more when needed; `None` at the end of
    /// the data or for a line over [`LONGEST`].
    fn line_end(&mut self) -> io::Result<Option<usize>> {
        loop {
            if let Some(k) = memchr::memchr(b'\n', &self.buf[self.pos..self.len]) {
                return Ok(Some(self.pos + k));
            }
            if self.eof {
                return Ok(None);
            }
            if self.pos > 0 {
                self.buf.copy_within(self.pos..self.len, 0);
                self.base += self.pos as u64;
                self.len -= self.pos;
                self.pos = 0;
            }
            if self.len == self.buf.len() {
                if self.len >= LONGEST {
                    return Ok(None);
                }
                self.buf.resize(2 * self.len, 0);
            }
            match self.reader.read(&mut self.buf[self.len..]) {
                Ok(0) => self.eof = true,
                Ok(n) => self.len += n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
    }

    /// The data from the next line on for the general reader, after one line of its own that
    /// it takes for a header (so that a byte-order mark here is not dropped as at the start of
    /// a file): that line ends as the line before the next one did, so that the reader numbers
    /// the rows as it would have. Returns the text to read before `reader`, the reader, the
    /// shift from the reader's line numbers to the log's and the bytes of the log before the
    /// text.
    pub fn rest(self) -> (Vec<u8>, R, u64, u64) {
        // After `\r\n` the reader counts the `\n` with the next row: so does it after `x\r\n`,
        // whose `\n` stands for that one.
        let own: &[u8] = if self.after_crlf { b"x\r\n" } else { b"x\n" };
        let mut text = Vec::with_capacity(own.len() + self.len - self.pos);
        text.extend_from_slice(own);
        text.extend_from_slice(&self.buf[self.pos..self.len]);
        // The reader numbers the line after its own 2 (1 after `\r\n`, as the log's own).
        let shift = self.line - 2;
        let base = (self.base + self.pos as u64).saturating_sub(own.len() as u64);
        (text, self.reader, shift, base)
    }
}

/// Read one line (no line end): its values, the time's stamp and the three texts; `None` for a
/// line the fast path does not take.
fn parse_line(b: &[u8], delimiter: u8, width: usize, idx: [usize; 3]) -> Option<FastRow<'_>> {
    if b.is_empty() || b[0] == super::row::COMMENT {
        return None;
    }
    let mut row = FastRow {
        line: 0,
        values: [0.0; 3],
        stamp: Stamp { int: 0, frac: 0.0 },
        texts: [&[]; 3],
        shortest: true,
    };
    let mut found = 0;
    let (mut start, mut field) = (0, 0);
    loop {
        let end = match idx.iter().position(|&i| i == field) {
            Some(c) => {
                let (n, end) = number(b, start, delimiter, c == 0)?;
                row.values[c] = n.value;
                row.texts[c] = &b[n.text.0..n.text.1];
                row.shortest &= n.shortest;
                if c == 0 {
                    row.stamp = n.stamp;
                }
                found += 1;
                end
            }
            None => skip_field(b, start, delimiter)?,
        };
        field += 1;
        if end == b.len() {
            break;
        }
        start = end + 1;
    }
    // Too many fields, or too few for the columns: the general reader's errors.
    (field <= width && found == 3).then_some(row)
}

/// The end of the field that starts at `start` (at the delimiter or the line's end); `None`
/// for a quote or a `\r` in it, or text that is not UTF-8.
fn skip_field(b: &[u8], start: usize, delimiter: u8) -> Option<usize> {
    let mut i = start;
    let mut ascii = true;
    while i < b.len() && b[i] != delimiter {
        if b[i] == b'"' || b[i] == b'\r' {
            return None;
        }
        ascii &= b[i].is_ascii();
        i += 1;
    }
    if !ascii {
        std::str::from_utf8(&b[start..i]).ok()?;
    }
    Some(i)
}

/// A number read from a field.
struct Number {
    value: f64,
    /// Its text (trimmed): start and end.
    text: (usize, usize),
    /// Whether the text is what [`write::number`] prints for the value.
    shortest: bool,
    /// Its stamp (for the time column).
    stamp: Stamp,
}

/// A run of decimal digits from `i` on, added to `m`: `m` with the significant digits (at most
/// 19 of them: the first that is not zero and after, on top of `count` already there), their
/// count, and the run's end.
fn digits(b: &[u8], mut i: usize, mut m: u64, mut count: u32) -> (u64, u32, usize) {
    while i < b.len() && b[i].is_ascii_digit() {
        let d = u64::from(b[i] - b'0');
        if m != 0 || d != 0 {
            if count < 19 {
                m = m * 10 + d;
            }
            count += 1;
        }
        i += 1;
    }
    (m, count, i)
}

/// `m / 10^k` correctly rounded, when both are exact in an `f64` (one rounding, that of the
/// division); `None` otherwise.
fn exact(m: u64, count: u32, k: usize) -> Option<f64> {
    (count <= 19 && m <= EXACT && k < POW10.len()).then(|| m as f64 / POW10[k])
}

/// The field that starts at `start`, trimmed of ASCII whitespace, as a finite number: its
/// value as `str::parse` gives it, its text, the field's end, and for the time (`stamp`) the
/// stamp that [`Stamp::parse`] gives; `None` for a field that is not a finite number or holds
/// a quote or a `\r`.
fn number(b: &[u8], start: usize, delimiter: u8, stamp: bool) -> Option<(Number, usize)> {
    // (A `\r` is a line end to the general reader: not space here.)
    let space = |c: u8| c != delimiter && matches!(c, b' ' | b'\t' | b'\x0c');
    let mut i = start;
    while i < b.len() && space(b[i]) {
        i += 1;
    }
    let from = i;
    let sign = b.get(i).copied().filter(|&c| c == b'-' || c == b'+');
    i += usize::from(sign.is_some());
    let int_start = i;
    let (mut m, mut count, int_end) = digits(b, i, 0, 0);
    let mut frac = None;
    i = int_end;
    if b.get(i) == Some(&b'.') {
        let end;
        (m, count, end) = digits(b, i + 1, m, count);
        frac = Some((i + 1, end));
        i = end;
    }
    let to = i;
    while i < b.len() && space(b[i]) {
        i += 1;
    }
    let frac_len = frac.map_or(0, |(s, e)| e - s);
    if int_end - int_start + frac_len == 0 || (i < b.len() && b[i] != delimiter) {
        return other(b, start, delimiter, stamp);
    }
    let neg = sign == Some(b'-');
    let value = match exact(m, count, frac_len) {
        Some(v) if neg => -v,
        Some(v) => v,
        // (Plain text is ASCII.)
        None => std::str::from_utf8(&b[from..to])
            .ok()?
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())?,
    };
    let int = &b[int_start..int_end];
    let frac = frac.map(|(s, e)| &b[s..e]);
    let stamp = if stamp {
        plain_stamp(neg, int, frac, value)?
    } else {
        Stamp { int: 0, frac: 0.0 }
    };
    let shortest = sign != Some(b'+') && shortest(int, frac);
    let text = (from, to);
    Some((
        Number {
            value,
            text,
            shortest,
            stamp,
        },
        i,
    ))
}

/// [`Stamp::parse`] of a plain decimal (its sign, integer and fraction digits, value).
fn plain_stamp(neg: bool, int: &[u8], frac: Option<&[u8]>, value: f64) -> Option<Stamp> {
    if int.len() > 18 {
        return Some(Stamp::from_f64(value));
    }
    let whole = int.iter().fold(0i64, |a, &d| a * 10 + i64::from(d - b'0'));
    let part = match frac {
        None | Some([]) => 0.0,
        Some(f) => {
            // ".ddd", parsed on its own.
            let (m, count, _) = digits(f, 0, 0, 0);
            match exact(m, count, f.len()) {
                Some(x) => x,
                None => format!(".{}", std::str::from_utf8(f).ok()?).parse().ok()?,
            }
        }
    };
    Some(if neg {
        Stamp {
            int: -whole,
            frac: -part,
        }
    } else {
        Stamp {
            int: whole,
            frac: part,
        }
    })
}

/// [`write::is_shortest`] of a plain decimal without a `+` (its integer and fraction digits).
fn shortest(int: &[u8], frac: Option<&[u8]>) -> bool {
    if int.is_empty() || int.len() > 16 || (int.len() > 1 && int[0] == b'0') {
        return false;
    }
    let frac = match frac {
        Some(f) if f.last().is_none_or(|&d| d == b'0') => return false,
        Some(f) => f,
        None => &[],
    };
    let (lead, sig) = if int == b"0" {
        let zeros = frac.iter().take_while(|&&c| c == b'0').count();
        (zeros, frac.len() - zeros)
    } else {
        (0, int.len() + frac.len())
    };
    lead <= 4 && sig <= 15
}

/// [`number`] for a field that is not a plain decimal (an exponent, say): `str::parse` and
/// [`Stamp::parse`] on its trimmed text.
fn other(b: &[u8], start: usize, delimiter: u8, stamp: bool) -> Option<(Number, usize)> {
    let end = skip_field(b, start, delimiter)?;
    let field = std::str::from_utf8(&b[start..end]).ok()?;
    let text = super::row::trim(field);
    let value = text.parse::<f64>().ok().filter(|v| v.is_finite())?;
    let from = start + (text.as_ptr() as usize - field.as_ptr() as usize);
    let stamp = if stamp {
        Stamp::parse(text, value)
    } else {
        Stamp { int: 0, frac: 0.0 }
    };
    Some((
        Number {
            value,
            text: (from, from + text.len()),
            shortest: write::is_shortest(text),
            stamp,
        },
        end,
    ))
}

#[cfg(test)]
#[path = "fast_tests.rs"]
mod tests;
