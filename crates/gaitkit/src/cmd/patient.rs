//! `gaitkit patient --legs L --kinematics K PATIENT_ID [--spatiotemporal FILE]
//! [--trials] [--visit DATE ...] [--condition C ...] [--normative FILE] [--speed S]
//! [--out patient.html] [--pdf]`:
//! the single-patient clinical report, one self-contained print-ready HTML page.
//!
//! The page's content (visits, conditions, curves, GVS, GPS and the GPS change
//! against its MCID) is chosen by `gait_study::patient::PatientPage::build` and
//! written by `gait_pages::patient::html`. See docs/patient.md.
//!
//! Exit codes: 0 success; 1 bad input (an unknown patient, visit or condition, a
//! normative table without a needed variable), an unwritable file, or `--pdf` without
//! headless Chromium (the HTML page is written first); 2 usage.

use std::fmt;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use clap::Args;
use gait_pages::patient::Inputs;
use gait_study::patient::{PatientError, PatientPage, PatientPageRequest};

use gait_core::output::Plan;

use super::input::{kinematics_files, NormativeArgs, SAMPLE_LEGS};

#[derive(Args, Debug)]
pub struct PatientArgs {
    /// The patient, as the legs table's `patient_id`.
    #[arg(value_name = "PATIENT_ID")]
    pub patient: String,
    /// The legs table (CSV, one row per leg per gait analysis).
    #[arg(long, value_name = "FILE")]
    pub legs: PathBuf,
    /// Kinematics: a CSV file or glob pattern (repeat the flag for more; one value per
    /// flag, so that PATIENT_ID may follow).
    #[arg(long, value_name = "FILE|GLOB", required = true)]
    pub kinematics: Vec<String>,
    /// A visit to show, YYYY-MM-DD (repeatable); default: every visit of the patient.
    #[arg(long = "visit", value_name = "DATE")]
    pub visits: Vec<String>,
    /// A condition to show (repeatable; default: every condition of the visits shown);
    /// needs a `condition` column in the legs table.
    #[arg(long = "condition", value_name = "C")]
    pub conditions: Vec<String>,
    /// The per-cycle spatiotemporal table (`gaitkit import-c3d --spatiotemporal-out`):
    /// speed, cadence, step and stride length, step width, support times per leg, and
    /// the opposite foot's events drawn on every panel.
    #[arg(long, value_name = "FILE")]
    pub spatiotemporal: Option<PathBuf>,
    /// Overlay each trial (thin lines) on each leg's mean.
    #[arg(long)]
    pub trials: bool,
    #[command(flatten)]
    pub normative: NormativeArgs,
    /// A kinematics table of typically developing controls: the page gives each leg's
    /// Gait Deviation Index against them (docs/parameters.md).
    #[arg(long, value_name = "FILE")]
    pub gdi_controls: Option<PathBuf>,
    /// A lab's GDI feature basis (CSV: variable,pct, then one column per feature; 459
    /// rows; docs/parameters.md), used with --gdi-controls instead of the fitted basis.
    #[arg(long, value_name = "FILE", requires = "gdi_controls")]
    pub gdi_basis: Option<PathBuf>,
    /// The HTML file to write.
    #[arg(long, value_name = "FILE.html", default_value = "patient.html")]
    pub out: PathBuf,
    /// Also print the page to PDF (the --out path with .pdf) through headless Chromium
    /// (`chromium` on PATH, or the CHROMIUM variable).
    #[arg(long)]
    pub pdf: bool,
}

pub fn run(args: &PatientArgs) -> anyhow::Result<ExitCode> {
    let set = args.normative.resolve()?;
    let pdf = args.out.with_extension("pdf");
    let plan = args
        .normative
        .inputs(Plan::new())
        .input("--legs", &args.legs)
        .inputs("--kinematics", kinematics_files(&args.kinematics))
        .inputs("--spatiotemporal", args.spatiotemporal.iter())
        .output("--out", &args.out);
    if args.pdf {
        plan.output("--pdf", &pdf).check()?;
    } else {
        plan.check()?;
    }
    let request = PatientPageRequest {
        patient: args.patient.clone(),
        legs: args.legs.clone(),
        kinematics: args.kinematics.clone(),
        visits: args.visits.clone(),
        conditions: args.conditions.clone(),
        spatiotemporal: args.spatiotemporal.clone(),
        trials: args.trials,
        gdi_controls: args.gdi_controls.clone(),
        gdi_basis: args.gdi_basis.clone(),
    };
    let page = PatientPage::build(&request, &set).map_err(flagged)?;
    let inputs = if args.legs.ends_with(SAMPLE_LEGS) {
        Inputs::ShippedSample
    } else {
        Inputs::Given
    };
    let html = gait_pages::patient::html(&page, env!("CARGO_PKG_VERSION"), inputs)?;
    gait_core::output::write(&args.out, html).context("--out")?;
    println!("{}", args.out.display());
    if args.pdf {
        super::pdf::print_pdf(&args.out, &pdf)?;
        println!("{}", pdf.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// A library error about a value of a flag, prefixed with the flag as the user wrote
/// it (`--visit 2003-11-08: patient … has no visit on that date`); its causes stay.
#[derive(Debug)]
struct Flagged {
    flag: String,
    error: PatientError,
}

impl fmt::Display for Flagged {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.flag, self.error)
    }
}

impl std::error::Error for Flagged {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        std::error::Error::source(&self.error)
    }
}

/// The page's error, naming the flag whose value it is about.
fn flagged(error: PatientError) -> anyhow::Error {
    let flag = match &error {
        PatientError::VisitDate { value, .. } | PatientError::NoSuchVisit { value, .. } => {
            format!("--visit {value}")
        }
        PatientError::NoConditionColumn { conditions, .. } => {
            format!("--condition {}", conditions.join(", "))
        }
        PatientError::NoSuchCondition { condition, .. } => format!("--condition {condition}"),
        _ => return error.into(),
    };
    Flagged { flag, error }.into()
}
