//! The audit trail of a cohort: the flow's steps, the removed legs with reasons,
//! the included legs and the counts per group.

use std::collections::BTreeMap;

use chrono::NaiveDate;
use serde::Serialize;

use crate::leg::LegKey;

/// One step of the flow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Step {
    pub criterion: String,
    pub removed_legs: usize,
    pub legs_left: usize,
}

/// Patients and legs left in a group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct GroupCount {
    pub patients: usize,
    pub legs: usize,
}

/// A removed leg and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Removed {
    pub patient_id: String,
    pub side: crate::leg::Side,
    pub visit_date: NaiveDate,
    /// The leg's condition (only when the tables have a `condition` column).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition: Option<String>,
    /// `criterion_name: detail`.
    pub reason: String,
    /// The criterion's name alone.
    pub criterion: String,
    /// The leg's row in the legs table (spreadsheet numbering).
    pub row: usize,
}

/// The flow: the `cohort` object of the output contract.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CohortReport {
    pub legs_in: usize,
    pub patients_in: usize,
    pub steps: Vec<Step>,
    pub groups: BTreeMap<String, GroupCount>,
    pub removed: Vec<Removed>,
}

/// An included leg.
#[derive(Debug, Clone, PartialEq)]
pub struct Included {
    pub key: LegKey,
    /// The diagnosis group (lower case; `unspecified` when empty and the diagnosis
    /// criterion is off).
    pub group: String,
    /// Index into the legs table.
    pub record: usize,
}
