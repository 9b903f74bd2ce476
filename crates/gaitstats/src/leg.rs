//! Legs: which side, and the key that identifies one leg at one gait analysis.

use std::fmt;

use chrono::NaiveDate;
use serde::Serialize;

/// A leg: the one side type of every gaitkit crate.
pub use gait_core::Side;

/// One leg at one gait analysis in one condition: (patient, side, visit date,
/// condition). `condition` is `None` when the tables have no `condition` column
/// (then a leg is identified by the first three, as the paper's study did); trials of
/// different conditions are different legs and are never averaged together.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct LegKey {
    /// The patient.
    pub patient_id: String,
    /// The leg.
    pub side: Side,
    /// The visit.
    pub visit_date: NaiveDate,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// The condition of the trial (barefoot, orthosis, …), when the tables have one.
    pub condition: Option<String>,
}

impl LegKey {
    /// A key without a condition.
    pub fn new(patient_id: impl Into<String>, side: Side, visit_date: NaiveDate) -> Self {
        LegKey {
            patient_id: patient_id.into(),
            side,
            visit_date,
            condition: None,
        }
    }

    /// The same key in `condition`.
    pub fn with_condition(mut self, condition: Option<String>) -> Self {
        self.condition = condition;
        self
    }
}

impl fmt::Display for LegKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {} {}", self.patient_id, self.side, self.visit_date)?;
        if let Some(c) = &self.condition {
            write!(f, " {c}")?;
        }
        Ok(())
    }
}

/// The name of the optional condition column of both tables.
pub const CONDITION_COLUMN: &str = "condition";

/// Parses an ISO date (`YYYY-MM-DD`).
pub fn parse_date(s: &str) -> Option<NaiveDate> {
    NaiveDate::parse_from_str(s.trim(), "%Y-%m-%d").ok()
}

/// Parses a boolean as the spec allows: `true/false`, `1/0`, `yes/no`, any case.
pub fn parse_bool(s: &str) -> Option<bool> {
    let t = s.trim();
    if t.eq_ignore_ascii_case("true") || t == "1" || t.eq_ignore_ascii_case("yes") {
        Some(true)
    } else if t.eq_ignore_ascii_case("false") || t == "0" || t.eq_ignore_ascii_case("no") {
        Some(false)
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn booleans_in_every_spelling() {
        for t in ["true", "TRUE", "True", "1", "yes", "YES", " Yes "] {
            assert_eq!(parse_bool(t), Some(true), "{t}");
        }
        for f in ["false", "FALSE", "0", "no", "No"] {
            assert_eq!(parse_bool(f), Some(false), "{f}");
        }
        for bad in ["", "y", "2", "truee", "nein"] {
            assert_eq!(parse_bool(bad), None, "{bad}");
        }
    }

    #[test]
    fn iso_dates_only() {
        assert_eq!(
            parse_date("2005-08-31"),
            NaiveDate::from_ymd_opt(2005, 8, 31)
        );
        assert_eq!(parse_date("2005-02-30"), None);
        assert_eq!(parse_date("31.08.2005"), None);
    }
}
