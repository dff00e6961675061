//! The fast path of [`super::CsvRows`] for the common log: after a header line without quotes,
//! lines of unquoted fields ended by `\n` or `\r\n`, read from large blocks (whose last whole
//! line `memrchr` finds) in one pass over each line's bytes to its end, the numbers' digits
//! eight bytes at a time ([`super::decimal`]: the value of a plain decimal of at most 19
//! significant digits from one exact division, or from integers where the mantissa is too
//! long; any other number is `str::parse`'s; so the values are always those of `str::parse`).
//!
//! A line the fast path does not take (a quote, a comment, a blank line, a lone `\r`, text
//! that is not UTF-8, a field that is not a finite number, a row of the wrong length, the data
//! cut inside a line, a line over [`LONGEST`]) hands it and the rest of the data to the
//! general `csv` reader, which reads them as it would have from the start and words its errors
//! ([`Body::rest`]); so every log reads alike through either path.

use super::decimal::{corrected, digits, exact, shortest, Shortest, MOST_DECIMALS, POW10_U64};
use super::{LogRow, Stamp};
use crate::write;
use std::io::{self, Read};

/// Bytes read from the source at a time.
const BLOCK: usize = 1 << 18;
/// The longest line the fast path reads; a longer one goes to the general reader.
const LONGEST: usize = 1 << 20;
/// Whether the lines up to and including the header line (`head`) let the fast path read
/// the rows after them: they end with a line end, hold no quote and no `\r` but before a
/// `\n`, and the delimiter is an ASCII byte that is not a quote, a line end or `#`. (The
/// caller also checks that the header is their only record.)
pub(super) fn simple_head(head: &[u8], delimiter: u8) -> bool {
    delimiter.is_ascii()
        && !matches!(delimiter, b'"' | b'\n' | b'\r' | super::row::COMMENT)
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
    /// The end of the last whole line in `buf` (after its `\n`).
    lines: usize,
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
    /// Each field's column: 0, 1, 2 for time, position and input, [`IGNORED`] for the others.
    columns: Vec<u8>,
}

/// A field that is none of time, position and input.
const IGNORED: u8 = u8::MAX;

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

/// Why [`Body::rows`] stopped.
pub(super) enum Fill {
    /// At the rows asked for.
    Full,
    /// At the end of the data, after a line end.
    End,
    /// At a line the fast path does not take: the general reader reads the rest.
    Other,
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
    /// with a line end) whose header has `width` fields, time, position and input in the
    /// fields `idx`.
    pub fn new(reader: R, delimiter: u8, head: &[u8], width: usize, idx: [usize; 3]) -> Self {
        let mut columns = vec![IGNORED; width];
        for (c, &i) in idx.iter().enumerate().rev() {
            if let Some(f) = columns.get_mut(i) {
                *f = c as u8;
            }
        }
        Self {
            reader,
            buf: vec![0; BLOCK],
            pos: 0,
            lines: 0,
            len: 0,
            eof: false,
            line: 1 + memchr::memchr_iter(b'\n', head).count() as u64,
            after_crlf: head.ends_with(b"\r\n"),
            base: head.len() as u64,
            delimiter,
            columns,
        }
    }

    /// The bytes of the data read into rows so far.
    pub fn bytes_read(&self) -> u64 {
        self.base + self.pos as u64
    }

    /// The next row.
    #[inline]
    pub fn next(&mut self) -> io::Result<Next<'_>> {
        if self.pos >= self.lines {
            self.fill()?;
            if self.pos >= self.lines {
                return Ok(if self.pos == self.len && self.eof {
                    Next::End
                } else {
                    Next::Other
                });
            }
        }
        let b = &self.buf[self.pos..self.lines];
        let mut row = Parsed::default();
        let Some((end, crlf)) = parse_line(b, self.delimiter, &self.columns, &mut row) else {
            return Ok(Next::Other);
        };
        let line = self.line - u64::from(self.after_crlf);
        self.pos += end + 1;
        self.line += 1;
        self.after_crlf = crlf;
        Ok(Next::Row(FastRow {
            line,
            values: row.values,
            stamp: row.stamp,
            texts: row.texts.map(|(from, to)| &b[from..to]),
            shortest: row.shortest,
        }))
    }

    /// Rows appended to `rows` until there are `max` ([`Fill::Full`]), the end of the data
    /// ([`Fill::End`]) or a line the fast path does not take ([`Fill::Other`]): each made by
    /// `row` from its line (as the `csv` reader numbers it), values and stamp (or its error),
    /// its texts appended to `echo` where they are echoed, and where they end in `ends`.
    #[inline]
    pub fn rows<E>(
        &mut self,
        max: usize,
        rows: &mut Vec<LogRow>,
        echo: &mut Vec<u8>,
        ends: &mut Vec<usize>,
        mut row: impl FnMut(u64, [f64; 3], Stamp) -> Result<LogRow, E>,
    ) -> Result<Fill, E>
    where
        E: From<io::Error>,
    {
        let mut parsed = Parsed::default();
        while rows.len() < max {
            if self.pos >= self.lines {
                self.fill()?;
                if self.pos >= self.lines {
                    let end = self.pos == self.len && self.eof;
                    return Ok(if end { Fill::End } else { Fill::Other });
                }
            }
            let b = &self.buf[self.pos..self.lines];
            parsed.shortest = true;
            let Some((end, crlf)) = parse_line(b, self.delimiter, &self.columns, &mut parsed)
            else {
                return Ok(Fill::Other);
            };
            if parsed.shortest {
                let [t, x, u] = parsed.texts;
                if self.delimiter == b',' && x.0 == t.1 + 1 && u.0 == x.1 + 1 {
                    echo.extend_from_slice(&b[t.0..u.1]);
                } else {
                    for (k, (from, to)) in parsed.texts.into_iter().enumerate() {
                        if k > 0 {
                            echo.push(b',');
                        }
                        echo.extend_from_slice(&b[from..to]);
                    }
                }
            }
            let line = self.line - u64::from(self.after_crlf);
            rows.push(row(line, parsed.values, parsed.stamp)?);
            ends.push(echo.len());
            self.pos += end + 1;
            self.line += 1;
            self.after_crlf = crlf;
        }
        Ok(Fill::Full)
    }

    /// Read until `buf` holds a whole line after `pos`, the end of the data, or a line over
    /// [`LONGEST`].
    fn fill(&mut self) -> io::Result<()> {
        while !self.eof {
            if self.pos > 0 {
                self.buf.copy_within(self.pos..self.len, 0);
                self.base += self.pos as u64;
                self.len -= self.pos;
                self.pos = 0;
                self.lines = 0;
            }
            if self.len == self.buf.len() {
                if self.len >= LONGEST {
                    return Ok(());
                }
                self.buf.resize(2 * self.len, 0);
            }
            let n = match self.reader.read(&mut self.buf[self.len..]) {
                Ok(n) => n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            };
            if n == 0 {
                self.eof = true;
            }
            if let Some(k) = memchr::memrchr(b'\n', &self.buf[self.len..self.len + n]) {
                self.lines = self.len + k + 1;
            }
            self.len += n;
            if self.lines > self.pos {
                return Ok(());
            }
        }
        Ok(())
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

/// Where a field ends.
#[derive(Clone, Copy)]
enum Stop {
    /// At a delimiter (at this index).
    Field(usize),
    /// At the line end: the index of its `\n`, and whether `\r` came before it.
    Line(usize, bool),
}

/// The field end at `b[i]`: a delimiter, `\n` or `\r\n`; `None` for any other byte. (`b` ends
/// with a `\n`.)
fn stop(b: &[u8], i: usize, delimiter: u8) -> Option<Stop> {
    match b[i] {
        c if c == delimiter => Some(Stop::Field(i)),
        b'\n' => Some(Stop::Line(i, false)),
        b'\r' if b[i + 1] == b'\n' => Some(Stop::Line(i + 1, true)),
        _ => None,
    }
}

/// A line's numbers as [`parse_line`] reads them.
struct Parsed {
    values: [f64; 3],
    stamp: Stamp,
    /// Where the three texts are in the line.
    texts: [(usize, usize); 3],
    shortest: bool,
}

impl Default for Parsed {
    fn default() -> Self {
        Self {
            values: [0.0; 3],
            stamp: Stamp { int: 0, frac: 0.0 },
            texts: [(0, 0); 3],
            shortest: true,
        }
    }
}

/// Read the line at the start of `b` (which ends with a `\n`) into `row`: the index of its
/// `\n` and whether `\r` came before it; `None` for a line the fast path does not take.
fn parse_line(b: &[u8], delimiter: u8, columns: &[u8], row: &mut Parsed) -> Option<(usize, bool)> {
    if b[0] == super::row::COMMENT {
        return None;
    }
    let mut found = 0;
    let mut start = 0;
    for &c in columns {
        let stop = if c == IGNORED {
            skip_field(b, start, delimiter)?
        } else {
            found += 1;
            number(b, start, delimiter, usize::from(c), row)?
        };
        match stop {
            Stop::Field(i) => start = i + 1,
            // Too few fields for the columns: the general reader's error.
            Stop::Line(end, crlf) => return (found == 3).then_some((end, crlf)),
        }
    }
    // More fields than the header: the general reader's error.
    None
}

/// The end of the field that starts at `start`; `None` for a quote or a lone `\r` in it, or
/// text that is not UTF-8.
fn skip_field(b: &[u8], start: usize, delimiter: u8) -> Option<Stop> {
    let mut i = start;
    let mut ascii = true;
    while b[i] != delimiter && b[i] != b'\n' && b[i] != b'\r' {
        if b[i] == b'"' {
            return None;
        }
        ascii &= b[i].is_ascii();
        i += 1;
    }
    if !ascii {
        std::str::from_utf8(&b[start..i]).ok()?;
    }
    stop(b, i, delimiter)
}

/// Whether `c` is space in a field: ASCII whitespace other than the delimiter and the line
/// ends (a `\r` is a line end to the general reader).
#[inline(always)]
fn space(c: u8, delimiter: u8) -> bool {
    matches!(c, b' ' | b'\t' | b'\x0c') && c != delimiter
}

/// The field that starts at `start`, trimmed of ASCII whitespace, as a finite number into
/// `row`'s column `c` (0, 1, 2: time, position, input): its value as `str::parse` gives it,
/// its text, whether that is [`write::is_shortest`], and for the time the stamp that
/// [`Stamp::parse`] gives; returns where the field ends; `None` for a field that is not a
/// finite number or holds a quote or a lone `\r`.
#[inline(always)]
fn number(b: &[u8], start: usize, delimiter: u8, c: usize, row: &mut Parsed) -> Option<Stop> {
    let mut i = start;
    while space(b[i], delimiter) {
        i += 1;
    }
    let from = i;
    let (neg, plus) = (b[i] == b'-', b[i] == b'+');
    i += usize::from(neg || plus);
    let int_start = i;
    // (The integer part is short: digit by digit.)
    let mut whole = 0u64;
    loop {
        let d = b[i].wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        whole = whole.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
    let int_end = i;
    let (mut part, mut frac_end) = (0, int_end);
    if b[int_end] == b'.' {
        (part, frac_end) = digits(b, int_end + 1, 0);
    }
    let (ni, k) = (int_end - int_start, frac_end - (int_end + 1).min(frac_end));
    let mut j = frac_end;
    while space(b[j], delimiter) {
        j += 1;
    }
    let stop = match stop(b, j, delimiter) {
        Some(stop) if ni + k > 0 => stop,
        _ => return other(b, start, delimiter, c, row),
    };
    let frac = (b[int_end] == b'.').then(|| &b[int_end + 1..frac_end]);
    let form = if plus {
        Shortest::No
    } else {
        shortest(&b[int_start..int_end], frac)
    };
    // The significant digits, when at most 19 (below 10^19: exact in a `u64`).
    let significant = if ni + k <= 19 {
        Some(whole * POW10_U64[k] + part)
    } else {
        let zeros = || frac.map_or(0, |f| f.iter().take_while(|&&d| d == b'0').count());
        (whole == 0 && k <= MOST_DECIMALS && k - zeros() <= 19).then_some(part)
    };
    row.values[c] = if let Some(m) = significant {
        let v = if form == Shortest::Check {
            let (v, ok) = corrected(m, k);
            row.shortest &= ok;
            v
        } else {
            row.shortest &= form == Shortest::Yes;
            exact(m, k)
        };
        if neg {
            -v
        } else {
            v
        }
    } else {
        row.shortest &= form == Shortest::Yes;
        // (Plain text is ASCII.)
        std::str::from_utf8(&b[from..frac_end])
            .ok()?
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())?
    };
    row.texts[c] = (from, frac_end);
    if c == 0 {
        row.stamp = plain_stamp(neg, ni, whole, frac, part, row.values[0])?;
    }
    Some(stop)
}

/// [`Stamp::parse`] of a plain decimal: its sign, number of integer digits and their value,
/// its fraction digits and their value, and the number's value.
fn plain_stamp(
    neg: bool,
    ni: usize,
    whole: u64,
    frac: Option<&[u8]>,
    part: u64,
    value: f64,
) -> Option<Stamp> {
    if ni > 18 {
        return Some(Stamp::from_f64(value));
    }
    // The integer and the fraction (".ddd") on their own.
    let f = match frac {
        None | Some([]) => 0.0,
        Some(f) if f.len() <= 19 => exact(part, f.len()),
        Some(f) => format!(".{}", std::str::from_utf8(f).ok()?).parse().ok()?,
    };
    let int = whole as i64;
    Some(if neg {
        Stamp {
            int: -int,
            frac: -f,
        }
    } else {
        Stamp { int, frac: f }
    })
}

/// [`number`] for a field that is not a plain decimal (an exponent, say): `str::parse` and
/// [`Stamp::parse`] on its trimmed text.
#[inline(never)]
fn other(b: &[u8], start: usize, delimiter: u8, c: usize, row: &mut Parsed) -> Option<Stop> {
    let stop = skip_field(b, start, delimiter)?;
    let end = match stop {
        Stop::Field(i) => i,
        Stop::Line(i, crlf) => i - usize::from(crlf),
    };
    let field = std::str::from_utf8(&b[start..end]).ok()?;
    let text = super::row::trim(field);
    let value = text.parse::<f64>().ok().filter(|v| v.is_finite())?;
    let from = start + (text.as_ptr() as usize - field.as_ptr() as usize);
    row.values[c] = value;
    row.texts[c] = (from, from + text.len());
    row.shortest &= write::is_shortest(text);
    if c == 0 {
        row.stamp = Stamp::parse(text, value);
    }
    Some(stop)
}

#[cfg(test)]
#[path = "fast_tests.rs"]
mod tests;
