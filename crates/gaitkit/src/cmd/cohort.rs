//! `gaitkit cohort`: the flow (legs and patients in, removed per criterion, left per
//! group) and the removed legs with their reasons.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use gait_study::tables::cohort_tables;

use super::input::StudyInput;
use crate::render::{print_json, print_tables, workbook_path, Dest, Format};

#[derive(Args, Debug)]
pub struct CohortArgs {
    #[command(flatten)]
    pub input: StudyInput,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
    /// With --format xlsx: the workbook to write (one sheet per table).
    #[arg(long, value_name = "FILE.xlsx")]
    pub out: Option<PathBuf>,
}

pub fn run(args: &CohortArgs) -> anyhow::Result<ExitCode> {
    let workbook = workbook_path(args.format, args.out.as_deref(), "--out")?;
    let loaded = args.input.load()?;
    let report = loaded.clinic.cohort.report();
    match args.format {
        Format::Json => print_json(report)?,
        f => {
            let mut tables = cohort_tables(report);
            loaded.mark(&mut tables);
            print_tables(
                &tables,
                f,
                &Dest {
                    csv_dir: args.csv_dir.as_deref(),
                    workbook,
                    about: loaded.about(),
                    inputs: loaded.inputs.clone(),
                },
            )?
        }
    }
    Ok(ExitCode::SUCCESS)
}
