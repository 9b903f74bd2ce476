//! The C3D header and parameter section, read and validated byte by byte.
//!
//! c3dio 0.8 reads the data section well but takes event times from the header's
//! event block (which Vicon Nexus leaves at 0) and removes the `EVENT` parameters it
//! consumed; it also reports a malformed file only through an opaque error. This
//! module walks the parameter section itself, so that every offset is checked before
//! c3dio sees the file and so that the `EVENT`, `TRIAL` and `SUBJECTS` groups are read
//! as written.

use std::collections::HashMap;
use std::path::Path;

use crate::error::C3dError;

/// Size of a C3D block (bytes).
pub const BLOCK: usize = 512;

/// How the file encodes integers and floats (byte 4 of the parameter section).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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

/// The fields of the 512-byte header that the import uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Header {
    /// Block number (1-based) where the parameter section starts.
    pub parameter_block: usize,
    /// Number of 3D points per frame.
    pub points: u16,
    /// Analog samples per frame, all channels together.
    pub analog_per_frame: u16,
    /// First stored frame, counted from frame 1 of the capture.
    pub first_frame: u16,
    /// Last stored frame.
    pub last_frame: u16,
    /// Point scale factor (negative: float data).
    pub scale: f32,
    /// Block number (1-based) where the data section starts.
    pub data_block: usize,
    /// Point frame rate (Hz).
    pub frame_rate: f32,
}

/// The value of one parameter.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Value {
    /// Character data, split into strings along the first dimension (trailing blanks trimmed).
    Text(Vec<String>),
    /// Bytes.
    Bytes(Vec<u8>),
    /// 16-bit integers.
    Ints(Vec<i16>),
    /// 32-bit floats.
    Floats(Vec<f32>),
}

/// One parameter: its dimensions as stored and its value.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub dims: Vec<usize>,
    pub value: Value,
}

impl Parameter {
    /// The value as numbers (integers, bytes and floats alike).
    pub fn numbers(&self) -> Option<Vec<f64>> {
        match &self.value {
            Value::Ints(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Bytes(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Floats(v) => Some(v.iter().map(|&x| f64::from(x)).collect()),
            Value::Text(_) => None,
        }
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

/// The parameter section: groups by name, parameters by (group, name), upper case.
#[derive(Debug, Clone, Default)]
pub struct ParameterSection {
    params: HashMap<(String, String), Parameter>,
}

impl ParameterSection {
    /// A parameter by group and name (case-insensitive).
    pub fn get(&self, group: &str, name: &str) -> Option<&Parameter> {
        self.params
            .get(&(group.to_ascii_uppercase(), name.to_ascii_uppercase()))
    }
}

/// The header, processor and parameters of a file, all validated.
#[derive(Debug, Clone)]
pub struct Layout {
    pub processor: Processor,
    pub header: Header,
    pub parameters: ParameterSection,
}

fn bad(path: &Path, offset: usize, reason: impl Into<String>) -> C3dError {
    C3dError::Parameters {
        path: path.to_owned(),
        offset,
        reason: reason.into(),
    }
}

/// Reads and checks the header and the parameter section of a C3D file held in `bytes`.
///
/// Checks: the file is not empty; the header's key byte is 0x50; the parameter block
/// lies inside the file; the processor byte is 84/85/86; every parameter record's name,
/// dimensions, data and next-record offset lie inside the parameter section and chain
/// forward; the data block follows the parameter section and lies inside the file.
pub fn read_layout(path: &Path, bytes: &[u8]) -> Result<Layout, C3dError> {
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
            reason: format!("byte 2 is {:#04x}, a C3D file has 0x50", bytes[1]),
        });
    }
    let parameter_block = bytes[0] as usize;
    if parameter_block < 2 {
        return Err(C3dError::Header {
            path: path.to_owned(),
            reason: format!("parameter section at block {parameter_block}; it must follow the header (block ≥ 2)"),
        });
    }
    let pstart = (parameter_block - 1) * BLOCK;
    if bytes.len() < pstart + BLOCK {
        return Err(C3dError::Truncated {
            path: path.to_owned(),
            section: "parameter section",
            needed: pstart + BLOCK,
            len: bytes.len(),
        });
    }
    let processor =
        Processor::from_byte(bytes[pstart + 3]).ok_or(C3dError::UnsupportedProcessor {
            path: path.to_owned(),
            value: bytes[pstart + 3],
        })?;
    let w = |i: usize| processor.u16([bytes[2 * i], bytes[2 * i + 1]]);
    let f = |i: usize| {
        processor.f32([
            bytes[2 * i],
            bytes[2 * i + 1],
            bytes[2 * i + 2],
            bytes[2 * i + 3],
        ])
    };
    let header = Header {
        parameter_block,
        points: w(1),
        analog_per_frame: w(2),
        first_frame: w(3),
        last_frame: w(4),
        scale: f(6),
        data_block: w(8) as usize,
        frame_rate: f(10),
    };
    let nblocks = bytes[pstart + 2] as usize;
    if header.data_block < parameter_block + 1 {
        return Err(C3dError::Header {
            path: path.to_owned(),
            reason: format!(
                "data section at block {} does not follow the parameter section at block {}",
                header.data_block, parameter_block
            ),
        });
    }
    // The parameter section runs up to the data section; its own block count may be
    // smaller (the rest is padding) but never larger.
    let pend = (header.data_block - 1) * BLOCK;
    if nblocks == 0 || pstart + nblocks * BLOCK > pend {
        return Err(bad(
            path,
            pstart + 2,
            format!(
                "the section claims {nblocks} blocks but the data section starts {} blocks after it",
                header.data_block - parameter_block
            ),
        ));
    }
    if bytes.len() < pend {
        return Err(C3dError::Truncated {
            path: path.to_owned(),
            section: "parameter section",
            needed: pend,
            len: bytes.len(),
        });
    }
    let parameters = parse_parameters(path, bytes, pstart, pstart + nblocks * BLOCK, processor)?;
    Ok(Layout {
        processor,
        header,
        parameters,
    })
}

fn parse_parameters(
    path: &Path,
    bytes: &[u8],
    start: usize,
    end: usize,
    processor: Processor,
) -> Result<ParameterSection, C3dError> {
    let mut groups: HashMap<u8, String> = HashMap::new();
    let mut pending: Vec<(u8, String, Parameter, usize)> = Vec::new();
    let mut pos = start + 4;
    loop {
        if pos + 2 > end {
            return Err(bad(
                path,
                pos,
                "the parameter section ends inside a record (no terminating record)",
            ));
        }
        let name_len = (bytes[pos] as i8).unsigned_abs() as usize;
        let id = bytes[pos + 1] as i8;
        if name_len == 0 {
            break;
        }
        let name_start = pos + 2;
        let offset_pos = name_start + name_len;
        if offset_pos + 2 > end {
            return Err(bad(
                path,
                pos,
                format!("record name of {name_len} bytes runs past the section end"),
            ));
        }
        let raw_name = &bytes[name_start..offset_pos];
        if !raw_name.iter().all(|c| c.is_ascii_graphic()) {
            return Err(bad(
                path,
                name_start,
                format!(
                    "record name {:?} is not printable ASCII",
                    String::from_utf8_lossy(raw_name)
                ),
            ));
        }
        let name = String::from_utf8_lossy(raw_name).to_ascii_uppercase();
        let next = processor.i16([bytes[offset_pos], bytes[offset_pos + 1]]);
        let next_pos = if next == 0 {
            None
        } else {
            Some(offset_pos as i64 + i64::from(next))
        };
        if let Some(np) = next_pos {
            if np <= offset_pos as i64 + 1 || np as usize + 2 > end + 2 {
                return Err(bad(
                    path,
                    offset_pos,
                    format!("record {name}: offset to the next record {next} points outside the parameter section (bytes {start}..{end})"),
                ));
            }
        }
        let body = offset_pos + 2;
        let record_end = next_pos.map(|p| p as usize).unwrap_or(end);
        if id < 0 {
            // Group: description length + description.
            let gid = id.unsigned_abs();
            groups.insert(gid, name);
        } else if id > 0 {
            let param = parse_parameter(path, bytes, body, record_end, processor, &name)?;
            pending.push((id as u8, name, param, pos));
        } else {
            return Err(bad(path, pos + 1, format!("record {name} has group id 0")));
        }
        match next_pos {
            None => break,
            Some(p) => pos = p as usize,
        }
        if pos >= end {
            break;
        }
    }
    let mut params = HashMap::new();
    for (gid, name, param, pos) in pending {
        let group = groups.get(&gid).ok_or_else(|| {
            bad(
                path,
                pos,
                format!("parameter {name} belongs to group {gid}, which is not defined"),
            )
        })?;
        params.insert((group.clone(), name), param);
    }
    Ok(ParameterSection { params })
}

fn parse_parameter(
    path: &Path,
    bytes: &[u8],
    body: usize,
    record_end: usize,
    processor: Processor,
    name: &str,
) -> Result<Parameter, C3dError> {
    if body + 2 > record_end {
        return Err(bad(
            path,
            body,
            format!("parameter {name}: record too short for its type and dimensions"),
        ));
    }
    let kind = bytes[body] as i8;
    let ndims = bytes[body + 1] as usize;
    let dims_end = body + 2 + ndims;
    if dims_end > record_end {
        return Err(bad(
            path,
            body + 1,
            format!("parameter {name}: {ndims} dimensions run past the record"),
        ));
    }
    let dims: Vec<usize> = bytes[body + 2..dims_end]
        .iter()
        .map(|&d| d as usize)
        .collect();
    let count: usize = dims.iter().product();
    let width = match kind {
        -1 | 1 => 1,
        2 => 2,
        4 => 4,
        _ => {
            return Err(bad(
                path,
                body,
                format!("parameter {name}: data type {kind} is not -1, 1, 2 or 4"),
            ))
        }
    };
    let data_end = dims_end + count * width;
    if data_end > record_end {
        return Err(bad(
            path,
            dims_end,
            format!("parameter {name}: {count} values of {width} bytes run past the record (next record at byte {record_end})"),
        ));
    }
    let data = &bytes[dims_end..data_end];
    let value = match kind {
        -1 => {
            let row = dims.first().copied().unwrap_or(1).max(1);
            let text: Vec<String> = if dims.is_empty() {
                vec![String::from_utf8_lossy(data).trim_end().to_owned()]
            } else if data.is_empty() {
                Vec::new()
            } else {
                data.chunks(row)
                    .map(|c| {
                        String::from_utf8_lossy(c)
                            .trim_end_matches([' ', '\0'])
                            .to_owned()
                    })
                    .collect()
            };
            Value::Text(text)
        }
        1 => Value::Bytes(data.to_vec()),
        2 => Value::Ints(
            data.chunks_exact(2)
                .map(|c| processor.i16([c[0], c[1]]))
                .collect(),
        ),
        _ => Value::Floats(
            data.chunks_exact(4)
                .map(|c| processor.f32([c[0], c[1], c[2], c[3]]))
                .collect(),
        ),
    };
    Ok(Parameter { dims, value })
}
