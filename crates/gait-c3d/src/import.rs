//! A whole file imported: identity, cycles per side, EMG per side; and the tables.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::capture::{Capture, Side};
use crate::emg::{
    cycle_envelope, linear_envelope, terminal_swing, Activity, EnvelopeSettings, TerminalSwing,
};
use crate::error::C3dError;
use crate::kinematics::{side_cycles_with, NormalisedCycle, SideCycles, TrialKey};
use crate::labels::LabelChoice;
use crate::spatiotemporal::{side_spatiotemporal_with, CycleSpatiotemporal};
use crate::subject::{subject_measures, SubjectMeasures};

/// What the caller decides about an import.
#[derive(Debug, Clone, Default)]
pub struct ImportOptions {
    /// Patient id; default `SUBJECTS:NAMES` when it holds one name, else the file stem.
    pub patient_id: Option<String>,
    /// Visit date (ISO `YYYY-MM-DD`); default the file's capture date (`TRIAL:DATE`).
    /// There is no other default: a file without a date needs this.
    pub visit_date: Option<String>,
    /// The condition of every trial of the file (e.g. `barefoot`, `afo`), written as a
    /// `condition` column; `None`: the tables have no condition column.
    pub condition: Option<String>,
    /// Gastrocnemius EMG channel per side (`ANALOG:LABELS` names), if any.
    pub emg_channels: Vec<(Side, String)>,
    /// EMG envelope filters.
    pub envelope: EnvelopeSettings,
    /// Which subject's / model's outputs, when a file holds several.
    pub labels: LabelChoice,
}

/// Where the patient id came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Source {
    /// Given by the caller (`ImportOptions::patient_id`).
    Option,
    /// The file's `SUBJECTS:NAMES`.
    File,
    /// The file name without its extension.
    FileName,
}

/// One side's EMG: the channel and each cycle's terminal-swing figures.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SideEmg {
    /// The side the channel is for.
    pub side: Side,
    /// The channel as `ANALOG:LABELS` names it.
    pub channel: String,
    /// `ANALOG:UNITS` of the channel (e.g. `V`).
    pub unit: String,
    /// One entry per cycle of [`FileImport::sides`] for this side, in the same order.
    pub cycles: Vec<TerminalSwing>,
    /// Each cycle's normalised envelope (101 samples, channel units).
    pub envelopes: Vec<Vec<f64>>,
    /// Why this side has no EMG figures (channel absent, unusable rates, signal too
    /// short for the filters); the kinematics of the file are kept.
    pub problem: Option<String>,
}

/// A file imported.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FileImport {
    /// The file.
    pub path: PathBuf,
    /// The patient id (see `patient_source`).
    pub patient_id: String,
    /// Where the patient id came from.
    pub patient_source: Source,
    /// The visit date (ISO `YYYY-MM-DD`).
    pub visit_date: String,
    /// The condition given for the file (`ImportOptions::condition`).
    pub condition: Option<String>,
    /// Point frame rate (Hz).
    pub point_rate_hz: f64,
    /// The capture frame number of the first stored frame.
    pub first_frame: i64,
    /// Frames stored.
    pub frames: usize,
    /// Left then right.
    pub sides: Vec<SideCycles>,
    /// The EMG of each named channel, in the order given.
    pub emg: Vec<SideEmg>,
    /// Spatiotemporal parameters of every cycle the events give, left then right.
    pub spatiotemporal: Vec<CycleSpatiotemporal>,
    /// The subject's body mass, height and leg lengths, where the file has them.
    pub subject: SubjectMeasures,
}

impl FileImport {
    /// The file name without its extension (used in trial ids).
    pub fn stem(&self) -> String {
        self.path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    }

    /// Kinematics rows: each cycle is a trial `<stem>_<side><n>`.
    pub fn trials(&self) -> Vec<(TrialKey, &NormalisedCycle)> {
        let stem = self.stem();
        let stem = stem.as_str();
        self.sides
            .iter()
            .flat_map(move |s| {
                s.cycles.iter().enumerate().map(move |(i, c)| {
                    (
                        TrialKey {
                            patient_id: self.patient_id.clone(),
                            side: s.side,
                            visit_date: self.visit_date.clone(),
                            condition: self.condition.clone(),
                            trial: format!("{}_{}{}", stem, s.side.letter(), i + 1),
                        },
                        c,
                    )
                })
            })
            .collect()
    }
}

/// Whether `s` is an ISO calendar date `YYYY-MM-DD` that exists.
pub fn is_iso_date(s: &str) -> bool {
    let b = s.as_bytes();
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' {
        return false;
    }
    let num = |r: std::ops::Range<usize>| {
        if b[r.clone()].iter().all(u8::is_ascii_digit) {
            s[r].parse::<u32>().ok()
        } else {
            None
        }
    };
    let (Some(y), Some(m), Some(d)) = (num(0..4), num(5..7), num(8..10)) else {
        return false;
    };
    let leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    let days = match m {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => return false,
    };
    (1..=days).contains(&d)
}

/// A patient id or trial name must not hold a control character: a line break would
/// end the table's row inside a quoted cell, which the table readers refuse.
fn check_key(path: &Path, what: &'static str, source: Source, value: &str) -> Result<(), C3dError> {
    if !value.chars().any(char::is_control) {
        return Ok(());
    }
    Err(C3dError::BadKey {
        path: path.to_owned(),
        what,
        source_of: match source {
            Source::Option => "--patient",
            Source::File => "the file's SUBJECTS:NAMES",
            Source::FileName => "the file name",
        },
        value: gait_core::echo::clip(value).into_owned(),
    })
}

/// Imports one file.
pub fn import_file(path: &Path, options: &ImportOptions) -> Result<FileImport, C3dError> {
    let capture = Capture::open(path)?;
    import_capture(&capture, options)
}

/// Imports an opened capture.
pub fn import_capture(capture: &Capture, options: &ImportOptions) -> Result<FileImport, C3dError> {
    let path = capture.path();
    let (patient_id, patient_source) = match &options.patient_id {
        Some(p) => (p.clone(), Source::Option),
        None => {
            let names = capture.subject_names();
            let chosen = options.labels.subject.as_deref().and_then(|s| {
                names
                    .iter()
                    .find(|n| n.eq_ignore_ascii_case(s.trim()))
                    .cloned()
            });
            match names.as_slice() {
                _ if chosen.is_some() => (chosen.unwrap_or_default(), Source::File),
                [one] => (one.clone(), Source::File),
                [] => (
                    path.file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_default(),
                    Source::FileName,
                ),
                _ => {
                    return Err(C3dError::BadParameter {
                        path: path.to_owned(),
                        group: "SUBJECTS".into(),
                        name: "NAMES".into(),
                        value: format!("{names:?}"),
                        reason: "several subjects in one file; choose one with --subject NAME (its outputs and patient id), or give the patient id (--patient)".into(),
                    })
                }
            }
        }
    };
    check_key(path, "patient id", patient_source, &patient_id)?;
    if let Some(stem) = path.file_stem() {
        check_key(
            path,
            "trial name",
            Source::FileName,
            &stem.to_string_lossy(),
        )?;
    }
    let visit_date = match (&options.visit_date, capture.capture_date()) {
        (Some(d), _) => d.clone(),
        (None, Some(d)) => d,
        (None, None) => {
            return Err(C3dError::NoVisitDate {
                path: path.to_owned(),
            })
        }
    };
    if !is_iso_date(&visit_date) {
        return Err(C3dError::BadVisitDate {
            path: path.to_owned(),
            value: visit_date,
        });
    }
    let sides = Side::BOTH
        .iter()
        .map(|&s| side_cycles_with(capture, s, &options.labels))
        .collect::<Result<Vec<_>, _>>()?;
    let mut emg = Vec::new();
    for (side, channel) in &options.emg_channels {
        match side_emg(capture, *side, channel, &sides, &options.envelope) {
            Ok(e) => emg.push(e),
            Err(
                e @ (C3dError::MissingChannel { .. }
                | C3dError::AnalogRate { .. }
                | C3dError::Filter { .. }),
            ) => emg.push(SideEmg {
                side: *side,
                channel: channel.clone(),
                unit: String::new(),
                cycles: Vec::new(),
                envelopes: Vec::new(),
                problem: Some(e.to_string()),
            }),
            Err(e) => return Err(e),
        }
    }
    let mut spatiotemporal = side_spatiotemporal_with(capture, Side::Left, &options.labels)?;
    spatiotemporal.extend(side_spatiotemporal_with(
        capture,
        Side::Right,
        &options.labels,
    )?);
    Ok(FileImport {
        path: path.to_owned(),
        patient_id,
        patient_source,
        visit_date,
        condition: options.condition.clone(),
        point_rate_hz: capture.point_rate(),
        first_frame: capture.first_frame(),
        frames: capture.frames(),
        sides,
        emg,
        spatiotemporal,
        subject: subject_measures(capture),
    })
}

/// The index of analog channel `name` (exact after trimming, any case).
pub fn find_channel(capture: &Capture, name: &str) -> Result<usize, C3dError> {
    capture
        .analog_labels()
        .iter()
        .position(|l| l.trim().eq_ignore_ascii_case(name.trim()))
        .ok_or_else(|| C3dError::MissingChannel {
            path: capture.path().to_owned(),
            channel: name.to_owned(),
            available: capture.analog_labels().join(" "),
        })
}

/// The envelope of a channel over the whole capture.
pub fn channel_envelope(
    capture: &Capture,
    channel: &str,
    settings: &EnvelopeSettings,
) -> Result<Vec<f64>, C3dError> {
    let i = find_channel(capture, channel)?;
    let ratio = capture.analog_rate() / capture.point_rate();
    if (ratio - capture.analog_per_frame() as f64).abs() > 1e-9 * ratio
        || capture.analog_per_frame() == 0
    {
        return Err(C3dError::AnalogRate {
            path: capture.path().to_owned(),
            analog_rate: capture.analog_rate(),
            point_rate: capture.point_rate(),
        });
    }
    linear_envelope(&capture.analog_channel(i), capture.analog_rate(), settings).map_err(|e| {
        C3dError::Filter {
            path: capture.path().to_owned(),
            reason: format!("channel {channel}: {e}"),
        }
    })
}

fn side_emg(
    capture: &Capture,
    side: Side,
    channel: &str,
    sides: &[SideCycles],
    settings: &EnvelopeSettings,
) -> Result<SideEmg, C3dError> {
    let env = channel_envelope(capture, channel, settings)?;
    let i = find_channel(capture, channel)?;
    let per_frame = capture.analog_per_frame();
    let cycles = sides
        .iter()
        .find(|s| s.side == side)
        .map(|s| s.cycles.as_slice())
        .unwrap_or(&[]);
    let envelopes: Vec<Vec<f64>> = cycles
        .iter()
        .map(|c| cycle_envelope(&env, c.cycle.start, c.cycle.end, per_frame))
        .collect();
    Ok(SideEmg {
        side,
        channel: capture.analog_labels()[i].clone(),
        unit: capture.analog_unit(i).to_owned(),
        cycles: envelopes.iter().map(|e| terminal_swing(e)).collect(),
        envelopes,
        problem: None,
    })
}

/// One leg's EMG summary over all its cycles (all files of that patient, side and visit).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LegEmg {
    /// The patient id.
    pub patient_id: String,
    /// The side.
    pub side: Side,
    /// The visit date (ISO).
    pub visit_date: String,
    /// The condition, if the import gave conditions.
    pub condition: Option<String>,
    /// The EMG channel (of the leg's first file).
    pub channel: String,
    /// The channel's unit (the first file that gives one).
    pub unit: String,
    /// Every cycle's terminal-swing figures, file by file.
    pub cycles: Vec<TerminalSwing>,
    /// Files of this leg whose EMG could not be used, with the reason.
    pub problems: Vec<String>,
}

impl LegEmg {
    /// Cycles whose terminal swing is active.
    pub fn active_cycles(&self) -> usize {
        self.cycles
            .iter()
            .filter(|c| c.activity == Activity::Active)
            .count()
    }

    /// `mg_terminal_swing`: active in more than half of the leg's cycles; `None`
    /// without cycles.
    pub fn terminal_swing_activity(&self) -> Option<bool> {
        (!self.cycles.is_empty()).then(|| 2 * self.active_cycles() > self.cycles.len())
    }

    fn mean_of(&self, f: impl Fn(&TerminalSwing) -> f64) -> Option<f64> {
        (!self.cycles.is_empty())
            .then(|| self.cycles.iter().map(f).sum::<f64>() / self.cycles.len() as f64)
    }
}

/// Gathers the EMG of all imported files into legs (patient, side, visit), in first-seen order.
pub fn legs_emg(files: &[FileImport]) -> Vec<LegEmg> {
    let mut legs: Vec<LegEmg> = Vec::new();
    for f in files {
        for e in &f.emg {
            let found = legs.iter_mut().find(|l| {
                l.patient_id == f.patient_id
                    && l.side == e.side
                    && l.visit_date == f.visit_date
                    && l.condition == f.condition
            });
            let leg = match found {
                Some(l) => l,
                None => {
                    legs.push(LegEmg {
                        patient_id: f.patient_id.clone(),
                        side: e.side,
                        visit_date: f.visit_date.clone(),
                        condition: f.condition.clone(),
                        channel: e.channel.clone(),
                        unit: e.unit.clone(),
                        cycles: Vec::new(),
                        problems: Vec::new(),
                    });
                    legs.last_mut().expect("just pushed")
                }
            };
            leg.cycles.extend(e.cycles.iter().cloned());
            if leg.unit.is_empty() {
                leg.unit = e.unit.clone();
            }
            if let Some(p) = &e.problem {
                leg.problems.push(p.clone());
            }
        }
    }
    legs
}

/// Header of the legs-table fragment written from the EMG.
pub const EMG_HEADER: [&str; 11] = [
    "patient_id",
    "side",
    "visit_date",
    "mg_terminal_swing",
    "emg_channel",
    "emg_unit",
    "emg_cycles",
    "emg_cycles_active",
    "ts_envelope_mean",
    "ts_threshold",
    "emg_problem",
];

/// Writes the legs-table fragment: one row per leg; `mg_terminal_swing` is `true`/`false`,
/// empty for a leg without cycles; the last two columns are means over the leg's cycles
/// (channel units).
pub fn write_emg_fragment<W: Write>(out: W, legs: &[LegEmg], path: &Path) -> Result<(), C3dError> {
    let err = |source| C3dError::Write {
        path: path.to_owned(),
        source,
    };
    let mut w = csv::Writer::from_writer(out);
    // A `condition` column after `visit_date` when the import gave conditions.
    let with_condition = legs.iter().any(|l| l.condition.is_some());
    let mut header: Vec<&str> = EMG_HEADER.to_vec();
    if with_condition {
        header.insert(3, "condition");
    }
    w.write_record(gait_core::spreadsheet::safe_cells(&header))
        .map_err(err)?;
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for l in legs {
        let mut rec = vec![
            l.patient_id.clone(),
            l.side.letter().to_owned(),
            l.visit_date.clone(),
        ];
        if with_condition {
            rec.push(l.condition.clone().unwrap_or_default());
        }
        rec.extend([
            l.terminal_swing_activity()
                .map(|b| b.to_string())
                .unwrap_or_default(),
            l.channel.clone(),
            l.unit.clone(),
            l.cycles.len().to_string(),
            l.active_cycles().to_string(),
            opt(l.mean_of(|c| c.terminal_swing_mean)),
            opt(l.mean_of(|c| c.threshold)),
            l.problems.join("; "),
        ]);
        w.write_record(gait_core::spreadsheet::safe_cells(&rec))
            .map_err(err)?;
    }
    w.flush().map_err(|e| err(e.into()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::is_iso_date;

    #[test]
    fn iso_dates() {
        assert!(is_iso_date("2024-02-29"));
        assert!(!is_iso_date("2023-02-29"));
        assert!(!is_iso_date("2023-13-01"));
        assert!(!is_iso_date("2023-1-01"));
        assert!(!is_iso_date("2023-01-+1"));
    }
}
