//! The 512-byte header: where the sections are, counts, scale, rate, the event block.

use std::path::Path;

use crate::error::C3dError;

use super::{text, Bytes, Processor, BLOCK};

/// An event of the header's event block.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct HeaderEvent {
    /// The label (4 characters, blanks trimmed).
    pub label: String,
    /// Time from the start of the capture (s).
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

pub(super) fn read_header(path: &Path, bytes: &[u8]) -> Result<(Processor, Header), C3dError> {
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
