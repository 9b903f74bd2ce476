//! `gaitkit cohort`: the flow (legs and patients in, removed per criterion, left per
//! group) and the removed legs with their reasons.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use gaitstats::cohort::CohortReport;

use super::input::CohortInput;
use crate::render::{print_json, print_tables, Format, Table};

#[derive(Args, Debug)]
pub struct CohortArgs {
    #[command(flatten)]
    pub input: CohortInput,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
}

pub fn run(args: &CohortArgs) -> anyhow::Result<ExitCode> {
    let loaded = args.input.load()?;
    let report = loaded.cohort.report();
    match args.format {
        Format::Json => print_json(report)?,
        f => print_tables(&cohort_tables(report), f, args.csv_dir.as_deref())?,
    }
    Ok(ExitCode::SUCCESS)
}

/// The flow, the groups and the removed legs as tables.
pub fn cohort_tables(report: &CohortReport) -> Vec<Table> {
    let mut flow = Table::new(
        "cohort_flow",
        &format!(
            "Cohort flow: {} legs of {} patients in",
            report.legs_in, report.patients_in
        ),
        &["step", "criterion", "removed legs", "legs left"],
    );
    flow.push(vec![
        "0".into(),
        "(legs in)".into(),
        String::new(),
        report.legs_in.to_string(),
    ]);
    for (i, s) in report.steps.iter().enumerate() {
        flow.push(vec![
            (i + 1).to_string(),
            s.criterion.clone(),
            s.removed_legs.to_string(),
            s.legs_left.to_string(),
        ]);
    }
    let mut groups = Table::new(
        "cohort_groups",
        "Left per group",
        &["group", "patients", "legs"],
    );
    for (g, c) in &report.groups {
        groups.push(vec![g.clone(), c.patients.to_string(), c.legs.to_string()]);
    }
    let mut removed = Table::new(
        "cohort_removed",
        &format!("Removed legs ({})", report.removed.len()),
        &[
            "patient_id",
            "side",
            "visit_date",
            "legs row",
            "criterion",
            "reason",
        ],
    );
    for r in &report.removed {
        let detail = r
            .reason
            .strip_prefix(&format!("{}: ", r.criterion))
            .unwrap_or(&r.reason);
        removed.push(vec![
            r.patient_id.clone(),
            r.side.to_string(),
            r.visit_date.to_string(),
            r.row.to_string(),
            r.criterion.clone(),
            detail.to_owned(),
        ]);
    }
    vec![flow, groups, removed]
}
