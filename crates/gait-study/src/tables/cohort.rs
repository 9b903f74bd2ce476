//! The cohort's tables: the flow, the groups and the removed legs.

use gaitstats::cohort::CohortReport;

use crate::table_model::{Cell, Table};

/// The flow, the groups and the removed legs.
pub fn cohort_tables(report: &CohortReport) -> Vec<Table> {
    let mut flow = Table::new(
        "cohort_flow",
        &format!(
            "Cohort flow: {} legs of {} patients in",
            report.legs_in, report.patients_in
        ),
        &["step", "criterion", "removed (legs)", "left (legs)"],
    );
    flow.push(vec![
        Cell::Count(0),
        "(legs in)".into(),
        "".into(),
        Cell::Count(report.legs_in),
    ]);
    for (i, s) in report.steps.iter().enumerate() {
        flow.push(vec![
            Cell::Count(i + 1),
            s.criterion.clone().into(),
            Cell::Count(s.removed_legs),
            Cell::Count(s.legs_left),
        ]);
    }
    let mut groups = Table::new(
        "cohort_groups",
        "Included, per group",
        &["group", "patients", "legs"],
    );
    for (g, c) in &report.groups {
        groups.push(vec![g.clone().into(), c.patients.into(), c.legs.into()]);
    }
    let with_condition = report.removed.iter().any(|r| r.condition.is_some());
    let mut header = vec!["patient_id", "side", "visit_date"];
    if with_condition {
        header.push("condition");
    }
    header.extend(["legs row", "criterion", "reason"]);
    let mut removed = Table::new(
        "cohort_removed",
        &format!("Removed legs and why ({})", report.removed.len()),
        &header,
    );
    for r in &report.removed {
        let detail = r
            .reason
            .strip_prefix(&format!("{}: ", r.criterion))
            .unwrap_or(&r.reason);
        let mut row: Vec<Cell> = vec![
            r.patient_id.clone().into(),
            r.side.to_string().into(),
            r.visit_date.to_string().into(),
        ];
        if with_condition {
            row.push(r.condition.clone().unwrap_or_default().into());
        }
        row.extend([r.row.into(), r.criterion.clone().into(), detail.into()]);
        removed.push(row);
    }
    vec![flow, groups, removed]
}
