//! Where a log's bytes come from: a file, a pipe, a FIFO, standard input (the path `-`), each
//! read once from its start, gzip-compressed or not; the format (CSV or a MAT-file) told from
//! the first bytes, which are kept and read again from memory, so nothing needs to seek.

use super::LogError;
use std::io::{self, Read};
use std::path::Path;

/// The path that names standard input.
pub const STDIN: &str = "-";

/// The magic bytes that tell a format, the longest first.
const MAGIC: [&[u8]; 3] = [
    b"MATLAB 5.0 MAT-file",
    b"MATLAB 7.3 MAT-file",
    &[0x1f, 0x8b],
];

/// What a log's first bytes say it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Text with a header line.
    Csv,
    /// A MATLAB MAT-file (level 5, or the HDF5-based 7.3, which is refused when read).
    Mat,
}

/// A log opened for reading: its name in messages, its format, its bytes from the start, and
/// its size on disk when known (for progress; `None` for a pipe or compressed data).
pub struct Source {
    /// The name in messages: the path, or `stdin`.
    pub name: String,
    /// CSV or MAT, from the first bytes (or a `.mat` name).
    pub format: Format,
    /// Whether the bytes were gzip-compressed (and are read decompressed).
    pub gzip: bool,
    /// The bytes, decompressed, from the first one.
    pub reader: Box<dyn Read + Send>,
    /// The size of a plain file on disk.
    pub size: Option<u64>,
}

/// Whether `path` names standard input (`-`).
pub fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == STDIN
}

/// Open the log at `path` (`-`: standard input) for one pass: gzip (by its magic bytes)
/// decompressed as it is read, the format told from the first bytes: a MAT-file by its
/// header text, or by a `.mat` name (also `.mat.gz`).
pub fn open(path: &Path) -> Result<Source, LogError> {
    let name = if is_stdin(path) {
        "stdin".to_string()
    } else {
        path.display().to_string()
    };
    let io_err = |error: io::Error| LogError::Io {
        source_name: name.clone(),
        error,
    };
    let (raw, size): (Box<dyn Read + Send>, Option<u64>) = if is_stdin(path) {
        (Box::new(io::stdin()), None)
    } else {
        let file = std::fs::File::open(path).map_err(io_err)?;
        let meta = file.metadata().map_err(io_err)?;
        if meta.is_dir() {
            return Err(io_err(io::Error::other("is a directory")));
        }
        let size = meta.is_file().then_some(meta.len());
        (Box::new(file), size)
    };
    let (head, raw) = sniff(raw).map_err(io_err)?;
    let gzip = head.starts_with(&[0x1f, 0x8b]);
    let (head, reader, size) = if gzip {
        let inflated: Box<dyn Read + Send> = Box::new(flate2::read::MultiGzDecoder::new(raw));
        let (head, reader) = sniff(inflated).map_err(io_err)?;
        (head, reader, None)
    } else {
        (head, raw, size)
    };
    let named_mat = {
        let s = path.to_string_lossy().to_ascii_lowercase();
        s.ends_with(".mat") || s.ends_with(".mat.gz")
    };
    let format = if head.starts_with(b"MATLAB 5.0 MAT-file")
        || head.starts_with(b"MATLAB 7.3 MAT-file")
        || named_mat
    {
        Format::Mat
    } else {
        Format::Csv
    };
    Ok(Source {
        name,
        format,
        gzip,
        reader,
        size,
    })
}

/// The first bytes of `r`, as many as tell whether it starts with one of the [`MAGIC`]
/// prefixes (what one read gives, and more only while they could still be one: a live
/// stream's first line is not held back), and a reader that gives them again, then the rest.
fn sniff(mut r: Box<dyn Read + Send>) -> io::Result<(Vec<u8>, Box<dyn Read + Send>)> {
    let mut head = Vec::with_capacity(64);
    let mut buf = [0u8; 64];
    loop {
        let undecided = head.is_empty()
            || MAGIC
                .iter()
                .any(|m| head.len() < m.len() && m.starts_with(&head));
        if !undecided {
            break;
        }
        let n = match r.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        head.extend_from_slice(&buf[..n]);
    }
    let again: Box<dyn Read + Send> = Box::new(io::Cursor::new(head.clone()).chain(r));
    Ok((head, again))
}

impl Source {
    /// All the bytes (a MAT-file is read whole).
    pub fn bytes(mut self) -> Result<Vec<u8>, LogError> {
        let mut bytes = Vec::new();
        self.reader
            .read_to_end(&mut bytes)
            .map_err(|error| LogError::Io {
                source_name: self.name.clone(),
                error,
            })?;
        Ok(bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn gzip_and_mat_are_told_from_the_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let csv = b"t,position,input\n0,0,0\n";
        let plain = dir.path().join("log.txt");
        std::fs::write(&plain, csv).unwrap();
        let gz = dir.path().join("log.bin");
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
        e.write_all(csv).unwrap();
        std::fs::write(&gz, e.finish().unwrap()).unwrap();
        for (p, gzip) in [(&plain, false), (&gz, true)] {
            let s = open(p).unwrap();
            assert_eq!((s.format, s.gzip), (Format::Csv, gzip));
            assert_eq!(s.bytes().unwrap(), csv);
        }
        let mat = dir.path().join("x.dat");
        std::fs::write(&mat, b"MATLAB 5.0 MAT-file, whatever").unwrap();
        assert_eq!(open(&mat).unwrap().format, Format::Mat);
        // A file shorter than the sniffed prefix is read whole.
        let short = dir.path().join("s");
        std::fs::write(&short, b"t\n").unwrap();
        assert_eq!(open(&short).unwrap().bytes().unwrap(), b"t\n");
    }
}
