//! DEC and SGI/MIPS number formats, on real files re-encoded from Intel.
//!
//! The test data hold a DEC file (PlugInC3D: integer data) and Intel files
//! (PiG_Motion3_FF: float data), no MIPS file. This test rewrites each of the two in the
//! other two formats — every header word, parameter integer and float, and data-section
//! value — by the C3D rules (Intel: little-endian, IEEE floats; DEC: little-endian
//! integers, VAX F floats = IEEE(4x) with its 16-bit words swapped; MIPS: big-endian
//! integers and IEEE floats), then checks that the import gives exactly what the
//! original gives.

use std::path::{Path, PathBuf};

use gait_c3d::import::import_capture;
use gait_c3d::{Capture, ImportOptions};

#[derive(Clone, Copy, PartialEq, Debug)]
enum Target {
    Intel,
    Dec,
    Mips,
}

impl Target {
    fn byte(self) -> u8 {
        match self {
            Target::Intel => 84,
            Target::Dec => 85,
            Target::Mips => 86,
        }
    }
}

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/data/c3d")
        .join(name)
}

fn rd16(b: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([b[at], b[at + 1]])
}

fn conv16(b: &mut [u8], at: usize, t: Target) {
    if t == Target::Mips {
        b.swap(at, at + 1);
    }
}

/// The float at `at` in format `from` (Intel or DEC).
fn decode32(b: &[u8], at: usize, from: Target) -> f32 {
    match from {
        Target::Dec if b[at] == 0 && b[at + 1] == 0 => 0.0,
        Target::Dec => f32::from_le_bytes([b[at + 2], b[at + 3], b[at], b[at + 1]]) / 4.0,
        _ => f32::from_le_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]),
    }
}

/// Re-encodes the float at `at` from `from` (Intel or DEC) to `t`.
fn conv32(b: &mut [u8], at: usize, from: Target, t: Target) {
    let x = decode32(b, at, from);
    let out = match t {
        Target::Intel => x.to_le_bytes(),
        Target::Mips => x.to_be_bytes(),
        Target::Dec => {
            let le = (x * 4.0).to_le_bytes();
            [le[2], le[3], le[0], le[1]]
        }
    };
    b[at..at + 4].copy_from_slice(&out);
}

/// Re-encodes an Intel or DEC C3D file.
fn reencode(intel: &[u8], t: Target) -> Vec<u8> {
    let mut b = intel.to_vec();
    let pstart = (b[0] as usize - 1) * 512;
    let from = match b[pstart + 3] {
        84 => Target::Intel,
        85 => Target::Dec,
        other => panic!("source processor {other}: must be Intel or DEC"),
    };
    let points = rd16(intel, 2) as usize;
    let analog = rd16(intel, 4) as usize;
    let frames = (rd16(intel, 8) - rd16(intel, 6) + 1) as usize;
    let data_block = rd16(intel, 16) as usize;
    let float_data = decode32(intel, 12, from) < 0.0; // negative scale: float data
                                                      // Header: u16 words 2–6, 9, 10; floats at words 7–8 and 11–12; event block.
    for at in [2, 4, 6, 8, 10, 16, 18, 298, 300] {
        conv16(&mut b, at, t);
    }
    conv32(&mut b, 12, from, t);
    conv32(&mut b, 20, from, t);
    for e in 0..18 {
        conv32(&mut b, 304 + 4 * e, from, t);
    }
    // Parameters.
    b[pstart + 3] = t.byte();
    let mut pos = pstart + 4;
    loop {
        let nlen = (intel[pos] as i8).unsigned_abs() as usize;
        let id = intel[pos + 1] as i8;
        if nlen == 0 {
            break;
        }
        let off = pos + 2 + nlen;
        let next = i16::from_le_bytes([intel[off], intel[off + 1]]);
        conv16(&mut b, off, t);
        if id > 0 {
            let body = off + 2;
            let kind = intel[body] as i8;
            let nd = intel[body + 1] as usize;
            let count: usize = intel[body + 2..body + 2 + nd]
                .iter()
                .map(|&d| d as usize)
                .product();
            let start = body + 2 + nd;
            for i in 0..count {
                match kind {
                    2 => conv16(&mut b, start + 2 * i, t),
                    4 => conv32(&mut b, start + 4 * i, from, t),
                    _ => {}
                }
            }
        }
        if next == 0 {
            break;
        }
        pos = (off as i64 + i64::from(next)) as usize;
    }
    // Data: all 16-bit integers, or all 32-bit floats.
    let start = (data_block - 1) * 512;
    if !float_data {
        let n = frames * (points * 4 + analog);
        for i in 0..n {
            conv16(&mut b, start + 2 * i, t);
        }
    } else {
        let n = frames * (points * 4 + analog);
        for i in 0..n {
            conv32(&mut b, start + 4 * i, from, t);
        }
    }
    b
}

fn same_import(name: &str) {
    let path = data(name);
    let intel = std::fs::read(&path).unwrap();
    let opts = ImportOptions {
        visit_date: Some("2020-01-01".into()),
        ..Default::default()
    };
    let reference = import_capture(&Capture::from_bytes(&path, &intel).unwrap(), &opts).unwrap();
    let ref_cap = Capture::from_bytes(&path, &intel).unwrap();
    let pstart = (intel[0] as usize - 1) * 512;
    for t in [Target::Intel, Target::Dec, Target::Mips] {
        if intel[pstart + 3] == t.byte() {
            continue;
        }
        let bytes = reencode(&intel, t);
        let label = format!("{t:?}");
        let cap = Capture::from_bytes(Path::new(name), &bytes)
            .unwrap_or_else(|e| panic!("{name} as {label}: {e}"));
        assert_eq!(cap.first_frame(), ref_cap.first_frame());
        assert_eq!(cap.events(), ref_cap.events(), "{name} as {label}: events");
        let imp = import_capture(&cap, &opts).unwrap();
        for (a, b) in imp.sides.iter().zip(&reference.sides) {
            assert_eq!(a.cycles.len(), b.cycles.len(), "{name} as {label}");
            for (ca, cb) in a.cycles.iter().zip(&b.cycles) {
                assert_eq!(ca.cycle, cb.cycle);
                for (x, y) in ca.angles.iter().flatten().zip(cb.angles.iter().flatten()) {
                    // Same 16-bit integers or same floats: the values are identical.
                    approx::assert_abs_diff_eq!(x, y, epsilon = 0.0);
                }
                assert_eq!(ca.ankle_moment.is_some(), cb.ankle_moment.is_some());
            }
        }
        // Analog channels decode to the same values.
        let ch = ref_cap.analog_labels().len() - 1;
        for (x, y) in cap
            .analog_channel(ch)
            .iter()
            .zip(ref_cap.analog_channel(ch))
        {
            approx::assert_abs_diff_eq!(*x, y, epsilon = 0.0);
        }
    }
}

#[test]
fn dec_integer_file_reads_the_same_in_intel_and_mips() {
    same_import("PlugInC3D.c3d");
}

#[test]
fn intel_float_file_reads_the_same_in_dec_and_mips() {
    same_import("PiG_Motion3_FF.c3d");
}
