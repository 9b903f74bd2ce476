//! `gaitkit summary`: the model beside the clinic — assembled by
//! `gait_study::summary` (the verdict rules live there), rendered here.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Args;
use gait_study::summary::{self, SummaryError, SummaryReport};
use gait_study::tables::summary_tables;

use super::input::{Loaded, StudyInput};
use crate::render::{print_json, print_tables, workbook_path, Dest, Format};

#[derive(Args, Debug)]
pub struct SummaryArgs {
    #[command(flatten)]
    pub input: StudyInput,
    /// Posture file (TOML, the form of data/postures.toml); default: the built-in one.
    #[arg(long, value_name = "FILE")]
    pub postures: Option<PathBuf>,
    /// Posture set of the model: equinus (the paper's forefoot contact) or perry.
    #[arg(long, value_name = "NAME", default_value = "equinus")]
    pub posture_set: String,
    /// Override a model parameter by name (repeatable), as for `simulate`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// With --format csv: write one CSV per section into this directory.
    #[arg(long, value_name = "DIR")]
    pub csv_dir: Option<PathBuf>,
    /// With --format xlsx: the workbook to write (one sheet per table).
    #[arg(long, value_name = "FILE.xlsx")]
    pub out: Option<PathBuf>,
    /// A `gaitkit sensitivity --format json` report: put its band and agreeing share
    /// beside every model value and verdict, and word the model's uncertainty into
    /// each group's conclusion.
    #[arg(long, value_name = "FILE")]
    pub sensitivity: Option<PathBuf>,
}

pub fn run(args: &SummaryArgs) -> anyhow::Result<ExitCode> {
    let workbook = workbook_path(args.format, args.out.as_deref(), "--out")?;
    let (loaded, mut report) = build(args)?;
    let beside = match &args.sensitivity {
        Some(path) => {
            let study = triceps_sim::sensitivity::Report::read(path)?;
            let beside = report.beside(path, &study)?;
            report.set_uncertainty(&summary::ModelUncertainty::new(&beside, &study));
            Some(beside)
        }
        None => None,
    };
    match args.format {
        Format::Json => match &beside {
            Some(b) => print_json(&super::sensitivity::WithSensitivity {
                report: &report,
                sensitivity: b,
            })?,
            None => print_json(&report)?,
        },
        f => {
            let mut t = summary_tables(&report);
            if let Some(b) = &beside {
                t.extend(gait_pages::sensitivity::beside_tables(b));
            }
            loaded.mark(&mut t);
            print_tables(
                &t,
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

/// Runs the model sweep (right leg, every core) and the study's analysis, and puts
/// them side by side.
pub fn build(args: &SummaryArgs) -> anyhow::Result<(Loaded, SummaryReport)> {
    let loaded = args.input.load()?;
    let overrides = triceps_sim::simulate::Override::parse_all(&args.set);
    let (parameters, library) =
        triceps_sim::simulate::model_inputs(&overrides, args.postures.as_deref())?;
    let model = summary::ModelInputs {
        parameters,
        postures: &library,
        posture_set: &args.posture_set,
        threads: std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let report =
        summary::run(&loaded.study, &loaded.clinic, loaded.data.clone(), &model).map_err(|e| {
            match e {
                SummaryError::PostureSet(_) => {
                    anyhow::Error::new(e).context(format!("--posture-set {}", args.posture_set))
                }
                SummaryError::Study(_) => anyhow::Error::new(e).context("assembling the summary"),
                e => e.into(),
            }
        })?;
    Ok((loaded, report))
}
