//! `gaitkit c3d-info`: what a C3D file holds — processor, rates, frames, point and
//! analog labels, events, every parameter and what the reader tolerated.
//!
//! Exit codes: 0 when every file was read; 1 when a file could not be read (the others
//! are still shown, the unreadable ones listed with the reason and its byte offset).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, ValueEnum};
use gait_c3d::info::{file_info, FileInfo};
use gait_c3d::reader;

use crate::render::{print_json, print_tables, Format, Table};

/// How `c3d-info` prints.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum InfoFormat {
    /// Aligned text: one row per file, then the warnings and the unreadable files.
    #[default]
    Table,
    /// One JSON array, one object per file (with every parameter).
    Json,
}

#[derive(Args, Debug)]
pub struct C3dInfoArgs {
    /// C3D files.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = InfoFormat::Table)]
    pub format: InfoFormat,
}

#[derive(serde::Serialize)]
#[serde(untagged)]
enum Entry<'a> {
    Read(FileInfo<'a>),
    Refused { file: String, error: String },
}

pub fn run(args: &C3dInfoArgs) -> anyhow::Result<ExitCode> {
    let mut read = Vec::new();
    let mut refused = Vec::new();
    for path in &args.files {
        let result = match std::fs::read(path) {
            Ok(bytes) => reader::read(path, &bytes),
            Err(source) => Err(gait_c3d::C3dError::Io {
                path: path.clone(),
                source,
            }),
        };
        match result {
            Ok(file) => read.push((path, file)),
            Err(e) => refused.push((path, e.to_string())),
        }
    }
    let code = if refused.is_empty() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    };
    // File order as given, read or not.
    let mut entries: Vec<(usize, Entry)> = read
        .iter()
        .map(|(p, f)| (position(args, p), Entry::Read(file_info(p, f))))
        .chain(refused.iter().map(|(p, e)| {
            (
                position(args, p),
                Entry::Refused {
                    file: p.display().to_string(),
                    error: e.clone(),
                },
            )
        }))
        .collect();
    entries.sort_by_key(|(i, _)| *i);
    let entries: Vec<Entry> = entries.into_iter().map(|(_, e)| e).collect();
    match args.format {
        InfoFormat::Json => print_json(&entries)?,
        InfoFormat::Table => {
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
                    Entry::Read(i) => {
                        let params: usize = i
                            .parameters
                            .0
                            .groups
                            .iter()
                            .map(|g| g.parameters.len())
                            .sum();
                        files.push_text(vec![
                            short(&i.file),
                            i.processor.to_owned(),
                            i.point_rate_hz.to_string(),
                            i.first_frame.to_string(),
                            i.frames.to_string(),
                            i.points.len().to_string(),
                            i.analog_rate_hz.to_string(),
                            i.analogs.len().to_string(),
                            i.events.len().to_string(),
                            i.parameters.0.groups.len().to_string(),
                            params.to_string(),
                            i.warnings.len().to_string(),
                        ]);
                        for w in &i.warnings {
                            warnings.push_text(vec![short(&i.file), w.clone()]);
                        }
                    }
                    Entry::Refused { file, error } => {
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
            print_tables(&tables, Format::Table, None)?;
        }
    }
    Ok(code)
}

fn position(args: &C3dInfoArgs, p: &PathBuf) -> usize {
    args.files.iter().position(|x| x == p).unwrap_or(usize::MAX)
}
