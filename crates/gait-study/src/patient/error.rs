//! What can go wrong choosing and scoring a patient page's content.

use std::path::PathBuf;

use chrono::NaiveDate;

/// Why the page's content could not be built: the value asked for, and what the data
/// have instead. (The readers' errors are boxed: they are large, and rare.)
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PatientError {
    /// The legs table could not be read.
    #[error("reading the legs table")]
    Legs(#[source] Box<gaitstats::Error>),
    /// Conditions were asked for, but the legs table has no `condition` column.
    #[error("the legs table {} has no `condition` column", path.display())]
    NoConditionColumn {
        /// The legs table.
        path: PathBuf,
        /// The conditions asked for.
        conditions: Vec<String>,
    },
    /// The patient is not in the legs table.
    #[error("patient `{patient}` is not in the legs table {} (its {patients} patients include {})", path.display(), first.join(", "))]
    UnknownPatient {
        /// The patient asked for.
        patient: String,
        /// The legs table.
        path: PathBuf,
        /// How many patients the table has (runs of rows of one patient counted once).
        patients: usize,
        /// Its first five patients.
        first: Vec<String>,
    },
    /// A visit asked for is not a date.
    #[error("expected a date YYYY-MM-DD")]
    VisitDate {
        /// The visit as written.
        value: String,
        /// Why it does not parse.
        #[source]
        source: chrono::ParseError,
    },
    /// The patient has no visit on a date asked for.
    #[error("patient `{patient}` has no visit on that date (visits: {})", visits.iter().map(|d| d.to_string()).collect::<Vec<_>>().join(", "))]
    NoSuchVisit {
        /// The visit as written.
        value: String,
        /// The patient.
        patient: String,
        /// The patient's visits, by date.
        visits: Vec<NaiveDate>,
    },
    /// The patient has no session in a condition asked for.
    #[error("patient `{patient}` has no such condition (conditions: {})", if conditions.is_empty() { "none".to_owned() } else { conditions.join(", ") })]
    NoSuchCondition {
        /// The condition asked for.
        condition: String,
        /// The patient.
        patient: String,
        /// The patient's conditions, sorted.
        conditions: Vec<String>,
    },
    /// No session of the patient is among the visits and conditions asked for.
    #[error("patient `{patient}` has no visit {} in condition {}", visits.join(", "), conditions.join(", "))]
    NoSession {
        /// The patient.
        patient: String,
        /// The visits asked for, as written.
        visits: Vec<String>,
        /// The conditions asked for.
        conditions: Vec<String>,
    },
    /// The kinematics patterns could not be expanded into files.
    #[error("finding the kinematics files")]
    KinematicsFiles(#[source] Box<gaitstats::Error>),
    /// The kinematics could not be read.
    #[error("reading the kinematics")]
    Kinematics(#[source] Box<gaitstats::Error>),
    /// The spatiotemporal table could not be read, or does not match the legs table.
    #[error("reading the spatiotemporal table")]
    Spatiotemporal(#[source] Box<gaitstats::Error>),
    /// The spatiotemporal table has none of the legs shown (another patient's table,
    /// or a `condition` column in one table and not in the other).
    #[error("the spatiotemporal table {} has no cycle of the legs shown ({}); it must have the legs table's patient_id, side, visit_date and, when the legs table has one, condition", path.display(), legs.join(", "))]
    NoSpatiotemporal {
        /// The spatiotemporal table.
        path: PathBuf,
        /// The legs shown.
        legs: Vec<String>,
    },
    /// A leg's GVS and GPS could not be computed (the normative set lacks a variable).
    #[error("the gait indices of leg {leg}")]
    Indices {
        /// The leg.
        leg: String,
        /// Why.
        #[source]
        source: Box<gaitstats::Error>,
    },
    /// No session shown has kinematics for either leg.
    #[error("patient `{patient}` has no kinematics in {} for the visits shown", kinematics.join(", "))]
    NoKinematics {
        /// The patient.
        patient: String,
        /// The kinematics files or patterns, as given.
        kinematics: Vec<String>,
    },
}
