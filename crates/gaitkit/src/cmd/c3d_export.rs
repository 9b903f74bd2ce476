//! `gaitkit c3d-export`: a C3D file's points (and analog channels) as wide CSV tables.
//!
//! `--points P.csv`: `frame,time_s,<label>_x,<label>_y,<label>_z,…`, one row per stored
//! frame, frame numbers as the file counts them, an empty cell for a missing point;
//! `--analogs A.csv`: `frame,time_s,<label>,…` at the analog rate.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use gait_c3d::info::{write_analogs_csv, write_points_csv};
use gait_c3d::reader;

#[derive(Args, Debug)]
pub struct C3dExportArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Where to write the point table (wide CSV).
    #[arg(long, value_name = "P.csv")]
    pub points: PathBuf,
    /// Where to write the analog table (wide CSV, at the analog rate).
    #[arg(long, value_name = "A.csv")]
    pub analogs: Option<PathBuf>,
}

pub fn run(args: &C3dExportArgs) -> anyhow::Result<ExitCode> {
    gait_core::output::Plan::new()
        .input("FILE", &args.file)
        .output("--points", &args.points)
        .maybe_output("--analogs", args.analogs.as_ref())
        .check()?;
    let file = reader::read_path(&args.file)?;
    let mut points = gait_core::output::AtomicFile::create(&args.points)?;
    write_points_csv(&file, &mut points, &args.points)?;
    points.commit()?;
    println!(
        "{}: {} frames × {} points at {} Hz",
        args.points.display(),
        file.points.frames,
        file.points.count,
        file.points.rate
    );
    if let Some(a) = &args.analogs {
        let mut analogs = gait_core::output::AtomicFile::create(a)?;
        write_analogs_csv(&file, &mut analogs, a)?;
        analogs.commit()?;
        println!(
            "{}: {} samples × {} channels at {} Hz",
            a.display(),
            file.analogs.samples(),
            file.analogs.count,
            file.analogs.rate
        );
    }
    for w in &file.warnings {
        eprintln!("warning: {}: {w}", args.file.display());
    }
    Ok(ExitCode::SUCCESS)
}
