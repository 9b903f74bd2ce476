//! A study's report read back, and put beside a summary's model values.
//!
//! [`Report::read`] reads a `gaitkit sensitivity --format json` file into the typed
//! [`Report`]; [`Report::beside`] finds, for every model value of a summary (each
//! variable's stance mean, standing and crouch change per muscle), its 5–95 % band,
//! and for every verdict the share of samples whose direction agrees.

use std::path::Path;

use serde::de::IgnoredAny;
use serde::{Deserialize, Serialize};

use crate::muscle::Muscle;

use super::{Cell, Report, SensitivityError, SummaryBand};

/// How far a report's default may be from a summary's model value and still be the
/// same value (deg): the two are computed by the same code, so only the JSON's
/// shortest round-trip decimal separates them.
pub const DEFAULTS_MATCH_DEG: f64 = 1e-9;

/// The keys every report has, in the order they are checked.
#[derive(Deserialize)]
struct Keys {
    samples: Option<IgnoredAny>,
    cells: Option<IgnoredAny>,
    claims: Option<IgnoredAny>,
    directions: Option<IgnoredAny>,
    indices: Option<IgnoredAny>,
    summary_variables: Option<IgnoredAny>,
}

impl Report {
    /// Reads a report written by `gaitkit sensitivity --format json`.
    pub fn read(path: &Path) -> Result<Self, SensitivityError> {
        let text =
            gait_core::input::read_text_bounded(path).map_err(|source| SensitivityError::Read {
                path: path.to_owned(),
                source,
            })?;
        let keys: Keys =
            serde_json::from_str(&text).map_err(|source| SensitivityError::NotJson {
                path: path.to_owned(),
                source,
            })?;
        for (key, present) in [
            ("samples", keys.samples.is_some()),
            ("cells", keys.cells.is_some()),
            ("claims", keys.claims.is_some()),
            ("directions", keys.directions.is_some()),
            ("indices", keys.indices.is_some()),
            ("summary_variables", keys.summary_variables.is_some()),
        ] {
            if !present {
                return Err(SensitivityError::NoKey {
                    path: path.to_owned(),
                    key,
                });
            }
        }
        serde_json::from_str(&text).map_err(|source| SensitivityError::NotReport {
            path: path.to_owned(),
            source,
        })
    }

    /// The band of summary variable `variable` for `muscle`.
    pub fn summary_band(&self, variable: &str, muscle: Muscle) -> Option<&SummaryBand> {
        self.summary_variables
            .iter()
            .find(|b| b.variable == variable && b.muscle == muscle)
    }

    /// The cell of `posture` of `posture_set`, `muscle` and `angle`.
    pub fn cell(
        &self,
        posture_set: &str,
        posture: &str,
        muscle: Muscle,
        angle: &str,
    ) -> Option<&Cell> {
        self.cells.iter().find(|c| {
            c.posture_set == posture_set
                && c.posture == posture
                && c.muscle == muscle
                && c.angle == angle
        })
    }

    /// The share of samples whose stance mean of `variable` for `muscle` has the
    /// default's direction.
    pub fn share_agreeing(&self, variable: &str, muscle: Muscle) -> Option<f64> {
        self.directions
            .iter()
            .find(|d| d.variable == variable && d.muscle == muscle)
            .and_then(|d| d.share_agreeing)
    }

    /// Puts this report (read from `path`) beside a summary of posture set
    /// `posture_set`: its model values `values` and its verdicts `verdicts`.
    pub fn beside(
        &self,
        path: &Path,
        posture_set: &str,
        values: &[ModelValue<'_>],
        verdicts: &[(&str, &str)],
    ) -> Result<Beside, SensitivityError> {
        let mut out = Vec::new();
        let mut matches = true;
        let mut same = |a: Option<f64>, b: f64| {
            if a.is_none_or(|a| (a - b).abs() > DEFAULTS_MATCH_DEG) {
                matches = false;
            }
        };
        for m in values {
            let muscle = m.muscle.name();
            let Some(band) = self.summary_band(m.variable, m.muscle) else {
                return Err(SensitivityError::NoSummaryVariable {
                    path: path.to_owned(),
                    variable: m.variable.to_owned(),
                    muscle: muscle.to_owned(),
                });
            };
            same(band.default, m.stance_mean_deg);
            out.push(BesideValue {
                variable: m.variable.to_owned(),
                muscle: muscle.to_owned(),
                value: "stance_mean",
                default: m.stance_mean_deg,
                median: band.median,
                p05: band.p05,
                p95: band.p95,
                share_agreeing: self.share_agreeing(m.variable, m.muscle),
            });
            for (posture, default) in [("standing", m.standing_deg), ("crouch", m.crouch_deg)] {
                let Some(c) = self.cell(posture_set, posture, m.muscle, m.variable) else {
                    return Err(SensitivityError::NoCell {
                        path: path.to_owned(),
                        posture_set: posture_set.to_owned(),
                        posture: posture.to_owned(),
                        muscle: muscle.to_owned(),
                        angle: m.variable.to_owned(),
                    });
                };
                same(c.default, default);
                out.push(BesideValue {
                    variable: m.variable.to_owned(),
                    muscle: muscle.to_owned(),
                    value: posture,
                    default,
                    median: c.median,
                    p05: c.p05,
                    p95: c.p95,
                    share_agreeing: None,
                });
            }
        }
        let verdicts = verdicts
            .iter()
            .map(|(variable, verdict)| BesideVerdict {
                variable: (*variable).to_owned(),
                verdict: (*verdict).to_owned(),
                share_agreeing: self.share_agreeing(variable, Muscle::Both),
            })
            .collect();
        Ok(Beside {
            file: path.display().to_string(),
            samples: self.samples as u64,
            design: self.design.name().to_owned(),
            defaults_match: matches,
            values: out,
            verdicts,
        })
    }
}

/// One model value of a summary: a variable's stance mean, standing and crouch
/// change for one muscle condition (deg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelValue<'a> {
    /// The variable (a model angle name).
    pub variable: &'a str,
    /// The muscle condition.
    pub muscle: Muscle,
    /// Mean change over the stance postures (deg).
    pub stance_mean_deg: f64,
    /// Change from standing (deg).
    pub standing_deg: f64,
    /// Change from crouch (deg).
    pub crouch_deg: f64,
}

/// A sensitivity report read beside a summary: for every model value of the
/// summary (each variable's stance mean, standing and crouch change per muscle) its
/// 5–95 % band, and for every verdict the share of samples whose direction agrees.
#[derive(Debug, Clone, Serialize)]
pub struct Beside {
    /// The report file.
    pub file: String,
    /// Its base samples N.
    pub samples: u64,
    /// Its design (`lhs`, `sobol`).
    pub design: String,
    /// Whether the file's defaults are this summary's model values (same parameters
    /// and posture set), to [`DEFAULTS_MATCH_DEG`].
    pub defaults_match: bool,
    /// Every model value with its band.
    pub values: Vec<BesideValue>,
    /// Every verdict with its share.
    pub verdicts: Vec<BesideVerdict>,
}

/// One model value of the summary with its band.
#[derive(Debug, Clone, Serialize)]
pub struct BesideValue {
    /// The variable.
    pub variable: String,
    /// The muscle condition.
    pub muscle: String,
    /// `stance_mean`, `standing` or `crouch`.
    pub value: &'static str,
    /// The summary's value (deg).
    pub default: f64,
    /// The samples' median (deg).
    pub median: Option<f64>,
    /// The samples' 5 % quantile (deg).
    pub p05: Option<f64>,
    /// The samples' 95 % quantile (deg).
    pub p95: Option<f64>,
    /// Share of samples whose stance mean has the default's direction (stance mean only).
    pub share_agreeing: Option<f64>,
}

/// One verdict with the share of samples that keep its model direction (both
/// muscles' stance mean, which the verdict reads).
#[derive(Debug, Clone, Serialize)]
pub struct BesideVerdict {
    /// The variable.
    pub variable: String,
    /// The summary's verdict.
    pub verdict: String,
    /// Share of samples whose direction agrees.
    pub share_agreeing: Option<f64>,
}
