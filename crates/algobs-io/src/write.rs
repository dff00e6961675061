//! Writing files so that a failure never leaves a partial file, and numbers that read back exactly.

use std::fs;
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// A file-writing failure, naming the file and the reason (in its message, and not again as
/// the error's source, so that a chain of errors says it once).
#[derive(Debug)]
pub struct WriteError {
    /// The file.
    pub path: PathBuf,
    /// What went wrong.
    pub source: io::Error,
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "cannot write {}: {}", self.path.display(), self.source)
    }
}

impl std::error::Error for WriteError {}

impl WriteError {
    /// A closure that names `path` in an I/O error.
    fn at(path: &Path) -> impl Fn(io::Error) -> WriteError + Copy + '_ {
        move |source| WriteError {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// The temporary files of the writes under way ([`write_atomically`]), for
/// [`remove_temporary_files`].
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Remove the temporary files of the writes under way, for a signal handler (Ctrl-C, SIGTERM)
/// just before the process exits: no write under way can finish after this call (they wait
/// forever to replace their file), so call it only to exit.
pub fn remove_temporary_files() {
    let guard = pending();
    for p in guard.iter() {
        let _ = fs::remove_file(p);
    }
    // Held until the exit: a write that finishes now must not rename a removed file.
    std::mem::forget(guard);
}

/// Whether `path` exists and is neither a regular file nor a directory (a FIFO, a character
/// device such as `/dev/stdout` or `/dev/null`, a socket): such an output is written in place.
pub fn is_special(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

/// Write `path` atomically: `fill` writes into a temporary file in the same directory, which
/// replaces `path` only when everything succeeded. On any error `path` is left as it was (absent
/// or with its old content) and the temporary file is removed (by [`remove_temporary_files`] on
/// a signal). The directory is created if needed (and removed again, with the directories made
/// for it, when the file is not written). A `path` that is not a regular file
/// ([`is_special`]: a FIFO, a device) is written in place: it stays what it is, and its reader
/// gets the bytes as they come (on an error, those written so far).
pub fn write_atomically<E>(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), E>
where
    E: From<WriteError>,
{
    let err = WriteError::at(path);
    if is_special(path) {
        let f = fs::OpenOptions::new().write(true).open(path).map_err(err)?;
        let mut w = BufWriter::with_capacity(1 << 16, f);
        fill(&mut w)?;
        return w.flush().map_err(|e| err(e).into());
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    // The directories made for the file, removed again if it is not written.
    let made: Vec<PathBuf> = dir
        .ancestors()
        .take_while(|d| !d.as_os_str().is_empty() && !d.exists())
        .map(Path::to_path_buf)
        .collect();
    let unmake = || {
        for d in &made {
            let _ = fs::remove_dir(d);
        }
    };
    fs::create_dir_all(&dir).map_err(|e| {
        unmake();
        err(e)
    })?;
    let tmp = match tempfile::Builder::new()
        .prefix(".algobs-")
        .suffix(".tmp")
        .tempfile_in(&dir)
    {
        Ok(t) => t,
        Err(e) => {
            unmake();
            return Err(err(e).into());
        }
    };
    let tmp_path = tmp.path().to_path_buf();
    pending().push(tmp_path.clone());
    let result = fill_and_persist(path, tmp, fill);
    let mut guard = pending();
    guard.retain(|p| p != &tmp_path);
    drop(guard);
    if result.is_err() {
        unmake();
    }
    result
}

fn fill_and_persist<E>(
    path: &Path,
    tmp: tempfile::NamedTempFile,
    fill: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), E>
where
    E: From<WriteError>,
{
    let err = WriteError::at(path);
    {
        let mut w = BufWriter::with_capacity(1 << 16, tmp.as_file());
        fill(&mut w)?;
        w.flush().map_err(err)?;
    }
    // No fsync: the promise is no partial file on an error or a signal, which the rename keeps;
    // durability across a power loss is the file system's (an fsync of a 100 MB output took
    // longer than computing it).
    // A temporary file is private (0600); the result gets the permissions of the file it
    // replaces, or the usual 0644 for a new file.
    let perms = match fs::metadata(path) {
        Ok(m) => m.permissions(),
        Err(_) => default_permissions(tmp.as_file()).map_err(err)?,
    };
    fs::set_permissions(tmp.path(), perms).map_err(err)?;
    // Under the lock: a signal's cleanup waits for the rename (or the rename for the exit).
    let _guard = pending();
    tmp.persist(path).map_err(|e| err(e.error))?;
    Ok(())
}

#[cfg(unix)]
fn default_permissions(_: &fs::File) -> io::Result<fs::Permissions> {
    use std::os::unix::fs::PermissionsExt;
    Ok(fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn default_permissions(f: &fs::File) -> io::Result<fs::Permissions> {
    Ok(f.metadata()?.permissions())
}

/// Write bytes atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomically(path, |w| {
        w.write_all(bytes).map_err(|source| WriteError {
            path: path.to_path_buf(),
            source,
        })
    })
}

/// A number as CSV text that parses back to the same `f64` (Rust's shortest round-trip form,
/// in exponent notation for very small or very large magnitudes).
pub fn number(x: f64) -> String {
    let mut s = String::new();
    push_number(&mut s, x);
    s
}

/// A number for a message: `x` to 4 significant digits, in [`number`]'s form (`61.14`,
/// `0.001`, `1e300`), never the 300 digits of a plain format.
pub fn short(x: f64) -> String {
    if !x.is_finite() {
        return number(x);
    }
    number(format!("{x:.3e}").parse().unwrap_or(x))
}

/// [`number`] appended to `out`, with the `ryu` crate's shortest round-trip digits (Rust's
/// formatting's, except at exact ties between two shortest forms, where ryu rounds half to
/// even; several times faster), in the same form.
pub fn push_number(out: &mut String, x: f64) {
    use std::fmt::Write as _;
    let a = x.abs();
    let exponent = a != 0.0 && !(1e-5..1e16).contains(&a);
    if x.is_finite() {
        let mut b = ryu::Buffer::new();
        let s = b.format_finite(x);
        // ryu switches to exponent form at the same magnitudes; where it would not, Rust's
        // formatting decides.
        if s.bytes().any(|c| c == b'e') == exponent {
            out.push_str(s.strip_suffix(".0").unwrap_or(s));
            return;
        }
    }
    let _ = if exponent {
        write!(out, "{x:e}")
    } else {
        write!(out, "{x}")
    };
}

/// Whether a number's text is exactly what [`number`] prints for its value, so that it can be
/// echoed as it is: a plain decimal (`-`, digits, a point and digits) without leading zeros
/// or trailing zeros after the point, at most 15 significant digits, and a magnitude in
/// `[1e-5, 1e16)` (or zero). Then the text is the shortest that reads back as its value (two
/// decimals of at most 15 digits never round to the same `f64`), which is what `number`
/// prints, in the same notation.
pub fn is_shortest(text: &str) -> bool {
    let b = text.as_bytes();
    let body = b.strip_prefix(b"-").unwrap_or(b);
    let (int, frac) = match body.iter().position(|&c| c == b'.') {
        Some(i) => (&body[..i], Some(&body[i + 1..])),
        None => (body, None),
    };
    let digits = |s: &[u8]| s.iter().all(u8::is_ascii_digit);
    if int.is_empty() || !digits(int) || int.len() > 16 || (int.len() > 1 && int[0] == b'0') {
        return false;
    }
    let frac = match frac {
        Some(f) if f.is_empty() || !digits(f) || f.last() == Some(&b'0') => return false,
        Some(f) => f,
        None => &[][..],
    };
    let (lead, sig) = if int == b"0" {
        // 0.000ddd: the zeros after the point are not significant.
        let zeros = frac.iter().take_while(|&&c| c == b'0').count();
        if frac.is_empty() {
            return true;
        }
        (zeros, frac.len() - zeros)
    } else {
        let int_sig = int.len();
        // Trailing zeros of the integer part count: they are digits of the shortest form.
        (0, int_sig + frac.len())
    };
    // Below 1e-5: exponent form.
    lead <= 4 && sig <= 15
}

/// An output path that is the input file.
#[derive(Debug, thiserror::Error)]
#[error("{} is the input file; choose another output path (the input is never modified)", .0.display())]
pub struct SameFile(pub PathBuf);

/// Refuse an output path that is the input file (the same file by its canonical path, or the
/// same path when either does not exist yet).
pub fn refuse_overwriting(input: &Path, output: &Path) -> Result<(), SameFile> {
    let same = match (fs::canonicalize(input), fs::canonicalize(output)) {
        (Ok(a), Ok(b)) => a == b,
        _ => input == output,
    };
    if same {
        return Err(SameFile(output.to_path_buf()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_failed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub/out.csv");
        let r: Result<(), WriteError> = write_atomically(&p, |w| {
            w.write_all(b"partial").unwrap();
            Err(WriteError {
                path: p.clone(),
                source: io::Error::other("boom"),
            })
        });
        assert!(r.is_err());
        assert!(!p.exists());
        // (The directory made for it is gone too.)
        assert!(!p.parent().unwrap().exists());
        write_bytes(&p, b"ok").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"ok");
    }

    #[test]
    fn numbers_round_trip() {
        for x in [
            0.1,
            1.0 / 3.0,
            -2.5e-300,
            123456789.12345679,
            f64::MIN_POSITIVE,
            1e-6,
            -3.7e22,
            5e-324,
        ] {
            assert_eq!(number(x).parse::<f64>().unwrap(), x);
            assert!(number(x).len() < 30, "{}", number(x));
        }
        assert_eq!(number(0.001), "0.001");
    }

    #[test]
    fn shortest_texts_are_what_number_prints() {
        let mut z = 0x2545_F491_4F6C_DD1Du64;
        let mut next = |m: u64| {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            z % m
        };
        let mut checked = 0;
        for _ in 0..300_000 {
            let mut t = String::new();
            if next(2) == 0 {
                t.push('-');
            }
            let int_len = next(18) as usize;
            for k in 0..int_len.max(1) {
                let d = if int_len == 0 { 0 } else { next(10) };
                t.push(char::from(
                    b'0' + if k == 0 && int_len > 1 {
                        d.max(1) as u8
                    } else {
                        d as u8
                    },
                ));
            }
            if next(3) > 0 {
                t.push('.');
                for _ in 0..next(19) {
                    t.push(char::from(b'0' + next(10) as u8));
                }
            }
            let v: f64 = match t.parse() {
                Ok(v) => v,
                Err(_) => continue,
            };
            if is_shortest(&t) {
                assert_eq!(number(v), t, "{t}");
                checked += 1;
            }
        }
        assert!(checked > 10_000, "{checked}");
        for (t, yes) in [
            ("0", true),
            ("-0", true),
            ("0.5", true),
            ("100", true),
            ("0.00001", true),
            ("0.000001", false),
            ("1.0", false),
            ("01", false),
            (".5", false),
            ("1e3", false),
            ("+1", false),
            ("0.1234567890123456", false),
            ("9999999999999999", false),
            // 16 digits: not taken (zeros of the integer part are counted, conservatively).
            ("1000000000000000", false),
            ("100000000000000", true),
            ("NaN", false),
        ] {
            assert_eq!(is_shortest(t), yes, "{t}");
            if yes {
                assert_eq!(number(t.parse().unwrap()), t);
            }
        }
    }

    #[test]
    fn fast_numbers_are_rusts_numbers() {
        let rust = |x: f64| {
            let a = x.abs();
            if a != 0.0 && !(1e-5..1e16).contains(&a) {
                format!("{x:e}")
            } else {
                format!("{x}")
            }
        };
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        let mut xs = vec![
            0.0, -0.0, 1.0, -1.0, 123.0, 1e-5, 9.99e-6, 1e16, 9.999e15, 0.1,
        ];
        xs.extend([f64::NAN, f64::INFINITY, f64::MAX, f64::MIN_POSITIVE, 5e-324]);
        for k in -330..310 {
            let p = 10f64.powi(k);
            xs.extend([p, p * 1.5, p * (1.0 - 1e-16), p * (1.0 + 1e-15), -p]);
        }
        for _ in 0..200_000 {
            z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut y = z;
            y = (y ^ (y >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            y = (y ^ (y >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            xs.push(f64::from_bits(y ^ (y >> 31)));
            xs.push((y >> 11) as f64 / (1u64 << 53) as f64 * 100.0);
        }
        for x in xs {
            let (fast, slow) = (number(x), rust(x));
            if fast != slow {
                // A tie between two shortest forms (ryu rounds half to even): the same form
                // and length, and it reads back exactly.
                assert_eq!(fast.len(), slow.len(), "{fast} {slow}");
                assert_eq!(fast.contains('e'), slow.contains('e'), "{fast} {slow}");
                assert_eq!(fast.parse::<f64>().unwrap(), x, "{fast}");
            }
        }
    }
}
