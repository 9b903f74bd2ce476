//! What `gaitkit c3d-info` shows of a file, and the wide CSV of `gaitkit c3d-export`.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde::ser::{SerializeMap, SerializeSeq};
use serde::{Serialize, Serializer};

use crate::error::C3dError;
use crate::reader::{C3dFile, ParameterSection, Value, Warning};

/// One event as the file stores it (`EVENT` group, else the header's event block).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FileEvent {
    /// `EVENT:CONTEXTS` (`Left`, `Right`, `General`…); empty for a header event.
    pub context: String,
    /// `EVENT:LABELS` (`Foot Strike`…), or the header event's 4-character label.
    pub label: String,
    /// Time from the start of the capture (s).
    pub time_s: f64,
    /// Capture frame, `round(t·rate) + 1`.
    pub frame: i64,
}

/// The events of a file: the `EVENT` group's first `EVENT:USED` events (times as
/// minutes·60 + seconds), else the header's event block. A malformed `EVENT` group gives
/// a warning and the header's events.
pub fn file_events(file: &C3dFile) -> (Vec<FileEvent>, Vec<Warning>) {
    let rate = file.points.rate;
    let frame = |t: f64| -> i64 {
        if rate > 0.0 && t.is_finite() {
            // Saturating: an event far beyond any capture never wraps.
            ((t * rate).round() as i64).saturating_add(1)
        } else {
            0
        }
    };
    let p = &file.parameters;
    let mut warnings = Vec::new();
    if let Some(used) = p.get("EVENT", "USED") {
        let n = used.first_number().unwrap_or(0.0).max(0.0) as usize;
        let contexts = p.joined_strings("EVENT", "CONTEXTS");
        let labels = p.joined_strings("EVENT", "LABELS");
        let times = p.joined_numbers("EVENT", "TIMES");
        let pairs = times.len() >= n.saturating_mul(2);
        if n > 0 && (labels.len() < n || !(pairs || times.len() == n)) {
            warnings.push(Warning {
                offset: Some(used.offset),
                message: format!(
                    "EVENT:USED = {n} but EVENT:LABELS has {} and EVENT:TIMES {} values: the EVENT group is not used",
                    labels.len(),
                    times.len()
                ),
            });
        } else if n > 0 {
            let events = (0..n)
                .map(|i| {
                    let t = if pairs {
                        60.0 * times[2 * i] + times[2 * i + 1]
                    } else {
                        times[i]
                    };
                    FileEvent {
                        context: contexts
                            .get(i)
                            .map(|s| s.trim().to_owned())
                            .unwrap_or_default(),
                        label: labels[i].trim().to_owned(),
                        time_s: t,
                        frame: frame(t),
                    }
                })
                .collect();
            return (events, warnings);
        } else {
            return (Vec::new(), warnings);
        }
    }
    let events = file
        .header
        .events
        .iter()
        .map(|e| FileEvent {
            context: String::new(),
            label: e.label.trim().to_owned(),
            time_s: f64::from(e.time_s),
            frame: frame(f64::from(e.time_s)),
        })
        .collect();
    (events, warnings)
}

/// The summary `gaitkit c3d-info` prints for one file.
#[derive(Debug, Serialize)]
pub struct FileInfo<'a> {
    /// The path as given.
    pub file: String,
    /// `Intel`, `DEC` or `MIPS`.
    pub processor: &'static str,
    /// Point frame rate (Hz).
    pub point_rate_hz: f64,
    /// The header's first frame, 1-based as stored.
    pub first_frame: u16,
    /// The number of frames stored.
    pub frames: usize,
    /// The point labels.
    pub points: Vec<String>,
    /// Analog sample rate (Hz).
    pub analog_rate_hz: f64,
    /// The analog channel labels.
    pub analogs: Vec<String>,
    /// The events ([`file_events`]).
    pub events: Vec<FileEvent>,
    /// Every parameter.
    pub parameters: Parameters<'a>,
    /// What the reader tolerated, and a malformed `EVENT` group.
    pub warnings: Vec<String>,
}

impl FileInfo<'_> {
    /// How many parameters the file holds, over all groups.
    pub fn parameter_count(&self) -> usize {
        self.parameters
            .0
            .groups
            .iter()
            .map(|g| g.parameters.len())
            .sum()
    }
}

/// What `gaitkit c3d-info` shows of one file: its summary, or why it could not be read.
#[derive(Debug, Serialize)]
#[serde(untagged)]
pub enum InfoEntry<'a> {
    /// The file was read.
    Read(FileInfo<'a>),
    /// The file could not be read.
    Refused {
        /// The path as given.
        file: String,
        /// The error (without its causes).
        error: String,
    },
}

/// Reads every file; one that cannot be read does not stop the others. In the order
/// given, except that a path given twice is shown twice at its first place.
pub fn read_all(paths: &[PathBuf]) -> Vec<(&Path, Result<C3dFile, C3dError>)> {
    let first = |p: &PathBuf| paths.iter().position(|x| x == p).unwrap_or(usize::MAX);
    let mut order: Vec<usize> = (0..paths.len()).collect();
    order.sort_by_key(|&i| first(&paths[i]));
    order
        .into_iter()
        .map(|i| (paths[i].as_path(), crate::reader::read_path(&paths[i])))
        .collect()
}

/// The entries of files read by [`read_all`], in its order.
pub fn info_entries<'a>(read: &'a [(&Path, Result<C3dFile, C3dError>)]) -> Vec<InfoEntry<'a>> {
    read.iter()
        .map(|(path, r)| match r {
            Ok(f) => InfoEntry::Read(file_info(path, f)),
            Err(e) => InfoEntry::Refused {
                file: path.display().to_string(),
                error: e.to_string(),
            },
        })
        .collect()
}

/// The parameter section as JSON: `{GROUP: {NAME: value}}` in file order; a value is a
/// string or number when the parameter is a scalar (or a single string), else a list in
/// stored order (first dimension fastest; character data split along the first
/// dimension).
#[derive(Debug)]
pub struct Parameters<'a>(pub &'a ParameterSection);

struct Json<'a>(&'a crate::reader::Parameter);

impl Serialize for Json<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let p = self.0;
        let scalar = p.dims.is_empty();
        fn list<S: Serializer, T: Serialize>(
            s: S,
            v: &[T],
            scalar: bool,
        ) -> Result<S::Ok, S::Error> {
            if scalar && v.len() == 1 {
                return v[0].serialize(s);
            }
            let mut seq = s.serialize_seq(Some(v.len()))?;
            for x in v {
                seq.serialize_element(x)?;
            }
            seq.end()
        }
        match &p.value {
            Value::Text(v) => list(s, v, v.len() == 1 && p.dims.len() <= 1),
            Value::Bytes(v) => list(s, v, scalar),
            Value::Ints(v) => list(s, v, scalar),
            Value::Floats(v) => list(s, v, scalar),
        }
    }
}

impl Serialize for Parameters<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.groups.len()))?;
        for g in &self.0.groups {
            m.serialize_entry(&g.name, &Group(g))?;
        }
        m.end()
    }
}

struct Group<'a>(&'a crate::reader::Group);

impl Serialize for Group<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(self.0.parameters.len()))?;
        for p in &self.0.parameters {
            m.serialize_entry(&p.name, &Json(p))?;
        }
        m.end()
    }
}

/// The c3d-info summary of a file already read.
pub fn file_info<'a>(path: &Path, file: &'a C3dFile) -> FileInfo<'a> {
    let (events, event_warnings) = file_events(file);
    FileInfo {
        file: path.display().to_string(),
        processor: file.processor.name(),
        point_rate_hz: file.points.rate,
        first_frame: file.header.first_frame,
        frames: file.points.frames,
        points: names(&file.points.labels, "point"),
        analog_rate_hz: file.analogs.rate,
        analogs: names(&file.analogs.labels, "analog"),
        events,
        parameters: Parameters(&file.parameters),
        warnings: file
            .warnings
            .iter()
            .chain(&event_warnings)
            .map(ToString::to_string)
            .collect(),
    }
}

/// The names `c3d-info` shows and `c3d-export` writes for labels: the trimmed label,
/// `<prefix><n>` (1-based position: `point7`, `analog3`) for an unnamed one, and a
/// label met again `<label>#2`, `#3`, … in file order (Gait.c3d has `RKNE` twice:
/// `RKNE`, then `RKNE#2`), so every export column is distinct.
pub fn names(labels: &[String], prefix: &str) -> Vec<String> {
    use std::collections::{HashMap, HashSet};
    let mut out: Vec<String> = Vec::with_capacity(labels.len());
    let mut taken: HashSet<String> = HashSet::with_capacity(labels.len());
    let mut count: HashMap<String, usize> = HashMap::new();
    for (i, l) in labels.iter().enumerate() {
        let l = l.trim();
        let base = if l.is_empty() {
            format!("{prefix}{}", i + 1)
        } else {
            l.to_owned()
        };
        let n = count.entry(base.clone()).or_insert(0);
        *n += 1;
        let mut name = if *n == 1 {
            base.clone()
        } else {
            format!("{base}#{n}")
        };
        // A label the file itself writes `RKNE#2`: count on.
        while taken.contains(&name) {
            *n += 1;
            name = format!("{base}#{n}");
        }
        taken.insert(name.clone());
        out.push(name);
    }
    out
}

/// The first stored frame's number as the file counts it (the header's first frame; a
/// header holding 0 counts from 1).
fn first_frame(file: &C3dFile) -> i64 {
    i64::from(file.header.first_frame.max(1))
}

fn write_err(path: &Path) -> impl Fn(csv::Error) -> C3dError + '_ {
    move |source| C3dError::Write {
        path: path.to_owned(),
        source,
    }
}

/// The wide point CSV: `frame,time_s,<label>_x,<label>_y,<label>_z,…`, one row per stored
/// frame; a missing sample is three empty cells. `time_s = (frame − 1) / rate`. Float data
/// are written as the 32-bit values stored, integer data as raw·scale (shortest
/// round-trip form).
pub fn write_points_csv<W: Write>(file: &C3dFile, w: W, out: &Path) -> Result<(), C3dError> {
    let err = write_err(out);
    let mut csv = csv::Writer::from_writer(w);
    let pts = &file.points;
    let mut header = vec!["frame".to_owned(), "time_s".to_owned()];
    for n in names(&pts.labels, "point") {
        for c in ["x", "y", "z"] {
            header.push(format!("{n}_{c}"));
        }
    }
    csv.write_record(gait_core::spreadsheet::safe_cells(&header))
        .map_err(&err)?;
    let float = pts.scale < 0.0;
    let first = first_frame(file);
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for f in 0..pts.frames {
        row.clear();
        let frame = first + f as i64;
        row.push(frame.to_string());
        row.push(time(frame, pts.rate));
        for p in 0..pts.count {
            match pts.get(f, p) {
                Some(v) => {
                    for c in v {
                        row.push(if float {
                            (c as f32).to_string()
                        } else {
                            c.to_string()
                        });
                    }
                }
                None => row.extend(std::iter::repeat_n(String::new(), 3)),
            }
        }
        csv.write_record(gait_core::spreadsheet::safe_cells(&row))
            .map_err(&err)?;
    }
    csv.flush().map_err(|e| C3dError::Write {
        path: out.to_owned(),
        source: e.into(),
    })?;
    Ok(())
}

fn time(frame: i64, rate: f64) -> String {
    if rate > 0.0 {
        ((frame - 1) as f64 / rate).to_string()
    } else {
        String::new()
    }
}

/// The wide analog CSV at the analog rate: `frame,time_s,<label>,…`; `frame` is the point
/// frame the sample belongs to, `time_s = (frame − 1) / point rate + k / analog rate` for
/// the k-th sample (0-based) of that frame.
pub fn write_analogs_csv<W: Write>(file: &C3dFile, w: W, out: &Path) -> Result<(), C3dError> {
    let err = write_err(out);
    let mut csv = csv::Writer::from_writer(w);
    let a = &file.analogs;
    let mut header = vec!["frame".to_owned(), "time_s".to_owned()];
    header.extend(names(&a.labels, "analog"));
    csv.write_record(gait_core::spreadsheet::safe_cells(&header))
        .map_err(&err)?;
    let first = first_frame(file);
    let per = a.per_frame.max(1);
    let mut row: Vec<String> = Vec::with_capacity(header.len());
    for s in 0..a.samples() {
        row.clear();
        let frame = first + (s / per) as i64;
        row.push(frame.to_string());
        let t = if file.points.rate > 0.0 && a.rate > 0.0 {
            ((frame - 1) as f64 / file.points.rate + (s % per) as f64 / a.rate).to_string()
        } else if a.rate > 0.0 {
            (s as f64 / a.rate).to_string()
        } else {
            String::new()
        };
        row.push(t);
        for c in 0..a.count {
            row.push(a.get(s, c).map(|v| v.to_string()).unwrap_or_default());
        }
        csv.write_record(gait_core::spreadsheet::safe_cells(&row))
            .map_err(&err)?;
    }
    csv.flush().map_err(|e| C3dError::Write {
        path: out.to_owned(),
        source: e.into(),
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::names;

    #[test]
    fn duplicate_and_unnamed_labels_get_distinct_names() {
        let l = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
        assert_eq!(
            names(&l(&["RKNE", " LKNE ", "RKNE", "", "RKNE"]), "point"),
            ["RKNE", "LKNE", "RKNE#2", "point4", "RKNE#3"]
        );
        // A label written with the suffix already is not taken twice.
        assert_eq!(names(&l(&["A", "A#2", "A"]), "point"), ["A", "A#2", "A#3"]);
    }
}
