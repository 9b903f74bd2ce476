//! One C3D file opened for gait analysis: the file as [`crate::reader`] reads it, its
//! capture frame numbering and its gait events.

use std::path::{Path, PathBuf};

use crate::error::C3dError;
use crate::reader::{self, C3dFile, ParameterSection, Warning};

/// A leg (the one side type of every gaitkit crate).
pub use gait_core::Side;

/// What happened at an event.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum EventKind {
    /// `Foot Strike` (initial contact).
    FootStrike,
    /// `Foot Off` (toe-off).
    FootOff,
}

/// A gait event of one side.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GaitEvent {
    /// The side the event belongs to.
    pub side: Side,
    /// Foot strike or foot off.
    pub kind: EventKind,
    /// Time from the start of the capture (s), `EVENT:TIMES` minutes·60 + seconds.
    pub time_s: f64,
    /// Capture frame number, `round(t·rate) + 1` (frame 1 is the capture's first frame).
    pub capture_frame: i64,
    /// Index into the stored frames, `capture_frame − first_frame` (0-based); may lie
    /// outside the stored frames.
    pub index: i64,
}

/// A point sample: `None` when the file marks it missing (negative residual, or all
/// three coordinates exactly 0).
pub type Sample = Option<[f64; 3]>;

/// An opened C3D file.
pub struct Capture {
    path: PathBuf,
    file: C3dFile,
    first_frame: i64,
    events: Vec<GaitEvent>,
    other_events: usize,
}

impl std::fmt::Debug for Capture {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Capture")
            .field("path", &self.path)
            .field("point_rate", &self.point_rate())
            .field("first_frame", &self.first_frame)
            .field("frames", &self.frames())
            .field("events", &self.events)
            .finish()
    }
}

impl Capture {
    /// Opens and reads a C3D file.
    pub fn open(path: &Path) -> Result<Self, C3dError> {
        let file = reader::read_path(path)?;
        Self::from_file(path, file)
    }

    /// Reads a C3D file from any byte source ([`reader::read_from`]); `name` names it in
    /// errors and is the capture's path.
    pub fn from_reader<R: std::io::Read>(
        name: impl AsRef<Path>,
        source: R,
    ) -> Result<Self, C3dError> {
        let name = name.as_ref();
        let file = reader::read_from(name, source)?;
        Self::from_file(name, file)
    }

    /// Reads a C3D file held in memory; `path` names it in errors.
    pub fn from_bytes(path: &Path, bytes: &[u8]) -> Result<Self, C3dError> {
        let file = reader::read(path, bytes)?;
        Self::from_file(path, file)
    }

    /// A capture of a file already read.
    ///
    /// Stricter than [`reader::read`] for gait analysis: a data section shorter than the
    /// frames the file declares (which the reader reads as far as it goes) is an error.
    pub fn from_file(path: &Path, file: C3dFile) -> Result<Self, C3dError> {
        let p = &file.points;
        if p.frames < p.frames_declared {
            return Err(C3dError::Truncated {
                path: path.to_owned(),
                section: "data section",
                needed: usize::try_from(
                    (p.data_start as u64)
                        .saturating_add((p.frames_declared as u64).saturating_mul(p.frame_bytes)),
                )
                .unwrap_or(usize::MAX),
                len: file.len,
            });
        }
        let first_frame = first_frame(path, &file)?;
        let (events, other_events) =
            read_events(path, &file.parameters, file.points.rate, first_frame)?;
        Ok(Self {
            path: path.to_owned(),
            file,
            first_frame,
            events,
            other_events,
        })
    }

    /// The file this capture came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The whole file as read.
    pub fn file(&self) -> &C3dFile {
        &self.file
    }

    /// What the reader tolerated.
    pub fn warnings(&self) -> &[Warning] {
        &self.file.warnings
    }

    /// Point frame rate (Hz).
    pub fn point_rate(&self) -> f64 {
        self.file.points.rate
    }

    /// Capture frame number of the first stored frame (1-based: `TRIAL:ACTUAL_START_FIELD`
    /// when present, else the header's first frame).
    pub fn first_frame(&self) -> i64 {
        self.first_frame
    }

    /// Number of stored point frames.
    pub fn frames(&self) -> usize {
        self.file.points.frames
    }

    /// The point labels as stored (`POINT:USED` of them).
    pub fn point_labels(&self) -> &[String] {
        &self.file.points.labels
    }

    /// The samples of point `index` (a position in [`Self::point_labels`]), one per frame:
    /// `None` when the residual is negative, all three coordinates are exactly 0, or a
    /// coordinate is not finite.
    pub fn point_samples(&self, index: usize) -> Vec<Sample> {
        let pts = &self.file.points;
        (0..pts.frames)
            .map(|f| {
                pts.get(f, index)
                    .filter(|v| !(v.iter().all(|&c| c == 0.0) || v.iter().any(|c| !c.is_finite())))
            })
            .collect()
    }

    /// Analog rate (Hz) of the stored samples.
    pub fn analog_rate(&self) -> f64 {
        self.file.analogs.rate
    }

    /// Analog samples per channel per point frame.
    pub fn analog_per_frame(&self) -> usize {
        self.file.analogs.per_frame
    }

    /// The analog channel labels (`ANALOG:USED` of them).
    pub fn analog_labels(&self) -> &[String] {
        &self.file.analogs.labels
    }

    /// The unit of analog channel `index` (`ANALOG:UNITS`), empty when not given.
    pub fn analog_unit(&self, index: usize) -> &str {
        self.file
            .analogs
            .units
            .get(index)
            .map(String::as_str)
            .unwrap_or("")
    }

    /// Analog channel `index`, scaled: `(raw − |OFFSET|)·SCALE·GEN_SCALE`.
    pub fn analog_channel(&self, index: usize) -> Vec<f64> {
        self.file.analogs.channel(index)
    }

    /// The foot strikes and foot offs of both sides, in file order.
    pub fn events(&self) -> &[GaitEvent] {
        &self.events
    }

    /// How many events were not a left/right `Foot Strike` or `Foot Off` (ignored).
    pub fn other_events(&self) -> usize {
        self.other_events
    }

    /// The parameters as read.
    pub fn parameters(&self) -> &ParameterSection {
        &self.file.parameters
    }

    /// `SUBJECTS:NAMES`, blanks dropped.
    pub fn subject_names(&self) -> Vec<String> {
        self.parameters()
            .get("SUBJECTS", "NAMES")
            .and_then(|p| p.strings())
            .map(|v| {
                v.iter()
                    .map(|s| s.trim().to_owned())
                    .filter(|s| !s.is_empty())
                    .collect()
            })
            .unwrap_or_default()
    }

    /// The capture date if the file holds one: `TRIAL:DATE` as three integers (year,
    /// month, day) or as an ISO `YYYY-MM-DD` string. Vicon Nexus writes none.
    pub fn capture_date(&self) -> Option<String> {
        let p = self.parameters().get("TRIAL", "DATE")?;
        if let Some(n) = p.numbers() {
            if n.len() >= 3 {
                let (y, m, d) = (n[0] as i64, n[1] as i64, n[2] as i64);
                if (1900..=9999).contains(&y) && (1..=12).contains(&m) && (1..=31).contains(&d) {
                    return Some(format!("{y:04}-{m:02}-{d:02}"));
                }
            }
            return None;
        }
        let s = p.strings()?.first()?.trim().to_owned();
        let b = s.as_bytes();
        let iso = b.len() == 10
            && b[4] == b'-'
            && b[7] == b'-'
            && b.iter()
                .enumerate()
                .all(|(i, c)| i == 4 || i == 7 || c.is_ascii_digit());
        iso.then_some(s)
    }

    /// `POINT:MOMENT_UNITS` (Nexus: `Nmm`, the moments being per kg body mass).
    pub fn moment_units(&self) -> Option<String> {
        self.parameters()
            .get("POINT", "MOMENT_UNITS")
            .and_then(|p| p.strings())
            .and_then(|v| v.first().cloned())
    }
}

fn first_frame(path: &Path, file: &C3dFile) -> Result<i64, C3dError> {
    let header = i64::from(file.header.first_frame);
    match file.parameters.get("TRIAL", "ACTUAL_START_FIELD") {
        None => Ok(header),
        Some(p) => {
            let n = p.numbers().unwrap_or_default();
            // Two 16-bit words, low then high (frames beyond 65535).
            let word = |x: f64| (x as i64) & 0xFFFF;
            let v = match n.as_slice() {
                [lo] => word(*lo),
                [lo, hi, ..] => word(*lo) + (word(*hi) << 16),
                [] => {
                    return Err(C3dError::BadParameter {
                        path: path.to_owned(),
                        group: "TRIAL".into(),
                        name: "ACTUAL_START_FIELD".into(),
                        value: p.describe(),
                        reason: "expected one or two integers".into(),
                    })
                }
            };
            if v != header && header != 0 && v <= 65535 {
                return Err(C3dError::BadParameter {
                    path: path.to_owned(),
                    group: "TRIAL".into(),
                    name: "ACTUAL_START_FIELD".into(),
                    value: p.describe(),
                    reason: format!("disagrees with the header's first frame {header}"),
                });
            }
            Ok(v)
        }
    }
}

fn read_events(
    path: &Path,
    params: &ParameterSection,
    rate: f64,
    first_frame: i64,
) -> Result<(Vec<GaitEvent>, usize), C3dError> {
    let Some(used) = params.get("EVENT", "USED") else {
        return Ok((Vec::new(), 0));
    };
    let bad = |name: &str, value: String, reason: String| C3dError::BadParameter {
        path: path.to_owned(),
        group: "EVENT".into(),
        name: name.into(),
        value,
        reason,
    };
    let n = used
        .numbers()
        .and_then(|v| v.first().copied())
        .filter(|&n| n >= 0.0)
        .ok_or_else(|| {
            bad(
                "USED",
                used.describe(),
                "expected a non-negative integer".into(),
            )
        })? as usize;
    if n == 0 {
        return Ok((Vec::new(), 0));
    }
    let strings = |name: &str| -> Result<Vec<String>, C3dError> {
        let p = params
            .get("EVENT", name)
            .ok_or_else(|| C3dError::MissingParameter {
                path: path.to_owned(),
                group: "EVENT".into(),
                name: name.into(),
            })?;
        let v = p
            .strings()
            .ok_or_else(|| bad(name, p.describe(), "expected text".into()))?;
        if v.len() < n {
            return Err(bad(
                name,
                p.describe(),
                format!("{} entries for EVENT:USED = {n} events", v.len()),
            ));
        }
        Ok(v.to_vec())
    };
    let contexts = strings("CONTEXTS")?;
    let labels = strings("LABELS")?;
    let tp = params
        .get("EVENT", "TIMES")
        .ok_or_else(|| C3dError::MissingParameter {
            path: path.to_owned(),
            group: "EVENT".into(),
            name: "TIMES".into(),
        })?;
    let t = tp
        .numbers()
        .ok_or_else(|| bad("TIMES", tp.describe(), "expected numbers".into()))?;
    // 2×N (minutes, seconds) pairs, stored column by column — whether the writer
    // declared the dimensions as [2, N] or as a flat [2N]; a flat [N] is seconds only.
    let times: Vec<f64> = if t.len() >= 2 * n {
        (0..n).map(|i| 60.0 * t[2 * i] + t[2 * i + 1]).collect()
    } else if t.len() == n {
        t.clone()
    } else {
        return Err(bad(
            "TIMES",
            tp.describe(),
            format!("{} values for EVENT:USED = {n} events", t.len()),
        ));
    };
    let mut events = Vec::new();
    let mut other = 0;
    for i in 0..n {
        let side = match contexts[i].trim().to_ascii_lowercase().as_str() {
            "left" => Some(Side::Left),
            "right" => Some(Side::Right),
            _ => None,
        };
        let kind = match labels[i].trim().to_ascii_lowercase().as_str() {
            "foot strike" => Some(EventKind::FootStrike),
            "foot off" => Some(EventKind::FootOff),
            _ => None,
        };
        let time_s = times[i];
        if !time_s.is_finite() {
            return Err(bad(
                "TIMES",
                tp.describe(),
                format!("event {} has time {time_s}", i + 1),
            ));
        }
        match (side, kind) {
            (Some(side), Some(kind)) => {
                // Saturating: a time beyond any capture gives a frame outside the
                // stored ones (its cycle is skipped as outside the data), never a wrap.
                let capture_frame = ((time_s * rate).round() as i64).saturating_add(1);
                events.push(GaitEvent {
                    side,
                    kind,
                    time_s,
                    capture_frame,
                    index: capture_frame.saturating_sub(first_frame),
                });
            }
            _ => other += 1,
        }
    }
    Ok((events, other))
}
