//! `gaitkit c3d-info`: what a C3D file holds — processor, rates, frames, point and
//! analog labels, events, every parameter and what the reader tolerated.
//!
//! Exit codes: 0 when every file was read; 1 when a file could not be read (the others
//! are still shown, the unreadable ones listed with the reason and its byte offset).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use gait_c3d::info::{info_entries, read_all, InfoEntry};

use gait_study::table_model::Cell;

use crate::render::{print_json, print_tables, workbook_path, Dest, Format, Table};

/// How `c3d-info` prints.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum InfoFormat {
    /// Aligned text: one row per file, then the warnings and the unreadable files.
    #[default]
    Table,
    /// One JSON array, one object per file (with every parameter).
    Json,
    /// An Excel workbook of the tables (needs --out FILE.xlsx).
    Xlsx,
}

#[derive(Args, Debug)]
pub struct C3dInfoArgs {
    /// C3D files.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = InfoFormat::Table)]
    pub format: InfoFormat,
    /// With --format xlsx: the workbook to write (one sheet per table).
    #[arg(long, value_name = "FILE.xlsx")]
    pub out: Option<PathBuf>,
}

/// A rate in Hz with as many decimals as it has (at most 6): 100, 59.94.
fn rate(hz: f64) -> Cell {
    let decimals = (0..6)
        .find(|d| format!("{hz:.d$}").parse::<f64>() == Ok(hz))
        .unwrap_or(6);
    Cell::num(Some(hz), decimals)
}

pub fn run(args: &C3dInfoArgs) -> anyhow::Result<ExitCode> {
    let format = match args.format {
        InfoFormat::Table => Format::Table,
        InfoFormat::Json => Format::Json,
        InfoFormat::Xlsx => Format::Xlsx,
    };
    let workbook = workbook_path(format, args.out.as_deref(), "--out")?;
    let read = read_all(&args.files);
    let code = if read.iter().all(|(_, r)| r.is_ok()) {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    };
    let entries = info_entries(&read);
    match args.format {
        InfoFormat::Json => print_json(&entries)?,
        InfoFormat::Table | InfoFormat::Xlsx => {
            let mut files = Table::new(
                "files",
                "C3D files",
                &[
                    "file",
                    "processor",
                    "rate (Hz)",
                    "first frame",
                    "frames",
                    "points",
                    "analog (Hz)",
                    "analogs",
                    "events",
                    "groups",
                    "parameters",
                    "warnings",
                ],
            );
            let mut warnings = Table::new(
                "warnings",
                "What the reader tolerated",
                &["file", "warning"],
            );
            let mut errors = Table::new(
                "refused",
                "Files that could not be read",
                &["file", "error"],
            );
            // The table names files by their file name (the JSON by the path as given).
            let short = |f: &str| {
                std::path::Path::new(f)
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_else(|| f.to_owned())
            };
            for e in &entries {
                match e {
                    InfoEntry::Read(i) => {
                        files.push(vec![
                            Cell::text(short(&i.file)),
                            Cell::text(i.processor),
                            rate(i.point_rate_hz),
                            Cell::Count(usize::from(i.first_frame)),
                            Cell::Count(i.frames),
                            Cell::Count(i.points.len()),
                            rate(i.analog_rate_hz),
                            Cell::Count(i.analogs.len()),
                            Cell::Count(i.events.len()),
                            Cell::Count(i.parameters.0.groups.len()),
                            Cell::Count(i.parameter_count()),
                            Cell::Count(i.warnings.len()),
                        ]);
                        for w in &i.warnings {
                            warnings.push_text(vec![short(&i.file), w.clone()]);
                        }
                    }
                    InfoEntry::Refused { file, error } => {
                        errors.push_text(vec![short(file), error.clone()])
                    }
                }
            }
            let mut tables = vec![files];
            if !warnings.rows.is_empty() {
                tables.push(warnings);
            }
            if !errors.rows.is_empty() {
                tables.push(errors);
            }
            let about = args
                .files
                .iter()
                .map(|f| ("file".to_owned(), f.display().to_string()))
                .collect();
            let dest = Dest {
                workbook,
                about,
                inputs: gait_core::output::Plan::new().inputs("FILE", args.files.iter()),
                ..Dest::default()
            };
            print_tables(&tables, format, &dest)?;
        }
    }
    Ok(code)
}
