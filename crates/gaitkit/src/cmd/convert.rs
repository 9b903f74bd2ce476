//! `gaitkit convert`: a legs, kinematics or spatiotemporal CSV as Parquet or Arrow IPC
//! (the format from the output's extension), read back by every command exactly as
//! the CSV is (docs/formats.md, "Parquet and Arrow IPC").

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use clap::Args;
use gaitstats::ingest::columnar::write::convert;
use gaitstats::ingest::columnar::Columnar;

#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// The CSV table (legs, kinematics or spatiotemporal: recognised from its header).
    #[arg(value_name = "IN.csv")]
    pub input: PathBuf,
    /// The file to write: `.parquet` (Parquet), `.arrow`, `.feather` or `.ipc` (the
    /// Arrow IPC file format).
    #[arg(long, value_name = "OUT.parquet")]
    pub out: PathBuf,
}

pub fn run(args: &ConvertArgs) -> anyhow::Result<ExitCode> {
    let ext = args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = match ext.as_deref() {
        Some("parquet" | "pq") => Columnar::Parquet,
        Some("arrow" | "feather" | "ipc") => Columnar::ArrowFile,
        _ => bail!(
            "--out {}: give the file a .parquet, .arrow, .feather or .ipc extension (the format written)",
            args.out.display()
        ),
    };
    let done = convert(&args.input, &args.out, format)?;
    eprintln!(
        "wrote the {} table ({} rows, {} columns) to {} as {}",
        done.kind.name(),
        done.rows,
        done.columns.len(),
        args.out.display(),
        format.name()
    );
    Ok(ExitCode::SUCCESS)
}
