//! `gaitkit legs merge`: the EMG fragment of `import-c3d --emg-out` merged into a legs
//! table in one step (docs/c3d.md), with an account of every leg.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Subcommand};
use gait_c3d::merge::{merge_emg_to, MergeError, MergeStatus, Merged};

use crate::render::{print_json, print_tables, workbook_path, Cell, Dest, Format, Table};

#[derive(Args, Debug)]
pub struct LegsArgs {
    #[command(subcommand)]
    pub command: LegsCommand,
}

#[derive(Subcommand, Debug)]
pub enum LegsCommand {
    /// Set each leg's mg_terminal_swing from an EMG fragment (import-c3d --emg-out);
    /// every other column is kept as written.
    Merge(MergeArgs),
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The legs table.
    #[arg(long, value_name = "FILE.csv")]
    pub legs: PathBuf,
    /// The EMG fragment written by `import-c3d --emg-out`.
    #[arg(long, value_name = "FILE.csv")]
    pub emg: PathBuf,
    /// Where to write the merged legs table (may not be one of the inputs).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Output format of the account.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format xlsx: the workbook of the account (one sheet per table).
    #[arg(long, value_name = "FILE.xlsx")]
    pub tables_out: Option<PathBuf>,
}

pub fn run(args: &LegsArgs) -> anyhow::Result<ExitCode> {
    match &args.command {
        LegsCommand::Merge(m) => merge(m),
    }
}

fn merge(args: &MergeArgs) -> anyhow::Result<ExitCode> {
    let workbook = workbook_path(args.format, args.tables_out.as_deref(), "--tables-out")?;
    let merged = match merge_emg_to(&args.legs, &args.emg, &args.out) {
        Ok(m) => m,
        Err(MergeError::Merge(e)) => {
            return Err(anyhow::Error::new(*e).context("merging the EMG into the legs table"))
        }
        Err(e) => return Err(e.into()),
    };
    match args.format {
        Format::Json => print_json(&merged.legs)?,
        f => {
            let about = [
                ("legs", &args.legs),
                ("EMG", &args.emg),
                ("merged legs", &args.out),
            ]
            .map(|(k, p)| (k.to_owned(), p.display().to_string()))
            .to_vec();
            let dest = Dest {
                csv_dir: None,
                workbook,
                about,
                inputs: gait_core::output::Plan::new()
                    .input("--legs", &args.legs)
                    .input("--emg", &args.emg)
                    .output("--out", &args.out),
            };
            print_tables(&[account(&merged, &args.out)], f, &dest)?
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn account(m: &Merged, out: &std::path::Path) -> Table {
    let count = |s: MergeStatus| m.count(s);
    let mut t = Table::new(
        "legs_merge",
        &format!(
            "mg_terminal_swing from {} into {} → {} (set {}, unchanged {}, changed {}, no usable EMG {}, not in the EMG {})",
            m.emg_file.display(),
            m.legs_file.display(),
            out.display(),
            count(MergeStatus::Set),
            count(MergeStatus::Unchanged),
            count(MergeStatus::Changed),
            count(MergeStatus::NoUsableEmg),
            count(MergeStatus::NotInEmg),
        ),
        &[
            "row",
            "patient_id",
            "side",
            "visit_date",
            "condition",
            "status",
            "before",
            "after",
            "EMG",
        ],
    );
    for l in &m.legs {
        let status = match l.status {
            MergeStatus::Set => "set",
            MergeStatus::Unchanged => "unchanged",
            MergeStatus::Changed => "changed",
            MergeStatus::NoUsableEmg => "kept: no usable EMG",
            MergeStatus::NotInEmg => "kept: not in the EMG fragment",
        };
        t.push(vec![
            Cell::from(l.row),
            Cell::text(l.patient_id.clone()),
            Cell::text(l.side.clone()),
            Cell::text(l.visit_date.clone()),
            Cell::text(l.condition.clone().unwrap_or_default()),
            Cell::text(status),
            Cell::text(l.before.clone()),
            Cell::text(l.after.clone()),
            Cell::text(l.detail.clone()),
        ]);
    }
    t
}
