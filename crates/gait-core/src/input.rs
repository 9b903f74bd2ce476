//! Bounded reads, in one place for every reader: a file that is not a regular file
//! (a device such as `/dev/zero`, a FIFO, a pipe) is read up to [`limit`] bytes and
//! refused beyond; a line longer than [`MAX_LINE`] bytes is an error naming the file
//! and the row; the buffer of a whole file is reserved with `try_reserve`, so that a
//! file too large for the memory is an error, not an abort.
//!
//! The limit for non-regular files is [`DEFAULT_LIMIT`] (1 GiB) unless the front-end
//! raises it ([`set_limit`]: the CLI's `--max-input-bytes`).
//!
//! ```
//! use std::path::Path;
//! // A device of endless zeros, read with a limit of 1 kB.
//! let zeros = std::io::repeat(0);
//! let err = gait_core::input::read_limited(zeros, Path::new("/dev/zero"), 1024).unwrap_err();
//! assert!(err.to_string().contains("not a regular file"), "{err}");
//! ```

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// The default size limit of a non-regular file: 1 GiB.
pub const DEFAULT_LIMIT: u64 = 1 << 30;

/// The longest line (bytes) a text table may hold: 16 MiB (a kinematics row of 1,000
/// columns is about 10 kB).
pub const MAX_LINE: usize = 16 << 20;

static LIMIT: AtomicU64 = AtomicU64::new(DEFAULT_LIMIT);

/// The size limit of a non-regular file in force.
pub fn limit() -> u64 {
    LIMIT.load(Ordering::Relaxed)
}

/// Sets the size limit of non-regular files (bytes) for the process.
pub fn set_limit(bytes: u64) {
    LIMIT.store(bytes, Ordering::Relaxed);
}

/// The error of a read over the limit, or of a buffer that cannot be reserved.
fn too_large(path: &Path, what: String) -> io::Error {
    io::Error::new(
        io::ErrorKind::OutOfMemory,
        format!("{}: {what}", path.display()),
    )
}

/// Reads a whole file: a regular file into a buffer reserved for its size (an error,
/// not an abort, when the memory cannot hold it); any other file (device, FIFO) up to
/// [`limit`] bytes, an error beyond.
pub fn read_bounded(path: &Path) -> io::Result<Vec<u8>> {
    let file = File::open(path)?;
    let meta = file.metadata()?;
    let mut buf = Vec::new();
    if meta.is_file() {
        let len = usize::try_from(meta.len()).unwrap_or(usize::MAX);
        buf.try_reserve_exact(len).map_err(|_| {
            too_large(
                path,
                format!("{} bytes do not fit in the memory", meta.len()),
            )
        })?;
        let mut file = file;
        file.read_to_end(&mut buf)?;
        return Ok(buf);
    }
    read_limited(file, path, limit())
}

/// [`read_bounded`] for a text file: its bytes as UTF-8 text, [`io::ErrorKind::InvalidData`]
/// when they are not.
pub fn read_text_bounded(path: &Path) -> io::Result<String> {
    String::from_utf8(read_bounded(path)?).map_err(|e| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            format!(
                "not UTF-8 text (an invalid byte at byte {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })
}

/// Reads `reader` (named `path`) up to `limit` bytes; more is an error naming the limit.
pub fn read_limited(reader: impl Read, path: &Path, limit: u64) -> io::Result<Vec<u8>> {
    let mut buf = Vec::new();
    let got = reader.take(limit.saturating_add(1)).read_to_end(&mut buf)?;
    if got as u64 > limit {
        return Err(too_large(
            path,
            format!(
                "not a regular file (a device, FIFO or pipe) and longer than the limit of \
                 {limit} bytes; raise it with --max-input-bytes if the input is real"
            ),
        ));
    }
    Ok(buf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reader_over_the_limit_is_an_error() {
        let e = read_limited(io::repeat(0), Path::new("/dev/zero"), 1000).unwrap_err();
        assert!(e.to_string().contains("1000 bytes"), "{e}");
        let ok = read_limited(&b"abc"[..], Path::new("x"), 3).unwrap();
        assert_eq!(ok, b"abc");
    }
}
