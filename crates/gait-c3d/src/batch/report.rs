//! The report of a batch import: per file and side, the cycles found and those skipped
//! with the reason; the files not read; where the tables went.

use std::path::Path;

use super::{Batch, Outputs, Rejected};

/// The report of a batch import (the CLI's `import-c3d --format json`).
#[derive(Debug, Clone, serde::Serialize)]
pub struct BatchReport<'a> {
    /// The kinematics table written.
    pub kinematics: &'a Path,
    /// The EMG fragment written, if any.
    pub emg: Option<&'a Path>,
    /// The files read, in the plan's order.
    pub files: Vec<FileSummary<'a>>,
    /// The files not read.
    pub rejected: &'a [Rejected],
}

/// One file read.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FileSummary<'a> {
    /// The file.
    pub file: &'a Path,
    /// Its patient id.
    pub patient_id: &'a str,
    /// Its visit date (ISO).
    pub visit_date: &'a str,
    /// Its condition, if the import gave conditions.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition: Option<&'a str>,
    /// The point rate, Hz.
    pub point_rate_hz: f64,
    /// Left then right.
    pub sides: Vec<SideSummary<'a>>,
}

/// One side of a file.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SideSummary<'a> {
    /// `L` or `R`.
    pub side: &'static str,
    /// The cycles imported.
    pub cycles: Vec<CycleSummary>,
    /// The foot-strike pairs skipped.
    pub skipped: Vec<SkipSummary>,
    /// The point labels the side's columns were read from.
    pub labels: &'a [String],
}

/// One cycle imported.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CycleSummary {
    /// Its trial id in the kinematics table.
    pub trial: String,
    /// Its first frame (counted from the capture's frame 1).
    pub start_frame: i64,
    /// Its last frame.
    pub end_frame: i64,
    /// The foot off, % of the cycle.
    pub foot_off_pct: f64,
    /// Whether the ankle moment and power are written (no gap in them).
    pub kinetics: bool,
}

/// One foot-strike pair skipped.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SkipSummary {
    /// Its first frame.
    pub start_frame: i64,
    /// Its last frame.
    pub end_frame: i64,
    /// Why it was skipped.
    pub reason: String,
}

impl<'a> BatchReport<'a> {
    /// The report of `batch` written to `outputs`.
    pub fn new(batch: &'a Batch, outputs: &'a Outputs) -> Self {
        let files = batch
            .files
            .iter()
            .map(|f| {
                let trials = f.trials();
                FileSummary {
                    file: &f.path,
                    patient_id: &f.patient_id,
                    visit_date: &f.visit_date,
                    condition: f.condition.as_deref(),
                    point_rate_hz: f.point_rate_hz,
                    sides: f
                        .sides
                        .iter()
                        .map(|s| SideSummary {
                            side: s.side.letter(),
                            cycles: s
                                .cycles
                                .iter()
                                .map(|c| CycleSummary {
                                    trial: trials
                                        .iter()
                                        .find(|(_, t)| std::ptr::eq(*t, c))
                                        .map(|(k, _)| k.trial.clone())
                                        .unwrap_or_default(),
                                    start_frame: c.cycle.start_frame,
                                    end_frame: c.cycle.end_frame,
                                    foot_off_pct: c.foot_off_pct,
                                    kinetics: c.ankle_moment.is_some() && c.ankle_power.is_some(),
                                })
                                .collect(),
                            skipped: s
                                .skipped
                                .iter()
                                .map(|k| SkipSummary {
                                    start_frame: k.start_frame,
                                    end_frame: k.end_frame,
                                    reason: k.reason.to_string(),
                                })
                                .collect(),
                            labels: &s.labels,
                        })
                        .collect(),
                }
            })
            .collect();
        BatchReport {
            kinematics: &outputs.kinematics,
            emg: outputs.emg.as_deref(),
            files,
            rejected: &batch.rejected,
        }
    }
}
