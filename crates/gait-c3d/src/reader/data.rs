//! The data section: every point and analog sample, scaled, sized by the parameters
//! and bounded by the bytes present.

use std::path::Path;

use crate::error::C3dError;

use super::{count_param, Bytes, Header, ParameterSection, Processor, Warning, BLOCK};

/// The point data: `frames × points` samples `[x, y, z, residual]`; a missing sample
/// has a negative residual (−1) and NaN coordinates.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Points {
    /// `POINT:LABELS`, `LABELS2`, … (as stored, trailing blanks trimmed), one per point.
    pub labels: Vec<String>,
    /// Points per frame (`POINT:USED`).
    pub count: usize,
    /// Frames read (all those declared, or as many as the file holds).
    pub frames: usize,
    /// Frames the file declares (`POINT:FRAMES`, else the header's first..last).
    pub frames_declared: usize,
    /// Byte offset of the data section.
    pub data_start: usize,
    /// Bytes per frame (points and analogs).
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
    /// Channels (`ANALOG:USED`).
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

pub(super) fn read_data(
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
            Some(ar) => {
                warn(
                    None,
                    format!(
                        "ANALOG:RATE = {ar} is not a rate; the header's {} samples per frame used",
                        header.analog_samples_per_frame
                    ),
                );
                usize::from(header.analog_samples_per_frame)
            }
            None => {
                warn(
                    None,
                    format!(
                        "ANALOG:RATE is missing; the header's {} samples per frame used ({} Hz)",
                        header.analog_samples_per_frame,
                        rate * f64::from(header.analog_samples_per_frame)
                    ),
                );
                usize::from(header.analog_samples_per_frame)
            }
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
        // Bytes past the declared frames: a writer pads the last block (under 512
        // bytes, not reported); a block or more is data the frame count leaves out.
        let used = (frames_declared as u64).saturating_mul(frame_bytes);
        let after = (bytes.len().saturating_sub(data_start) as u64).saturating_sub(used);
        if frame_bytes > 0 && after >= BLOCK as u64 {
            let end = data_start as u64 + used;
            warn(
                Some(end as usize),
                format!(
                    "{after} bytes after the {frames_declared} frames declared ({frame_bytes} bytes per frame from byte {data_start}) are not read ({} more whole frames' worth)",
                    after / frame_bytes
                ),
            );
        }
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
