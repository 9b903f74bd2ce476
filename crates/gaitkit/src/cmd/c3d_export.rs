//! `gaitkit c3d-export`: a C3D file's points (and analog channels) as wide CSV tables.
//!
//! `--points P.csv`: `frame,time_s,<label>_x,<label>_y,<label>_z,…`, one row per stored
//! frame, frame numbers as the file counts them, an empty cell for a missing point;
//! `--analogs A.csv`: `frame,time_s,<label>,…` at the analog rate; `--trc M.trc`: the
//! markers as OpenSim's marker file; `--mot G.mot`: the force plates' ground reactions
//! as OpenSim's ground-reaction motion file (docs/formats.md, OpenSim).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use gait_c3d::info::{write_analogs_csv, write_points_csv};
use gait_c3d::reader;
use gait_formats::opensim;

#[derive(Args, Debug)]
pub struct C3dExportArgs {
    /// The C3D file.
    #[arg(value_name = "FILE")]
    pub file: PathBuf,
    /// Where to write the point table (wide CSV).
    #[arg(long, value_name = "P.csv", required_unless_present_any = ["trc", "mot"])]
    pub points: Option<PathBuf>,
    /// Where to write the analog table (wide CSV, at the analog rate).
    #[arg(long, value_name = "A.csv")]
    pub analogs: Option<PathBuf>,
    /// Where to write the markers as OpenSim's marker file (.trc, mm, the C3D's rate
    /// and frame numbers, lab frame).
    #[arg(long, value_name = "M.trc")]
    pub trc: Option<PathBuf>,
    /// Where to write each force plate's ground reaction, centre of pressure and free
    /// moment as OpenSim's ground-reaction motion file (.mot: N, m, N·m, lab frame).
    #[arg(long, value_name = "G.mot")]
    pub mot: Option<PathBuf>,
}

pub fn run(args: &C3dExportArgs) -> anyhow::Result<ExitCode> {
    gait_core::output::Plan::new()
        .input("FILE", &args.file)
        .maybe_output("--points", args.points.as_ref())
        .maybe_output("--analogs", args.analogs.as_ref())
        .maybe_output("--trc", args.trc.as_ref())
        .maybe_output("--mot", args.mot.as_ref())
        .check()?;
    let file = reader::read_path(&args.file)?;
    if let Some(p) = &args.points {
        let mut points = gait_core::output::AtomicFile::create(p)?;
        write_points_csv(&file, &mut points, p)?;
        points.commit()?;
        println!(
            "{}: {} frames × {} points at {} Hz",
            p.display(),
            file.points.frames,
            file.points.count,
            file.points.rate
        );
    }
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
    if let Some(t) = &args.trc {
        let mut out = gait_core::output::AtomicFile::create(t)?;
        let s = opensim::write_trc(&file, &args.file, &mut out, t)?;
        out.commit()?;
        println!(
            "{}: {} frames × {} markers at {} Hz ({} model outputs left out)",
            t.display(),
            s.frames,
            s.markers,
            s.rate,
            s.model_outputs
        );
    }
    if let Some(m) = &args.mot {
        let mut out = gait_core::output::AtomicFile::create(m)?;
        let s = opensim::write_grf(&file, &args.file, &mut out, m)?;
        out.commit()?;
        println!(
            "{}: {} rows × {} force plates at {} Hz",
            m.display(),
            s.rows,
            s.plates,
            s.rate
        );
    }
    for w in &file.warnings {
        eprintln!("warning: {}: {w}", args.file.display());
    }
    Ok(ExitCode::SUCCESS)
}
