//! `gaitkit import-c3d`: Plug-in Gait C3D files → the kinematics table (and, with EMG
//! channels named, a legs-table fragment with `mg_terminal_swing`).
//!
//! Prints, per file, the cycles found per side and those skipped with the reason, and
//! the files that could not be read. Exit codes: 0 when at least one gait cycle was
//! imported (unreadable files are listed, not fatal, unless `--strict`); 1 when no file
//! could be imported, when the files read give no cycle at all (every skip reason is
//! listed and no table is written), with `--strict` on the first unreadable file, or on
//! a bad option.

mod render;

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use clap::Args;
use gait_c3d::batch::{
    check_condition, parse_emg_channels, BatchError, BatchImport, Outputs, Unreadable,
};
use gait_c3d::import::is_iso_date;
use gait_c3d::ImportOptions;

use crate::render::{print_json, print_tables, workbook_path, Dest, Format};

#[derive(Args, Debug)]
pub struct ImportC3dArgs {
    /// C3D files, or directories searched (recursively) for `*.c3d`.
    #[arg(required_unless_present = "manifest", value_name = "FILES_OR_DIRS")]
    pub inputs: Vec<PathBuf>,
    /// A whole lab export in one call: a CSV with a `file` column (a C3D file or a
    /// folder searched for `*.c3d`, relative to the manifest's folder) and optional
    /// `patient_id`, `visit_date` and `condition` columns; a non-empty cell overrides
    /// the flags for that row's files (docs/c3d.md).
    #[arg(long, value_name = "FILE.csv")]
    pub manifest: Option<PathBuf>,
    /// The kinematics table to write (CSV, long format, one row per sample).
    #[arg(long, value_name = "FILE.csv")]
    pub out: PathBuf,
    /// Patient id for every file [default: SUBJECTS:NAMES, else the file name].
    #[arg(long, value_name = "ID")]
    pub patient: Option<String>,
    /// Visit date for every file, YYYY-MM-DD [default: the file's capture date
    /// (TRIAL:DATE); Vicon Nexus writes none, so such files need this].
    #[arg(long, value_name = "YYYY-MM-DD")]
    pub visit_date: Option<String>,
    /// The condition of every file (e.g. barefoot, afo), written as a `condition`
    /// column of the kinematics, EMG and spatiotemporal tables.
    #[arg(long, value_name = "NAME")]
    pub condition: Option<String>,
    /// Gastrocnemius EMG channel per side, e.g. `R=R_GL,L=L_GL` (ANALOG:LABELS names).
    #[arg(long, value_name = "SIDE=CHANNEL,...", requires = "emg_out")]
    pub emg_gastrocnemius: Option<String>,
    /// Where to write the EMG legs-table fragment (patient_id, side, visit_date,
    /// mg_terminal_swing and the figures behind it).
    #[arg(long, value_name = "FILE.csv", requires = "emg_gastrocnemius")]
    pub emg_out: Option<PathBuf>,
    /// The subject whose outputs to import when a file holds several (the `Name:` label
    /// prefix; also the patient id when SUBJECTS:NAMES lists it).
    #[arg(long, value_name = "NAME")]
    pub subject: Option<String>,
    /// The model whose outputs to import when a file holds several (the label suffix
    /// after the output name, e.g. `V` for `LHipAnglesV`; "" for unsuffixed outputs).
    #[arg(long, value_name = "SUFFIX")]
    pub model: Option<String>,
    /// Where to write the spatiotemporal parameters of every cycle (cadence, walking
    /// speed, stride and step length and time, step width, single and double support,
    /// foot off %; docs/c3d.md).
    #[arg(long, value_name = "FILE.csv")]
    pub spatiotemporal_out: Option<PathBuf>,
    /// Where to write a starting legs table: one row per leg imported (patient_id,
    /// side, visit_date, body_mass_kg, height_m, leg_length_m from the C3D's PROCESSING
    /// parameters), the clinical columns empty for the lab to fill (docs/c3d.md).
    #[arg(long, value_name = "FILE.csv")]
    pub legs_out: Option<PathBuf>,
    /// Stop at the first file that cannot be read instead of listing it and going on.
    #[arg(long)]
    pub strict: bool,
    /// Output format of the report.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per report section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
    /// With --format xlsx: the workbook of the report (one sheet per table).
    #[arg(long, value_name = "FILE.xlsx")]
    pub tables_out: Option<PathBuf>,
}

pub fn run(args: &ImportC3dArgs) -> anyhow::Result<ExitCode> {
    if let Some(d) = &args.visit_date {
        if !is_iso_date(d) {
            bail!("--visit-date {d:?}: expected a date YYYY-MM-DD");
        }
    }
    if let Some(p) = &args.patient {
        if p.trim().is_empty() {
            bail!("--patient: empty id");
        }
    }
    let emg_channels = match &args.emg_gastrocnemius {
        Some(spec) => match parse_emg_channels(spec) {
            Ok(c) => c,
            Err(e) => bail!("--emg-gastrocnemius: {e}"),
        },
        None => Vec::new(),
    };
    if let Some(c) = &args.condition {
        check_condition(c).context("--condition")?;
    }
    let request = BatchImport {
        inputs: args.inputs.clone(),
        manifest: args.manifest.clone(),
        options: ImportOptions {
            patient_id: args.patient.clone(),
            visit_date: args.visit_date.clone(),
            condition: args.condition.clone(),
            emg_channels,
            labels: gait_c3d::labels::LabelChoice {
                subject: args.subject.clone(),
                model: args.model.clone(),
            },
            ..Default::default()
        },
        unreadable: if args.strict {
            Unreadable::Stop
        } else {
            Unreadable::List
        },
    };
    let outputs = Outputs {
        kinematics: args.out.clone(),
        emg: args.emg_out.clone(),
        spatiotemporal: args.spatiotemporal_out.clone(),
        legs: args.legs_out.clone(),
    };
    let batch = match request.import_to(&outputs) {
        Ok(b) => b,
        Err(BatchError::Read(e)) => {
            return Err(anyhow::Error::new(*e).context("importing C3D files (--strict)"))
        }
        Err(e) => return Err(e.into()),
    };
    let report = batch.report(&outputs);
    match args.format {
        Format::Json => print_json(&report)?,
        f => {
            let mut tables = render::report_tables(&report);
            if args.emg_out.is_some() {
                tables.push(render::emg_table(&batch.files));
            }
            let dest = Dest {
                csv_dir: args.csv_dir.as_deref(),
                workbook: workbook_path(f, args.tables_out.as_deref(), "--tables-out")?,
                about: vec![(
                    "kinematics table".to_owned(),
                    args.out.display().to_string(),
                )],
                inputs: gait_core::output::Plan::new()
                    .inputs("C3D", args.inputs.iter())
                    .inputs("--manifest", args.manifest.iter())
                    .output("--out", &args.out)
                    .maybe_output("--emg-out", args.emg_out.as_ref())
                    .maybe_output("--spatiotemporal-out", args.spatiotemporal_out.as_ref())
                    .maybe_output("--legs-out", args.legs_out.as_ref()),
            };
            print_tables(&tables, f, &dest)?
        }
    }
    Ok(ExitCode::SUCCESS)
}
