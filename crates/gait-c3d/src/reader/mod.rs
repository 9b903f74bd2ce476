//! The C3D reader: header, parameter section and data section, byte by byte.
//!
//! Written for this crate (see `docs/c3d.md` for why c3dio is no longer used): it reads
//! what real writers produce — names with spaces or in lower case, a parameter stored
//! before its group, a parameter section longer than its block count, a last record
//! whose offset points past the section, analog scales in `SCALE2`, a file shorter than
//! its frame count — and records each such deviation as a [`Warning`] with its byte
//! offset. What it cannot read is a [`C3dError`] naming the file and the byte offset.
//!
//! Every length taken from the file (a name, a dimension, a frame count) is checked
//! against the bytes actually present before anything is allocated from it.
//!
//! Values follow the reference reader ezc3d where the standard leaves room: the point
//! scale is `POINT:SCALE` (else the header's), the frame count `POINT:FRAMES` when it is
//! not 0, the point count `POINT:USED`, the analog channels `ANALOG:USED`, the analog
//! samples per frame `ANALOG:RATE / POINT:RATE`; an analog sample is
//! `(raw − |OFFSET|)·SCALE·GEN_SCALE` with integer raw values signed 16-bit; a point
//! whose fourth word (residual) is negative is missing. The MIPS format (big-endian
//! integers and IEEE floats) is read as BTK reads it.

mod data;
mod header;
mod parameters;
mod processor;

use std::fmt;
use std::path::Path;

use crate::error::C3dError;

pub use data::{Analogs, Points};
pub use header::{Header, HeaderEvent};
pub use parameters::{Group, Parameter, ParameterSection, Value};
pub use processor::Processor;

use data::read_data;
use header::read_header;
use parameters::{count_param, read_parameters};

/// Size of a C3D block (bytes).
pub const BLOCK: usize = 512;

/// Something a writer did that the reader tolerated, with where it is.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Warning {
    /// Byte offset in the file (0-based), when the warning is about one place.
    pub offset: Option<usize>,
    /// What was tolerated.
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.offset {
            Some(o) => write!(f, "byte {o}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

/// A whole C3D file.
#[derive(Debug, Clone, PartialEq)]
pub struct C3dFile {
    /// How the file encodes numbers.
    pub processor: Processor,
    /// The 512-byte header.
    pub header: Header,
    /// Every parameter, in file order.
    pub parameters: ParameterSection,
    /// The point samples.
    pub points: Points,
    /// The analog samples.
    pub analogs: Analogs,
    /// What was tolerated, in file order.
    pub warnings: Vec<Warning>,
    /// The file's length (bytes).
    pub len: usize,
}

/// The file's bytes read in its processor's format; errors name the file.
struct Bytes<'a> {
    path: &'a Path,
    b: &'a [u8],
    p: Processor,
}

impl Bytes<'_> {
    fn u8(&self, at: usize) -> Option<u8> {
        self.b.get(at).copied()
    }
    fn w(&self, at: usize) -> Option<[u8; 2]> {
        Some([*self.b.get(at)?, *self.b.get(at + 1)?])
    }
    fn u16(&self, at: usize) -> Option<u16> {
        self.w(at).map(|w| self.p.u16(w))
    }
    fn i16(&self, at: usize) -> Option<i16> {
        self.w(at).map(|w| self.p.i16(w))
    }
    fn f32(&self, at: usize) -> Option<f32> {
        let s = self.b.get(at..at + 4)?;
        Some(self.p.f32([s[0], s[1], s[2], s[3]]))
    }
    fn bad(&self, offset: usize, reason: impl Into<String>) -> C3dError {
        C3dError::Parameters {
            path: self.path.to_owned(),
            offset,
            reason: reason.into(),
        }
    }
}

/// C3D text: NUL bytes dropped, trailing blanks trimmed; bytes above 127 read as Latin-1.
fn text(raw: &[u8]) -> String {
    let s: String = raw
        .iter()
        .filter(|&&c| c != 0)
        .map(|&c| char::from(c))
        .collect();
    s.trim_end_matches(' ').to_owned()
}

/// Reads a whole C3D file held in memory; `path` names it in errors.
pub fn read(path: &Path, bytes: &[u8]) -> Result<C3dFile, C3dError> {
    let mut warnings = Vec::new();
    let (processor, header) = read_header(path, bytes)?;
    let parameters = read_parameters(path, bytes, &header, processor, &mut warnings)?;
    let (points, analogs) = read_data(path, bytes, &header, processor, &parameters, &mut warnings)?;
    Ok(C3dFile {
        processor,
        header,
        parameters,
        points,
        analogs,
        warnings,
        len: bytes.len(),
    })
}

/// Reads a whole C3D file from disk; an I/O error is [`C3dError::Io`] naming `path`.
pub fn read_path(path: impl AsRef<Path>) -> Result<C3dFile, C3dError> {
    let path = path.as_ref();
    let bytes = gait_core::input::read_bounded(path).map_err(|source| C3dError::Io {
        path: path.to_owned(),
        source,
    })?;
    read(path, &bytes)
}

/// Reads a whole C3D file from any byte source (an open file, a network stream, an
/// archive entry, a byte slice); `name` names the source in errors, where a path would
/// be, so the errors read as [`read_path`]'s for a file of that name.
///
/// The source is read to its end first (an I/O error is [`C3dError::Io`]); the bytes
/// are then read as by [`read`], with the same bounds on what is allocated.
pub fn read_from<R: std::io::Read>(
    name: impl AsRef<Path>,
    mut source: R,
) -> Result<C3dFile, C3dError> {
    let name = name.as_ref();
    let mut bytes = Vec::new();
    source
        .read_to_end(&mut bytes)
        .map_err(|source| C3dError::Io {
            path: name.to_owned(),
            source,
        })?;
    read(name, &bytes)
}

/// Reads only the header and the parameter section (no sample decoded).
pub fn read_metadata(
    path: &Path,
    bytes: &[u8],
) -> Result<(Processor, Header, ParameterSection, Vec<Warning>), C3dError> {
    let mut warnings = Vec::new();
    let (processor, header) = read_header(path, bytes)?;
    let parameters = read_parameters(path, bytes, &header, processor, &mut warnings)?;
    Ok((processor, header, parameters, warnings))
}
