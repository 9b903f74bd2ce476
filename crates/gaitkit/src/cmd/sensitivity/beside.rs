//! A sensitivity report beside a summary (`summary --sensitivity`, `report
//! --sensitivity`): its reading, and its tables.

use std::path::Path;

use serde::Serialize;
use triceps_sim::sensitivity::{self as sens, Report};

use crate::render::{num, Table};
use gait_pages::sensitivity::pct;

/// A sensitivity report beside a summary ([`sens::Beside`]), with its tables.
#[derive(Debug, Clone, Serialize)]
#[serde(transparent)]
pub struct Beside(pub sens::Beside);

impl std::ops::Deref for Beside {
    type Target = sens::Beside;
    fn deref(&self) -> &sens::Beside {
        &self.0
    }
}

/// A summary with its sensitivity beside it (JSON).
#[derive(Serialize)]
pub struct WithSensitivity<'a> {
    #[serde(flatten)]
    pub report: &'a gait_study::summary::SummaryReport,
    pub sensitivity: &'a Beside,
}

impl Beside {
    /// Puts `report` (read from `path`) beside `summary`'s model values.
    pub fn of(
        path: &Path,
        report: &Report,
        summary: &gait_study::summary::SummaryReport,
    ) -> anyhow::Result<Self> {
        let values: Vec<sens::ModelValue> = summary
            .rows
            .iter()
            .flat_map(|row| {
                row.model.iter().map(|m| sens::ModelValue {
                    variable: row.variable,
                    muscle: m.muscle,
                    stance_mean_deg: m.stance_mean_deg,
                    standing_deg: m.standing_deg,
                    crouch_deg: m.crouch_deg,
                })
            })
            .collect();
        let verdicts: Vec<(&str, &str)> = summary
            .rows
            .iter()
            .map(|r| (r.variable, r.verdict.as_str()))
            .collect();
        Ok(Self(report.beside(
            path,
            &summary.posture_set,
            &values,
            &verdicts,
        )?))
    }

    /// The two tables the summary and the report add.
    pub fn tables(&self) -> Vec<Table> {
        let note = if self.defaults_match {
            String::new()
        } else {
            " — NOTE: the file's defaults are not this summary's model values (other parameters or postures)".to_owned()
        };
        let mut t = Table::new(
            "model_bands",
            &format!(
                "Model values beside the sensitivity study ({}: {} samples, {}): 5–95 % band over the samples{note}",
                self.file, self.samples, self.design
            ),
            &["variable", "muscle", "value", "model (deg)", "median (deg)", "p05 (deg)", "p95 (deg)", "direction as model (%)"],
        );
        for b in &self.values {
            t.push_text(vec![
                b.variable.clone(),
                b.muscle.clone(),
                b.value.to_owned(),
                num(Some(b.default), 2),
                num(b.median, 2),
                num(b.p05, 2),
                num(b.p95, 2),
                pct(b.share_agreeing),
            ]);
        }
        let mut v = Table::new(
            "verdict_shares",
            "Verdicts beside the sensitivity study: share of samples whose model direction (both muscles, stance mean) is the one the verdict reads",
            &["variable", "verdict", "direction holds (%)"],
        );
        for r in &self.verdicts {
            v.push_text(vec![
                r.variable.clone(),
                r.verdict.clone(),
                pct(r.share_agreeing),
            ]);
        }
        vec![t, v]
    }
}
