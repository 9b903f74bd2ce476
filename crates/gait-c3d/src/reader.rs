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

use std::fmt;
use std::path::Path;

use crate::error::C3dError;

/// Size of a C3D block (bytes).
pub const BLOCK: usize = 512;

/// How the file encodes integers and floats (byte 4 of the parameter section).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[non_exhaustive]
pub enum Processor {
    /// 84: little-endian integers, IEEE floats.
    Intel,
    /// 85: little-endian integers, DEC VAX F floats.
    Dec,
    /// 86: big-endian integers and IEEE floats (SGI/MIPS).
    Mips,
}

impl Processor {
    fn from_byte(value: u8) -> Option<Self> {
        match value {
            84 => Some(Self::Intel),
            85 => Some(Self::Dec),
            86 => Some(Self::Mips),
            _ => None,
        }
    }

    /// `Intel`, `DEC` or `MIPS`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Intel => "Intel",
            Self::Dec => "DEC",
            Self::Mips => "MIPS",
        }
    }

    /// A 16-bit signed integer.
    pub fn i16(self, b: [u8; 2]) -> i16 {
        match self {
            Self::Intel | Self::Dec => i16::from_le_bytes(b),
            Self::Mips => i16::from_be_bytes(b),
        }
    }

    /// A 16-bit unsigned integer.
    pub fn u16(self, b: [u8; 2]) -> u16 {
        match self {
            Self::Intel | Self::Dec => u16::from_le_bytes(b),
            Self::Mips => u16::from_be_bytes(b),
        }
    }

    /// A 32-bit float.
    pub fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Self::Intel => f32::from_le_bytes(b),
            Self::Mips => f32::from_be_bytes(b),
            Self::Dec => {
                // VAX F: words swapped, exponent biased by 128 instead of 127 and the
                // binary point one place further: the IEEE value of the swapped bytes / 4.
                if b[1] == 0 && b[0] == 0 {
                    0.0
                } else {
                    f32::from_le_bytes([b[2], b[3], b[0], b[1]]) / 4.0
                }
            }
        }
    }
}

/// Something a writer did that the reader tolerated, with where it is.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Warning {
    /// Byte offset in the file (0-based), when the warning is about one place.
    pub offset: Option<usize>,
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

/// An event of the header's event block.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HeaderEvent {
    pub label: String,
    pub time_s: f32,
    /// Display flag (0 off, 1 on).
    pub display: u8,
}

/// The 512-byte header, every field.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// Block number (1-based) where the parameter section starts.
    pub parameter_block: usize,
    /// Number of 3D points per frame.
    pub points: u16,
    /// Analog measurements per frame, all channels and samples together.
    pub analog_per_frame: u16,
    /// First stored frame (1-based, as stored).
    pub first_frame: u16,
    /// Last stored frame (as stored).
    pub last_frame: u16,
    /// Maximum interpolation gap (frames).
    pub max_gap: u16,
    /// Point scale factor (negative: float data).
    pub scale: f32,
    /// Block number (1-based) where the data section starts.
    pub data_block: usize,
    /// Analog samples per channel per frame.
    pub analog_samples_per_frame: u16,
    /// Point frame rate (Hz).
    pub frame_rate: f32,
    /// The header's event block (only the used events).
    pub events: Vec<HeaderEvent>,
}

/// The value of one parameter.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Value {
    /// Character data, split into strings along the first dimension (NUL bytes dropped,
    /// trailing blanks trimmed).
    Text(Vec<String>),
    /// Bytes (signed, as ezc3d and BTK read them).
    Bytes(Vec<i8>),
    /// 16-bit integers.
    Ints(Vec<i16>),
    /// 32-bit floats.
    Floats(Vec<f32>),
}

/// One parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The name as stored (trailing blanks and NULs trimmed).
    pub name: String,
    pub description: String,
    pub locked: bool,
    /// The dimensions as stored (empty: a scalar).
    pub dims: Vec<usize>,
    pub value: Value,
    /// Byte offset of the record in the file.
    pub offset: usize,
}

impl Parameter {
    /// The data type as C3D codes it: -1 char, 1 byte, 2 integer, 4 float.
    pub fn kind(&self) -> i8 {
        match self.value {
            Value::Text(_) => -1,
            Value::Bytes(_) => 1,
            Value::Ints(_) => 2,
            Value::Floats(_) => 4,
        }
    }

    /// The value as numbers (integers, bytes and floats alike).
    pub fn numbers(&self) -> Option<Vec<f64>> {
        match &self.value {
            Value::Ints(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Bytes(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Floats(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Text(_) => None,
        }
    }

    /// The first number, if any.
    pub fn first_number(&self) -> Option<f64> {
        self.numbers().and_then(|v| v.first().copied())
    }

    /// The value as strings (character parameters only).
    pub fn strings(&self) -> Option<&[String]> {
        match &self.value {
            Value::Text(v) => Some(v),
            _ => None,
        }
    }

    /// A short rendering for error messages.
    pub fn describe(&self) -> String {
        let s = match &self.value {
            Value::Text(v) => format!("{v:?}"),
            Value::Bytes(v) => format!("{v:?}"),
            Value::Ints(v) => format!("{v:?}"),
            Value::Floats(v) => format!("{v:?}"),
        };
        if s.chars().count() > 120 {
            format!("{}…", s.chars().take(120).collect::<String>())
        } else {
            s
        }
    }
}

/// One group with its parameters, in file order.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub id: u8,
    /// The name as stored (trailing blanks and NULs trimmed).
    pub name: String,
    pub description: String,
    pub locked: bool,
    pub parameters: Vec<Parameter>,
}

/// The parameter section: the groups in file order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParameterSection {
    pub groups: Vec<Group>,
}

fn same_name(a: &str, b: &str) -> bool {
    a.trim().eq_ignore_ascii_case(b.trim())
}

impl ParameterSection {
    /// A group by name (case-insensitive, surrounding blanks ignored).
    pub fn group(&self, name: &str) -> Option<&Group> {
        self.groups.iter().find(|g| same_name(&g.name, name))
    }

    /// A parameter by group and name (case-insensitive, surrounding blanks ignored).
    pub fn get(&self, group: &str, name: &str) -> Option<&Parameter> {
        self.group(group)?
            .parameters
            .iter()
            .find(|p| same_name(&p.name, name))
    }

    /// The strings of `GROUP:NAME`, `GROUP:NAME2`, `GROUP:NAME3`, … joined (as writers
    /// split lists longer than 255 entries).
    pub fn joined_strings(&self, group: &str, name: &str) -> Vec<String> {
        let mut out = Vec::new();
        let mut k = 1;
        while let Some(p) = self.get(group, &suffixed(name, k)) {
            out.extend(p.strings().unwrap_or_default().iter().cloned());
            k += 1;
        }
        out
    }

    /// The numbers of `GROUP:NAME`, `GROUP:NAME2`, … joined.
    pub fn joined_numbers(&self, group: &str, name: &str) -> Vec<f64> {
        let mut out = Vec::new();
        let mut k = 1;
        while let Some(p) = self.get(group, &suffixed(name, k)) {
            out.extend(p.numbers().unwrap_or_default());
            k += 1;
        }
        out
    }
}

fn suffixed(name: &str, k: usize) -> String {
    if k == 1 {
        name.to_owned()
    } else {
        format!("{name}{k}")
    }
}

/// The point data: `frames × points` samples `[x, y, z, residual]`; a missing sample
/// has a negative residual (−1) and NaN coordinates.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Points {
    /// `POINT:LABELS`, `LABELS2`, … (as stored, trailing blanks trimmed), one per point.
    pub labels: Vec<String>,
    pub count: usize,
    /// Frames read (all those declared, or as many as the file holds).
    pub frames: usize,
    /// Frames the file declares (`POINT:FRAMES`, else the header's first..last).
    pub frames_declared: usize,
    /// Byte offset of the data section and bytes per frame (points and analogs).
    pub data_start: usize,
    pub frame_bytes: u64,
    /// Frame rate (Hz).
    pub rate: f64,
    /// The scale the data were decoded with (negative: float data).
    pub scale: f64,
    samples: Vec<[f64; 4]>,
}

impl Points {
    /// Sample of point `point` at stored frame `frame` (0-based): `None` when missing.
    pub fn get(&self, frame: usize, point: usize) -> Option<[f64; 3]> {
        let s = self.samples.get(self.index(frame, point)?)?;
        (s[3] >= 0.0).then_some([s[0], s[1], s[2]])
    }

    /// The residual of a sample (negative: missing).
    pub fn residual(&self, frame: usize, point: usize) -> f64 {
        self.index(frame, point)
            .and_then(|i| self.samples.get(i))
            .map_or(-1.0, |s| s[3])
    }

    /// Position of a sample in `samples` (`None` past the points or on overflow).
    fn index(&self, frame: usize, point: usize) -> Option<usize> {
        if point >= self.count {
            return None;
        }
        frame.checked_mul(self.count)?.checked_add(point)
    }
}

/// The analog data: `samples × channels`, scaled.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Analogs {
    /// `ANALOG:LABELS`, `LABELS2`, … (as stored, trailing blanks trimmed), one per channel.
    pub labels: Vec<String>,
    /// `ANALOG:UNITS`, `UNITS2`, … (empty where not given).
    pub units: Vec<String>,
    pub count: usize,
    /// Samples per channel per point frame.
    pub per_frame: usize,
    /// Sampling rate (Hz).
    pub rate: f64,
    values: Vec<f64>,
}

impl Analogs {
    /// Samples per channel.
    pub fn samples(&self) -> usize {
        self.values.len().checked_div(self.count).unwrap_or(0)
    }

    /// Sample `sample` (0-based, at the analog rate) of channel `channel`.
    pub fn get(&self, sample: usize, channel: usize) -> Option<f64> {
        if channel >= self.count {
            return None;
        }
        let i = sample.checked_mul(self.count)?.checked_add(channel)?;
        self.values.get(i).copied()
    }

    /// One channel, all samples.
    pub fn channel(&self, channel: usize) -> Vec<f64> {
        if channel >= self.count {
            return Vec::new();
        }
        self.values
            .iter()
            .skip(channel)
            .step_by(self.count)
            .copied()
            .collect()
    }
}

/// A whole C3D file.
#[derive(Debug, Clone, PartialEq)]
pub struct C3dFile {
    pub processor: Processor,
    pub header: Header,
    pub parameters: ParameterSection,
    pub points: Points,
    pub analogs: Analogs,
    /// What was tolerated, in file order.
    pub warnings: Vec<Warning>,
    /// The file's length (bytes).
    pub len: usize,
}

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

fn read_header(path: &Path, bytes: &[u8]) -> Result<(Processor, Header), C3dError> {
    if bytes.is_empty() {
        return Err(C3dError::Empty {
            path: path.to_owned(),
        });
    }
    if bytes.len() < BLOCK {
        return Err(C3dError::Truncated {
            path: path.to_owned(),
            section: "header",
            needed: BLOCK,
            len: bytes.len(),
        });
    }
    if bytes[1] != 0x50 {
        return Err(C3dError::Header {
            path: path.to_owned(),
            reason: format!("byte 1 is {:#04x}, a C3D file has 0x50", bytes[1]),
        });
    }
    let parameter_block = bytes[0] as usize;
    if parameter_block < 2 {
        return Err(C3dError::Header {
            path: path.to_owned(),
            reason: format!(
                "byte 0: parameter section at block {parameter_block}; it must follow the header (block ≥ 2)"
            ),
        });
    }
    let pstart = (parameter_block - 1) * BLOCK;
    if bytes.len() < pstart + 4 {
        return Err(C3dError::Truncated {
            path: path.to_owned(),
            section: "parameter section",
            needed: pstart + 4,
            len: bytes.len(),
        });
    }
    let processor =
        Processor::from_byte(bytes[pstart + 3]).ok_or(C3dError::UnsupportedProcessor {
            path: path.to_owned(),
            offset: pstart + 3,
            value: bytes[pstart + 3],
        })?;
    let r = Bytes {
        path,
        b: bytes,
        p: processor,
    };
    // All inside the first 512 bytes, checked above.
    let w = |word: usize| r.u16(2 * (word - 1)).unwrap_or(0);
    let f = |word: usize| r.f32(2 * (word - 1)).unwrap_or(0.0);
    let n_events = usize::from(w(151)).min(18);
    let events = (0..n_events)
        .map(|i| HeaderEvent {
            time_s: f(153 + 2 * i),
            display: bytes[376 + i],
            label: text(&bytes[396 + 4 * i..400 + 4 * i]),
        })
        .collect();
    let header = Header {
        parameter_block,
        points: w(2),
        analog_per_frame: w(3),
        first_frame: w(4),
        last_frame: w(5),
        max_gap: w(6),
        scale: f(7),
        data_block: usize::from(w(9)),
        analog_samples_per_frame: w(10),
        frame_rate: f(11),
        events,
    };
    Ok((processor, header))
}

struct Pending {
    gid: u8,
    param: Parameter,
}

fn read_parameters(
    path: &Path,
    bytes: &[u8],
    header: &Header,
    processor: Processor,
    warnings: &mut Vec<Warning>,
) -> Result<ParameterSection, C3dError> {
    let r = Bytes {
        path,
        b: bytes,
        p: processor,
    };
    let pstart = (header.parameter_block - 1) * BLOCK;
    let nblocks = bytes[pstart + 2] as usize;
    let declared_end = pstart + nblocks * BLOCK;
    let data_start = header.data_block.saturating_sub(1) * BLOCK;
    // The records may run past the declared block count (warned) but not past the file.
    let limit = bytes.len();
    let mut groups: Vec<Group> = Vec::new();
    let mut pending: Vec<Pending> = Vec::new();
    let mut pos = pstart + 4;
    let mut past_declared = false;
    let mut warn = |offset: usize, message: String| {
        warnings.push(Warning {
            offset: Some(offset),
            message,
        })
    };
    loop {
        let (Some(len_byte), Some(id_byte)) = (r.u8(pos), r.u8(pos + 1)) else {
            warn(
                pos,
                "the file ends inside the parameter section (no terminating record)".into(),
            );
            break;
        };
        let nl = len_byte as i8;
        if nl == 0 {
            break;
        }
        if !past_declared && pos >= declared_end {
            past_declared = true;
            warn(
                pos,
                format!(
                    "parameter records continue past the {nblocks} block(s) the section declares (byte {declared_end})"
                ),
            );
        }
        let id = id_byte as i8;
        let name_len = nl.unsigned_abs() as usize;
        let name_start = pos + 2;
        let offset_pos = name_start + name_len;
        if offset_pos + 2 > limit {
            return Err(r.bad(
                pos,
                format!("record name of {name_len} bytes runs past the end of the file"),
            ));
        }
        let name = text(&bytes[name_start..offset_pos]);
        let next = r.u16(offset_pos).unwrap_or(0);
        let next_pos = (next != 0).then_some(offset_pos + usize::from(next));
        let body = offset_pos + 2;
        let record_end = next_pos.unwrap_or(limit).min(limit);
        let seq_end = if id < 0 {
            let gid = id.unsigned_abs();
            let (description, end) = description(&r, body, record_end, &name)?;
            if let Some(g) = groups.iter_mut().find(|g| g.id == gid) {
                warn(
                    pos,
                    format!(
                        "group id {gid} defined twice ({} and {name}); the second kept",
                        g.name
                    ),
                );
                g.name = name;
                g.description = description;
                g.locked = nl < 0;
            } else {
                groups.push(Group {
                    id: gid,
                    name,
                    description,
                    locked: nl < 0,
                    parameters: Vec::new(),
                });
            }
            end
        } else if id > 0 {
            let (param, end) = parameter(&r, pos, body, record_end, name, nl < 0)?;
            pending.push(Pending {
                gid: id as u8,
                param,
            });
            end
        } else {
            warn(pos, format!("record {name:?} has group id 0: skipped"));
            body
        };
        let Some(np) = next_pos else { break };
        if np != seq_end {
            if np < seq_end {
                return Err(r.bad(
                    offset_pos,
                    format!(
                        "record {:?}: its offset to the next record ({next}) points inside its own contents, which end at byte {seq_end}",
                        text(&bytes[name_start..offset_pos])
                    ),
                ));
            }
            // A gap between records: follow the offset, as the standard says.
            if np < limit && np < data_start.max(declared_end) {
                warn(
                    offset_pos,
                    format!("{} unused byte(s) after a record; the next record is read at byte {np}, where the offset points", np - seq_end),
                );
            }
        }
        if np >= limit || (np >= declared_end && np >= data_start) {
            warn(
                offset_pos,
                format!("the last record's offset points to byte {np}, past the parameter section; the section ends there"),
            );
            break;
        }
        pos = np;
    }
    for Pending { gid, param } in pending {
        match groups.iter_mut().find(|g| g.id == gid) {
            Some(g) => {
                if let Some(old) = g.parameters.iter_mut().find(|p| p.name == param.name) {
                    warn(
                        param.offset,
                        format!(
                            "parameter {}:{} stored twice; the second kept",
                            g.name, param.name
                        ),
                    );
                    *old = param;
                } else {
                    g.parameters.push(param);
                }
            }
            None => warn(
                param.offset,
                format!(
                    "parameter {} belongs to group id {gid}, which the file does not define: skipped",
                    param.name
                ),
            ),
        }
    }
    if groups.is_empty() {
        warnings.push(Warning {
            offset: Some(pstart),
            message: format!(
                "the parameter section ({nblocks} block(s)) holds no group: counts, scale and rate taken from the header"
            ),
        });
    }
    Ok(ParameterSection { groups })
}

/// A description (length byte + text) at `at`; returns it and the byte after it.
fn description(
    r: &Bytes<'_>,
    at: usize,
    record_end: usize,
    name: &str,
) -> Result<(String, usize), C3dError> {
    let Some(n) = r.u8(at) else {
        return Err(r.bad(
            at,
            format!("record {name:?}: the file ends before its description"),
        ));
    };
    let end = at + 1 + n as usize;
    // A description running past the next record is cut there (writers pad with garbage).
    let cut = end.min(record_end.max(at + 1)).min(r.b.len());
    Ok((text(&r.b[at + 1..cut]), end))
}

fn parameter(
    r: &Bytes<'_>,
    pos: usize,
    body: usize,
    record_end: usize,
    name: String,
    locked: bool,
) -> Result<(Parameter, usize), C3dError> {
    let (Some(kind), Some(ndims)) = (r.u8(body), r.u8(body + 1)) else {
        return Err(r.bad(
            body,
            format!("parameter {name:?}: the file ends before its type and dimensions"),
        ));
    };
    let kind = kind as i8;
    let ndims = ndims as usize;
    let dims_end = body + 2 + ndims;
    if dims_end > record_end {
        return Err(r.bad(
            body + 1,
            format!("parameter {name:?}: {ndims} dimensions run past the record (next record at byte {record_end})"),
        ));
    }
    let dims: Vec<usize> = r.b[body + 2..dims_end]
        .iter()
        .map(|&d| d as usize)
        .collect();
    let width = match kind {
        -1 | 1 => 1,
        2 => 2,
        4 => 4,
        _ => {
            return Err(r.bad(
                body,
                format!("parameter {name:?}: data type {kind} is not -1, 1, 2 or 4"),
            ))
        }
    };
    // Up to 255 dimensions of up to 255 each (the standard says 7, files say anything):
    // a saturating product, checked against the record before use (issue 14: the plain
    // product overflowed on a fuzzed file with 255 dimensions).
    let count: u64 = dims
        .iter()
        .fold(1u64, |acc, &d| acc.saturating_mul(d as u64));
    let data_end = (dims_end as u64).saturating_add(count.saturating_mul(width as u64));
    if data_end > record_end as u64 {
        return Err(r.bad(
            dims_end,
            format!("parameter {name:?}: {count} values of {width} byte(s) run past the record (next record at byte {record_end})"),
        ));
    }
    let data_end = data_end as usize;
    let data = &r.b[dims_end..data_end];
    let p = r.p;
    let value = match kind {
        -1 => {
            let strings = if dims.is_empty() {
                vec![text(data)]
            } else {
                let row = dims[0];
                if row == 0 {
                    Vec::new()
                } else {
                    data.chunks(row).map(text).collect()
                }
            };
            Value::Text(strings)
        }
        1 => Value::Bytes(data.iter().map(|&b| b as i8).collect()),
        2 => Value::Ints(data.chunks_exact(2).map(|c| p.i16([c[0], c[1]])).collect()),
        _ => Value::Floats(
            data.chunks_exact(4)
                .map(|c| p.f32([c[0], c[1], c[2], c[3]]))
                .collect(),
        ),
    };
    let (description, end) = description(r, data_end, record_end, &name)?;
    Ok((
        Parameter {
            name,
            description,
            locked,
            dims,
            value,
            offset: pos,
        },
        end,
    ))
}

/// An integer parameter read as unsigned 16-bit (writers store counts above 32767 so).
/// A count stored as a float must be a whole number in 0..=65535, as a 16-bit one is:
/// a larger one would size the labels and the frame before the file can bound them.
fn count_param(
    path: &Path,
    params: &ParameterSection,
    group: &str,
    name: &str,
) -> Result<Option<usize>, C3dError> {
    let Some(p) = params.get(group, name) else {
        return Ok(None);
    };
    Ok(match &p.value {
        Value::Ints(v) => v.first().map(|&x| usize::from(x as u16)),
        Value::Bytes(v) => v.first().map(|&x| usize::from(x as u8)),
        Value::Floats(v) => match v.first() {
            None => None,
            Some(&x) if x.is_finite() && x >= 0.0 && x <= f32::from(u16::MAX) => Some(x as usize),
            Some(_) => {
                return Err(C3dError::BadParameter {
                    path: path.to_owned(),
                    group: group.into(),
                    name: name.into(),
                    value: p.describe(),
                    reason: "a count must be a whole number from 0 to 65535".into(),
                })
            }
        },
        Value::Text(_) => None,
    })
}

fn read_data(
    path: &Path,
    bytes: &[u8],
    header: &Header,
    processor: Processor,
    params: &ParameterSection,
    warnings: &mut Vec<Warning>,
) -> Result<(Points, Analogs), C3dError> {
    let mut warn =
        |offset: Option<usize>, message: String| warnings.push(Warning { offset, message });
    let point_count = match count_param(path, params, "POINT", "USED")? {
        Some(n) => {
            if n != usize::from(header.points) {
                warn(
                    None,
                    format!(
                        "POINT:USED = {n} but the header says {} points; POINT:USED used",
                        header.points
                    ),
                );
            }
            n
        }
        None => usize::from(header.points),
    };
    let scale = match params.get("POINT", "SCALE").and_then(|p| p.first_number()) {
        Some(s) => {
            let h = f64::from(header.scale);
            if (s - h).abs() > 1e-6 * h.abs().max(1e-12) {
                warn(
                    None,
                    format!("POINT:SCALE = {s} but the header's scale is {h}; POINT:SCALE used"),
                );
            }
            s
        }
        None => f64::from(header.scale),
    };
    let header_frames = if header.last_frame >= header.first_frame {
        usize::from(header.last_frame - header.first_frame) + 1
    } else {
        0
    };
    let frames_declared = match count_param(path, params, "POINT", "FRAMES")? {
        Some(n) if n != 0 => {
            if n != header_frames {
                warn(
                    None,
                    format!(
                        "POINT:FRAMES = {n} but the header's frames {}..{} are {header_frames}; POINT:FRAMES used",
                        header.first_frame, header.last_frame
                    ),
                );
            }
            n
        }
        _ => header_frames,
    };
    // Point rate: POINT:RATE, else the header's.
    let header_rate = f64::from(header.frame_rate);
    let param_rate = params
        .get("POINT", "RATE")
        .and_then(|p| p.first_number())
        .unwrap_or(0.0);
    let rate = if (param_rate * 1e4) as i64 != (header_rate * 1e4) as i64 {
        if param_rate == 0.0 && (point_count != 0 || params.get("POINT", "RATE").is_none()) {
            header_rate
        } else {
            warn(
                None,
                format!("POINT:RATE = {param_rate} Hz but the header says {header_rate} Hz; POINT:RATE used"),
            );
            param_rate
        }
    } else {
        param_rate
    };
    let analog_count = match count_param(path, params, "ANALOG", "USED")? {
        Some(n) => n,
        None => {
            let spf = usize::from(header.analog_samples_per_frame);
            usize::from(header.analog_per_frame)
                .checked_div(spf)
                .unwrap_or(0)
        }
    };
    let analog_rate_param = params.get("ANALOG", "RATE").and_then(|p| p.first_number());
    let per_frame = if analog_count == 0 {
        usize::from(header.analog_samples_per_frame)
    } else if rate <= 0.0 {
        1
    } else {
        match analog_rate_param {
            Some(ar) if ar.is_finite() && ar >= 0.0 => {
                let n = (ar / rate) as usize;
                if n != usize::from(header.analog_samples_per_frame) {
                    warn(
                        None,
                        format!(
                            "ANALOG:RATE / POINT:RATE = {ar} / {rate} gives {n} samples per frame, the header says {}; {n} used",
                            header.analog_samples_per_frame
                        ),
                    );
                }
                n
            }
            _ => usize::from(header.analog_samples_per_frame),
        }
    };
    // The rate of the samples as stored (ezc3d's too): point rate × samples per frame.
    let analog_rate = if analog_count > 0 && rate > 0.0 {
        rate * per_frame as f64
    } else {
        analog_rate_param.unwrap_or(0.0)
    };
    let point_float = scale < 0.0;
    let analog_float = header.scale < 0.0;
    let pw = if point_float { 4 } else { 2 };
    let aw = if analog_float { 4 } else { 2 };
    // Counts are at most 65535 (16-bit) but samples per frame come from a float ratio
    // (saturated to usize::MAX at worst): saturating arithmetic, then bounded by the file.
    let frame_bytes = (point_count as u64 * 4 * pw).saturating_add(
        (analog_count as u64)
            .saturating_mul(per_frame as u64)
            .saturating_mul(aw),
    );
    let data_start = header.data_block.saturating_sub(1) * BLOCK;
    if header.data_block == 0 && frames_declared > 0 && frame_bytes > 0 {
        return Err(C3dError::Header {
            path: path.to_owned(),
            reason: "byte 16: the data section is at block 0".into(),
        });
    }
    let available = (bytes.len().saturating_sub(data_start) as u64)
        .checked_div(frame_bytes)
        .unwrap_or(frames_declared as u64);
    let frames = if (frames_declared as u64) > available {
        warn(
            Some(data_start),
            format!(
                "the file holds {available} of the {frames_declared} frames declared (the data section starting at byte {data_start} is {} bytes, {frame_bytes} per frame); {available} read",
                bytes.len().saturating_sub(data_start)
            ),
        );
        available as usize
    } else {
        frames_declared
    };
    let r = Bytes {
        path,
        b: bytes,
        p: processor,
    };
    let mut labels = params.joined_strings("POINT", "LABELS");
    if labels.len() < point_count {
        warn(
            None,
            format!(
                "{} point label(s) for {point_count} points; the others are unnamed",
                labels.len()
            ),
        );
        labels.resize(point_count, String::new());
    }
    labels.truncate(point_count);
    // frames ≤ (file bytes) / frame_bytes here, so both capacities are at most 4× the
    // data section (an f64 per stored 2- or 4-byte value) and cannot overflow.
    let mut samples = Vec::with_capacity(if frame_bytes == 0 {
        0
    } else {
        frames.saturating_mul(point_count)
    });
    let mut alabels = params.joined_strings("ANALOG", "LABELS");
    if alabels.len() < analog_count {
        warn(
            None,
            format!(
                "{} analog label(s) for {analog_count} channels; the others are unnamed",
                alabels.len()
            ),
        );
        alabels.resize(analog_count, String::new());
    }
    alabels.truncate(analog_count);
    let mut units = params.joined_strings("ANALOG", "UNITS");
    units.resize(analog_count, String::new());
    let mut scales = params.joined_numbers("ANALOG", "SCALE");
    if analog_count > 0 && scales.len() < analog_count {
        warn(
            None,
            format!(
                "ANALOG:SCALE has {} value(s) for {analog_count} channels; 1 used for the others",
                scales.len()
            ),
        );
    }
    scales.resize(analog_count, 1.0);
    let mut offsets = params.joined_numbers("ANALOG", "OFFSET");
    if analog_count > 0 && offsets.len() < analog_count {
        warn(
            None,
            format!(
                "ANALOG:OFFSET has {} value(s) for {analog_count} channels; 0 used for the others",
                offsets.len()
            ),
        );
    }
    offsets.resize(analog_count, 0.0);
    let gen_scale = params
        .get("ANALOG", "GEN_SCALE")
        .and_then(|p| p.first_number())
        .unwrap_or(1.0);
    let factors: Vec<(f64, f64)> = offsets
        .iter()
        .zip(&scales)
        .map(|(&o, &s)| (o.abs(), s * gen_scale))
        .collect();
    let mut values = Vec::with_capacity(if frame_bytes == 0 {
        0
    } else {
        frames
            .saturating_mul(per_frame)
            .saturating_mul(analog_count)
    });
    let abs_scale = scale.abs();
    let mut at = data_start;
    if frame_bytes > 0 {
        for _ in 0..frames {
            for _ in 0..point_count {
                let s = if point_float {
                    let x = r.f32(at).unwrap_or(f32::NAN);
                    let y = r.f32(at + 4).unwrap_or(f32::NAN);
                    let z = r.f32(at + 8).unwrap_or(f32::NAN);
                    let res = r.f32(at + 12).unwrap_or(-1.0);
                    at += 16;
                    if res < 0.0 || res.is_sign_negative() {
                        [f64::NAN, f64::NAN, f64::NAN, -1.0]
                    } else {
                        let word = (res as i64) & 0xFF;
                        [
                            f64::from(x),
                            f64::from(y),
                            f64::from(z),
                            word as f64 * abs_scale,
                        ]
                    }
                } else {
                    let x = r.i16(at).unwrap_or(0);
                    let y = r.i16(at + 2).unwrap_or(0);
                    let z = r.i16(at + 4).unwrap_or(0);
                    let res = r.i16(at + 6).unwrap_or(-1);
                    at += 8;
                    if res < 0 {
                        [f64::NAN, f64::NAN, f64::NAN, -1.0]
                    } else {
                        [
                            f64::from(x) * scale,
                            f64::from(y) * scale,
                            f64::from(z) * scale,
                            f64::from(res & 0xFF) * abs_scale,
                        ]
                    }
                };
                samples.push(s);
            }
            for _ in 0..per_frame {
                for &(offset, factor) in &factors {
                    let raw = if analog_float {
                        let v = r.f32(at).map_or(f64::NAN, f64::from);
                        at += 4;
                        v
                    } else {
                        let v = r.i16(at).map_or(f64::NAN, f64::from);
                        at += 2;
                        v
                    };
                    values.push((raw - offset) * factor);
                }
            }
        }
    }
    let points = Points {
        labels,
        count: point_count,
        frames,
        frames_declared,
        data_start,
        frame_bytes,
        rate,
        scale,
        samples,
    };
    let analogs = Analogs {
        labels: alabels,
        units,
        count: analog_count,
        per_frame,
        rate: analog_rate,
        values,
    };
    Ok((points, analogs))
}
