//! A sensitivity report beside a summary (`summary --sensitivity`): the summary's JSON
//! with the report's bands beside it. The reading is the library's
//! (`SummaryReport::beside`), the tables `gait_pages::sensitivity::beside_tables`.

use serde::Serialize;
use triceps_sim::sensitivity::Beside;

/// A summary with its sensitivity beside it (JSON).
#[derive(Serialize)]
pub struct WithSensitivity<'a> {
    #[serde(flatten)]
    pub report: &'a gait_study::summary::SummaryReport,
    pub sensitivity: &'a Beside,
}
