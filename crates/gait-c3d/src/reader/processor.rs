//! How a C3D file encodes integers and floats: Intel, DEC or MIPS (byte 4 of the
//! parameter section).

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
    pub(super) fn from_byte(value: u8) -> Option<Self> {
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
