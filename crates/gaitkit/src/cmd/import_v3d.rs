//! `gaitkit import-v3d`: a Visual3D ASCII export (its files, or the folder holding
//! them) → the kinematics table, and with `--normative-out` / `--spatiotemporal-out`
//! the export's norm as a normative table and its temporal-distance summary as the
//! spatiotemporal parameters of each side (docs/formats.md).
//!
//! Prints the cycles imported per side and what was left out (static trials, signals
//! that are no column of the table) with the reason. Exit 1 on an unreadable file, a
//! trial without one of the nine angles, or a bad option.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gait_formats::v3d::{import_to, Mapping, V3dImport, V3dOptions, V3dOutputs};

use crate::render::{print_json, print_tables, Dest, Format, Table};

#[derive(Args, Debug)]
pub struct ImportV3dArgs {
    /// Export files (`Left Hip Angles.txt`, …), or folders whose `*.txt` files are read.
    #[arg(required = true, value_name = "FILES_OR_FOLDER")]
    pub inputs: Vec<PathBuf>,
    /// Patient id of every trial.
    #[arg(long, value_name = "ID")]
    pub patient: String,
    /// Visit date, YYYY-MM-DD (an export does not say it).
    #[arg(long, value_name = "YYYY-MM-DD")]
    pub visit_date: String,
    /// The condition of every trial (e.g. barefoot, afo), written as a `condition`
    /// column.
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
    /// The kinematics table to write (CSV, the format `import-c3d` writes).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// A lab's own signal names: CSV `variable,component,side,column,sign`, looked up
    /// before the built-in names (docs/formats.md).
    #[arg(long, value_name = "FILE.csv")]
    pub mapping: Option<PathBuf>,
    /// Where to write the export's normal curves (`Norm …` files) as a normative table
    /// (speed `Free`), the format `--normative` reads.
    #[arg(long, value_name = "FILE.csv")]
    pub normative_out: Option<PathBuf>,
    /// Where to write the temporal-distance table as spatiotemporal parameters, one
    /// row per side (the format `import-c3d --spatiotemporal-out` writes).
    #[arg(long, value_name = "FILE.csv")]
    pub spatiotemporal_out: Option<PathBuf>,
    /// Output format of the report.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

pub fn run(args: &ImportV3dArgs) -> anyhow::Result<ExitCode> {
    super::args::check_identity(&args.patient, &args.visit_date, args.condition.as_deref())?;
    let mapping = match &args.mapping {
        Some(p) => Mapping::read(p).context("--mapping")?,
        None => Mapping::builtin(),
    };
    let options = V3dOptions {
        patient_id: args.patient.clone(),
        visit_date: args.visit_date.clone(),
        condition: args.condition.clone(),
        mapping,
    };
    let outputs = V3dOutputs {
        kinematics: args.out.clone(),
        normative: args.normative_out.clone(),
        spatiotemporal: args.spatiotemporal_out.clone(),
    };
    let plan = gait_core::output::Plan::new()
        .inputs("FILES_OR_FOLDER", args.inputs.iter())
        .inputs("--mapping", args.mapping.iter())
        .output("--out", &args.out)
        .maybe_output("--normative-out", args.normative_out.as_ref())
        .maybe_output("--spatiotemporal-out", args.spatiotemporal_out.as_ref());
    plan.check()?;
    let imported =
        import_to(&args.inputs, &options, &outputs).context("importing the Visual3D export")?;
    match args.format {
        Format::Json => print_json(&imported)?,
        f => {
            let dest = Dest {
                csv_dir: None,
                workbook: None,
                about: vec![(
                    "kinematics table".to_owned(),
                    args.out.display().to_string(),
                )],
                inputs: plan,
            };
            print_tables(&tables(&imported, &outputs), f, &dest)?
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn file_name(p: &std::path::Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| p.display().to_string())
}

/// The report: the cycles imported, what was left out, the tables written.
fn tables(i: &V3dImport, o: &V3dOutputs) -> Vec<Table> {
    let mut cycles = Table::new(
        "import_cycles",
        &format!("Cycles imported (written to {})", o.kinematics.display()),
        &[
            "trial",
            "side",
            "source file",
            "foot_off_pct (% of cycle)",
            "kinetics",
        ],
    );
    for (key, c) in i.trials() {
        cycles.push_text(vec![
            key.trial.clone(),
            c.side.letter().to_owned(),
            c.source.clone(),
            format!("{:.1}", c.foot_off_pct),
            if c.ankle_moment.is_some() {
                "yes"
            } else {
                "no"
            }
            .to_owned(),
        ]);
    }
    let mut left_out = Table::new("import_left_out", "Left out", &["file", "what and why"]);
    for n in &i.notes {
        left_out.push_text(vec![file_name(&n.file), n.note.clone()]);
    }
    let mut written = Table::new(
        "import_written",
        "Tables written",
        &["table", "file", "rows"],
    );
    written.push_text(vec![
        "kinematics".into(),
        o.kinematics.display().to_string(),
        format!("{} cycles", i.cycles.len()),
    ]);
    if let Some(p) = &o.normative {
        written.push_text(vec![
            "normative (speed Free)".into(),
            p.display().to_string(),
            format!("{} curves", i.normative.len()),
        ]);
    }
    if let Some(p) = &o.spatiotemporal {
        written.push_text(vec![
            "spatiotemporal".into(),
            p.display().to_string(),
            format!("{} sides", i.spatiotemporal.len()),
        ]);
    }
    vec![cycles, left_out, written]
}
