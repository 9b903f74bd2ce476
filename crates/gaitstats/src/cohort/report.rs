//! The audit trail of a cohort: the flow's steps, the removed legs with reasons,
//! the included legs and the counts per group.

use std::collections::BTreeMap;

use chrono::NaiveDate;
use serde::Serialize;

use crate::leg::LegKey;

/// One step of the flow.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Step {
    /// The criterion (or step) applied.
    pub criterion: String,
    /// Legs it removed.
    pub removed_legs: usize,
    /// Legs left after it.
    pub legs_left: usize,
}

/// Patients and legs left in a group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
pub struct GroupCount {
    /// Patients in the group.
    pub patients: usize,
    /// Legs in the group.
    pub legs: usize,
}

/// A removed leg and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Removed {
    /// The patient of the leg.
    pub patient_id: String,
    /// Its side.
    pub side: crate::leg::Side,
    /// The visit.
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
    /// Legs in the legs table.
    pub legs_in: usize,
    /// Patients in the legs table.
    pub patients_in: usize,
    /// The criteria in order, each with the legs it removed.
    pub steps: Vec<Step>,
    /// The included legs per group.
    pub groups: BTreeMap<String, GroupCount>,
    /// Every removed leg, with the criterion and the reason.
    pub removed: Vec<Removed>,
}

/// An included leg.
#[derive(Debug, Clone, PartialEq)]
pub struct Included {
    /// The leg.
    pub key: LegKey,
    /// The diagnosis group (lower case; `unspecified` when empty and the diagnosis
    /// criterion is off).
    pub group: String,
    /// Index into the legs table.
    pub record: usize,
}
